// CoupledStructure driven call by call as serve() drives it (protocol/SPEC.md, "Repeated
// windows"), with constructed messages and no sockets: structure.h5 holds the initial
// state and the accepted iteration of every window, never a rejected one, and a repeated
// window computes what a run without the rejected iterations computes.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "beam_fixtures.hpp"
#include "coupled_structure.hpp"
#include "mpsfem/io/h5_series.hpp"
#include "mpsfem/scratch_directory.hpp"

namespace mpsfem::structure {
namespace {

namespace fs = std::filesystem;
using protocol::FloatArray;
using protocol::Map;
using protocol::Message;

constexpr double kDt = 5e-3;
constexpr std::int64_t kDtTicks = 5'000'000;
constexpr int kElements = 4;
constexpr int kNodes = kElements + 1;

StructureCase cantilever_case() {
  StructureCase setup;
  setup.bodies = {testing::strip(kElements, Support::Clamped, Support::Free)};
  setup.bodies[0].damping = {0.5, 1e-4};
  setup.gravity = {0.0, -9.81};
  return setup;
}

// The nodal load of one iteration: a vertical force at the free tip.
FloatArray tip_force(double force) {
  FloatArray load = FloatArray::zeros({kNodes, 3});
  load.at(kNodes - 1, 1) = force;
  return load;
}

Message advance(std::int64_t window, std::int64_t iter, double force) {
  return {protocol::Type::Advance, 0, "coupler", {.window = window, .substep = 0, .iter = iter, .tick = window * kDtTicks},
          Map{{"force", tip_force(force)}}};
}

// The calls serve() makes: for a new window accept the last one and remember the start;
// for each further iteration return to the start; then the ADVANCE.
class Driver {
 public:
  // start_ticks > 0: a resumed run (CONFIG's start_ticks), going on from `file`'s row there.
  explicit Driver(const fs::path& file, std::int64_t start_ticks = 0, StructureCase setup = cantilever_case())
      : structure_(setup, file) {
    structure_.hello();
    Map config{{"dt", kDt}};
    if (start_ticks > 0) config.emplace("start_ticks", start_ticks);
    structure_.configure({protocol::Type::Config, 0, "coupler", {}, config});
  }

  // One window with one tip force per iteration; returns the last (accepted) RESULT displacement.
  std::vector<double> window(std::int64_t window, const std::vector<double>& iterations) {
    if (window > 1) structure_.accept_window();
    structure_.begin_window();
    Map result;
    for (std::size_t iter = 0; iter < iterations.size(); ++iter) {
      if (iter > 0) structure_.repeat_window();
      result = structure_.advance(advance(window, static_cast<std::int64_t>(iter), iterations[iter]));
    }
    return result.at("displacement").as<FloatArray>().values;
  }

  // BYE: the last window is accepted, the file closed.
  void bye() {
    structure_.accept_window();
    structure_.finish();
  }

  CoupledStructure& structure() { return structure_; }

