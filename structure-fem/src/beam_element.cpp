#include "mpsfem/structure/beam_element.hpp"

#include <cmath>
#include <numbers>

namespace mpsfem::structure {

namespace {

// Rotates local element dofs (axial, transverse, theta) to the global frame.
Matrix6 local_to_global(const ElementGeometry& geometry) {
  const Eigen::Vector2d axis = (geometry.end - geometry.start) / geometry.length();
  Eigen::Matrix3d node_rotation;
  node_rotation << axis.x(), axis.y(), 0.0, -axis.y(), axis.x(), 0.0, 0.0, 0.0, 1.0;
  Matrix6 T = Matrix6::Zero();
  T.topLeftCorner<3, 3>() = node_rotation;
  T.bottomRightCorner<3, 3>() = node_rotation;
  return T;
}

Matrix6 local_stiffness(const BeamSection& s, double L) {
  const double a = s.EA / L, b = s.EI / (L * L * L);
  Matrix6 k;
  k << a, 0, 0, -a, 0, 0,
       0, 12 * b, 6 * L * b, 0, -12 * b, 6 * L * b,
       0, 6 * L * b, 4 * L * L * b, 0, -6 * L * b, 2 * L * L * b,
      -a, 0, 0, a, 0, 0,
       0, -12 * b, -6 * L * b, 0, 12 * b, -6 * L * b,
       0, 6 * L * b, 2 * L * L * b, 0, -6 * L * b, 4 * L * L * b;
  return k;
}

Matrix6 local_mass(const BeamSection& s, double L) {
  const double a = s.rhoA * L / 6.0, b = s.rhoA * L / 420.0;
  Matrix6 m;
  m << 2 * a, 0, 0, a, 0, 0,
       0, 156 * b, 22 * L * b, 0, 54 * b, -13 * L * b,
       0, 22 * L * b, 4 * L * L * b, 0, 13 * L * b, -3 * L * L * b,
       a, 0, 0, 2 * a, 0, 0,
       0, 54 * b, 13 * L * b, 0, 156 * b, -22 * L * b,
       0, -13 * L * b, -3 * L * L * b, 0, -22 * L * b, 4 * L * L * b;
  return m;
}

// Angle wrapped to (-pi, pi]: local rotations are small, total rotations need not be.
double wrapped(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

}  // namespace

Matrix6 linear_stiffness(const BeamSection& section, const ElementGeometry& geometry) {
  const Matrix6 T = local_to_global(geometry);
  return T.transpose() * local_stiffness(section, geometry.length()) * T;
}

Matrix6 consistent_mass(const BeamSection& section, const ElementGeometry& geometry) {
  const Matrix6 T = local_to_global(geometry);
  return T.transpose() * local_mass(section, geometry.length()) * T;
}

Matrix6 projected_mass(double density, const Eigen::Matrix2d& projection, const ElementGeometry& geometry) {
  const Matrix6 T = local_to_global(geometry);
  const Eigen::Matrix2d R = T.topLeftCorner<2, 2>();  // global -> local translations
  const Eigen::Matrix2d P = R * projection * R.transpose();
  const double L = geometry.length();
  // 4-point Gauss-Legendre on [0, 1]: exact for the degree-6 products of cubic Hermite functions.
  const double r1 = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double r2 = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
  const double w1 = (18.0 + std::sqrt(30.0)) / 36.0, w2 = (18.0 - std::sqrt(30.0)) / 36.0;
  const double points[4] = {-r2, -r1, r1, r2}, weights[4] = {w2, w1, w1, w2};
  Matrix6 local = Matrix6::Zero();
  for (int g = 0; g < 4; ++g) {
    const double x = 0.5 * (1.0 + points[g]);
    Eigen::Matrix<double, 2, 6> N = Eigen::Matrix<double, 2, 6>::Zero();
    N(0, 0) = 1.0 - x;
    N(0, 3) = x;
    N(1, 1) = 1.0 - 3 * x * x + 2 * x * x * x;
    N(1, 2) = L * (x - 2 * x * x + x * x * x);
    N(1, 4) = 3 * x * x - 2 * x * x * x;
    N(1, 5) = L * (x * x * x - x * x);
    local += (0.5 * weights[g] * L * density) * (N.transpose() * P * N);
  }
  return T.transpose() * local * T;
}

namespace {

// The corotational element's kinematics at global displacements d: the chord (length L,
// direction (c, s)), the local deformations (stretch, end rotations relative to the chord)
// and their variation B = d(stretch, theta1, theta2) / dd.
struct CorotationalFrame {
  double L0, L, c, s, stretch, theta1, theta2;
  Vector6 r, z;  // d(stretch) = r.dd, d(rigid_rotation) = z.dd / L
  Eigen::Matrix<double, 3, 6> B;
};

CorotationalFrame corotational_frame(const ElementGeometry& geometry, const Vector6& d) {
  CorotationalFrame f;
  const Eigen::Vector2d reference_chord = geometry.end - geometry.start;
  f.L0 = reference_chord.norm();
  const Eigen::Vector2d chord = reference_chord + Eigen::Vector2d(d[3] - d[0], d[4] - d[1]);
  f.L = chord.norm();
  f.c = chord.x() / f.L;
  f.s = chord.y() / f.L;

  // Chord rotation relative to the reference chord, from the angle between the two vectors.
  const double rigid_rotation =
      std::atan2(reference_chord.x() * chord.y() - reference_chord.y() * chord.x(), reference_chord.dot(chord));
  // (L^2 - L0^2) / (L + L0) avoids cancellation in L - L0 for tiny stretches.
  f.stretch = (chord.squaredNorm() - f.L0 * f.L0) / (f.L + f.L0);
  f.theta1 = wrapped(d[2] - rigid_rotation);
  f.theta2 = wrapped(d[5] - rigid_rotation);

  f.r << -f.c, -f.s, 0, f.c, f.s, 0;
  f.z << f.s, -f.c, 0, -f.s, f.c, 0;
  f.B.row(0) = f.r.transpose();
  f.B.row(1) = -f.z.transpose() / f.L;
  f.B.row(2) = -f.z.transpose() / f.L;
  f.B(1, 2) += 1.0;
  f.B(2, 5) += 1.0;
  return f;
}

// The local linear element's stiffness on (stretch, theta1, theta2).
Eigen::Matrix3d local_deformation_stiffness(const BeamSection& section, double L0) {
  const double axial = section.EA / L0, bending = section.EI / L0;
  Eigen::Matrix3d k;
  k << axial, 0, 0, 0, 4 * bending, 2 * bending, 0, 2 * bending, 4 * bending;
  return k;
}

}  // namespace

CorotationalResponse corotational_response(const BeamSection& section, const ElementGeometry& geometry,
                                           const Vector6& d) {
  const CorotationalFrame f = corotational_frame(geometry, d);
  const double axial = section.EA / f.L0;
  const double bending = section.EI / f.L0;
  const double N = axial * f.stretch;
  const double M1 = bending * (4 * f.theta1 + 2 * f.theta2);
  const double M2 = bending * (2 * f.theta1 + 4 * f.theta2);
  const Eigen::Matrix3d local_tangent = local_deformation_stiffness(section, f.L0);
  const double L = f.L;

  CorotationalResponse out;
  out.internal_force = f.B.transpose() * Eigen::Vector3d(N, M1, M2);
  // Material part plus the geometric part from the variation of r, z and 1/L.
  out.tangent = f.B.transpose() * local_tangent * f.B + (N / L) * f.z * f.z.transpose() +
                ((M1 + M2) / (L * L)) * (f.r * f.z.transpose() + f.z * f.r.transpose());
  out.strain_energy = 0.5 * N * f.stretch + 0.5 * (M1 * f.theta1 + M2 * f.theta2);
  return out;
}

CorotationalDeformation corotational_deformation(const ElementGeometry& geometry, const Vector6& d, const Vector6& v,
                                                 const Vector6& a) {
  const CorotationalFrame f = corotational_frame(geometry, d);
  // d(B v)/dd at fixed v: the stretch direction turns with the chord; the chord's rate of
  // rotation z.v / L turns with the chord and changes with its length.
  const double L = f.L, rv = f.r.dot(v), zv = f.z.dot(v);
  Eigen::Matrix<double, 3, 6> H;
  H.row(0) = (zv / L) * f.z.transpose();
  H.row(1) = (rv * f.z.transpose() + zv * f.r.transpose()) / (L * L);
  H.row(2) = H.row(1);
  CorotationalDeformation out;
  out.deformation = {f.stretch, f.theta1, f.theta2};
  out.rate = f.B * v;
  out.acceleration = f.B * a + H * v;
  return out;
}

CorotationalDamping corotational_damping(const BeamSection& section, const ElementGeometry& geometry,
                                         const Vector6& d, const Eigen::Vector3d& offset, double rate, double alpha2) {
  const CorotationalFrame f = corotational_frame(geometry, d);
  const Eigen::Matrix3d damping = alpha2 * local_deformation_stiffness(section, f.L0);
  const Eigen::Vector3d stress = damping * (rate * Eigen::Vector3d(f.stretch, f.theta1, f.theta2) + offset);
  const double L = f.L;
  CorotationalDamping out;
  out.force = f.B.transpose() * stress;
  // rate * B^T alpha2 D B plus the variation of B^T at fixed local stress (as in corotational_response).
  out.tangent = rate * (f.B.transpose() * damping * f.B) + (stress[0] / L) * f.z * f.z.transpose() +
                ((stress[1] + stress[2]) / (L * L)) * (f.r * f.z.transpose() + f.z * f.r.transpose());
  return out;
}

}  // namespace mpsfem::structure
