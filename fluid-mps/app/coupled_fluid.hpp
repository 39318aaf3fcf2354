// The fluid as the protocol's `fluid` participant (protocol/SPEC.md): its interface is every
// wall and dummy particle of the flexible bodies; each ADVANCE moves them where the coupler
// says, one MPS step runs, and the RESULT carries the wall particles' pressures. A window can be
// computed again (implicit coupling): the fluid goes back to the state it started from, and
// writes a window's output only once the window is accepted.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "fluid_output.hpp"
#include "mpsfem/protocol/participant.hpp"

namespace mpsfem::fluid {

class CoupledFluid : public protocol::Solver {
 public:
  // The simulation starts from the scene's particles; its output is opened at CONFIG, which may resume the
  // run at a window end from the snapshot taken then in `output` (protocol/SPEC.md, start_ticks), with the
  // time step that CONFIG gives, which may differ from the one the run stopped with.
  CoupledFluid(const Scene& scene, std::string case_path, std::filesystem::path output);

  protocol::Map hello() override;
  std::optional<protocol::Map> configure(const protocol::Message& config) override;
  protocol::Map advance(const protocol::Message& advance) override;
  void finish() override {
    if (output_) output_->finish(*simulation_);
  }

  const Simulation& simulation() const { return *simulation_; }

  void accept_window() override { output_->commit(); }
  void begin_window() override {
    window_start_ = simulation_->save();
    pass_ = 1;
  }
  void repeat_window() override;

 private:
  // Slot of each interface particle now (particles are reordered and may be removed).
  std::vector<std::size_t> slots() const;

  const Scene& scene_;
  std::string case_path_;
  std::filesystem::path output_dir_;
  std::optional<Simulation> simulation_;  // replaced by the restart point's when resumed
  std::optional<FluidOutput> output_;     // from CONFIG on
  std::vector<std::string> flexible_names_;
  std::vector<int> flexible_index_;    // scene body -> index among the flexible bodies, or -1
  std::vector<std::int64_t> interface_ids_;  // particle ids, in HELLO order
  double dt_ = 0.0;
  Simulation::State window_start_;  // by begin_window(), for repeat_window()
  int pass_ = 1;                     // of the current window, named when the fluid stops
};

}  // namespace mpsfem::fluid
