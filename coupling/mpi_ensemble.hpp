#pragma once
// Ensembles over MPI: `mpirun -n K rheoband flowcurve|surface ...` spreads the independent runs
// of a sweep (runSweep) over K processes. Run j goes to rank j % K; each rank runs its share on
// its threads as the single process does, writes each run's own folder, and sends its points to
// rank 0, which alone writes the command's files. A run's numbers do not depend on the process
// that ran it, so the files are the single process's, bit for bit; the summary adds `mpi_ranks`
// and `run_ranks`.
//
// MPI is optional at build time (RHEOBAND_HAVE_MPI, on where CMake finds it) and is started only
// when the program was launched by mpirun or srun; otherwise every function here is the single
// process: rank 0 of 1.
#include <string>
#include <vector>

#include "coupling/flowcurve.hpp"

namespace rheoband::coupling::ensemble {

// Starts MPI in the program's main when launched by mpirun/srun; finalizes it on destruction.
class MpiRuntime {
 public:
  MpiRuntime(int& argc, char**& argv);
  ~MpiRuntime();
  MpiRuntime(const MpiRuntime&) = delete;
  MpiRuntime& operator=(const MpiRuntime&) = delete;
};

int rank();
int ranks();
inline bool isOutputRank() { return rank() == 0; }

// Whether this process runs job j of a sweep.
inline bool runsJob(std::size_t job) { return job % static_cast<std::size_t>(ranks()) == static_cast<std::size_t>(rank()); }

// Brings the points and errors of every rank's jobs to rank 0 (each rank holds those of its own
// jobs; the others are left as they are). Called by every rank; without MPI it does nothing.
void gatherSweep(std::vector<SweepPoint>& points, std::vector<std::string>& errors);

// Waits for every rank (without MPI: returns at once).
void barrier();

// The rank of each of `jobs` runs (job % ranks).
std::vector<int> jobRanks(std::size_t jobs);

}  // namespace rheoband::coupling::ensemble
