#include "mpsfem/io/h5_series.hpp"

#include <hdf5.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace mpsfem::io {

namespace {

void check(herr_t status, const std::string& what, const std::filesystem::path& file) {
  if (status < 0) throw std::runtime_error(file.string() + ": HDF5 failed to " + what);
}

hid_t checked(hid_t id, const std::string& what, const std::filesystem::path& file) {
  if (id < 0) throw std::runtime_error(file.string() + ": HDF5 failed to " + what);
  return id;
}

std::uint64_t product(const std::vector<std::uint64_t>& shape) {
  return std::accumulate(shape.begin(), shape.end(), std::uint64_t{1}, std::multiplies<>());
}

std::vector<hsize_t> dims(const std::vector<std::uint64_t>& shape) { return {shape.begin(), shape.end()}; }

}  // namespace

H5Series::H5Series(const std::filesystem::path& file) : file_(file) {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(access, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);  // SWMR needs the latest format
  handle_ = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
  H5Pclose(access);
  checked(handle_, "create the file", file_);
}

H5Series::~H5Series() {
  for (auto& s : series_) H5Dclose(s->dataset_);
  if (handle_ >= 0) H5Fclose(handle_);
}

std::int64_t H5Series::group_for(const std::string& path) {
  // Creates the groups along `path` (all but its last component) and returns the innermost.
  hid_t group = H5Gopen2(handle_, "/", H5P_DEFAULT);
  std::size_t start = 0;
  for (std::size_t slash = path.find('/'); slash != std::string::npos; slash = path.find('/', start)) {
    const std::string name = path.substr(start, slash - start);
    start = slash + 1;
    if (name.empty()) continue;
    const hid_t next = H5Lexists(group, name.c_str(), H5P_DEFAULT) > 0
                           ? H5Gopen2(group, name.c_str(), H5P_DEFAULT)
                           : H5Gcreate2(group, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(group);
    group = checked(next, "create group " + name, file_);
  }
  return group;
}

namespace {

std::string leaf(const std::string& path) { return path.substr(path.rfind('/') + 1); }

void write_attribute(hid_t file, const std::string& name, hid_t type, const void* value,
                     const std::filesystem::path& path) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = checked(H5Acreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "create attribute " + name, path);
  check(H5Awrite(attr, type, value), "write attribute " + name, path);
  H5Aclose(attr);
  H5Sclose(space);
}

}  // namespace

void H5Series::attribute(const std::string& name, double value) {
  write_attribute(handle_, name, H5T_NATIVE_DOUBLE, &value, file_);
}

void H5Series::attribute(const std::string& name, std::int64_t value) {
  write_attribute(handle_, name, H5T_NATIVE_INT64, &value, file_);
}

void H5Series::attribute(const std::string& name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::max<std::size_t>(value.size(), 1));
  H5Tset_cset(type, H5T_CSET_UTF8);
  write_attribute(handle_, name, type, value.c_str(), file_);
  H5Tclose(type);
}

