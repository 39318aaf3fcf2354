// The serial staggered schedule of the paper's section 2.3.
#pragma once

#include <functional>

#include "mpsfem/protocol/hub.hpp"
#include "particle_groups.hpp"
#include "recorder.hpp"
#include "settings.hpp"

namespace mpsfem::coupler {

// Called after each window with the simulated time reached and the windows done.
using ProgressReport = std::function<void(const protocol::Time& reached, std::int64_t windows_done)>;

// Runs every window: k fluid substeps driven with eq. 21 kinematics, the averaged
// pressure (eq. 20) mapped to nodal loads, one structure step. Throws
// protocol::PeerFailure when a participant fails.
void run_staggered(protocol::Hub& hub, const Settings& settings, const Interface& interface,
                   const ParticleGroups& groups, Recorder& recorder, const ProgressReport& progress);

}  // namespace mpsfem::coupler
