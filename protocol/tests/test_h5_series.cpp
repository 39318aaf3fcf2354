#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "mpsfem/io/h5_series.hpp"

using mpsfem::io::H5Series;

namespace {

std::filesystem::path scratch(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("mpsfem-h5-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::vector<double> read_all(hid_t file, const char* path, std::vector<hsize_t>& dims) {
  const hid_t set = H5Dopen2(file, path, H5P_DEFAULT);
  const hid_t space = H5Dget_space(set);
  dims.assign(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)), 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  std::vector<double> values(n);
  if (n) H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Sclose(space);
  H5Dclose(set);
  return values;
}

void write_rows(const std::filesystem::path& file, int rows) {
  H5Series out(file);
  out.attribute("case", std::string("demo"));
  out.fixed("geometry/position", std::vector<double>{1, 2, 3, 4}, {2, 2});
  auto& time = out.series("time", {});
  auto& state = out.series("state/value", {3});
  out.start();
  for (int i = 0; i < rows; ++i) {
    time.append(static_cast<double>(i));
    state.append(std::vector<double>{double(i), 2.0 * i, 3.0 * i});
    out.flush();
  }
}

}  // namespace

TEST(H5Series, RowsAndFixedDatasetsReadBack) {
  const auto file = scratch("rows.h5");
  write_rows(file, 5);
  const hid_t h = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(h, 0);
  std::vector<hsize_t> dims;
  EXPECT_EQ(read_all(h, "geometry/position", dims), (std::vector<double>{1, 2, 3, 4}));
  const auto state = read_all(h, "state/value", dims);
  ASSERT_EQ(dims, (std::vector<hsize_t>{5, 3}));
  EXPECT_DOUBLE_EQ(state[4 * 3 + 2], 12.0);
  H5Fclose(h);
}

// A writer killed at a random moment leaves a file a SWMR reader opens, with every
// row it holds complete and correct.
TEST(H5Series, KilledWriterLeavesReadableRows) {
  for (int trial = 0; trial < 3; ++trial) {
    const auto file = scratch("killed-" + std::to_string(trial) + ".h5");
    const pid_t child = fork();
    if (child == 0) {
      write_rows(file, 1'000'000);
      _exit(0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(150 + 70 * trial));
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
    const hid_t h = H5Fopen(file.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
    ASSERT_GE(h, 0) << "trial " << trial;
    std::vector<hsize_t> dims;
    const auto time = read_all(h, "time", dims);
    const auto state = read_all(h, "state/value", dims);
    EXPECT_GT(time.size(), 0u);
    for (std::size_t i = 0; i < time.size(); ++i) ASSERT_EQ(time[i], double(i));
    for (std::size_t i = 0; i < state.size() / 3; ++i) ASSERT_EQ(state[3 * i + 2], 3.0 * i);
    H5Fclose(h);
  }
}
