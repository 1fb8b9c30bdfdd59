// The language blocks of the encoders, `encoder pca`, `encoder dae` and `encoder vae`: each
// key declared once beside the member it sets, with the kind's own defaults (the paper's
// architectures, III-A). The catalog (runtime/kinds) reads them into an EncoderConfig.
#pragma once

#include <array>
#include <vector>

#include "lang/key_decl.h"
#include "runtime/core/enum_names.h"
#include "runtime/encode/encoder.h"
#include "runtime/encode/schedule.h"

namespace srl::runtime::encode {

/// Where each retraining starts: the weights the last one left, or the initial ones.
enum class RetrainFrom { kPrevious, kScratch };
constexpr std::array<Spelling<RetrainFrom>, 2> Spellings(RetrainFrom) {
  return {{{RetrainFrom::kPrevious, "previous"}, {RetrainFrom::kScratch, "scratch"}}};
}

/// The training keys every network encoder shares.
struct TrainingKeys {
  TrainOptions options;     // learning_rate, epochs, batch_size, validation, patience
  ScheduleConfig schedule;  // retrain, window, recency_weights
  RetrainFrom retrain_from = RetrainFrom::kPrevious;
  bool shared = true;

  template <typename Visitor>
  void Visit(Visitor&& v) {
    using lang::Dimension;
    using lang::KeyDecl;
    v(KeyDecl("learning_rate", "Adam step size").Positive(), options.learning_rate);
    v(KeyDecl("epochs", "largest number of passes over the training data").Min(1), options.epochs);
    v(KeyDecl("batch_size", "samples per gradient step").Min(1), options.batch_size);
    v(KeyDecl("validation", "fraction held out for early stopping")
          .Fraction()
          .Shown("10 %")
          .Min(0.0)
          .Max(1.0, false),
      options.validation_fraction);
    v(KeyDecl("patience", "epochs without validation improvement before stopping").Min(1),
      options.patience);
    v(KeyDecl("retrain",
              "once (before learning), each_iteration (on the window) or all_data "
              "(on everything, weighted by recency)"),
      schedule.schedule);
    v(KeyDecl("window", "iterations of data used by each_iteration")
          .In(Dimension::Iterations())
          .Min(1),
      schedule.window_iterations);
    v(KeyDecl("retrain_from",
              "previous (each retraining continues from the last weights) or scratch (from the "
              "initial weights every time)"),
      retrain_from);
    v(KeyDecl("recency_weights", "loss weights of the newest iterations, newest first (all_data)")
          .NonNegative(),
      schedule.recency_weights);
    v(KeyDecl("shared", "train once and share the encoder between the seeds of an experiment"),
      shared);
  }
};

/// The keys both networks share: their shape and the latent transition.
template <typename Visitor>
void VisitShape(Visitor& v, std::vector<int>& hidden, int& latent) {
  using lang::KeyDecl;
  v(KeyDecl("hidden", "hidden layer sizes from the input towards the latent layer").Min(1), hidden);
  v(KeyDecl("latent", "latent dimensions d'").Min(1), latent);
}
template <typename Visitor>
void VisitDynamics(Visitor& v, LatentDynamics& dynamics) {
  v(lang::KeyDecl("dynamics", "none, or a linear latent transition reconstructing x_{t+1}"),
    dynamics);
}

struct PcaKeys {
  int components = 5;

  template <typename Visitor>
  void Visit(Visitor&& v) {
    v(lang::KeyDecl("components", "principal components kept").Min(1), components);
  }
};

/// Denoising autoencoder with tied weights.
struct DaeKeys {
  std::vector<int> hidden = {120, 50};
  int latent = 10;
  double corruption = 0.2;
  LatentDynamics dynamics = LatentDynamics::kNone;
  TrainingKeys training;

  template <typename Visitor>
  void Visit(Visitor&& v) {
    VisitShape(v, hidden, latent);
    v(lang::KeyDecl("corruption", "fraction of input pixels corrupted per training image")
          .Fraction()
          .Shown("20 %")
          .Min(0.0)
          .Max(1.0, false),
      corruption);
    VisitDynamics(v, dynamics);
    training.Visit(v);
  }
};

/// Variational autoencoder; the encoder mean is the state.
struct VaeKeys {
  std::vector<int> hidden = {512};
  int latent = 5;
  LatentDynamics dynamics = LatentDynamics::kNone;
  DecoderSigma decoder_sigma = DecoderSigma::kLearned;
  TrainingKeys training;

  template <typename Visitor>
  void Visit(Visitor&& v) {
    VisitShape(v, hidden, latent);
    VisitDynamics(v, dynamics);
    v(lang::KeyDecl("decoder_sigma", "decoder variance: learned (a function of z) or constant"),
      decoder_sigma);
    training.Visit(v);
  }
};

}  // namespace srl::runtime::encode
