// basin/objects/object.hpp — the object catalogue: what the hand grasps.
//
// An Object is everything the rest of basin needs about one rigid household item:
//   * `mesh` — the object's real surface as a closed, outward-wound triangle mesh in the
//     object frame (thin walls are closed solids with a thickness; see mesh_builder.hpp),
//     for sensing and coverage and for the simulator's trimesh fallback;
//   * `shapes` — the same surface decomposed into simulator primitives (shape.hpp) with
//     their poses in the object frame, for stable rigid-body contact in ODE;
//   * mass, centre of mass and inertia (about the centre of mass, object frame) of the
//     modelled material;
//   * `table_T_object` — a stable resting pose on a table whose top is the plane z = 0 of
//     the table (= world) frame;
//   * metadata: name, set, a description, the grasp types a person would use ("rim",
//     "pinch", "handle" — the paper's three), the material and the bounding box.
//
// Sealed bodies and open vessels (what the mesh is). The mesh is the surface the real
// article has, nothing more:
//   * an OPEN vessel (a mug, a glass, a bucket, a vase, an opened tin, a watering can with
//     an open filling hole; also plates, pans and baskets) has an inside that is reachable
//     and visible from outside: its mesh is the wall solid, outer skin, rim and inner skin,
//     and all of it counts as surface;
//   * a SEALED body (no opening to the outside: a closed box, a sealed can, a capped
//     bottle or jerrycan, a lidded paint tin, a kettle or teapot with its lid on — their
//     spouts are modelled solid) has only an outer surface: the inside skin of its wall is
//     not part of the object's surface, so its mesh is the OUTER skin alone, a solid closed
//     mesh with no inner skin (no void shell). Its mass model is still the thin wall (see
//     below), so mass and inertia are those of the empty article; `material_volume_m3` is
//     the wall's volume, far less than the volume the mesh encloses.
// Every catalogue description starts "open: " or "sealed: " accordingly, and `sealed`
// says which. Handles, knobs and spouts are extra closed shells appended to the mesh;
// where their ends are buried in a wall, their end discs (a few cm² per object, under 1 %
// of its area) lie inside the wall: the one hidden surface the meshes keep.
//
// Sets. "train": the paper's two training objects, a colander (rim and pinch grasps) and
// a saucepan (handle grasp). "test": eighteen novel open household vessels at real scale
// that differ from them in shape and size (deep rather than bowl-shaped or pan-shaped),
// each with a rim or a handle, each of which a single default view
// (cloud::CameraParams defaults aimed by camera_looking_at) sees less than 30 % of — the
// paper's condition for its test objects ("typically less than 25 %"; here 0.23–0.29).
// "extra": further household objects whose default view sees 30 % or more of their
// surface, kept out of the test set but usable by name like any other: wide shallow open
// objects (bowls, a plate, a frying pan, a basket: a table-top view shows most of their
// inside, 37–50 %), and the sealed bodies (teapot, kettle, paint tin, jerrycan, bottle,
// can, box: a view sees the near half of their outer skin, 39–50 %). "dev": fourteen
// further open vessels of the test set's kinds (mugs, a tankard, a jug, pots with side
// handles, a pail, a glass, a jar, a planter, a bin, a vase, a tin, a light tin
// and a heavy pot at the two ends of the test set's masses), none of them a test object, each
// of which the default view also sees less than 30 % of: the development set on which a change
// is decided before the test set is measured (the older "validation" harness is mostly
// shallow and sealed objects, unlike the test set). "user": a mesh loaded with
// object_from_mesh.
//
// Coverage counts the whole mesh surface: for an open vessel that includes its inner skin
// (real surface, most of which a single view of a deep vessel cannot see); for a sealed
// body it is the outer skin only.
//
// Frames and rest pose. Catalogue objects are built upright in their own frame: z up, the
// bottom (the face that stands on the table) in the plane z = 0, the body's axis on the
// z axis, the main handle (if any) along +x. Their rest pose is therefore the identity:
// world_T_object = table_T_object = I. A user mesh keeps its file's frame (times `scale`;
// its +z is taken as up unless MeshImport::up names another axis, in which case the mesh is
// first turned so that axis points up) and is rested by the rule "lowest point on the table, bounding
// box centred over the origin": table_T_object is the translation (−c_x, −c_y, −z_min),
// with c the centre of the mesh's bounding box and z_min its lowest vertex. The rule does
// not turn the mesh over: a mesh that would topple from that pose (centre of mass outside
// the support polygon, support_margin() < 0) is kept as given and left to the simulator.
//
// Mass model. Catalogue objects are assemblies of parts (a revolved wall, a swept handle,
// a knob), each with a uniform density and a closed mesh of its modelled material; mass
// properties come from those meshes by the divergence theorem (mass_properties.hpp) and
// are summed over parts. For an open part the material mesh is the part's surface mesh.
// For a sealed body the material mesh is the thin wall — its outer skin plus the
// inward-facing skin of the hollow (a void shell) — while only the outer skin goes into
// `mesh`: sealed containers are empty and hollow in mass, solid in surface.
// Walls are modelled thicker than real sheet metal or plastic (≥ 1.5 mm, 3 mm for
// cookware, so the simulator's thin boxes stay stable at a 1 ms step); their densities are
// "effective" values, real density × real thickness / modelled thickness, so masses are
// those of the real articles (each recipe, in catalogue_objects.cpp or catalogue_deep.cpp,
// states both). Where a handle's end is buried in a wall the overlap (a few mm³) is counted
// twice.
//
// A user mesh (object_from_mesh) gets no shapes — the simulator uses it as a trimesh —
// and its mass comes from the mesh: if the mesh is closed (every edge shared by exactly
// two triangles) it is a solid of density `density` (default 1000 kg/m³, water or a dense
// plastic) by the divergence theorem, with its winding flipped first if its signed volume
// is negative; otherwise (an open scan) it is a thin shell of 2 mm at that density.
// MeshImport::mass_kg > 0 gives the mass instead: the density becomes whatever yields it,
// so the centre of mass stays the model's and the inertia scales with the mass.
// Units: basin's lengths are metres, and a user mesh whose largest extent (after `scale`)
// is outside [kMinUserExtent, kMaxUserExtent] is refused (a mesh in millimetres read as
// metres spans tens of metres; the hand spans 0.2 m and the largest catalogue object 0.49 m).
//
// Simulator note: ODE wants a body's centre of mass at the body origin; create the body at
// world_T_object * (centre_of_mass, I) and each geom at object_T_shape offset by
// −centre_of_mass (dGeomSetOffsetPosition), with dMass built from mass_kg and inertia.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/cloud/mesh.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/pose.hpp"
#include "basin/objects/shape.hpp"

