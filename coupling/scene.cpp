#include "coupling/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "particle/text_excerpt.hpp"

namespace rheoband::coupling {

namespace {

using particle::excerpt;

// Input quoted in a message is an excerpt already; this keeps any other byte of it printable.
[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument(particle::printableText(message));
}

std::string formatNumber(double v) { return fmt::format("{:g}", v); }

std::string nodeText(const toml::node& node) {
  std::ostringstream out;
  if (const auto* s = node.as_string()) {
    out << '"' << s->get() << '"';
  } else if (const auto* t = node.as_table()) {
    out << toml::toml_formatter(*t);
  } else if (const auto* a = node.as_array()) {
    out << toml::toml_formatter(*a);
  } else {
    node.visit([&out](auto&& n) { out << n; });
  }
  return excerpt(out.str());
}

void flattenKeys(const toml::table& table, const std::string& prefix,
                 std::vector<std::string>& keys) {
  for (const auto& [k, v] : table) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) {
      flattenKeys(*sub, key, keys);
    } else {
      keys.push_back(key);
    }
  }
}

// Copies every key of `from` into `into`, descending into tables both have.
void mergeTable(toml::table& into, const toml::table& from) {
  for (const auto& [k, v] : from) {
    auto* existing = into.get(k);
    if (v.is_table() && existing != nullptr && existing->is_table()) {
      mergeTable(*existing->as_table(), *v.as_table());
    } else {
      into.insert_or_assign(k, v);
    }
  }
}

}  // namespace

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool okLo = loOpen ? v > lo : v >= lo;
  const bool okHi = hiOpen ? v < hi : v <= hi;
  return okLo && okHi;
}

std::string Range::describe() const {
  const std::string l = std::isinf(lo) ? "-inf" : formatNumber(lo);
  const std::string h = std::isinf(hi) ? "inf" : formatNumber(hi);
  return fmt::format("{}{}, {}{}", (loOpen || std::isinf(lo)) ? "(" : "[", l, h,
                     (hiOpen || std::isinf(hi)) ? ")" : "]");
}

Range atLeast(double lo) { return {lo, INFINITY, false, true}; }
Range above(double lo) { return {lo, INFINITY, true, true}; }
Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range halfOpen(double lo, double hi) { return {lo, hi, true, false}; }

Scene Scene::fromFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    fail(fmt::format("scene file '{}' is a folder: give a TOML file", path));
  }
  std::ifstream in(path);
  if (!in) fail(fmt::format("scene file '{}' cannot be read (missing or not readable)", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return fromString(buffer.str(), path);
}

Scene Scene::fromString(std::string_view text, std::string origin) {
  Scene scene;
  scene.origin_ = std::move(origin);
  try {
    scene.table_ = toml::parse(text, scene.origin_);
  } catch (const toml::parse_error& e) {
    fail(fmt::format("scene '{}' is not valid TOML: {} (line {})", scene.origin_,
                     excerpt(e.description(), 200), e.source().begin.line));
  }
  return scene;
}

void Scene::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    fail(fmt::format("--set '{}' must have the form key=value (e.g. system.phi=0.7)", excerpt(assignment)));
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    // A bare word is taken as a string: --set continuum.flow_curve.model=cubic
    parsed = toml::table{{"v", value}};
  }
  toml::table* target = &table_;
  std::string_view rest = key;
  while (true) {
    const auto dot = rest.find('.');
    const std::string part(rest.substr(0, dot));
    if (part.empty()) fail(fmt::format("--set key '{}' has an empty component", excerpt(key)));
    if (dot == std::string_view::npos) {
      const toml::node& v = *parsed.get("v");
      auto* existing = target->get(part);
      if (v.is_table() && existing != nullptr) {
        // an inline table merges key by key: --set 'system={n=100}' keeps phi, u, ...
        if (!existing->is_table()) {
          fail(fmt::format("--set '{}': {} is not a table, so a table cannot be merged into it",
                           excerpt(assignment), excerpt(key)));
        }
        mergeTable(*existing->as_table(), *v.as_table());
      } else {
        target->insert_or_assign(part, v);
      }
      break;
    }
    auto* next = target->get(part);
    if (next == nullptr) {
      target->insert(part, toml::table{});
      next = target->get(part);
    }
    if (!next->is_table()) fail(fmt::format("--set key '{}': '{}' is not a table", excerpt(key), excerpt(part)));
    target = next->as_table();
    rest = rest.substr(dot + 1);
  }
}

const toml::node* Scene::find(std::string_view key) const {
  return table_.at_path(key).node();
}

bool Scene::has(std::string_view key) const { return find(key) != nullptr; }

