// mpsfem-structure: the beam FEM structure, coupled (--endpoint) or standalone.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "coupled_structure.hpp"
#include "mpsfem/protocol/message.hpp"
#include "recorded_loads.hpp"
#include "structure_output.hpp"

namespace {

using namespace mpsfem::structure;
namespace fs = std::filesystem;

std::int64_t ticks_of(double seconds) { return std::llround(seconds / mpsfem::protocol::kSecondsPerTick); }

double seconds_of(std::int64_t ticks) { return static_cast<double>(ticks) * mpsfem::protocol::kSecondsPerTick; }

// Standalone progress for the launcher: `@progress time=<s> end=<s> steps=<n>` on stdout,
// flushed, at most twice a second, and once more at the end.
class ProgressLine {
 public:
  explicit ProgressLine(double end_s) : end_s_(end_s), last_(Clock::now()) {}
  void step(std::int64_t tick, std::int64_t steps) {
    const Clock::time_point now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    print(tick, steps);
  }
  void done(std::int64_t tick, std::int64_t steps) { print(tick, steps); }

 private:
  using Clock = std::chrono::steady_clock;
  void print(std::int64_t tick, std::int64_t steps) const {
    std::fputs(fmt::format("@progress time={:.9g} end={:.9g} steps={}\n", seconds_of(tick), end_s_, steps).c_str(), stdout);
    std::fflush(stdout);
  }
  double end_s_;
  Clock::time_point last_;
};

// Without the fluid the added-mass compensation M_a a_n has no fluid inertia to cancel and grows (CASE.md);
// a replay that has the recorded expected velocities compensates as the coupled run did.
void warn_of_added_mass_without_fluid(const StructureCase& setup) {
  for (const BodySpec& body : setup.bodies)
    if (body.added_mass > 0.0)
      std::cerr << "mpsfem-structure: warning: " << body.name << ": added_mass = " << body.added_mass
                << " without the fluid (a standalone run, or a replay without recorded velocities): the compensation"
                   " M_a a_n grows; set it to 0 here\n";
}

// Standalone under the case's analytic load ([structure.load]; none: self weight only).
void run_analytic(const StructureCase& setup, const fs::path& output_file) {
  warn_of_added_mass_without_fluid(setup);
  StructureSolver solver(setup.bodies, setup.newmark, setup.newton, setup.gravity, setup.energy_growth_limit);
  const auto load_at = [&](double t) -> Eigen::VectorXd {
    return setup.load ? setup.load->at(solver.model(), t) : Eigen::VectorXd::Zero(solver.model().dof_count());
  };
  const std::int64_t dt = ticks_of(setup.time->dt), end = ticks_of(setup.time->end);
  const double dt_s = static_cast<double>(dt) * mpsfem::protocol::kSecondsPerTick;
  solver.start(dt_s, load_at(0.0));
  StructureOutput output(output_file, solver.model(), "standalone");
  output.record(0, solver, load_at(0.0), 0);
  ProgressLine progress(seconds_of(end));
  std::int64_t steps = 0, reached = 0;
  for (std::int64_t tick = dt; tick <= end; tick += dt) {
    const Eigen::VectorXd load = load_at(seconds_of(tick));
    const StepReport report = solver.advance(dt_s, load);
    output.record(tick, solver, load, report.iterations);
    reached = tick;
    progress.step(reached, ++steps);
  }
  progress.done(reached, steps);
}

// Standalone replay of a coupled run's recorded nodal loads, steps as recorded.
void run_recorded(const StructureCase& setup, const fs::path& loads_file, const fs::path& output_file) {
  StructureSolver solver(setup.bodies, setup.newmark, setup.newton, setup.gravity, setup.energy_growth_limit);
  const RecordedLoads loads = read_recorded_loads(loads_file, solver.model().node_count());
  if (loads.expected_velocities.empty()) warn_of_added_mass_without_fluid(setup);
  if (loads.ticks.empty()) throw std::runtime_error(loads_file.string() + ": no recorded steps");
  const Eigen::VectorXd no_load = Eigen::VectorXd::Zero(solver.model().dof_count());
  solver.start(static_cast<double>(loads.ticks.front()) * mpsfem::protocol::kSecondsPerTick, no_load);
  StructureOutput output(output_file, solver.model(), "replay");
  output.record(0, solver, no_load, 0);
  ProgressLine progress(seconds_of(loads.ticks.back()));
  std::int64_t previous = 0, steps = 0;
  for (std::size_t w = 0; w < loads.ticks.size(); ++w) {
    const Eigen::VectorXd* expected_velocity = loads.expected_velocities.empty() ? nullptr : &loads.expected_velocities[w];
    const StepReport report = solver.advance(seconds_of(loads.ticks[w] - previous), loads.forces[w], expected_velocity);
    output.record(loads.ticks[w], solver, loads.forces[w], report.iterations);
    previous = loads.ticks[w];
    progress.step(previous, ++steps);
  }
  progress.done(previous, steps);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mpsfem-structure: 2D beam FEM structure (Newmark, optional corotational large deflection)"};
  fs::path case_file, output_dir, loads_file;
  std::string endpoint;
  mpsfem::protocol::Liveness liveness;
  app.add_option("--case", case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  app.add_option("--output", output_dir, "output folder (gets structure.h5)")->required();
  app.add_option("--endpoint", endpoint, "coupler endpoint, e.g. tcp://127.0.0.1:5555 (coupled run)");
  app.add_option("--heartbeat", liveness.heartbeat_s, "heartbeat period [s]")->check(CLI::PositiveNumber);
  app.add_option("--silence", liveness.silence_s, "coupler silence that counts as lost [s]")->check(CLI::PositiveNumber);
  app.add_option("--step-timeout", liveness.step_s, "longest allowed step [s]")->check(CLI::PositiveNumber);
  app.add_option("--loads", loads_file, "replay recorded nodal loads (coupler HDF5) instead of [structure.load]")
      ->check(CLI::ExistingFile)
      ->excludes("--endpoint");
  CLI11_PARSE(app, argc, argv);

  try {
    const bool standalone = endpoint.empty();
    auto file = mpsfem::cases::CaseFile::load(case_file);
    const StructureCase setup = read_structure_case(file, standalone && loads_file.empty());
    fs::create_directories(output_dir);
    const fs::path output_file = output_dir / "structure.h5";
    if (!standalone) {
      CoupledStructure coupled(setup, output_file);
      return mpsfem::protocol::serve(endpoint, "structure", coupled, liveness);
    }
    if (loads_file.empty())
      run_analytic(setup, output_file);
    else
      run_recorded(setup, loads_file, output_file);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mpsfem-structure: " << e.what() << "\n";
    return 1;
  }
}
