#include "recorder.hpp"

#include <filesystem>
#include <stdexcept>

namespace mpsfem::coupler {

namespace {

std::vector<double> flatten(const std::vector<Vec2>& v) {
  std::vector<double> out;
  out.reserve(2 * v.size());
  for (const Vec2& x : v) out.insert(out.end(), {x.x(), x.y()});
  return out;
}

std::vector<std::int64_t> widen(const std::vector<int>& v) { return {v.begin(), v.end()}; }

io::H5Series& prepared(io::H5Series& out, const Settings& s, const Interface& interface, const std::vector<int>& node_of,
                       const std::string& case_text) {
  const std::uint64_t n = interface.points.size(), m = interface.nodes.size();
  out.attribute("protocol", std::int64_t{1});
  out.attribute("substeps", s.substeps);
  out.attribute("scheme", std::string(s.scheme == Scheme::Implicit ? "implicit" : "staggered"));
  out.attribute("fluid_dt_ticks", s.fluid_dt_ticks);
  out.attribute("seconds_per_tick", 1e-9);
  out.attribute("case", case_text);
  std::string names;
  for (const auto& b : interface.bodies) names += (names.empty() ? "" : "\n") + b;
  out.attribute("bodies", names);
  out.fixed("fluid/points/position", flatten(interface.points.position), {n, 2});
  out.fixed("fluid/points/normal", flatten(interface.points.normal), {n, 2});
  out.fixed("fluid/points/area", interface.points.area, {n});
  out.fixed("fluid/points/body", widen(interface.points.body), {n});
  out.fixed("structure/nodes/position", flatten(interface.nodes.position), {m, 2});
  out.fixed("structure/nodes/body", widen(interface.nodes.body), {m});
  out.fixed("mapping/node_of_point", widen(node_of), {n});
  return out;
}

std::filesystem::path aside_of(const std::filesystem::path& file) { return file.string() + ".before-resume"; }

// A resumed run's recording starts as a new file that takes the earlier one's rows up to the restart point;
// the earlier one waits beside it (or is still there from a resume that failed).
const std::filesystem::path& set_aside(const std::filesystem::path& file, std::int64_t start_ticks) {
  if (start_ticks > 0) {
    if (std::filesystem::exists(file)) std::filesystem::rename(file, aside_of(file));
    if (!std::filesystem::exists(aside_of(file)))
      throw std::runtime_error(file.string() + ": cannot resume: no recording of the earlier run");
  }
  return file;
}

}  // namespace

Recorder::Recorder(const std::filesystem::path& file, const Settings& s, const Interface& interface,
                   const std::vector<int>& node_of, const std::string& case_text)
    : all_(s.recording == Recording::All),
      out_(set_aside(file, s.start_ticks)),
      structure_advance_tick_(prepared(out_, s, interface, node_of, case_text).series("structure/advance/tick", {}, true)),
      structure_advance_iter_(out_.series("structure/advance/iter", {}, true)),
      structure_force_(out_.series("structure/advance/force", {interface.nodes.size(), 3})),
      structure_expected_velocity_(out_.series("structure/advance/velocity", {interface.nodes.size(), 3})),
      structure_mean_pressure_(out_.series("structure/advance/mean_pressure", {interface.points.size()})),
      structure_result_tick_(out_.series("structure/result/tick", {}, true)),
      structure_displacement_(out_.series("structure/result/displacement", {interface.nodes.size(), 3})),
      structure_velocity_(out_.series("structure/result/velocity", {interface.nodes.size(), 3})),
      structure_acceleration_(out_.series("structure/result/acceleration", {interface.nodes.size(), 3})),
      window_tick_(out_.series("windows/tick", {}, true)),
      window_jump_(out_.series("windows/position_jump", {})),
      window_iterations_(out_.series("windows/iterations", {}, true)),
      window_change_(out_.series("windows/change", {})),
      iteration_tick_(out_.series("iterations/tick", {}, true)),
      iteration_iter_(out_.series("iterations/iter", {}, true)),
      iteration_change_(out_.series("iterations/change", {})) {
  if (all_) {
    const std::uint64_t n = interface.points.size();
    fluid_advance_tick_ = &out_.series("fluid/advance/tick", {}, true);
    fluid_advance_window_ = &out_.series("fluid/advance/window", {}, true);
    fluid_advance_substep_ = &out_.series("fluid/advance/substep", {}, true);
    fluid_advance_iter_ = &out_.series("fluid/advance/iter", {}, true);
    fluid_position_ = &out_.series("fluid/advance/position", {n, 2});
    fluid_velocity_ = &out_.series("fluid/advance/velocity", {n, 2});
    fluid_result_tick_ = &out_.series("fluid/result/tick", {}, true);
    fluid_pressure_ = &out_.series("fluid/result/pressure", {n});
  }
  out_.start();
  if (s.start_ticks > 0) {
    out_.carry_until(aside_of(file), s.start_ticks);
    std::filesystem::remove(aside_of(file));
  }
}

void Recorder::fluid_advance(const protocol::Time& time, const PointMotion& motion) {
  if (!all_) return;
  fluid_advance_tick_->append(time.tick);
  fluid_advance_window_->append(time.window);
  fluid_advance_substep_->append(time.substep);
  fluid_advance_iter_->append(time.iter);
  fluid_position_->append(flatten(motion.position));
  fluid_velocity_->append(flatten(motion.velocity));
}

void Recorder::fluid_result(const protocol::Time& time, const std::vector<double>& pressure) {
  if (!all_) return;
  fluid_result_tick_->append(time.tick);
  fluid_pressure_->append(pressure);
}

void Recorder::structure_advance(const protocol::Time& time, const NodalField& force, const NodalField& velocity,
                                 const std::vector<double>& mean_pressure) {
  structure_advance_tick_.append(time.tick);
  structure_advance_iter_.append(time.iter);
  structure_force_.append(force.data());
  structure_expected_velocity_.append(velocity.data());
  structure_mean_pressure_.append(mean_pressure);
}

void Recorder::structure_result(const protocol::Time& time, const NodalState& state) {
  structure_result_tick_.append(time.tick);
  structure_displacement_.append(state.displacement.data());
  structure_velocity_.append(state.velocity.data());
  structure_acceleration_.append(state.acceleration.data());
}

void Recorder::iteration(const protocol::Time& time, double change) {
  iteration_tick_.append(time.tick);
  iteration_iter_.append(time.iter);
  iteration_change_.append(change);
}

void Recorder::window_done(const protocol::Time& time, const WindowReport& report) {
  // The window's rows are made durable before its tick is written, so that a file cut off by a kill never lists
  // a window whose rows it lacks (the library may write a dataset's new extent to the file before a flush, in any
  // order: a killed coupler once left 27 window ticks over 25 windows' pressures).
  out_.flush();
  window_tick_.append(time.tick);
  window_jump_.append(report.position_jump);
  window_iterations_.append(report.iterations);
  window_change_.append(report.change);
  out_.flush();
}

}  // namespace mpsfem::coupler
