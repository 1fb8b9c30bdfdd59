#include "runtime/world/small_nvector.h"

#include <nvector/nvector_serial.h>

#include <cmath>
#include <stdexcept>

// Compiled with -ffp-contract=off (runtime/world/CMakeLists.txt): a fused multiply-add would
// round a*x + b*y differently from the library's kernels.

namespace srl::runtime {
namespace {

sunindextype Length(N_Vector v) { return NV_LENGTH_S(v); }
sunrealtype* Data(N_Vector v) { return NV_DATA_S(v); }

// z = a x + b y. The library computes a x + b y except for a == b and a == -b (one multiply
// of the sum or difference) once a, b = +-1 are handled; with a, b = +-1 the general form
// rounds the same, so only those two cases need their own loops.
void LinearSum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const sunindextype n = Length(z);
  const sunrealtype* xd = Data(x);
  const sunrealtype* yd = Data(y);
  sunrealtype* zd = Data(z);
  const bool unit = (a == 1.0 || a == -1.0) || (b == 1.0 || b == -1.0);
  if (n == 2) {  // the pendulum's size: all loads before the stores, as z may alias x or y
    const sunrealtype x0 = xd[0], x1 = xd[1], y0 = yd[0], y1 = yd[1];
    if (!unit && a == b) {
      zd[0] = a * (x0 + y0);
      zd[1] = a * (x1 + y1);
    } else if (!unit && a == -b) {
      zd[0] = a * (x0 - y0);
      zd[1] = a * (x1 - y1);
    } else {
      zd[0] = a * x0 + b * y0;
      zd[1] = a * x1 + b * y1;
    }
    return;
  }
  if (!unit && a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (!unit && a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void Const(sunrealtype c, N_Vector z) {
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0, n = Length(z); i < n; ++i) zd[i] = c;
}

void Scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0, n = Length(z); i < n; ++i) zd[i] = c * xd[i];
}

void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype* xd = Data(x);
  const sunrealtype* yd = Data(y);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0, n = Length(z); i < n; ++i) zd[i] = xd[i] * yd[i];
}

void Div(N_Vector x, N_Vector y, N_Vector z) {
  const sunrealtype* xd = Data(x);
  const sunrealtype* yd = Data(y);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0, n = Length(z); i < n; ++i) zd[i] = xd[i] / yd[i];
}

void Abs(N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0, n = Length(z); i < n; ++i) zd[i] = std::abs(xd[i]);
}

void Inv(N_Vector x, N_Vector z) {
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0, n = Length(z); i < n; ++i) zd[i] = 1.0 / xd[i];
}

void AddConst(N_Vector x, sunrealtype b, N_Vector z) {
  const sunrealtype* xd = Data(x);
  sunrealtype* zd = Data(z);
  for (sunindextype i = 0, n = Length(z); i < n; ++i) zd[i] = xd[i] + b;
}

// sqrt(sum_i (x_i w_i)^2 / n), summed in index order like the library.
sunrealtype WrmsNorm(N_Vector x, N_Vector w) {
  const sunrealtype* xd = Data(x);
  const sunrealtype* wd = Data(w);
  const sunindextype n = Length(x);
  if (n == 2) {
    const sunrealtype p0 = xd[0] * wd[0], p1 = xd[1] * wd[1];
    return std::sqrt((0.0 + p0 * p0 + p1 * p1) * 0.5);  // / 2 and * 0.5 are both exact
  }
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const sunrealtype p = xd[i] * wd[i];
    sum += p * p;
  }
  return std::sqrt(sum / static_cast<sunrealtype>(n));
}

sunrealtype MaxNorm(N_Vector x) {
  const sunrealtype* xd = Data(x);
  sunrealtype max = 0.0;
  for (sunindextype i = 0, n = Length(x); i < n; ++i) {
    if (std::abs(xd[i]) > max) max = std::abs(xd[i]);
  }
  return max;
}

}  // namespace

void UseLeanSerialKernels(N_Vector vector) {
  if (vector == nullptr || N_VGetVectorID(vector) != SUNDIALS_NVEC_SERIAL) {
    throw std::invalid_argument("UseLeanSerialKernels: not a serial N_Vector");
  }
  N_Vector_Ops ops = vector->ops;
  ops->nvlinearsum = LinearSum;
  ops->nvconst = Const;
  ops->nvscale = Scale;
  ops->nvprod = Prod;
  ops->nvdiv = Div;
  ops->nvabs = Abs;
  ops->nvinv = Inv;
  ops->nvaddconst = AddConst;
  ops->nvwrmsnorm = WrmsNorm;
  ops->nvmaxnorm = MaxNorm;
}

}  // namespace srl::runtime
