#include "coupling/surface_data.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace rheoband::coupling {

namespace {

std::vector<double> axis(const Json& json, const std::string& origin, const char* key) {
  if (!json.contains(key) || !json[key].is_array() || json[key].size() < 2) {
    throw std::invalid_argument(
        fmt::format("surface '{}': key {} must be a list of at least 2 numbers", origin, key));
  }
  std::vector<double> v;
  for (const auto& x : json[key]) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) {
      throw std::invalid_argument(
          fmt::format("surface '{}': key {} holds {}, not a finite number", origin, key, x.dump()));
    }
    v.push_back(x.get<double>());
    if (v.size() > 1 && !(v.back() > v[v.size() - 2])) {
      throw std::invalid_argument(fmt::format(
          "surface '{}': key {} must increase ({} follows {})", origin, key, v.back(), v[v.size() - 2]));
    }
  }
  return v;
}

std::vector<std::vector<double>> table(const Json& json, const std::string& origin, const char* key,
                                       std::size_t rows, std::size_t columns, bool nonNegative) {
  const auto shapeError = [&]() {
    return std::invalid_argument(fmt::format(
        "surface '{}': key {} must be a {} x {} table of finite numbers (rows phi, columns rate)",
        origin, key, rows, columns));
  };
  if (!json.contains(key) || !json[key].is_array() || json[key].size() != rows) throw shapeError();
  std::vector<std::vector<double>> t;
  for (const auto& row : json[key]) {
    if (!row.is_array() || row.size() != columns) throw shapeError();
    std::vector<double> r;
    for (const auto& x : row) {
      if (!x.is_number() || !std::isfinite(x.get<double>()) || (nonNegative && x.get<double>() < 0)) {
        throw std::invalid_argument(fmt::format("surface '{}': key {} holds {}, allowed: a finite number{}",
                                                origin, key, x.dump(), nonNegative ? " >= 0" : ""));
      }
      r.push_back(x.get<double>());
    }
    t.push_back(std::move(r));
  }
  return t;
}

}  // namespace

Json surfaceJson(const Surface& s) {
  Json j;
  j["phi"] = s.phi;
  j["rate"] = s.rate;
  j["stress_xy"] = s.stressXy;
  j["pressure"] = s.pressure;
  j["stress_xy_sem"] = s.stressXySem;
  j["pressure_sem"] = s.pressureSem;
  j["scene"] = s.scene;
  return j;
}

Surface surfaceFromJson(const Json& json, const std::string& origin) {
  if (!json.is_object()) throw std::invalid_argument(fmt::format("surface '{}' is not a JSON object", origin));
  Surface s;
  s.phi = axis(json, origin, "phi");
  s.rate = axis(json, origin, "rate");
  const std::size_t m = s.phi.size(), n = s.rate.size();
  s.stressXy = table(json, origin, "stress_xy", m, n, false);
  s.pressure = table(json, origin, "pressure", m, n, false);
  s.stressXySem = table(json, origin, "stress_xy_sem", m, n, true);
  s.pressureSem = table(json, origin, "pressure_sem", m, n, true);
  if (json.contains("scene") && json["scene"].is_string()) s.scene = json["scene"].get<std::string>();
  return s;
}

Surface readSurfaceFile(const std::string& path) { return surfaceFromJson(readJsonFile(path), path); }

}  // namespace rheoband::coupling
