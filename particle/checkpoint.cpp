#include "particle/checkpoint.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

#include "particle/durable_file.hpp"

namespace rheoband::particle {

namespace {

// Layout (little-endian, the machine's own; a checkpoint is read back where it was written):
//   header  magic "RHBCKPNT" | u32 version | u32 0 | u64 payload bytes | u64 FNV-1a of the scene
//           | u64 FNV-1a of the header's first 32 bytes and the whole payload
//   payload scene, stage, step, strain, rate, the particle arrays, the sampled series
// A count is a u64 before its array.
constexpr char kMagic[8] = {'R', 'H', 'B', 'C', 'K', 'P', 'N', 'T'};
constexpr char kMagicV1[8] = {'R', 'H', 'B', 'C', 'K', 'P', '0', '1'};
constexpr std::uint32_t kVersion = 2;
constexpr std::size_t kHeader = 40;

std::uint64_t fnv1a(const char* data, std::size_t size, std::uint64_t h = 14695981039346656037ULL) {
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void text(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    out_.append(s);
  }
  template <class T>
  void array(const std::vector<T>& a) {
    pod(static_cast<std::uint64_t>(a.size()));
    out_.append(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(T));
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

// Reads the payload with every length checked against what is left.
class Reader {
 public:
  Reader(const char* data, std::size_t size, const std::string& path)
      : p_(data), left_(size), path_(path) {}
  template <class T>
  T pod() {
    T v{};
    need(sizeof(T), "a field");
    std::memcpy(&v, p_, sizeof(T));
    advance(sizeof(T));
    return v;
  }
  std::string text(const char* what) {
    const auto n = pod<std::uint64_t>();
    if (n > left_) damaged(fmt::format("{} of {} bytes runs past the end", what, n));
    std::string s(p_, n);
    advance(n);
    return s;
  }
  template <class T>
  void array(std::vector<T>& a, const char* what) {
    const auto n = pod<std::uint64_t>();
    if (n > left_ / sizeof(T)) damaged(fmt::format("{} of {} entries runs past the end", what, n));
    a.resize(n);
    std::memcpy(a.data(), p_, n * sizeof(T));
    advance(n * sizeof(T));
  }
  std::size_t left() const { return left_; }
  [[noreturn]] void damaged(const std::string& why) const {
    throw std::invalid_argument(fmt::format(
        "checkpoint '{}' is damaged ({}): delete it or rerun with --fresh to start over", path_, why));
  }

 private:
  void need(std::size_t n, const char* what) {
    if (n > left_) damaged(fmt::format("{} runs past the end", what));
  }
  void advance(std::size_t n) {
    p_ += n;
    left_ -= n;
  }
  const char* p_;
  std::size_t left_;
  const std::string& path_;
};

bool allFinite(const std::vector<double>& a) {
  for (double v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// The content makes sense on its own: sizes agree, ids are a permutation, values are finite.
void validate(const Checkpoint& c, const Reader& r) {
  if (c.step < 0) r.damaged(fmt::format("step {} is negative", c.step));
  if (!std::isfinite(c.strain)) r.damaged("the strain is not finite");
  if (!(std::isfinite(c.rate) && c.rate > 0)) r.damaged(fmt::format("rate {} is not positive", c.rate));
  const ParticleState& s = c.state;
  const std::size_t n = s.size();
  if (n == 0) r.damaged("it holds no particles");
  for (const auto* a : {&s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.unwrapX, &s.unwrapY, &s.diameter}) {
    if (a->size() != n) r.damaged(fmt::format("particle arrays of {} and {} entries", n, a->size()));
  }
  if (s.species.size() != n || s.id.size() != n) r.damaged("particle arrays of unequal length");
  const char* names[] = {"x", "y", "vx", "vy", "fx", "fy", "unwrap_x", "unwrap_y", "diameter"};
  int k = 0;
  for (const auto* a : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.unwrapX, &s.unwrapY, &s.diameter}) {
    if (!allFinite(*a)) r.damaged(fmt::format("a non-finite {}", names[k]));
    ++k;
  }
  for (double d : s.diameter) {
    if (!(d > 0)) r.damaged(fmt::format("diameter {} is not positive", d));
  }
  for (auto sp : s.species) {
    if (sp > 1) r.damaged(fmt::format("species {} is not 0 or 1", static_cast<int>(sp)));
  }
  std::vector<char> seen(n, 0);
  for (auto id : s.id) {
    if (id < 0 || static_cast<std::size_t>(id) >= n) {
      r.damaged(fmt::format("particle id {} is outside [0, {})", id, n));
    }
    if (seen[static_cast<std::size_t>(id)] != 0) r.damaged(fmt::format("particle id {} appears twice", id));
    seen[static_cast<std::size_t>(id)] = 1;
  }
  const TimeSeries& ts = c.series;
  const std::size_t m = ts.step.size();
  if (ts.time.size() != m || ts.strain.size() != m || ts.offset.size() != m) {
    r.damaged("series of unequal length");
  }
  for (std::size_t j = 0; j < ts.values.size(); ++j) {
    if (ts.values[j].size() != m) r.damaged(fmt::format("series {} has {} samples, not {}", ts.names[j], ts.values[j].size(), m));
    if (!allFinite(ts.values[j])) r.damaged(fmt::format("a non-finite sample of {}", ts.names[j]));
  }
  if (!allFinite(ts.time) || !allFinite(ts.strain) || !allFinite(ts.offset)) {
    r.damaged("a non-finite time, strain or offset sample");
  }
  for (std::size_t j = 0; j < m; ++j) {
    if (ts.step[j] < 0 || ts.step[j] > c.step || (j > 0 && ts.step[j] < ts.step[j - 1])) {
      r.damaged(fmt::format("sample step {} outside [0, {}] or out of order", ts.step[j], c.step));
    }
  }
}

}  // namespace

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
  Writer w;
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
  const std::string& payload = w.bytes();

  std::string file(kMagic, sizeof(kMagic));
  auto put = [&file](auto v) { file.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(kVersion);
  put(std::uint32_t{0});
  put(static_cast<std::uint64_t>(payload.size()));
  put(fnv1a(c.scene.data(), c.scene.size()));
  put(fnv1a(payload.data(), payload.size(), fnv1a(file.data(), file.size())));
  file += payload;
  replaceFileSynced(path, file);  // a failed write removes its temporary file
}

Checkpoint readCheckpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(fmt::format("checkpoint '{}' cannot be read", path));
  in.seekg(0, std::ios::end);
  const auto length = static_cast<std::streamoff>(in.tellg());
  in.seekg(0, std::ios::beg);
  std::string file(length > 0 ? static_cast<std::size_t>(length) : 0, '\0');
  in.read(file.data(), static_cast<std::streamsize>(file.size()));
  if (length < 0 || !in) throw std::invalid_argument(fmt::format("checkpoint '{}' cannot be read", path));
  Reader header(file.data(), file.size(), path);
  if (file.size() >= sizeof(kMagicV1) && std::memcmp(file.data(), kMagicV1, sizeof(kMagicV1)) == 0) {
    header.damaged("format 1, written without a checksum; this build reads format 2");
  }
  if (file.size() < kHeader || std::memcmp(file.data(), kMagic, sizeof(kMagic)) != 0) {
    throw std::invalid_argument(fmt::format(
        "checkpoint '{}' is not a rheoband checkpoint file: delete it or rerun with --fresh to start "
        "over", path));
  }
  std::uint32_t version = 0;
  std::uint64_t size = 0, sceneHash = 0, checksum = 0;
  std::memcpy(&version, file.data() + 8, sizeof(version));
  std::memcpy(&size, file.data() + 16, sizeof(size));
  std::memcpy(&sceneHash, file.data() + 24, sizeof(sceneHash));
  std::memcpy(&checksum, file.data() + 32, sizeof(checksum));
  if (version != kVersion) header.damaged(fmt::format("format {}; this build reads format {}", version, kVersion));
  if (size != file.size() - kHeader) {
    header.damaged(fmt::format("{} payload bytes where the header says {}", file.size() - kHeader, size));
  }
  if (fnv1a(file.data() + kHeader, size, fnv1a(file.data(), 32)) != checksum) {
    header.damaged("its checksum does not match its content");
  }
  Reader r(file.data() + kHeader, size, path);
  Checkpoint c;
  c.scene = r.text("the scene");
  if (fnv1a(c.scene.data(), c.scene.size()) != sceneHash) r.damaged("the scene's hash does not match");
  c.stage = r.text("the stage");
  c.step = r.pod<long long>();
  c.strain = r.pod<double>();
  c.rate = r.pod<double>();
  ParticleState& s = c.state;
  for (auto* a : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy, &s.unwrapX, &s.unwrapY, &s.diameter}) {
    r.array(*a, "a particle array");
  }
  r.array(s.species, "the species");
  r.array(s.id, "the ids");
  TimeSeries& ts = c.series;
  const auto names = r.pod<std::uint64_t>();
  if (names > 1000) r.damaged(fmt::format("{} series names", names));
  std::vector<std::string> list;
  for (std::uint64_t k = 0; k < names; ++k) list.push_back(r.text("a series name"));
  ts.setNames(list);
  r.array(ts.step, "the sample steps");
  r.array(ts.time, "the sample times");
  r.array(ts.strain, "the sample strains");
  r.array(ts.offset, "the sample offsets");
  for (auto& v : ts.values) r.array(v, "a series");
  if (r.left() != 0) r.damaged(fmt::format("{} bytes after the series", r.left()));
  validate(c, r);
  return c;
}

std::uint64_t sceneHash(const std::string& scene) { return fnv1a(scene.data(), scene.size()); }

}  // namespace rheoband::particle
