// mpsfem-fluid: runs an MPS scene from a case file, alone or coupled.
//   mpsfem-fluid --case FILE --output DIR [--endpoint E --heartbeat S --silence S]
//   mpsfem-fluid --case FILE --output DIR --resume   (fluid alone: go on from DIR's latest snapshot)
//   mpsfem-fluid wave-theory --case FILE | --period T --depth D [--height H --gravity G --ramp-periods N]
//                                                    (the wavemaker's theory as JSON, wave_theory_report.hpp)
// Writes the outputs of fluid_output.hpp. Alone it prints progress lines
// "@progress time=<s> end=<s> steps=<n>" to stdout, at most about two per second.
#include "coupled_fluid.hpp"
#include "fluid_output.hpp"
#include "restart.hpp"
#include "wave_theory_report.hpp"
#include "mpsfem/case_file.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string_view>

#include <malloc.h>
#include <sys/resource.h>

namespace fs = std::filesystem;
using namespace mpsfem::fluid;

namespace {

// The fluid alone, to [time] end, with the time step the scene asks for.
int run_alone(const fs::path& case_path, const fs::path& output, bool resume) {
  mpsfem::cases::CaseFile file = mpsfem::cases::CaseFile::load(case_path);
  const Scene scene = read_scene(file);
  std::optional<RestartPoint> restart = resume ? latest_restart_point(output) : std::nullopt;
  if (restart)
    std::fprintf(stderr, "mpsfem-fluid: resuming from %s (t = %.6g s, step %ld)\n", restart->file.string().c_str(),
                 restart->time, restart->step);
  else if (resume)
    std::fprintf(stderr, "mpsfem-fluid: no complete snapshot with the restart fields in %s/snapshots: starting from t = 0\n", output.string().c_str());
  Simulation sim = restart ? Simulation(scene.fluid, std::move(restart->particles), restart->time, restart->step)
                           : Simulation(scene.fluid, build_particles(scene));
  FluidOutput out(output, scene, case_path.string(), sim, FluidOutput::Writing::EachStep, restart ? restart->step : -1);

  auto last_progress = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  auto progress = [&](bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_progress < std::chrono::milliseconds(500)) return;
    last_progress = now;
    std::printf("@progress time=%.6g end=%.6g steps=%ld\n", sim.time(), scene.end_time, sim.steps());
    std::fflush(stdout);
  };
  progress(true);
  // The end counts as reached within a millionth of the step: rounding in the summed time must not leave a
  // sliver of a step (2e-12 s after 13,500 steps), whose rho/dt^2 and pair terms blow up.
  const TimeStepControl& control = scene.fluid.time;
  while (sim.time() < scene.end_time - 1e-6 * control.dt) {
    const double dt = std::min(sim.next_time_step(), scene.end_time - sim.time());
    // Adaptive: a step that breaks the Courant limit (a particle kicked hard within the step, where the step was
    // chosen from the speeds before it) is taken again from its start in halves, down to min_dt.
    const StepReport report = sim.advance(dt);
    if (report.pieces > 1)
      std::fprintf(stderr, "mpsfem-fluid: %s; took the step of %.4g s in %d pieces\n", report.retry_reason.c_str(), dt,
                   report.pieces);
    out.record(sim, report);
    progress(false);
  }
  out.finish(sim);
  progress(true);
  // The process's peak resident memory, for `./mpsfem bench waves` (issue 30 asks for at most 2 KB per particle).
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const double peak_bytes = 1024.0 * static_cast<double>(usage.ru_maxrss);
  std::fprintf(stderr, "mpsfem-fluid: peak memory %.1f MB, %.0f bytes per particle (%zu particles)\n", peak_bytes / 1e6,
               peak_bytes / static_cast<double>(std::max<std::size_t>(1, sim.particles().size())), sim.particles().size());
  return 0;
}

