// Versions of the optimisation libraries this binary was built with, for run manifests.
#pragma once

#include <string>

namespace srl::runtime {

std::string IpoptVersion();
std::string EigenVersion();

}  // namespace srl::runtime
