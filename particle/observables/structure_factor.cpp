#include "particle/observables/structure_factor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fftw3.h>

namespace rheoband::particle {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Fractional coordinates of a position in the cell a1 = (L, 0), a2 = (delta, L), folded to [0, 1).
struct Fractional {
  double s1, s2;
};
Fractional fractional(double x, double y, double length, double delta) {
  const double s2 = y / length;
  double s1 = (x - delta * s2) / length;
  s1 -= std::floor(s1);
  return {s1, s2 - std::floor(s2)};
}

// Bounds of the half plane of reciprocal vectors with 0 < |q| <= qMax, row by row in h.
struct HalfPlane {
  double length, delta, qMax;
  int hMax() const { return static_cast<int>(std::floor(qMax * length / kTwoPi)); }
  // k range of row h (empty when kLo > kHi)
  void kRange(int h, int& kLo, int& kHi) const {
    const double qx = kTwoPi * h / length;
    const double r = std::sqrt(std::max(0.0, qMax * qMax - qx * qx)) * length / kTwoPi;
    const double centre = h * delta / length;
    kLo = static_cast<int>(std::ceil(centre - r));
    kHi = static_cast<int>(std::floor(centre + r));
  }
  void q(int h, int k, double& qx, double& qy) const {
    qx = kTwoPi * h / length;
    qy = kTwoPi * (k - h * delta / length) / length;
  }
};

void requireParticles(const ParticleState& state) {
  if (state.size() == 0)
    throw std::invalid_argument("structure factor of an empty state (N = 0) is undefined; need N >= 1");
}

// FFTW likes sizes of small primes.
int nextFastSize(int n) {
  for (int m = std::max(n, 8);; ++m) {
    int r = m;
    for (int p : {2, 3, 5}) while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

// Unit-spaced B-spline of order p: first grid index and weights of the p points it touches.
int assignmentWeights(double u, int order, std::array<double, 4>& w) {
  if (order == 2) {
    const double i0 = std::floor(u), t = u - i0;
    w = {1.0 - t, t, 0.0, 0.0};
    return static_cast<int>(i0);
  }
  if (order == 3) {
    const double i = std::floor(u + 0.5), d = u - i;
    w = {0.5 * (0.5 - d) * (0.5 - d), 0.75 - d * d, 0.5 * (0.5 + d) * (0.5 + d), 0.0};
    return static_cast<int>(i) - 1;
  }
  const double i0 = std::floor(u), t = u - i0, t2 = t * t, t3 = t2 * t;
  w = {(1.0 - t) * (1.0 - t) * (1.0 - t) / 6.0, (4.0 - 6.0 * t2 + 3.0 * t3) / 6.0,
       (1.0 + 3.0 * t + 3.0 * t2 - 3.0 * t3) / 6.0, t3 / 6.0};
  return static_cast<int>(i0) - 1;
}

// Fourier transform of the unit-spaced B-spline of order p at frequency f (cycles per point).
double windowTransform(double f, int order) {
  if (f == 0.0) return 1.0;
  const double x = std::numbers::pi * f;
  return std::pow(std::sin(x) / x, order);
}

}  // namespace

DensityModes densityModesDirect(const ParticleState& state, const LeesEdwardsBox& box,
                                double qMax) {
  requireParticles(state);
  const double length = box.length();
  const HalfPlane plane{length, box.wrappedOffset(), qMax};
  const std::size_t n = state.size();
  DensityModes modes;
  // Per particle: e1 = exp(-2 pi i s1), e2 = exp(-2 pi i s2) and the running power e1^h.
  std::vector<double> e1r(n), e1i(n), e2r(n), e2i(n), p1r(n, 1.0), p1i(n, 0.0), s2(n);
  for (std::size_t j = 0; j < n; ++j) {
    const auto f = fractional(state.x[j], state.y[j], length, plane.delta);
    e1r[j] = std::cos(kTwoPi * f.s1);
    e1i[j] = -std::sin(kTwoPi * f.s1);
    e2r[j] = std::cos(kTwoPi * f.s2);
    e2i[j] = -std::sin(kTwoPi * f.s2);
    s2[j] = f.s2;
    (state.species[j] == 0 ? modes.n0 : modes.n1)++;
  }
  std::vector<double> acc;  // [species][k][re, im]
  for (int h = 0; h <= plane.hMax(); ++h) {
    int kLo = 0, kHi = 0;
    plane.kRange(h, kLo, kHi);
    if (kHi >= kLo) {
      const std::size_t nk = static_cast<std::size_t>(kHi - kLo + 1);
      acc.assign(4 * nk, 0.0);
      for (std::size_t j = 0; j < n; ++j) {
        // c = e1^h e2^kLo; the starting power of e2 is evaluated directly to keep the error small.
        const double a = -kTwoPi * s2[j] * kLo;
        const double sr = std::cos(a), si = std::sin(a);
        double cr = p1r[j] * sr - p1i[j] * si, ci = p1r[j] * si + p1i[j] * sr;
        const double er = e2r[j], ei = e2i[j];
        double* out = acc.data() + (state.species[j] == 0 ? 0 : 2 * nk);
        for (std::size_t m = 0; m < nk; ++m) {
          out[2 * m] += cr;
          out[2 * m + 1] += ci;
          const double t = cr * er - ci * ei;
          ci = cr * ei + ci * er;
          cr = t;
        }
      }
      for (std::size_t m = 0; m < nk; ++m) {
        const int k = kLo + static_cast<int>(m);
        if (h == 0 && k == 0) continue;
        double qx = 0.0, qy = 0.0;
        plane.q(h, k, qx, qy);
        modes.h.push_back(h);
        modes.k.push_back(k);
        modes.qx.push_back(qx);
        modes.qy.push_back(qy);
        modes.rho0.emplace_back(acc[2 * m], acc[2 * m + 1]);
        modes.rho1.emplace_back(acc[2 * nk + 2 * m], acc[2 * nk + 2 * m + 1]);
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      const double t = p1r[j] * e1r[j] - p1i[j] * e1i[j];
      p1i[j] = p1r[j] * e1i[j] + p1i[j] * e1r[j];
      p1r[j] = t;
    }
  }
  return modes;
}

// Four in-place real-to-complex grids: species 0 and 1, plain and interlaced.
struct StructureFactor::FftWorkspace {
  int m1 = 0, m2 = 0;
  std::size_t rowComplex = 0;  // m1 / 2 + 1
  std::array<double*, 4> grid{};
  fftw_plan plan = nullptr;

  FftWorkspace(int gridX, int gridY) : m1(gridX), m2(gridY) {
    rowComplex = static_cast<std::size_t>(m1 / 2 + 1);
    const std::size_t doubles = static_cast<std::size_t>(m2) * 2 * rowComplex;
    for (auto& g : grid) {
      g = fftw_alloc_real(doubles);
      if (g == nullptr) throw std::runtime_error("structure factor: FFT grid allocation failed");
    }
    plan = fftw_plan_dft_r2c_2d(m2, m1, grid[0], reinterpret_cast<fftw_complex*>(grid[0]),
                                FFTW_ESTIMATE);
  }
  ~FftWorkspace() {
    if (plan != nullptr) fftw_destroy_plan(plan);
    for (auto* g : grid) fftw_free(g);
  }
  FftWorkspace(const FftWorkspace&) = delete;
  FftWorkspace& operator=(const FftWorkspace&) = delete;
};

StructureFactor::StructureFactor(StructureFactorOptions options) : options_(options) {
  const auto& o = options_;
  if (!(o.qMax > 0.0) || !std::isfinite(o.qMax))
    throw std::invalid_argument("structure factor qMax = " + std::to_string(o.qMax) +
                                " is outside the allowed range (0, inf)");
  if (!(o.binWidth >= 0.0))
    throw std::invalid_argument("structure factor binWidth = " + std::to_string(o.binWidth) +
                                " is outside the allowed range [0, inf)");
  if (o.assignmentOrder < 2 || o.assignmentOrder > 4)
    throw std::invalid_argument("structure factor assignmentOrder = " +
                                std::to_string(o.assignmentOrder) + " is not one of 2, 3, 4");
  if (!(o.oversampling >= 1.0))
    throw std::invalid_argument("structure factor oversampling = " +
                                std::to_string(o.oversampling) +
                                " is outside the allowed range [1, inf)");
}

StructureFactor::~StructureFactor() = default;

DensityModes StructureFactor::modes(const ParticleState& state, const LeesEdwardsBox& box) {
  if (options_.method == StructureFactorMethod::kDirect)
    return densityModesDirect(state, box, options_.qMax);
  requireParticles(state);
  const double length = box.length();
  const HalfPlane plane{length, box.wrappedOffset(), options_.qMax};
  const int hMax = plane.hMax();
  // The grid is sized for the largest tilt |delta| = L/2, so one plan serves the whole run.
  const int kMax = static_cast<int>(std::ceil(1.5 * (hMax + 1)));
  const int m1 = nextFastSize(static_cast<int>(std::ceil(options_.oversampling * 2 * (hMax + 1))));
  const int m2 = nextFastSize(static_cast<int>(std::ceil(options_.oversampling * 2 * kMax)));
  if (!fft_ || fft_->m1 != m1 || fft_->m2 != m2) fft_ = std::make_unique<FftWorkspace>(m1, m2);
  FftWorkspace& ws = *fft_;
  const std::size_t row = 2 * ws.rowComplex;
  const std::size_t doubles = static_cast<std::size_t>(m2) * row;
  const int grids = options_.interlace ? 2 : 1;
  for (int g = 0; g < 2 * grids; ++g) std::fill(ws.grid[g], ws.grid[g] + doubles, 0.0);

  DensityModes modes;
  const int order = options_.assignmentOrder;
  std::array<double, 4> w1{}, w2{};
  std::array<int, 4> i1{}, i2{};
  for (std::size_t j = 0; j < state.size(); ++j) {
    const auto f = fractional(state.x[j], state.y[j], length, plane.delta);
    const int species = state.species[j] == 0 ? 0 : 1;
    (species == 0 ? modes.n0 : modes.n1)++;
    for (int g = 0; g < grids; ++g) {
      const double shift = 0.5 * g;  // interlaced grid: particles moved by half a cell
      const int b1 = assignmentWeights(f.s1 * m1 + shift, order, w1);
      const int b2 = assignmentWeights(f.s2 * m2 + shift, order, w2);
      for (int a = 0; a < order; ++a) {
        i1[a] = ((b1 + a) % m1 + m1) % m1;
        i2[a] = ((b2 + a) % m2 + m2) % m2;
      }
      double* grid = ws.grid[2 * g + species];
      for (int b = 0; b < order; ++b) {
        double* r = grid + static_cast<std::size_t>(i2[b]) * row;
        for (int a = 0; a < order; ++a) r[i1[a]] += w2[b] * w1[a];
      }
    }
  }
  for (int g = 0; g < 2 * grids; ++g)
    fftw_execute_dft_r2c(ws.plan, ws.grid[g], reinterpret_cast<fftw_complex*>(ws.grid[g]));

  auto mode = [&](int g, std::size_t index) {
    return std::complex<double>(ws.grid[g][2 * index], ws.grid[g][2 * index + 1]);
  };
  for (int h = 0; h <= hMax; ++h) {
    int kLo = 0, kHi = 0;
    plane.kRange(h, kLo, kHi);
    const double wh = windowTransform(static_cast<double>(h) / m1, order);
    for (int k = kLo; k <= kHi; ++k) {
      if (h == 0 && k == 0) continue;
      const std::size_t index =
          static_cast<std::size_t>((k % m2 + m2) % m2) * ws.rowComplex + static_cast<std::size_t>(h);
      const double deconvolve = 1.0 / (wh * windowTransform(static_cast<double>(k) / m2, order));
      std::complex<double> r0 = mode(0, index), r1 = mode(1, index);
      if (grids == 2) {
        // Undo the half-cell shift of the interlaced grid, then average: odd aliases cancel.
        const double phase = std::numbers::pi * (static_cast<double>(h) / m1 + static_cast<double>(k) / m2);
        const std::complex<double> undo(std::cos(phase), std::sin(phase));
        r0 = 0.5 * (r0 + undo * mode(2, index));
        r1 = 0.5 * (r1 + undo * mode(3, index));
      }
      double qx = 0.0, qy = 0.0;
      plane.q(h, k, qx, qy);
      modes.h.push_back(h);
      modes.k.push_back(k);
      modes.qx.push_back(qx);
      modes.qy.push_back(qy);
      modes.rho0.push_back(r0 * deconvolve);
      modes.rho1.push_back(r1 * deconvolve);
    }
  }
  return modes;
}

void StructureFactor::sample(const ParticleState& state, const LeesEdwardsBox& box, double) {
  if (samples_ == 0) {
    length_ = box.length();
    binWidth_ = options_.binWidth > 0.0 ? options_.binWidth : kTwoPi / length_;
    const auto bins = static_cast<std::size_t>(std::ceil(options_.qMax / binWidth_)) + 1;
    for (auto* v : {&sumQ_, &sumS_, &sum00_, &sum11_, &sum01_, &count_, &sampleSum_, &sampleSum2_})
      v->assign(bins, 0.0);
  } else if (box.length() != length_) {
    throw std::invalid_argument("structure factor: box length changed between samples (" +
                                std::to_string(length_) + " -> " + std::to_string(box.length()) +
                                "); use one StructureFactor per box size");
  }
  const DensityModes m = modes(state, box);
  sampleS_.assign(count_.size(), 0.0);
  sampleCount_.assign(count_.size(), 0.0);
  const double n = static_cast<double>(state.size());
  for (std::size_t i = 0; i < m.h.size(); ++i) {
    const double q = std::hypot(m.qx[i], m.qy[i]);
    // Bins are centred on multiples of the width, so the many |q| that are exact multiples of
    // 2 pi / L (the default width) sit mid-bin rather than on an edge where rounding decides.
    const auto b = static_cast<std::size_t>(q / binWidth_ + 0.5);
    if (b >= count_.size()) continue;
    const double weight = m.h[i] == 0 ? 1.0 : 2.0;  // the mirror -q of an h > 0 vector
    const auto& r0 = m.rho0[i];
    const auto& r1 = m.rho1[i];
    sumQ_[b] += weight * q;
    sumS_[b] += weight * std::norm(r0 + r1) / n;
    sum00_[b] += weight * 2.0 * std::norm(r0) / n;
    sum11_[b] += weight * 2.0 * std::norm(r1) / n;
    sum01_[b] += weight * 2.0 * std::real(r0 * std::conj(r1)) / n;
    count_[b] += weight;
    sampleS_[b] += weight * std::norm(r0 + r1) / n;
    sampleCount_[b] += weight;
  }
  for (std::size_t b = 0; b < count_.size(); ++b) {
    if (sampleCount_[b] == 0.0) continue;
    const double s = sampleS_[b] / sampleCount_[b];
    sampleSum_[b] += s;
    sampleSum2_[b] += s * s;
  }
  ++samples_;
}

StructureFactorResult StructureFactor::result() const {
  StructureFactorResult r;
  r.samples = samples_;
  r.binWidth = binWidth_;
  if (fft_ && options_.method == StructureFactorMethod::kFft) {
    r.gridX = fft_->m1;
    r.gridY = fft_->m2;
  }
  bool havePeak = false;
  for (std::size_t b = 0; b < count_.size(); ++b) {
    if (count_[b] == 0.0) continue;
    const double c = count_[b];
    r.q.push_back(sumQ_[b] / c);
    r.S.push_back(sumS_[b] / c);
    r.S00.push_back(sum00_[b] / c);
    r.S11.push_back(sum11_[b] / c);
    r.S01.push_back(sum01_[b] / c);
    const double ns = static_cast<double>(samples_);
    if (samples_ > 1) {
      const double mean = sampleSum_[b] / ns;
      const double var = std::max(0.0, (sampleSum2_[b] - ns * mean * mean) / (ns - 1.0));
      r.SSem.push_back(std::sqrt(var / ns));
    } else {
      r.SSem.push_back(std::numeric_limits<double>::quiet_NaN());
    }
    r.vectors.push_back(c);
    const double q = r.q.back();
    if (q >= options_.peakQMin && q <= options_.peakQMax && (!havePeak || r.S.back() > r.peakS)) {
      havePeak = true;
      r.peakQ = q;
      r.peakS = r.S.back();
      r.peakSSem = r.SSem.back();
    }
  }
  return r;
}

}  // namespace rheoband::particle