// The fluid as the coupled run's `fluid` participant: the coupler sets the time step, and a window's output is
// written once the window is accepted (it may be computed again first).
int run_coupled(const fs::path& case_path, const fs::path& output, const std::string& endpoint,
                const mpsfem::protocol::Liveness& liveness) {
  mpsfem::cases::CaseFile file = mpsfem::cases::CaseFile::load(case_path);
  const Scene scene = read_scene(file, false);
  CoupledFluid fluid(scene, case_path.string(), output);
  return mpsfem::protocol::serve(endpoint, "fluid", fluid, liveness);
}

// The theory of a case's wavemaker (its depth by the solver's own rule) or of the numbers given.
int wave_theory(int argc, char** argv) {
  CLI::App app{"the piston wavemaker's theory as JSON: of a case's [wavemaker], or of --period and --depth"};
  fs::path case_path;
  WavemakerSettings wave;
  double gravity = 9.81;
  auto* from_case = app.add_option("--case", case_path, "case file (TOML) with a [wavemaker]");
  auto* period = app.add_option("--period", wave.period, "T [s]")->excludes(from_case);
  auto* depth = app.add_option("--depth", wave.depth, "still-water depth d [m]")->excludes(from_case);
  app.add_option("--height", wave.height, "wave height H [m] (default 0: the dispersion relation only)")->excludes(from_case);
  app.add_option("--gravity", gravity, "|g| [m/s^2]")->excludes(from_case);
  app.add_option("--ramp-periods", wave.ramp_periods, "fade-in length in periods")->excludes(from_case);
  period->needs(depth);
  depth->needs(period);
  CLI11_PARSE(app, argc, argv);
  try {
    if (!case_path.empty()) {
      mpsfem::cases::CaseFile file = mpsfem::cases::CaseFile::load(case_path);
      const Scene scene = read_wavemaker_scene(file);
      wave = scene.fluid.wavemaker;
      gravity = scene.fluid.gravity.norm();
    } else if (period->count() == 0) {
      throw std::invalid_argument("give --case, or --period and --depth");
    }
    std::printf("%s\n", wave_theory_json(wave, gravity).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpsfem-fluid wave-theory: %s\n", e.what());
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Blocks of 4 MB and more (the neighbour list, the pressure matrix, hypre's levels) come from mmap and go back to
  // the system when freed. glibc's default raises that threshold to the size of each large block freed, up to
  // 32 MB, after which such blocks come from the threads' heaps, which are not given back: a fixed-step wave tank
  // at l0 = 0.01 m peaked at 396 MB instead of 196 MB (docs/notes/2026-12-25-neighbour-list-memory.md).
  mallopt(M_MMAP_THRESHOLD, 4 << 20);
  if (argc > 1 && std::string_view(argv[1]) == "wave-theory") return wave_theory(argc - 1, argv + 1);
  CLI::App app{"MPS fluid solver: a fluid-only scene (fluid-mps/CASE.md) to [time] end, or, with --endpoint, "
               "the fluid participant of a coupled run (protocol/SPEC.md)"};
  fs::path case_path, output;
  std::string endpoint;
  bool resume = false;
  mpsfem::protocol::Liveness liveness;
  app.add_option("--case", case_path, "case file (TOML)")->required();
  app.add_option("--output", output, "output directory (created)")->required();
  app.add_flag("--resume", resume,
               "fluid-only runs: go on from the latest complete snapshot in the output directory (a restart point)");
  app.add_option("--endpoint", endpoint, "the coupler's ZeroMQ endpoint: take part in a coupled run");
  app.add_option("--heartbeat", liveness.heartbeat_s, "seconds between heartbeats");
  app.add_option("--silence", liveness.silence_s, "seconds of coupler silence before giving up");
  app.add_option("--step-timeout", liveness.step_s, "unused by the fluid (the coupler enforces it)");
  CLI11_PARSE(app, argc, argv);
  try {
    return endpoint.empty() ? run_alone(case_path, output, resume) : run_coupled(case_path, output, endpoint, liveness);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "mpsfem-fluid: %s\n", e.what());
    return 1;
  }
}
