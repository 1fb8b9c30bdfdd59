#include "runtime/learn/nelder_mead.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace srl::runtime::learn {
namespace {

// Standard coefficients: reflection, expansion, contraction, shrink.
constexpr double kReflect = 1.0;
constexpr double kExpand = 2.0;
constexpr double kContract = 0.5;
constexpr double kShrink = 0.5;

struct Simplex {
  std::vector<Eigen::VectorXd> points;
  std::vector<double> values;

  void Sort() {
    std::vector<size_t> order(points.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return values[a] < values[b]; });
    std::vector<Eigen::VectorXd> p;
    std::vector<double> v;
    for (size_t i : order) {
      p.push_back(points[i]);
      v.push_back(values[i]);
    }
    points = std::move(p);
    values = std::move(v);
  }
  double Diameter() const {
    double d = 0.0;
    for (size_t i = 1; i < points.size(); ++i) {
      d = std::max(d, (points[i] - points[0]).lpNorm<Eigen::Infinity>());
    }
    return d;
  }
};

}  // namespace

NelderMeadResult MinimiseNelderMead(const std::function<double(const Eigen::VectorXd&)>& objective,
                                    const Eigen::VectorXd& start,
                                    const NelderMeadOptions& options) {
  int evaluations = 0;
  auto eval = [&](const Eigen::VectorXd& x) {
    ++evaluations;
    const double v = objective(x);
    return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
  };
  const Eigen::Index dim = start.size();
  Simplex s;
  s.points.push_back(start);
  s.values.push_back(eval(start));
  for (Eigen::Index k = 0; k < dim && evaluations < options.max_evaluations; ++k) {
    Eigen::VectorXd x = start;
    x[k] += options.initial_step;
    s.points.push_back(x);
    s.values.push_back(eval(x));
  }
  if (static_cast<Eigen::Index>(s.points.size()) < dim + 1) {
    s.Sort();
    return {s.points[0], s.values[0], evaluations};
  }
  while (evaluations < options.max_evaluations) {
    s.Sort();
    const double value_scale = std::max(1.0, std::abs(s.values.front()));
    if (s.values.back() - s.values.front() <= options.value_tolerance * value_scale &&
        s.Diameter() <= options.point_tolerance) {
      break;
    }
    Eigen::VectorXd centroid = Eigen::VectorXd::Zero(dim);
    for (Eigen::Index i = 0; i < dim; ++i) centroid += s.points[i];
    centroid /= static_cast<double>(dim);
    const Eigen::VectorXd& worst = s.points[dim];
    const Eigen::VectorXd reflected = centroid + kReflect * (centroid - worst);
    const double f_reflected = eval(reflected);
    if (f_reflected < s.values[0]) {
      if (evaluations >= options.max_evaluations) {
        s.points[dim] = reflected;
        s.values[dim] = f_reflected;
        break;
      }
      const Eigen::VectorXd expanded = centroid + kExpand * (reflected - centroid);
      const double f_expanded = eval(expanded);
      const bool take_expanded = f_expanded < f_reflected;
      s.points[dim] = take_expanded ? expanded : reflected;
      s.values[dim] = take_expanded ? f_expanded : f_reflected;
    } else if (f_reflected < s.values[dim - 1]) {
      s.points[dim] = reflected;
      s.values[dim] = f_reflected;
    } else {
      const bool outside = f_reflected < s.values[dim];
      const Eigen::VectorXd contracted =
          outside ? Eigen::VectorXd(centroid + kContract * (reflected - centroid))
                  : Eigen::VectorXd(centroid + kContract * (worst - centroid));
      if (evaluations >= options.max_evaluations) break;
      const double f_contracted = eval(contracted);
      if (f_contracted < std::min(f_reflected, s.values[dim])) {
        s.points[dim] = contracted;
        s.values[dim] = f_contracted;
      } else {
        for (Eigen::Index i = 1; i <= dim && evaluations < options.max_evaluations; ++i) {
          s.points[i] = s.points[0] + kShrink * (s.points[i] - s.points[0]);
          s.values[i] = eval(s.points[i]);
        }
      }
    }
  }
  s.Sort();
  return {s.points[0], s.values[0], evaluations};
}

}  // namespace srl::runtime::learn
