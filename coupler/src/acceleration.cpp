#include "acceleration.hpp"

#include <Eigen/Dense>

namespace mpsfem::coupler {

using Eigen::VectorXd;

VectorXd ConstantRelaxation::next(const VectorXd& x, const VectorXd& answer) { return x + omega_ * stabilised(answer - x); }

VectorXd AitkenRelaxation::next(const VectorXd& x, const VectorXd& answer) {
  const VectorXd residual = answer - x;
  if (previous_residual_.size() == 0) {
    omega_ = initial_;
  } else {
    const VectorXd change = residual - previous_residual_;
    const double squared = change.squaredNorm();
    if (squared > 0.0) omega_ = -omega_ * previous_residual_.dot(change) / squared;
  }
  previous_residual_ = residual;
  return x + omega_ * stabilised(residual);
}

void IqnIls::begin_window() {
  windows_.push_back({});
  while (static_cast<int>(windows_.size()) > reuse_ + 1) windows_.pop_front();
  last_residual_.resize(0);
}

VectorXd IqnIls::next(const VectorXd& x, const VectorXd& answer) {
  const VectorXd residual = answer - x;
  if (last_residual_.size() != 0) {
    windows_.back().residual.push_back(residual - last_residual_);
    windows_.back().answer.push_back(answer - last_answer_);
  }
  last_residual_ = residual, last_answer_ = answer;
  std::size_t columns = 0;
  for (const Differences& w : windows_) columns += w.residual.size();
  if (columns == 0) return x + initial_ * stabilised(residual);

  // Orthogonalise the columns newest first (modified Gram-Schmidt) and drop a column whose part
  // not explained by newer ones is below kFilter of its length: nearly dependent columns would
  // amplify the noise of the fluid's pressures into the update.
  constexpr double kFilter = 1e-3;
  std::vector<VectorXd> q;
  std::vector<const VectorXd*> kept_answers, kept_residuals;
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(columns), static_cast<Eigen::Index>(columns));
  for (auto w = windows_.rbegin(); w != windows_.rend(); ++w)
    for (std::size_t j = w->residual.size(); j-- > 0;) {
      VectorXd v = w->residual[j];
      const double length = v.norm();
      const auto k = static_cast<Eigen::Index>(q.size());
      for (Eigen::Index i = 0; i < k; ++i) {
        R(i, k) = q[static_cast<std::size_t>(i)].dot(v);
        v -= R(i, k) * q[static_cast<std::size_t>(i)];
      }
      if (!(v.norm() > kFilter * length)) continue;
      R(k, k) = v.norm();
      q.push_back(v / R(k, k));
      kept_answers.push_back(&w->answer[j]);
      kept_residuals.push_back(&w->residual[j]);
    }
  if (q.empty()) return x + initial_ * stabilised(residual);
  const auto kept = static_cast<Eigen::Index>(q.size());
  VectorXd rhs(kept);
  for (Eigen::Index i = 0; i < kept; ++i) rhs(i) = -q[static_cast<std::size_t>(i)].dot(residual);
  const VectorXd alpha = R.topLeftCorner(kept, kept).triangularView<Eigen::Upper>().solve(rhs);
  VectorXd out = answer;
  for (Eigen::Index i = 0; i < kept; ++i) out += alpha(i) * *kept_answers[static_cast<std::size_t>(i)];
  if (!stabilising()) return out;
  // x~ + W alpha = x + (W - V) alpha + (r + V alpha): the unexplained part r + V alpha gets W_am.
  VectorXd unexplained = residual;
  for (Eigen::Index i = 0; i < kept; ++i) unexplained += alpha(i) * *kept_residuals[static_cast<std::size_t>(i)];
  return out - unexplained + stabilised(unexplained);
}

std::unique_ptr<Acceleration> make_acceleration(const ImplicitSettings& s) {
  switch (s.acceleration) {
    case AccelerationKind::Constant: return std::make_unique<ConstantRelaxation>(s.relaxation);
    case AccelerationKind::Aitken: return std::make_unique<AitkenRelaxation>(s.relaxation);
    case AccelerationKind::IqnIls: return std::make_unique<IqnIls>(s.relaxation, static_cast<int>(s.reuse_windows));
  }
  return nullptr;
}

}  // namespace mpsfem::coupler
