#include "recorded_loads.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <stdexcept>
#include <string>

namespace mpsfem::structure {

namespace {

constexpr const char* kForce = "/structure/advance/force";
constexpr const char* kTick = "/structure/advance/tick";

// Closes an HDF5 handle on scope exit.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

std::vector<hsize_t> extents(const std::string& where, hid_t dataset) {
  const Handle space(H5Dget_space(dataset), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw std::runtime_error(where + ": cannot read its shape");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

}  // namespace

RecordedLoads read_recorded_loads(const std::filesystem::path& file, int nodes) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported as exceptions below
  // A coupler file is written in SWMR mode; a file that was closed normally opens either way.
  hid_t id = H5Fopen(file.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  if (id < 0) id = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw std::runtime_error(file.string() + ": cannot open as HDF5");
  const Handle h5(id, H5Fclose);

  const auto open = [&](const char* path) {
    const hid_t dataset = H5Dopen2(h5.get(), path, H5P_DEFAULT);
    if (dataset < 0) throw std::runtime_error(fmt::format("{}: {}: dataset missing", file.string(), path));
    return dataset;
  };
  const Handle force(open(kForce), H5Dclose), tick(open(kTick), H5Dclose);
  const std::string force_where = file.string() + ": " + kForce;
  const std::vector<hsize_t> force_dims = extents(force_where, force.get());
  const std::vector<hsize_t> tick_dims = extents(file.string() + ": " + kTick, tick.get());
  if (force_dims.size() != 3 || force_dims[1] != static_cast<hsize_t>(nodes) || force_dims[2] != 3)
    throw std::runtime_error(fmt::format("{}: expected shape [W, {}, 3] for this case's {} nodes", force_where, nodes, nodes));
  if (tick_dims.size() != 1 || tick_dims[0] != force_dims[0])
    throw std::runtime_error(fmt::format("{}: {}: expected shape [{}]", file.string(), kTick, force_dims[0]));

  const std::size_t steps = force_dims[0];
  std::vector<double> values(steps * static_cast<std::size_t>(nodes) * 3);
  RecordedLoads loads;
  loads.ticks.resize(steps);
  if (steps > 0 && (H5Dread(force.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0 ||
                    H5Dread(tick.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, loads.ticks.data()) < 0))
    throw std::runtime_error(file.string() + ": cannot read the recorded loads");

  const Eigen::Index row = static_cast<Eigen::Index>(nodes) * 3;
  for (std::size_t w = 0; w < steps; ++w) {
    const std::int64_t previous = w == 0 ? 0 : loads.ticks[w - 1];
    if (loads.ticks[w] <= previous)
      throw std::runtime_error(fmt::format("{}: {}[{}] = {}: ticks must increase from 0", file.string(), kTick, w,
                                           loads.ticks[w]));
    loads.forces.emplace_back(Eigen::Map<const Eigen::VectorXd>(values.data() + w * row, row));
  }
  return loads;
}

}  // namespace mpsfem::structure
