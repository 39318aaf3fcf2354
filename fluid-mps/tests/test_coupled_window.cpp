// The coupled fluid's window hooks (protocol/SPEC.md, "Repeated windows"), called in the order serve() calls them:
// a repeated window starts again from the window's start (the same commanded motion gives the same RESULT, bit
// for bit with cg-jacobi), and only the accepted iteration of a window reaches fluid.h5 and the snapshots.
#include "coupled_fluid.hpp"
#include "mpsfem/scratch_directory.hpp"
#include "restart.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace mpsfem::fluid {
namespace {

using protocol::FloatArray;
using protocol::Map;

// A water column with a submerged flexible plate (the interface); snapshots every 5 steps.
const char* kCase = R"(
[fluid]
solver = "mps"
spacing = 0.01
output_every = 5
[fluid.ppe]
solver = "cg-jacobi"
[tank]
width = 0.3
height = 0.3
[[water.blocks]]
x = [0.0, 0.15]
y = [0.0, 0.2]
[[bodies]]
name = "plate"
flexible = true
start = [0.05, 0.1]
end = [0.1, 0.1]
thickness = 0.02
[[probes]]
name = "bottom"
type = "pressure"
at = [0.05, 0.01]
)";

constexpr double kDt = 5e-4;
constexpr int kSubsteps = 3;  // fluid steps per window

Scene read_case() {
  auto file = cases::CaseFile::parse(kCase, "coupled_window.toml");
  return read_scene(file, false);
}

// The coupler's message as CoupledFluid reads it (its time is serve()'s business).
protocol::Message message(protocol::Type type, Map data) {
  protocol::Message m;
  m.type = type;
  m.data = std::move(data);
  return m;
}

std::string snapshot_name(long step) { return fmt::format("step_{:06d}.h5", step); }

// A coupled fluid as run_coupled() builds it, configured; the coupler's part is the test's.
class CoupledWindow : public testing::Test {
 protected:
  CoupledWindow() {
    rest_ = fluid_->hello().at("points").as<Map>().at("position").as<FloatArray>();
    fluid_->configure(message(protocol::Type::Config, {{"dt", kDt}}));
  }

  // The window's ADVANCEs with the plate held at its rest position under a commanded vertical velocity (the
  // pressures depend on it); the RESULT pressures of the last one.
  std::vector<double> run_window(double plate_velocity) {
    FloatArray velocity = FloatArray::zeros(rest_.shape);
    for (std::size_t k = 0; k < rest_.rows(); ++k) velocity.at(k, 1) = plate_velocity;
    const protocol::Message advance = message(protocol::Type::Advance, {{"position", rest_}, {"velocity", velocity}});
    std::vector<double> pressure;
    for (int s = 0; s < kSubsteps; ++s) pressure = fluid_->advance(advance).at("pressure").as<FloatArray>().values;
    return pressure;
  }

  bool has_snapshot(long step) const { return fs::exists(dir_ / "snapshots" / snapshot_name(step)); }

  // The same run in another folder, stopped after window 2 (its last snapshot: step 6, the end of window 2).
  fs::path stopped_after_two_windows() const {
    const fs::path stopped = scratch_ / "stopped";
    CoupledFluid first(scene_, "coupled_window.toml", stopped);
    first.hello();
    first.configure(message(protocol::Type::Config, {{"dt", kDt}}));
    for (int window = 0; window < 2; ++window) {
      if (window > 0) first.accept_window();
      first.begin_window();
      FloatArray velocity = FloatArray::zeros(rest_.shape);
      for (std::size_t k = 0; k < rest_.rows(); ++k) velocity.at(k, 1) = 0.02 * window;
      const protocol::Message advance = message(protocol::Type::Advance, {{"position", rest_}, {"velocity", velocity}});
      for (int s = 0; s < kSubsteps; ++s) first.advance(advance);
    }
    first.accept_window();
    first.finish();
    return stopped;
  }

