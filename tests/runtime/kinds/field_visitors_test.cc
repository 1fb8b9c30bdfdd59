#include "runtime/kinds/field_visitors.h"

#include <gtest/gtest.h>

#include <set>

#include "lang/frontend.h"
#include "lang/schema.h"
#include "runtime/learn/npreps.h"
#include "runtime/sense/camera_config.h"
#include "runtime/sense/tactile_array.h"
#include "runtime/world/pendulum_config.h"
#include "runtime/world/tactile_config.h"

namespace srl::runtime::kinds {
namespace {

// Every schema key of a block, except those the run wires itself (references, roll-out
// schedule), must be read by the component's Visit list, and nothing else: the language and
// the C++ defaults cannot drift apart.
std::set<std::string> SchemaKeys(const lang::ComponentSpec& spec,
                                 const std::set<std::string>& wired) {
  std::set<std::string> keys;
  const lang::BlockSchema* schema = lang::FindSchema(spec.keyword, spec.type);
  EXPECT_NE(schema, nullptr) << spec.keyword << " " << spec.type;
  if (schema == nullptr) return keys;
  for (const lang::FieldSchema& field : schema->fields)
    if (!wired.count(field.name)) keys.insert(field.name);
  return keys;
}

template <typename Config>
void ExpectVisitCoversSchema(const lang::ComponentSpec& spec, std::set<std::string> wired) {
  Config config;
  SpecReader reader(spec);
  config.Visit(reader);
  EXPECT_EQ(reader.keys_read(), SchemaKeys(spec, wired)) << spec.keyword << " " << spec.type;
}

class SpecReaderTest : public ::testing::Test {
 protected:
  const lang::RunSpec& Run(const std::string& path) {
    lang::DiagnosticSink sink;
    experiment_ = lang::LoadExperiment(path, {}, sources_, sink);
    EXPECT_TRUE(experiment_) << lang::RenderAll(sink);
    return experiment_->runs.front();
  }
  lang::SourceSet sources_;
  std::optional<lang::CheckedExperiment> experiment_;
};

TEST_F(SpecReaderTest, PendulumCameraAndLearnerReadExactlyTheirSchemaKeys) {
  const lang::RunSpec& run = Run("experiments/tiny/vae.srl");
  ExpectVisitCoversSchema<PendulumConfig>(run.Only("world"), {});
  const lang::ComponentSpec* camera = run.Find("camera");
  ASSERT_NE(camera, nullptr);
  ExpectVisitCoversSchema<CameraConfig>(*camera, {"sees"});
  ExpectVisitCoversSchema<learn::NpRepsConfig>(run.Only("learner"), {"features"});
}

TEST_F(SpecReaderTest, TactileWorldAndSensorReadExactlyTheirSchemaKeys) {
  const lang::RunSpec& run = Run("experiments/tiny/tactile.srl");
  ExpectVisitCoversSchema<TactileConfig>(run.Only("world"), {});
  const lang::ComponentSpec* sensor = nullptr;
  for (const lang::ComponentSpec& c : run.components)
    if (c.type == "tactile_array") sensor = &c;
  ASSERT_NE(sensor, nullptr);
  ExpectVisitCoversSchema<TactileArrayConfig>(*sensor, {"sees"});
}

TEST_F(SpecReaderTest, ValuesArriveInSiUnits) {
  const lang::RunSpec& run = Run("experiments/tiny/vae.srl");
  const PendulumConfig pendulum = ReadConfig<PendulumConfig>(run.Only("world"));
  EXPECT_DOUBLE_EQ(pendulum.dt_s, 0.05);  // written as 50 ms
  EXPECT_DOUBLE_EQ(pendulum.length_m, 0.5);
  EXPECT_EQ(pendulum.start, PendulumStart::kHanging);
  const CameraConfig camera = ReadConfig<CameraConfig>(*run.Find("camera"));
  EXPECT_EQ(camera.resolution_rows, 8);  // experiments/tiny/vae.srl: 8 x 8
  EXPECT_EQ(camera.resolution_cols, 8);
  EXPECT_DOUBLE_EQ(camera.blur_fraction, 0.2);  // written as 20 %
  EXPECT_EQ(camera.renderer, CameraRenderer::kAnalytic);
}

}  // namespace
}  // namespace srl::runtime::kinds
