// What the coupler decides for a run, from the case's [time] and [coupling] sections.
#pragma once

#include <cstdint>
#include <string>

#include "mpsfem/case_file.hpp"
#include "mpsfem/protocol/liveness.hpp"

namespace mpsfem::coupler {

enum class Recording { All, Windows };
enum class Scheme { Staggered, Implicit };
enum class AccelerationKind { Constant, Aitken, IqnIls };

// `[coupling.implicit]`: when a repeated window has converged and how the next iterate is chosen.
// A flexible body of the case, for the coupler's added-mass model.
struct BodyMass {
  std::string name;
  double mass_per_area = 0.0;  // rho_s t [kg/m^2]
};

struct ImplicitSettings {
  std::int64_t max_iterations = 30;
  double tolerance = 1e-4;           // relative change of the window-end interface state (cases/FORMAT.md: measured)
  double displacement_scale = 1e-6;  // m: below this the tolerance is taken against it (a plate at rest)
  AccelerationKind acceleration = AccelerationKind::IqnIls;
  double relaxation = 0.1;       // constant omega; Aitken's and IQN-ILS's first step
  std::int64_t reuse_windows = 8;  // IQN-ILS: earlier windows whose residual differences are kept
  bool stop_unconverged = false;
  // The largest change at which a window that has spent its passes is still accepted (its best pass). A window
  // with no pass within it after second_round_after passes gets a second round of max_iterations passes with the
  // quasi-Newton history dropped; above it at the end of that round the run stops. Measured on benchmark 4:
  // stalled but usable windows end at 3e-4 to 5e-3, the ones that kicked the plate at 5-11%; of 9 second rounds
  // after 30 passes all converged in 6-7, and in 6 of them passes 11-30 had not improved on the best of 1-10.
  double unconverged_limit = 1e-2;
  std::int64_t second_round_after = 10;
  std::int64_t retries = 4;  // a pass the fluid cannot take is tried again with half the change, this often per window
  double added_mass = 0.0;   // m_a [kg/m^2] of the added-mass stabilisation (added_mass_relaxation.hpp); 0: none
};

struct Settings {
  std::int64_t fluid_dt_ticks = 0;  // dt_f
  std::int64_t substeps = 1;        // k: fluid steps per structure step
  std::int64_t windows = 0;         // structure steps to run
  std::int64_t start_ticks = 0;     // a resumed run goes on from this window end (--start-tick)
  Recording recording = Recording::All;
  Scheme scheme = Scheme::Staggered;
  ImplicitSettings implicit;
  std::vector<BodyMass> flexible_bodies;  // read only with implicit.added_mass > 0
  protocol::Liveness liveness;

  std::int64_t window_ticks() const { return fluid_dt_ticks * substeps; }
  std::int64_t end_ticks() const { return window_ticks() * windows; }
};

// Throws cases::CaseError naming the file and key.
Settings read_settings(cases::CaseFile& file);

}  // namespace mpsfem::coupler
