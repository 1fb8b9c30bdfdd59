// THE one place where every block kind and key of the language is defined. Defaults are the
// paper's (the paper section III-A) or docs/algorithms.md's; runtime config structs read these
// values back by key name, so names here are the contract.
#include <numbers>

#include "lang/schema.h"

namespace srl::lang {
namespace {

// Small builder so that each key reads as one line: name, type/default, range, doc.
class Key {
 public:
  Key(std::string name, std::string doc) {
    field_.name = std::move(name);
    field_.doc = std::move(doc);
  }
  Key& Number(double default_si, Dimension dimension = Dimension::None(), std::string shown = "") {
    field_.type = ValueType::kNumber;
    field_.dimension = dimension;
    return Default(default_si, std::move(shown));
  }
  Key& Fraction(double default_value, std::string shown = "") {
    field_.type = ValueType::kNumber;
    field_.fraction = true;
    return Default(default_value, std::move(shown));
  }
  Key& Integer(int64_t default_value, Dimension dimension = Dimension::None()) {
    field_.type = ValueType::kInteger;
    field_.dimension = dimension;
    return Default(default_value, "");
  }
  Key& Bool(bool default_value) {
    field_.type = ValueType::kBool;
    return Default(default_value, "");
  }
  Key& Enum(std::vector<std::string> values) {  // the first value is the default
    field_.type = ValueType::kEnum;
    field_.enum_values = std::move(values);
    return Default(field_.enum_values.front(), "");
  }
  Key& String(std::string default_value) {
    field_.type = ValueType::kString;
    return Default(std::move(default_value), "");
  }
  Key& Ref(std::vector<std::string> targets) {  // required: no default
    field_.type = ValueType::kReference;
    field_.reference_targets = std::move(targets);
    return *this;
  }
  Key& OptionalRef(std::vector<std::string> targets) {
    Ref(std::move(targets));
    return Default(lang::Reference{}, "none");
  }
  Key& NumberList(std::vector<double> default_value) {
    field_.type = ValueType::kNumberList;
    return Default(std::move(default_value), "");
  }
  Key& IntegerList(std::vector<int64_t> default_value) {
    field_.type = ValueType::kIntegerList;
    return Default(std::move(default_value), "");
  }
  Key& Dims(std::vector<int64_t> default_value) {
    field_.type = ValueType::kDims;
    return Default(std::move(default_value), "");
  }
  Key& Min(double value, bool inclusive = true) {
    field_.min = value;
    field_.min_inclusive = inclusive;
    return *this;
  }
  Key& Max(double value, bool inclusive = true) {
    field_.max = value;
    field_.max_inclusive = inclusive;
    return *this;
  }
  Key& Positive() { return Min(0.0, false); }
  Key& NonNegative() { return Min(0.0); }
  Key& Unit() { return Min(0.0).Max(1.0); }  // a probability or fraction in [0, 1]
  Key& NoSweep() {
    field_.sweepable = false;
    return *this;
  }
  operator FieldSchema() const { return field_; }

