#include "coupled_fluid.hpp"

#include "restart.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace mpsfem::fluid {

using protocol::FloatArray;
using protocol::List;
using protocol::Map;

CoupledFluid::CoupledFluid(const Scene& scene, std::string case_path, std::filesystem::path output)
    : scene_(scene),
      case_path_(std::move(case_path)),
      output_dir_(std::move(output)),
      simulation_(std::in_place, scene.fluid, build_particles(scene)),
      flexible_index_(scene.bodies.size(), -1) {
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    if (!scene.bodies[b].flexible) continue;
    flexible_index_[b] = static_cast<int>(flexible_names_.size());
    flexible_names_.push_back(scene.bodies[b].name);
  }
  const Particles& p = simulation_->particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.body[i] >= 0 && flexible_index_[static_cast<std::size_t>(p.body[i])] >= 0) interface_ids_.push_back(p.id[i]);
  std::sort(interface_ids_.begin(), interface_ids_.end());
}

std::vector<std::size_t> CoupledFluid::slots() const {
  const Particles& p = simulation_->particles();
  const std::int64_t largest = p.size() ? *std::max_element(p.id.begin(), p.id.end()) : 0;
  std::vector<std::size_t> slot_of_id(static_cast<std::size_t>(largest) + 1, p.size());
  for (std::size_t i = 0; i < p.size(); ++i) slot_of_id[static_cast<std::size_t>(p.id[i])] = i;
  std::vector<std::size_t> out(interface_ids_.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto id = static_cast<std::size_t>(interface_ids_[k]);
    if (id >= slot_of_id.size() || slot_of_id[id] == p.size())
      throw std::runtime_error("structure particle " + std::to_string(id) + " left the fluid domain");
    out[k] = slot_of_id[id];
  }
  return out;
}

Map CoupledFluid::hello() {
  const Particles& p = simulation_->particles();
  const std::vector<std::size_t> at = slots();
  const std::uint64_t n = at.size();
  FloatArray position = FloatArray::zeros({n, 2}), normal = position, area = FloatArray::zeros({n});
  List body;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = at[k];
    const Body& b = scene_.bodies[static_cast<std::size_t>(p.body[i])];
    position.at(k, 0) = p.position[i].x(), position.at(k, 1) = p.position[i].y();
    if (p.kind[i] == Kind::Wall) {  // the wall layer carries the load; dummies only move
      const Vec2 outward = plate_surface_normal(b.plate, p.position[i]);
      normal.at(k, 0) = outward.x(), normal.at(k, 1) = outward.y();
      area.values[k] = scene_.fluid.spacing;
    }
    body.emplace_back(flexible_index_[static_cast<std::size_t>(p.body[i])]);
  }
  List names(flexible_names_.begin(), flexible_names_.end());
  return {{"role", "fluid"}, {"solver", "mps"}, {"bodies", names},
          {"points", Map{{"position", position}, {"normal", normal}, {"area", area}, {"body", body}}}};
}

std::optional<Map> CoupledFluid::configure(const protocol::Message& config) {
  const protocol::Reader data = config.reader();
  dt_ = data.number("dt");
  const std::int64_t start = data.has("start_ticks") ? data.integer("start_ticks") : 0;
  if (start <= 0) {
    output_.emplace(output_dir_, scene_, case_path_, *simulation_, FluidOutput::Writing::OnCommit);
    return std::nullopt;
  }
  try {
    RestartPoint point = restart_point_at_time(output_dir_, start);
    simulation_.emplace(scene_.fluid, std::move(point.particles), point.time, point.step);
  } catch (const std::runtime_error& e) {
    throw protocol::ProtocolError("data.start_ticks", "= " + std::to_string(start) + ": cannot resume: " + e.what());
  }
  output_.emplace(output_dir_, scene_, case_path_, *simulation_, FluidOutput::Writing::OnCommit, simulation_->steps());
  return std::nullopt;
}

Map CoupledFluid::advance(const protocol::Message& message) {
  const auto n = static_cast<std::int64_t>(interface_ids_.size());
  const protocol::Reader data = message.reader();
  const FloatArray& position = data.array("position", {n, 2});
  const FloatArray& velocity = data.array("velocity", {n, 2});
  Particles& p = simulation_->particles();
  // The structure particles move as walls with the commanded velocity during the step...
  std::vector<std::size_t> at = slots();
  for (std::size_t k = 0; k < at.size(); ++k) p.velocity[at[k]] = Vec2(velocity.at(k, 0), velocity.at(k, 1));
  // With [fluid] adaptive_time_step a substep that breaks the Courant limit (a splash at the body) is taken in
  // pieces at the same body velocity; without, the pass fails with the diagnosis.
  StepReport report;
  try {
    report = simulation_->advance(dt_);
  } catch (const SimulationError& e) {
    // The window's start is intact (begin_window saved it), so under implicit coupling the coupler may try this
    // window again with a gentler motion (protocol/SPEC.md). The pass is named: whether a trial or the converged
    // motion broke the fluid tells a bad coupling step from a bad fluid state.
    throw protocol::StepFailed(fmt::format("{} (coupling pass {} of the window from t = {:.6g} s)", e.what(), pass_,
                                           window_start_.time));
  }
  if (report.pieces > 1)
    std::fprintf(stderr, "mpsfem-fluid: %s; took the substep in %d pieces\n", report.retry_reason.c_str(), report.pieces);
  // ...and end it exactly where the structure puts them.
  at = slots();
  FloatArray pressure = FloatArray::zeros({at.size()});
  for (std::size_t k = 0; k < at.size(); ++k) {
    const std::size_t i = at[k];
    p.position[i] = Vec2(position.at(k, 0), position.at(k, 1));
    if (p.kind[i] == Kind::Wall) pressure.values[k] = p.pressure[i];
  }
  output_->record(*simulation_, report);
  return {{"pressure", pressure}};
}

void CoupledFluid::repeat_window() {
  ++pass_;
  output_->discard();
  simulation_->restore(window_start_);
}

}  // namespace mpsfem::fluid
