#include "particle/checkpoint.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace rheoband::particle {

namespace {

constexpr char kMagic[8] = {'R', 'H', 'B', 'C', 'K', 'P', '0', '1'};

class Writer {
 public:
  explicit Writer(std::ofstream& out) : out_(out) {}
  template <class T>
  void pod(const T& v) { out_.write(reinterpret_cast<const char*>(&v), sizeof(T)); }
  void text(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }
  template <class T>
  void array(const std::vector<T>& a) {
    pod(static_cast<std::uint64_t>(a.size()));
    out_.write(reinterpret_cast<const char*>(a.data()), static_cast<std::streamsize>(a.size() * sizeof(T)));
  }

 private:
  std::ofstream& out_;
};

class Reader {
 public:
  Reader(std::ifstream& in, std::string path) : in_(in), path_(std::move(path)) {}
  template <class T>
  T pod() {
    T v{};
    in_.read(reinterpret_cast<char*>(&v), sizeof(T));
    check();
    return v;
  }
  std::string text() {
    const auto n = size();
    std::string s(n, '\0');
    in_.read(s.data(), static_cast<std::streamsize>(n));
    check();
    return s;
  }
  template <class T>
  void array(std::vector<T>& a) {
    a.resize(size());
    in_.read(reinterpret_cast<char*>(a.data()), static_cast<std::streamsize>(a.size() * sizeof(T)));
    check();
  }

 private:
  std::uint64_t size() {
    const auto n = pod<std::uint64_t>();
    if (n > (1ULL << 34)) fail();
    return n;
  }
  void check() {
    if (!in_) fail();
  }
  [[noreturn]] void fail() {
    throw std::invalid_argument(fmt::format("checkpoint '{}' is truncated or corrupt", path_));
  }
  std::ifstream& in_;
  std::string path_;
};

}  // namespace

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("cannot write checkpoint '{}'", tmp));
    Writer w(out);
    out.write(kMagic, sizeof(kMagic));
    w.text(c.scene);
    w.text(c.stage);
    w.pod(c.step);
    w.pod(c.strain);
    w.pod(c.rate);
    const ParticleState& s = c.state;
    for (const auto* a : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.unwrapX, &s.unwrapY, &s.diameter}) {
      w.array(*a);
    }
    w.array(s.species);
    w.array(s.id);
    const TimeSeries& ts = c.series;
    w.pod(static_cast<std::uint64_t>(ts.names.size()));
    for (const auto& name : ts.names) w.text(name);
    w.array(ts.step);
    w.array(ts.time);
    w.array(ts.strain);
    w.array(ts.offset);
    for (const auto& v : ts.values) w.array(v);
    out.write(kMagic, sizeof(kMagic));  // end marker: a torn write is detected
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("writing checkpoint '{}' failed", tmp));
  }
  std::filesystem::rename(tmp, path);
}

Checkpoint readCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(fmt::format("checkpoint '{}' cannot be read", path));
  Reader r(in, path);
  char magic[8];
  in.read(magic, sizeof(magic));
  if (!in || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    throw std::invalid_argument(fmt::format("'{}' is not a rheoband checkpoint", path));
  }
  Checkpoint c;
  c.scene = r.text();
  c.stage = r.text();
  c.step = r.pod<long long>();
  c.strain = r.pod<double>();
  c.rate = r.pod<double>();
  ParticleState& s = c.state;
  for (auto* a : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.unwrapX, &s.unwrapY, &s.diameter}) {
    r.array(*a);
  }
  r.array(s.species);
  r.array(s.id);
  TimeSeries& ts = c.series;
  const auto names = r.pod<std::uint64_t>();
  if (names > 1000) throw std::invalid_argument(fmt::format("checkpoint '{}' is corrupt", path));
  std::vector<std::string> list;
  for (std::uint64_t k = 0; k < names; ++k) list.push_back(r.text());
  ts.setNames(list);
  r.array(ts.step);
  r.array(ts.time);
  r.array(ts.strain);
  r.array(ts.offset);
  for (auto& v : ts.values) r.array(v);
  in.read(magic, sizeof(magic));
  if (!in || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    throw std::invalid_argument(fmt::format("checkpoint '{}' is truncated", path));
  }
  return c;
}

}  // namespace rheoband::particle