 private:
  Key& Default(FieldValue::Storage value, std::string shown) {
    FieldValue v;
    v.type = field_.type;
    v.value = std::move(value);
    v.defaulted = true;
    field_.default_value = std::move(v);
    field_.default_text = std::move(shown);
    return *this;
  }
  FieldSchema field_;
};

std::vector<FieldSchema> Concat(std::vector<FieldSchema> a, const std::vector<FieldSchema>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<FieldSchema> ExperimentKeys() {
  return {
      Key("seeds", "number of independent runs (seeds) of every variant")
          .Integer(5)
          .Min(1)
          .Max(1000)
          .NoSweep(),
      Key("seed", "base seed; run k gets a seed derived from it and k")
          .Integer(1)
          .NonNegative()
          .NoSweep(),
      Key("iterations", "policy updates per run").Integer(20).Min(1).Max(1000),
      Key("description", "one line shown in tables and listings").String("").NoSweep(),
  };
}

std::vector<FieldSchema> PendulumKeys() {
  return {
      Key("length", "rod length l").Number(0.5, Dimension::Length(), "0.5 m").Positive(),
      Key("mass", "mass m").Number(10.0, Dimension::Mass(), "10 kg").Positive(),
      Key("friction", "viscous friction coefficient k at the pivot")
          .Number(0.25, Dimension::TorqueTime(), "0.25 N*m*s")
          .NonNegative(),
      Key("gravity", "gravitational acceleration g")
          .Number(9.81, Dimension::Acceleration(), "9.81 m/s^2")
          .NonNegative(),
      Key("max_torque", "actions are clipped to [-max_torque, max_torque]")
          .Number(30.0, Dimension::Torque(), "30 N*m")
          .Positive(),
      Key("dt", "control step; the torque is held constant over it")
          .Number(0.05, Dimension::Time(), "50 ms")
          .Positive(),
      Key("control_noise", "std of the Gaussian noise added to the clipped torque (sqrt(1/dt))")
          .Number(4.47214, Dimension::Torque(), "4.47214 N*m")
          .NonNegative(),
      Key("reset_probability", "probability of ending the roll-out after each step")
          .Fraction(0.02)
          .Unit(),
      Key("max_steps", "step limit of a roll-out (truncates)")
          .Integer(1000, Dimension::Steps())
          .Min(1),
      Key("start", "initial state: hanging (theta ~ N(pi, std^2)), upright or uniform angle")
          .Enum({"hanging", "upright", "uniform"}),
      Key("start_angle_std", "std of the initial angle around the start position")
          .Number(0.1, Dimension::Angle(), "0.1 rad")
          .NonNegative(),
      Key("wrap", "reward angle wrap: asymmetric [-pi/2, 3pi/2) or symmetric [-pi, pi)")
          .Enum({"asymmetric", "symmetric"}),
      Key("angle_weight", "reward weight of theta^2").Number(10.0).NonNegative(),
      Key("velocity_weight", "reward weight of thetadot^2").Number(0.1).NonNegative(),
      Key("action_weight", "reward weight of a^2").Number(1e-3).NonNegative(),
      Key("method", "CVODE linear multistep method").Enum({"adams", "bdf"}),
      Key("rtol", "CVODE relative tolerance").Number(1e-8).Positive(),
      Key("atol", "CVODE absolute tolerance").Number(1e-10).Positive(),
  };
}

std::vector<FieldSchema> TactileKeys() {
  return {
      Key("reset_probability", "probability of ending the roll-out after each step")
          .Fraction(0.05)
          .Unit(),
      Key("control_window", "time the commanded position is held")
          .Number(0.033, Dimension::Time(), "33 ms")
          .Positive(),
      Key("substep_rate", "physics rate inside the control window")
          .Number(2800.0, Dimension::Frequency(), "2.8 kHz")
          .Positive(),
      Key("max_increment", "largest position increment per step and axis")
          .Number(0.001, Dimension::Length(), "1 mm")
          .Positive(),
      Key("initial_tilt", "initial pole tilt, in a uniformly random direction")
          .Number(5.0 * std::numbers::pi / 180.0, Dimension::Angle(), "5 deg")
          .NonNegative(),
      Key("fingertip_diameter", "diameter of the fingertip")
          .Number(0.015, Dimension::Length(), "15 mm")
          .Positive(),
      Key("preload", "contact force pressing the fingertip on the pole")
          .Number(1.0, Dimension::Force(), "1 N")
          .NonNegative(),
      Key("pole_height", "height of the pole above its joint")
          .Number(0.1, Dimension::Length(), "10 cm")
          .Positive(),
      Key("spring", "restoring stiffness of the platform joint (per radian)")
          .Number(0.5, Dimension::Torque(), "0.5 N*m")
          .NonNegative(),
      Key("damping", "viscous damping of the platform joint")
          .Number(0.01, Dimension::TorqueTime(), "0.01 N*m*s")
          .NonNegative(),
      Key("joint_friction", "Coulomb friction torque of the platform joint")
          .Number(0.002, Dimension::Torque(), "0.002 N*m")
          .NonNegative(),
      Key("max_steps", "step limit of a roll-out (truncates)")
          .Integer(1000, Dimension::Steps())
          .Min(1),
  };
}

std::vector<FieldSchema> CameraKeys() {
  return {
      Key("sees", "the pendulum world it renders").Ref({"world:pendulum"}),
      Key("resolution", "image size in pixels, width x height").Dims({20, 20}).Min(1).Max(1000),
      Key("blur", "std of the Gaussian blur, as a fraction of the image width")
          .Fraction(0.2, "20 %")
          .Unit(),
      Key("difference", "append the difference to the previous image").Bool(true),
      Key("pixel_noise", "std of per-pixel noise, as a fraction of the maximum intensity")
          .Fraction(0.0, "0 %")
          .Unit(),
      Key("rod_length", "rod length as a fraction of the image width")
          .Fraction(0.4, "40 %")
          .Min(0.0, false)
          .Max(1.0),
      Key("supersample", "the rod is drawn at this multiple of the resolution (opencv renderer)")
          .Integer(10)
          .Min(1)
          .Max(32),
      Key("renderer", "analytic (closed-form blurred rod) or opencv (drawn, blurred, resized)")
          .Enum({"analytic", "opencv"}),
  };
}

std::vector<FieldSchema> TactileArrayKeys() {
  return {
      Key("sees", "the tactile world it touches").Ref({"world:tactile"}),
      Key("electrodes", "electrodes of the fingertip (fixed by the sensor)")
          .Integer(19)
          .Min(19)
          .Max(19),
      Key("samples", "samples per control window in one observation").Integer(12).Min(1),
      Key("noise", "std of electrode noise, as a fraction of the range")
          .Fraction(0.01, "1 %")
          .Unit(),
      Key("drift", "electrode drift per second, as a fraction of the range")
          .Fraction(0.001, "0.1 %")
          .Unit(),
  };
}

std::vector<FieldSchema> TrainingKeys() {
  return {
      Key("learning_rate", "Adam step size").Number(1e-3).Positive(),
      Key("epochs", "largest number of passes over the training data").Integer(100).Min(1),
      Key("batch_size", "samples per gradient step").Integer(100).Min(1),
      Key("validation", "fraction held out for early stopping")
          .Fraction(0.1, "10 %")
          .Min(0.0)
          .Max(1.0, false),
      Key("patience", "epochs without validation improvement before stopping").Integer(10).Min(1),
      Key("retrain",
          "once (before learning), each_iteration (on the window) or all_data "
          "(on everything, weighted by recency)")
          .Enum({"once", "each_iteration", "all_data"}),
      Key("window", "iterations of data used by each_iteration")
          .Integer(3, Dimension::Iterations())
          .Min(1),
      Key("retrain_from",
          "previous (each retraining continues from the last weights) or scratch (from the "
          "initial weights every time)")
          .Enum({"previous", "scratch"}),
      Key("recency_weights", "loss weights of the newest iterations, newest first (all_data)")
          .NumberList({3.0, 2.0, 1.0})
          .NonNegative(),
      Key("shared", "train once and share the encoder between the seeds of an experiment")
          .Bool(true),
  };
}

std::vector<FieldSchema> EncoderInput() {
  return {Key("input", "the sensor it encodes").Ref({"sensor"})};
}

std::vector<FieldSchema> DaeKeys() {
  return Concat(
      Concat(EncoderInput(),
             {
                 Key("hidden", "hidden layer sizes from the input towards the latent layer")
                     .IntegerList({120, 50})
                     .Min(1),
                 Key("latent", "latent dimensions d'").Integer(10).Min(1),
                 Key("corruption", "fraction of input pixels corrupted per training image")
                     .Fraction(0.2, "20 %")
                     .Min(0.0)
                     .Max(1.0, false),
                 Key("dynamics", "none, or a linear latent transition reconstructing x_{t+1}")
                     .Enum({"none", "linear"}),
             }),
      TrainingKeys());
}

std::vector<FieldSchema> VaeKeys() {
  return Concat(
      Concat(EncoderInput(),
             {
                 Key("hidden", "hidden layer sizes from the input towards the latent layer")
                     .IntegerList({512})
                     .Min(1),
                 Key("latent", "latent dimensions d'").Integer(5).Min(1),
                 Key("dynamics", "none, or a linear latent transition reconstructing x_{t+1}")
                     .Enum({"none", "linear"}),
                 Key("decoder_sigma", "decoder variance: learned (a function of z) or constant")
                     .Enum({"learned", "constant"}),
             }),
      TrainingKeys());
}

std::vector<FieldSchema> NprepsKeys() {
  const Dimension rollouts = Dimension::Rollouts();
  return {
      Key("features", "the encoder or sensor whose output is the state").Ref({"encoder", "sensor"}),
      Key("epsilon", "KL bound of each policy update").Number(0.5).Positive(),
      Key("initial_rollouts", "roll-outs of the wide initial policy").Integer(30, rollouts).Min(1),
      Key("rollouts", "roll-outs collected per iteration").Integer(10, rollouts).Min(1),
      Key("keep", "data window: the most recent iterations kept")
          .Integer(3, Dimension::Iterations())
          .Min(1),
      Key("representers", "value-function representers: all (x and x') or states (x only)")
          .Enum({"all", "states"}),
      Key("state_bandwidth", "scale c_s of the median-rule state kernel bandwidth")
          .Number(1.0)
          .Positive(),
      Key("cv_representers", "representers evaluated by the embedding cross-validation")
          .Integer(300)
          .Min(1),
      Key("cv_evaluations", "Nelder-Mead evaluations of the embedding cross-validation")
          .Integer(150)
          .Min(1),
      Key("lambda_min", "lower bound of the embedding regulariser").Number(1e-6).Positive(),
      Key("lambda_max", "upper bound of the embedding regulariser").Number(10.0).Positive(),
      Key("ridge", "ridge rho on the value-function weights alpha").Number(1e-6).NonNegative(),
      Key("hessian", "Ipopt Hessian: exact or limited_memory").Enum({"exact", "limited_memory"}),
      Key("rff_features", "random Fourier features of the policy").Integer(300).Min(1),
      Key("policy_fit", "policy hyper-parameters: heldout (2-fold CV) or evidence")
          .Enum({"heldout", "evidence"}),
      Key("initial_std", "std of the initial policy, as a fraction of the action limit")
          .Fraction(1.0, "100 %")
          .Positive(),
      Key("noise_floor", "smallest policy noise std, as a fraction of the action limit")
          .Fraction(0.001, "0.1 %")
          .Unit(),
      Key("policy_target",
          "action the policy is regressed on: sampled (the policy's draw before clipping) or "
          "clipped (what the world executed)")
          .Enum({"sampled", "clipped"}),
      Key("policy_weights",
          "scale of the policy regression's sample weights: mean (w = n p) or max "
          "(largest weight 1, the papers' exp(delta / eta))")
          .Enum({"mean", "max"}),
      Key("policy_mean",
          "range of the policy's mean: free (the regression's mean) or bounded (clipped to the "
          "action limit, so draws stay on both sides of it)")
          .Enum({"free", "bounded"}),
      Key("policy",
          "acting policy: rff (random Fourier features, the papers' form) or gp (the exact "
          "weighted GP it approximates, at the same hyper-parameters)")
          .Enum({"rff", "gp"}),
      Key("warm_start",
          "start of each update's two hyper-parameter searches: on (the previous update's "
          "optima, smaller simplex, fewer evaluations) or off (median rule and fixed values)")
          .Enum({"on", "off"}),
  };
}

std::vector<FieldSchema> EvaluateKeys() {
  return {
      Key("rollouts", "evaluation roll-outs after each update (never used for learning)")
          .Integer(100, Dimension::Rollouts())
          .Min(1),
      Key("seed", "fixed seed of the evaluation roll-outs").Integer(2016).NonNegative(),
      Key("policy", "headline policy: stochastic (with exploration) or mean (both are logged)")
          .Enum({"stochastic", "mean"}),
  };
}

std::vector<BlockSchema> BuildSchemas() {
  return {
      {"experiment", "", ExperimentKeys(),
       "The experiment: its name, seeds and number of policy updates. Exactly one per file."},
      {"world", "pendulum", PendulumKeys(),
       "Simulated pendulum swing-up (the paper III-A), integrated by CVODE."},
      {"world", "tactile", TactileKeys(),
       "Simulated tactile pole-balancing platform (the paper III-A)."},
      {"sensor", "camera", CameraKeys(),
       "Rendered, blurred image of the pendulum plus the difference image."},
      {"sensor",
       "state",
       {Key("sees", "the world it reads").Ref({"world"}),
        Key("angle_kernel",
            "learner kernels on the angle: separate (one bandwidth each for cos theta and "
            "sin theta) or periodic (one shared, a periodic kernel on theta as in the papers)")
            .Enum({"separate", "periodic"})},
       "The true state: (cos theta, sin theta, thetadot) for the pendulum."},
      {"sensor", "tactile_array", TactileArrayKeys(),
       "Fingertip electrode array: a window of samples of every electrode."},
      {"encoder", "raw", EncoderInput(), "The sensor output itself, unchanged."},
      {"encoder", "pca",
       Concat(EncoderInput(), {Key("components", "principal components kept").Integer(5).Min(1)}),
       "Truncated PCA of the sensor output."},
      {"encoder", "dae", DaeKeys(), "Denoising autoencoder with tied weights."},
      {"encoder", "vae", VaeKeys(), "Variational autoencoder; the encoder mean is the state."},
      {"learner", "npreps", NprepsKeys(),
       "Non-parametric REPS with a random-Fourier-feature Gaussian policy.",
       {{"lambda_min", "lambda_max"}}},
      {"evaluate", "", EvaluateKeys(), "Evaluation of the policy after every update."},
      {"table",
       "",
       {Key("kind", "learning summary, or how often the final mean policy reaches the goal")
            .Enum({"summary", "goal"}),
        Key("metric", "summary tables: final value, area under the curve, or both")
            .Enum({"both", "final", "auc"}),
        Key("within", "goal tables: goal distance counted as reached")
            .Number(std::numbers::pi / 180.0, Dimension::Angle(), "1 deg")
            .Positive(),
        Key("min_steps", "goal tables: shorter roll-outs are not counted").Integer(10).Min(1),
        Key("title", "table caption").String(""),
        Key("paper", "what the paper reported for it").String("")},
       "A results table: one row per variant, mean and std over seeds."},
      {"figure",
       "",
       {Key("kind", "learning curves or a latent-space view").Enum({"curves", "latent"}),
        Key("title", "figure title").String(""),
        Key("latent_of", "the variant whose latent space is shown (kind latent)")
            .OptionalRef({"variant"}),
        Key("paper", "what the paper reported for it").String("")},
       "A figure of the experiment."},
      {"variant",
       "",
       {},
       "Overrides applied to a copy of the base experiment: dotted entries "
       "(`encoder.latent = 3`) and replacement or added blocks."},
  };
}

}  // namespace

const std::vector<BlockSchema>& Schemas() {
  static const std::vector<BlockSchema> schemas = BuildSchemas();
  return schemas;
}

}  // namespace srl::lang
