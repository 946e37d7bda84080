#include "coupling/paper_checks.hpp"
#include "coupling/validate.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include <fmt/format.h>

namespace rheoband::coupling {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPaperU = 2e-4;
constexpr double kCollapseU = 7e-4;
// One step of the half-decade rate grid (3e-5 / 1e-5 = 3, 1e-4 / 3e-5 = 3.33), with room.
constexpr double kGridStep = 3.5;

Json ms(const MeasuredValue& v) { return meanSem(v.mean, v.sem); }
Json number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

bool reads(const PaperRunSpec& s, const std::string& check) {
  return std::find(s.checks.begin(), s.checks.end(), check) != s.checks.end();
}

// Starts a check: counts its planned and finished runs; pending unless all are finished.
PaperCheck begin(const CampaignData& data, const std::string& name) {
  PaperCheck c;
  c.name = name;
  for (const auto& s : data.planned) c.runsPlanned += reads(s, name);
  Json unsteady = Json::array();
  for (const auto& r : data.finished) {
    if (!reads(r.spec, name)) continue;
    ++c.runsFinished;
    if (!r.stationary) unsteady.push_back(r.spec.key());
  }
  c.verdict = Verdict::Pending;
  c.notStationary = unsteady;
  return c;
}

bool complete(const PaperCheck& c) { return c.runsPlanned > 0 && c.runsFinished >= c.runsPlanned; }

using Getter = std::function<MeasuredValue(const PaperRunResult&)>;
const Getter kStress = [](const PaperRunResult& r) { return r.stress; };
const Getter kPressure = [](const PaperRunResult& r) { return r.pressure; };
const Getter kZ = [](const PaperRunResult& r) { return r.z; };
const Getter kMu = [](const PaperRunResult& r) { return r.mu; };

// The finished runs of one (phi, u) read by `check`, by increasing rate.
std::vector<const PaperRunResult*> curveRuns(const CampaignData& data, const std::string& check,
                                             double phi, double u) {
  std::vector<const PaperRunResult*> out;
  for (const auto& r : data.finished) {
    if (reads(r.spec, check) && std::abs(r.spec.phi - phi) < 1e-9 && std::abs(r.spec.u - u) < 1e-12)
      out.push_back(&r);
  }
  std::sort(out.begin(), out.end(), [](auto* a, auto* b) { return a->spec.rate < b->spec.rate; });
  return out;
}

// One sample per rate; the seeds of a rate combined by combineSeedValues (their mean, with the
// larger of the seed-to-seed and the block errors).
std::vector<CurveSample> samples(const std::vector<const PaperRunResult*>& runs, const Getter& get) {
  std::vector<CurveSample> out;
  for (std::size_t i = 0; i < runs.size();) {
    std::vector<particle::MeanSem> seeds;
    std::size_t j = i;
    for (; j < runs.size() && runs[j]->spec.rate == runs[i]->spec.rate; ++j) {
      const MeasuredValue v = get(*runs[j]);
      seeds.push_back({v.mean, v.sem});
    }
    const particle::MeanSem m = seeds.size() == 1 ? seeds.front() : combineSeedValues(seeds);
    out.push_back({runs[i]->spec.rate, {m.mean, m.sem}});
    i = j;
  }
  return out;
}

std::vector<double> phisOf(const CampaignData& data, const std::string& check, double u) {
  std::vector<double> phis;
  for (const auto& s : data.planned) {
    if (!reads(s, check) || std::abs(s.u - u) > 1e-12) continue;
    if (std::none_of(phis.begin(), phis.end(), [&](double p) { return std::abs(p - s.phi) < 1e-9; }))
      phis.push_back(s.phi);
  }
  std::sort(phis.begin(), phis.end());
  return phis;
}

double slopeLogLog(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0)) return kNaN;
    lx.push_back(std::log(x[i]));
    ly.push_back(std::log(y[i]));
  }
  if (lx.size() < 2) return kNaN;
  return lineFit(lx, ly).second;
}

double combinedSem(const MeasuredValue& a, const MeasuredValue& b) { return std::hypot(a.sem, b.sem); }

