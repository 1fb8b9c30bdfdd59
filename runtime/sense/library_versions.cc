#include "runtime/sense/library_versions.h"

#include <opencv2/core/utility.hpp>

namespace srl::runtime {

std::string OpenCvVersion() { return cv::getVersionString(); }

}  // namespace srl::runtime
