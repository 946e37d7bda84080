#pragma once
// Nonlinear least squares, min_x |r(x)|^2, for every fit of the project (the band profiles of
// particle/observables, the flow curves of coupling/fit.cpp): Eigen's LevenbergMarquardt
// (unsupported module; MINPACK's lmder: a trust region on the QR factorization of the Jacobian
// with column pivoting and More's diagonal scaling). It lives in particle/ as a header because
// coupling includes particle and particle may include nothing of coupling.
#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <cmath>
#include <type_traits>
#include <utility>

namespace rheoband::particle {

struct LeastSquaresOptions {
  double costTolerance = 1e-15;  // relative reduction of |r|^2 below which the fit stops
  double stepTolerance = 1e-12;  // relative step in the scaled parameters below which it stops
  int maxEvaluations = 4000;     // of the residuals
};

struct LeastSquaresResult {
  Eigen::VectorXd x;
  double cost = 0.0;  // |r(x)|^2
  int iterations = 0;
  int evaluations = 0;
  // A tolerance was met, or no step lowers the cost within round-off (at a minimum); false when
  // the evaluations ran out.
  bool converged = false;
};

namespace detail {

// A residual vector that is not finite (a trial step overflowing, or outside the model's
// domain) is reported as huge, so the trust region shrinks and the step is rejected.
constexpr double kRejectedResidual = 1e150;

template <class Residuals, class Jacobian>
struct LeastSquaresFunctor : Eigen::DenseFunctor<double> {
  LeastSquaresFunctor(Residuals& r, Jacobian& j, int parameters, int values)
      : Eigen::DenseFunctor<double>(parameters, values), residuals(r), jacobian(j) {}
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    if (!x.allFinite() || !residuals(x, r) || !r.allFinite()) r.setConstant(kRejectedResidual);
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& j) const {
    jacobian(x, j);
    return j.allFinite() ? 0 : -1;
  }
  Residuals& residuals;
  Jacobian& jacobian;
};

}  // namespace detail

// residuals(x, r) fills r (size `values`) and returns false where the model cannot be
// evaluated; jacobian(x, J) fills dr/dx (values x parameters). Needs values >= x0.size().
template <class Residuals, class Jacobian>
LeastSquaresResult leastSquares(Residuals&& residuals, Jacobian&& jacobian, Eigen::VectorXd x0,
                                int values, const LeastSquaresOptions& options = {}) {
  const auto parameters = static_cast<int>(x0.size());
  detail::LeastSquaresFunctor<std::remove_reference_t<Residuals>, std::remove_reference_t<Jacobian>>
      functor(residuals, jacobian, parameters, values);
  Eigen::LevenbergMarquardt<decltype(functor)> solver(functor);
  solver.setFtol(options.costTolerance);
  solver.setXtol(options.stepTolerance);
  solver.setGtol(0.0);
  solver.setMaxfev(options.maxEvaluations);
  const Eigen::LevenbergMarquardtSpace::Status status = solver.minimize(x0);
  LeastSquaresResult result;
  Eigen::VectorXd r(values);
  functor(x0, r);
  result.cost = r.squaredNorm();
  result.x = std::move(x0);
  result.iterations = static_cast<int>(solver.iterations());
  result.evaluations = static_cast<int>(solver.nfev());
  using Eigen::LevenbergMarquardtSpace::Status;
  result.converged = status == Status::RelativeReductionTooSmall ||
                     status == Status::RelativeErrorTooSmall ||
                     status == Status::RelativeErrorAndReductionTooSmall ||
                     status == Status::CosinusTooSmall || status == Status::FtolTooSmall ||
                     status == Status::XtolTooSmall || status == Status::GtolTooSmall;
  if (result.cost >= detail::kRejectedResidual) result.converged = false;
  return result;
}

}  // namespace rheoband::particle
