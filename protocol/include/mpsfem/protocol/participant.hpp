// The solver side of the protocol: a DEALER socket whose routing id is the solver's
// role, serviced by a background thread that keeps heartbeats flowing while the
// solver computes.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "mpsfem/protocol/liveness.hpp"
#include "mpsfem/protocol/message.hpp"

namespace mpsfem::protocol {

// The coupler went silent, or told us to stop.
class PeerLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown by Solver::advance() when the solver cannot take the step from the motion it was given but
// can still go back to the window's start (SPEC.md, "A pass a solver cannot take"): serve() answers
// a RESULT that carries only `failed` (the reason) and waits for the coupler to repeat the window
// with another motion, or to stop the run.
class StepFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Participant {
 public:
  Participant(const std::string& endpoint, const std::string& role, Liveness liveness = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const std::string& role() const;
  void send(Type type, const Time& time, Map data = {});
  // Next message other than a heartbeat. Throws PeerLost when the coupler is gone
  // or sends ABORT, ProtocolError when its message is malformed.
  Message receive();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What a solver provides to take part in a coupled run (see serve()).
class Solver {
 public:
  virtual ~Solver() = default;
  // The HELLO data: role-specific interface description (SPEC.md, "HELLO").
  virtual Map hello() = 0;
  // CONFIG received. A structure returns its initial state as RESULT data; a fluid returns nothing.
  virtual std::optional<Map> configure(const Message& config) = 0;
  // One ADVANCE: compute the step and return the RESULT data.
  virtual Map advance(const Message& advance) = 0;
  // BYE received: flush and close outputs (the last window has been accepted just before).
  virtual void finish() {}

  // Repeated windows (SPEC.md, "Repeated windows"); serve() calls these from the ADVANCEs' times.
  // The window last computed is final (a new window comes, or BYE): write its output.
  virtual void accept_window() {}
  // Before the first ADVANCE of a new window: remember the state it starts from.
  virtual void begin_window() {}
  // Before the first ADVANCE of a repeated window: return to the state remembered by the last
  // begin_window() and drop what was computed since. The default cannot, and says so.
  virtual void repeat_window();
};

// Runs the whole exchange HELLO -> CONFIG -> ADVANCE/RESULT ... -> BYE. Returns the process
// exit code: 0 after BYE; non-zero after printing one line that says what failed.
int serve(const std::string& endpoint, const std::string& role, Solver& solver, Liveness liveness = {});

}  // namespace mpsfem::protocol
