#pragma once
// Bad input quoted in an error message stays short and printable: a message is one line on a
// terminal whatever the input held (binary junk, a megabyte of text, newlines).
#include <cstddef>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace rheoband::particle {

// `text` with every byte that is not printable ASCII written as \xNN. Applying it twice changes
// nothing, so a message may pass through it again as a whole.
inline std::string printableText(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      out += fmt::format("\\x{:02x}", byte);
    }
  }
  return out;
}

// At most `limit` bytes of `text`, made printable; a cut excerpt ends with "... (N bytes)".
inline std::string excerpt(std::string_view text, std::size_t limit = 60) {
  if (text.size() <= limit) return printableText(text);
  return fmt::format("{}... ({} bytes)", printableText(text.substr(0, limit)), text.size());
}

}  // namespace rheoband::particle
