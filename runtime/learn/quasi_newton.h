// A small deterministic box-constrained BFGS minimiser with a projected backtracking (Armijo)
// line search, for smooth objectives of a few parameters that come with their gradient.
#pragma once

#include <Eigen/Core>
#include <functional>

namespace srl::runtime::learn {

/// Returns f(x) and writes df/dx into *gradient (x.size() entries). A non-finite value marks a
/// point the line search must step back from; its gradient is then not read.
using ValueAndGradientFunction =
    std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* gradient)>;

struct QuasiNewtonOptions {
  /// Value-and-gradient evaluations at most, line-search trials included.
  int max_evaluations = 150;
  /// Stop when the projected gradient's max-norm is below
  /// gradient_tolerance * max(1, |f|).
  double gradient_tolerance = 1e-6;
  /// Stop when an accepted step lowers f by less than value_tolerance * max(1, |f|).
  double value_tolerance = 1e-10;
  /// Max-norm of the first trial step (along the projected steepest descent): the first
  /// iteration has no curvature yet to scale it.
  double initial_step = 0.5;
  /// Armijo's sufficient-decrease constant c1.
  double armijo = 1e-4;
};

enum class QuasiNewtonStop {
  kGradient,        ///< projected gradient below tolerance
  kValueChange,     ///< last accepted step changed f by less than the tolerance
  kEvaluations,     ///< the budget ran out
  kLineSearch,      ///< no step along steepest descent decreased f: at the rounding floor
  kNonFiniteStart,  ///< f(start) was not finite
};

struct QuasiNewtonResult {
  Eigen::VectorXd point;
  double value = 0.0;
  /// Max-norm of the projected gradient at `point`.
  double projected_gradient = 0.0;
  int evaluations = 0;
  int iterations = 0;
  QuasiNewtonStop stop = QuasiNewtonStop::kEvaluations;
};

/// Minimises f over the box lower <= x <= upper (entries may be +-infinity) from `start`,
/// projected into the box. Every iterate stays in the box; `point` is the best one visited.
QuasiNewtonResult MinimiseQuasiNewton(const ValueAndGradientFunction& f,
                                      const Eigen::VectorXd& start, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper,
                                      const QuasiNewtonOptions& options = {});

}  // namespace srl::runtime::learn
