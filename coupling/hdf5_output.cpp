#include "coupling/hdf5_output.hpp"

#include <filesystem>
#include <stdexcept>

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
  if (count > 0) H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(set);
  H5Sclose(space);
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

Hdf5File::Hdf5File(std::string path)
    : path_(std::move(path)),
      file_(H5Fcreate((path_ + ".tmp").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)) {
  if (file_ < 0) throw std::runtime_error("cannot create " + path_ + ".tmp");
}

Hdf5File::~Hdf5File() {
  for (auto it = groups_.rbegin(); it != groups_.rend(); ++it) H5Gclose(*it);
  H5Fclose(file_);
  std::error_code ignored;
  std::filesystem::rename(path_ + ".tmp", path_, ignored);
}

hid_t Hdf5File::group(const std::string& name) {
  const hid_t g = H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (g < 0) throw std::runtime_error("cannot create HDF5 group " + name);
  groups_.push_back(g);
  return g;
}

}  // namespace rheoband::coupling
