#include "runtime/world/library_versions.h"

#include <sundials/sundials_version.h>

#include <LinearMath/btScalar.h>

namespace srl::runtime {

std::string SundialsVersion() {
  char buffer[64] = {};
  if (SUNDIALSGetVersion(buffer, sizeof(buffer)) != 0) return "unknown";
  return buffer;
}

std::string BulletVersion() {
  const int version = btGetVersion();
  std::string text = std::to_string(version / 100) + "." + std::to_string(version % 100);
#ifdef BT_USE_DOUBLE_PRECISION
  text += " (double)";
#else
  text += " (float)";
#endif
  return text;
}

}  // namespace srl::runtime
