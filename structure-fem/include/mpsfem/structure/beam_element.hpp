// One 2D frame element: two nodes with dofs (u, v, theta) each, axial bar plus
// Euler-Bernoulli bending (cubic Hermite), per unit depth.
#pragma once

#include <Eigen/Dense>

namespace mpsfem::structure {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Cross-section stiffness and inertia per unit depth.
struct BeamSection {
  double EA = 0.0;   // axial stiffness [N/m * m]
  double EI = 0.0;   // bending stiffness [N m^2 / m]
  double rhoA = 0.0; // mass per unit length [kg/m / m]
};

// Reference (undeformed) geometry of an element.
struct ElementGeometry {
  Eigen::Vector2d start;
  Eigen::Vector2d end;
  double length() const { return (end - start).norm(); }
};

// Linear stiffness and consistent mass in the global frame of the reference geometry.
Matrix6 linear_stiffness(const BeamSection& section, const ElementGeometry& geometry);
Matrix6 consistent_mass(const BeamSection& section, const ElementGeometry& geometry);

// Consistent mass of a line density `density` [kg/m per m depth] that moves with the
// translation component `projection` (2 x 2, symmetric, global frame) of the element's
// displacement field (linear axial, cubic Hermite transverse interpolation): the integral
// over the element of N^T density P N. P = n n^T (n the unit normal) gives the transverse
// part of consistent_mass, P = I all of it.
Matrix6 projected_mass(double density, const Eigen::Matrix2d& projection, const ElementGeometry& geometry);

// Corotational response at global displacements `d` = (u1, v1, theta1, u2, v2, theta2):
// the rigid rotation of the chord is taken out and the remaining small local
// deformation (stretch, two end rotations) sees the linear local element.
struct CorotationalResponse {
  Vector6 internal_force;
  Matrix6 tangent;
  double strain_energy = 0.0;
};
CorotationalResponse corotational_response(const BeamSection& section, const ElementGeometry& geometry,
                                           const Vector6& d);

// Stiffness-proportional (alpha2) Rayleigh damping of a corotational element acts on the rates
// of its local deformations e = (stretch, theta1, theta2) alone, through the local linear
// element's stiffness D on e: force = B^T alpha2 D edot, B(d) = de / dd. A rigid motion
// (translation, or rotation at any angle) leaves e unchanged and is not damped.
//
// At a state (d, v, a): e, its rate B v and its second rate B a + (dB/dt) v.
struct CorotationalDeformation {
  Eigen::Vector3d deformation, rate, acceleration;
};
CorotationalDeformation corotational_deformation(const ElementGeometry& geometry, const Vector6& d, const Vector6& v,
                                                 const Vector6& a);
// The damping force at d for the rates edot = rate * e(d) + offset (a time step's Newmark rates
// of e, a1 e(d) - a1 e_n - a4 edot_n - a5 eddot_n, vanish for a rigid increment from d_n; rate 0 and
// offset B v give the rates at a state), and its derivative in d at fixed offset:
// rate B^T alpha2 D B + the variation of B^T at fixed local forces (symmetric).
// At d = 0, force = alpha2 linear_stiffness v for the rates at a state.
struct CorotationalDamping {
  Vector6 force;
  Matrix6 tangent;
};
CorotationalDamping corotational_damping(const BeamSection& section, const ElementGeometry& geometry,
                                         const Vector6& d, const Eigen::Vector3d& offset, double rate, double alpha2);

}  // namespace mpsfem::structure
