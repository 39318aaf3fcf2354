#include "restart.hpp"

#include "mpsfem/io/h5_series.hpp"
#include "mpsfem/protocol/time_base.hpp"

#include <fmt/format.h>

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace fs = std::filesystem;

namespace mpsfem::fluid {

namespace {

// Closes an HDF5 handle on scope exit.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

template <class T>
std::vector<T> read_dataset(hid_t file, const char* name, hid_t type, std::size_t expected) {
  Handle set{H5Dopen2(file, name, H5P_DEFAULT), H5Dclose};
  if (set.id < 0) throw std::runtime_error(std::string("no dataset ") + name);
  Handle space{H5Dget_space(set.id), H5Sclose};
  const auto count = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id));
  if (count != expected) throw std::runtime_error(std::string("dataset ") + name + " has the wrong size");
  std::vector<T> values(count);
  if (H5Dread(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw std::runtime_error(std::string("cannot read ") + name);
  return values;
}

double read_attribute(hid_t file, const char* name, hid_t type) {
  Handle attribute{H5Aopen(file, name, H5P_DEFAULT), H5Aclose};
  if (attribute.id < 0) throw std::runtime_error(std::string("no attribute ") + name);
  if (type == H5T_NATIVE_INT64) {
    std::int64_t value = 0;
    H5Aread(attribute.id, type, &value);
    return static_cast<double>(value);
  }
  double value = 0.0;
  H5Aread(attribute.id, type, &value);
  return value;
}

RestartPoint read_snapshot(const fs::path& path) {
  Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) throw std::runtime_error("cannot open");
  Handle ids{H5Dopen2(file.id, "id", H5P_DEFAULT), H5Dclose};
  if (ids.id < 0) throw std::runtime_error("no id dataset");
  Handle space{H5Dget_space(ids.id), H5Sclose};
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id));
  const auto position = read_dataset<double>(file.id, "position", H5T_NATIVE_DOUBLE, 2 * n);
  const auto velocity = read_dataset<double>(file.id, "velocity", H5T_NATIVE_DOUBLE, 2 * n);
  const auto pressure = read_dataset<double>(file.id, "pressure", H5T_NATIVE_DOUBLE, n);
  const auto kind = read_dataset<std::int64_t>(file.id, "kind", H5T_NATIVE_INT64, n);
  const auto body = read_dataset<std::int64_t>(file.id, "body", H5T_NATIVE_INT64, n);
  const auto id = read_dataset<std::int64_t>(file.id, "id", H5T_NATIVE_INT64, n);
  RestartPoint point;
  point.file = path;
  point.time = read_attribute(file.id, "time", H5T_NATIVE_DOUBLE);
  point.step = static_cast<long>(read_attribute(file.id, "step", H5T_NATIVE_INT64));
  Particles& p = point.particles;
  for (std::size_t i = 0; i < n; ++i) {
    p.add({position[2 * i], position[2 * i + 1]}, static_cast<Kind>(kind[i]), static_cast<int>(body[i]));
    p.velocity[i] = {velocity[2 * i], velocity[2 * i + 1]};
    p.pressure[i] = pressure[i];
  }
  p.restore_ids(id);
  return point;
}

// Snapshots cut short by a kill are expected while looking for a restart point: HDF5 should not print their errors.
struct QuietHdf5Errors {
  H5E_auto2_t handler = nullptr;
  void* data = nullptr;
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &handler, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, handler, data); }
};

}  // namespace

std::optional<RestartPoint> latest_restart_point(const fs::path& output) {
  std::vector<fs::path> snapshots;
  if (fs::is_directory(output / "snapshots"))
    for (const auto& entry : fs::directory_iterator(output / "snapshots"))
      if (entry.path().extension() == ".h5") snapshots.push_back(entry.path());
  std::sort(snapshots.rbegin(), snapshots.rend());  // step_NNNNNN.h5: newest first
  const QuietHdf5Errors quiet;
  std::optional<RestartPoint> found;
  for (const fs::path& path : snapshots) {
    try {
      found = read_snapshot(path);
      break;
    } catch (const std::exception&) {
    }
  }
  return found;
}

RestartPoint restart_point_at_time(const fs::path& output, std::int64_t ticks) {
  const fs::path folder = output / "snapshots";
  const QuietHdf5Errors quiet;
  if (fs::is_directory(folder))
    for (const auto& entry : fs::directory_iterator(folder)) {
      if (entry.path().extension() != ".h5") continue;
      double time = 0.0;
      try {
        time = snapshot_time_and_count(entry.path()).first;
      } catch (const std::runtime_error&) {
        continue;  // cut short by a kill: not a restart point
      }
      if (std::llround(time / protocol::kSecondsPerTick) == ticks) return read_snapshot(entry.path());
    }
  throw std::runtime_error(fmt::format("{}: no snapshot at t = {:.9g} s", folder.string(), ticks * protocol::kSecondsPerTick));
}

std::pair<double, std::size_t> snapshot_time_and_count(const fs::path& path) {
  Handle file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) throw std::runtime_error(path.string() + ": cannot open the snapshot");
  Handle set{H5Dopen2(file.id, "pressure", H5P_DEFAULT), H5Dclose};
  Handle space{H5Dget_space(set.id), H5Sclose};
  return {read_attribute(file.id, "time", H5T_NATIVE_DOUBLE),
          static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id))};
}

std::vector<std::vector<double>> read_rows(const fs::path& path, const std::string& dataset) {
  if (!io::has_dataset(path, dataset)) return {};
  return io::read_dataset(path, dataset).rows();
}

}  // namespace mpsfem::fluid
