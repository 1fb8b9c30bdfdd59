#include "runtime/world/pendulum.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "runtime/core/errors.h"
#include "runtime/world/small_nvector.h"

namespace srl::runtime {
namespace {

constexpr const char* kStage = "world.pendulum";

// Constants of the equation of motion, handed to CVODE's callbacks as user data.
struct Dynamics {
  double gravity_torque_nm = 0.0;  // g l m: the peak gravity torque
  double friction_nms = 0.0;
  double inertia_kgm2 = 1.0;  // m l^2 / 3: a uniform rod about its end
  double torque_nm = 0.0;     // executed torque, held over the step
};

Dynamics MakeDynamics(const PendulumConfig& config, double torque_nm) {
  Dynamics d;
  d.gravity_torque_nm = config.gravity_mps2 * config.length_m * config.mass_kg;
  d.friction_nms = config.friction_nms;
  d.inertia_kgm2 = config.mass_kg * config.length_m * config.length_m / 3.0;
  d.torque_nm = torque_nm;
  return d;
}

int RightHandSide(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  const Dynamics& d = *static_cast<const Dynamics*>(user_data);
  const sunrealtype* state = N_VGetArrayPointer(y);
  sunrealtype* rate = N_VGetArrayPointer(ydot);
  rate[0] = state[1];
  rate[1] = (d.gravity_torque_nm * std::sin(state[0]) + d.torque_nm - d.friction_nms * state[1]) /
            d.inertia_kgm2;
  return 0;
}

// d(rate)/d(state): [[0, 1], [g l m cos(theta) / I, -k / I]].
int Jacobian(sunrealtype /*t*/, N_Vector y, N_Vector /*fy*/, SUNMatrix jac, void* user_data,
             N_Vector, N_Vector, N_Vector) {
  const Dynamics& d = *static_cast<const Dynamics*>(user_data);
  const sunrealtype* state = N_VGetArrayPointer(y);
  SM_ELEMENT_D(jac, 0, 0) = 0.0;
  SM_ELEMENT_D(jac, 0, 1) = 1.0;
  SM_ELEMENT_D(jac, 1, 0) = d.gravity_torque_nm * std::cos(state[0]) / d.inertia_kgm2;
  SM_ELEMENT_D(jac, 1, 1) = -d.friction_nms / d.inertia_kgm2;
  return 0;
}

// CVODE memory with its vector and nonlinear solver. Creating one costs several times an
// integration step (see bench/world), so each thread keeps one per method and re-initialises
// it for every control step. CVodeReInit discards all history (order, step size, Jacobian), so
// results do not depend on what the workspace integrated before.
// BDF, the stiff family, solves its implicit equations by Newton with the analytic Jacobian;
// Adams, for non-stiff problems like this one, by fixed-point iteration, which needs neither
// the Jacobian nor a linear solve: it contracts while h |lambda| stays well below 1, and the
// Jacobian's eigenvalues are at most sqrt(3 g / l) = 7.7 rad/s at the default constants
// against steps of at most dt = 0.05 s. (CVODE shrinks the step if an iteration diverges.)
class CvodeWorkspace {
 public:
  explicit CvodeWorkspace(IntegrationMethod method) {
    if (SUNContext_Create(nullptr, &context_) != 0) Fail("SUNContext_Create");
    state_ = N_VNew_Serial(2, context_);
    if (state_ == nullptr) Fail("N_VNew_Serial");
    // Before CVodeInit, so that CVODE's own vectors (clones of this one) share the kernels.
    UseLeanSerialKernels(state_);
    memory_ = CVodeCreate(method == IntegrationMethod::kBdf ? CV_BDF : CV_ADAMS, context_);
    if (memory_ == nullptr) Fail("CVodeCreate");
    CVodeSetErrFile(memory_, nullptr);  // failures are reported as NumericalError instead
    N_VConst(0.0, state_);
    if (CVodeInit(memory_, RightHandSide, 0.0, state_) != CV_SUCCESS) Fail("CVodeInit");
    if (method == IntegrationMethod::kAdams) {
      nonlinear_ = SUNNonlinSol_FixedPoint(state_, 0, context_);
      if (nonlinear_ == nullptr || CVodeSetNonlinearSolver(memory_, nonlinear_) != CV_SUCCESS) {
        Fail("CVodeSetNonlinearSolver");
      }
      return;
    }
    matrix_ = SUNDenseMatrix(2, 2, context_);
    solver_ = SUNLinSol_Dense(state_, matrix_, context_);
    if (matrix_ == nullptr || solver_ == nullptr ||
        CVodeSetLinearSolver(memory_, solver_, matrix_) != CV_SUCCESS ||
        CVodeSetJacFn(memory_, Jacobian) != CV_SUCCESS) {
      Fail("CVodeSetLinearSolver");
    }
  }
  CvodeWorkspace(const CvodeWorkspace&) = delete;
  CvodeWorkspace& operator=(const CvodeWorkspace&) = delete;
  ~CvodeWorkspace() {
    if (memory_ != nullptr) CVodeFree(&memory_);
    if (nonlinear_ != nullptr) SUNNonlinSolFree(nonlinear_);
    if (solver_ != nullptr) SUNLinSolFree(solver_);
    if (matrix_ != nullptr) SUNMatDestroy(matrix_);
    if (state_ != nullptr) N_VDestroy(state_);
    if (context_ != nullptr) SUNContext_Free(&context_);
  }

