// The gauges of [[probes]]: the surge-front gauge follows what runs along the floor and ignores spray above it
// and wall particles; the case file's "front" probe reads its floor height (default 0).
#include "mpsfem/fluid/probes.hpp"
#include "mpsfem/fluid/scene.hpp"

#include <gtest/gtest.h>

namespace mpsfem::fluid {
namespace {

constexpr double kSpacing = 0.01;

TEST(FrontProbe, RightmostFluidParticleAlongTheFloor) {
  Particles p;
  for (int k = 0; k < 30; ++k) p.add({(k + 0.5) * kSpacing, 0.5 * kSpacing}, Kind::Fluid);  // a layer to x = 0.3
  p.add({0.6, 0.5 * kSpacing}, Kind::Wall);                                                  // walls do not count
  p.add({0.5, 1.2 * kSpacing}, Kind::Fluid);  // spray more than a spacing above the floor
  const Probe floor{"front", Probe::Type::Front, {0.0, 0.0}};
  EXPECT_DOUBLE_EQ(measure(floor, p, kSpacing, 2.1 * kSpacing), 0.30);
  // Along a raised floor at y = 0.007 only the spray particle lies within a spacing above it.
  const Probe raised{"front", Probe::Type::Front, {0.0, 0.007}};
  EXPECT_DOUBLE_EQ(measure(raised, p, kSpacing, 2.1 * kSpacing), 0.5 + 0.5 * kSpacing);
  const Probe above{"front", Probe::Type::Front, {0.0, 0.5}};
  EXPECT_EQ(measure(above, p, kSpacing, 2.1 * kSpacing), 0.0);  // nothing there: 0
}

TEST(FrontProbe, ReadFromTheCaseFile) {
  auto file = cases::CaseFile::parse(R"(
[fluid]
solver = "mps"
spacing = 0.01
[tank]
width = 0.3
height = 0.3
[[water.blocks]]
x = [0.0, 0.1]
y = [0.0, 0.1]
[[probes]]
name = "front"
type = "front"
[[probes]]
name = "step_front"
type = "front"
floor = 0.05
[time]
end = 0.1
dt = 1e-3
)", "front.toml");
  const Scene scene = read_scene(file);
  ASSERT_EQ(scene.probes.size(), 2u);
  EXPECT_EQ(scene.probes[0].type, Probe::Type::Front);
  EXPECT_EQ(scene.probes[0].at.y(), 0.0);
  EXPECT_EQ(scene.probes[1].at.y(), 0.05);
}

}  // namespace
}  // namespace mpsfem::fluid