  // One per test (ctest runs the tests of this file side by side, and HDF5 locks its files), removed after the
  // members below it: the coupled fluid closes its files first.
  const ScratchDirectory scratch_;
  const fs::path dir_ = scratch_ / "run";
  const Scene scene_ = read_case();
  std::optional<CoupledFluid> fluid_{std::in_place, scene_, "coupled_window.toml", dir_};  // reset(): fluid.h5 closed
  FloatArray rest_;  // the interface points' positions at the start
};

TEST_F(CoupledWindow, RepeatStartsFromTheWindowStart) {
  fluid_->begin_window();
  const std::vector<double> first = run_window(0.01);
  fluid_->repeat_window();
  EXPECT_NE(run_window(0.05), first);  // the pressures follow the plate's velocity
  fluid_->repeat_window();
  EXPECT_EQ(run_window(0.01), first);
  EXPECT_EQ(fluid_->simulation().steps(), kSubsteps);
}

TEST_F(CoupledWindow, OnlyAcceptedIterationsAreWritten) {
  for (int window = 0; window < 2; ++window) {
    if (window > 0) fluid_->accept_window();
    fluid_->begin_window();
    run_window(0.05);
    fluid_->repeat_window();
    run_window(0.01);
  }
  EXPECT_FALSE(has_snapshot(5)) << "written before its window was accepted";
  fluid_->accept_window();  // BYE: the last window is accepted, then finish()
  EXPECT_TRUE(has_snapshot(5));
  fluid_->finish();
  EXPECT_TRUE(has_snapshot(6)) << "the last step's snapshot";
  fluid_.reset();  // closes fluid.h5

  // One row per accepted step, in order: the rejected iterations left none.
  const auto steps = read_rows(dir_ / "fluid.h5", "steps");
  ASSERT_EQ(steps.size(), 2u * kSubsteps);
  for (std::size_t k = 0; k < steps.size(); ++k) EXPECT_NEAR(steps[k][0], (k + 1) * kDt, 1e-12);
  EXPECT_EQ(read_rows(dir_ / "fluid.h5", "probes/bottom").size(), 2u * kSubsteps);
  std::ifstream xdmf(dir_ / "snapshots.xdmf");
  const std::string listed((std::istreambuf_iterator<char>(xdmf)), std::istreambuf_iterator<char>());
  for (long step : {0, 5, 6}) EXPECT_NE(listed.find(snapshot_name(step)), std::string::npos) << step;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "snapshots"), fs::directory_iterator{}), 3);
}

// A run resumed at a window end (CONFIG start_ticks) from that step's snapshot goes on as the run that never
// stopped: the same pressures in the next window, and fluid.h5 keeps the rows up to the restart point.
TEST_F(CoupledWindow, AResumedRunGoesOnFromTheSnapshotAtItsStart) {
  constexpr std::int64_t kDtTicks = 500'000;
  std::vector<double> continued;
  for (int window = 0; window < 3; ++window) {
    if (window > 0) fluid_->accept_window();
    fluid_->begin_window();
    continued = run_window(0.02 * window);
  }
  fluid_->accept_window();
  fluid_->finish();
  fluid_.reset();
  const fs::path stopped = stopped_after_two_windows();
  fluid_.emplace(scene_, "coupled_window.toml", stopped);
  fluid_->hello();
  fluid_->configure(message(protocol::Type::Config, {{"dt", kDt}, {"dt_ticks", kDtTicks}, {"start_ticks", 2 * kSubsteps * kDtTicks}}));
  EXPECT_EQ(fluid_->simulation().steps(), 2 * kSubsteps);
  fluid_->begin_window();
  const std::vector<double> resumed = run_window(0.04);
  ASSERT_EQ(resumed.size(), continued.size());
  for (std::size_t k = 0; k < resumed.size(); ++k) EXPECT_NEAR(resumed[k], continued[k], 1e-9 * (1.0 + std::abs(continued[k]))) << k;
  fluid_->accept_window();
  fluid_->finish();
  fluid_.reset();
  const auto steps = read_rows(stopped / "fluid.h5", "steps");
  ASSERT_EQ(steps.size(), 3u * kSubsteps);
  for (std::size_t k = 0; k < steps.size(); ++k) EXPECT_NEAR(steps[k][0], (k + 1) * kDt, 1e-12);
}