  void* memory() const { return memory_; }
  N_Vector state() const { return state_; }

 private:
  [[noreturn]] static void Fail(const char* what) {
    throw NumericalError(kStage, std::string("could not set up CVODE (") + what + ")");
  }

  SUNContext context_ = nullptr;
  N_Vector state_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  SUNNonlinearSolver nonlinear_ = nullptr;
  void* memory_ = nullptr;
};

CvodeWorkspace& ThreadWorkspace(IntegrationMethod method) {
  thread_local std::array<std::unique_ptr<CvodeWorkspace>, 2> workspaces;
  std::unique_ptr<CvodeWorkspace>& slot = workspaces[method == IntegrationMethod::kBdf ? 0 : 1];
  if (!slot) slot = std::make_unique<CvodeWorkspace>(method);
  return *slot;
}

std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string text = name != nullptr ? name : std::to_string(flag);
  std::free(name);
  return text;
}

std::string DescribeStep(const Eigen::Ref<const Eigen::VectorXd>& state, double torque_nm,
                         double duration_s) {
  std::ostringstream text;
  text.precision(17);
  text << "from state (theta, thetadot) = (" << state[0] << " rad, " << state[1]
       << " rad/s) under torque " << torque_nm << " N*m over " << duration_s << " s";
  return text.str();
}

}  // namespace

Pendulum::Pendulum(const PendulumConfig& config) : config_(config) {
  const std::vector<std::string> problems = config_.Validate();
  if (!problems.empty()) {
    std::string message = "pendulum configuration:";
    for (const std::string& problem : problems) message += " " + problem + ";";
    throw std::invalid_argument(message);
  }
}

Eigen::VectorXd Pendulum::action_limit() const {
  return Eigen::VectorXd::Constant(1, config_.max_torque_nm);
}

double Pendulum::GoalDistance(const Eigen::Ref<const Eigen::VectorXd>& state) const {
  if (state.size() != 2) {
    throw std::invalid_argument("pendulum: GoalDistance needs a state of 2 values, got " +
                                std::to_string(state.size()));
  }
  return std::abs(WrapAngle(state[0], AngleWrap::kSymmetric));
}

Eigen::VectorXd Pendulum::SampleInitialState(Rng& rng) const {
  double theta = 0.0;
  switch (config_.start) {
    case PendulumStart::kHanging:
      theta = Normal(rng, std::numbers::pi, config_.start_angle_std_rad);
      break;
    case PendulumStart::kUpright:
      theta = Normal(rng, 0.0, config_.start_angle_std_rad);
      break;
    case PendulumStart::kUniform:
      theta = UniformReal(rng, -std::numbers::pi, std::numbers::pi);
      break;
  }
  return Eigen::Vector2d(theta, 0.0);
}

double Pendulum::Reward(const Eigen::Ref<const Eigen::VectorXd>& state,
                        double clipped_action) const {
  const double angle = WrapAngle(state[0], config_.wrap);
  return -config_.angle_weight * angle * angle - config_.velocity_weight * state[1] * state[1] -
         config_.action_weight * clipped_action * clipped_action;
}

