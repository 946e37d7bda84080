#include "coupling/summary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "particle/durable_file.hpp"
#include "particle/text_excerpt.hpp"

namespace rheoband::coupling {

Json meanSem(double mean, double sem) {
  Json j;
  j["mean"] = std::isfinite(mean) ? Json(mean) : Json(nullptr);
  j["sem"] = std::isfinite(sem) ? Json(sem) : Json(nullptr);
  return j;
}

Json combineSeeds(const std::vector<Json>& values) {
  std::vector<particle::MeanSem> typed;
  for (const Json& v : values) {
    if (!v.is_object() || !v.contains("mean") || !v["mean"].is_number()) continue;
    typed.push_back({v["mean"].get<double>(),
                     v.contains("sem") && v["sem"].is_number() ? v["sem"].get<double>() : 0.0});
  }
  const particle::MeanSem c = combineSeedValues(typed);
  return meanSem(c.mean, c.sem);
}

particle::MeanSem combineSeedValues(const std::vector<particle::MeanSem>& values) {
  std::vector<double> means, sems;
  for (const auto& v : values) {
    if (!std::isfinite(v.mean)) continue;
    means.push_back(v.mean);
    sems.push_back(std::isfinite(v.sem) ? v.sem : 0.0);
  }
  if (means.empty()) return {NAN, NAN};
  const double n = static_cast<double>(means.size());
  double m = 0, var = 0, sem2 = 0;
  for (double x : means) m += x;
  m /= n;
  for (double x : means) var += (x - m) * (x - m);
  var /= std::max(1.0, n - 1.0);
  for (double e : sems) sem2 += e * e;
  return {m, std::max(std::sqrt(var / n), std::sqrt(sem2) / n)};
}

void writeJsonFile(const std::string& dir, const Json& content, const std::string& name) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec)) {
    throw std::invalid_argument(
        fmt::format("--out '{}' is not a folder (a file of that name exists): choose a folder", dir));
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create folder '{}': {}", dir, ec.message()));
  particle::replaceFileSynced((std::filesystem::path(dir) / name).string(), content.dump(2) + "\n");
}

Json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("file '{}' is missing or unreadable", path));
  try {
    return Json::parse(in);
  } catch (const Json::exception& e) {  // a syntax error, or a number beyond double (out_of_range)
    throw std::invalid_argument(
        fmt::format("file '{}' is not valid JSON: {}", path, particle::excerpt(e.what(), 200)));
  }
}

}  // namespace rheoband::coupling
