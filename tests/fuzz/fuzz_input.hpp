#pragma once
// What every fuzz target shares. The readers take file names, so an input is written to a file of
// its own (one per process, in TMPDIR) before the reader sees it. A reader may refuse an input
// only with std::invalid_argument whose message is one short line of printable text (the command
// line prints it as it is); any other exception, a crash or a sanitizer report is a finding.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rheoband::fuzz {

inline const std::string& inputPath(const char* suffix) {
  static const std::string path = [suffix] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/rheoband_fuzz_" +
           std::to_string(::getpid()) + suffix;
  }();
  return path;
}

// Writes the input to inputPath(suffix) and returns the path.
inline const std::string& writeInput(const std::uint8_t* data, std::size_t size, const char* suffix) {
  const std::string& path = inputPath(suffix);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) std::abort();
  if (std::fclose(file) != 0) std::abort();
  return path;
}

// The refusal's message: one line, at most kMaxMessage characters, printable ASCII only.
constexpr std::size_t kMaxMessage = 2000;  // room for a list of allowed keys
inline void checkRefusal(const std::invalid_argument& e) {
  const std::string_view message = e.what();
  bool ok = !message.empty() && message.size() <= kMaxMessage;
  for (const char c : message) ok = ok && c >= 0x20 && c < 0x7f;
  if (!ok) {
    std::fprintf(stderr, "refusal message is not one short printable line (%zu chars): %.*s\n",
                 message.size(), static_cast<int>(std::min<std::size_t>(message.size(), 2000)),
                 message.data());
    std::abort();
  }
}

// Runs `read`; a std::invalid_argument is checked and accepted, anything else escapes.
template <class Read>
void expectResultOrRefusal(Read&& read) {
  try {
    read();
  } catch (const std::invalid_argument& e) {
    checkRefusal(e);
  }
}

}  // namespace rheoband::fuzz
