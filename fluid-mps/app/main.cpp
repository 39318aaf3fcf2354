// mpsfem-fluid: runs a fluid-only MPS scene from a case file to [time] end.
//   mpsfem-fluid --case FILE --output DIR
// Writes DIR/fluid.h5 (probe and step series, flushed every step), DIR/snapshots/step_NNNNNN.h5
// every [fluid] output_every steps and DIR/snapshots.xdmf listing them. Progress lines
// "@progress time=<s> end=<s> steps=<n>" go to stdout, at most about two per second.
#include "mpsfem/case_file.hpp"
#include "mpsfem/fluid/scene.hpp"
#include "mpsfem/io/h5_series.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

namespace fs = std::filesystem;
using namespace mpsfem::fluid;

namespace {

struct SnapshotEntry {
  double time;
  std::string file;
  std::size_t count;
};

void write_snapshot(const fs::path& path, const Particles& p, double time, long step) {
  mpsfem::io::H5Series out(path);
  const std::size_t n = p.size();
  std::vector<double> position(2 * n), velocity(2 * n);
  std::vector<std::int64_t> kind(n), surface(n), id(n);
  for (std::size_t i = 0; i < n; ++i) {
    position[2 * i] = p.position[i].x();
    position[2 * i + 1] = p.position[i].y();
    velocity[2 * i] = p.velocity[i].x();
    velocity[2 * i + 1] = p.velocity[i].y();
    kind[i] = static_cast<std::int64_t>(p.kind[i]);
    surface[i] = p.free_surface[i];
    id[i] = p.id[i];
  }
  out.attribute("time", time);
  out.attribute("step", static_cast<std::int64_t>(step));
  out.attribute("kind_codes", "0 fluid, 1 wall, 2 dummy");
  out.fixed("position", position, {n, 2});
  out.fixed("velocity", velocity, {n, 2});
  out.fixed("pressure", p.pressure, {n});
  out.fixed("kind", kind, {n});
  out.fixed("free_surface", surface, {n});
  out.fixed("id", id, {n});
}

// XDMF 3 temporal collection of Polyvertex grids, rewritten after every snapshot.
void write_xdmf(const fs::path& path, const std::vector<SnapshotEntry>& entries) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream x(temporary);
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
         "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const SnapshotEntry& e : entries) {
      const std::string h5 = "snapshots/" + e.file;
      x << fmt::format("<Grid Name=\"t{:.6f}\" GridType=\"Uniform\">\n<Time Value=\"{:.9g}\"/>\n", e.time, e.time);
      x << fmt::format("<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", e.count);
      x << fmt::format("<Geometry GeometryType=\"XY\"><DataItem Dimensions=\"{} 2\" NumberType=\"Float\" Precision=\"8\" "
                       "Format=\"HDF\">{}:/position</DataItem></Geometry>\n",
                       e.count, h5);
      auto attribute = [&](const char* name, const char* type, const char* number, int precision, int width) {
        x << fmt::format("<Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\"><DataItem Dimensions=\"{}{}\" "
                         "NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:/{}</DataItem></Attribute>\n",
                         name, type, e.count, width == 2 ? " 2" : "", number, precision, h5, name);
      };
      attribute("velocity", "Vector", "Float", 8, 2);
      attribute("pressure", "Scalar", "Float", 8, 1);
      attribute("kind", "Scalar", "Int", 8, 1);
      attribute("free_surface", "Scalar", "Int", 8, 1);
      x << "</Grid>\n";
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
  }
  fs::rename(temporary, path);
}

int run(const fs::path& case_path, const fs::path& output) {
  mpsfem::cases::CaseFile file = mpsfem::cases::CaseFile::load(case_path);
  const Scene scene = read_scene(file);
  Simulation sim(scene.fluid, build_particles(scene));

  fs::create_directories(output / "snapshots");
  mpsfem::io::H5Series h5(output / "fluid.h5");
  h5.attribute("case", case_path.string());
  h5.attribute("spacing", scene.fluid.spacing);
  h5.attribute("end_time", scene.end_time);
  std::vector<mpsfem::io::H5Series::Series*> probes;
  for (const Probe& probe : scene.probes) {
    probes.push_back(&h5.series("probes/" + probe.name, {2}));  // rows: time, value
  }
  auto& step_series = h5.series("steps", {7});  // time, dt, ppe iterations, ppe residual, max speed, fluid count, unknowns
  h5.attribute("steps_columns", "time dt ppe_iterations ppe_residual max_speed fluid_particles ppe_unknowns");
  h5.attribute("probe_columns", "time value (pressure [Pa] or level [m])");
  h5.start();

  std::vector<SnapshotEntry> snapshots;
  auto snapshot = [&] {
    const std::string name = fmt::format("step_{:06d}.h5", sim.steps());
    write_snapshot(output / "snapshots" / name, sim.particles(), sim.time(), sim.steps());
    snapshots.push_back({sim.time(), name, sim.particles().size()});
    write_xdmf(output / "snapshots.xdmf", snapshots);
  };
  snapshot();

  const auto started = std::chrono::steady_clock::now();
  auto last_progress = started - std::chrono::seconds(1);
  auto progress = [&](bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_progress < std::chrono::milliseconds(500)) return;
    last_progress = now;
    std::printf("@progress time=%.6g end=%.6g steps=%ld\n", sim.time(), scene.end_time, sim.steps());
    std::fflush(stdout);
  };
  progress(true);
  while (sim.time() < scene.end_time - 1e-12) {
    const double dt = std::min(sim.next_time_step(), scene.end_time - sim.time());
    const StepReport report = sim.step(dt);
    const Particles& p = sim.particles();
    for (std::size_t k = 0; k < scene.probes.size(); ++k)
      probes[k]->append({sim.time(), measure(scene.probes[k], p, scene.fluid.spacing, sim.radii().number_density)});
    step_series.append({sim.time(), dt, static_cast<double>(report.ppe.iterations), report.ppe.residual,
                        fastest_fluid_particle(p).speed, static_cast<double>(p.count(Kind::Fluid)),
                        static_cast<double>(report.unknowns)});
    h5.flush();
    if (sim.steps() % scene.output_every == 0) snapshot();
    progress(false);
  }
  if (sim.steps() % scene.output_every != 0) snapshot();
  progress(true);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"MPS fluid solver: runs a fluid-only scene (fluid-mps/CASE.md) to [time] end"};
  fs::path case_path, output;
  app.add_option("--case", case_path, "case file (TOML)")->required();
  app.add_option("--output", output, "output directory (created)")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    return run(case_path, output);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "mpsfem-fluid: %s\n", e.what());
    return 1;
  }
}
