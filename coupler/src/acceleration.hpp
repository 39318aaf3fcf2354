// How the next iterate of a repeated window is chosen from the last ones (fixed-point
// acceleration of the interface state x -> x~ = S(F(x)), the structure's answer to the fluid
// driven with x). The vector is whatever the schedule relaxes; here the window-end nodal
// displacements and velocities (the latter times the window length, so both are in metres).
#pragma once

#include <Eigen/Core>
#include <deque>
#include <memory>

#include "added_mass_relaxation.hpp"
#include "settings.hpp"

namespace mpsfem::coupler {

class Acceleration {
 public:
  virtual ~Acceleration() = default;
  // A new window: forget this window's history (IQN-ILS may keep earlier windows' differences).
  virtual void begin_window() = 0;
  // The iterate `x` gave `answer`; returns the next iterate.
  virtual Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& answer) = 0;
  // Forget everything learnt, this window's and earlier ones': the next step is the plain relaxation step.
  virtual void restart() { begin_window(); }
  // With an added-mass model, W r wherever the plain method takes the residual r as it is.
  void stabilise_with(const AddedMassRelaxation* prior) { prior_ = prior; }

 protected:
  bool stabilising() const { return prior_ != nullptr; }
  Eigen::VectorXd stabilised(const Eigen::VectorXd& residual) const {
    return prior_ ? prior_->apply(residual) : residual;
  }

 private:
  const AddedMassRelaxation* prior_ = nullptr;
};

// x + omega (x~ - x), omega fixed.
class ConstantRelaxation : public Acceleration {
 public:
  explicit ConstantRelaxation(double omega) : omega_(omega) {}
  void begin_window() override {}
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& answer) override;

 private:
  double omega_;
};

// Aitken's dynamic relaxation (Irons & Tuck 1969; Kuettler & Wall 2008): omega from the last two
// residuals, restarting from the initial omega each window.
class AitkenRelaxation : public Acceleration {
 public:
  explicit AitkenRelaxation(double initial_omega) : initial_(initial_omega) {}
  void begin_window() override { previous_residual_.resize(0); }
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& answer) override;
  double omega() const { return omega_; }

 private:
  double initial_, omega_ = 0.0;
  Eigen::VectorXd previous_residual_;
};

// Interface quasi-Newton with an inverse Jacobian from a least-squares model (IQN-ILS, Degroote,
// Bathe & Vierendeels 2009): the residual differences V and answer differences W of this window
// and of up to `reuse_windows` earlier ones give x = x~ + W alpha with alpha = argmin |V alpha + r|.
// Columns that are nearly dependent on newer ones are dropped (a QR filter). With an added-mass model the part
// of the residual that the differences do not explain gets its step W r_perp instead of r_perp:
// x_next = x + (W - V) alpha + W_am (r + V alpha).
class IqnIls : public Acceleration {
 public:
  IqnIls(double initial_omega, int reuse_windows) : initial_(initial_omega), reuse_(reuse_windows) {}
  void begin_window() override;
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& answer) override;
  void restart() override {
    windows_.clear();
    begin_window();
  }

 private:
  struct Differences {
    std::vector<Eigen::VectorXd> residual, answer;  // newest last
  };
  double initial_;
  int reuse_;
  std::deque<Differences> windows_;  // the current window last
  Eigen::VectorXd last_residual_, last_answer_;
};

std::unique_ptr<Acceleration> make_acceleration(const ImplicitSettings& settings);

}  // namespace mpsfem::coupler
