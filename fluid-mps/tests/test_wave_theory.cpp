// Piston wavemaker theory against the reference values in
// cases/reference/wavemaker/wavemaker_reference_values.txt (closed-form Biesel transfer function,
// Madsen 1971 second-order stroke correction and Stokes second-order elevation, evaluated
// independently for five (T, d, H)). The table gives 5-6 significant digits.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "mpsfem/fluid/wave_theory.hpp"

namespace mpsfem::fluid {
namespace {

struct Row {
  double T, d, H, L, kd, height_per_stroke, stroke, a2, eta2;
};

std::vector<Row> reference_rows() {
  const std::string file = std::string(MPSFEM_WAVEMAKER_DATA) + "/wavemaker_reference_values.txt";
  std::ifstream in(file);
  if (!in) ADD_FAILURE() << "cannot read the reference data " << file;
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    Row r{};
    double ursell;
    words >> r.T >> r.d >> r.H >> r.L >> r.kd >> r.height_per_stroke >> r.stroke >> r.a2 >> r.eta2 >> ursell;
    rows.push_back(r);
  }
  return rows;
}

// Relative agreement allowed by the table's rounding (it prints 5-6 digits; A2 as 1e-6 m).
void expect_close(double value, double reference, double absolute, const char* what, double T, double d) {
  EXPECT_NEAR(value, reference, std::max(absolute, 2e-5 * std::abs(reference))) << what << " at T = " << T << ", d = " << d;
}

TEST(WaveTheory, MatchesTheReferenceTable) {
  const std::vector<Row> rows = reference_rows();
  ASSERT_EQ(rows.size(), 5u);
  for (const Row& r : rows) {
    const PistonMotion piston = piston_motion({r.T, r.d, r.H});
    expect_close(2.0 * std::numbers::pi / piston.wavenumber, r.L, 1e-5, "wavelength", r.T, r.d);
    expect_close(piston.wavenumber * r.d, r.kd, 1e-5, "kd", r.T, r.d);
    expect_close(biesel_height_per_stroke(piston.wavenumber * r.d), r.height_per_stroke, 1e-6, "H/S", r.T, r.d);
    expect_close(piston.stroke, r.stroke, 1e-6, "stroke", r.T, r.d);
    expect_close(piston.second_harmonic, r.a2, 1e-6, "A2", r.T, r.d);
    expect_close(stokes_second_harmonic(r.H, piston.wavenumber * r.d, piston.wavenumber), r.eta2, 1e-6, "eta2", r.T, r.d);
  }
}

TEST(WaveTheory, PistonStartsAtRestAndItsVelocityIsTheDerivative) {
  const PistonMotion piston = piston_motion({1.2, 1.05, 0.15});
  EXPECT_EQ(piston.position(0.0, 2.4, true), 0.0);
  EXPECT_EQ(piston.velocity(0.0, 2.4, true), 0.0);
  for (double t : {0.3, 1.7, 2.39, 2.41, 5.0}) {
    const double h = 1e-6;
    const double rate = (piston.position(t + h, 2.4, true) - piston.position(t - h, 2.4, true)) / (2 * h);
    EXPECT_NEAR(piston.velocity(t, 2.4, true), rate, 1e-6) << "t = " << t;
  }
}

}  // namespace
}  // namespace mpsfem::fluid
