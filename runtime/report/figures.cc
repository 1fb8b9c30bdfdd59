#include "runtime/report/figures.h"

#include <stdexcept>

namespace srl::runtime {

void WriteLineChart(const LineChart&, const std::string&) {
  throw std::logic_error("WriteLineChart: not implemented yet");
}
CurveSeries SeriesFromRuns(const std::string&, const std::vector<std::vector<IterationRecord>>&) {
  throw std::logic_error("SeriesFromRuns: not implemented yet");
}
CurveSeries MeanPolicySeriesFromRuns(const std::string&,
                                     const std::vector<std::vector<IterationRecord>>&) {
  throw std::logic_error("MeanPolicySeriesFromRuns: not implemented yet");
}
void WriteLatentScatter(const LatentScatter&, const std::string&) {
  throw std::logic_error("WriteLatentScatter: not implemented yet");
}
void WriteLatentScatters(const std::vector<LatentScatter>&, const std::string&) {
  throw std::logic_error("WriteLatentScatters: not implemented yet");
}
void WriteReconstructionGrid(const std::vector<Image>&, const std::vector<Image>&,
                             const std::string&, const ReconstructionGridOptions&) {
  throw std::logic_error("WriteReconstructionGrid: not implemented yet");
}
void WriteReconstructionGrid(const Eigen::MatrixXd&, const Eigen::MatrixXd&, int, int,
                             const std::string&, const ReconstructionGridOptions&) {
  throw std::logic_error("WriteReconstructionGrid: not implemented yet");
}

}  // namespace srl::runtime
