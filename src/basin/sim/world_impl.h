// basin/sim/world_impl.h — the inside of a Simulation (world.hpp), shared by the files that
// build and step it: world.cpp (ODE's setup, the world, the public methods), world_hand.cpp
// (the hand's bodies, hinges and actuation), world_object.cpp (the object's body and geoms),
// world_contacts.cpp (the collision callback and the contact joints), world_step.cpp (one
// step and the instability checks). Internal, not installed.
//
// ODE's headers stay in those .cpp files: this header names ODE's handles by the forward
// declarations ODE itself makes (ode/common.h, ode/threading.h, ode/collision_trimesh.h,
// ode/contact.h). The per-step contact buffers hold ODE's dContactGeom, so their element
// types are complete only in world_contacts.cpp, where Impl's constructor and destructor are.
#pragma once

#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "basin/core/pose.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/hand_layout.hpp"
#include "basin/sim/world.hpp"

struct dxWorld;
struct dxSpace;
struct dxBody;
struct dxGeom;
struct dxJoint;
struct dxJointGroup;
struct dxThreadingImplementation;
struct dxTriMeshData;
struct dContactGeom;
typedef struct dxWorld* dWorldID;
typedef struct dxSpace* dSpaceID;
typedef struct dxBody* dBodyID;
typedef struct dxGeom* dGeomID;
typedef struct dxJoint* dJointID;
typedef struct dxJointGroup* dJointGroupID;
typedef struct dxThreadingImplementation* dThreadingImplementationID;
typedef struct dxTriMeshData* dTriMeshDataID;

namespace basin::sim::detail {

/// What a geom belongs to (its dGeomSetData); `link` is the hand link, -1 otherwise.
enum class GeomKind { kHand, kObject, kTable, kObstacle };
struct GeomTag {
  GeomKind kind = GeomKind::kHand;
  int link = -1;
};

/// A contact of the object with the table plane z = 0, as dCollide returned it.
struct PlaneContact;
/// A contact of a hand link with the object, as dCollide returned it.
struct HandObjectContact;

/// `a` in printf `format`.
std::string fmt(const char* format, double a);

/// The lock every collision pass with a trimesh, and the creation and destruction of trimesh
/// data, hold (world.cpp: Debian's ODE shares the trimesh collider's caches between threads);
/// an empty lock when `has_trimesh` is false or ODE keeps that state per thread.
std::unique_lock<std::mutex> trimesh_lock(bool has_trimesh);

// Poses and vectors to and from ODE (ODE's dReal is double: world.cpp checks it).
void set_body_pose(dBodyID body, const Eigen::Vector3d& p, const Eigen::Quaterniond& q);
Eigen::Vector3d vec(const double* v);
Pose body_pose(dBodyID body);
void set_geom_offset(dGeomID g, const Pose& body_T_geom);

}  // namespace basin::sim::detail

namespace basin::sim {

struct Simulation::Impl {
  using GeomKind = detail::GeomKind;
  using GeomTag = detail::GeomTag;
  using PlaneContact = detail::PlaneContact;
  using HandObjectContact = detail::HandObjectContact;

  const hand::HandModel* hand = nullptr;
  const objects::Object* object = nullptr;
  WorldOptions options;
  HandLayout layout;

  dWorldID world = nullptr;
  dThreadingImplementationID threading = nullptr;  // this world's own (single-threaded) job queue
  dSpaceID hand_space = nullptr, object_space = nullptr, obstacle_space = nullptr;
  dGeomID table = nullptr;
  dJointGroupID contact_group = nullptr;

  std::vector<dBodyID> bodies;      // hand bodies, layout order (0 = kinematic wrist)
  // One kinematic twin of the wrist body per chain (per body hanging from body 0): the
  // chain's first hinge and damper attach to it instead of to body 0. See "Islands" in
  // world.hpp: it keeps the chains in separate islands of the LCP unless contacts join them.
  std::vector<dBodyID> chain_bases;
  std::vector<dJointID> hinges;     // per body (null for 0)
  std::vector<dJointID> dampers;    // per body (null for 0)
  std::vector<double> angle_offset; // per body: hinge angle at ODE's zero
  dBodyID object_body = nullptr;
  Eigen::Vector3d object_com = Eigen::Vector3d::Zero();  // object frame
  std::deque<GeomTag> tags;
  // Arrays ODE reads in place.
  std::deque<std::vector<double>> convex_planes, convex_points, trimesh_vertices;
  std::deque<std::vector<unsigned int>> convex_polygons;
  std::deque<std::vector<int>> trimesh_indices;
  std::vector<dTriMeshDataID> trimesh_data;

