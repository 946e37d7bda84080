#include "coupling/validate.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iterator>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "coupling/flowcurve.hpp"
#include "coupling/particle_scene.hpp"

namespace rheoband::coupling {

namespace {

// Rates of the checks, chosen from exploratory runs recorded in docs/validation.md.
// Bagnold: at b = 0.5 the flow curve of phi = 0.65 has slope 2 from 1e-3 to 3e-2; at the paper's
// b = 2 the viscous branch (slope 1) and the softness of the disks at fast rates (slope < 2)
// leave only a narrow crossover near 1e-2 (checkBagnoldPaperDamping reports it).
constexpr double kBagnoldRates[] = {1e-3, 3e-3, 1e-2, 3e-2};
constexpr double kBagnoldPaperDampingRates[] = {3e-3, 5.5e-3, 1e-2, 1.8e-2, 3e-2};

// The non-monotonic flow curve of the quick check (and the damping check's phi, u).
struct NonMonotonicParams {
  double phi;
  double u;
  double damping;
  double rates[3];
};
// Found by the search in docs/validation.md: no robust minimum at u >= 0.01 (phi 0.6-0.8,
// b 0.1-0.5); at u = 0.005, phi = 0.75, b = 0.1 the minimum near 1.2e-3 is 6-9 sem deep.
constexpr NonMonotonicParams kNonMonotonic = {0.75, 0.005, 0.1, {2.5e-4, 1.2e-3, 5e-3}};
constexpr double kDampingRates[] = {2.5e-4, 6e-4, 1.2e-3, 2.5e-3, 5e-3, 1e-2};

double processCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

Json specJson(const Curve& c) {
  const CurveSpec& s = c.spec;
  return Json{{"name", s.name},
              {"n", s.n},
              {"phi", s.phi},
              {"u", s.u},
              {"damping", s.damping},
              {"dt", s.dt},
              {"rates", s.rates},
              {"transient_strain", s.transientStrain},
              {"measure_strain", s.measureStrain},
              {"seed", s.seed},
              {"cpu_seconds", c.cpuSeconds}};
}

Json valueJson(const Value& v) { return meanSem(v.mean, v.sem); }

// Combined standard error of a difference.
double sem2(const Value& a, const Value& b) { return std::hypot(a.sem, b.sem); }

void finish(CheckResult& check) {
  check.cpuSeconds = 0.0;
  for (const auto& c : check.curves) check.cpuSeconds += c.cpuSeconds;
}

std::string join(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

std::vector<double> ratesOf(const Curve& c) {
  std::vector<double> r;
  for (const auto& p : c.points) r.push_back(p.rate);
  return r;
}

std::vector<double> stressesOf(const Curve& c) {
  std::vector<double> s;
  for (const auto& p : c.points) s.push_back(p.stress.mean);
  return s;
}

std::size_t argMinStress(const Curve& c) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < c.points.size(); ++i) {
    if (c.points[i].stress.mean < c.points[k].stress.mean) k = i;
  }
  return k;
}

// Depth of the dip of a flow curve: the smallest margin, in combined sem, by which the minimum
// lies below the largest stress at a lower rate and below the largest at a higher rate
// (<= 0: no interior minimum).
double dipSigmas(const Curve& c) {
  const std::size_t k = argMinStress(c);
  if (k == 0 || k + 1 == c.points.size()) return 0.0;
  const CurvePoint& m = c.points[k];
  double left = -std::numeric_limits<double>::infinity();
  double right = left;
  for (std::size_t i = 0; i < k; ++i)
    left = std::max(left, (c.points[i].stress.mean - m.stress.mean) / sem2(c.points[i].stress, m.stress));
  for (std::size_t i = k + 1; i < c.points.size(); ++i)
    right = std::max(right, (c.points[i].stress.mean - m.stress.mean) / sem2(c.points[i].stress, m.stress));
  return std::min(left, right);
}

// Relative depth (sigma_low_max - sigma_min) / sigma_low_max of the dip below the low-rate branch.
double dipDepth(const Curve& c) {
  const std::size_t k = argMinStress(c);
  double low = c.points[k].stress.mean;
  for (std::size_t i = 0; i < k; ++i) low = std::max(low, c.points[i].stress.mean);
  return (low - c.points[k].stress.mean) / low;
}

}  // namespace

