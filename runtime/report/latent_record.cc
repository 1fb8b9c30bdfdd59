#include "runtime/report/latent_record.h"

#include <stdexcept>

namespace srl::runtime {

std::string LatentCsv(const LatentRecord&) {
  throw std::logic_error("LatentCsv: not implemented yet");
}
std::optional<LatentRecord> ParseLatentCsv(const std::string&, std::string*) {
  throw std::logic_error("ParseLatentCsv: not implemented yet");
}
LatentScatter ScatterFromLatent(const std::string&, const LatentRecord&) {
  throw std::logic_error("ScatterFromLatent: not implemented yet");
}

}  // namespace srl::runtime