  // inputs
  Pose wrist_current, wrist_target;
  double motor = 0.0;
  double squeeze = 0.0;         // s, set_squeeze
  double tendon_command = 0.0;  // t_cmd(σ) (+ the squeeze)
  double tension = 0.0;
  Eigen::Vector3d object_force = Eigen::Vector3d::Zero();
  double friction = 0.5;

  // state
  double time = 0.0;
  long steps = 0;
  std::string failure;
  ContactSummary contacts;
  // object–table contacts of the current step, before selection (reused buffers)
  std::vector<PlaneContact> plane_contacts;
  std::vector<HandObjectContact> hand_object_contacts;
  std::vector<std::size_t> kept_hand_object;
  std::vector<int> plane_keep;
  std::vector<char> plane_mark;

  Impl();   // world_contacts.cpp
  ~Impl();  // world_contacts.cpp: destroy_world(), then the members
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // --- world.cpp: the ODE world ---------------------------------------------------------
  /// Destroys the ODE world, its bodies, joints, spaces, geoms and trimesh data.
  void destroy_world();
  /// A tag for a new geom (the deque keeps its address).
  GeomTag* tag(GeomKind kind, int link);

  // --- world_hand.cpp: the hand ----------------------------------------------------------
  /// An actuation input (the motor σ or the squeeze s): a non-finite value is 0, the rest is
  /// clamped into [0, 1]; the tendon command follows a change.
  void set_actuation(double& input, double value);
  void set_tendon_command();
  double hinge_angle(int b) const;
  Eigen::VectorXd configuration() const;
  /// The hand's bodies, geoms, hinges and dampers at `world_T_wrist`, configuration q0.
  void build_hand(const Pose& world_T_wrist, const Eigen::VectorXd& q0);
  /// Body b of the layout at its pose `ref` (the reference configuration), its mass and flags.
  dBodyID create_hand_body(int b, const std::vector<Pose>& ref);
  /// Body b's geoms: each of its links' shapes, offset from the centre of mass.
  void add_hand_geoms(int b, dBodyID body);
  /// A chain's kinematic twin of body 0, at body 0's pose.
  dBodyID create_chain_base();
  /// Body b's hinge to its parent body and its implicit damper.
  void join_hand_body(int b, const std::vector<Pose>& ref, const Eigen::VectorXd& q_ref);
  /// Every hand body at its pose at (world_T_wrist, q), at rest.
  void place_hand(const Pose& world_T_wrist, const Eigen::VectorXd& q);
  /// The chains' kinematic bases take body 0's pose and velocity.
  void sync_chain_bases();

  // --- world_object.cpp: the object ------------------------------------------------------
  /// The object's body at `world_T_object`, its geoms (shapes, or else its trimesh).
  void build_object(const Pose& world_T_object);
  /// The object's inertia tensor, symmetrised; throws for a mass or inertia ODE cannot take.
  Eigen::Matrix3d checked_object_inertia() const;
  void create_object_body(const Pose& world_T_object, const Eigen::Matrix3d& inertia);
  /// One geom in object_space for a catalogue shape (not yet on the body).
  dGeomID create_object_shape(const objects::Shape& s);
  dGeomID create_convex(const objects::Shape& s);
  /// The object's mesh as an ODE trimesh on the object's body.
  void add_object_trimesh();

  // --- world_contacts.cpp: collision ----------------------------------------------------
  static void near_callback(void* data, dGeomID g1, dGeomID g2);
  void collide(dGeomID g1, dGeomID g2);
  /// `pad`: a hand–object contact (the soft-pad rolling and spinning friction apply).
  void add_contact(const dContactGeom& g, dBodyID b1, dBodyID b2, double mu, bool pad = false);
  void flush_plane_contacts();
  void flush_hand_object_contacts();
  void reset_contacts();

  // --- world_step.cpp: stepping ---------------------------------------------------------
  bool step();
  void check_stability();
};

}  // namespace basin::sim