std::pair<double, double> lineFit(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {(sy - b * sx) / n, b};
}

double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2)
    throw std::invalid_argument("logLogSlope needs two or more (x, y) pairs of equal count");
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0))
      throw std::invalid_argument(fmt::format("logLogSlope: value ({}, {}) is not positive", x[i], y[i]));
    lx.push_back(std::log(x[i]));
    ly.push_back(std::log(y[i]));
  }
  return lineFit(lx, ly).second;
}

Curve runCurve(const CurveSpec& spec, const std::string& dir, bool progress) {
  ParticleScene ps;
  ps.system.n = spec.n;
  ps.system.phi = spec.phi;
  ps.system.u = spec.u;
  ps.system.damping = spec.damping;
  ps.system.seed = static_cast<std::uint64_t>(spec.seed);
  ps.integrator.dt = spec.dt;
  ps.integrator.threads = 1;
  ps.rates = spec.rates;
  ps.transientStrain = spec.transientStrain;
  ps.measureStrain = spec.measureStrain;
  ps.progress = false;
  particle::validate(ps.system, ps.integrator);
  // Rate k runs with seed + k in DIR/NAME/rate_KK, as `rheoband flowcurve` does with one seed.
  std::vector<SweepRun> runs;
  for (std::size_t k = 0; k < spec.rates.size(); ++k) {
    SweepRun r;
    r.phi = spec.phi;
    r.rate = spec.rates[k];
    r.seed = ps.system.seed + k;
    r.dir = join(join(dir, spec.name), fmt::format("rate_{:02d}", k));
    r.sceneNote = fmt::format("# validation curve {} rate {:.17g} seed {}\n", spec.name, r.rate, r.seed);
    r.name = fmt::format("{} rate {}", spec.name, r.rate);
    runs.push_back(r);
  }
  const std::string sceneText = fmt::format(
      "[system]\nn = {}\nphi = {:.17g}\nu = {:.17g}\ndamping = {:.17g}\n[integrator]\ndt = {:.17g}\n"
      "[shear]\ntransient_strain = {:.17g}\nmeasure_strain = {:.17g}\n",
      spec.n, spec.phi, spec.u, spec.damping, spec.dt, spec.transientStrain, spec.measureStrain);
  if (progress)
    std::fprintf(stderr, "validate: %s (N %d, phi %.3g, u %.3g, b %.3g, %zu rates)\n",
                 spec.name.c_str(), spec.n, spec.phi, spec.u, spec.damping, spec.rates.size());
  const double cpu0 = processCpuSeconds();
  const std::vector<SweepPoint> swept = runSweep(ps, runs, 1, sceneText, true, "validate");
  Curve curve;
  curve.spec = spec;
  curve.cpuSeconds = processCpuSeconds() - cpu0;
  for (const SweepPoint& sp : swept) {
    const auto& means = sp.window.stage.means;
    auto value = [&](const char* key) {
      const auto& m = means.at(key);
      return Value{m.mean, m.sem};
    };
    CurvePoint point;
    point.rate = sp.window.stage.rate;
    point.stress = value("stress_xy");
    point.pressure = value("pressure");
    point.energy = value("energy_per_particle");
    point.z = value("z");
    point.zRep = value("z_rep");
    point.zAtt = value("z_att");
    point.mu = value("mu");
    point.stationary = sp.window.judgement.stationary;
    curve.points.push_back(point);
  }
  return curve;
}

