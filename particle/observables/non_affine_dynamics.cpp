#include "particle/observables/non_affine_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rheoband::particle {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t from) {
  const std::size_t n = x.size() - from;
  if (n < 2) return kNan;
  double mx = 0.0, my = 0.0;
  for (std::size_t i = from; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = from; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : kNan;
}

}  // namespace

MeanWithError blockMeanSem(const std::vector<double>& series, int blocks) {
  MeanWithError r;
  const std::size_t n = series.size();
  if (n == 0) return {kNan, kNan};
  for (double v : series) r.mean += v;
  r.mean /= static_cast<double>(n);
  const std::size_t nb = std::min<std::size_t>(static_cast<std::size_t>(std::max(blocks, 2)), n);
  if (nb < 2) {
    r.sem = kNan;
    return r;
  }
  const std::size_t size = n / nb;
  std::vector<double> means(nb, 0.0);
  for (std::size_t b = 0; b < nb; ++b) {
    for (std::size_t i = b * size; i < (b + 1) * size; ++i) means[b] += series[i];
    means[b] /= static_cast<double>(size);
  }
  double m = 0.0, v = 0.0;
  for (double x : means) m += x;
  m /= static_cast<double>(nb);
  for (double x : means) v += (x - m) * (x - m);
  r.sem = std::sqrt(v / static_cast<double>(nb - 1) / static_cast<double>(nb));
  return r;
}

NonAffineDynamics::NonAffineDynamics(NonAffineOptions options) : options_(options) {
  if (!(options_.fitFrom >= 0.0 && options_.fitFrom < 1.0))
    throw std::invalid_argument("non-affine fitFrom = " + std::to_string(options_.fitFrom) +
                                " is outside the allowed range [0, 1)");
  if (options_.groups < 2)
    throw std::invalid_argument("non-affine groups = " + std::to_string(options_.groups) +
                                " is outside the allowed range [2, inf)");
  if (options_.originEvery < 0)
    throw std::invalid_argument("non-affine originEvery = " + std::to_string(options_.originEvery) +
                                " is outside the allowed range [0, inf)");
  if (options_.maxOrigins < 1)
    throw std::invalid_argument("non-affine maxOrigins = " + std::to_string(options_.maxOrigins) +
                                " is outside the allowed range [1, inf)");
}

void NonAffineDynamics::sample(const ParticleState& state, const LeesEdwardsBox& box,
                               double time) {
  // y at which the streaming velocity vanishes
  const double streamZero =
      std::isnan(options_.streamingZeroY) ? 0.5 * box.length() : options_.streamingZeroY;
  const std::size_t n = state.size();
  const bool first = samples_ == 0;
  const auto groups = static_cast<std::size_t>(options_.groups);
  if (first) {
    std::int32_t maxId = -1;
    for (auto id : state.id) {
      if (id < 0)
        throw std::invalid_argument("non-affine dynamics: particle id = " + std::to_string(id) +
                                    " is outside the allowed range [0, inf)");
      maxId = std::max(maxId, id);
    }
    const auto size = static_cast<std::size_t>(maxId + 1);
    for (auto* v : {&yPrev_, &affine_, &xn_, &yn_}) v->assign(size, 0.0);
    seen_.assign(size, 0);
    groupCount_.assign(groups, 0.0);
    particles_ = n;
  } else {
    if (n != particles_)
      throw std::invalid_argument("non-affine dynamics: particle count changed from " +
                                  std::to_string(particles_) + " to " + std::to_string(n));
    if (!(time > tPrev_))
      throw std::invalid_argument("non-affine dynamics: sample time = " + std::to_string(time) +
                                  " is not after the previous sample time " + std::to_string(tPrev_));
  }
  const double dt = first ? 0.0 : time - tPrev_;
  double vx2 = 0.0, vy2 = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const auto id = static_cast<std::size_t>(state.id[j]);
    if (id >= seen_.size() || (first == (seen_[id] != 0)))
      throw std::invalid_argument("non-affine dynamics: particle id = " + std::to_string(id) +
                                  (first ? " appears twice" : " was not in the first sample"));
    const double X = state.x[j] + state.unwrapX[j];
    const double Y = state.y[j] + state.unwrapY[j];
    if (first) {
      seen_[id] = 1;
      groupCount_[id % groups] += 1.0;
    } else {
      affine_[id] += options_.rate * dt * (0.5 * (yPrev_[id] + Y) - streamZero);
    }
    yPrev_[id] = Y;
    xn_[id] = X - affine_[id];
    yn_[id] = Y;
    const double ux = state.vx[j] - options_.rate * (state.y[j] - streamZero);
    vx2 += ux * ux;
    vy2 += state.vy[j] * state.vy[j];
  }
  const double nn = static_cast<double>(n);
  v2x_.push_back(vx2 / nn);
  v2y_.push_back(vy2 / nn);

  const bool newOrigin =
      first || (options_.originEvery > 0 && samples_ % static_cast<std::size_t>(options_.originEvery) == 0 &&
                origins_.size() < static_cast<std::size_t>(options_.maxOrigins));
  if (newOrigin) origins_.push_back({samples_, time, xn_, yn_});
  std::vector<double> gx(groups), gy(groups);
  for (const auto& o : origins_) {
    const std::size_t k = samples_ - o.index;
    if (k >= lagSum_.size()) {
      for (auto* v : {&lagSum_, &lagCount_, &msdXSum_, &msdYSum_}) v->resize(k + 1, 0.0);
      groupXSum_.resize(k + 1, std::vector<double>(groups, 0.0));
      groupYSum_.resize(k + 1, std::vector<double>(groups, 0.0));
    }
    std::fill(gx.begin(), gx.end(), 0.0);
    std::fill(gy.begin(), gy.end(), 0.0);
    double sx = 0.0, sy = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const auto id = static_cast<std::size_t>(state.id[j]);
      const double dx = xn_[id] - o.xn[id], dy = yn_[id] - o.yn[id];
      sx += dx * dx;
      sy += dy * dy;
      gx[id % groups] += dx * dx;
      gy[id % groups] += dy * dy;
    }
    lagSum_[k] += time - o.time;
    lagCount_[k] += 1.0;
    msdXSum_[k] += sx / nn;
    msdYSum_[k] += sy / nn;
    for (std::size_t g = 0; g < groups; ++g) {
      const double c = std::max(groupCount_[g], 1.0);
      groupXSum_[k][g] += gx[g] / c;
      groupYSum_[k][g] += gy[g] / c;
    }
  }
  tPrev_ = time;
  ++samples_;
}

