#include "runtime/world/small_nvector.h"

#include <cvode/cvode.h>
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace srl::runtime {
namespace {

// Equal as bit patterns (so -0 != +0, and a NaN equals the same NaN).
void ExpectSameBits(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::bit_cast<uint64_t>(a[i]), std::bit_cast<uint64_t>(b[i]))
        << "element " << i << ": " << a[i] << " vs " << b[i];
  }
}

class Context {
 public:
  Context() { SUNContext_Create(nullptr, &context_); }
  ~Context() { SUNContext_Free(&context_); }
  SUNContext get() const { return context_; }

 private:
  SUNContext context_ = nullptr;
};

// Vectors of one length, filled with awkward values; `lean` selects the kernels.
struct Vectors {
  Vectors(SUNContext context, bool lean, const std::vector<double>& xv,
          const std::vector<double>& yv) {
    const auto n = static_cast<sunindextype>(xv.size());
    x = N_VNew_Serial(n, context);
    if (lean) UseLeanSerialKernels(x);
    y = N_VClone(x);
    z = N_VClone(x);
    for (sunindextype i = 0; i < n; ++i) {
      NV_Ith_S(x, i) = xv[i];
      NV_Ith_S(y, i) = yv[i];
    }
  }
  ~Vectors() {
    N_VDestroy(x);
    N_VDestroy(y);
    N_VDestroy(z);
  }
  std::vector<double> Z() const { return {NV_DATA_S(z), NV_DATA_S(z) + NV_LENGTH_S(z)}; }
  N_Vector x, y, z;
};

// Every kernel on the same inputs, lean and stock.
void CompareKernels(const std::vector<double>& xv, const std::vector<double>& yv) {
  const Context context;
  Vectors stock(context.get(), false, xv, yv);
  Vectors lean(context.get(), true, xv, yv);
  auto both = [&](auto&& operation) {
    operation(stock);
    operation(lean);
    ExpectSameBits(lean.Z(), stock.Z());
  };
  // Every special case of the library's linear sum, and in-place use.
  const std::array<double, 8> coefficients = {1.0, -1.0, 0.0, 0.5, -0.5, 3.0, 1e-7, -2.5};
  for (const double a : coefficients) {
    for (const double b : coefficients) {
      SCOPED_TRACE(testing::Message() << "a = " << a << ", b = " << b);
      both([&](Vectors& v) { N_VLinearSum(a, v.x, b, v.y, v.z); });
      both([&](Vectors& v) {
        N_VScale(1.0, v.y, v.z);
        N_VLinearSum(a, v.x, b, v.z, v.z);
      });
      both([&](Vectors& v) {
        N_VScale(1.0, v.x, v.z);
        N_VLinearSum(a, v.z, b, v.y, v.z);
      });
    }
  }
  for (const double c : coefficients) {
    both([&](Vectors& v) { N_VScale(c, v.x, v.z); });
    both([&](Vectors& v) { N_VConst(c, v.z); });
    both([&](Vectors& v) { N_VAddConst(v.x, c, v.z); });
  }
  both([&](Vectors& v) { N_VProd(v.x, v.y, v.z); });
  both([&](Vectors& v) { N_VDiv(v.x, v.y, v.z); });
  both([&](Vectors& v) { N_VAbs(v.x, v.z); });
  both([&](Vectors& v) { N_VInv(v.x, v.z); });
  both([&](Vectors& v) {
    N_VConst(N_VMaxNorm(v.x), v.z);
    NV_Ith_S(v.z, 0) = N_VWrmsNorm(v.y, v.y);
    NV_Ith_S(v.z, 1) = N_VWrmsNorm(v.x, v.y);
  });
}

TEST(SmallNVectorTest, KernelsRoundLikeTheLibrary) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> xv = {0.1, -3.7e-9, 0.0, -0.0, 1e300, 7.25, -inf, 1e-310};
  const std::vector<double> yv = {0.3, 2.9e-9, -0.0, -0.0, 1e300, -7.25, 2.0, 3e-310};
  {
    SCOPED_TRACE("length 8");
    CompareKernels(xv, yv);
  }
  for (size_t i = 0; i + 1 < xv.size(); ++i) {  // the pendulum's length
    SCOPED_TRACE(testing::Message() << "length 2 from " << i);
    CompareKernels({xv[i], xv[i + 1]}, {yv[i], yv[i + 1]});
  }
}

