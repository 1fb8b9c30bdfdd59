// Version of the imaging library this binary runs with, for run manifests.
#pragma once

#include <string>

namespace srl::runtime {

std::string OpenCvVersion();  // as reported by the linked library

}  // namespace srl::runtime
