#pragma once
// A scene: the TOML file a user writes, plus `--set key=value` overrides, read through typed
// getters that check ranges. Every error is one line that names the key, the value and what is
// allowed, thrown as std::invalid_argument (the command line maps it to exit status 2).
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace rheoband::coupling {

// An interval of allowed values; open or closed at each end.
struct Range {
  double lo;
  double hi;
  bool loOpen = false;
  bool hiOpen = false;
  bool contains(double v) const;
  std::string describe() const;  // e.g. "(0, 1.2]"
};
Range atLeast(double lo);
Range above(double lo);
Range closed(double lo, double hi);
Range halfOpen(double lo, double hi);  // (lo, hi]

class Scene {
 public:
  static Scene fromFile(const std::string& path);
  static Scene fromString(std::string_view text, std::string origin = "scene");

  // Applies `dotted.key=value`; the value is parsed as TOML (1e-3, "text", [1, 2], true).
  void set(const std::string& assignment);

  bool has(std::string_view key) const;
  double real(std::string_view key, double fallback, const Range& allowed) const;
  double real(std::string_view key, const Range& allowed) const;  // required
  long long integer(std::string_view key, long long fallback, const Range& allowed) const;
  bool boolean(std::string_view key, bool fallback) const;
  std::string string(std::string_view key, std::string fallback,
                     const std::vector<std::string>& allowed = {}) const;
  std::vector<double> realList(std::string_view key, const Range& allowed) const;

  // Throws for the first key of the scene that is not in knownSceneKeys().
  void rejectUnknownKeys() const;

  const toml::table& table() const { return table_; }
  std::string toToml() const;  // the resolved scene, as stored beside results
  const std::string& origin() const { return origin_; }

 private:
  const toml::node* find(std::string_view key) const;
  toml::table table_;
  std::string origin_;
};

// Every key any command reads; an entry ending in ".*" admits any key of that table.
const std::set<std::string>& knownSceneKeys();

}  // namespace rheoband::coupling
