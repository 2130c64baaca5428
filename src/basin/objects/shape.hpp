// basin/objects/shape.hpp — simulator collision shapes: boxes, capsules, cylinders,
// spheres and convex pieces, each with its pose in the object frame.
//
// Rigid-body engines (ODE in basin's simulator) make stable contacts between primitives
// and poor ones between two triangle meshes, so each catalogue object carries a
// decomposition of its surface into primitives besides its mesh: thin walls as rings of
// thin boxes, flat bottoms as short cylinders (discs), handles as chains of capsules,
// closed bodies as stacks of cylinders and convex frusta.
//
// Conventions (those of ODE's geoms, so the simulator can pass the numbers through):
//   * a shape's geometry is given in its own frame; `object_T_shape` places that frame
//     in the object frame (metres);
//   * Box: `size` = full extents along the shape's x, y, z (dCreateBox's lx, ly, lz);
//   * Capsule: `size` = (radius, length, 0); the axis is the shape's z; `length` is that of
//     the cylindrical part, between the centres of the two hemispherical caps
//     (dCreateCapsule's radius, length);
//   * Cylinder: `size` = (radius, length, 0), flat ends at z = ±length/2 (dCreateCylinder);
//   * Sphere: `size` = (radius, 0, 0);
//   * Convex: `convex_points` are the vertices of a convex polytope in the shape frame and
//     `convex_faces` its triangles, wound counter-clockwise seen from outside. ODE's
//     dCreateConvex wants one plane per face (unit normal n, offset n·p) and the polygons;
//     both follow from these triangles.
// ODE also wants a body's centre of mass at the body origin: place the geoms at
// object_T_shape offset by −centre_of_mass (see object.hpp).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/cloud/mesh.hpp"
#include "basin/core/pose.hpp"
#include "basin/objects/mesh_builder.hpp"

namespace basin::objects {

struct Shape {
  enum class Kind { Box, Capsule, Cylinder, Sphere, Convex };
  Kind kind = Kind::Box;
  Pose object_T_shape;                                     ///< shape frame in the object frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< see the header comment
  std::vector<Eigen::Vector3d> convex_points;              ///< Convex only, shape frame
  std::vector<Eigen::Vector3i> convex_faces;               ///< Convex only, outward triangles
};

/// "box", "capsule", "cylinder", "sphere", "convex".
const char* kind_name(Shape::Kind kind);

/// A box of full `extents` whose frame is `object_T_shape`.
Shape make_box(const Pose& object_T_shape, const Eigen::Vector3d& extents);
/// A capsule whose cap centres are `a` and `b` (object frame). Throws std::invalid_argument
/// for a non-positive radius or a == b.
Shape make_capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);
/// A cylinder whose flat end centres are `a` and `b`.
Shape make_cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);
Shape make_sphere(const Eigen::Vector3d& centre, double radius);
/// A convex frustum about the object's z axis between heights z0 < z1 with radii r0, r1
/// (either may be 0: a cone), as a `sides`-gon prism whose side faces are tangent to the
/// exact circular frustum (so it contains the round one).
Shape make_frustum(double r0, double z0, double r1, double z1, int sides);

/// Signed distance (m) from a point in the object frame to the shape's surface: negative
/// inside. Exact for every kind (convex: the closest face when outside, the closest face
/// plane when inside).
double signed_distance(const Shape& shape, const Eigen::Vector3d& p_object);

/// Axis-aligned bounds of the shape in the object frame.
void shape_bounds(const Shape& shape, Eigen::Vector3d& lo, Eigen::Vector3d& hi);

/// A closed triangle mesh of the shape in the object frame (to look at the decomposition).
cloud::TriangleMesh shape_mesh(const Shape& shape);

// ---- decompositions used by the catalogue -------------------------------------------

/// Shapes for the revolved wall that thick_profile(midline, thickness) describes. The
/// midline should be coarse (each segment becomes one row of boxes): a first segment
/// leaving the axis horizontally becomes a disc (cylinder) of the wall's thickness, as does
/// a last segment that ends on the axis (a closed top); every other segment becomes a ring
/// of boxes of the wall's thickness, tangent to the mid-surface, their count chosen so each
/// is about `box_width` wide (within [min_boxes, max_boxes]), wide enough that neighbours
/// meet on the outer surface; rows overlap at corners so no gap opens, and the last row
/// runs over the rounded rim.
std::vector<Shape> wall_shapes(const Profile& midline, double thickness, double box_width = 0.025,
                               int min_boxes = 12, int max_boxes = 32);

/// The max_boxes the catalogue and the proxy give wall_shapes for a box_width (m): 32 at
/// 3 cm (what every shipped result used), in proportion at other widths (so the clamp is at
/// the same radius, 0.153 m, at any width), and at least 12.
int wall_max_boxes(double box_width);

/// Throws std::invalid_argument "<who>: wall_box_width must be in [min, max] m, got <w>" unless
/// w is in [kMinWallBoxWidth, kMaxWallBoxWidth] (NaN is not).
void check_wall_box_width(double w, const std::string& who);

/// Shapes for a closed body of revolution whose outer surface is the (r, z) curve `outer`
/// (z non-decreasing): one cylinder or frustum per rising segment, `sides`-gon frusta.
std::vector<Shape> revolved_solid_shapes(const Profile& outer, int sides = 24);

/// A chain of capsules along `path` (a coarse version of a swept tube's path) with the
/// tube's radius. A buried end (inside a wall) gets a cylinder for its segment instead, so
/// no hemispherical cap pokes through the wall into the object's inside.
std::vector<Shape> tube_shapes(const Polyline& path, double radius, bool start_buried, bool end_buried);

}  // namespace basin::objects