Json checkJson(const CheckResult& check) {
  Json runs = Json::array();
  for (const auto& c : check.curves) {
    Json run = specJson(c);
    Json points = Json::array();
    for (const auto& p : c.points) {
      points.push_back(Json{{"rate", p.rate},
                            {"stress_xy", valueJson(p.stress)},
                            {"pressure", valueJson(p.pressure)},
                            {"energy_per_particle", valueJson(p.energy)},
                            {"z", valueJson(p.z)},
                            {"z_rep", valueJson(p.zRep)},
                            {"z_att", valueJson(p.zAtt)},
                            {"mu", valueJson(p.mu)},
                            {"stationary", p.stationary}});
    }
    run["points"] = points;
    runs.push_back(run);
  }
  return Json{{"name", check.name},   {"claim", check.claim},         {"paper", check.paper},
              {"criterion", check.criterion}, {"measured", check.measured}, {"pass", check.pass},
              {"cpu_seconds", check.cpuSeconds}, {"runs", runs}};
}

// ---------------------------------------------------------------------------------------------
// Quick checks

namespace {
CheckResult bagnoldAt(const std::string& name, double damping, double dt,
                      const std::vector<double>& rates, const std::string& dir, bool progress) {
  CheckResult check;
  check.name = name;
  check.claim = fmt::format("u = 0, phi = 0.65 (below jamming), b = {}: Bagnold scaling sigma ~ gdot^2", damping);
  check.paper = Json{{"slope", 2.0}};
  check.criterion = "log-log slope of sigma over a decade or more of rates within 0.1 of 2";
  CurveSpec s;
  s.name = name;
  s.n = 1000;
  s.phi = 0.65;
  s.u = 0.0;
  s.damping = damping;
  s.dt = dt;
  s.rates = rates;
  s.transientStrain = 1.0;
  s.measureStrain = 4.0;
  check.curves.push_back(runCurve(s, dir, progress));
  const Curve& c = check.curves.back();
  const double slope = logLogSlope(ratesOf(c), stressesOf(c));
  Json local = Json::array();
  for (std::size_t i = 0; i + 1 < c.points.size(); ++i)
    local.push_back(logLogSlope({c.points[i].rate, c.points[i + 1].rate},
                                {c.points[i].stress.mean, c.points[i + 1].stress.mean}));
  check.measured = Json{{"slope", slope}, {"local_slopes", local}, {"rate_min", s.rates.front()},
                        {"rate_max", s.rates.back()}};
  check.pass = std::abs(slope - 2.0) <= 0.1;
  finish(check);
  return check;
}
}  // namespace

// Repulsive disks below jamming: sigma ~ gdot^2 where inertia dominates. At b = 0.5 that holds
// over 1.5 decades; at b = 2 the contact damping gives a viscous (sigma ~ b gdot) branch at low
// rates and the softness bends the curve down at fast rates.
CheckResult checkBagnold(const std::string& dir, bool progress) {
  return bagnoldAt("bagnold", 0.5, 0.05, {std::begin(kBagnoldRates), std::end(kBagnoldRates)},
                   dir, progress);
}

CheckResult checkBagnoldPaperDamping(const std::string& dir, bool progress) {
  return bagnoldAt("bagnold_b2", 2.0, 0.02,
                   {std::begin(kBagnoldPaperDampingRates), std::end(kBagnoldPaperDampingRates)},
                   dir, progress);
}

// Repulsive disks at a low rate: below phi_J the contact network is hypostatic (z < 4), above
// it z > 4 (z counts every contact, rattlers included).
CheckResult checkJammingBracket(const std::string& dir, bool progress) {
  CheckResult check;
  check.name = "jamming_bracket";
  check.claim = "u = 0: z -> z_iso = 4 at phi_J ~ 0.843; z < 4 below, z > 4 above";
  check.paper = Json{{"phi_J", 0.843}, {"z_iso", 4.0}};
  check.criterion = "at gdot = 3e-4: z(phi = 0.80) < 4 and z(phi = 0.88) > 4, each by more than 3 sem";
  for (const double phi : {0.80, 0.88}) {
    CurveSpec s;
    s.name = fmt::format("jamming_bracket_phi{:.2f}", phi);
    s.n = 500;
    s.phi = phi;
    s.damping = 2.0;
    s.dt = 0.02;
    s.rates = {3e-4};
    s.transientStrain = 1.0;
    s.measureStrain = 3.0;
    check.curves.push_back(runCurve(s, dir, progress));
  }
  const Value below = check.curves[0].points[0].z;
  const Value above = check.curves[1].points[0].z;
  check.measured = Json{{"z_phi0.80", valueJson(below)}, {"z_phi0.88", valueJson(above)}};
  check.pass = below.mean + 3 * below.sem < 4.0 && above.mean - 3 * above.sem > 4.0;
  finish(check);
  return check;
}

