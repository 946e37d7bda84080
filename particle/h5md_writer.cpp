#include "particle/h5md_writer.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

namespace rheoband::particle {

namespace {

// Minimal RAII over HDF5 identifiers.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5 call failed");
  }
  ~Handle() { close_(id_); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }  // NOLINT: implicit by design, for the C API

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

Handle group(hid_t parent, const std::string& name) {
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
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
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  Handle set(H5Dcreate2(parent, name.c_str(), nativeType<T>(), space, H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose);
  if (H5Dwrite(set, nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    throw std::runtime_error("HDF5 write failed: " + name);
  }
}

void stringAttribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, value.size() + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  H5Awrite(attr, type, value.c_str());
}

void intAttribute(hid_t object, const std::string& name, const std::vector<int>& values) {
  const hsize_t dims = values.size();
  Handle space(H5Screate_simple(1, &dims, nullptr), H5Sclose);
  Handle attr(H5Acreate2(object, name.c_str(), H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  H5Awrite(attr, H5T_NATIVE_INT, values.data());
}

void stringDataset(hid_t parent, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, value.size() + 1);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle set(H5Dcreate2(parent, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose);
  H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.c_str());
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
}

}  // namespace

void writeH5md(const std::string& path, const H5mdContent& c) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const std::string tmp = path + ".tmp";
  {
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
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
      stringAttribute(box, "boundary", "periodic periodic");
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
  std::filesystem::rename(tmp, path);
}

std::vector<double> readH5mdObservable(const std::string& path, const std::string& name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t raw = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (raw < 0) throw std::invalid_argument(fmt::format("cannot open HDF5 file '{}'", path));
  Handle file(raw, H5Fclose);
  const std::string where = "/observables/" + name + "/value";
  const hid_t rawSet = H5Dopen2(file, where.c_str(), H5P_DEFAULT);
  if (rawSet < 0) throw std::invalid_argument(fmt::format("'{}' has no {}", path, where));
  Handle set(rawSet, H5Dclose);
  Handle space(H5Dget_space(set), H5Sclose);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  std::vector<double> out(n);
  H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  return out;
}

}  // namespace rheoband::particle
