#include "coupling/output_folder.hpp"

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "coupling/mpi_ensemble.hpp"
#include "particle/durable_file.hpp"

namespace rheoband::coupling {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void refuse(const std::string& message) { throw std::invalid_argument(message); }

std::string readSmallFile(int fd) {
  char buffer[64] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof(buffer) - 1, 0);
  std::string s(buffer, n > 0 ? static_cast<std::size_t>(n) : 0);
  s.erase(std::remove_if(s.begin(), s.end(), [](char ch) { return ch < '0' || ch > '9'; }), s.end());
  return s.empty() ? "unknown" : s;
}

}  // namespace

OutputFolder::OutputFolder(std::string dir, std::vector<std::string> results,
                           const std::vector<std::string>& inputs)
    : dir_(std::move(dir)), results_(std::move(results)) {
  if (dir_.empty()) refuse("--out is empty: give an output folder");
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) {
    refuse(fmt::format("--out '{}' is not a folder (a file of that name exists): choose a folder", dir_));
  }
  fs::create_directories(dir_, ec);
  if (ec) refuse(fmt::format("cannot create output folder '{}': {}", dir_, ec.message()));
  for (const auto& input : inputs) {
    if (input.empty()) continue;
    for (const auto& name : results_) {
      for (const auto& candidate : {path(name), partial(name)}) {
        std::error_code same;
        if (fs::equivalent(input, candidate, same) && !same) {
          refuse(fmt::format("input file '{}' is the result file '{}' of --out '{}' and would be "
                             "overwritten: move it or choose another --out",
                             input, candidate, dir_));
        }
      }
    }
  }
  lockPath_ = (fs::path(dir_) / ".rheoband.lock").string();
  // under MPI rank 0 owns the folder; the other ranks write only their runs' own folders
  if (!ensemble::isOutputRank()) return;
  // The lock is the flock on the file, not the file: a process that dies releases it. After
  // taking it, the path must still name the locked file (a finishing owner unlinks it).
  for (int attempt = 0; attempt < 100 && lockFd_ < 0; ++attempt) {
    const int fd = ::open(lockPath_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
      refuse(fmt::format("output folder '{}' is not writable: {}", dir_, particle::errnoText(errno)));
    }
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      const std::string owner = readSmallFile(fd);
      ::close(fd);
      if (error == EWOULDBLOCK) {
        refuse(fmt::format("output folder '{}' is in use by process {} (lock file {}): wait for it "
                           "to finish or choose another --out",
                           dir_, owner, lockPath_));
      }
      refuse(fmt::format("cannot lock output folder '{}': {}", dir_, particle::errnoText(error)));
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(lockPath_.c_str(), &named) == 0 &&
        held.st_ino == named.st_ino && held.st_dev == named.st_dev) {
      lockFd_ = fd;
    } else {
      ::close(fd);
    }
  }
  if (lockFd_ < 0) refuse(fmt::format("cannot lock output folder '{}'", dir_));
  const std::string pid = fmt::format("{}\n", ::getpid());
  if (::ftruncate(lockFd_, 0) != 0 ||
      ::pwrite(lockFd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int error = errno;
    ::unlink(lockPath_.c_str());
    ::close(lockFd_);
    lockFd_ = -1;
    refuse(fmt::format("output folder '{}' is not writable: {}", dir_, particle::errnoText(error)));
  }
  // leftovers of runs that failed or were killed: this process owns the folder now
  for (const auto& entry : fs::directory_iterator(dir_, ec)) {
    const auto ext = entry.path().extension();
    if ((ext == ".partial" || ext == ".tmp") && entry.is_regular_file(ec)) fs::remove(entry.path(), ec);
  }
}

OutputFolder::~OutputFolder() {
  if (lockFd_ >= 0) {
    ::unlink(lockPath_.c_str());
    ::close(lockFd_);
  }
}

std::string OutputFolder::path(const std::string& name) const { return (fs::path(dir_) / name).string(); }

std::string OutputFolder::partial(const std::string& name) const { return path(name) + ".partial"; }

void OutputFolder::writeJson(const std::string& name, const Json& content) {
  particle::writeFileSynced(partial(name), content.dump(2) + "\n");
}

void OutputFolder::commit() {
  for (const auto& name : results_) {
    std::error_code ec;
    if (fs::exists(partial(name), ec)) particle::renameSynced(partial(name), path(name));
  }
}

std::string OutputFolder::partialNote() const {
  std::string list;
  std::error_code ec;
  for (const auto& name : results_) {
    if (fs::exists(partial(name), ec)) list += (list.empty() ? "" : ", ") + partial(name);
  }
  if (list.empty()) return fmt::format("no partial output; any previous result in '{}' is unchanged", dir_);
  return fmt::format("partial output in {}; any previous result in '{}' is unchanged", list, dir_);
}

}  // namespace rheoband::coupling
