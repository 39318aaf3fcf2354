// What the coupler decides for a run, from the case's [time] and [coupling] sections.
#pragma once

#include <cstdint>
#include <string>

#include "mpsfem/case_file.hpp"
#include "mpsfem/protocol/liveness.hpp"

namespace mpsfem::coupler {

enum class Recording { All, Windows };

struct Settings {
  std::int64_t fluid_dt_ticks = 0;  // dt_f
  std::int64_t substeps = 1;        // k: fluid steps per structure step
  std::int64_t windows = 0;         // structure steps to run
  Recording recording = Recording::All;
  protocol::Liveness liveness;

  std::int64_t window_ticks() const { return fluid_dt_ticks * substeps; }
  std::int64_t end_ticks() const { return window_ticks() * windows; }
};

// Throws cases::CaseError naming the file and key.
Settings read_settings(cases::CaseFile& file);

}  // namespace mpsfem::coupler
