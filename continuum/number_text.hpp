#pragma once
// A number in an error message: ten significant digits, the shortest form (no fmt dependency in
// continuum/).
#include <sstream>
#include <string>

namespace rheoband::continuum {

// Input quoted in an error message: at most 60 bytes, every byte that is not printable ASCII as
// \xNN, and the length when cut (as particle/text_excerpt.hpp does for the other modules).
inline std::string inputText(const std::string& text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < 60; ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte >= 0x20 && byte < 0x7f) {
      out += text[i];
    } else {
      out += "\\x";
      out += hex[byte >> 4];
      out += hex[byte & 15];
    }
  }
  if (text.size() > 60) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

inline std::string numberText(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace rheoband::continuum