namespace basin::objects {

struct Object {
  std::string name;
  std::string set;          ///< "train", "test", "extra", "dev" or "user"
  std::string description;  ///< one sentence
  std::vector<std::string> grasp_types;  ///< of "rim", "pinch", "handle"
  std::string material;     ///< what the walls are and the density model used

  cloud::TriangleMesh mesh;   ///< object frame, closed, outward-wound: the object's real surface
  /// A sealed body (no opening to the outside): `mesh` is its outer surface only, a solid
  /// closed mesh with no inner skin; false for an open vessel, a solid or a user mesh.
  bool sealed = false;
  std::vector<Shape> shapes;  ///< simulator shapes; empty for a user mesh (use the trimesh)

  double mass_kg = 0.0;
  /// Volume (m³) of the modelled material the mass comes from (for a sealed body: its thin
  /// wall, far less than the volume `mesh` encloses).
  double material_volume_m3 = 0.0;
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();  ///< object frame, m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();         ///< about the centre of mass, object frame, kg·m²
  double wall_thickness_m = 0.0;  ///< modelled thickness of the thin walls (0: none)
  /// Coulomb friction μ of this surface against the SoftHand's silicone pads: the simulator's
  /// hand–object μ unless sim::WorldOptions::friction overrides it. 1.0 for every catalogue
  /// object and user mesh (silicone rubber on dry ceramic, glass, metal, plastic or wicker is
  /// about 1; chosen on validation objects, docs/decisions.md). The
  /// demonstration set was made at 0.5 (its generator line says so).
  double friction = 1.0;

