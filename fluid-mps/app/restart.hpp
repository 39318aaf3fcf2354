// Resuming a fluid-only run from its own output: every particle snapshot holds the whole state
// (positions, velocities, pressures for the warm start, kinds, body tags, ids), so the last snapshot
// that reads back completely is the restart point. A snapshot cut short by a kill fails to read and
// the one before it is taken.
#pragma once

#include "mpsfem/fluid/particles.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mpsfem::fluid {

struct RestartPoint {
  std::filesystem::path file;
  double time = 0.0;
  long step = 0;
  Particles particles;
};

// The latest complete snapshot in DIR/snapshots, or nothing when there is none.
std::optional<RestartPoint> latest_restart_point(const std::filesystem::path& output);

// The snapshot in DIR/snapshots taken at `ticks` (ns; a coupled run resumed at a window end). Found by its
// time, not its step number, so that a run may go on with another time step than the one it stopped with.
// Throws naming the folder when there is none, or the file when it cannot be read whole.
RestartPoint restart_point_at_time(const std::filesystem::path& output, std::int64_t ticks);

// Time and particle count of a snapshot on disk (a resumed run lists the earlier ones again for ParaView).
std::pair<double, std::size_t> snapshot_time_and_count(const std::filesystem::path& file);

// Rows of a two-column-or-wider series of an HDF5 file (SWMR-written files too), or empty when absent.
std::vector<std::vector<double>> read_rows(const std::filesystem::path& file, const std::string& dataset);

}  // namespace mpsfem::fluid