// Rate where z falls through 4 (log-interpolated), NaN when it does not.
double zCrossing(const std::vector<CurveSample>& z) {
  for (std::size_t i = 0; i + 1 < z.size(); ++i) {
    const double z0 = z[i].value.mean, z1 = z[i + 1].value.mean;
    if (z0 >= 4.0 && z1 < 4.0) {
      const double t = (z0 - 4.0) / (z0 - z1);
      return std::exp(std::log(z[i].rate) + t * (std::log(z[i + 1].rate) - std::log(z[i].rate)));
    }
  }
  return kNaN;
}

}  // namespace

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Pass: return "pass";
    case Verdict::Fail: return "fail";
    case Verdict::Pending: return "pending";
  }
  return "pending";
}

Json paperCheckJson(const PaperCheck& c) {
  Json j{{"name", c.name},
         {"claim", c.claim},
         {"paper", c.paper},
         {"criterion", c.criterion},
         {"verdict", verdictName(c.verdict)},
         {"runs_finished", c.runsFinished},
         {"runs_planned", c.runsPlanned},
         {"not_stationary", c.notStationary},
         {"measured", c.measured}};
  if (c.verdict == Verdict::Pending)
    j["status"] = fmt::format("pending: {} of {} runs", c.runsFinished, c.runsPlanned);
  return j;
}

CurveMinimum curveMinimum(const std::vector<CurveSample>& curve) {
  CurveMinimum m;
  for (std::size_t i = 1; i < curve.size(); ++i)
    if (curve[i].value.mean < curve[m.index].value.mean) m.index = i;
  if (m.index == 0 || m.index + 1 >= curve.size()) return m;
  const MeasuredValue& low = curve[m.index].value;
  double left = -std::numeric_limits<double>::infinity(), right = left;
  for (std::size_t i = 0; i < m.index; ++i)
    left = std::max(left, (curve[i].value.mean - low.mean) / combinedSem(curve[i].value, low));
  for (std::size_t i = m.index + 1; i < curve.size(); ++i)
    right = std::max(right, (curve[i].value.mean - low.mean) / combinedSem(curve[i].value, low));
  m.depthSigmas = std::min(left, right);
  return m;
}

PaperCheck checkPaperBagnold(const CampaignData& data) {
  PaperCheck c = begin(data, "bagnold");
  c.claim = "u = 0, phi = 0.65, b = 2: Bagnold scaling sigma ~ gdot^2";
  c.paper = Json{{"slope", 2.0}};
  c.criterion = "the log-log slope of sigma over one decade (three consecutive half-decade rates) "
                "within 0.1 of 2 somewhere in 1e-3 .. 1e-1";
  const auto curve = samples(curveRuns(data, c.name, 0.65, 0.0), kStress);
  Json windows = Json::array();
  bool any = false;
  for (std::size_t i = 0; i + 2 < curve.size(); ++i) {
    const double s = slopeLogLog({curve[i].rate, curve[i + 1].rate, curve[i + 2].rate},
                                 {curve[i].value.mean, curve[i + 1].value.mean, curve[i + 2].value.mean});
    windows.push_back(Json{{"rate_min", curve[i].rate}, {"rate_max", curve[i + 2].rate}, {"slope", number(s)}});
    any = any || std::abs(s - 2.0) <= 0.1;
  }
  Json sigma = Json::array();
  for (const auto& p : curve) sigma.push_back(Json{{"rate", p.rate}, {"stress_xy", ms(p.value)}});
  c.measured = Json{{"decade_slopes", windows}, {"sigma", sigma}};
  if (complete(c)) c.verdict = any ? Verdict::Pass : Verdict::Fail;
  return c;
}

