// Natural frequencies against Euler-Bernoulli theory and their convergence order.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "beam_fixtures.hpp"
#include "mpsfem/structure/modal.hpp"
#include "mpsfem/structure/system.hpp"

namespace mpsfem::structure {
namespace {

using testing::strip;

// Roots beta_n L of the characteristic equations: cos(bL) cosh(bL) = -1 (cantilever),
// cos(bL) cosh(bL) = 1 (clamped-clamped).
constexpr std::array<double, 3> kCantileverRoots = {1.8751040687, 4.6940911330, 7.8547574382};
constexpr std::array<double, 3> kClampedRoots = {4.7300407449, 7.8532046241, 10.9956078380};

struct Case {
  Support end;
  std::array<double, 3> roots;
};

std::array<double, 3> relative_errors(int elements, const Case& c) {
  const BeamModel model({strip(elements, Support::Clamped, c.end)});
  const BeamSystem system(model);
  const Modes modes = natural_modes(system.stiffness(), system.mass(), 3);
  const BeamSection s = model.elements.front().section;
  std::array<double, 3> errors{};
  for (int i = 0; i < 3; ++i) {
    const double exact = c.roots[i] * c.roots[i] * std::sqrt(s.EI / s.rhoA);  // L = 1
    errors[i] = modes.omega[i] / exact - 1.0;
  }
  return errors;
}

class StructureModal : public ::testing::TestWithParam<Case> {};

TEST_P(StructureModal, FirstThreeFrequenciesWithin1PercentAt20Elements) {
  for (double error : relative_errors(20, GetParam())) EXPECT_LT(std::abs(error), 0.01);
}

TEST_P(StructureModal, FrequencyErrorConvergesAtFourthOrder) {
  // Cubic Hermite with consistent mass: eigenvalue error O(h^4), from above (Rayleigh-Ritz).
  // 8 -> 16 elements: past the pre-asymptotic range of mode 3 (order 3.2 from 4 -> 8 when
  // clamped-clamped), before round-off (the cantilever's mode 1 error is ~1e-8 at 32).
  const std::array<double, 3> coarse = relative_errors(8, GetParam());
  const std::array<double, 3> fine = relative_errors(16, GetParam());
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(coarse[i], 0.0);
    EXPECT_GT(fine[i], 0.0);
    const double order = std::log2(coarse[i] / fine[i]);
    RecordProperty("order_mode" + std::to_string(i + 1), testing::figure(order));
    EXPECT_GT(order, 3.8) << "mode " << i + 1;
    EXPECT_LT(order, 4.2) << "mode " << i + 1;
  }
}

INSTANTIATE_TEST_SUITE_P(Supports, StructureModal,
                         ::testing::Values(Case{Support::Free, kCantileverRoots}, Case{Support::Clamped, kClampedRoots}),
                         [](const auto& info) { return info.param.end == Support::Free ? "Cantilever" : "ClampedClamped"; });

}  // namespace
}  // namespace mpsfem::structure
