#pragma once
// A number in an error message: ten significant digits, the shortest form (no fmt dependency in
// continuum/).
#include <sstream>
#include <string>

namespace rheoband::continuum {

inline std::string numberText(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace rheoband::continuum