PaperCheck checkYieldBelowPhiJ(const CampaignData& data) {
  PaperCheck c = begin(data, "yield_below_phi_j");
  c.claim = "u = 2e-4: a finite yield stress below phi_J (at phi 0.65 already), growing with phi";
  c.paper = Json{{"phi_J", kPaperPhiJ}, {"u", kPaperU}};
  c.criterion = "at each phi <= 0.82 the log-log slope of sigma between gdot = 1e-5 and 3e-5 below "
                "0.5 (Bagnold gives 2, a viscous branch 1), and sigma(1e-5) rising from each phi to "
                "the next by more than 2 combined sem";
  Json rows = Json::array();
  bool flat = true, rising = true;
  MeasuredValue previous{kNaN, kNaN};
  for (const double phi : phisOf(data, c.name, kPaperU)) {
    const auto curve = samples(curveRuns(data, c.name, phi, kPaperU), kStress);
    if (curve.size() < 2) continue;
    const double slope = slopeLogLog({curve[0].rate, curve[1].rate}, {curve[0].value.mean, curve[1].value.mean});
    flat = flat && std::isfinite(slope) && slope < 0.5;
    if (std::isfinite(previous.mean))
      rising = rising && curve[0].value.mean - previous.mean > 2.0 * combinedSem(curve[0].value, previous);
    previous = curve[0].value;
    rows.push_back(Json{{"phi", phi}, {"sigma_1e-5", ms(curve[0].value)}, {"sigma_3e-5", ms(curve[1].value)},
                        {"slope", number(slope)}});
  }
  c.measured = Json{{"per_phi", rows}};
  if (complete(c)) c.verdict = flat && rising ? Verdict::Pass : Verdict::Fail;
  return c;
}

PaperCheck checkIsostaticZ(const CampaignData& data) {
  PaperCheck c = begin(data, "isostatic_z");
  c.claim = "u = 2e-4, phi < phi_J: z_y slightly above z_iso = 4 (no rattlers), and z drops at large rates";
  c.paper = Json{{"z_iso", 4.0}};
  c.criterion = "z(1e-5) in [4, 4.5] at every phi <= 0.82, and z(1e-1) below z(1e-5)";
  Json rows = Json::array();
  bool ok = true;
  for (const double phi : phisOf(data, c.name, kPaperU)) {
    const auto curve = samples(curveRuns(data, c.name, phi, kPaperU), kZ);
    if (curve.size() < 2) continue;
    const MeasuredValue zy = curve.front().value, zFast = curve.back().value;
    ok = ok && zy.mean >= 4.0 && zy.mean <= 4.5 && zFast.mean < zy.mean;
    rows.push_back(Json{{"phi", phi}, {"z_y", ms(zy)}, {"z_fast", ms(zFast)}, {"rate_fast", curve.back().rate}});
  }
  c.measured = Json{{"per_phi", rows}};
  if (complete(c)) c.verdict = ok ? Verdict::Pass : Verdict::Fail;
  return c;
}

PaperCheck checkEnergyU2z(const CampaignData& data) {
  PaperCheck c = begin(data, "energy_u2z");
  c.claim = "u = 2e-4, phi < phi_J, small gdot: E = -eps u^2 z (eq. 4)";
  c.paper = Json{{"E_over_u2_z", -1.0}};
  c.criterion = "E / (u^2 z) at gdot = 1e-5 within 10 % of -1 at every phi <= 0.82";
  Json rows = Json::array();
  bool ok = true;
  for (const auto* r : [&] {
         std::vector<const PaperRunResult*> v;
         for (const auto& x : data.finished)
           if (reads(x.spec, c.name)) v.push_back(&x);
         std::sort(v.begin(), v.end(), [](auto* a, auto* b) { return a->spec.phi < b->spec.phi; });
         return v;
       }()) {
    const double u2 = r->spec.u * r->spec.u;
    const double ratio = r->energy.mean / (u2 * r->z.mean);
    // first-order error of a ratio of (correlated, here treated as independent) means
    const double sem = std::abs(ratio) * std::hypot(r->energy.sem / r->energy.mean, r->z.sem / r->z.mean);
    ok = ok && std::abs(ratio + 1.0) <= 0.1;
    rows.push_back(Json{{"phi", r->spec.phi}, {"E_over_u2_z", meanSem(ratio, sem)},
                        {"E", ms(r->energy)}, {"z", ms(r->z)}});
  }
  c.measured = Json{{"per_phi", rows}};
  if (complete(c)) c.verdict = ok ? Verdict::Pass : Verdict::Fail;
  return c;
}

PaperCheck checkPaperNegativePressure(const CampaignData& data) {
  PaperCheck c = begin(data, "negative_pressure");
  c.claim = "u = 2e-4, phi = 0.65: the pressure is negative in a window of rates";
  c.paper = Json{{"phi", 0.65}, {"u", kPaperU}};
  c.criterion = "P below 0 by more than 3 sem at one or more rates of 1e-5 .. 1e-1";
  const auto curve = samples(curveRuns(data, c.name, 0.65, kPaperU), kPressure);
  Json rows = Json::array();
  bool negative = false;
  for (const auto& p : curve) {
    negative = negative || p.value.mean + 3.0 * p.value.sem < 0.0;
    rows.push_back(Json{{"rate", p.rate}, {"pressure", ms(p.value)}});
  }
  c.measured = Json{{"pressure", rows}};
  if (complete(c)) c.verdict = negative ? Verdict::Pass : Verdict::Fail;
  return c;
}

