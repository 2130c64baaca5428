// basin/objects/mesh_builder.hpp — a small toolkit for building closed triangle meshes.
//
// Every builder returns a closed, consistently outward-wound mesh (cloud/mesh.hpp's
// convention: triangle (a, b, c) has its normal (b − a) × (c − a) pointing out of the
// material), so inside and outside are defined and the divergence theorem gives the
// enclosed volume. Units are metres.
//
// Surfaces of revolution
//   A profile is a closed polygon in the half-plane (r, z), r ≥ 0 (r is the distance from
//   the z axis), traversed counter-clockwise when drawn with r to the right and z up, i.e.
//   with the material on its LEFT. `revolve` sweeps it about the z axis in `segments` equal
//   angular steps (φ_j = 2π j / segments from +x towards +y). Profile vertices with r = 0
//   become single pole vertices; profile edges lying on the axis produce no triangles.
//   Because every z-slice of the result is a regular polygon inscribed in the exact circle,
//   the mesh's volume is exactly (N / 2π) sin(2π / N) times the exact solid of revolution's
//   volume (Pappus: 2π · area · centroid radius), for N = segments.
//
// Thin walls
//   `thick_profile` turns a wall's mid-surface line (the "midline", a polyline in (r, z)
//   starting on the axis) into the closed profile of a wall of constant thickness t: the
//   outer curve is the midline offset by t/2 to its right (mitred corners), the inner curve
//   the midline offset by t/2 to its left. The outside of the object must therefore lie to
//   the right of the midline's direction of travel (e.g. a pot's midline runs from the
//   bottom centre outwards, then up the side). If the midline ends off the axis the wall
//   ends in a rounded rim (a half circle of diameter t); if it ends on the axis the vessel
//   is closed and the profile has two loops' worth of surface: the outer skin and the
//   inward-facing skin of the hollow inside (a void; its triangles face into the void).
//   That is the right solid for the wall's MASS; the catalogue gives a sealed body's
//   surface as the outer curve alone (ShellProfile::outer_vertex, closed by the axis),
//   revolved into a solid with no inner skin (object.hpp).
//
// Perforations
//   A `RevolveHole` removes one angular cell of an outer wall edge and the matching cell of
//   the inner wall edge and joins the two openings with four quads: a hole of the cell's
//   size through the wall. Holes are therefore as large as the revolve grid's cells.
//
// Tubes
//   `sweep_tube` sweeps a circle of a given radius along a polyline (handles, bails,
//   spouts). Rings at interior vertices lie in the mitre plane (the exact intersection of
//   the incoming and outgoing cylinders); the frame is parallel-transported, so the tube
//   does not twist. Ends are flat discs or hemispheres. Keep bends gentle relative to the
//   radius (`rounded_polyline` fillets corners) so rings do not cross.
//
// Several closed shells may be appended into one mesh (a handle whose end is buried in a
// wall); each stays closed and outward-wound, and "inside" is then inside any shell.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "basin/cloud/mesh.hpp"
#include "basin/core/pose.hpp"

namespace basin::objects {

/// A polyline or polygon in the (r, z) half-plane.
using Profile = std::vector<Eigen::Vector2d>;
/// A polyline in 3D.
using Polyline = std::vector<Eigen::Vector3d>;

/// A coarse copy of a polyline (Douglas–Peucker): chords within `tol` of it, keeping its end
/// points and the points whose indices `always` lists (negative: from the end). A polyline
/// of one or two points is returned as it is.
Profile simplify(const Profile& polyline, double tol, const std::vector<int>& always = {});
Polyline simplify(const Polyline& polyline, double tol, const std::vector<int>& always = {});

/// One perforation of a revolved wall (see the header comment). `outer_edge` and
/// `inner_edge` index edges of the profile polygon (edge e runs from vertex e to e + 1,
/// cyclically); the inner edge must run opposite to the outer one (its first vertex
/// matches the outer edge's second). `segment` is the angular cell j in [0, segments).
struct RevolveHole {
  int outer_edge = 0;
  int inner_edge = 0;
  int segment = 0;
};

/// Sweeps a closed counter-clockwise (r, z) profile polygon about the z axis.
/// Throws std::invalid_argument for fewer than 3 profile vertices, segments < 3, r < 0,
/// non-finite values, a clockwise polygon, or a hole whose edges are invalid or on the axis.
cloud::TriangleMesh revolve(const Profile& polygon, int segments,
                            const std::vector<RevolveHole>& holes = {});

/// The closed profile of a wall of constant thickness around a midline (see above).
struct ShellProfile {
  Profile polygon;                ///< closed, counter-clockwise, ready for revolve()
  std::vector<int> outer_vertex;  ///< polygon vertex on the outer curve for midline point i
  std::vector<int> inner_vertex;  ///< polygon vertex on the inner curve for midline point i
  bool closed_vessel = false;     ///< midline ended on the axis: no rim

  /// Polygon edge of the outer skin along midline segment k (points k → k + 1).
  int outer_edge(int k) const { return outer_vertex[k]; }
  /// Polygon edge of the inner skin along midline segment k (runs k + 1 → k).
  int inner_edge(int k) const { return inner_vertex[k + 1]; }
};

/// Offsets `midline` (first point on the axis, r = 0) by ±thickness/2. `rim_points` is the
/// number of intermediate points on the rounded rim (0: a flat end). Throws
/// std::invalid_argument for fewer than 2 points, a first point off the axis, non-positive
/// thickness, repeated points, or a corner sharper than about 140°.
ShellProfile thick_profile(const Profile& midline, double thickness, int rim_points = 3);

/// End of a swept tube.
enum class TubeCap { Flat, Round };

/// Sweeps a circle of `radius` along `path` with `sides` vertices per ring (≥ 3). Throws
/// std::invalid_argument for fewer than 2 path points, repeated points, a non-positive
/// radius, or a bend sharper than about 140°.
cloud::TriangleMesh sweep_tube(const Polyline& path, double radius, int sides,
                               TubeCap start = TubeCap::Flat, TubeCap end = TubeCap::Flat);

/// An axis-aligned box of full extents `size`, centred at the origin, each face split into
/// a grid of cells no larger than `max_cell` (so ray casts and area-based measures see
/// triangles of a sensible size). Throws std::invalid_argument for non-positive sizes.
cloud::TriangleMesh box_mesh(const Eigen::Vector3d& size, double max_cell = 0.02);

/// Points on the cubic Bézier curve p0, p1, p2, p3 at n + 1 equally spaced parameters.
Polyline bezier(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                const Eigen::Vector3d& p3, int n);

/// Replaces every interior corner of `path` by a circular arc of radius `radius` (reduced
/// where the neighbouring segments are too short) sampled with `arc_points` points.
Polyline rounded_polyline(const Polyline& path, double radius, int arc_points = 4);

/// `count` + 1 points on a circular arc in the (r, z) plane about `centre`, from angle a0 to
/// a1 (radians, measured from +r towards +z).
Profile arc(const Eigen::Vector2d& centre, double radius, double a0, double a1, int count);

/// Every vertex mapped by a_T_b (the mesh given in frame b, the result in frame a).
cloud::TriangleMesh transformed(const cloud::TriangleMesh& mesh, const Pose& a_T_b);
/// The same mesh with every triangle's winding reversed (an outward shell becomes a void).
cloud::TriangleMesh flipped(const cloud::TriangleMesh& mesh);

}  // namespace basin::objects
