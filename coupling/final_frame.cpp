#include "coupling/final_frame.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <hdf5.h>

#include "particle/box.hpp"

namespace rheoband::coupling {

namespace {

// One dataset as doubles; `dims` receives its shape.
std::vector<double> readDoubles(hid_t file, const std::string& path, const std::string& where,
                                std::vector<hsize_t>& dims) {
  const hid_t set = H5Dopen2(file, where.c_str(), H5P_DEFAULT);
  if (set < 0) throw std::invalid_argument(fmt::format("'{}' has no {}", path, where));
  const hid_t space = H5Dget_space(set);
  const int rank = H5Sget_simple_extent_ndims(space);
  dims.assign(static_cast<std::size_t>(std::max(rank, 0)), 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  std::vector<double> out(n);
  const herr_t status = n == 0 ? 0 : H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data());
  H5Sclose(space);
  H5Dclose(set);
  if (status < 0) throw std::invalid_argument(fmt::format("'{}': {} cannot be read", path, where));
  return out;
}

}  // namespace

FinalFrame readFinalFrame(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::invalid_argument(fmt::format("cannot open HDF5 file '{}'", path));
  FinalFrame f;
  try {
    std::vector<hsize_t> dims;
    const auto pos = readDoubles(file, path, "/particles/all/position/value", dims);
    if (dims.size() != 3 || dims[2] != 2)
      throw std::invalid_argument(fmt::format("'{}': position is not one frame of 2D positions", path));
    const auto n = static_cast<std::size_t>(dims[1]);
    const auto frameTime = readDoubles(file, path, "/particles/all/position/time", dims);
    f.diameter = readDoubles(file, path, "/particles/all/diameter", dims);
    const auto edges = readDoubles(file, path, "/particles/all/box/edges/value", dims);
    const auto strain = readDoubles(file, path, "/observables/strain/value", dims);
    const auto strainTime = readDoubles(file, path, "/observables/strain/time", dims);
    const auto rate = readDoubles(file, path, "/particles/all/lees_edwards/shear_rate/value", dims);
    if (f.diameter.size() != n || edges.size() < 4 || strain.empty() || strainTime.size() != strain.size() ||
        rate.empty() || frameTime.size() != 1)
      throw std::invalid_argument(fmt::format("'{}': the final frame's parts do not fit together", path));
    f.length = edges[edges.size() - 1];  // the last frame's edge b = (offset, L)
    f.strain = strain.back() + rate.back() * (frameTime[0] - strainTime.back());
    f.x.resize(n);
    f.y.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      f.x[i] = pos[2 * i];
      f.y[i] = pos[2 * i + 1];
    }
  } catch (...) {
    H5Fclose(file);
    throw;
  }
  H5Fclose(file);
  return f;
}

ContactNumbers contactNumbers(const FinalFrame& f, double u) {
  const std::size_t n = f.x.size();
  particle::LeesEdwardsBox box(f.length);
  box.setStrain(f.strain);
  std::vector<std::vector<std::size_t>> neighbours(n);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const auto m = box.minimumImage(f.x[i] - f.x[j], f.y[i] - f.y[j]);
      const double dij = 0.5 * (f.diameter[i] + f.diameter[j]);
      const double r = std::hypot(m.dx, m.dy);
      const bool contact = u > 0 ? r < dij * (1.0 + 2.0 * u) : r <= dij;
      if (!contact) continue;
      neighbours[i].push_back(j);
      neighbours[j].push_back(i);
      ++pairs;
    }
  }
  ContactNumbers c;
  c.z = n > 0 ? 2.0 * static_cast<double>(pairs) / static_cast<double>(n) : 0.0;
  std::vector<std::size_t> degree(n);
  std::vector<bool> removed(n, false);
  for (std::size_t i = 0; i < n; ++i) degree[i] = neighbours[i].size();
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (removed[i] || degree[i] >= 3) continue;
      removed[i] = true;
      changed = true;
      ++c.rattlers;
      for (const std::size_t j : neighbours[i]) {
        if (!removed[j]) {
          --degree[j];
          --pairs;
        }
      }
    }
  }
  const auto kept = static_cast<double>(n) - static_cast<double>(c.rattlers);
  c.zNoRattlers = kept > 0 ? 2.0 * static_cast<double>(pairs) / kept : 0.0;
  return c;
}

}  // namespace rheoband::coupling