PaperCheck checkPaperNonMonotonic(const CampaignData& data) {
  PaperCheck c = begin(data, "non_monotonic");
  c.claim = "u = 2e-4: sigma(gdot) has a minimum at gdot*(phi) below phi_J and none above "
            "(the dashed line of the phase diagram)";
  c.paper = Json{{"phi_J", kPaperPhiJ}};
  c.criterion = "an interior minimum deeper than 3 combined sem at every phi <= 0.82, none at "
                "phi >= 0.86 (0.84 lies within 0.003 of phi_J and is reported only); gdot*(phi) reported";
  Json rows = Json::array();
  bool ok = true;
  for (const double phi : phisOf(data, c.name, kPaperU)) {
    const auto curve = samples(curveRuns(data, c.name, phi, kPaperU), kStress);
    if (curve.size() < 3) continue;
    const CurveMinimum m = curveMinimum(curve);
    const bool dip = m.depthSigmas > 3.0;
    if (phi < kPaperPhiJ - 0.01) ok = ok && dip;
    if (phi > kPaperPhiJ + 0.01) ok = ok && !dip;
    rows.push_back(Json{{"phi", phi}, {"rate_star", dip ? Json(curve[m.index].rate) : Json(nullptr)},
                        {"sigma_min", ms(curve[m.index].value)}, {"depth_sem", number(m.depthSigmas)}});
  }
  c.measured = Json{{"per_phi", rows}};
  if (complete(c)) c.verdict = ok ? Verdict::Pass : Verdict::Fail;
  return c;
}

PaperCheck checkMuPeak(const CampaignData& data) {
  PaperCheck c = begin(data, "mu_peak");
  c.claim = "u = 2e-4, phi < phi_J: mu = sigma/P peaks near gdot*; no peak above phi_J";
  c.criterion = "at every phi with a minimum deeper than 3 sem, the rate of the largest mu (among "
                "points with P > 3 sem) within one grid step (factor 3.5) of gdot*; one such phi at least";
  Json rows = Json::array();
  bool ok = true;
  int withMinimum = 0;
  for (const double phi : phisOf(data, c.name, kPaperU)) {
    const auto runs = curveRuns(data, c.name, phi, kPaperU);
    const auto stress = samples(runs, kStress);
    const auto pressure = samples(runs, kPressure);
    const auto mu = samples(runs, kMu);
    if (stress.size() < 3) continue;
    const CurveMinimum m = curveMinimum(stress);
    std::size_t peak = mu.size();
    for (std::size_t i = 0; i < mu.size(); ++i) {
      if (!(pressure[i].value.mean > 3.0 * pressure[i].value.sem)) continue;
      if (peak == mu.size() || mu[i].value.mean > mu[peak].value.mean) peak = i;
    }
    Json row{{"phi", phi}, {"rate_mu_peak", peak < mu.size() ? Json(mu[peak].rate) : Json(nullptr)},
             {"mu_peak", peak < mu.size() ? ms(mu[peak].value) : Json(nullptr)}};
    if (m.depthSigmas > 3.0) {
      ++withMinimum;
      const double ratio = peak < mu.size() ? mu[peak].rate / stress[m.index].rate : kNaN;
      ok = ok && std::isfinite(ratio) && ratio <= kGridStep && ratio >= 1.0 / kGridStep;
      row["rate_star"] = stress[m.index].rate;
    }
    rows.push_back(row);
  }
  c.measured = Json{{"per_phi", rows}};
  if (complete(c)) c.verdict = ok && withMinimum > 0 ? Verdict::Pass : Verdict::Fail;
  return c;
}

