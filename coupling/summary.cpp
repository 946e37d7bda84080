#include "coupling/summary.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace rheoband::coupling {

Json meanSem(double mean, double sem) {
  Json j;
  j["mean"] = std::isfinite(mean) ? Json(mean) : Json(nullptr);
  j["sem"] = std::isfinite(sem) ? Json(sem) : Json(nullptr);
  return j;
}

void writeJsonFile(const std::string& dir, const Json& content, const std::string& name) {
  std::filesystem::create_directories(dir);
  const auto path = std::filesystem::path(dir) / name;
  const auto tmp = std::filesystem::path(dir) / (name + ".tmp");
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
    out << content.dump(2) << '\n';
  }
  std::filesystem::rename(tmp, path);
}

Json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("file '{}' is missing or unreadable", path));
  try {
    return Json::parse(in);
  } catch (const Json::parse_error& e) {
    throw std::invalid_argument(fmt::format("file '{}' is not valid JSON: {}", path, e.what()));
  }
}

}  // namespace rheoband::coupling
