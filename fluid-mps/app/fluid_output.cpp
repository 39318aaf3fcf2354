#include "fluid_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <limits>

#include "restart.hpp"

namespace fs = std::filesystem;

namespace mpsfem::fluid {

namespace {

ParticleSnapshot copy_for_snapshot(const Simulation& sim) {
  const Particles& p = sim.particles();
  const std::size_t n = p.size();
  ParticleSnapshot s;
  s.time = sim.time();
  s.step = sim.steps();
  s.pressure = p.pressure;
  s.position.resize(2 * n);
  s.velocity.resize(2 * n);
  for (std::vector<std::int64_t>* column : {&s.kind, &s.free_surface, &s.id, &s.body}) column->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.position[2 * i] = p.position[i].x();
    s.position[2 * i + 1] = p.position[i].y();
    s.velocity[2 * i] = p.velocity[i].x();
    s.velocity[2 * i + 1] = p.velocity[i].y();
    s.kind[i] = static_cast<std::int64_t>(p.kind[i]);
    s.free_surface[i] = p.free_surface[i];
    s.id[i] = p.id[i];
    s.body[i] = p.body[i];
  }
  return s;
}

void write_snapshot(const fs::path& path, const ParticleSnapshot& s) {
  io::H5Series out(path);
  const std::size_t n = s.size();
  out.attribute("time", s.time);
  out.attribute("step", static_cast<std::int64_t>(s.step));
  out.attribute("kind_codes", "0 fluid, 1 wall, 2 dummy");
  out.attribute("free_surface_codes", "0 unknown, 1 on the free surface, 2 dry wall");
  out.fixed("position", s.position, {n, 2});
  out.fixed("velocity", s.velocity, {n, 2});
  out.fixed("pressure", s.pressure, {n});
  out.fixed("kind", s.kind, {n});
  out.fixed("free_surface", s.free_surface, {n});
  out.fixed("id", s.id, {n});
  out.fixed("body", s.body, {n});  // with the rest, a restart point (app/restart.hpp)
}

// XDMF 3 temporal collection of Polyvertex grids, rewritten after every snapshot.
template <class Entry>
void write_xdmf(const fs::path& path, const std::vector<Entry>& entries) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream x(temporary);
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
         "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const Entry& e : entries) {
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

}  // namespace

namespace {

// Rows of "steps": the step's outcome, then wall-clock milliseconds per phase (the solve without its set-up).
constexpr std::size_t kStepColumns = 12;

// Moves an earlier fluid.h5 aside before the new one truncates it; its rows are copied back.
fs::path set_aside(const fs::path& output, long resumed_at_step) {
  const fs::path old = output / "fluid.h5", aside = output / "fluid.h5.before-resume";
  if (resumed_at_step >= 0 && fs::exists(old)) fs::rename(old, aside);
  return aside;
}

}  // namespace

FluidOutput::FluidOutput(const fs::path& output, const Scene& scene, const std::string& case_path,
                         const Simulation& simulation, Writing writing, long resumed_at_step)
    : output_(output),
      aside_(set_aside(output, resumed_at_step)),
      scene_(scene),
      writing_(writing),
      h5_(output / "fluid.h5") {
  fs::create_directories(output / "snapshots");
  h5_.attribute("case", case_path);
  h5_.attribute("spacing", scene.fluid.spacing);
  h5_.attribute("end_time", scene.end_time);
  for (const Probe& probe : scene.probes) probes_.push_back(&h5_.series("probes/" + probe.name, {2}));  // rows: time, value
  steps_ = &h5_.series("steps", {kStepColumns});
  h5_.attribute("steps_columns",
                "time dt ppe_iterations ppe_residual max_speed fluid_particles ppe_unknowns "
                "ms_neighbours ms_assembly ms_ppe_setup ms_ppe_solve ms_rest");
  h5_.attribute("probe_columns", "time value (pressure [Pa] or level [m])");
  h5_.start();
  if (resumed_at_step < 0) {
    snapshot_now(simulation);
    return;
  }
  // Rows up to the restart time come back from the file set aside, then it goes.
  auto carry = [&](const std::string& name, io::H5Series::Series& series, std::size_t columns) {
    for (auto row : read_rows(aside_, name))
      if (row.front() <= simulation.time() + 1e-12) {
        row.resize(columns, std::numeric_limits<double>::quiet_NaN());  // a file of a build with fewer columns
        series.append(row);
      }
  };
  for (std::size_t k = 0; k < scene.probes.size(); ++k) carry("probes/" + scene.probes[k].name, *probes_[k], 2);
  carry("steps", *steps_, kStepColumns);
  h5_.flush();
  fs::remove(aside_);
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(output / "snapshots")) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    const long step = std::stol(file.stem().string().substr(5));  // step_NNNNNN
    if (step > resumed_at_step) {
      fs::remove(file);
      continue;
    }
    const auto time_and_count = snapshot_time_and_count(file);
    snapshots_.push_back({time_and_count.first, file.filename().string(), time_and_count.second});
  }
  write_xdmf(output / "snapshots.xdmf", snapshots_);
}

void FluidOutput::record(const Simulation& sim, const StepReport& report) {
  const Particles& p = sim.particles();
  for (std::size_t k = 0; k < scene_.probes.size(); ++k)
    pending_rows_.push_back(
        {probes_[k], {sim.time(), measure(scene_.probes[k], p, scene_.fluid.spacing, sim.radii().number_density)}});
  pending_rows_.push_back({steps_,
                           {sim.time(), report.dt, static_cast<double>(report.ppe.iterations), report.ppe.residual,
                            fastest_fluid_particle(p).speed, static_cast<double>(p.count(Kind::Fluid)),
                            static_cast<double>(report.unknowns), report.ms_neighbours, report.ms_assembly,
                            report.ppe.ms_setup, report.ms_solve - report.ppe.ms_setup, report.ms_rest}});
  if (sim.steps() % scene_.fluid.output_every == 0) pending_snapshots_.push_back(copy_for_snapshot(sim));
  if (writing_ == Writing::EachStep) commit();
}

void FluidOutput::commit() {
  for (const PendingRow& row : pending_rows_) row.series->append(row.values);
  h5_.flush();
  for (const ParticleSnapshot& s : pending_snapshots_) {
    const std::string name = fmt::format("step_{:06d}.h5", s.step);
    write_snapshot(output_ / "snapshots" / name, s);
    snapshots_.push_back({s.time, name, s.size()});
  }
  if (!pending_snapshots_.empty()) write_xdmf(output_ / "snapshots.xdmf", snapshots_);
  discard();
}

void FluidOutput::discard() {
  pending_rows_.clear();
  pending_snapshots_.clear();
}

void FluidOutput::snapshot_now(const Simulation& sim) {
  pending_snapshots_.push_back(copy_for_snapshot(sim));
  commit();
}

void FluidOutput::finish(const Simulation& sim) {
  if (sim.steps() % scene_.fluid.output_every != 0) snapshot_now(sim);
}

}  // namespace mpsfem::fluid
