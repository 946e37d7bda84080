#pragma once
// The final configuration a run keeps in its H5MD file (shear.h5), and the contact numbers of that
// configuration with and without rattlers.
#include <string>
#include <vector>

namespace rheoband::coupling {

struct FinalFrame {
  std::vector<double> x, y, diameter;  // positions in the cell [0, L)^2
  double length = 0.0;
  double strain = 0.0;  // of the Lees-Edwards images at the frame's time
};

// Reads /particles/all/{position,diameter}, the box edge and the strain at the frame's time (the
// last sampled strain advanced at the run's rate). std::invalid_argument naming the file when a
// part is missing.
FinalFrame readFinalFrame(const std::string& h5mdPath);

struct ContactNumbers {
  double z = 0.0;            // 2 contacts / N, every particle counted
  double zNoRattlers = 0.0;  // the same over the particles left after removing rattlers
  long long rattlers = 0;
};

// Contacts as the summary counts them: r <= d_ij (repulsive) or d_ij < r < d_ij (1 + 2u)
// (attractive). Rattlers: particles with fewer than 3 contacts (d + 1 in two dimensions), removed
// one sweep after another (a removal can make a neighbour a rattler) until none is left.
ContactNumbers contactNumbers(const FinalFrame& frame, double u);

}  // namespace rheoband::coupling
