#include <gtest/gtest.h>

#include <random>

#include "particle_groups.hpp"

using namespace mpsfem::coupler;

namespace {

// A plate 1 m long, 0.03 m thick, centre line at y = 1: 11 nodes, wall particles on
// both faces every 0.01 m and a dummy row inside.
struct Plate {
  InterfacePoints points;
  StructureNodes nodes;
  Plate() {
    for (int a = 0; a <= 10; ++a) nodes.position.emplace_back(0.1 * a, 1.0), nodes.body.push_back(0);
    for (int i = 0; i <= 100; ++i) {
      const double x = 0.01 * i;
      for (auto [y, ny, area] : {std::tuple{0.985, -1.0, 0.01}, std::tuple{1.015, 1.0, 0.01}, std::tuple{1.0, 0.0, 0.0}}) {
        points.position.emplace_back(x, y);
        points.normal.emplace_back(0.0, ny);
        points.area.push_back(area);
        points.body.push_back(0);
      }
    }
  }
};

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

TEST(ParticleGroups, PointsJoinTheNearestNodeAlongTheBeam) {
  Plate plate;
  ParticleGroups groups(plate.points, plate.nodes);
  for (std::size_t j = 0; j < plate.points.size(); ++j) {
    const double x = plate.points.position[j].x();
    const double distance = std::abs(x - 0.1 * groups.node_of(j));
    EXPECT_LE(distance, 0.05 + 1e-9) << "x = " << x;  // a point midway may join either node
    if (std::abs(std::fmod(x, 0.1) - 0.05) > 1e-9) {
      EXPECT_LT(distance, 0.05) << "x = " << x;
    }
  }
}

TEST(ParticleGroups, PointsNeverJoinAnotherBody) {
  Plate plate;
  plate.nodes.position.emplace_back(0.0, 0.985);  // a node of body 1 right on top of body 0's points
  plate.nodes.body.push_back(1);
  ParticleGroups groups(plate.points, plate.nodes);
  for (std::size_t j = 0; j < plate.points.size(); ++j) EXPECT_LT(groups.node_of(j), 11);
}

TEST(ParticleGroups, TotalForceAndMomentAreConservedToRoundOff) {
  Plate plate;
  ParticleGroups groups(plate.points, plate.nodes);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  NodalField displacement(11, 3), velocity = NodalField::Zero(11, 3);
  for (int a = 0; a < 11; ++a) displacement.row(a) << 0.01 * noise(rng), 0.05 * noise(rng), 0.2 * noise(rng);
  const PointMotion where = groups.motion(displacement, velocity);
  std::vector<double> pressure(plate.points.size());
  for (double& p : pressure) p = 1e4 * noise(rng);

  const NodalField loads = groups.loads(pressure, where, displacement);
  Vec2 force_points = Vec2::Zero(), force_nodes = Vec2::Zero();
  double moment_points = 0.0, moment_nodes = 0.0;  // about the origin
  for (std::size_t j = 0; j < plate.points.size(); ++j) {
    const Vec2 f = -pressure[j] * plate.points.area[j] * where.normal[j];
    force_points += f;
    moment_points += cross(where.position[j], f);
  }
  for (int a = 0; a < 11; ++a) {
    const Vec2 f(loads(a, 0), loads(a, 1));
    const Vec2 node = plate.nodes.position[a] + Vec2(displacement(a, 0), displacement(a, 1));
    force_nodes += f;
    moment_nodes += cross(node, f) + loads(a, 2);
  }
  const double scale = 1e4 * 0.01 * 101;
  EXPECT_NEAR((force_nodes - force_points).norm(), 0.0, 1e-12 * scale);
  EXPECT_NEAR(moment_nodes - moment_points, 0.0, 1e-12 * scale);
}

TEST(ParticleGroups, UniformPressureOnTheUndersideLiftsEachNodeByItsShare) {
  Plate plate;
  ParticleGroups groups(plate.points, plate.nodes);
  const NodalField zero = NodalField::Zero(11, 3);
  std::vector<double> pressure(plate.points.size(), 0.0);
  for (std::size_t j = 0; j < plate.points.size(); ++j)
    if (plate.points.normal[j].y() < 0) pressure[j] = 1000.0;  // 1 kPa under the plate
  const NodalField loads = groups.loads(pressure, groups.motion(zero, zero), zero);
  EXPECT_NEAR(loads.col(1).sum(), 1000.0 * 0.01 * 101, 1e-9);  // upward: -p A n with n = (0, -1)
  EXPECT_NEAR(loads(5, 1), 1000.0 * 0.01 * 10, 1e-9);            // an inner node carries 10 points
  EXPECT_NEAR(loads.col(0).cwiseAbs().sum(), 0.0, 1e-12);
}

TEST(ParticleGroups, GroupsMoveRigidlyWithTheirNode) {
  Plate plate;
  ParticleGroups groups(plate.points, plate.nodes);
  NodalField displacement = NodalField::Zero(11, 3), velocity = NodalField::Zero(11, 3);
  displacement.row(3) << 0.01, -0.02, 0.3;
  velocity.row(3) << 0.5, 0.25, 2.0;
  const PointMotion now = groups.motion(displacement, velocity);
  // Velocity is the time derivative of position: compare with a central difference.
  const double h = 1e-6;
  const PointMotion ahead = groups.motion(displacement + h * velocity, velocity);
  const PointMotion behind = groups.motion(displacement - h * velocity, velocity);
  for (std::size_t j = 0; j < plate.points.size(); ++j) {
    const Vec2 rate = (ahead.position[j] - behind.position[j]) / (2 * h);
    EXPECT_NEAR((rate - now.velocity[j]).norm(), 0.0, 1e-6) << j;
    // Distances inside a group are kept.
    if (groups.node_of(j) == 3) {
      const Vec2 node = plate.nodes.position[3] + Vec2(0.01, -0.02);
      EXPECT_NEAR((now.position[j] - node).norm(), (plate.points.position[j] - plate.nodes.position[3]).norm(), 1e-12);
      EXPECT_NEAR(now.normal[j].norm(), plate.points.normal[j].norm(), 1e-12);
    }
  }
}
