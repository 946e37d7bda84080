#include "coupling/hdf5_output.hpp"

#include <cerrno>
#include <exception>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "particle/durable_file.hpp"

namespace rheoband::coupling {

namespace {
// A double dataset of the given shape (1 or 2 dimensions), created and written in one go.
void writeDoubles(hid_t location, const std::string& name, int rank, const hsize_t* dims,
                  const double* data, std::size_t count) {
  const hid_t space = H5Screate_simple(rank, dims, nullptr);
  const hid_t set = H5Dcreate2(location, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT);
  if (set < 0) {
    H5Sclose(space);
    throw std::runtime_error("cannot create HDF5 dataset " + name);
  }
  const bool written = count == 0 || H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
  const bool closed = H5Dclose(set) >= 0;
  H5Sclose(space);
  if (!written || !closed) throw std::runtime_error("cannot write HDF5 dataset " + name);
}
}  // namespace

void writeDataset(hid_t location, const std::string& name, const std::vector<double>& data) {
  const hsize_t n = data.size();
  writeDoubles(location, name, 1, &n, data.data(), data.size());
}

void writeDataset2d(hid_t location, const std::string& name, const std::vector<std::vector<double>>& rows) {
  const hsize_t dims[2] = {rows.size(), rows.empty() ? 0 : rows.front().size()};
  std::vector<double> flat;
  flat.reserve(dims[0] * dims[1]);
  for (const auto& r : rows) {
    if (r.size() != dims[1]) throw std::invalid_argument("HDF5 dataset " + name + ": rows of unequal length");
    flat.insert(flat.end(), r.begin(), r.end());
  }
  writeDoubles(location, name, 2, dims, flat.data(), flat.size());
}

namespace {
hid_t createInMemory(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0 || H5Pset_fapl_core(fapl, 1 << 20, 0) < 0) {
    if (fapl >= 0) H5Pclose(fapl);
    throw std::runtime_error(fmt::format("cannot write '{}': HDF5 refused the in-memory driver", path));
  }
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (file < 0) throw std::runtime_error(fmt::format("cannot write '{}': HDF5 could not create it", path));
  return file;
}
}  // namespace

// Built in memory and written by replaceFileSynced: HDF5 never meets a full disk (whose failed
// close leaves a file id open that the library flushes again in its exit handler, a segfault).
Hdf5File::Hdf5File(std::string path)
    : path_(std::move(path)), file_(createInMemory(path_)), unwinding_(std::uncaught_exceptions()) {}

Hdf5File::~Hdf5File() noexcept(false) {
  bool ok = true;
  for (auto it = groups_.rbegin(); it != groups_.rend(); ++it) ok = H5Gclose(*it) >= 0 && ok;
  std::string image;
  if (ok && H5Fflush(file_, H5F_SCOPE_LOCAL) >= 0) {
    const ssize_t size = H5Fget_file_image(file_, nullptr, 0);
    if (size >= 0) {
      image.resize(static_cast<std::size_t>(size));
      ok = H5Fget_file_image(file_, image.data(), image.size()) == size;
    } else {
      ok = false;
    }
  } else {
    ok = false;
  }
  ok = H5Fclose(file_) >= 0 && ok;
  if (std::uncaught_exceptions() > unwinding_) return;  // a failed write: no file at all
  if (!ok) throw std::runtime_error(fmt::format("cannot write '{}': HDF5 could not complete the file", path_));
  particle::replaceFileSynced(path_, image);
}

hid_t Hdf5File::group(const std::string& name) {
  const hid_t g = H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) throw std::runtime_error("cannot create HDF5 group " + name);
  groups_.push_back(g);
  return g;
}

}  // namespace rheoband::coupling