NonAffineResult NonAffineDynamics::result() const {
  NonAffineResult r;
  r.samples = samples_;
  r.meanSquareVx = blockMeanSem(v2x_);
  r.meanSquareVy = blockMeanSem(v2y_);
  r.diffusionX = r.diffusionY = {kNan, kNan};
  const std::size_t groups = groupCount_.size();
  std::vector<std::vector<double>> groupX, groupY;
  for (std::size_t k = 0; k < lagSum_.size(); ++k) {
    const double c = lagCount_[k];
    if (c == 0.0) continue;
    r.lag.push_back(lagSum_[k] / c);
    r.msdX.push_back(msdXSum_[k] / c);
    r.msdY.push_back(msdYSum_[k] / c);
    r.origins.push_back(c);
    std::vector<double> gx(groups), gy(groups);
    for (std::size_t g = 0; g < groups; ++g) {
      gx[g] = groupXSum_[k][g] / c;
      gy[g] = groupYSum_[k][g] / c;
    }
    groupX.push_back(std::move(gx));
    groupY.push_back(std::move(gy));
  }
  if (r.lag.size() < 3) return r;
  const double cut = options_.fitFrom * r.lag.back();
  const auto from = static_cast<std::size_t>(
      std::lower_bound(r.lag.begin(), r.lag.end(), cut) - r.lag.begin());
  r.fitPoints = r.lag.size() - from;
  r.diffusionX.mean = 0.5 * slope(r.lag, r.msdX, from);
  r.diffusionY.mean = 0.5 * slope(r.lag, r.msdY, from);
  // Particle groups are independent; the spread of their slopes is the error of the mean slope.
  for (int axis = 0; axis < 2; ++axis) {
    const auto& series = axis == 0 ? groupX : groupY;
    std::vector<double> slopes;
    std::vector<double> y(series.size());
    for (std::size_t g = 0; g < groups; ++g) {
      if (groupCount_[g] == 0.0) continue;
      for (std::size_t i = 0; i < series.size(); ++i) y[i] = series[i][g];
      slopes.push_back(0.5 * slope(r.lag, y, from));
    }
    double m = 0.0, v = 0.0;
    for (double s : slopes) m += s;
    m /= static_cast<double>(slopes.size());
    for (double s : slopes) v += (s - m) * (s - m);
    const double sem = slopes.size() > 1 ? std::sqrt(v / static_cast<double>(slopes.size() - 1) /
                                                     static_cast<double>(slopes.size()))
                                         : kNan;
    (axis == 0 ? r.diffusionX : r.diffusionY).sem = sem;
  }
  return r;
}

}  // namespace rheoband::particle
