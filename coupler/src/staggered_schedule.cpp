#include "staggered_schedule.hpp"

#include "extrapolation.hpp"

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

}  // namespace

void run_staggered(protocol::Hub& hub, const Settings& s, const Interface& interface, const ParticleGroups& groups,
                   Recorder& recorder, const ProgressReport& progress) {
  const std::size_t n = interface.points.size(), m = interface.nodes.size();
  const double dt = static_cast<double>(s.fluid_dt_ticks) * protocol::kSecondsPerTick;

  hub.send("fluid", Type::Config, {},
           {{"dt", dt}, {"dt_ticks", s.fluid_dt_ticks}, {"substeps", s.substeps}, {"end_ticks", s.end_ticks()}});
  hub.send("structure", Type::Config, {},
           {{"dt", dt * static_cast<double>(s.substeps)},
            {"dt_ticks", s.window_ticks()},
            {"substeps", s.substeps},
            {"end_ticks", s.end_ticks()}});
  const Message initial = hub.receive("structure");
  expect_result(initial, Time{}, "structure");
  NodalState state = read_state(hub, initial, m);
  recorder.structure_result(Time{}, state);
  recorder.window_done(Time{}, 0.0);

  std::vector<double> pressure_sum(n), mean(n);
  for (std::int64_t w = 0; w < s.windows; ++w) {
    std::fill(pressure_sum.begin(), pressure_sum.end(), 0.0);
    NodalKinematics kinematics;
    PointMotion motion;
    for (std::int64_t i = 1; i <= s.substeps; ++i) {
      const Time time{w + 1, i, 0, (w * s.substeps + i) * s.fluid_dt_ticks};
      kinematics = extrapolate(state, static_cast<double>(i) * dt);
      motion = groups.motion(kinematics.displacement, kinematics.velocity);
      hub.send("fluid", Type::Advance, time, {{"position", to_array(motion.position)}, {"velocity", to_array(motion.velocity)}});
      recorder.fluid_advance(time, motion);
      const Message result = hub.receive("fluid");
      expect_result(result, time, "fluid");
      const auto& pressure = read_result(hub, "fluid", [&]() -> const std::vector<double>& {
        const auto& p = result.reader().array("pressure", {static_cast<std::int64_t>(n)}).values;
        for (std::size_t j = 0; j < n; ++j)
          if (!std::isfinite(p[j])) throw ProtocolError("data.pressure[" + std::to_string(j) + "]", "not finite");
        return p;
      });
      recorder.fluid_result(time, pressure);
      for (std::size_t j = 0; j < n; ++j) pressure_sum[j] += pressure[j];
    }
    for (std::size_t j = 0; j < n; ++j) mean[j] = pressure_sum[j] / static_cast<double>(s.substeps);  // eq. 20
    const NodalField force = groups.loads(mean, motion, kinematics.displacement);

    const Time window_end{w + 1, 0, 0, (w + 1) * s.window_ticks()};
    hub.send("structure", Type::Advance, window_end, {{"force", to_array(force)}});
    recorder.structure_advance(window_end, force, mean);
    const Message result = hub.receive("structure");
    expect_result(result, window_end, "structure");
    state = read_state(hub, result, m);
    recorder.structure_result(window_end, state);
    const double jump = largest_jump(groups.motion(state.displacement, state.velocity), motion);
    recorder.window_done(window_end, jump);
    progress(window_end, w + 1);
  }
  hub.say_goodbye(Time{s.windows, 0, 0, s.end_ticks()});
}

}  // namespace mpsfem::coupler
