#pragma once

namespace mpsfem::protocol {

// How peers tell "slow" from "gone": heartbeats flow both ways every `heartbeat_s`
// from a thread that runs whatever the solver is doing; a peer silent for
// `silence_s` is lost (killed or stopped). A live peer that takes longer than
// `step_s` over one step is hung.
struct Liveness {
  double heartbeat_s = 0.25;
  double silence_s = 3.0;
  double step_s = 600.0;
  double startup_s = 60.0;  // time allowed for every participant to say HELLO
};

}  // namespace mpsfem::protocol