// Attraction below phi_J: over a decade of low rates the attractive stress stays finite (a yield
// stress) while the repulsive one vanishes (Bagnold); the energy is negative.
CheckResult checkAttractiveYield(const std::string& dir, bool progress) {
  CheckResult check;
  check.name = "attractive_yield";
  check.claim =
      "phi = 0.70 < phi_J: with attraction a finite yield stress and E < 0; without it sigma -> 0 "
      "as gdot^2 and z -> 0; with attraction z slightly above 4";
  check.paper = Json{{"repulsive_slope", 2.0}, {"z_iso", 4.0}};
  check.criterion =
      "over gdot = 3e-4 .. 3e-3 (b = 0.5): repulsive log-slope >= 1.5, attractive log-slope "
      "<= 0.3 (sigma_y finite), E(u = 0.05) < 0 by more than 3 sem";
  for (const double u : {0.0, 0.05}) {
    CurveSpec s;
    s.name = fmt::format("attractive_yield_u{:.2f}", u);
    s.n = 500;
    s.phi = 0.70;
    s.u = u;
    s.damping = 0.5;
    s.dt = 0.05;
    s.rates = {3e-4, 3e-3};
    s.transientStrain = 1.0;
    s.measureStrain = 3.0;
    check.curves.push_back(runCurve(s, dir, progress));
  }
  const Curve& rep = check.curves[0];
  const Curve& att = check.curves[1];
  const double slopeRep = logLogSlope(ratesOf(rep), stressesOf(rep));
  const double slopeAtt = logLogSlope(ratesOf(att), stressesOf(att));
  const Value energy = att.points[0].energy;
  check.measured = Json{{"repulsive_slope", slopeRep},
                        {"attractive_slope", slopeAtt},
                        {"sigma_low_u0", valueJson(rep.points[0].stress)},
                        {"sigma_low_u0.05", valueJson(att.points[0].stress)},
                        {"energy_low_u0.05", valueJson(energy)},
                        {"z_low_u0", valueJson(rep.points[0].z)},
                        {"z_low_u0.05", valueJson(att.points[0].z)}};
  check.pass = slopeRep >= 1.5 && slopeAtt <= 0.3 && energy.mean + 3 * energy.sem < 0.0;
  finish(check);
  return check;
}

// A non-monotonic flow curve at one chosen attraction (u = 0.005, 25 times the paper's 2e-4; no
// robust minimum was found at u >= 0.01): the stress at an intermediate rate lies below the
// stress at a lower and at a higher rate.
CheckResult checkNonMonotonic(const std::string& dir, bool progress) {
  CheckResult check;
  check.name = "non_monotonic";
  check.claim = "phi < phi_J with attraction: sigma(gdot) has a minimum at gdot*";
  check.criterion =
      "sigma at the middle rate below sigma at the lower and at the higher rate, each by more "
      "than 3 combined sem";
  CurveSpec s;
  s.name = "non_monotonic";
  s.n = 1000;
  s.phi = kNonMonotonic.phi;
  s.u = kNonMonotonic.u;
  s.damping = kNonMonotonic.damping;
  s.dt = 0.05;
  s.rates.assign(std::begin(kNonMonotonic.rates), std::end(kNonMonotonic.rates));
  s.transientStrain = 2.0;
  s.measureStrain = 4.0;
  check.curves.push_back(runCurve(s, dir, progress));
  const auto& p = check.curves[0].points;
  const double left = (p[0].stress.mean - p[1].stress.mean) / sem2(p[0].stress, p[1].stress);
  const double right = (p[2].stress.mean - p[1].stress.mean) / sem2(p[2].stress, p[1].stress);
  check.measured = Json{{"sigma", {valueJson(p[0].stress), valueJson(p[1].stress), valueJson(p[2].stress)}},
                        {"rates", s.rates},
                        {"margin_low_sem", left},
                        {"margin_high_sem", right}};
  check.pass = left > 3.0 && right > 3.0;
  finish(check);
  return check;
}

