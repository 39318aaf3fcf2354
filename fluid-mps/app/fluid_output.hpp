// What a fluid run writes, alone or coupled: DIR/fluid.h5 (probe and step series, flushed
// every step), DIR/snapshots/step_NNNNNN.h5 every `output_every` steps (each written and
// closed at once) and DIR/snapshots.xdmf listing them for ParaView. A coupled run writes
// only the steps of accepted windows (protocol/SPEC.md, "Repeated windows").
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mpsfem/fluid/scene.hpp"
#include "mpsfem/io/h5_series.hpp"

namespace mpsfem::fluid {

// What a snapshot file holds, copied from the particles when the snapshot is due: it may be written later.
struct ParticleSnapshot {
  double time = 0.0;
  long step = 0;
  std::vector<double> position, velocity;  // x, y per particle
  std::vector<double> pressure;
  std::vector<std::int64_t> kind, free_surface, id, body;
  std::size_t size() const { return pressure.size(); }
};

class FluidOutput {
 public:
  // EachStep: record() writes at once (a fluid-only run). OnCommit: record() keeps what it would write until
  // commit() writes it or discard() drops it (a coupled run, whose windows may be computed again).
  enum class Writing { EachStep, OnCommit };

  // `resumed_at_step` >= 0: the run goes on from the snapshot of that step (app/restart.hpp): fluid.h5 keeps its
  // rows up to the snapshot's time and the snapshots up to that step, later ones (cut short by a kill) go.
  FluidOutput(const std::filesystem::path& output, const Scene& scene, const std::string& case_path,
              const Simulation& simulation, Writing writing = Writing::EachStep, long resumed_at_step = -1);
  // After every step: probes and step statistics, and a snapshot when one is due.
  void record(const Simulation& simulation, const StepReport& report);
  // Writes what record() has kept since the last commit() or discard() (h5 rows, snapshot files, the xdmf).
  void commit();
  // Drops it: those steps are computed again.
  void discard();
  // At the end, after the last commit(): the last snapshot, if the last step was not one already.
  void finish(const Simulation& simulation);

 private:
  struct SnapshotEntry {
    double time;
    std::string file;
    std::size_t count;
  };
  struct PendingRow {
    io::H5Series::Series* series;
    std::vector<double> values;
  };
  void snapshot_now(const Simulation& simulation);

  std::filesystem::path output_;
  std::filesystem::path aside_;
  const Scene& scene_;
  Writing writing_;
  io::H5Series h5_;
  std::vector<io::H5Series::Series*> probes_;
  io::H5Series::Series* steps_ = nullptr;
  std::vector<SnapshotEntry> snapshots_;
  // Recorded, not yet written (in recording order).
  std::vector<PendingRow> pending_rows_;
  std::vector<ParticleSnapshot> pending_snapshots_;
};

}  // namespace mpsfem::fluid
