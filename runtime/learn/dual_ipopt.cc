// Ipopt TNLP adapter of the NP-REPS dual: n_vars = 1 + m (eta, alpha), no constraints,
// dense lower-triangle Hessian or Ipopt's limited-memory approximation.
#include "runtime/learn/dual_ipopt.h"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <cmath>
#include <mutex>

namespace srl::runtime::learn::internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

std::string StatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status_" + std::to_string(static_cast<int>(status));
}

class DualTnlp : public Ipopt::TNLP {
 public:
  // With log_eta the first variable is t = log eta: eta spans orders of magnitude between a
  // window's start and its optimum, and a box on t keeps the barrier term away from eta's scale.
  DualTnlp(const DualProblem& problem, double eta_start, const Eigen::VectorXd& alpha_start,
           double eta_min, double eta_max, bool exact_hessian, bool log_eta)
      : problem_(problem),
        m_(static_cast<Index>(problem.bellman.cols())),
        eta_start_(eta_start),
        alpha_start_(alpha_start),
        eta_min_(eta_min),
        eta_max_(eta_max),
        exact_hessian_(exact_hessian),
        log_eta_(log_eta) {
    result_eta_ = eta_start;
    result_alpha_ = alpha_start;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 1 + m_;
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = exact_hessian_ ? n * (n + 1) / 2 : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    x_l[0] = log_eta_ ? std::log(eta_min_) : eta_min_;
    x_u[0] = log_eta_ ? std::log(eta_max_) : eta_max_;
    for (Index k = 1; k < n; ++k) {
      x_l[k] = -2e19;  // Ipopt's default nlp_lower_bound_inf is -1e19
      x_u[k] = 2e19;
    }
    return true;
  }

  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    x[0] = log_eta_ ? std::log(eta_start_) : eta_start_;
    for (Index k = 1; k < n; ++k) x[k] = alpha_start_[k - 1];
    return true;
  }

  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override {
    if (!Update(n, x, new_x)) return false;
    obj_value = cached_.value;
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    if (!Update(n, x, new_x)) return false;
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = cached_.gradient;
    return cached_.gradient.allFinite();
  }

  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override {
    return true;
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* i_row, Index* j_col, Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (Index i = 0; i < n; ++i) {
        for (Index j = 0; j <= i; ++j, ++k) {
          i_row[k] = i;
          j_col[k] = j;
        }
      }
      return true;
    }
    const Eigen::Map<const Eigen::VectorXd> point(x, n);
    const double eta = Eta(point[0]);
    DualEvaluation full = EvaluateDual(problem_, eta, point.tail(n - 1), true);
    if (log_eta_) {
      // d/dt = eta d/deta: H_tt = eta^2 g_ee + eta g_e, H_tj = eta g_ej.
      full.hessian(0, 0) = eta * eta * full.hessian(0, 0) + eta * full.gradient[0];
      full.hessian.col(0).tail(n - 1) *= eta;
    }
    Index k = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j, ++k) values[k] = obj_factor * full.hessian(i, j);
    }
    return full.hessian.allFinite();
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (x == nullptr) return;
    result_eta_ = Eta(x[0]);
    result_alpha_ = Eigen::Map<const Eigen::VectorXd>(x + 1, n - 1);
  }

  double result_eta() const { return result_eta_; }
  const Eigen::VectorXd& result_alpha() const { return result_alpha_; }

 private:
  double Eta(double x0) const { return log_eta_ ? std::exp(x0) : x0; }

  bool Update(Index n, const Number* x, bool new_x) {
    if (!new_x && has_cache_) return true;
    const Eigen::Map<const Eigen::VectorXd> point(x, n);
    const double eta = Eta(point[0]);
    if (!(eta > 0.0)) return false;
    cached_ = EvaluateDual(problem_, eta, point.tail(n - 1), false);
    if (log_eta_) cached_.gradient[0] *= eta;
    has_cache_ = true;
    return true;
  }

  const DualProblem& problem_;
  Index m_;
  double eta_start_;
  Eigen::VectorXd alpha_start_;
  double eta_min_, eta_max_;
  bool exact_hessian_;
  bool log_eta_;
  DualEvaluation cached_;
  bool has_cache_ = false;
  double result_eta_;
  Eigen::VectorXd result_alpha_;
};

// Ipopt 3.11 with MUMPS is not thread-safe: serialise every solve in this process.
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

IpoptDualOutcome RunIpoptDual(const DualProblem& problem, double eta_start,
                              const Eigen::VectorXd& alpha_start, double eta_min, double eta_max,
                              const DualSolverOptions& options) {
  const bool exact = options.hessian == HessianMode::kExact;
  Ipopt::SmartPtr<DualTnlp> nlp = new DualTnlp(problem, eta_start, alpha_start, eta_min, eta_max,
                                               exact, options.log_eta);
  std::lock_guard<std::mutex> lock(IpoptMutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetStringValue("hessian_approximation", exact ? "exact" : "limited-memory");
  IpoptDualOutcome out;
  Ipopt::ApplicationReturnStatus status = app->Initialize("");
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
  out.status = StatusName(status);
  out.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  if (Ipopt::IsValid(app->Statistics())) out.iterations = app->Statistics()->IterationCount();
  out.eta = nlp->result_eta();
  out.alpha = nlp->result_alpha();
  return out;
}

}  // namespace srl::runtime::learn::internal
