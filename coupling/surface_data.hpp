#pragma once
// A measured phi x rate surface of steady shear: the file `surface.json` that `rheoband surface`
// writes and the two-field continuum model reads. Keys: `phi` [m] and `rate` [n], each
// increasing; `stress_xy`, `pressure`, `stress_xy_sem`, `pressure_sem`, each [m][n] (row i at
// phi[i], column j at rate[j]); `scene`, the resolved scene text of the runs.
//
// `pressure` is the normal stress sigma_yy along the gradient direction, compressive positive,
// kinetic part included: under Lees-Edwards shear the y-momentum balance makes it uniform across
// the gradient direction in steady state, so it is the normal stress that balances across bands.
// (It is not the `pressure` of a shear summary, which is (sigma_xx + sigma_yy) / 2.)
#include <string>
#include <vector>

#include "coupling/summary.hpp"

namespace rheoband::coupling {

struct Surface {
  std::vector<double> phi;   // m volume (area) fractions, increasing
  std::vector<double> rate;  // n shear rates, increasing
  std::vector<std::vector<double>> stressXy, stressXySem;  // [m][n]
  std::vector<std::vector<double>> pressure, pressureSem;  // [m][n], sigma_yy compressive positive
  std::string scene;
};

Json surfaceJson(const Surface& surface);

// Checks the shape (m, n >= 2, every table m x n), that phi and rate increase, and that every
// value is finite (sems >= 0); a violation is a one-line std::invalid_argument naming `origin`,
// the key and what is allowed.
Surface surfaceFromJson(const Json& json, const std::string& origin);
Surface readSurfaceFile(const std::string& path);

}  // namespace rheoband::coupling
