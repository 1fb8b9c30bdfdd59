#include "runtime/core/component.h"

namespace srl::runtime {

std::string_view ToString(EndReason reason) {
  switch (reason) {
    case EndReason::kNone:
      return "none";
    case EndReason::kReset:
      return "reset";
    case EndReason::kStepLimit:
      return "step_limit";
  }
  return "unknown";
}

}  // namespace srl::runtime
