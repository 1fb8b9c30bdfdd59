#include "runtime/run/run_state.h"

#include <cstring>
#include <stdexcept>

#include "runtime/core/binary_io.h"
#include "runtime/core/random.h"

namespace srl::runtime {
namespace {

constexpr char kMagic[8] = {'S', 'R', 'L', 'C', 'K', 'P', 'T', '1'};
// 2: roll-outs carry the sampled (pre-clip) actions and the policy's distribution.
// 3: the optima of the last update's hyper-parameter searches and, per iteration, the
//    evaluation counts of both searches.
constexpr uint32_t kFormatVersion = 3;
constexpr uint32_t kOldestReadableVersion = 2;

// A column vector (an empty one is stored as 0 x 1).
Eigen::VectorXd GetVector(BinaryReader& r) {
  const Eigen::MatrixXd m = r.GetMatrix();
  if (m.cols() != 1) throw std::runtime_error("search optimum is not a vector");
  return m.col(0);
}

}  // namespace

Eigen::MatrixXd ReplayObservations(const Sensor& sensor, const Eigen::MatrixXd& states,
                                   uint64_t stream_seed, uint64_t index) {
  RolloutStreams streams = RolloutStreams::For(stream_seed, index);
  Eigen::MatrixXd observations(states.rows(), sensor.observation_size());
  for (Eigen::Index t = 0; t < states.rows(); ++t) {
    const Eigen::VectorXd now = states.row(t).transpose();
    const Eigen::VectorXd before = states.row(t > 0 ? t - 1 : 0).transpose();
    observations.row(t) = sensor.Observe(now, before, streams.sensor_noise).transpose();
  }
  return observations;
}

std::string SerializeRunState(const RunState& state, uint64_t config_hash) {
  BinaryWriter w;
  w.PutBytes(std::string_view(kMagic, sizeof(kMagic)));
  w.Put<uint32_t>(kFormatVersion);
  w.Put<uint64_t>(config_hash);
  w.Put<int32_t>(state.completed_iterations);
  w.Put<uint64_t>(state.rollouts.size());
  for (const StoredRollout& r : state.rollouts) {
    w.Put<uint64_t>(r.data.index);
    w.Put<int32_t>(r.iteration);
    w.Put<uint64_t>(r.stream_seed);
    w.Put<int32_t>(static_cast<int32_t>(r.data.end_reason));
    w.PutMatrix(r.data.states);
    w.PutMatrix(r.data.actions);
    w.PutMatrix(r.data.sampled_actions);
    w.PutMatrix(r.data.policy_mean);
    w.PutMatrix(r.data.policy_std);
    w.PutMatrix(r.data.executed_actions);
    w.PutMatrix(r.data.rewards);
  }
  w.PutString(CurveCsv(state.records));
  w.Put<uint64_t>(state.times.size());
  for (const StageTimes& t : state.times) {
    w.Put<int32_t>(t.iteration);
    for (double s : {t.encoder_s, t.kernels_s, t.cv_s, t.embedding_s, t.dual_s, t.policy_s,
                     t.evaluate_s, t.collect_s})
      w.Put(s);
    w.Put<int32_t>(t.cv_evaluations);
    w.Put<int32_t>(t.policy_evaluations);
  }
  w.PutString(state.encoder_file);
  w.PutMatrix(state.cv_theta);
  w.PutMatrix(state.policy_theta);
  w.Put<uint64_t>(Fnv1a64(w.bytes()));
  return std::move(w.bytes());
}

bool DeserializeRunState(const std::string& bytes, uint64_t config_hash, const Sensor& sensor,
                         RunState* state, std::string* error) {
  if (bytes.size() < sizeof(kMagic) + sizeof(uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    *error = "not a checkpoint file";
    return false;
  }
  const std::string_view payload(bytes.data(), bytes.size() - sizeof(uint64_t));
  uint64_t checksum;
  std::memcpy(&checksum, bytes.data() + payload.size(), sizeof(checksum));
  if (checksum != Fnv1a64(payload)) {
    *error = "checksum mismatch (corrupt or half-written checkpoint)";
    return false;
  }
  try {
    BinaryReader r(payload.substr(sizeof(kMagic)));
    const uint32_t version = r.Get<uint32_t>();
    if (version < kOldestReadableVersion || version > kFormatVersion) {
      throw std::runtime_error("other format version");
    }
    if (r.Get<uint64_t>() != config_hash) throw std::runtime_error("other configuration");
    RunState loaded;
    loaded.completed_iterations = r.Get<int32_t>();
    const uint64_t count = r.Get<uint64_t>();
    for (uint64_t i = 0; i < count; ++i) {
      StoredRollout s;
      s.data.index = r.Get<uint64_t>();
      s.iteration = r.Get<int32_t>();
      s.stream_seed = r.Get<uint64_t>();
      s.data.end_reason = static_cast<EndReason>(r.Get<int32_t>());
      s.data.states = r.GetMatrix();
      s.data.actions = r.GetMatrix();
      s.data.sampled_actions = r.GetMatrix();
      s.data.policy_mean = r.GetMatrix();
      s.data.policy_std = r.GetMatrix();
      s.data.executed_actions = r.GetMatrix();
      s.data.rewards = r.GetMatrix();
      s.data.observations =
          ReplayObservations(sensor, s.data.states, s.stream_seed, s.data.index);
      loaded.rollouts.push_back(std::move(s));
    }
    std::string csv_error;
    auto records = ParseCurveCsv(r.GetString(), &csv_error);
    if (!records) throw std::runtime_error("records: " + csv_error);
    loaded.records = std::move(*records);
    const uint64_t times = r.Get<uint64_t>();
    for (uint64_t i = 0; i < times; ++i) {
      StageTimes t;
      t.iteration = r.Get<int32_t>();
      for (double* s : {&t.encoder_s, &t.kernels_s, &t.cv_s, &t.embedding_s, &t.dual_s,
                        &t.policy_s, &t.evaluate_s, &t.collect_s})
        *s = r.Get<double>();
      if (version >= 3) {
        t.cv_evaluations = r.Get<int32_t>();
        t.policy_evaluations = r.Get<int32_t>();
      }
      loaded.times.push_back(t);
    }
    loaded.encoder_file = r.GetString();
    if (version >= 3) {
      loaded.cv_theta = GetVector(r);
      loaded.policy_theta = GetVector(r);
    }
    if (!r.AtEnd()) throw std::runtime_error("trailing bytes");
    *state = std::move(loaded);
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
}

}  // namespace srl::runtime