  Pose table_T_object;  ///< the rest pose (table frame = world frame, table top z = 0)

  Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero();  ///< mesh bounding box, object frame
  Eigen::Vector3d bounds_max = Eigen::Vector3d::Zero();
  /// Bounding-box extents (x, y, z) in metres.
  Eigen::Vector3d dimensions() const { return bounds_max - bounds_min; }
};

/// Names of every catalogue object: the training objects first, then the test objects,
/// then the extra ones, then the dev ones.
const std::vector<std::string>& catalogue_names();
/// Names of the catalogue objects in one set ("train", "test", "extra" or "dev"); empty otherwise.
std::vector<std::string> catalogue_names(const std::string& set);
/// True if `name` is in the catalogue.
bool is_catalogue_name(const std::string& name);

/// How many test objects the paper's experiment uses: `basin reproduce` takes the first
/// kPaperTestObjects of catalogue_names("test").
inline constexpr std::size_t kPaperTestObjects = 15;
/// The paper's 15 novel test objects: the first kPaperTestObjects of the test set.
std::vector<std::string> paper_test_names();
/// The objects for deciding on changes without touching the paper's 15: the training
/// objects, the extra ones, and the test objects after the first kPaperTestObjects (in that
/// order). No name is in paper_test_names().
std::vector<std::string> validation_names();

/// The walls' box width of the catalogue and the proxy by default, m (CatalogueOptions).
inline constexpr double kDefaultWallBoxWidth = 0.0075;

/// How the catalogue builds an object's simulator shapes.
struct CatalogueOptions {
  /// About how wide (m) each flat box of an open wall's rings is (wall_shapes' box_width;
  /// each ring gets round(2 pi r / width) boxes, at least 12): the wall is a polygon of that
  /// pitch, the mesh (and so every cloud) stays round. In [kMinWallBoxWidth, kMaxWallBoxWidth].
  /// 7.5 mm by default (docs/decisions.md: with 3 cm boxes the polygon's phase decided as
  /// many lift verdicts as a 2 mm error of placement; the demonstration set was made on 3 cm
  /// walls).
  double wall_box_width = kDefaultWallBoxWidth;
};
inline constexpr double kMinWallBoxWidth = 0.005;
inline constexpr double kMaxWallBoxWidth = 0.1;

/// Builds a catalogue object (deterministic: the same name and options give the same
/// object). Throws std::invalid_argument "unknown object 'NAME'; valid names: a, b, ..." for
/// another name, and one naming the value for a wall_box_width outside its range (or NaN).
Object make_object(const std::string& name, const CatalogueOptions& options = {});

/// Bounds (m) on a user mesh's largest bounding-box extent, after scaling (see "Units").
inline constexpr double kMinUserExtent = 0.005;
inline constexpr double kMaxUserExtent = 2.0;

/// How a user's mesh becomes an Object (the rules above).
struct MeshImport {
  double scale = 1.0;       ///< lengths × scale are metres (0.001 for a mesh in millimetres); > 0
  /// The mesh's axis that points up on the table: "+z" (the default), "-z", "+y", "-y",
  /// "+x" or "-x" ("z", "y", "x" mean the + axes). Many tools write +y up (glTF; OBJ from
  /// Blender's default export): "+y" turns such a mesh (x, y, z) → (x, −z, y).
  std::string up = "+z";
  double density = 1000.0;  ///< kg/m³ of the mass model; > 0
  double mass_kg = 0.0;     ///< > 0: the object's mass (the density then follows); 0: from `density`
  /// Throws std::invalid_argument naming the field and the value.
  void validate() const;
};

/// The rotation that turns MeshImport::up to +z (a proper rotation: windings are kept).
/// Throws std::invalid_argument for another name.
Eigen::Matrix3d up_axis_rotation(const std::string& up);

/// A user's mesh file (OBJ, STL, PLY) as an Object: mesh only, no shapes, mass properties
/// and rest pose by the rules above, name = the file's stem, set "user". Throws
/// basin::FileError for a bad file or a mesh outside the size bounds (naming the file and
/// its extent), std::invalid_argument for bad options.
Object object_from_mesh(const std::string& path, const MeshImport& import);
/// The same with the default up axis and mass model: lengths × `scale`, `density` kg/m³.
Object object_from_mesh(const std::string& path, double scale = 1.0, double density = 1000.0);
/// From a mesh in memory (lengths × import.scale are metres; `name` names it in messages and
/// metadata). Throws std::invalid_argument.
Object object_from_mesh(const cloud::TriangleMesh& mesh, const std::string& name, const MeshImport& import);
Object object_from_mesh(const cloud::TriangleMesh& mesh, const std::string& name, double density = 1000.0);

/// The mesh placed at the rest pose, in the world (table) frame.
cloud::TriangleMesh world_mesh(const Object& object);

/// `camera` aimed at the centre of the bounding box of the object at its rest pose
/// (the default single view of the object when `camera` has default values otherwise).
cloud::CameraParams camera_looking_at(const Object& object, cloud::CameraParams camera = {});

/// How far (m) the centre of mass, projected onto the table at the rest pose, lies inside
/// the support polygon (the convex hull of the mesh's vertices within `contact_tolerance`
/// of the table); negative when it lies outside (the object would topple).
double support_margin(const Object& object, double contact_tolerance = 1e-4);

/// Every edge shared by exactly two triangles that use it in opposite directions (a
/// closed, consistently wound surface; a union of such shells qualifies).
bool is_closed_and_consistent(const cloud::TriangleMesh& mesh);

}  // namespace basin::objects
