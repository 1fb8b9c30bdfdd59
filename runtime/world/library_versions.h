// Versions of the physics libraries this binary runs with, for run manifests.
#pragma once

#include <string>

namespace srl::runtime {

std::string SundialsVersion();  // as reported by the linked library
std::string BulletVersion();    // e.g. "3.24", double precision build

}  // namespace srl::runtime