 private:
  CoupledStructure structure_;
};

std::vector<double> read_ticks(const fs::path& file) { return io::read_dataset(file, "structure/tick").values; }

// Row `row` of a [rows, m, 3] nodal series.
std::vector<double> nodal_row(const fs::path& file, const std::string& path, std::size_t row) {
  return io::read_dataset(file, path).rows().at(row);
}

double tick(std::int64_t window) { return static_cast<double>(window * kDtTicks); }

TEST(StructureParticipant, OutputHoldsOnlyTheAcceptedIterations) {
  const ScratchDirectory scratch;
  const fs::path file = scratch / "accepted.h5";
  std::vector<double> accepted;
  {
    Driver driver(file);
    driver.window(1, {-1e3, -3e3, -2e3});
    accepted = driver.window(2, {4e3, 1e3});
    driver.bye();
  }
  EXPECT_EQ(read_ticks(file), (std::vector<double>{0.0, tick(1), tick(2)}));
  EXPECT_EQ(nodal_row(file, "structure/load", 1), tip_force(-2e3).values);
  EXPECT_EQ(nodal_row(file, "structure/load", 2), tip_force(1e3).values);
  EXPECT_EQ(nodal_row(file, "structure/displacement", 2), accepted);
}

TEST(StructureParticipant, RepeatedWindowsComputeWhatARunWithoutTheRejectedIterationsComputes) {
  const ScratchDirectory scratch;
  std::vector<double> repeated, direct;
  {
    Driver driver(scratch / "repeated.h5");
    driver.window(1, {-1e3, -3e3, -2e3});
    repeated = driver.window(2, {4e3, 1e3});
  }
  {
    Driver driver(scratch / "direct.h5");
    driver.window(1, {-2e3});
    direct = driver.window(2, {1e3});
  }
  EXPECT_EQ(repeated, direct);
}

// Without BYE (a killed run) the window under way is never written: the output ends at the
// last accepted window. With iter always 0 (the staggered scheme) this is the only change:
// each row is written when the next window begins.
TEST(StructureParticipant, OutputEndsAtTheLastAcceptedWindow) {
  const ScratchDirectory scratch;
  const fs::path file = scratch / "killed.h5";
  {
    Driver driver(file);
    driver.window(1, {-1e3});
    driver.window(2, {-2e3, -1e3});
  }
  EXPECT_EQ(read_ticks(file), (std::vector<double>{0.0, tick(1)}));
}

TEST(StructureParticipant, TheSameTickAgainWithoutARepeatIsRejected) {
  const ScratchDirectory scratch;
  Driver driver(scratch / "again.h5");
  driver.window(1, {-1e3});
  EXPECT_THROW(driver.structure().advance(advance(1, 1, -1e3)), protocol::ProtocolError);
}

// A run resumed at window 4 from its own structure.h5 (every row is a restart point) writes what the run
// that never stopped writes, bit for bit: states, loads and the energy account, an added mass's too.
void expect_resumed_run_to_match(const StructureCase& setup) {
  const auto loads = [](std::int64_t w) { return std::vector<double>{-1e3 * double(w), -0.9e3 * double(w)}; };
  const ScratchDirectory scratch;
  const fs::path whole = scratch / "whole.h5", resumed = scratch / "resumed.h5";
  {
    Driver driver(whole, 0, setup);
    for (std::int64_t w = 1; w <= 8; ++w) driver.window(w, loads(w));
    driver.bye();
  }
  {
    Driver driver(resumed, 0, setup);
    for (std::int64_t w = 1; w <= 6; ++w) driver.window(w, loads(w));
    driver.bye();  // stopped after window 6; the restart point is window 4
  }
  {
    Driver driver(resumed, 4 * kDtTicks, setup);
    for (std::int64_t w = 5; w <= 8; ++w) driver.window(w, loads(w));
    driver.bye();
  }
  for (const char* path : {"structure/tick", "structure/displacement", "structure/velocity", "structure/acceleration",
                           "structure/load", "structure/energy/external", "structure/energy/damping",
                           "structure/energy/stabilisation", "structure/energy/stabilisation_force",
                           "structure/energy/balance_error"}) {
    const io::Dataset from_resumed = io::read_dataset(resumed, path);
    EXPECT_EQ(from_resumed.values, io::read_dataset(whole, path).values) << path;
    EXPECT_EQ(from_resumed.shape.at(0), 9u) << path;
  }
  EXPECT_FALSE(fs::exists(resumed.string() + ".before-resume"));
}

TEST(StructureParticipant, AResumedRunWritesWhatTheWholeRunWrites) { expect_resumed_run_to_match(cantilever_case()); }

TEST(StructureParticipant, AResumedRunWithAnAddedMassWritesWhatTheWholeRunWrites) {
  StructureCase setup = cantilever_case();
  setup.bodies[0].added_mass = 50.0;
  expect_resumed_run_to_match(setup);
}

TEST(StructureParticipant, ResumingWhereNoRowWasSavedIsRefused) {
  const ScratchDirectory scratch;
  const fs::path file = scratch / "no_row.h5";
  {
    Driver driver(file);
    driver.window(1, {-1e3});
    driver.bye();
  }
  try {
    Driver driver(file, 3 * kDtTicks);
    FAIL() << "resumed";
  } catch (const protocol::ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("no row at tick"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mpsfem::structure
