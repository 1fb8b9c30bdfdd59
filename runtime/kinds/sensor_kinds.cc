// sensor camera (OpenCV or closed form), sensor state (the true state), sensor tactile_array.
#include "runtime/kinds/kind_tables.h"
#include "runtime/sense/camera.h"
#include "runtime/sense/state_sensor.h"
#include "runtime/sense/tactile_array.h"

namespace srl::runtime::kinds {
namespace {

constexpr double kRenderedPixelS = 4e-9;  // drawing, blurring and resizing one pixel

KindEntry CameraKind() {
  KindEntry e;
  e.keyword = "sensor";
  e.type = "camera";
  e.doc = "Rendered, blurred image of the pendulum plus the difference image.";
  e.fields = KeysOf<CameraConfig>(
      {ReferenceKey("sees", "the pendulum world it renders", {"world:pendulum"})});
  e.world_type = "pendulum";
  e.observation_size = [](const lang::ComponentSpec& sensor) {
    return ReadConfig<CameraConfig>(sensor).observation_size();
  };
  e.make_sensor = [](const lang::ComponentSpec& sensor) {
    const CameraConfig config = ReadConfig<CameraConfig>(sensor);
    ThrowIfInvalid(sensor, config.Validate());
    SensorParts parts;
    parts.image_rows = config.resolution_rows;
    parts.image_cols = config.resolution_cols;
    const int pixels = config.resolution_rows * config.resolution_cols;
    // Raw images: one shared bandwidth per 400-pixel block (docs/algorithms.md 2.3).
    parts.layout.block_sizes =
        config.difference ? std::vector<int>{pixels, pixels} : std::vector<int>{pixels};
    parts.sensor = std::make_unique<Camera>(config);
    return parts;
  };
  e.step_seconds = [](const lang::ComponentSpec& sensor) {
    const CameraConfig config = ReadConfig<CameraConfig>(sensor);
    return kRenderedPixelS * config.supersample * config.supersample * config.resolution_rows *
           config.resolution_cols;
  };
  return e;
}

KindEntry StateKind() {
  KindEntry e;
  e.keyword = "sensor";
  e.type = "state";
  e.doc = "The true state: (cos theta, sin theta, thetadot) for the pendulum.";
  e.fields = KeysOf<StateSensorConfig>({ReferenceKey("sees", "the world it reads", {"world"})});
  e.world_type = "pendulum";
  e.observation_size = [](const lang::ComponentSpec&) { return StateSensor().observation_size(); };
  e.make_sensor = [](const lang::ComponentSpec& sensor) {
    SensorParts parts;
    // One bandwidth for (cos theta, sin theta) makes every Gaussian kernel on them periodic
    // in theta (AngleKernel).
    if (ReadConfig<StateSensorConfig>(sensor).angle_kernel == AngleKernel::kPeriodic) {
      parts.layout.block_sizes = {2, 1};
    }
    parts.sensor = std::make_unique<StateSensor>();
    return parts;
  };
  e.step_seconds = [](const lang::ComponentSpec&) { return 0.0; };
  return e;
}

KindEntry TactileArrayKind() {
  KindEntry e;
  e.keyword = "sensor";
  e.type = "tactile_array";
  e.doc = "Fingertip electrode array: a window of samples of every electrode.";
  e.fields = KeysOf<TactileArrayConfig>(
      {ReferenceKey("sees", "the tactile world it touches", {"world:tactile"})});
  e.world_type = "tactile";
  e.observation_size = [](const lang::ComponentSpec& sensor) {
    return ReadConfig<TactileArrayConfig>(sensor).observation_size();
  };
  e.make_sensor = [](const lang::ComponentSpec& sensor) {
    const TactileArrayConfig config = ReadConfig<TactileArrayConfig>(sensor);
    ThrowIfInvalid(sensor, config.Validate());
    SensorParts parts;
    parts.layout.block_sizes = {config.observation_size()};  // one bandwidth for all
    parts.image_rows = config.samples;                       // a window: samples x electrodes
    parts.image_cols = config.electrodes;
    parts.sensor = std::make_unique<TactileArray>(config);
    return parts;
  };
  e.step_seconds = [](const lang::ComponentSpec&) { return 0.0; };
  return e;
}

}  // namespace

void AddSensorKinds(std::vector<KindEntry>& entries) {
  entries.push_back(CameraKind());
  entries.push_back(StateKind());
  entries.push_back(TactileArrayKind());
}

}  // namespace srl::runtime::kinds
