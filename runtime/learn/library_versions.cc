#include "runtime/learn/library_versions.h"

#include <coin/IpoptConfig.h>

#include <Eigen/Core>

namespace srl::runtime {

std::string IpoptVersion() { return IPOPT_VERSION; }

std::string EigenVersion() {
  return std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION);
}

}  // namespace srl::runtime
