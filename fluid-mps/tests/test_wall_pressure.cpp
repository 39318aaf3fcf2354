// Issue 29, criterion 1: the pressure that the walls carry. A closed tank whose water feels gravity tilted by a
// horizontal acceleration a (the tank accelerating to the right at a, seen from the tank): at rest the surface
// slopes by a/g and the pressure is p = rho (g h + a x), h the depth below the still level at the tank's centre
// and x the distance to the left of the centre. The water starts at that slope (on the lattice, each column to
// its own height), so what it does in 1.5 s is settle, not slosh. Every wall particle three spacings or more
// below the surface must carry the time-mean of that pressure within 2% over the last 0.5 s, and its raw
// (unfiltered, every step) pressure must scatter by at most 5% of its mean.
#include "mpsfem/fluid/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

namespace mpsfem::fluid {
namespace {

constexpr double kSpacing = 0.01, kWidth = 0.2, kDepth = 0.15, kGravity = 9.81, kAcceleration = 0.2 * kGravity,
                 kRho = 1000.0, kEnd = 1.5, kWindow = 0.5;

const char* kCase = R"(
[fluid]
solver = "mps"
spacing = 0.01
gravity = [-1.962, -9.81]
[tank]
width = 0.2
height = 0.3
[time]
end = 1.5
dt = 2e-4
)";

double exact_pressure(const Vec2& at) {
  return kRho * (kGravity * (kDepth - at.y()) + kAcceleration * (0.5 * kWidth - at.x()));
}

struct Sensor {
  Vec2 at;
  std::vector<double> pressure;  // every step of the window
};

std::map<std::int64_t, Sensor> run_tank() {
  auto file = cases::CaseFile::parse(kCase, "tilted_tank.toml");
  const Scene scene = read_scene(file);
  Particles particles = build_particles(scene);
  const int columns = static_cast<int>(std::lround(kWidth / kSpacing));
  for (int i = 0; i < columns; ++i) {
    const double x = (i + 0.5) * kSpacing;
    const double level = kDepth + kAcceleration / kGravity * (0.5 * kWidth - x);
    for (int j = 0; (j + 0.5) * kSpacing < level; ++j) particles.add({x, (j + 0.5) * kSpacing}, Kind::Fluid);
  }
  Simulation sim(scene.fluid, std::move(particles));
  std::map<std::int64_t, Sensor> sensors;
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::Wall && exact_pressure(p.position[i]) >= 3.0 * kRho * kGravity * kSpacing)
      sensors[p.id[i]].at = p.position[i];
  while (sim.time() < kEnd - 1e-12) {
    sim.step(scene.fluid.time.dt);
    if (sim.time() <= kEnd - kWindow) continue;
    for (std::size_t i = 0; i < p.size(); ++i) {
      auto found = sensors.find(p.id[i]);
      if (found == sensors.end()) continue;
      found->second.pressure.push_back(p.pressure[i]);
    }
  }
  return sensors;
}

double average(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

// The mean square distance of the values from their mean.
double variance(const std::vector<double>& values) {
  const double m = average(values);
  double sum = 0.0;
  for (double v : values) sum += (v - m) * (v - m);
  return sum / static_cast<double>(values.size());
}

// Not asserted, a diagnosis of what the scatter is made of: the part all sensors share (each step's mean over them),
// how much of that alternates from one step to the next, and each sensor's own part
// (docs/notes/2026-12-25-wall-pressure-scatter.md).
void report_common_mode(const std::map<std::int64_t, Sensor>& sensors) {
  std::size_t steps = sensors.begin()->second.pressure.size();  // wall particles stay: all sample every step
  for (const auto& [id, s] : sensors) steps = std::min(steps, s.pressure.size());
  std::vector<double> common(steps, 0.0);
  for (const auto& [id, s] : sensors)
    for (std::size_t k = 0; k < steps; ++k) common[k] += s.pressure[k] / sensors.size();
  double own = 0.0, alternation = 0.0;  // own: the mean over sensors of the variance of their distance from it
  std::vector<double> apart(steps);
  for (const auto& [id, s] : sensors) {
    for (std::size_t k = 0; k < steps; ++k) apart[k] = s.pressure[k] - common[k];
    own += variance(apart) / sensors.size();
  }
  for (std::size_t k = 1; k < steps; ++k) alternation += (common[k] - common[k - 1]) * (common[k] - common[k - 1]);
  std::printf("tilted tank: the sensors' common mode scatters by %.1f Pa (%.1f Pa from one step to the next, over "
              "sqrt 2), each sensor's own part by %.1f Pa\n", std::sqrt(variance(common)),
              std::sqrt(alternation / (2.0 * (steps - 1))), std::sqrt(own));
}

TEST(WallPressure, Issue29TiltedTankWallsCarryRhoGhPlusRhoAx) {
  const std::map<std::int64_t, Sensor> sensors = run_tank();
  ASSERT_GE(sensors.size(), 40u);  // 13-17 on each side wall, 20 on the bottom
  double worst_mean = 0.0, worst_scatter = 0.0;
  int compared = 0;
  for (const auto& [id, s] : sensors) {
    ASSERT_GT(s.pressure.size(), 2000u) << "wall particle " << id;
    const double mean = average(s.pressure);
    const double scatter = std::sqrt(variance(s.pressure));
    const double exact = exact_pressure(s.at);
    const double error = std::abs(mean / exact - 1.0);
    worst_mean = std::max(worst_mean, error);
    worst_scatter = std::max(worst_scatter, scatter / std::abs(mean));
    EXPECT_LT(error, 0.02) << "wall particle at (" << s.at.x() << ", " << s.at.y() << "): mean " << mean
                           << " Pa against " << exact;
    EXPECT_LT(scatter, 0.05 * std::abs(mean)) << "wall particle at (" << s.at.x() << ", " << s.at.y()
                                              << "): standard deviation " << scatter << " Pa, mean " << mean;
    ++compared;
  }
  EXPECT_EQ(compared, static_cast<int>(sensors.size()));
  std::printf("tilted tank: %d wall particles, worst error of the mean %.4f (tolerance 0.02), worst standard "
              "deviation / mean %.4f (tolerance 0.05)\n", compared, worst_mean, worst_scatter);
  report_common_mode(sensors);
}

}  // namespace
}  // namespace mpsfem::fluid
