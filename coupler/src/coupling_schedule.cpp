#include "coupling_schedule.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "acceleration.hpp"
#include "added_mass_relaxation.hpp"
#include "extrapolation.hpp"
#include "window_iteration.hpp"

namespace mpsfem::coupler {

using protocol::Message;
using protocol::PeerFailure;
using protocol::ProtocolError;
using protocol::Time;
using protocol::Type;

namespace {

// A RESULT must answer the ADVANCE just sent, at the same time.
void expect_result(const Message& m, const Time& time, const std::string& role) {
  if (m.type != Type::Result)
    throw PeerFailure(role, std::string("malformed message: type: expected RESULT, got ") + protocol::type_name(m.type));
  if (!(m.time == time))
    throw PeerFailure(role, "malformed message: time: RESULT for tick " + std::to_string(m.time.tick) + " (window " +
                                std::to_string(m.time.window) + ", substep " + std::to_string(m.time.substep) +
                                "), expected tick " + std::to_string(time.tick));
}

// Turns a field error inside a RESULT into a failure of the peer that sent it (and tells it).
template <class F>
auto read_result(protocol::Hub& hub, const std::string& role, F&& read) {
  try {
    return read();
  } catch (const ProtocolError& e) {
    const std::string reason = std::string("malformed message: ") + e.what();
    try {
      hub.send(role, Type::Abort, {}, protocol::Map{{"reason", "coupler rejected your RESULT: " + std::string(e.what())}});
    } catch (const PeerFailure&) {
    }
    throw PeerFailure(role, reason);
  }
}

NodalState read_state(protocol::Hub& hub, const Message& m, std::size_t nodes) {
  return read_result(hub, "structure", [&] {
    const protocol::Reader r = m.reader();
    return NodalState{nodal_field(r, "displacement", nodes), nodal_field(r, "velocity", nodes),
                      nodal_field(r, "acceleration", nodes)};
  });
}

double largest_jump(const PointMotion& a, const PointMotion& b) {
  double jump = 0.0;
  for (std::size_t j = 0; j < a.position.size(); ++j) jump = std::max(jump, (a.position[j] - b.position[j]).norm());
  return jump;
}

// What the implicit scheme iterates on: the window-end displacements and the velocities times
// the window length, so that both halves are lengths (rotations in radians).
Eigen::VectorXd stacked(const NodalField& displacement, const NodalField& velocity, double window) {
  Eigen::VectorXd x(displacement.size() + velocity.size());
  x << displacement.reshaped<Eigen::RowMajor>(), window * velocity.reshaped<Eigen::RowMajor>();
  return x;
}

NodalKinematics unstacked(const Eigen::VectorXd& x, Eigen::Index nodes, double window) {
  const Eigen::Index half = 3 * nodes;
  return {x.head(half).reshaped<Eigen::RowMajor>(nodes, 3), x.tail(half).reshaped<Eigen::RowMajor>(nodes, 3) / window};
}

// |x~ - x| against |x~| (2-norms), with `scale` as the floor of |x~| for a body at rest.
double relative_change(const Eigen::VectorXd& x, const Eigen::VectorXd& answer, double scale) {
  return (answer - x).norm() / std::max(answer.norm(), scale);
}

// The substeps' nodal kinematics as a function of the time since the window's start.
using KinematicsAt = std::function<NodalKinematics(double elapsed)>;

// One pass over a window: what the structure answered and the load it was given, or why the fluid could not
// take it.
struct WindowPass {
  std::string failed;  // the fluid's reason (SPEC.md, "A pass a solver cannot take"); the rest is then empty
  NodalState answer;
  NodalField force;
  NodalField expected_velocity;  // the window-end velocity the fluid was driven with, sent with the force
  std::vector<double> mean_pressure;
  PointMotion end_motion;  // where the fluid was told the points are at the window's end
};

class Windows {
 public:
  Windows(protocol::Hub& hub, const Settings& s, const ParticleGroups& groups, Recorder& recorder, const Interface& interface)
      : hub_(hub), s_(s), groups_(groups), recorder_(recorder), points_(interface.points.size()), nodes_(interface.nodes.size()),
        dt_(static_cast<double>(s.fluid_dt_ticks) * protocol::kSecondsPerTick) {}

  double fluid_dt() const { return dt_; }
  double window() const { return dt_ * static_cast<double>(s_.substeps); }

