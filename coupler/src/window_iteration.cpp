#include "window_iteration.hpp"

#include <algorithm>
#include <utility>

namespace mpsfem::coupler {

WindowIteration::WindowIteration(const ImplicitSettings& settings, Acceleration& acceleration, Eigen::VectorXd carried_on)
    : settings_(settings), acceleration_(acceleration), taken_(std::move(carried_on)), pass_limit_(settings.max_iterations) {
  acceleration_.begin_window();
}

WindowIteration::Decision WindowIteration::answered(const Eigen::VectorXd& x, const Eigen::VectorXd& answer, double change,
                                                    std::int64_t passes) {
  taken_ = x;
  if (change <= settings_.tolerance || replaying_best_) return {};
  if (change < best_change_) best_change_ = change, best_ = x, best_answer_ = answer;
  const bool far = best_change_ > settings_.unconverged_limit;
  if (far && !second_round_ && passes >= std::min(settings_.second_round_after, pass_limit_)) {
    // Going on hands the structure, at best, a load the fluid gave to a motion far from its answer, and the
    // added-mass compensation follows that motion. The update learnt from stale differences is the likely
    // culprit (in benchmark 4 the first quasi-Newton trial was 4 times further off than the prediction, and
    // passes 11-30 mostly gained nothing): start again from the best pass with the plain relaxation step.
    second_round_ = true;
    pass_limit_ = passes + settings_.max_iterations;
    taken_ = best_, taken_answer_ = best_answer_;  // a failure now halves towards the best
    return {relaxation_step_from(best_, best_answer_), false, true};
  }
  if (passes >= pass_limit_) {  // a failed pass may step over the limit
    if (far) return {std::nullopt, false, false, true};
    if (best_change_ == change) return {std::nullopt, true};
    // Accept the best pass, not the last: run it once more so that both solvers end the window in its state.
    replaying_best_ = true;
    return {best_, true};
  }
  taken_answer_ = answer;
  return {acceleration_.next(x, answer), false};
}

std::optional<WindowIteration::Retry> WindowIteration::failed(const Eigen::VectorXd& x) {
  if (retries_ == settings_.retries) return std::nullopt;
  ++retries_;
  // A quasi-Newton trial learnt from earlier passes may be far off in a new regime (an impact): first forget
  // what was learnt and take the plain relaxation step from the last pass taken; after that, halve the change.
  if (taken_answer_.size() != 0 && !relaxed_ && settings_.acceleration != AccelerationKind::Constant)
    return Retry{relaxation_step_from(taken_, taken_answer_), "trying the relaxation step from the last pass it took"};
  return Retry{taken_ + 0.5 * (x - taken_), "trying half the change"};
}

Eigen::VectorXd WindowIteration::relaxation_step_from(const Eigen::VectorXd& x, const Eigen::VectorXd& answer) {
  relaxed_ = true;
  acceleration_.restart();
  return acceleration_.next(x, answer);
}

}  // namespace mpsfem::coupler
