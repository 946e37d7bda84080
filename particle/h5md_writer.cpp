#include "particle/h5md_writer.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "particle/durable_file.hpp"

namespace rheoband::particle {

namespace {

// The reason of the innermost failure on HDF5's error stack: the system's message for a failed
// write ("No space left on device"), else HDF5's own description.
std::string hdf5Reason() {
  std::string reason;
  auto visit = [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
    auto& out = *static_cast<std::string*>(data);
    const std::string desc = e->desc != nullptr ? e->desc : "";
    const auto at = desc.find("error message = '");
    if (at != std::string::npos) {
      const auto from = at + 17;
      out = desc.substr(from, desc.find('\'', from) - from);
      return 1;  // the system's reason: stop here
    }
    if (out.empty() && !desc.empty()) out = desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, visit, &reason);
  H5Eclear2(H5E_DEFAULT);
  return reason.empty() ? "HDF5 error" : reason;
}

// A failed HDF5 call: what was being done; writeH5md adds the path and the reason.
struct Hdf5Failure : std::runtime_error {
  // the reason is read now: every later HDF5 call (a close while unwinding) clears the stack
  explicit Hdf5Failure(const std::string& what) : std::runtime_error(what + ": " + hdf5Reason()) {}
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw Hdf5Failure(what);
}

// Minimal RAII over HDF5 identifiers. close() checks the result; the destructor (on the error
// path) closes without checking.
class Handle {
 public:
  Handle(hid_t id, herr_t (*closer)(hid_t), const std::string& what) : id_(id), close_(closer) {
    if (id_ < 0) throw Hdf5Failure(what);
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle& operator=(Handle&&) = delete;
  operator hid_t() const { return id_; }  // NOLINT: implicit by design, for the C API
  void close(const std::string& what) {
    const herr_t status = close_(id_);
    id_ = -1;
    check(status, what);
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

Handle group(hid_t parent, const std::string& name) {
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                "create group " + name);
}

template <class T>
hid_t nativeType();
template <>
hid_t nativeType<double>() { return H5T_NATIVE_DOUBLE; }
template <>
hid_t nativeType<long long>() { return H5T_NATIVE_LLONG; }
template <>
hid_t nativeType<int>() { return H5T_NATIVE_INT; }

template <class T>
void dataset(hid_t parent, const std::string& name, const T* data, std::vector<hsize_t> dims) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               "create a dataspace for " + name);
  Handle set(H5Dcreate2(parent, name.c_str(), nativeType<T>(), space, H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, "create dataset " + name);
  check(H5Dwrite(set, nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset " + name);
  set.close("close dataset " + name);
}

// A fixed-length, null-terminated string type of `size` characters.
Handle stringType(std::size_t size) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy a string type");
  check(H5Tset_size(type, size + 1), "size a string type");
  check(H5Tset_strpad(type, H5T_STR_NULLTERM), "pad a string type");
  return type;
}

void stringAttribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type = stringType(value.size());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a dataspace for " + name);
  Handle attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "create attribute " + name);
  check(H5Awrite(attr, type, value.c_str()), "write attribute " + name);
  attr.close("close attribute " + name);
}

// A string array attribute (H5MD: e.g. the box's `boundary`, one entry per dimension).
void stringArrayAttribute(hid_t object, const std::string& name, const std::vector<std::string>& values) {
  std::size_t width = 0;
  for (const auto& v : values) width = std::max(width, v.size());
  std::vector<char> packed(values.size() * (width + 1), '\0');
  for (std::size_t k = 0; k < values.size(); ++k) {
    std::copy(values[k].begin(), values[k].end(), packed.begin() + static_cast<long>(k * (width + 1)));
  }
  Handle type = stringType(width);
  const hsize_t dims = values.size();
  Handle space(H5Screate_simple(1, &dims, nullptr), H5Sclose, "create a dataspace for " + name);
  Handle attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
              "create attribute " + name);
  check(H5Awrite(attr, type, packed.data()), "write attribute " + name);
  attr.close("close attribute " + name);
}

void intAttribute(hid_t object, const std::string& name, const std::vector<int>& values) {
  const hsize_t dims = values.size();
  Handle space(H5Screate_simple(1, &dims, nullptr), H5Sclose, "create a dataspace for " + name);
  Handle attr(H5Acreate2(object, name.c_str(), H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, "create attribute " + name);
  check(H5Awrite(attr, H5T_NATIVE_INT, values.data()), "write attribute " + name);
  attr.close("close attribute " + name);
}

void stringDataset(hid_t parent, const std::string& name, const std::string& value) {
  Handle type = stringType(value.size());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a dataspace for " + name);
  Handle set(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "create dataset " + name);
  check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.c_str()), "write dataset " + name);
  set.close("close dataset " + name);
}

// A time-dependent H5MD element: group with step, time and value.
void element(hid_t parent, const std::string& name, const TimeSeries& ts,
             const std::vector<double>& value, std::vector<hsize_t> extraDims = {}) {
  Handle g = group(parent, name);
  const hsize_t frames = ts.size();
  dataset(g, "step", ts.step.data(), {frames});
  dataset(g, "time", ts.time.data(), {frames});
  std::vector<hsize_t> dims{frames};
  dims.insert(dims.end(), extraDims.begin(), extraDims.end());
  dataset(g, "value", value.data(), dims);
  g.close("close group " + name);
}