// A fluid that breaks down in a repeated pass says which pass (the coupler's trial motion, or the converged one),
// and can still take the window again from its start: the coupler's retry with a gentler motion.
TEST_F(CoupledWindow, AFailedPassNamesItselfAndTheWindowCanBeRepeated) {
  fluid_->begin_window();
  const std::vector<double> first = run_window(0.01);
  fluid_->repeat_window();
  // A trial that throws the plate up through the water at 200 m/s.
  FloatArray velocity = FloatArray::zeros(rest_.shape), position = rest_;
  for (std::size_t k = 0; k < rest_.rows(); ++k) velocity.at(k, 1) = -200.0;
  try {
    for (int s = 1; s <= kSubsteps; ++s) {
      for (std::size_t k = 0; k < rest_.rows(); ++k) position.at(k, 1) = rest_.at(k, 1) - 200.0 * kDt * s;
      fluid_->advance(message(protocol::Type::Advance, {{"position", position}, {"velocity", velocity}}));
    }
    FAIL() << "the fluid went on";
  } catch (const protocol::StepFailed& e) {
    EXPECT_NE(std::string(e.what()).find("(coupling pass 2 of the window from t = 0 s)"), std::string::npos) << e.what();
  }
  fluid_->repeat_window();
  const std::vector<double> again = run_window(0.01);
  ASSERT_EQ(again.size(), first.size());
  for (std::size_t k = 0; k < again.size(); ++k) EXPECT_NEAR(again[k], first[k], 1e-9 * (1.0 + std::abs(first[k]))) << k;
}

// A user may go on with a finer step through an impact: the restart snapshot is found by its time, and the
// steps after it are taken with CONFIG's dt.
TEST_F(CoupledWindow, AResumedRunMayGoOnWithAnotherTimeStep) {
  const fs::path stopped = stopped_after_two_windows();
  constexpr std::int64_t kHalfStepTicks = 250'000;
  fluid_.emplace(scene_, "coupled_window.toml", stopped);
  fluid_->hello();
  fluid_->configure(message(protocol::Type::Config,
                            {{"dt", kDt / 2}, {"dt_ticks", kHalfStepTicks}, {"start_ticks", 2 * kSubsteps * 2 * kHalfStepTicks}}));
  fluid_->begin_window();
  run_window(0.04);
  fluid_->accept_window();
  fluid_->finish();
  fluid_.reset();
  const auto steps = read_rows(stopped / "fluid.h5", "steps");
  ASSERT_EQ(steps.size(), 3u * kSubsteps);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const double expected = k < 2 * kSubsteps ? (k + 1) * kDt : 2 * kSubsteps * kDt + (k + 1 - 2 * kSubsteps) * kDt / 2;
    EXPECT_NEAR(steps[k][0], expected, 1e-12) << k;
    EXPECT_NEAR(steps[k][1], k < 2 * kSubsteps ? kDt : kDt / 2, 1e-15) << k;
  }
}

TEST_F(CoupledWindow, ResumingWithoutASnapshotThereIsRefused) {
  try {
    CoupledFluid other(scene_, "coupled_window.toml", scratch_ / "none");
    other.configure(message(protocol::Type::Config, {{"dt", kDt}, {"dt_ticks", 500'000}, {"start_ticks", 1'500'000}}));
    FAIL() << "resumed";
  } catch (const protocol::ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("no snapshot at t = 0.0015 s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mpsfem::fluid
