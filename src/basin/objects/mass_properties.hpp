// basin/objects/mass_properties.hpp — volume, mass, centre of mass and inertia of meshes.
//
// For a closed, outward-wound triangle mesh of uniform density ρ, the divergence theorem
// turns the volume integrals ∫ dV, ∫ x dV, ∫ x xᵀ dV into sums over triangles (the
// polyhedral mass properties of Mirtich 1996 in the form given by Eberly, "Polyhedral
// Mass Properties (Revisited)"). Meshes made of several closed shells (including voids,
// whose triangles face into the void) are handled as the signed sum of their shells, so
// a hollow vessel's walls get their true volume; where two shells overlap (a handle end
// buried in a wall) the overlap is counted twice.
//
// Conventions
//   * inertia is the 3 × 3 inertia tensor about the centre of mass, in the mesh's frame,
//     in kg·m²: I = ∫ ρ (|x|² 1 − x xᵀ) dV with x measured from the centre of mass — the
//     matrix ODE's dMass and most simulators take (off-diagonal entries are −∫ρ x_i x_j).
//   * The sums are evaluated about the mesh's bounding-box centre to limit cancellation.
//
// A thin-shell model is provided for surfaces that do not enclose a volume (an open scan):
// the surface is treated as a sheet of uniform thickness, mass ρ · area · thickness
// spread over the triangles (exact for flat triangles, to first order in the thickness).
#pragma once

#include <Eigen/Core>

#include "basin/cloud/mesh.hpp"
#include "basin/objects/object.hpp"

namespace basin::objects {

struct MassProperties {
  double volume = 0.0;                                      ///< m³ (signed: > 0 for an outward mesh)
  double mass = 0.0;                                        ///< kg
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();  ///< m, mesh frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();         ///< kg·m², about the centre of mass

  /// The combined body of two: masses add, inertias are moved to the joint centre of mass
  /// by the parallel-axis theorem.
  MassProperties& operator+=(const MassProperties& other);
};

/// Solid of uniform `density` (kg/m³) enclosed by a closed mesh (divergence theorem).
/// Throws std::invalid_argument for a non-positive density. A mesh enclosing no volume
/// gives zeros (centre of mass at the origin).
MassProperties solid_mass_properties(const cloud::TriangleMesh& mesh, double density);

/// Thin shell of `density` and `thickness` (m) over the mesh's surface.
MassProperties shell_mass_properties(const cloud::TriangleMesh& mesh, double density, double thickness);

/// The signed volume alone (m³).
double signed_volume(const cloud::TriangleMesh& mesh);

/// Sets the object's mass_kg, material_volume_m3, centre_of_mass and inertia from `mass`, and
/// its bounds_min/bounds_max from its mesh (what every builder of an Object ends with).
void apply_mass_and_bounds(Object& object, const MassProperties& mass);

}  // namespace basin::objects