Eigen::Vector2d Pendulum::Derivative(const Eigen::Ref<const Eigen::VectorXd>& state,
                                     double torque_nm) const {
  const Dynamics d = MakeDynamics(config_, torque_nm);
  return {state[1],
          (d.gravity_torque_nm * std::sin(state[0]) + torque_nm - d.friction_nms * state[1]) /
              d.inertia_kgm2};
}

double Pendulum::Energy(const Eigen::Ref<const Eigen::VectorXd>& state) const {
  const Dynamics d = MakeDynamics(config_, 0.0);
  return 0.5 * d.inertia_kgm2 * state[1] * state[1] + d.gravity_torque_nm * std::cos(state[0]);
}

Eigen::Vector2d Pendulum::Integrate(const Eigen::Ref<const Eigen::VectorXd>& state,
                                    double torque_nm, double duration_s) const {
  if (state.size() != 2) {
    throw std::invalid_argument("pendulum: state has " + std::to_string(state.size()) +
                                " values, expected 2");
  }
  if (!state.allFinite() || !std::isfinite(torque_nm) || !std::isfinite(duration_s)) {
    throw NumericalError(kStage, "non-finite input " + DescribeStep(state, torque_nm, duration_s));
  }
  if (duration_s < 0.0) throw std::invalid_argument("pendulum: negative duration");
  if (duration_s == 0.0) return state;
  Dynamics dynamics = MakeDynamics(config_, torque_nm);
  CvodeWorkspace& workspace = ThreadWorkspace(config_.method);
  void* memory = workspace.memory();
  N_Vector y = workspace.state();
  sunrealtype* values = N_VGetArrayPointer(y);
  values[0] = state[0];
  values[1] = state[1];
  // A fresh start at each control step: the torque jumps between steps, and a multistep
  // method carried across the jump would need its error test to fail its way down.
  int flag = CVodeReInit(memory, 0.0, y);
  if (flag == CV_SUCCESS) flag = CVodeSStolerances(memory, config_.rtol, config_.atol);
  if (flag == CV_SUCCESS) flag = CVodeSetUserData(memory, &dynamics);
  if (flag == CV_SUCCESS) flag = CVodeSetMaxNumSteps(memory, config_.max_solver_steps);
  if (flag == CV_SUCCESS) flag = CVodeSetStopTime(memory, duration_s);
  sunrealtype reached = 0.0;
  if (flag == CV_SUCCESS) flag = CVode(memory, duration_s, y, &reached, CV_NORMAL);
  if (flag < 0) {
    throw NumericalError(kStage, "CVODE failed (" + FlagName(flag) +
                                     ") at t = " + std::to_string(reached) + " s integrating " +
                                     DescribeStep(state, torque_nm, duration_s));
  }
  const Eigen::Vector2d next(values[0], values[1]);
  if (!next.allFinite()) {
    throw NumericalError(
        kStage, "non-finite result integrating " + DescribeStep(state, torque_nm, duration_s));
  }
  return next;
}

StepResult Pendulum::Step(const Eigen::Ref<const Eigen::VectorXd>& state,
                          const Eigen::Ref<const Eigen::VectorXd>& action, Rng& noise) const {
  if (state.size() != 2 || action.size() != 1) {
    throw std::invalid_argument("pendulum: Step needs a state of 2 and an action of 1 value, got " +
                                std::to_string(state.size()) + " and " +
                                std::to_string(action.size()));
  }
  if (!std::isfinite(action[0])) {
    std::ostringstream text;
    text.precision(17);
    text << "non-finite commanded action " << action[0] << " at state (theta, thetadot) = ("
         << state[0] << " rad, " << state[1] << " rad/s)";
    throw NumericalError(kStage, text.str());
  }
  const double clipped = std::clamp(action[0], -config_.max_torque_nm, config_.max_torque_nm);
  double executed = clipped + Normal(noise, 0.0, config_.control_noise_nm);
  if (config_.clip_noisy_torque) {
    executed = std::clamp(executed, -config_.max_torque_nm, config_.max_torque_nm);
  }
  StepResult result;
  result.reward = Reward(state, clipped);
  result.next_state = Integrate(state, executed, config_.dt_s);
  result.clipped_action = Eigen::VectorXd::Constant(1, clipped);
  result.executed_action = Eigen::VectorXd::Constant(1, executed);
  return result;
}

}  // namespace srl::runtime