void writeContent(hid_t file, const H5mdContent& c) {
  {
    Handle h5md = group(file, "h5md");
    intAttribute(h5md, "version", {1, 1});
    Handle author = group(h5md, "author");
    stringAttribute(author, "name", "rheoband");
    Handle creator = group(h5md, "creator");
    stringAttribute(creator, "name", "rheoband");
    stringAttribute(creator, "version", "0.1.0");
    Handle modules = group(h5md, "modules");
    Handle le = group(modules, "lees_edwards");
    intAttribute(le, "version", {1, 0});
  }
  const TimeSeries& ts = *c.series;
  const double length = c.box->length();
  Handle particles = group(file, "particles");
  Handle all = group(particles, "all");
  {
    Handle box = group(all, "box");
    intAttribute(box, "dimension", {2});
    stringArrayAttribute(box, "boundary", {"periodic", "periodic"});
    std::vector<double> edges;
    for (double o : ts.offset) {
      // wrapped into [-L/2, L/2): the tilt of the triclinic cell a viewer draws
      const double w = o - length * std::floor(o / length + 0.5);
      edges.insert(edges.end(), {length, 0.0, w, length});
    }
    element(box, "edges", ts, edges, {2, 2});
    Handle le = group(all, "lees_edwards");
    element(le, "offset", ts, ts.offset);
    stringAttribute(le, "direction", "x");
    stringAttribute(le, "normal", "y");
    std::vector<double> rate(ts.size(), c.rate);
    element(le, "shear_rate", ts, rate);
  }
  if (c.finalState != nullptr) {
    const ParticleState& s = *c.finalState;
    const hsize_t n = s.size();
    std::vector<double> pos(2 * n), vel(2 * n), img(2 * n);
    std::vector<int> species(n), ids(n);
    for (std::size_t i = 0; i < n; ++i) {
      pos[2 * i] = s.x[i];
      pos[2 * i + 1] = s.y[i];
      vel[2 * i] = s.vx[i];
      vel[2 * i + 1] = s.vy[i];
      img[2 * i] = s.unwrapX[i];
      img[2 * i + 1] = s.unwrapY[i];
      species[i] = s.species[i];
      ids[i] = s.id[i];
    }
    const long long step = c.finalStep;
    auto frame = [&](const std::string& name, const auto* data, std::vector<hsize_t> dims) {
      Handle g = group(all, name);
      dataset(g, "step", &step, {1});
      dataset(g, "time", &c.finalTime, {1});
      dataset(g, "value", data, dims);
      g.close("close group " + name);
    };
    frame("position", pos.data(), {1, n, 2});
    frame("velocity", vel.data(), {1, n, 2});
    frame("unwrap_shift", img.data(), {1, n, 2});
    dataset(all, "species", species.data(), {n});
    dataset(all, "id", ids.data(), {n});
    dataset(all, "diameter", s.diameter.data(), {n});
  }
  Handle observables = group(file, "observables");
  element(observables, "strain", ts, ts.strain);
  for (std::size_t k = 0; k < ts.names.size(); ++k) {
    element(observables, ts.names[k], ts, ts.values[k]);
  }
  Handle parameters = group(file, "parameters");
  stringDataset(parameters, "scene", c.scene);
}

}  // namespace

std::string h5fileImage(const std::function<void(hid_t)>& write) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  // The file is built in memory (the core driver, no backing store) and its bytes written by us:
  // HDF5 never meets a full disk, whose failed close leaves a file id open that the library then
  // flushes again at exit, after main has returned (a segfault in its exit handler).
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create file access properties");
  check(H5Pset_fapl_core(fapl, 1 << 20, 0), "select the in-memory driver");
  static int counter = 0;  // names are per process; the core driver without store never uses them
  const std::string name = fmt::format("rheoband-image-{}", ++counter);
  Handle file(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose, "create a file");
  write(file);
  check(H5Fflush(file, H5F_SCOPE_LOCAL), "flush the file");
  const ssize_t size = H5Fget_file_image(file, nullptr, 0);
  if (size < 0) throw Hdf5Failure("measure the file image");
  std::string image(static_cast<std::size_t>(size), '\0');
  if (H5Fget_file_image(file, image.data(), image.size()) != size) throw Hdf5Failure("copy the file image");
  file.close("close the file");
  return image;
}

void writeH5md(const std::string& path, const H5mdContent& c) {
  std::string image;
  try {
    image = h5fileImage([&c](hid_t file) { writeContent(file, c); });
  } catch (const Hdf5Failure& e) {
    throw std::runtime_error(fmt::format("cannot write '{}': {}", path, e.what()));
  }
  replaceFileSynced(path, image);  // path.tmp, synced, renamed; removed on failure
}

std::vector<double> readH5mdObservable(const std::string& path, const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t raw = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (raw < 0) throw std::invalid_argument(fmt::format("cannot open HDF5 file '{}'", path));
  Handle file(raw, H5Fclose, "open " + path);
  const std::string where = "/observables/" + name + "/value";
  const hid_t rawSet = H5Dopen2(file, where.c_str(), H5P_DEFAULT);
  if (rawSet < 0) throw std::invalid_argument(fmt::format("'{}' has no {}", path, where));
  Handle set(rawSet, H5Dclose, "open " + where);
  Handle space(H5Dget_space(set), H5Sclose, "read the shape of " + where);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  std::vector<double> out(n);
  if (H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    throw std::invalid_argument(fmt::format("'{}': {} cannot be read", path, where));
  }
  return out;
}

}  // namespace rheoband::particle