  // Window w + 1, iteration `iter`: k fluid substeps, then the structure step.
  WindowPass pass(std::int64_t w, std::int64_t iter, const KinematicsAt& kinematics) {
    std::vector<double> pressure_sum(points_, 0.0);
    NodalKinematics at;
    PointMotion motion;
    for (std::int64_t i = 1; i <= s_.substeps; ++i) {
      const Time time{w + 1, i, iter, (w * s_.substeps + i) * s_.fluid_dt_ticks};
      at = kinematics(static_cast<double>(i) * dt_);
      motion = groups_.motion(at.displacement, at.velocity);
      hub_.send("fluid", Type::Advance, time, {{"position", to_array(motion.position)}, {"velocity", to_array(motion.velocity)}});
      recorder_.fluid_advance(time, motion);
      const Message result = hub_.receive("fluid");
      expect_result(result, time, "fluid");
      if (result.data.count("failed")) {
        WindowPass out;
        out.failed = read_result(hub_, "fluid", [&] { return result.reader().text("failed"); });
        // A row of NaN keeps fluid/result row for row with fluid/advance.
        recorder_.fluid_result(time, std::vector<double>(points_, std::numeric_limits<double>::quiet_NaN()));
        return out;
      }
      const auto& pressure = read_result(hub_, "fluid", [&]() -> const std::vector<double>& {
        const auto& p = result.reader().array("pressure", {static_cast<std::int64_t>(points_)}).values;
        for (std::size_t j = 0; j < points_; ++j)
          if (!std::isfinite(p[j])) throw ProtocolError("data.pressure[" + std::to_string(j) + "]", "not finite");
        return p;
      });
      recorder_.fluid_result(time, pressure);
      for (std::size_t j = 0; j < points_; ++j) pressure_sum[j] += pressure[j];
    }
    WindowPass out;
    out.mean_pressure.resize(points_);
    for (std::size_t j = 0; j < points_; ++j) out.mean_pressure[j] = pressure_sum[j] / static_cast<double>(s_.substeps);  // eq. 20
    out.force = groups_.loads(out.mean_pressure, motion, at.displacement);
    out.end_motion = std::move(motion);
    out.expected_velocity = at.velocity;
    const Time end = window_end(w, iter);
    // The velocity the fluid was driven with lets a structure with an added mass compensate exactly (SPEC.md).
    hub_.send("structure", Type::Advance, end,
              {{"force", to_array(out.force)}, {"velocity", to_array(out.expected_velocity)}});
    const Message result = hub_.receive("structure");
    expect_result(result, end, "structure");
    out.answer = read_state(hub_, result, nodes_);
    return out;
  }

  Time window_end(std::int64_t w, std::int64_t iter) const { return Time{w + 1, 0, iter, (w + 1) * s_.window_ticks()}; }

 private:
  protocol::Hub& hub_;
  const Settings& s_;
  const ParticleGroups& groups_;
  Recorder& recorder_;
  std::size_t points_, nodes_;
  double dt_;
};

// Says so on stderr for the first few windows of a run; all of them are in the recording.
class UnconvergedWarnings {
 public:
  void report(std::int64_t window, std::int64_t iterations, double change, double tolerance) {
    constexpr int kTellAtMost = 10;
    if (told_ >= kTellAtMost) return;
    std::fprintf(stderr, "coupler: window %lld not converged after %lld iterations (relative change %.3g at best, tolerance %.3g)%s\n",
                 static_cast<long long>(window), static_cast<long long>(iterations), change, tolerance,
                 ++told_ == kTellAtMost ? "; further ones only in interface.h5 (windows/iterations, windows/change)" : "");
  }