double Scene::real(std::string_view key, double fallback, const Range& allowed) const {
  if (!has(key)) return fallback;
  return real(key, allowed);
}

double Scene::real(std::string_view key, const Range& allowed) const {
  const auto* node = find(key);
  if (node == nullptr) {
    fail(fmt::format("scene key {} is required (a number in {})", key, allowed.describe()));
  }
  double v = 0.0;
  if (const auto* d = node->as_floating_point()) {
    v = d->get();
  } else if (const auto* i = node->as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    fail(fmt::format("scene key {} = {} must be a number in {}", key, nodeText(*node),
                     allowed.describe()));
  }
  if (!allowed.contains(v)) {
    fail(fmt::format("scene key {} = {} is outside the allowed range {}", key, formatNumber(v),
                     allowed.describe()));
  }
  return v;
}

long long Scene::integer(std::string_view key, long long fallback, const Range& allowed) const {
  const auto* node = find(key);
  if (node == nullptr) return fallback;
  long long v = 0;
  if (const auto* i = node->as_integer()) {
    v = i->get();
  } else if (const auto* d = node->as_floating_point();
             d != nullptr && std::nearbyint(d->get()) == d->get() && std::abs(d->get()) < 9e15) {
    v = static_cast<long long>(d->get());  // 2e4 is accepted as 20000
  } else {
    fail(fmt::format("scene key {} = {} must be an integer in {}", key, nodeText(*node),
                     allowed.describe()));
  }
  if (!allowed.contains(static_cast<double>(v))) {
    fail(fmt::format("scene key {} = {} is outside the allowed range {}", key, v,
                     allowed.describe()));
  }
  return v;
}

bool Scene::boolean(std::string_view key, bool fallback) const {
  const auto* node = find(key);
  if (node == nullptr) return fallback;
  if (const auto* b = node->as_boolean()) return b->get();
  fail(fmt::format("scene key {} = {} must be true or false", key, nodeText(*node)));
}

std::string Scene::string(std::string_view key, std::string fallback,
                          const std::vector<std::string>& allowed) const {
  const auto* node = find(key);
  if (node == nullptr) return fallback;
  const auto* s = node->as_string();
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  if (s == nullptr) {
    fail(fmt::format("scene key {} = {} must be a string{}", key, nodeText(*node),
                     allowed.empty() ? "" : " (one of " + list + ")"));
  }
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s->get()) == allowed.end()) {
    fail(fmt::format("scene key {} = \"{}\" is not one of {}", key, excerpt(s->get()), list));
  }
  return s->get();
}

std::vector<double> Scene::realList(std::string_view key, const Range& allowed) const {
  const auto* node = find(key);
  if (node == nullptr) return {};
  const auto* array = node->as_array();
  if (array == nullptr || array->empty()) {
    fail(fmt::format("scene key {} = {} must be a non-empty list of numbers in {}", key,
                     nodeText(*node), allowed.describe()));
  }
  std::vector<double> values;
  for (const auto& element : *array) {
    double v = 0.0;
    if (const auto* d = element.as_floating_point()) {
      v = d->get();
    } else if (const auto* i = element.as_integer()) {
      v = static_cast<double>(i->get());
    } else {
      fail(fmt::format("scene key {} = {} must be a list of numbers", key, nodeText(*node)));
    }
    if (!allowed.contains(v)) {
      fail(fmt::format("scene key {} has the value {} outside the allowed range {}", key,
                       formatNumber(v), allowed.describe()));
    }
    values.push_back(v);
  }
  return values;
}

void Scene::rejectUnknownKeys() const {
  std::vector<std::string> keys;
  flattenKeys(table_, "", keys);
  const auto& known = knownSceneKeys();
  for (const auto& key : keys) {
    if (known.count(key) != 0) continue;
    bool wildcard = false;
    for (auto dot = key.rfind('.'); dot != std::string::npos && !wildcard;
         dot = dot == 0 ? std::string::npos : key.rfind('.', dot - 1)) {
      wildcard = known.count(key.substr(0, dot) + ".*") != 0;
    }
    if (wildcard) continue;
    const auto section = key.substr(0, key.find('.'));
    std::string sameSection;
    for (const auto& k : known) {
      if (k.rfind(section + ".", 0) == 0) sameSection += (sameSection.empty() ? "" : ", ") + k;
    }
    fail(fmt::format("scene key {} is unknown{}", excerpt(key),
                     sameSection.empty() ? " (no section of that name)"
                                         : " (allowed in " + section + ": " + sameSection + ")"));
  }
}

std::string Scene::toToml() const {
  std::ostringstream out;
  out << toml::toml_formatter(table_);
  return out.str();
}

}  // namespace rheoband::coupling