PaperCheck checkPaperTauACollapse(const CampaignData& data) {
  PaperCheck c = begin(data, "tau_a_collapse");
  c.claim = "phi = 0.75: sigma_hat = sigma d/(eps u) collapses against gdot tau_a, tau_a ~ 1/u, "
            "between u = 2e-4 and 7e-4";
  c.paper = Json{{"tau_a_times_u", "constant"}, {"u", {kPaperU, kCollapseU}}};
  c.criterion = "on the common gdot/u grid up to gdot/u = 5: sigma/u of the two u within 20 % at "
                "every point, and the rate where z falls through 4, divided by u, within a factor 1.5";
  const auto lo = curveRuns(data, c.name, 0.75, kPaperU);
  const auto hi = curveRuns(data, c.name, 0.75, kCollapseU);
  Json rows = Json::array();
  double worst = 0.0;
  int common = 0;
  for (const auto& a : samples(lo, kStress)) {
    for (const auto& b : samples(hi, kStress)) {
      const double ga = a.rate / kPaperU, gb = b.rate / kCollapseU;
      if (std::abs(ga / gb - 1.0) > 1e-6 || ga > 5.0) continue;
      const double sa = a.value.mean / kPaperU, sb = b.value.mean / kCollapseU;
      worst = std::max(worst, std::abs(std::log(sa / sb)));
      ++common;
      rows.push_back(Json{{"rate_over_u", ga}, {"sigma_hat_u2e-4", meanSem(sa, a.value.sem / kPaperU)},
                          {"sigma_hat_u7e-4", meanSem(sb, b.value.sem / kCollapseU)}});
    }
  }
  const double crossLo = zCrossing(samples(lo, kZ)) / kPaperU;
  const double crossHi = zCrossing(samples(hi, kZ)) / kCollapseU;
  const double crossFactor = std::exp(std::abs(std::log(crossLo / crossHi)));
  c.measured = Json{{"points", rows},
                    {"max_sigma_hat_ratio", number(std::exp(worst))},
                    {"z_cross_rate_over_u", {number(crossLo), number(crossHi)}},
                    {"z_cross_factor", number(crossFactor)}};
  if (complete(c))
    c.verdict = common > 0 && std::exp(worst) <= 1.2 && std::isfinite(crossFactor) && crossFactor <= 1.5
                    ? Verdict::Pass
                    : Verdict::Fail;
  return c;
}