 private:
  int told_ = 0;
};

// Why the run stops at a window whose passes never came near each other, and what may help.
std::string unusable_window(std::int64_t window, std::int64_t passes, double best, const ImplicitSettings& is) {
  return fmt::format("window {} did not converge: no pass came within [coupling.implicit] unconverged_limit = {:g} "
                     "in {} passes (relative change {:.3g} at best, tolerance {:g}): its load would not belong to its "
                     "motion. A smaller [time] dt or [coupling] substeps may let it converge; a larger unconverged_limit "
                     "accepts it anyway", window, is.unconverged_limit, passes, best, is.tolerance);
}

}  // namespace

void run_schedule(protocol::Hub& hub, const Settings& s, const Interface& interface, const ParticleGroups& groups,
                  Recorder& recorder, const ProgressReport& progress) {
  const std::size_t m = interface.nodes.size();
  Windows windows(hub, s, groups, recorder, interface);
  const double dt = windows.fluid_dt(), window = windows.window();

  const auto config = [&](double step, std::int64_t step_ticks) {
    protocol::Map c{{"dt", step}, {"dt_ticks", step_ticks}, {"substeps", s.substeps}, {"end_ticks", s.end_ticks()}};
    if (s.start_ticks > 0) c.emplace("start_ticks", s.start_ticks);  // a resumed run (SPEC.md, CONFIG)
    return c;
  };
  hub.send("fluid", Type::Config, {}, config(dt, s.fluid_dt_ticks));
  hub.send("structure", Type::Config, {}, config(window, s.window_ticks()));
  const Message initial = hub.receive("structure");
  expect_result(initial, Time{}, "structure");
  NodalState state = read_state(hub, initial, m);  // at start_ticks
  if (s.start_ticks == 0) {  // a resumed recording has these rows already
    recorder.structure_result(Time{}, state);
    recorder.window_done(Time{}, {0.0, 0, 0.0});
  }

  const bool implicit = s.scheme == Scheme::Implicit;
  const ImplicitSettings& is = s.implicit;
  const std::unique_ptr<Acceleration> acceleration = implicit ? make_acceleration(is) : nullptr;
  std::optional<AddedMassRelaxation> added_mass;
  if (implicit && is.added_mass > 0.0) {
    added_mass.emplace(interface.nodes, interface.bodies, s.flexible_bodies, is.added_mass);
    acceleration->stabilise_with(&*added_mass);
    for (std::size_t b = 0; b < interface.bodies.size(); ++b)
      std::fprintf(stderr, "coupler: added-mass stabilisation of '%s': m_a = %g kg/m^2, normal step %.3g\n",
                   interface.bodies[b].c_str(), is.added_mass, added_mass->ratio_of_body(b));
  }
  UnconvergedWarnings unconverged;
  // Where the fluid's walls are when a window starts: the end of the motion the last window accepted (the
  // structure's state to within the tolerance). Implicit substeps start there, so the fluid never sees a jump,
  // even after a window that did not converge.
  NodalKinematics fluid_start{state.displacement, state.velocity};
  for (std::int64_t w = s.start_ticks / s.window_ticks(); w < s.windows; ++w) {
    // The window's end state as eq. 21 predicts it: the staggered scheme's only guess, the implicit one's first.
    NodalKinematics iterate = extrapolate(state, window);
    const KinematicsAt staggered = [&](double t) { return extrapolate(state, t); };
    const KinematicsAt implicit_pass = [&](double t) { return interpolate(fluid_start, iterate, t, window); };
    std::optional<WindowIteration> iteration;
    if (implicit) iteration.emplace(is, *acceleration, stacked(state.displacement + window * state.velocity, state.velocity, window));
    WindowPass accepted;
    WindowReport report;
    for (std::int64_t iter = 0;; ++iter) {
      accepted = windows.pass(w, iter, implicit ? implicit_pass : staggered);
      const Eigen::VectorXd x = stacked(iterate.displacement, iterate.velocity, window);
      if (!accepted.failed.empty()) {
        recorder.iteration(windows.window_end(w, iter), std::numeric_limits<double>::quiet_NaN());
        if (!implicit) throw PeerFailure("fluid", accepted.failed);
        const std::optional<WindowIteration::Retry> retry = iteration->failed(x);
        if (!retry)
          throw PeerFailure("fluid", accepted.failed + "; the coupler tried " + std::to_string(iteration->retries()) +
                                         " gentler motions in window " + std::to_string(w + 1) +
                                         " ([coupling.implicit] retries)");
        std::fprintf(stderr, "coupler: window %lld, pass %lld: the fluid could not take the motion (%s); %s\n",
                     static_cast<long long>(w + 1), static_cast<long long>(iter + 1), accepted.failed.c_str(), retry->how);
        iterate = unstacked(retry->iterate, static_cast<Eigen::Index>(m), window);
        continue;
      }
      const Eigen::VectorXd answer = stacked(accepted.answer.displacement, accepted.answer.velocity, window);
      report.change = relative_change(x, answer, is.displacement_scale);
      report.iterations = iter + 1;
      recorder.iteration(windows.window_end(w, iter), report.change);
      if (!implicit) break;
      const WindowIteration::Decision decision = iteration->answered(x, answer, report.change, report.iterations);
      if (decision.unusable) throw std::runtime_error(unusable_window(w + 1, report.iterations, iteration->best_change(), is));
      if (decision.second_round)
        std::fprintf(stderr, "coupler: window %lld: no pass within [coupling.implicit] unconverged_limit = %.3g after %lld "
                     "passes (best change %.3g); %lld more from the best pass, without the quasi-Newton history\n",
                     static_cast<long long>(w + 1), is.unconverged_limit, static_cast<long long>(report.iterations),
                     iteration->best_change(), static_cast<long long>(is.max_iterations));
      if (decision.gave_up) {
        if (is.stop_unconverged)
          throw std::runtime_error("window " + std::to_string(w + 1) + " did not converge in " +
                                   std::to_string(report.iterations) + " iterations (relative change " +
                                   std::to_string(iteration->best_change()) + " at best, tolerance " +
                                   std::to_string(is.tolerance) + "; [coupling.implicit] stop_unconverged = true)");
        unconverged.report(w + 1, report.iterations, iteration->best_change(), is.tolerance);
      }
      if (!decision.next) break;
      iterate = unstacked(*decision.next, static_cast<Eigen::Index>(m), window);
    }
    if (implicit) fluid_start = iterate;
    const Time end = windows.window_end(w, report.iterations - 1);
    recorder.structure_advance(end, accepted.force, accepted.expected_velocity, accepted.mean_pressure);
    recorder.structure_result(end, accepted.answer);
    report.position_jump = largest_jump(groups.motion(accepted.answer.displacement, accepted.answer.velocity), accepted.end_motion);
    recorder.window_done(end, report);
    state = std::move(accepted.answer);
    progress(end, w + 1);
  }
  hub.say_goodbye(Time{s.windows, 0, 0, s.end_ticks()});
}

}  // namespace mpsfem::coupler
