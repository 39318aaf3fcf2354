// How an implicit window goes from one pass to the next (protocol/SPEC.md, "Repeated windows" and "A pass
// a solver cannot take"): after a pass the fluid took, accept it (converged), iterate on, or once the passes
// are spent accept the best one; after a pass the fluid could not take, try a gentler motion.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>

#include "acceleration.hpp"
#include "settings.hpp"

namespace mpsfem::coupler {

class WindowIteration {
 public:
  // A new window. `carried_on`: its start carried on at its velocity (the prediction without its acceleration
  // term), what a failed first pass backs off towards.
  WindowIteration(const ImplicitSettings& settings, Acceleration& acceleration, Eigen::VectorXd carried_on);

  struct Decision {
    std::optional<Eigen::VectorXd> next;  // none: accept the pass just made
    bool gave_up = false;                 // the passes are spent now without convergence, within unconverged_limit
    bool second_round = false;            // no pass within unconverged_limit yet: `next` begins a second round
    bool unusable = false;                // the second round ended above unconverged_limit too: stop the run
  };
  // The fluid took iterate `x`; the structure answered `answer`, `change` away; `passes` made so far.
  Decision answered(const Eigen::VectorXd& x, const Eigen::VectorXd& answer, double change, std::int64_t passes);
  double best_change() const { return best_change_; }
  std::int64_t pass_limit() const { return pass_limit_; }

  struct Retry {
    Eigen::VectorXd iterate;
    const char* how;  // for the log
  };
  // The fluid could not take iterate `x`. None when `retries` are spent.
  std::optional<Retry> failed(const Eigen::VectorXd& x);
  std::int64_t retries() const { return retries_; }

 private:
  // Forget what the acceleration learnt (this window's and earlier ones') and take the plain relaxation step
  // from a pass the fluid took.
  Eigen::VectorXd relaxation_step_from(const Eigen::VectorXd& x, const Eigen::VectorXd& answer);

  const ImplicitSettings& settings_;
  Acceleration& acceleration_;
  Eigen::VectorXd taken_, taken_answer_;  // the last iterate the fluid took, and the structure's answer to it
  Eigen::VectorXd best_, best_answer_;    // the iterate with the smallest change so far, and its answer
  double best_change_ = std::numeric_limits<double>::infinity();
  bool relaxed_ = false;  // the plain relaxation step has replaced a trial or begun the second round
  bool replaying_best_ = false;
  bool second_round_ = false;
  std::int64_t pass_limit_;
  std::int64_t retries_ = 0;
};

}  // namespace mpsfem::coupler
