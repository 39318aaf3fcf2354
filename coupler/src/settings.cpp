#include "settings.hpp"

#include <cmath>
#include <optional>

#include "mpsfem/protocol/message.hpp"

namespace mpsfem::coupler {

using cases::Bounds;

namespace {

ImplicitSettings read_implicit(cases::Section& t) {
  ImplicitSettings s;
  s.max_iterations = t.integer_or("max_iterations", s.max_iterations, Bounds::between(1, 10000));
  s.tolerance = t.number_or("tolerance", s.tolerance, Bounds{0.0, 1.0, false, true});
  s.displacement_scale = t.number_or("displacement_scale", s.displacement_scale, Bounds::positive());
  const std::string kind = t.text_or("acceleration", "iqn-ils", {"constant", "aitken", "iqn-ils"});
  s.acceleration = kind == "constant" ? AccelerationKind::Constant
                   : kind == "aitken" ? AccelerationKind::Aitken
                                      : AccelerationKind::IqnIls;
  s.relaxation = t.number_or("relaxation", s.relaxation, Bounds{0.0, 1.0, false, true});
  s.reuse_windows = t.integer_or("reuse_windows", s.reuse_windows, Bounds::between(0, 1000));
  s.stop_unconverged = t.flag_or("stop_unconverged", s.stop_unconverged);
  s.unconverged_limit = t.number_or("unconverged_limit", s.unconverged_limit, Bounds::positive());
  s.second_round_after = t.integer_or("second_round_after", s.second_round_after, Bounds::between(1, 10000));
  s.retries = t.integer_or("retries", s.retries, Bounds::between(0, 50));
  s.added_mass = t.number_or("added_mass", s.added_mass, Bounds::non_negative());
  t.finish();
  return s;
}

}  // namespace

Settings read_settings(cases::CaseFile& file) {
  Settings s;
  cases::Section time = file.section("time");
  const double dt = time.number("dt", Bounds::positive());
  const double end = time.number("end", Bounds::positive());
  time.finish();
  const double ticks = dt / protocol::kSecondsPerTick;
  s.fluid_dt_ticks = std::llround(ticks);
  if (s.fluid_dt_ticks < 1 || std::abs(ticks - static_cast<double>(s.fluid_dt_ticks)) > 1e-6 * ticks)
    time.fail("dt", "must be a whole number of nanoseconds (the protocol's time unit)");

  cases::Section coupling = file.section("coupling");
  s.substeps = coupling.integer_or("substeps", 1, Bounds::between(1, 100000));
  const std::string recording = coupling.text_or("record", "all", {"all", "windows"});
  s.recording = recording == "all" ? Recording::All : Recording::Windows;
  s.scheme = coupling.text_or("scheme", "staggered", {"staggered", "implicit"}) == "implicit" ? Scheme::Implicit
                                                                                                : Scheme::Staggered;
  if (std::optional<cases::Section> implicit = coupling.optional_table("implicit")) {
    if (s.scheme != Scheme::Implicit) coupling.fail("implicit", "only with scheme = \"implicit\"");
    s.implicit = read_implicit(*implicit);
  }
  s.liveness.heartbeat_s = coupling.number_or("heartbeat", s.liveness.heartbeat_s, Bounds::between(0.01, 60));
  s.liveness.silence_s = coupling.number_or("silence_timeout", s.liveness.silence_s, Bounds::between(0.1, 3600));
  s.liveness.step_s = coupling.number_or("step_timeout", s.liveness.step_s, Bounds::between(0.1, 1e6));
  s.liveness.startup_s = coupling.number_or("startup_timeout", s.liveness.startup_s, Bounds::between(0.1, 3600));
  if (s.liveness.silence_s <= 2 * s.liveness.heartbeat_s)
    coupling.fail("silence_timeout", "must exceed two heartbeat intervals");
  coupling.finish();

  if (s.implicit.added_mass > 0.0)
    for (cases::Section& body : file.sections("bodies")) {
      if (!body.flag_or("flexible", false)) continue;
      const std::string name = body.text("name");
      const double thickness = body.number("thickness", Bounds::positive());
      const double density = body.table("material").number("density", Bounds::positive());
      s.flexible_bodies.push_back({name, density * thickness});
    }

  // Enough windows to reach `end`.
  s.windows = static_cast<std::int64_t>(std::ceil(end / (dt * static_cast<double>(s.substeps)) - 1e-9));
  return s;
}

}  // namespace mpsfem::coupler