TEST(SmallNVectorTest, ClonesInheritTheKernels) {
  const Context context;
  N_Vector v = N_VNew_Serial(2, context.get());
  UseLeanSerialKernels(v);
  N_Vector clone = N_VClone(v);
  EXPECT_EQ(clone->ops->nvlinearsum, v->ops->nvlinearsum);
  EXPECT_EQ(clone->ops->nvwrmsnorm, v->ops->nvwrmsnorm);
  N_VDestroy(clone);
  N_VDestroy(v);
  EXPECT_THROW(UseLeanSerialKernels(nullptr), std::invalid_argument);
}

// A pendulum with torque, as in runtime/world/pendulum.cc.
int Rhs(sunrealtype, N_Vector y, N_Vector ydot, void*) {
  NV_Ith_S(ydot, 0) = NV_Ith_S(y, 1);
  NV_Ith_S(ydot, 1) = (49.05 * std::sin(NV_Ith_S(y, 0)) + 12.5 - 0.25 * NV_Ith_S(y, 1)) / 0.8333;
  return 0;
}

int Jac(sunrealtype, N_Vector y, N_Vector, SUNMatrix jac, void*, N_Vector, N_Vector, N_Vector) {
  SM_ELEMENT_D(jac, 0, 0) = 0.0;
  SM_ELEMENT_D(jac, 0, 1) = 1.0;
  SM_ELEMENT_D(jac, 1, 0) = 49.05 * std::cos(NV_Ith_S(y, 0)) / 0.8333;
  SM_ELEMENT_D(jac, 1, 1) = -0.25 / 0.8333;
  return 0;
}

// The state after 0.05 s from each of several starts, and CVODE's step count.
std::vector<double> Integrate(bool lean, int method) {
  const Context context;
  N_Vector y = N_VNew_Serial(2, context.get());
  if (lean) UseLeanSerialKernels(y);
  N_VConst(0.0, y);
  void* memory = CVodeCreate(method, context.get());
  CVodeInit(memory, Rhs, 0.0, y);
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear = nullptr;
  SUNNonlinearSolver nonlinear = nullptr;
  if (method == CV_BDF) {
    matrix = SUNDenseMatrix(2, 2, context.get());
    linear = SUNLinSol_Dense(y, matrix, context.get());
    CVodeSetLinearSolver(memory, linear, matrix);
    CVodeSetJacFn(memory, Jac);
  } else {
    nonlinear = SUNNonlinSol_FixedPoint(y, 0, context.get());
    CVodeSetNonlinearSolver(memory, nonlinear);
  }
  std::vector<double> out;
  for (const double theta : {3.0, 0.2, -1.0, 6.5}) {
    NV_Ith_S(y, 0) = theta;
    NV_Ith_S(y, 1) = 2.0 - theta;
    CVodeReInit(memory, 0.0, y);
    CVodeSStolerances(memory, 1e-8, 1e-10);
    CVodeSetStopTime(memory, 0.05);
    sunrealtype reached = 0.0;
    EXPECT_GE(CVode(memory, 0.05, y, &reached, CV_NORMAL), CV_SUCCESS);
    EXPECT_EQ(reached, 0.05);
    long steps = 0;
    CVodeGetNumSteps(memory, &steps);
    out.insert(out.end(), {NV_Ith_S(y, 0), NV_Ith_S(y, 1), static_cast<double>(steps)});
  }
  CVodeFree(&memory);
  if (nonlinear != nullptr) SUNNonlinSolFree(nonlinear);
  if (linear != nullptr) SUNLinSolFree(linear);
  if (matrix != nullptr) SUNMatDestroy(matrix);
  N_VDestroy(y);
  return out;
}

TEST(SmallNVectorTest, IntegrationIsBitIdenticalWithLeanKernels) {
  for (const int method : {CV_BDF, CV_ADAMS}) {
    SCOPED_TRACE(method == CV_BDF ? "bdf" : "adams");
    ExpectSameBits(Integrate(true, method), Integrate(false, method));
  }
}

}  // namespace
}  // namespace srl::runtime
