#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "mpsfem/io/h5_series.hpp"
#include "mpsfem/scratch_directory.hpp"

using mpsfem::ScratchDirectory;
using mpsfem::io::H5Series;

namespace {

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
  const ScratchDirectory scratch;
  const auto file = scratch / "rows.h5";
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

// A particle snapshot's arrays come back bit for bit and take less room than their raw bytes (shuffle + deflate):
// positions of a lattice with small displacements, as a snapshot holds them.
TEST(H5Series, LargeFixedArraysAreStoredCompressedAndReadBackExactly) {
  const ScratchDirectory scratch;
  const auto file = scratch / "large.h5";
  const std::size_t n = 100000;
  std::vector<double> position(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    position[2 * i] = 0.01 * static_cast<double>(i % 700) + 1e-5 * std::sin(0.37 * static_cast<double>(i));
    position[2 * i + 1] = 0.01 * static_cast<double>(i / 700) + 1e-5 * std::cos(0.11 * static_cast<double>(i));
  }
  {
    H5Series out(file);
    out.fixed("position", position, {n, 2});
  }
  const hid_t h = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(h, 0);
  std::vector<hsize_t> dims;
  EXPECT_EQ(read_all(h, "position", dims), position);
  EXPECT_EQ(dims, (std::vector<hsize_t>{n, 2}));
  const hid_t set = H5Dopen2(h, "position", H5P_DEFAULT);
  EXPECT_LT(H5Dget_storage_size(set), 0.8 * sizeof(double) * position.size());
  H5Dclose(set);
  H5Fclose(h);
}

// A writer killed at a random moment leaves a file a SWMR reader opens, with every
// row it holds complete and correct.
TEST(H5Series, KilledWriterLeavesReadableRows) {
  const ScratchDirectory scratch;  // the killed child runs no destructor: the parent alone removes it
  for (int trial = 0; trial < 3; ++trial) {
    const auto file = scratch / ("killed-" + std::to_string(trial) + ".h5");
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

// A resumed run keeps, per group, the rows whose tick (the group's own `tick`, or the nearest enclosing
// group's) is at most the restart tick; groups written at different rates keep different counts.
TEST(H5Series, CarryUntilKeepsEachGroupsRowsUpToTheTick) {
  const ScratchDirectory scratch;
  const auto before = scratch / "before.h5", after = scratch / "after.h5";
  auto layout = [](H5Series& out) {
    struct {
      H5Series::Series *fast_tick, *fast_value, *slow_tick, *slow_nested, *untimed;
    } s{&out.series("fast/tick", {}, true), &out.series("fast/value", {2}), &out.series("slow/tick", {}, true),
        &out.series("slow/energy/kinetic", {}), &out.series("steps", {})};
    out.start();
    return s;
  };
  {
    H5Series out(before);
    auto s = layout(out);
    for (std::int64_t tick = 1; tick <= 10; ++tick) {
      s.fast_tick->append(tick);
      s.fast_value->append(std::vector<double>{double(tick), -double(tick)});
      if (tick % 4 == 0) {
        s.slow_tick->append(tick);
        s.slow_nested->append(0.5 * double(tick));
      }
      s.untimed->append(1.0);
    }
    out.flush();
  }
  H5Series out(after);
  auto s = layout(out);
  out.carry_until(before, 6);
  EXPECT_EQ(s.fast_tick->rows(), 6u);
  EXPECT_EQ(s.fast_value->rows(), 6u);
  EXPECT_EQ(s.slow_tick->rows(), 1u);     // tick 4 (8 is past 6)
  EXPECT_EQ(s.slow_nested->rows(), 1u);   // by slow/tick
  EXPECT_EQ(s.untimed->rows(), 0u);       // no tick to go by
  s.fast_tick->append(std::int64_t{7});  // the run goes on after the carried rows
  out.flush();
  const hid_t h = H5Fopen(after.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  ASSERT_GE(h, 0);
  std::vector<hsize_t> dims;
  EXPECT_EQ(read_all(h, "fast/value", dims), (std::vector<double>{1, -1, 2, -2, 3, -3, 4, -4, 5, -5, 6, -6}));
  EXPECT_EQ(read_all(h, "slow/energy/kinetic", dims), (std::vector<double>{2.0}));
  EXPECT_EQ(read_all(h, "fast/tick", dims), (std::vector<double>{1, 2, 3, 4, 5, 6, 7}));
  H5Fclose(h);
}

TEST(H5Series, CarryUntilFillsASeriesTheEarlierFileLeftOutRowForRowWithItsTicks) {
  // A packed record leaves a derivable series out; the resumed run's rows must still line up with the ticks.
  const ScratchDirectory scratch;
  const auto before = scratch / "left_out_before.h5", after = scratch / "left_out_after.h5";
  {
    H5Series out(before);
    auto& tick = out.series("g/tick", {}, true);
    out.start();
    for (std::int64_t t = 1; t <= 5; ++t) tick.append(t);
    out.flush();
  }
  H5Series out(after);
  auto& tick = out.series("g/tick", {}, true);
  auto& position = out.series("g/position", {2});
  auto& count = out.series("g/count", {}, true);
  out.start();
  out.carry_until(before, 3);
  EXPECT_EQ(tick.rows(), 3u);
  EXPECT_EQ(position.rows(), 3u);
  EXPECT_EQ(count.rows(), 3u);
  tick.append(std::int64_t{4});
  position.append(std::vector<double>{0.5, 1.5});
  count.append(std::int64_t{7});
  out.flush();
  const hid_t h = H5Fopen(after.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  ASSERT_GE(h, 0);
  std::vector<hsize_t> dims;
  const auto values = read_all(h, "g/position", dims);
  ASSERT_EQ(values.size(), 8u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_TRUE(std::isnan(values[i])) << i;
  EXPECT_EQ(values[6], 0.5);
  EXPECT_EQ(values[7], 1.5);
  EXPECT_EQ(read_all(h, "g/count", dims), (std::vector<double>{-1, -1, -1, 7}));
  H5Fclose(h);
}

TEST(H5Series, CarryUntilRefusesRowsOfAnotherShape) {
  const ScratchDirectory scratch;
  const auto before = scratch / "shape_before.h5", after = scratch / "shape_after.h5";
  {
    H5Series out(before);
    auto& tick = out.series("g/tick", {}, true);
    auto& value = out.series("g/value", {3});
    out.start();
    tick.append(std::int64_t{1});
    value.append(std::vector<double>{1, 2, 3});
    out.flush();
  }
  H5Series out(after);
  out.series("g/tick", {}, true);
  out.series("g/value", {2});
  out.start();
  try {
    out.carry_until(before, 1);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("g/value"), std::string::npos) << e.what();
  }
}
