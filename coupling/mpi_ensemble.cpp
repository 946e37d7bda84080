#include "coupling/mpi_ensemble.hpp"

#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#ifdef RHEOBAND_HAVE_MPI
#include <mpi.h>
#endif

namespace rheoband::coupling::ensemble {

namespace {

int gRank = 0;
int gRanks = 1;
bool gStarted = false;

// Launched by a process manager (OpenMPI's mpirun, PMI/PMIx as under srun)?
bool launchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

#ifdef RHEOBAND_HAVE_MPI
// The keys of a stage's means, in a fixed order: the sampled series, then the derived two.
std::vector<std::string> meanKeys() {
  std::vector<std::string> keys = particle::thermoNames();
  keys.push_back("mu");
  keys.push_back("inertial_number");
  return keys;
}

void pack(const SweepPoint& p, std::vector<double>& out) {
  const auto& s = p.window.stage;
  const auto keys = meanKeys();
  if (s.means.size() != keys.size()) {
    throw std::logic_error(fmt::format("sweep point with {} means, {} expected", s.means.size(), keys.size()));
  }
  out.insert(out.end(), {s.rate, static_cast<double>(s.steps), static_cast<double>(s.firstSample),
                         static_cast<double>(s.samples), s.wallSeconds, s.nsPerParticleStep});
  for (const auto& k : keys) {
    const auto& m = s.means.at(k);
    out.push_back(m.mean);
    out.push_back(m.sem);
  }
  out.insert(out.end(), {static_cast<double>(p.window.judgement.start), p.window.judgement.driftSigma,
                         p.window.judgement.stationary ? 1.0 : 0.0, p.window.startStrain,
                         static_cast<double>(p.seed)});
}

SweepPoint unpack(const double*& in) {
  SweepPoint p;
  auto& s = p.window.stage;
  s.rate = *in++;
  s.steps = static_cast<long long>(*in++);
  s.firstSample = static_cast<long long>(*in++);
  s.samples = static_cast<long long>(*in++);
  s.wallSeconds = *in++;
  s.nsPerParticleStep = *in++;
  for (const auto& k : meanKeys()) {
    const double mean = *in++;
    const double sem = *in++;
    s.means[k] = {mean, sem};
  }
  p.window.judgement.start = static_cast<std::size_t>(*in++);
  p.window.judgement.driftSigma = *in++;
  p.window.judgement.stationary = *in++ != 0.0;
  p.window.startStrain = *in++;
  p.seed = static_cast<std::uint64_t>(*in++);
  return p;
}
#endif

}  // namespace

MpiRuntime::MpiRuntime(int& argc, char**& argv) {
#ifdef RHEOBAND_HAVE_MPI
  if (!launchedByMpi()) return;
  int provided = 0;
  // only the main thread calls MPI; the runs' threads never do
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &gRank);
  MPI_Comm_size(MPI_COMM_WORLD, &gRanks);
  gStarted = true;
#else
  (void)argc;
  (void)argv;
  (void)launchedByMpi;
#endif
}

MpiRuntime::~MpiRuntime() {
#ifdef RHEOBAND_HAVE_MPI
  if (gStarted) MPI_Finalize();
#endif
}

int rank() { return gRank; }
int ranks() { return gRanks; }

void barrier() {
#ifdef RHEOBAND_HAVE_MPI
  if (gStarted && gRanks > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

std::vector<int> jobRanks(std::size_t jobs) {
  std::vector<int> r(jobs);
  for (std::size_t j = 0; j < jobs; ++j) r[j] = static_cast<int>(j % static_cast<std::size_t>(gRanks));
  return r;
}

void gatherSweep(std::vector<SweepPoint>& points, std::vector<std::string>& errors) {
#ifdef RHEOBAND_HAVE_MPI
  if (!gStarted || gRanks == 1) return;
  constexpr int kPointsTag = 1, kErrorsTag = 2;
  const std::size_t jobs = points.size();
  if (gRank != 0) {
    // per own job: its index, whether it failed, then the point (or nothing)
    std::vector<double> buffer;
    std::string messages;  // "job\tmessage\n" per failed job
    for (std::size_t job = 0; job < jobs; ++job) {
      if (!runsJob(job)) continue;
      if (!errors[job].empty()) {
        std::string line = errors[job];
        for (char& c : line) c = c == '\n' ? ' ' : c;
        messages += fmt::format("{}\t{}\n", job, line);
        continue;
      }
      buffer.push_back(static_cast<double>(job));
      pack(points[job], buffer);
    }
    MPI_Send(buffer.data(), static_cast<int>(buffer.size()), MPI_DOUBLE, 0, kPointsTag, MPI_COMM_WORLD);
    MPI_Send(messages.data(), static_cast<int>(messages.size()), MPI_CHAR, 0, kErrorsTag, MPI_COMM_WORLD);
    return;
  }
  for (int source = 1; source < gRanks; ++source) {
    MPI_Status status;
    int count = 0;
    MPI_Probe(source, kPointsTag, MPI_COMM_WORLD, &status);
    MPI_Get_count(&status, MPI_DOUBLE, &count);
    std::vector<double> buffer(static_cast<std::size_t>(count));
    MPI_Recv(buffer.data(), count, MPI_DOUBLE, source, kPointsTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    for (const double* in = buffer.data(); in < buffer.data() + buffer.size();) {
      const auto job = static_cast<std::size_t>(*in++);
      points.at(job) = unpack(in);
    }
    MPI_Probe(source, kErrorsTag, MPI_COMM_WORLD, &status);
    MPI_Get_count(&status, MPI_CHAR, &count);
    std::string messages(static_cast<std::size_t>(count), '\0');
    MPI_Recv(messages.data(), count, MPI_CHAR, source, kErrorsTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::size_t begin = 0;
    while (begin < messages.size()) {
      const std::size_t end = messages.find('\n', begin);
      const std::string line = messages.substr(begin, end - begin);
      const std::size_t tab = line.find('\t');
      errors.at(std::stoul(line.substr(0, tab))) = fmt::format("on rank {}: {}", source, line.substr(tab + 1));
      begin = end + 1;
    }
  }
#else
  (void)points;
  (void)errors;
#endif
}

}  // namespace rheoband::coupling::ensemble
