#include "particle/durable_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

namespace rheoband::particle {

std::string errnoText(int error) {
  char buffer[256];
  // the GNU strerror_r returns the message (possibly not in buffer)
  return strerror_r(error, buffer, sizeof(buffer));
}

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path, int error) {
  throw std::runtime_error(fmt::format("cannot {} '{}': {}", what, path, errnoText(error)));
}

void syncFolderOf(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  const std::string dir = parent.empty() ? "." : parent.string();
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail("open folder", dir, errno);
  // some file systems refuse fsync on a folder (EINVAL); the rename itself has succeeded
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    const int error = errno;
    ::close(fd);
    fail("sync folder", dir, error);
  }
  ::close(fd);
}

}  // namespace

void writeFileSynced(const std::string& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("write", path, errno);
  int error = 0;
  std::size_t done = 0;
  while (done < bytes.size() && error == 0) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) error = errno;
    else done += static_cast<std::size_t>(n);
  }
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(path.c_str());
    fail("write", path, error);
  }
}

void renameSynced(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) {
    throw std::runtime_error(
        fmt::format("cannot rename '{}' to '{}': {}", from, to, errnoText(errno)));
  }
  syncFolderOf(to);
}

void replaceFileSynced(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp";
  writeFileSynced(tmp, bytes);
  try {
    renameSynced(tmp, path);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
}

}  // namespace rheoband::particle
