#include "coupling/output_folder.hpp"

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <stdio.h>  // renameat2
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
    std::error_code isDir;
    if (fs::equivalent(input, dir_, isDir) && !isDir) {
      refuse(fmt::format("input '{}' is the output folder --out '{}': its results would overwrite "
                         "the input; choose another --out",
                         input, dir_));
    }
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
  if (fs::is_directory(stagingPath(), ec)) list = stagingPath();
  for (const auto& name : results_) {
    if (fs::exists(partial(name), ec)) list += (list.empty() ? "" : ", ") + partial(name);
  }
  if (list.empty()) return fmt::format("no partial output; any previous result in '{}' is unchanged", dir_);
  return fmt::format("partial output in {}; any previous result in '{}' is unchanged", list, dir_);
}

std::string OutputFolder::stagingPath() const { return path("run.partial"); }

namespace {

bool isResultFile(const fs::path& file) {
  const auto ext = file.extension();
  return ext == ".json" || ext == ".h5" || ext == ".bin";
}

// Hard-links the result files of `from` (recursively) into `to`, skipping the staging folder
// itself and hidden entries (the lock); copies where the file system refuses links.
void linkTree(const fs::path& from, const fs::path& to, const fs::path& skip) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(from, ec)) {
    const fs::path& source = entry.path();
    const std::string name = source.filename().string();
    if (name.empty() || name.front() == '.' || source == skip) continue;
    const fs::path target = to / source.filename();
    std::error_code kind;
    if (entry.is_directory(kind) && !entry.is_symlink(kind)) {
      fs::create_directory(target, ec);
      if (ec) throw std::runtime_error(fmt::format("cannot create '{}': {}", target.string(), ec.message()));
      linkTree(source, target, skip);
    } else if (entry.is_regular_file(kind) && isResultFile(source)) {
      if (::link(source.c_str(), target.c_str()) != 0 &&
          !fs::copy_file(source, target, fs::copy_options::overwrite_existing, ec)) {
        throw std::runtime_error(fmt::format("cannot copy '{}' to '{}': {}", source.string(),
                                             target.string(), ec.message()));
      }
    }
  }
}

void removeTree(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot remove '{}': {}", p.string(), ec.message()));
}

std::string jsonEscaped(const std::string& text) {
  const std::string quoted = Json(text).dump();
  return quoted.substr(1, quoted.size() - 2);
}

std::string readWhole(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read '{}'", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A run in the staging folder records paths inside it (a summary naming its profile file); they
// are rewritten to the paths the commit gives them. Files are replaced, not changed in place.
void rewriteStagedPaths(const fs::path& staging, const std::string& from, const std::string& to) {
  std::error_code ec;
  const std::string fromText = jsonEscaped(from), toText = jsonEscaped(to);
  for (auto it = fs::recursive_directory_iterator(staging, ec); !ec && it != fs::end(it); it.increment(ec)) {
    if (!it->is_regular_file(ec) || it->path().extension() != ".json") continue;
    std::string text = readWhole(it->path());
    bool changed = false;
    for (std::size_t at = text.find(fromText); at != std::string::npos; at = text.find(fromText, at)) {
      const std::size_t end = at + fromText.size();
      const bool whole = at > 0 && text[at - 1] == '"' && end < text.size() && (text[end] == '"' || text[end] == '/');
      if (!whole) {
        at = end;
        continue;
      }
      text.replace(at, fromText.size(), toText);
      at += toText.size();
      changed = true;
    }
    if (changed) particle::replaceFileSynced(it->path().string(), text);
  }
}

void syncFolder(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot open folder '{}': {}", dir, particle::errnoText(errno)));
  const int status = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (status != 0) throw std::runtime_error(fmt::format("cannot sync folder '{}': {}", dir, particle::errnoText(error)));
}

}  // namespace

std::string OutputFolder::stage(bool fresh) {
  // under MPI rank 0 prepares the staging folder while the others wait, then all write into it
  if (!ensemble::isOutputRank()) {
    ensemble::barrier();
    return stagingPath();
  }
  const std::string staging = prepareStage(fresh);
  ensemble::barrier();
  return staging;
}

std::string OutputFolder::prepareStage(bool fresh) {
  const fs::path staging = stagingPath();
  std::error_code ec;
  if (fresh) removeTree(staging);
  if (fs::is_directory(staging, ec)) {
    // a killed run's half-written files (NAME.tmp) go; its checkpoints stay for the rerun
    std::vector<fs::path> leftovers;
    for (auto it = fs::recursive_directory_iterator(staging, ec); !ec && it != fs::end(it); it.increment(ec)) {
      if (it->path().extension() == ".tmp" && it->is_regular_file(ec)) leftovers.push_back(it->path());
    }
    for (const auto& file : leftovers) fs::remove(file, ec);
    return staging.string();
  }
  // built under a temporary name, so that a staging folder, once it has its name, is complete
  const fs::path building = path(".run.partial.building");
  removeTree(building);
  fs::create_directory(building, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create '{}': {}", building.string(), ec.message()));
  if (!fresh) linkTree(dir_, building, staging);
  fs::rename(building, staging, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", building.string(), staging.string(), ec.message()));
  return staging.string();
}

void OutputFolder::commitStage() {
  if (!ensemble::isOutputRank()) return;  // rank 0 commits, after it gathered every run
  const fs::path staging = stagingPath();
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(staging, ec)) {
    const std::string name = entry.path().filename().string();
    // hidden entries are the commit's own (a previous summary put aside by a failed commit)
    if (name != "summary.json" && !name.empty() && name.front() != '.') names.push_back(name);
  }
  if (ec) throw std::runtime_error(fmt::format("cannot read '{}': {}", staging.string(), ec.message()));
  std::sort(names.begin(), names.end());
  std::string finalDir = dir_;
  while (finalDir.size() > 1 && finalDir.back() == '/') finalDir.pop_back();
  rewriteStagedPaths(staging, staging.string(), finalDir);
  const bool summary = fs::exists(staging / "summary.json", ec);
  const fs::path aside = staging / ".previous-summary.json";
  if (summary && fs::exists(path("summary.json"), ec)) {
    particle::renameSynced(path("summary.json"), aside.string());  // from here on: no result
  }
  if (summary) names.push_back("summary.json");
  for (const auto& name : names) {
    const fs::path from = staging / name, to = fs::path(dir_) / name;
    std::error_code exists;
    int error = 0;
    if (!fs::exists(fs::symlink_status(to, exists))) {  // the lock keeps other rheoband runs out
      if (::rename(from.c_str(), to.c_str()) == 0) continue;
      error = errno;
    } else {
      if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0) {
        removeTree(from);  // now the previous entry
        continue;
      }
      error = errno;
      if (error == EINVAL) {  // a file system without the exchange: the previous entry put aside
        const fs::path old = staging / (".previous-" + name);
        if (::rename(to.c_str(), old.c_str()) == 0 && ::rename(from.c_str(), to.c_str()) == 0) {
          removeTree(old);
          continue;
        }
        error = errno;
      }
    }
    throw std::runtime_error(fmt::format("cannot move '{}' to '{}': {}", from.string(), to.string(),
                                         particle::errnoText(error)));
  }
  syncFolder(dir_);
  removeTree(staging);
}

}  // namespace rheoband::coupling
