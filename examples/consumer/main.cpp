// Uses the installed engine and solver as libraries: a short steady-shear run of the MD engine
// and one banded steady state of the continuum model, each checked against a number computed
// independently here. Prints the numbers; exits 1 when a check fails.
#include <cmath>
#include <cstdio>
#include <memory>

#include "continuum/steady.hpp"
#include "particle/shear_run.hpp"
#include "particle/simulation.hpp"

namespace {

namespace particle = rheoband::particle;
namespace continuum = rheoband::continuum;

int failures = 0;

void check(const char* what, double value, double expected, double tolerance) {
  const bool ok = std::abs(value - expected) <= tolerance;
  std::printf("%-48s %.12g (expected %.12g +- %.1g) %s\n", what, value, expected, tolerance,
              ok ? "ok" : "FAILED");
  if (!ok) ++failures;
}

// Eq. (1) of the model, V(r) for a pair of contact distance d, written out here.
double pairEnergy(double r, double d, double u) {
  const double x = r / d;
  if (x < 1.0 + u) return (1.0 - x) * (1.0 - x) - 2.0 * u * u;
  if (x < 1.0 + 2.0 * u) return -(1.0 + 2.0 * u - x) * (1.0 + 2.0 * u - x);
  return 0.0;
}

struct PairTotals {
  double energyPerParticle = 0.0;
  double contactsPerParticle = 0.0;  // z = 2 pairs / N
};

// Every pair of the sheared cell, the Lees-Edwards image written out: a partner one period up
// or down in y is shifted along x by the box's offset.
PairTotals allPairs(const particle::ParticleState& s, const particle::LeesEdwardsBox& box,
                    double u) {
  const double length = box.length();
  const std::size_t n = s.size();
  PairTotals t;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      if (dy > 0.5 * length) { dy -= length; dx -= box.wrappedOffset(); }
      if (dy < -0.5 * length) { dy += length; dx += box.wrappedOffset(); }
      dx -= length * std::round(dx / length);
      const double r = std::hypot(dx, dy), d = 0.5 * (s.diameter[i] + s.diameter[j]);
      if (r >= d * (1.0 + 2.0 * u)) continue;
      t.energyPerParticle += pairEnergy(r, d, u);
      t.contactsPerParticle += 2.0;
    }
  }
  t.energyPerParticle /= static_cast<double>(n);
  t.contactsPerParticle /= static_cast<double>(n);
  return t;
}

void shearRun() {
  particle::SystemParams system;
  system.n = 300;
  system.phi = 0.8;
  system.u = 0.05;
  system.damping = 0.5;
  system.relaxSteps = 300;
  particle::IntegratorParams integrator;
  integrator.dt = 0.05;
  particle::ShearRunOptions options;
  options.stages = {{1e-2, 0.2, 0.3}};
  options.progress = false;
  // At each sample of the measurement window: the engine's energy and contact number against
  // the sums over all pairs above.
  double worstEnergy = 0.0, worstContacts = 0.0;
  long long samples = 0;
  options.hook = [&](const particle::Simulation& sim, std::size_t) {
    const particle::Thermo engine = sim.thermo();
    const PairTotals here = allPairs(sim.state(), sim.box(), system.u);
    worstEnergy = std::max(worstEnergy, std::abs(engine.energyPerParticle - here.energyPerParticle));
    worstContacts = std::max(worstContacts, std::abs(engine.z() - here.contactsPerParticle));
    ++samples;
  };
  const particle::ShearRunResult run = particle::runShear(system, integrator, options);
  const auto& stage = run.stages.front();
  std::printf("shear run: N = %lld, rate %.3g, %lld steps, %lld samples\n", system.n, stage.rate,
              run.steps, samples);
  std::printf("  stress_xy = %.6g +- %.2g, z = %.4g\n", stage.means.at("stress_xy").mean,
              stage.means.at("stress_xy").sem, stage.means.at("z").mean);
  check("max |energy/N - all-pairs sum| over samples", worstEnergy, 0.0, 1e-12);
  check("max |z - all-pairs count| over samples", worstContacts, 0.0, 1e-12);
  check("samples in the measurement window > 0", samples > 0 ? 1.0 : 0.0, 1.0, 0.0);
}

// The cubic sigma = 1 + (g - 2)^3 - (g - 2) with constant kappa: by its symmetry about g = 2 the
// banded state selects sigma = 1 exactly, with plateaus at 1 and 3, the lever rule for the
// fluid fraction and tanh interfaces of width sqrt(2 kappa) (docs/continuum.md, "Derivations").
void continuumPrediction() {
  const double kappa = 1e-2, height = 70.0 * std::sqrt(2.0 * kappa), rate = 2.4;
  continuum::SteadyProblem problem;
  problem.curve = std::make_shared<continuum::CubicCurve>(1.0, 1.0, 1.0, 2.0);
  problem.gradient.kappa0 = kappa;
  problem.height = height;
  problem.rate = rate;
  const continuum::SteadyResult r = continuum::solveSteady(problem);
  std::printf("continuum: banded %s, %d cells, %ld Newton iterations\n", r.banded ? "yes" : "no",
              r.cells, r.newtonIterations);
  check("selected stress", r.selectedStress, 1.0, 1e-10);
  check("rate of the slow band", r.rateLow, 1.0, 1e-8);
  check("rate of the fast band", r.rateHigh, 3.0, 1e-8);
  check("fluid fraction (lever rule 0.7)", r.fractionHigh, (rate - 1.0) / 2.0, 1e-8);
  check("interface width / sqrt(2 kappa)", r.interfaceWidth / std::sqrt(2.0 * kappa), 1.0, 0.01);
}

}  // namespace

int main() {
  shearRun();
  continuumPrediction();
  std::printf("%s\n", failures == 0 ? "all checks passed" : "some checks FAILED");
  return failures == 0 ? 0 : 1;
}
