#pragma once
// Small HDF5 helpers for the coupling's result files (tables and profiles; the particle engine
// writes its own H5MD files). A file is built in memory and, when closed, written to NAME.tmp,
// synced and renamed.
#include <string>
#include <vector>

#include <hdf5.h>

namespace rheoband::coupling {

// A 1D double dataset `name` under `location` (a file or group id).
void writeDataset(hid_t location, const std::string& name, const std::vector<double>& data);
// A 2D double dataset rows x cols (row-major; all rows of equal length, at least one row).
void writeDataset2d(hid_t location, const std::string& name, const std::vector<std::vector<double>>& rows);

class Hdf5File {
 public:
  explicit Hdf5File(std::string path);
  // Closes every group and the file; unless an exception is unwinding, writes path.tmp, syncs it
  // and renames it to path, throwing (one line naming the path and the reason) on failure. On
  // the error path nothing is written.
  ~Hdf5File() noexcept(false);
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;
  hid_t id() const { return file_; }
  hid_t group(const std::string& name);  // created, closed with the file

 private:
  std::string path_;
  hid_t file_;
  std::vector<hid_t> groups_;
  int unwinding_;  // uncaught exceptions at construction
};

}  // namespace rheoband::coupling