namespace {

void write_fixed(hid_t group, const std::string& name, hid_t file_type, hid_t memory_type, const void* data,
                 const std::vector<std::uint64_t>& shape, const std::filesystem::path& path) {
  const auto d = dims(shape);
  const hid_t space = H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr);
  const hid_t create = H5Pcreate(H5P_DATASET_CREATE);
  // Large arrays (particle snapshots) are stored byte-shuffled and deflated at the fastest level: half the size
  // for a few milliseconds per snapshot, which matters where restart points are kept from one machine to the next.
  constexpr std::uint64_t compress_from = 4096, rows_per_chunk = 65536;
  if (product(shape) >= compress_from && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    std::vector<hsize_t> chunk = d;
    chunk[0] = std::min<hsize_t>(chunk[0], rows_per_chunk);
    H5Pset_chunk(create, static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(create);
    H5Pset_deflate(create, 1);
  }
  const hid_t set = checked(H5Dcreate2(group, name.c_str(), file_type, space, H5P_DEFAULT, create, H5P_DEFAULT),
                            "create dataset " + name, path);
  H5Pclose(create);
  if (product(shape) > 0) check(H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset " + name, path);
  H5Dclose(set);
  H5Sclose(space);
}

}  // namespace

void H5Series::fixed(const std::string& path, const std::vector<double>& values, const std::vector<std::uint64_t>& shape) {
  if (started_) throw std::logic_error("H5Series::fixed after start()");
  if (product(shape) != values.size()) throw std::invalid_argument(path + ": shape does not match the values");
  const hid_t group = group_for(path);
  write_fixed(group, leaf(path), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(), shape, file_);
  H5Gclose(group);
}

void H5Series::fixed(const std::string& path, const std::vector<std::int64_t>& values, const std::vector<std::uint64_t>& shape) {
  if (started_) throw std::logic_error("H5Series::fixed after start()");
  if (product(shape) != values.size()) throw std::invalid_argument(path + ": shape does not match the values");
  const hid_t group = group_for(path);
  write_fixed(group, leaf(path), H5T_STD_I64LE, H5T_NATIVE_INT64, values.data(), shape, file_);
  H5Gclose(group);
}

H5Series::Series& H5Series::series(const std::string& path, const std::vector<std::uint64_t>& row, bool integer) {
  if (started_) throw std::logic_error("H5Series::series after start()");
  std::vector<hsize_t> initial{0}, maximum{H5S_UNLIMITED}, chunk{1};
  const std::uint64_t row_size = product(row);
  // About 64 KiB per chunk: big enough for throughput, small enough to flush cheaply every step.
  chunk[0] = std::max<hsize_t>(1, 8192 / std::max<std::uint64_t>(row_size, 1));
  for (std::uint64_t extent : row) {
    initial.push_back(extent);
    maximum.push_back(extent);
    chunk.push_back(std::max<std::uint64_t>(extent, 1));
  }
  const hid_t space = H5Screate_simple(static_cast<int>(initial.size()), initial.data(), maximum.data());
  const hid_t create = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(create, static_cast<int>(chunk.size()), chunk.data());
  const hid_t group = group_for(path);
  const hid_t set = H5Dcreate2(group, leaf(path).c_str(), integer ? H5T_STD_I64LE : H5T_IEEE_F64LE, space,
                               H5P_DEFAULT, create, H5P_DEFAULT);
  H5Gclose(group);
  H5Pclose(create);
  H5Sclose(space);
  checked(set, "create series " + path, file_);
  series_.push_back(std::unique_ptr<Series>(new Series(set, path, row, integer)));
  return *series_.back();
}

void H5Series::start() {
  check(H5Fstart_swmr_write(handle_), "start SWMR writing", file_);
  started_ = true;
}

void H5Series::flush() { check(H5Fflush(handle_, H5F_SCOPE_GLOBAL), "flush", file_); }

namespace {

// Whether `path` names an object in `file` (every group along it must exist for H5Lexists).
bool exists(hid_t file, const std::string& path) {
  for (std::size_t slash = path.find('/'); ; slash = path.find('/', slash + 1)) {
    const std::string prefix = path.substr(0, slash);
    if (!prefix.empty() && H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
  }
}

std::string parent(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash);
}

// The whole of a dataset: its shape and its values as `memory_type`.
template <class T>
std::vector<T> read_all(hid_t file, const std::string& path, hid_t memory_type, std::vector<hsize_t>& shape,
                        const std::filesystem::path& name) {
  const hid_t set = checked(H5Dopen2(file, path.c_str(), H5P_DEFAULT), "open " + path, name);
  const hid_t space = H5Dget_space(set);
  shape.assign(static_cast<std::size_t>(std::max(H5Sget_simple_extent_ndims(space), 0)), 0);
  H5Sget_simple_extent_dims(space, shape.data(), nullptr);
  H5Sclose(space);
  std::vector<T> values(std::accumulate(shape.begin(), shape.end(), hsize_t{1}, std::multiplies<>()));
  const herr_t status = values.empty() ? 0 : H5Dread(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(set);
  check(status, "read " + path, name);
  return values;
}

// A file being written in SWMR mode opens for SWMR reading; a file that was closed normally opens either way.
// Returns a negative id when neither works.
hid_t open_for_reading(const std::filesystem::path& file) {
  const hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  return id >= 0 ? id : H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
}

}  // namespace

std::vector<std::vector<double>> Dataset::rows() const {
  std::vector<std::vector<double>> out;
  if (shape.empty()) return out;
  const std::size_t width = shape.size() == 1 ? 1 : static_cast<std::size_t>(product({shape.begin() + 1, shape.end()}));
  for (std::size_t r = 0; r < shape[0]; ++r)
    out.emplace_back(values.begin() + static_cast<std::ptrdiff_t>(r * width),
                     values.begin() + static_cast<std::ptrdiff_t>((r + 1) * width));
  return out;
}

bool has_dataset(const std::filesystem::path& file, const std::string& path) {
  if (!std::filesystem::exists(file)) return false;
  H5E_auto2_t handler = nullptr;
  void* data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &handler, &data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // a file that is not HDF5 answers false, not with a printed stack
  const hid_t h5 = open_for_reading(file);
  H5Eset_auto2(H5E_DEFAULT, handler, data);
  if (h5 < 0) return false;
  const bool found = exists(h5, path);
  H5Fclose(h5);
  return found;
}

Dataset read_dataset(const std::filesystem::path& file, const std::string& path) {
  const hid_t h5 = checked(open_for_reading(file), "open the file", file);
  Dataset out;
  try {
    if (!exists(h5, path)) throw std::runtime_error(file.string() + ": " + path + ": dataset missing");
    std::vector<hsize_t> shape;
    out.values = read_all<double>(h5, path, H5T_NATIVE_DOUBLE, shape, file);
    out.shape.assign(shape.begin(), shape.end());
  } catch (...) {
    H5Fclose(h5);
    throw;
  }
  H5Fclose(h5);
  return out;
}

void H5Series::carry_until(const std::filesystem::path& from, std::int64_t last_tick) {
  if (!started_) throw std::logic_error("H5Series::carry_until before start()");
  const hid_t old = checked(open_for_reading(from), "open the earlier file", from);
  try {
    for (const auto& s : series_) {
      std::string group = parent(s->path_);
      while (!group.empty() && !exists(old, group + "/tick")) group = parent(group);
      if (group.empty()) continue;
      std::vector<hsize_t> shape;
      const std::vector<std::int64_t> ticks = read_all<std::int64_t>(old, group + "/tick", H5T_NATIVE_INT64, shape, from);
      std::uint64_t keep = 0;
      while (keep < ticks.size() && ticks[keep] <= last_tick) ++keep;
      if (!exists(old, s->path_)) {  // left out of the earlier file (a pack drops what can be derived)
        s->write_not_kept(keep);
        continue;
      }
      const auto check_shape = [&](const std::vector<hsize_t>& got) {
        if (got.size() != s->row_.size() + 1 || !std::equal(s->row_.begin(), s->row_.end(), got.begin() + 1))
          throw std::runtime_error(from.string() + ": " + s->path_ + ": its rows have another shape than this run's");
        keep = std::min<std::uint64_t>(keep, got[0]);
      };
      if (s->integer_) {
        const auto values = read_all<std::int64_t>(old, s->path_, H5T_NATIVE_INT64, shape, from);
        check_shape(shape);
        s->write(values.data(), keep);
      } else {
        const auto values = read_all<double>(old, s->path_, H5T_NATIVE_DOUBLE, shape, from);
        check_shape(shape);
        s->write(values.data(), keep);
      }
    }
  } catch (...) {
    H5Fclose(old);
    throw;
  }
  H5Fclose(old);
  flush();
}

H5Series::Series::Series(std::int64_t dataset, std::string path, std::vector<std::uint64_t> row, bool integer)
    : dataset_(dataset), path_(std::move(path)), row_(std::move(row)), row_size_(product(row_)), integer_(integer) {}

void H5Series::Series::write_not_kept(std::uint64_t rows) {
  if (integer_) {
    write(std::vector<std::int64_t>(rows * row_size_, -1).data(), rows);
  } else {
    write(std::vector<double>(rows * row_size_, std::numeric_limits<double>::quiet_NaN()).data(), rows);
  }
}

void H5Series::Series::write(const void* data, std::uint64_t rows) {
  if (rows == 0) return;
  std::vector<hsize_t> extent{rows_ + rows}, offset{rows_}, count{rows};
  for (std::uint64_t e : row_) {
    extent.push_back(e);
    offset.push_back(0);
    count.push_back(e);
  }
  if (H5Dset_extent(dataset_, extent.data()) < 0) throw std::runtime_error("HDF5 failed to extend a series");
  const hid_t file_space = H5Dget_space(dataset_);
  H5Sselect_hyperslab(file_space, H5S_SELECT_SET, offset.data(), nullptr, count.data(), nullptr);
  const hid_t memory_space = H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr);
  const herr_t status =
      H5Dwrite(dataset_, integer_ ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, memory_space, file_space, H5P_DEFAULT, data);
  H5Sclose(memory_space);
  H5Sclose(file_space);
  if (status < 0) throw std::runtime_error("HDF5 failed to append to a series");
  rows_ += rows;
}

void H5Series::Series::append(const double* row) {
  if (integer_) throw std::logic_error("float row appended to an integer series");
  write(row);
}

void H5Series::Series::append(const std::vector<double>& row) {
  if (row.size() != row_size_) throw std::invalid_argument("series row has the wrong size");
  append(row.data());
}

void H5Series::Series::append(double scalar) {
  if (row_size_ != 1) throw std::invalid_argument("scalar appended to a series of rows");
  append(&scalar);
}

void H5Series::Series::append(std::int64_t scalar) {
  if (!integer_ || row_size_ != 1) throw std::logic_error("integer appended to a float or row series");
  write(&scalar);
}

}  // namespace mpsfem::io
