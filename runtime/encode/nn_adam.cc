#include "runtime/encode/nn_adam.h"

#include <cmath>

namespace srl::runtime::encode {

template <typename S>
Adam<S>::Adam(Eigen::Index parameter_count, const AdamOptions& options)
    : options_(options),
      first_(Vec<S>::Zero(parameter_count)),
      second_(Vec<S>::Zero(parameter_count)) {}

template <typename S>
void Adam<S>::Step(const Vec<S>& gradient, Vec<S>& params) {
  ++steps_;
  const S beta1 = static_cast<S>(options_.beta1);
  const S beta2 = static_cast<S>(options_.beta2);
  first_ = beta1 * first_ + (S(1) - beta1) * gradient;
  second_ = beta2 * second_ + (S(1) - beta2) * gradient.cwiseAbs2();
  // Bias corrections folded into the step size and epsilon (Kingma & Ba, end of section 2).
  const double correction1 = 1.0 - std::pow(options_.beta1, static_cast<double>(steps_));
  const double correction2 = 1.0 - std::pow(options_.beta2, static_cast<double>(steps_));
  const S step = static_cast<S>(options_.learning_rate * std::sqrt(correction2) / correction1);
  const S epsilon = static_cast<S>(options_.epsilon * std::sqrt(correction2));
  params.array() -= step * first_.array() / (second_.array().sqrt() + epsilon);
}

template class Adam<float>;
template class Adam<double>;

}  // namespace srl::runtime::encode
