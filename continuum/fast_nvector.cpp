#include "continuum/fast_nvector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rheoband::continuum::detail {

namespace {

inline double* data(N_Vector v) { return static_cast<N_VectorContent_Serial>(v->content)->data; }
inline sunindextype size(N_Vector v) {
  return static_cast<N_VectorContent_Serial>(v->content)->length;
}

void linearSum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const sunindextype n = size(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}
void constant(double c, N_Vector z) { std::fill(data(z), data(z) + size(z), c); }
void prod(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}
void div(N_Vector x, N_Vector y, N_Vector z) {
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}
void scale(double c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = c * xd[i];
}
void absolute(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}
void inverse(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}
void addConst(N_Vector x, double b, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] + b;
}
// Reductions with four partial sums: a single running sum is one add latency per element.
double dotProd(N_Vector x, N_Vector y) {
  const double* xd = data(x);
  const double* yd = data(y);
  const sunindextype n = size(x);
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  sunindextype i = 0;
  for (; i + 3 < n; i += 4) {
    s0 += xd[i] * yd[i];
    s1 += xd[i + 1] * yd[i + 1];
    s2 += xd[i + 2] * yd[i + 2];
    s3 += xd[i + 3] * yd[i + 3];
  }
  for (; i < n; ++i) s0 += xd[i] * yd[i];
  return (s0 + s1) + (s2 + s3);
}
double maxNorm(N_Vector x) {
  const double* xd = data(x);
  double m = 0.0;
  for (sunindextype i = 0, n = size(x); i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}
double wSqrSum(N_Vector x, N_Vector w) {
  const double* xd = data(x);
  const double* wd = data(w);
  const sunindextype n = size(x);
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  sunindextype i = 0;
  for (; i + 3 < n; i += 4) {
    const double p0 = xd[i] * wd[i], p1 = xd[i + 1] * wd[i + 1];
    const double p2 = xd[i + 2] * wd[i + 2], p3 = xd[i + 3] * wd[i + 3];
    s0 += p0 * p0;
    s1 += p1 * p1;
    s2 += p2 * p2;
    s3 += p3 * p3;
  }
  for (; i < n; ++i) {
    const double p = xd[i] * wd[i];
    s0 += p * p;
  }
  return (s0 + s1) + (s2 + s3);
}
double wSqrSumMask(N_Vector x, N_Vector w, N_Vector id) {
  const double* xd = data(x);
  const double* wd = data(w);
  const double* idd = data(id);
  double s = 0.0;
  for (sunindextype i = 0, n = size(x); i < n; ++i) {
    const double p = idd[i] > 0.0 ? xd[i] * wd[i] : 0.0;
    s += p * p;
  }
  return s;
}
double wrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(wSqrSum(x, w) / static_cast<double>(size(x)));
}
double wrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(wSqrSumMask(x, w, id) / static_cast<double>(size(x)));
}
double minimum(N_Vector x) {
  const double* xd = data(x);
  double m = xd[0];
  for (sunindextype i = 1, n = size(x); i < n; ++i) m = std::min(m, xd[i]);
  return m;
}
double wl2Norm(N_Vector x, N_Vector w) { return std::sqrt(wSqrSum(x, w)); }
double l1Norm(N_Vector x) {
  const double* xd = data(x);
  double s = 0.0;
  for (sunindextype i = 0, n = size(x); i < n; ++i) s += std::abs(xd[i]);
  return s;
}
void compare(double c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}
sunbooleantype invTest(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  sunbooleantype ok = SUNTRUE;
  for (sunindextype i = 0, n = size(x); i < n; ++i) {
    if (xd[i] == 0.0) {
      ok = SUNFALSE;
    } else {
      zd[i] = 1.0 / xd[i];
    }
  }
  return ok;
}
// z = sum_i c_i X_i; element-wise, so z may be any of the X_i.
int linearCombination(int nv, double* c, N_Vector* x, N_Vector z) {
  double* zd = data(z);
  const sunindextype n = size(z);
  if (nv == 1) {
    scale(c[0], x[0], z);
    return 0;
  }
  if (nv == 2) {
    linearSum(c[0], x[0], c[1], x[1], z);
    return 0;
  }
  if (nv == 3) {
    const double *a = data(x[0]), *b = data(x[1]), *e = data(x[2]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * a[i] + c[1] * b[i] + c[2] * e[i];
    return 0;
  }
  // Longer combinations in blocks of three, starting from X_0 (which z may alias).
  const double *a = data(x[0]), *b = data(x[1]), *e = data(x[2]);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * a[i] + c[1] * b[i] + c[2] * e[i];
  int k = 3;
  for (; k + 1 < nv; k += 2) {
    const double *p = data(x[k]), *q = data(x[k + 1]);
    for (sunindextype i = 0; i < n; ++i) zd[i] += c[k] * p[i] + c[k + 1] * q[i];
  }
  for (; k < nv; ++k) {
    const double* p = data(x[k]);
    for (sunindextype i = 0; i < n; ++i) zd[i] += c[k] * p[i];
  }
  return 0;
}
// Z_i = a_i x + Y_i.
int scaleAddMulti(int nv, double* a, N_Vector x, N_Vector* y, N_Vector* z) {
  const double* xd = data(x);
  const sunindextype n = size(x);
  for (int k = 0; k < nv; ++k) {
    const double* yd = data(y[k]);
    double* zd = data(z[k]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = a[k] * xd[i] + yd[i];
  }
  return 0;
}
int dotProdMulti(int nv, N_Vector x, N_Vector* y, double* d) {
  for (int k = 0; k < nv; ++k) d[k] = dotProd(x, y[k]);
  return 0;
}

}  // namespace

void useFastOperations(N_Vector v) {
  if (v == nullptr || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) {
    throw std::invalid_argument("useFastOperations needs a serial N_Vector");
  }
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linearSum;
  ops->nvconst = constant;
  ops->nvprod = prod;
  ops->nvdiv = div;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = addConst;
  ops->nvdotprod = dotProd;
  ops->nvmaxnorm = maxNorm;
  ops->nvwrmsnorm = wrmsNorm;
  ops->nvwrmsnormmask = wrmsNormMask;
  ops->nvmin = minimum;
  ops->nvwl2norm = wl2Norm;
  ops->nvl1norm = l1Norm;
  ops->nvcompare = compare;
  ops->nvinvtest = invTest;
  ops->nvlinearcombination = linearCombination;
  ops->nvscaleaddmulti = scaleAddMulti;
  ops->nvdotprodmulti = dotProdMulti;
  ops->nvdotprodlocal = dotProd;
  ops->nvmaxnormlocal = maxNorm;
  ops->nvminlocal = minimum;
  ops->nvl1normlocal = l1Norm;
  ops->nvinvtestlocal = invTest;
  ops->nvwsqrsumlocal = wSqrSum;
  ops->nvwsqrsummasklocal = wSqrSumMask;
}

N_Vector newFastSerial(sunindextype length, SUNContext ctx) {
  N_Vector v = N_VNew_Serial(length, ctx);
  if (v == nullptr) throw std::runtime_error("N_VNew_Serial failed");
  useFastOperations(v);
  return v;
}

}  // namespace rheoband::continuum::detail
