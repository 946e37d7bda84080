#pragma once
// The validation suite: runs the engine on the paper's questions (Irani, Chaudhuri, Heussinger)
// and puts each measured number beside the paper's. `rheoband validate [--quick]` writes every
// check's numbers, the paper's value, pass/fail and CPU seconds to DIR/summary.json; the quick
// checks are also a ctest (tests/validation). docs/validation.md shows the results.
#include <string>
#include <utility>
#include <vector>

#include "coupling/summary.hpp"

namespace rheoband::coupling {

// One flow curve of the suite: a single-threaded `flowcurve` run at small N.
struct CurveSpec {
  std::string name;  // sub-directory of the output
  int n = 500;
  double phi = 0.75;
  double u = 0.0;
  double damping = 2.0;
  double dt = 0.02;
  std::vector<double> rates;
  double transientStrain = 2.0;
  double measureStrain = 4.0;
  long long seed = 1;
};

struct Value {
  double mean = 0.0;
  double sem = 0.0;
};

struct CurvePoint {
  double rate = 0.0;
  Value stress, pressure, energy, z, zRep, zAtt, mu;
  bool stationary = true;
};

struct Curve {
  CurveSpec spec;
  std::vector<CurvePoint> points;  // in the order of spec.rates
  double cpuSeconds = 0.0;         // process CPU time of the run (user + system)
};

// Runs `spec` with `rheoband flowcurve` semantics into DIR/spec.name (fresh; one thread).
Curve runCurve(const CurveSpec& spec, const std::string& dir, bool progress);

struct CheckResult {
  std::string name;
  std::string claim;      // what the paper says, in words
  Json paper;             // the paper's number(s), when it gives one
  std::string criterion;  // what "pass" means here
  Json measured;          // the numbers this run measured
  bool pass = false;
  double cpuSeconds = 0.0;
  std::vector<Curve> curves;
};

Json checkJson(const CheckResult& check);

// Quick checks (each a few tens of CPU seconds; together the ctest with label `unit`).
CheckResult checkBagnold(const std::string& dir, bool progress);
CheckResult checkJammingBracket(const std::string& dir, bool progress);
CheckResult checkAttractiveYield(const std::string& dir, bool progress);
CheckResult checkNonMonotonic(const std::string& dir, bool progress);

// Slow checks (label `validation`, `rheoband validate` without --quick).
CheckResult checkBagnoldPaperDamping(const std::string& dir, bool progress);  // b = 2
CheckResult checkJammingScan(const std::string& dir, bool progress);
CheckResult checkAttractionScaling(const std::string& dir, bool progress);  // E ~ u^2, tau_a ~ 1/u, mu peak
CheckResult checkDamping(const std::string& dir, bool progress);
CheckResult checkTauACollapse(const std::string& dir, bool progress);  // phi 0.75, b 0.1, small u
CheckResult checkNegativePressure(const std::string& dir, bool progress);

// Runs the quick checks, or all of them (or only those named in `only`), and writes
// DIR/summary.json; returns it. An unknown name in `only` is std::invalid_argument.
Json runValidation(const std::string& dir, bool quick, bool progress,
                   const std::vector<std::string>& only = {});

// Least-squares slope of log(y) against log(x) (tests recompute it independently).
double logLogSlope(const std::vector<double>& x, const std::vector<double>& y);

// Linear least squares y = a + b x; returns {a, b} (the suite's and the paper checks' one line fit).
std::pair<double, double> lineFit(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace rheoband::coupling
