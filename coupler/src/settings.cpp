#include "settings.hpp"

#include <cmath>

#include "mpsfem/protocol/message.hpp"

namespace mpsfem::coupler {

using cases::Bounds;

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
  s.liveness.heartbeat_s = coupling.number_or("heartbeat", s.liveness.heartbeat_s, Bounds::between(0.01, 60));
  s.liveness.silence_s = coupling.number_or("silence_timeout", s.liveness.silence_s, Bounds::between(0.1, 3600));
  s.liveness.step_s = coupling.number_or("step_timeout", s.liveness.step_s, Bounds::between(0.1, 1e6));
  s.liveness.startup_s = coupling.number_or("startup_timeout", s.liveness.startup_s, Bounds::between(0.1, 3600));
  if (s.liveness.silence_s <= 2 * s.liveness.heartbeat_s)
    coupling.fail("silence_timeout", "must exceed two heartbeat intervals");
  coupling.finish();

  // Enough windows to reach `end`.
  s.windows = static_cast<std::int64_t>(std::ceil(end / (dt * static_cast<double>(s.substeps)) - 1e-9));
  return s;
}

}  // namespace mpsfem::coupler