// ---------------------------------------------------------------------------------------------
// Slow checks

// Coarse phi scan of repulsive disks at two low rates: phi_J from z -> 4 (fit of
// (z - 4)^2 = zeta0^2 (phi - phi_J) above jamming) and from the vanishing yield stress (linear
// fit of sigma_y(phi) above jamming, alpha ~ 1); alpha and beta against phi - phi_J.
CheckResult checkJammingScan(const std::string& dir, bool progress) {
  CheckResult check;
  check.name = "jamming_scan";
  check.claim =
      "u = 0: phi_J ~ 0.843 from z -> 4 and sigma_y -> 0; delta z = zeta0 (phi - phi_J)^(1/2), "
      "sigma_y ~ (phi - phi_J)^alpha, E_y ~ (phi - phi_J)^beta";
  check.paper = Json{{"phi_J", 0.843}, {"zeta0", 3.78}, {"alpha", 1.04}, {"beta", 2.1}};
  check.criterion =
      "phi_J from z and from sigma_y each within 0.02 of 0.843 (N = 500, gdot = 3e-4 stands for "
      "gdot -> 0); zeta0, alpha, beta reported";
  const std::vector<double> phis = {0.80, 0.82, 0.84, 0.86, 0.88, 0.90};
  std::vector<double> phiAbove, zSq, sigmaAbove, energyAbove;
  Json table = Json::array();
  for (const double phi : phis) {
    CurveSpec s;
    s.name = fmt::format("jamming_scan_phi{:.2f}", phi);
    s.n = 500;
    s.phi = phi;
    s.damping = 2.0;
    s.dt = 0.02;
    s.rates = {3e-4, 1e-3};
    s.transientStrain = 1.0;
    s.measureStrain = 3.0;
    check.curves.push_back(runCurve(s, dir, progress));
    const CurvePoint& low = check.curves.back().points[0];
    table.push_back(Json{{"phi", phi}, {"z", valueJson(low.z)}, {"sigma_y", valueJson(low.stress)},
                         {"E_y", valueJson(low.energy)}});
    if (low.z.mean > 4.0) {
      phiAbove.push_back(phi);
      zSq.push_back((low.z.mean - 4.0) * (low.z.mean - 4.0));
      sigmaAbove.push_back(low.stress.mean);
      energyAbove.push_back(low.energy.mean);
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double phiJz = nan, zeta0 = nan, phiJs = nan, alpha = nan, beta = nan;
  if (phiAbove.size() >= 2) {
    const auto [a, b] = lineFit(phiAbove, zSq);
    phiJz = -a / b;
    zeta0 = std::sqrt(b);
    const auto [c, d] = lineFit(phiAbove, sigmaAbove);
    phiJs = -c / d;
    std::vector<double> dphi, sig, en;
    for (std::size_t i = 0; i < phiAbove.size(); ++i) {
      if (phiAbove[i] > phiJz) {
        dphi.push_back(phiAbove[i] - phiJz);
        sig.push_back(sigmaAbove[i]);
        en.push_back(energyAbove[i]);
      }
    }
    if (dphi.size() >= 2) {
      alpha = logLogSlope(dphi, sig);
      beta = logLogSlope(dphi, en);
    }
  }
  check.measured = Json{{"points", table},  {"phi_J_from_z", phiJz}, {"zeta0", zeta0},
                        {"phi_J_from_sigma_y", phiJs}, {"alpha", alpha}, {"beta", beta}};
  check.pass = std::abs(phiJz - 0.843) <= 0.02 && std::abs(phiJs - 0.843) <= 0.02;
  finish(check);
  return check;
}

// Flow curves at three attractions on a common grid of gdot / u (tau_a ~ 1/u): the low-rate
// energy per u^2, the rate where z falls through 4 per u, the rate of the minimum stress and of
// the mu peak per u.
CheckResult checkAttractionScaling(const std::string& dir, bool progress) {
  CheckResult check;
  check.name = "attraction_scaling";
  check.claim =
      "phi < phi_J: E_y ~ -u^2 (|E_y|/u^2 collapses across u); tau_a ~ 1/u (curves collapse "
      "against gdot tau_a); mu peaks near gdot*";
  check.paper = Json{{"E_over_u2z_low_rate", -1.0}, {"tau_a_times_u", "constant"}};
  check.criterion =
      "|E_y|/u^2 within 15 % of its mean across u = 0.02, 0.05, 0.1; the rate where z falls "
      "through 4, divided by u, within a factor 1.5 of its geometric mean";
  const std::vector<double> grid = {0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0};
  Json perU = Json::array();
  std::vector<double> eOverU2, zCrossOverU;
  for (const double u : {0.02, 0.05, 0.1}) {
    CurveSpec s;
    s.name = fmt::format("attraction_u{:.2f}", u);
    s.n = 1000;
    s.phi = 0.70;
    s.u = u;
    s.damping = 0.5;
    s.dt = 0.05;
    for (const double g : grid) s.rates.push_back(g * u);
    s.transientStrain = 2.0;
    s.measureStrain = 4.0;
    check.curves.push_back(runCurve(s, dir, progress));
    const Curve& c = check.curves.back();
    const CurvePoint& low = c.points.front();
    eOverU2.push_back(-low.energy.mean / (u * u));
    // rate where z falls through 4, log-interpolated; NaN when it stays above
    double cross = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
      const double z0 = c.points[i].z.mean, z1 = c.points[i + 1].z.mean;
      if (z0 >= 4.0 && z1 < 4.0) {
        const double t = (z0 - 4.0) / (z0 - z1);
        cross = std::exp(std::log(c.points[i].rate) +
                         t * (std::log(c.points[i + 1].rate) - std::log(c.points[i].rate)));
        break;
      }
    }
    zCrossOverU.push_back(cross / u);
    std::size_t muPeak = 0;
    for (std::size_t i = 1; i < c.points.size(); ++i) {
      if (c.points[i].pressure.mean > 0 && c.points[i].mu.mean > c.points[muPeak].mu.mean) muPeak = i;
    }
    const std::size_t sMin = argMinStress(c);
    perU.push_back(Json{{"u", u},
                        {"E_y_over_u2", -eOverU2.back()},
                        {"E_y_over_u2_z", low.energy.mean / (u * u * low.z.mean)},
                        {"z_low", valueJson(low.z)},
                        {"rate_z_crosses_4", cross},
                        {"rate_z_crosses_4_over_u", cross / u},
                        {"rate_of_min_stress", c.points[sMin].rate},
                        {"dip_sigmas", dipSigmas(c)},
                        {"rate_of_mu_peak", c.points[muPeak].rate}});
  }
  double mean = 0.0, logMean = 0.0;
  for (std::size_t i = 0; i < eOverU2.size(); ++i) {
    mean += eOverU2[i] / static_cast<double>(eOverU2.size());
    logMean += std::log(zCrossOverU[i]) / static_cast<double>(zCrossOverU.size());
  }
  double eSpread = 0.0, crossSpread = 1.0;
  for (std::size_t i = 0; i < eOverU2.size(); ++i) {
    eSpread = std::max(eSpread, std::abs(eOverU2[i] / mean - 1.0));
    const double f = std::exp(std::abs(std::log(zCrossOverU[i]) - logMean));
    crossSpread = std::isfinite(f) ? std::max(crossSpread, f) : f;
  }
  const bool pass = eSpread <= 0.15 && std::isfinite(crossSpread) && crossSpread <= 1.5;
  check.measured = Json{{"per_u", perU},
                        {"E_over_u2_max_relative_deviation", eSpread},
                        {"z_cross_over_u_max_factor", crossSpread}};
  check.pass = pass;
  finish(check);
  return check;
}

namespace {
// Rate where z falls through 4, log-interpolated between grid points; NaN when it never does.
double zCrossing(const Curve& c) {
  for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
    const double z0 = c.points[i].z.mean, z1 = c.points[i + 1].z.mean;
    if (z0 >= 4.0 && z1 < 4.0) {
      const double t = (z0 - 4.0) / (z0 - z1);
      return std::exp(std::log(c.points[i].rate) +
                      t * (std::log(c.points[i + 1].rate) - std::log(c.points[i].rate)));
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

// tau_a ~ 1/u where the flow curve is non-monotonic (phi = 0.75, b = 0.1, small u): on a common
// grid of gdot / u the minimum and the fall of z through 4 sit at the same gdot / u.
CheckResult checkTauACollapse(const std::string& dir, bool progress) {
  CheckResult check;
  check.name = "tau_a_collapse";
  check.claim = "the flow-curve minimum gdot* and the drop of z scale with u (tau_a ~ 1/u)";
  check.paper = Json{{"tau_a_times_u", "constant"}};
  check.criterion =
      "on the common gdot/u grid the stress minimum of every u lies within one grid point of "
      "the others, and the rate where z falls through 4, divided by u, within a factor 1.5 of "
      "its geometric mean";
  const std::vector<double> grid = {0.05, 0.12, 0.24, 0.5, 1.0, 2.0};
  Json perU = Json::array();
  std::vector<double> crossOverU;
  std::size_t minIndexLo = grid.size(), minIndexHi = 0;
  for (const double u : {0.0025, 0.005, 0.01}) {
    CurveSpec s;
    s.name = fmt::format("tau_a_u{:.4f}", u);
    s.n = 1000;
    s.phi = 0.75;
    s.u = u;
    s.damping = 0.1;
    s.dt = 0.05;
    for (const double g : grid) s.rates.push_back(g * u);
    s.transientStrain = 2.0;
    s.measureStrain = 4.0;
    check.curves.push_back(runCurve(s, dir, progress));
    const Curve& c = check.curves.back();
    const std::size_t k = argMinStress(c);
    minIndexLo = std::min(minIndexLo, k);
    minIndexHi = std::max(minIndexHi, k);
    crossOverU.push_back(zCrossing(c) / u);
    perU.push_back(Json{{"u", u},
                        {"rate_of_min_stress_over_u", grid[k]},
                        {"dip_sigmas", dipSigmas(c)},
                        {"sigma_min_over_u", c.points[k].stress.mean / u},
                        {"rate_z_crosses_4_over_u", crossOverU.back()}});
  }
  double logMean = 0.0;
  for (const double x : crossOverU) logMean += std::log(x) / static_cast<double>(crossOverU.size());
  double spread = 1.0;
  for (const double x : crossOverU) {
    const double f = std::exp(std::abs(std::log(x) - logMean));
    spread = std::isfinite(f) ? std::max(spread, f) : f;
  }
  check.measured = Json{{"per_u", perU}, {"z_cross_over_u_max_factor", spread}};
  check.pass = minIndexHi - minIndexLo <= 1 && std::isfinite(spread) && spread <= 1.5;
  finish(check);
  return check;
}

// Damping: the dip of the flow curve gets deeper as b falls.
CheckResult checkDamping(const std::string& dir, bool progress) {
  CheckResult check;
  check.name = "damping";
  check.claim = "smaller damping b makes the non-monotonicity stronger";
  check.criterion =
      "relative dip depth (sigma_low_max - sigma_min)/sigma_low_max decreases with b over "
      "b = 0.1, 0.5, 2, and the curve at b = 0.1 has a dip of more than 3 sem";
  Json perB = Json::array();
  std::vector<double> depth;
  double dipSmallB = 0.0;
  for (const double b : {0.1, 0.5, 2.0}) {
    CurveSpec s;
    s.name = fmt::format("damping_b{:.1f}", b);
    s.n = 1000;
    s.phi = kNonMonotonic.phi;
    s.u = kNonMonotonic.u;
    s.damping = b;
    s.dt = b <= 1.0 ? 0.05 : 0.02;
    s.rates.assign(std::begin(kDampingRates), std::end(kDampingRates));
    s.transientStrain = 2.0;
    s.measureStrain = 4.0;
    check.curves.push_back(runCurve(s, dir, progress));
    const Curve& c = check.curves.back();
    depth.push_back(dipDepth(c));
    if (b == 0.1) dipSmallB = dipSigmas(c);
    perB.push_back(Json{{"b", b}, {"dip_depth", depth.back()}, {"dip_sigmas", dipSigmas(c)},
                        {"rate_of_min_stress", c.points[argMinStress(c)].rate}});
  }
  check.measured = Json{{"per_b", perB}};
  check.pass = depth[0] > depth[1] && depth[1] >= depth[2] && dipSmallB > 3.0;
  finish(check);
  return check;
}

// Attraction at low phi: tensile (negative) pressure at low rates.
CheckResult checkNegativePressure(const std::string& dir, bool progress) {
  CheckResult check;
  check.name = "negative_pressure";
  check.claim = "at low phi with attraction the pressure is negative in a window of low rates";
  check.criterion = "pressure below 0 by more than 3 sem at one or more low rates (phi = 0.55)";
  CurveSpec s;
  s.name = "negative_pressure";
  s.n = 1000;
  s.phi = 0.55;
  s.u = 0.05;
  s.damping = 0.5;
  s.dt = 0.05;
  s.rates = {1e-3, 3e-3, 1e-2, 3e-2};
  s.transientStrain = 2.0;
  s.measureStrain = 4.0;
  check.curves.push_back(runCurve(s, dir, progress));
  Json pressures = Json::array();
  bool negative = false;
  for (const auto& p : check.curves[0].points) {
    pressures.push_back(Json{{"rate", p.rate}, {"pressure", valueJson(p.pressure)}});
    if (p.pressure.mean + 3 * p.pressure.sem < 0) negative = true;
  }
  check.measured = Json{{"pressure", pressures}};
  check.pass = negative;
  finish(check);
  return check;
}

Json runValidation(const std::string& dir, bool quick, bool progress,
                   const std::vector<std::string>& only) {
  using CheckFn = CheckResult (*)(const std::string&, bool);
  const std::vector<std::pair<std::string, CheckFn>> all = {
      {"bagnold", checkBagnold},
      {"jamming_bracket", checkJammingBracket},
      {"attractive_yield", checkAttractiveYield},
      {"non_monotonic", checkNonMonotonic},
      {"bagnold_b2", checkBagnoldPaperDamping},
      {"jamming_scan", checkJammingScan},
      {"attraction_scaling", checkAttractionScaling},
      {"damping", checkDamping},
      {"tau_a_collapse", checkTauACollapse},
      {"negative_pressure", checkNegativePressure}};
  constexpr std::size_t kQuickCount = 4;
  std::vector<CheckFn> checks;
  std::string names;
  for (const auto& [name, fn] : all) names += (names.empty() ? "" : ", ") + name;
  for (const auto& want : only) {
    bool found = false;
    for (const auto& [name, fn] : all) found = found || name == want;
    if (!found)
      throw std::invalid_argument(
          fmt::format("validate --only {} is not a check; allowed: {}", want, names));
  }
  for (std::size_t i = 0; i < all.size(); ++i) {
    const bool wanted = only.empty() ? (i < kQuickCount || !quick)
                                     : std::find(only.begin(), only.end(), all[i].first) != only.end();
    if (wanted) checks.push_back(all[i].second);
  }
  Json summary;
  summary["command"] = "validate";
  summary["quick"] = quick;
  Json results = Json::array();
  double cpu = 0.0;
  int passed = 0;
  for (const CheckFn fn : checks) {
    const CheckResult r = fn(dir, progress);
    cpu += r.cpuSeconds;
    passed += r.pass ? 1 : 0;
    results.push_back(checkJson(r));
    if (progress)
      std::fprintf(stderr, "validate: %-20s %s  (%.0f CPU s)\n", r.name.c_str(),
                   r.pass ? "pass" : "FAIL", r.cpuSeconds);
    summary["checks"] = results;
    summary["passed"] = passed;
    summary["total"] = static_cast<int>(results.size());
    summary["cpu_seconds"] = cpu;
    writeJsonFile(dir, summary);  // after every check, so a long run shows its progress
  }
  return summary;
}

}  // namespace rheoband::coupling