PaperCheck checkPaperJamming(const CampaignData& data) {
  PaperCheck c = begin(data, "jamming");
  c.claim = "u = 0: phi_J from z -> 4; delta z = zeta0 (phi - phi_J)^(1/2); sigma_y ~ dphi^alpha, "
            "E_y ~ dphi^beta above phi_J";
  c.paper = Json{{"phi_J", kPaperPhiJ}, {"zeta0", kPaperZeta0}, {"alpha", kPaperAlpha}, {"beta", kPaperBeta}};
  c.criterion = "gdot = 1e-5 stands for gdot -> 0; z without rattlers (final frame; the time-averaged "
                "z of all contacts when a run lacks the frame): phi_J "
                "from a fit of (z - 4)^2 = zeta0^2 (phi - phi_J) over z > 4 within 0.005 of 0.843, "
                "zeta0 within 10 %, alpha within 0.15 and beta within 0.3 (log-log fits against "
                "phi - phi_J over phi > phi_J)";
  std::vector<double> phiAbove, zSq, sigma, energy;
  Json rows = Json::array();
  double drift = 0.0;
  // z without rattlers (final frame) where every low-rate run has it, else the time-averaged z
  bool rattlerFree = true;
  for (const double phi : phisOf(data, c.name, 0.0)) {
    const auto runs = curveRuns(data, c.name, phi, 0.0);
    if (!runs.empty() && runs.front()->spec.rate < 1.5e-5)
      rattlerFree = rattlerFree && std::isfinite(runs.front()->zNoRattlers);
  }
  for (const double phi : phisOf(data, c.name, 0.0)) {
    const auto runs = curveRuns(data, c.name, phi, 0.0);
    if (runs.empty() || runs.front()->spec.rate > 1.5e-5) continue;
    const PaperRunResult& low = *runs.front();
    const double z = rattlerFree ? low.zNoRattlers : low.z.mean;
    Json row{{"phi", phi}, {"z", ms(low.z)}, {"z_no_rattlers", number(low.zNoRattlers)},
             {"sigma_y", ms(low.stress)}, {"E_y", ms(low.energy)}};
    if (runs.size() > 1) {
      row["sigma_1e-4"] = ms(runs[1]->stress);
      if (z > 4.0) drift = std::max(drift, std::abs(runs[1]->stress.mean / low.stress.mean - 1.0));
    }
    rows.push_back(row);
    if (z > 4.0) {
      phiAbove.push_back(phi);
      zSq.push_back((z - 4.0) * (z - 4.0));
      sigma.push_back(low.stress.mean);
      energy.push_back(low.energy.mean);
    }
  }
  double phiJ = kNaN, zeta0 = kNaN, alpha = kNaN, beta = kNaN, alphaPaperPhiJ = kNaN, betaPaperPhiJ = kNaN;
  if (phiAbove.size() >= 2) {
    const auto [a, b] = lineFit(phiAbove, zSq);
    phiJ = -a / b;
    zeta0 = b > 0 ? std::sqrt(b) : kNaN;
    auto exponents = [&](double pj, double& al, double& be) {
      std::vector<double> d, s, e;
      for (std::size_t i = 0; i < phiAbove.size(); ++i) {
        if (phiAbove[i] > pj) {
          d.push_back(phiAbove[i] - pj);
          s.push_back(sigma[i]);
          e.push_back(energy[i]);
        }
      }
      al = slopeLogLog(d, s);
      be = slopeLogLog(d, e);
    };
    exponents(phiJ, alpha, beta);
    exponents(kPaperPhiJ, alphaPaperPhiJ, betaPaperPhiJ);
  }
  c.measured = Json{{"points", rows},
                    {"z_used", rattlerFree ? "rattlers removed (final frame)" : "all contacts (time average)"},
                    {"phi_J", number(phiJ)},
                    {"zeta0", number(zeta0)},
                    {"alpha", number(alpha)},
                    {"beta", number(beta)},
                    {"alpha_at_paper_phi_J", number(alphaPaperPhiJ)},
                    {"beta_at_paper_phi_J", number(betaPaperPhiJ)},
                    {"sigma_change_1e-5_to_1e-4_max", number(drift)}};
  if (complete(c)) {
    const bool ok = std::abs(phiJ - kPaperPhiJ) <= 0.005 && std::abs(zeta0 / kPaperZeta0 - 1.0) <= 0.1 &&
                    std::abs(alpha - kPaperAlpha) <= 0.15 && std::abs(beta - kPaperBeta) <= 0.3;
    c.verdict = ok ? Verdict::Pass : Verdict::Fail;
  }
  return c;
}

PaperCheck checkLowRatePlateau(const CampaignData& data) {
  PaperCheck c = begin(data, "low_rate_plateau");
  c.claim = "u = 2e-4, phi 0.70 and 0.82: the flow curve reaches its yield plateau sigma_y = "
            "sigma(gdot -> 0) by the paper's lowest rates";
  c.paper = Json{{"rate_min", 1e-6}};
  c.criterion = "sigma(1e-6) and sigma(1e-5) within 10 % of each other at both phi";
  Json rows = Json::array();
  bool ok = true;
  for (const double phi : phisOf(data, c.name, kPaperU)) {
    const auto curve = samples(curveRuns(data, c.name, phi, kPaperU), kStress);
    if (curve.size() < 2) continue;
    const double change = curve.back().value.mean / curve.front().value.mean - 1.0;
    ok = ok && std::abs(change) <= 0.1;
    Json sig = Json::array();
    for (const auto& p : curve) sig.push_back(Json{{"rate", p.rate}, {"stress_xy", ms(p.value)}});
    rows.push_back(Json{{"phi", phi}, {"sigma", sig}, {"relative_change_1e-6_to_1e-5", number(change)}});
  }
  c.measured = Json{{"per_phi", rows}};
  if (complete(c)) c.verdict = ok ? Verdict::Pass : Verdict::Fail;
  return c;
}

std::vector<PaperCheck> runPaperChecks(const CampaignData& data) {
  return {checkPaperBagnold(data),     checkYieldBelowPhiJ(data),      checkIsostaticZ(data),
          checkEnergyU2z(data),        checkPaperNegativePressure(data), checkPaperNonMonotonic(data),
          checkMuPeak(data),           checkPaperTauACollapse(data),    checkPaperJamming(data),
          checkLowRatePlateau(data)};
}

}  // namespace rheoband::coupling
