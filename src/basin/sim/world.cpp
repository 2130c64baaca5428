// The ODE world: table, object, adaptive-synergy hand. See world.hpp.
#include "basin/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <ode/ode.h>

#include "basin/hand/synergy.hpp"
#include "basin/sim/hand_layout.hpp"

namespace basin::sim {
namespace {

// ODE is initialised once per process (reference-counted inside ODE, so the cloud module's
// own init coexists); each thread that builds worlds allocates ODE's per-thread data.
// ODE's informational messages ("LCP internal error, s <= 0" when the Dantzig solver
// meets a degenerate pivot, which it then skips) would flood stderr: they are dropped.
// Errors and debug aborts keep ODE's handlers.
void quiet_message(int, const char*, va_list) {}

struct OdeLibrary {
  OdeLibrary() {
    dInitODE2(0);
    dSetMessageHandler(&quiet_message);
  }
  ~OdeLibrary() { dCloseODE(); }
  OdeLibrary(const OdeLibrary&) = delete;
  OdeLibrary& operator=(const OdeLibrary&) = delete;
};

// Debian's ODE is built without its OU extension (dGetConfiguration() lists no ODE_EXT_ou), so
// dAllocateODEDataForThread gives no per-thread trimesh state: the trimesh collider's caches are
// shared by every thread, and two worlds colliding trimeshes at once race (wrong contacts, or
// an assertion in fetchMeshTriangle, or heap corruption). Every collision pass of a world that
// holds a trimesh, and the creation and destruction of trimesh data, hold this lock. Worlds of
// primitives only (the catalogue) never take it.
bool trimesh_needs_lock() {
  static const bool needs = std::string(dGetConfiguration()).find("ODE_EXT_ou") == std::string::npos;
  return needs;
}
std::mutex& trimesh_mutex() {
  static std::mutex m;
  return m;
}
std::unique_lock<std::mutex> trimesh_lock(bool has_trimesh) {
  if (!has_trimesh || !trimesh_needs_lock()) return {};
  return std::unique_lock<std::mutex>(trimesh_mutex());
}

void ensure_ode_for_this_thread() {
  static OdeLibrary library;
  thread_local bool allocated = false;
  if (!allocated) {
    if (!dAllocateODEDataForThread(dAllocateMaskAll)) throw std::runtime_error("ODE: cannot allocate data for this thread");
    allocated = true;
  }
}

std::string fmt(const char* format, double a) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), format, a);
  return buf;
}

void check_positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0.0) throw std::invalid_argument(std::string("WorldOptions: ") + name + " must be finite and > 0, got " + std::to_string(v));
}
void check_nonnegative(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0) throw std::invalid_argument(std::string("WorldOptions: ") + name + " must be finite and >= 0, got " + std::to_string(v));
}

enum class GeomKind { kHand, kObject, kTable, kObstacle };
struct GeomTag {
  GeomKind kind = GeomKind::kHand;
  int link = -1;
};

void set_body_pose(dBodyID body, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  dBodySetPosition(body, p.x(), p.y(), p.z());
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(body, dq);
}

Eigen::Vector3d vec(const dReal* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

Pose body_pose(dBodyID body) {
  const dReal* p = dBodyGetPosition(body);
  const dReal* q = dBodyGetQuaternion(body);
  return Pose(vec(p), Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized());
}

void set_geom_offset(dGeomID g, const Pose& body_T_geom) {
  dGeomSetOffsetPosition(g, body_T_geom.position.x(), body_T_geom.position.y(), body_T_geom.position.z());
  const Eigen::Quaterniond& q = body_T_geom.rotation;
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dGeomSetOffsetQuaternion(g, dq);
}

bool finite_body(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  const dReal* q = dBodyGetQuaternion(b);
  const dReal* v = dBodyGetLinearVel(b);
  const dReal* w = dBodyGetAngularVel(b);
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(p[i]) || !std::isfinite(v[i]) || !std::isfinite(w[i])) return false;
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(q[i])) return false;
  return true;
}

// Contacts of one body with the table plane z = 0, as dCollide returned them.
struct PlaneContact {
  dContactGeom geom;
  dBodyID b1, b2;
};

// A contact of a hand link with the object, as dCollide returned it.
struct HandObjectContact {
  dContactGeom geom;
  dBodyID b1, b2;
  int link;
  Eigen::Vector3d normal_from_hand;  // unit, the direction that pushes the hand link off the object
};

// Which of `cs` to keep when there are more than `k_max` (k_max >= 4): the deepest, and for
// each of k_max − 1 evenly spaced horizontal directions u the contact farthest along u (first
// in order on ties). All contacts with the plane share its normal, so these extreme points
// span (almost) the whole support polygon: the wrenches the kept contacts can exert are those
// of the full set but for the slivers of the polygon between the directions (inradius kept to
// cos(π/(k_max − 1)), 0.978 for 16). Indices ascending; all of them when cs.size() <= k_max.
void select_plane_contacts(const std::vector<PlaneContact>& cs, int k_max, std::vector<int>& keep, std::vector<char>& mark) {
  const int n = static_cast<int>(cs.size());
  keep.clear();
  if (n <= k_max) {
    for (int i = 0; i < n; ++i) keep.push_back(i);
    return;
  }
  mark.assign(static_cast<std::size_t>(n), 0);
  int deepest = 0;
  for (int i = 1; i < n; ++i)
    if (cs[static_cast<std::size_t>(i)].geom.depth > cs[static_cast<std::size_t>(deepest)].geom.depth) deepest = i;
  mark[static_cast<std::size_t>(deepest)] = 1;
  const int dirs = k_max - 1;
  for (int d = 0; d < dirs; ++d) {
    const double a = 2.0 * 3.14159265358979323846 * d / dirs;
    const double ux = std::cos(a), uy = std::sin(a);
    int best = 0;
    double best_s = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const dReal* p = cs[static_cast<std::size_t>(i)].geom.pos;
      const double s = ux * p[0] + uy * p[1];
      if (s > best_s) {
        best_s = s;
        best = i;
      }
    }
    mark[static_cast<std::size_t>(best)] = 1;
  }
  for (int i = 0; i < n; ++i)
    if (mark[static_cast<std::size_t>(i)]) keep.push_back(i);
}

}  // namespace

void WorldOptions::validate() const {
  check_positive(time_step, "time_step");
  if (!allow_large_step && time_step > 0.001 + 1e-15)
    throw std::invalid_argument("WorldOptions: time_step must be at most 0.001 s, got " + std::to_string(time_step));
  check_nonnegative(gravity, "gravity");
  if (!std::isfinite(friction)) throw std::invalid_argument("WorldOptions: friction must be finite");
  check_nonnegative(table_friction, "table_friction");
  check_nonnegative(pad_rolling_friction, "pad_rolling_friction");
  check_nonnegative(pad_spinning_friction, "pad_spinning_friction");
  check_positive(contact_cfm, "contact_cfm");
  check_positive(contact_erp, "contact_erp");
  if (contact_erp > 1.0) throw std::invalid_argument("WorldOptions: contact_erp must be <= 1");
  check_positive(joint_erp, "joint_erp");
  if (joint_erp > 1.0) throw std::invalid_argument("WorldOptions: joint_erp must be <= 1");
  check_positive(joint_cfm, "joint_cfm");
  check_nonnegative(surface_layer, "surface_layer");
  check_nonnegative(merge_contact_distance, "merge_contact_distance");
  check_nonnegative(merge_contact_angle, "merge_contact_angle");
  check_positive(max_correcting_velocity, "max_correcting_velocity");
  if (quickstep_iterations < 0) throw std::invalid_argument("WorldOptions: quickstep_iterations must be >= 0");
  if (max_object_table_contacts != 0 && (max_object_table_contacts < 4 || max_object_table_contacts > 1024))
    throw std::invalid_argument("WorldOptions: max_object_table_contacts must be 0 or in [4, 1024], got " + std::to_string(max_object_table_contacts));
  if (max_contacts_per_pair < 1 || max_contacts_per_pair > 64)
    throw std::invalid_argument("WorldOptions: max_contacts_per_pair must be in [1, 64], got " + std::to_string(max_contacts_per_pair));
  check_positive(tendon_stiffness, "tendon_stiffness");
  check_positive(max_tendon_tension, "max_tendon_tension");
  check_positive(joint_damping, "joint_damping");
  check_nonnegative(limit_margin, "limit_margin");
  check_positive(max_penetration, "max_penetration");
  check_positive(max_object_speed, "max_object_speed");
  check_positive(max_object_angular_speed, "max_object_angular_speed");
  check_positive(max_link_angular_speed, "max_link_angular_speed");
  check_positive(max_joint_separation, "max_joint_separation");
}

// ------------------------------------------------------------------------------------------

struct Simulation::Impl {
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

  ~Impl() {
    if (contact_group) dJointGroupDestroy(contact_group);
    if (world) {
      dWorldSetStepThreadingImplementation(world, nullptr, nullptr);
      dWorldDestroy(world);  // destroys bodies and joints
    }
    if (threading) dThreadingFreeImplementation(threading);
    const std::unique_lock<std::mutex> lock = trimesh_lock(!trimesh_data.empty());
    if (hand_space) dSpaceDestroy(hand_space);  // destroys its geoms (cleanup on by default)
    if (object_space) dSpaceDestroy(object_space);
    if (obstacle_space) dSpaceDestroy(obstacle_space);
    if (table) dGeomDestroy(table);
    for (dTriMeshDataID d : trimesh_data) dGeomTriMeshDataDestroy(d);
  }

  GeomTag* tag(GeomKind kind, int link) {
    tags.push_back(GeomTag{kind, link});
    return &tags.back();
  }

  // An actuation input (the motor σ or the squeeze s): a non-finite value is 0, the rest is
  // clamped into [0, 1]; the tendon command follows a change.
  void set_actuation(double& input, double value) {
    if (!std::isfinite(value)) value = 0.0;
    value = std::clamp(value, 0.0, 1.0);
    if (value == input) return;
    input = value;
    set_tendon_command();
  }

  void set_tendon_command() {
    const hand::Synergy& syn = hand->synergy();
    const Eigen::VectorXd q_free = hand::free_space_closing(*hand, motor);
    tendon_command = motor * syn.closing_multiplier / options.tendon_stiffness + hand::tendon_displacement(*hand, q_free) +
                     squeeze * std::max(0.0, options.max_tendon_tension - syn.closing_multiplier) / options.tendon_stiffness;
  }

  double hinge_angle(int b) const { return dJointGetHingeAngle(hinges[static_cast<std::size_t>(b)]) + angle_offset[static_cast<std::size_t>(b)]; }

  Eigen::VectorXd configuration() const {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(hand->num_dofs());
    for (int b = 1; b < static_cast<int>(bodies.size()); ++b) {
      const BodySpec& s = layout.bodies[static_cast<std::size_t>(b)];
      q[s.dof] = hinge_angle(b) / s.gain;
    }
    return q;
  }

  void build_hand(const Pose& world_T_wrist, const Eigen::VectorXd& q0) {
    const int nb = static_cast<int>(layout.bodies.size());
    bodies.assign(static_cast<std::size_t>(nb), nullptr);
    hinges.assign(static_cast<std::size_t>(nb), nullptr);
    dampers.assign(static_cast<std::size_t>(nb), nullptr);
    angle_offset.assign(static_cast<std::size_t>(nb), 0.0);
    // Bodies at the reference configuration (ODE's hinge angle zero), then moved to q0.
    const Eigen::VectorXd q_ref = layout.reference_q;
    const std::vector<Pose> ref = layout.body_poses(world_T_wrist, q_ref);
    for (int b = 0; b < nb; ++b) {
      const BodySpec& s = layout.bodies[static_cast<std::size_t>(b)];
      dBodyID body = dBodyCreate(world);
      bodies[static_cast<std::size_t>(b)] = body;
      dMass m;
      dMassSetZero(&m);
      if (b == 0) {
        dMassSetSphereTotal(&m, 1.0, 0.05);
      } else {
        dMassSetParameters(&m, s.mass, 0, 0, 0, s.inertia(0, 0), s.inertia(1, 1), s.inertia(2, 2), s.inertia(0, 1),
                           s.inertia(0, 2), s.inertia(1, 2));
      }
      dBodySetMass(body, &m);
      const Pose world_T_com = ref[static_cast<std::size_t>(b)] * Pose(s.com, Eigen::Quaterniond::Identity());
      set_body_pose(body, world_T_com.position, world_T_com.rotation);
      if (b == 0) dBodySetKinematic(body);
      dBodySetAutoDisableFlag(body, 0);
      dBodySetGyroscopicMode(body, 1);
      // Geoms: each link's shapes, offset from the centre of mass.
      for (int l : s.links) {
        const hand::Link& link = hand->link(l);
        const Pose body_T_link = layout.body_T_link[static_cast<std::size_t>(l)];
        for (const hand::Shape& shape : link.shapes) {
          dGeomID g = nullptr;
          switch (shape.type) {
            case hand::ShapeType::kBox:
              g = dCreateBox(hand_space, 2 * shape.half_extents.x(), 2 * shape.half_extents.y(), 2 * shape.half_extents.z());
              break;
            case hand::ShapeType::kSphere: g = dCreateSphere(hand_space, shape.radius); break;
            case hand::ShapeType::kCylinder: g = dCreateCylinder(hand_space, shape.radius, 2 * shape.half_length); break;
          }
          dGeomSetBody(g, body);
          set_geom_offset(g, Pose(-s.com, Eigen::Quaterniond::Identity()) * body_T_link * shape.link_T_shape);
          dGeomSetData(g, tag(GeomKind::kHand, l));
        }
      }
      if (b == 0) continue;
      // Hinge and implicit damper to the parent body (for a chain's first body: its own
      // kinematic twin of body 0, at body 0's pose).
      dBodyID parent = bodies[static_cast<std::size_t>(s.parent_body)];
      if (s.parent_body == 0) {
        parent = dBodyCreate(world);
        dMass pm;
        dMassSetSphereTotal(&pm, 1.0, 0.05);
        dBodySetMass(parent, &pm);
        const dReal* p0 = dBodyGetPosition(bodies[0]);
        dBodySetPosition(parent, p0[0], p0[1], p0[2]);
        dBodySetQuaternion(parent, dBodyGetQuaternion(bodies[0]));
        dBodySetKinematic(parent);
        dBodySetAutoDisableFlag(parent, 0);
        dBodySetGyroscopicMode(parent, 1);
        chain_bases.push_back(parent);
      }
      const Pose world_T_hinge = ref[static_cast<std::size_t>(s.parent_body)] * s.parent_T_hinge;
      const Eigen::Vector3d axis = world_T_hinge.rotation * s.axis;
      dJointID h = dJointCreateHinge(world, nullptr);
      dJointAttach(h, body, parent);
      dJointSetHingeAnchor(h, world_T_hinge.position.x(), world_T_hinge.position.y(), world_T_hinge.position.z());
      dJointSetHingeAxis(h, axis.x(), axis.y(), axis.z());
      const double offset = s.gain * q_ref[s.dof];
      angle_offset[static_cast<std::size_t>(b)] = offset;
      const double margin = std::abs(s.gain) * options.limit_margin;
      dJointSetHingeParam(h, dParamLoStop, s.lower - margin - offset);
      dJointSetHingeParam(h, dParamHiStop, s.upper + margin - offset);
      hinges[static_cast<std::size_t>(b)] = h;
      dJointID am = dJointCreateAMotor(world, nullptr);
      dJointAttach(am, body, parent);
      dJointSetAMotorMode(am, dAMotorUser);
      dJointSetAMotorNumAxes(am, 1);
      dJointSetAMotorAxis(am, 0, 1, axis.x(), axis.y(), axis.z());
      dJointSetAMotorParam(am, dParamVel, 0.0);
      // FMax = ∞: an unbounded row (lo = −∞, hi = +∞), which ODE's LCP factorises with the
      // hinges' rows instead of pivoting on it.
      dJointSetAMotorParam(am, dParamFMax, dInfinity);
      dJointSetAMotorParam(am, dParamCFM, 1.0 / options.joint_damping);
      dampers[static_cast<std::size_t>(b)] = am;
    }
    // Move to q0.
    const std::vector<Pose> init = layout.body_poses(world_T_wrist, q0);
    for (int b = 0; b < nb; ++b) {
      const BodySpec& s = layout.bodies[static_cast<std::size_t>(b)];
      const Pose world_T_com = init[static_cast<std::size_t>(b)] * Pose(s.com, Eigen::Quaterniond::Identity());
      set_body_pose(bodies[static_cast<std::size_t>(b)], world_T_com.position, world_T_com.rotation);
      dBodySetLinearVel(bodies[static_cast<std::size_t>(b)], 0, 0, 0);
      dBodySetAngularVel(bodies[static_cast<std::size_t>(b)], 0, 0, 0);
    }
    sync_chain_bases();
  }

  /// The chains' kinematic bases take body 0's pose and velocity.
  void sync_chain_bases() {
    const dReal* p = dBodyGetPosition(bodies[0]);
    const dReal* q = dBodyGetQuaternion(bodies[0]);
    const dReal* v = dBodyGetLinearVel(bodies[0]);
    const dReal* w = dBodyGetAngularVel(bodies[0]);
    for (dBodyID base : chain_bases) {
      dBodySetPosition(base, p[0], p[1], p[2]);
      dBodySetQuaternion(base, q);
      dBodySetLinearVel(base, v[0], v[1], v[2]);
      dBodySetAngularVel(base, w[0], w[1], w[2]);
    }
  }

  void build_object(const Pose& world_T_object) {
    const objects::Object& o = *object;
    if (!std::isfinite(o.mass_kg) || o.mass_kg <= 0.0)
      throw std::invalid_argument("Simulation: object '" + o.name + "' has no positive mass");
    const Eigen::Matrix3d inertia = 0.5 * (o.inertia + o.inertia.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
    if (!inertia.allFinite() || eig.eigenvalues().minCoeff() <= 0.0)
      throw std::invalid_argument("Simulation: object '" + o.name + "' has an inertia tensor that is not positive definite");
    object_com = o.centre_of_mass;
    object_body = dBodyCreate(world);
    dMass m;
    dMassSetParameters(&m, o.mass_kg, 0, 0, 0, inertia(0, 0), inertia(1, 1), inertia(2, 2), inertia(0, 1), inertia(0, 2),
                       inertia(1, 2));
    dBodySetMass(object_body, &m);
    const Pose world_T_com = world_T_object * Pose(object_com, Eigen::Quaterniond::Identity());
    set_body_pose(object_body, world_T_com.position, world_T_com.rotation);
    dBodySetAutoDisableFlag(object_body, 0);
    dBodySetGyroscopicMode(object_body, 1);
    const Pose com_T_object(-object_com, Eigen::Quaterniond::Identity());
    if (!o.shapes.empty()) {
      for (const objects::Shape& s : o.shapes) {
        dGeomID g = nullptr;
        switch (s.kind) {
          case objects::Shape::Kind::Box: g = dCreateBox(object_space, s.size.x(), s.size.y(), s.size.z()); break;
          case objects::Shape::Kind::Capsule: g = dCreateCapsule(object_space, s.size.x(), s.size.y()); break;
          case objects::Shape::Kind::Cylinder: g = dCreateCylinder(object_space, s.size.x(), s.size.y()); break;
          case objects::Shape::Kind::Sphere: g = dCreateSphere(object_space, s.size.x()); break;
          case objects::Shape::Kind::Convex: {
            std::vector<double> planes, points;
            std::vector<unsigned int> polys;
            for (const Eigen::Vector3d& p : s.convex_points) points.insert(points.end(), {p.x(), p.y(), p.z()});
            for (const Eigen::Vector3i& f : s.convex_faces) {
              const Eigen::Vector3d a = s.convex_points[static_cast<std::size_t>(f[0])];
              const Eigen::Vector3d b = s.convex_points[static_cast<std::size_t>(f[1])];
              const Eigen::Vector3d c = s.convex_points[static_cast<std::size_t>(f[2])];
              Eigen::Vector3d n = (b - a).cross(c - a);
              if (n.norm() <= 0.0) continue;
              n.normalize();
              planes.insert(planes.end(), {n.x(), n.y(), n.z(), n.dot(a)});
              polys.insert(polys.end(), {3u, static_cast<unsigned>(f[0]), static_cast<unsigned>(f[1]), static_cast<unsigned>(f[2])});
            }
            convex_planes.push_back(std::move(planes));
            convex_points.push_back(std::move(points));
            convex_polygons.push_back(std::move(polys));
            g = dCreateConvex(object_space, convex_planes.back().data(), static_cast<unsigned>(convex_planes.back().size() / 4),
                              convex_points.back().data(), static_cast<unsigned>(convex_points.back().size() / 3),
                              convex_polygons.back().data());
            break;
          }
        }
        dGeomSetBody(g, object_body);
        set_geom_offset(g, com_T_object * s.object_T_shape);
        dGeomSetData(g, tag(GeomKind::kObject, -1));
      }
    } else {
      if (o.mesh.triangles.empty()) throw std::invalid_argument("Simulation: object '" + o.name + "' has neither shapes nor a mesh");
      std::vector<double> v;
      v.reserve(3 * o.mesh.vertices.size());
      for (const Eigen::Vector3d& p : o.mesh.vertices) {
        const Eigen::Vector3d c = p - object_com;
        v.insert(v.end(), {c.x(), c.y(), c.z()});
      }
      std::vector<int> idx;
      idx.reserve(3 * o.mesh.triangles.size());
      const int nv = static_cast<int>(o.mesh.vertices.size());
      for (const Eigen::Vector3i& t : o.mesh.triangles) {
        if (t.minCoeff() < 0 || t.maxCoeff() >= nv) throw std::invalid_argument("Simulation: object '" + o.name + "' mesh index out of range");
        idx.insert(idx.end(), {t[0], t[1], t[2]});
      }
      trimesh_vertices.push_back(std::move(v));
      trimesh_indices.push_back(std::move(idx));
      const std::unique_lock<std::mutex> lock = trimesh_lock(true);
      dTriMeshDataID data = dGeomTriMeshDataCreate();
      trimesh_data.push_back(data);
      dGeomTriMeshDataBuildDouble(data, trimesh_vertices.back().data(), 3 * static_cast<int>(sizeof(double)), nv,
                                  trimesh_indices.back().data(), static_cast<int>(trimesh_indices.back().size()),
                                  3 * static_cast<int>(sizeof(int)));
      dGeomID g = dCreateTriMesh(object_space, data, nullptr, nullptr, nullptr);
      dGeomSetBody(g, object_body);
      dGeomSetData(g, tag(GeomKind::kObject, -1));
    }
  }

  static void near_callback(void* data, dGeomID g1, dGeomID g2) {
    static_cast<Impl*>(data)->collide(g1, g2);
  }

  void collide(dGeomID g1, dGeomID g2) {
    if (dGeomIsSpace(g1) || dGeomIsSpace(g2)) {
      dSpaceCollide2(g1, g2, this, &Impl::near_callback);
      return;
    }
    dBodyID b1 = dGeomGetBody(g1), b2 = dGeomGetBody(g2);
    const bool dyn1 = b1 && !dBodyIsKinematic(b1);
    const bool dyn2 = b2 && !dBodyIsKinematic(b2);
    if (!dyn1 && !dyn2) return;
    if (b1 && b1 == b2) return;
    const GeomTag* t1 = static_cast<const GeomTag*>(dGeomGetData(g1));
    const GeomTag* t2 = static_cast<const GeomTag*>(dGeomGetData(g2));
    if (t1 == nullptr || t2 == nullptr) return;
    const int max_n = options.max_contacts_per_pair;
    dContactGeom geoms[64];
    const int n = dCollide(g1, g2, max_n, geoms, sizeof(dContactGeom));
    if (n <= 0) return;
    // Which pair is it?
    const GeomTag* hand_tag = t1->kind == GeomKind::kHand ? t1 : (t2->kind == GeomKind::kHand ? t2 : nullptr);
    const GeomTag* other = hand_tag == t1 ? t2 : t1;
    for (int i = 0; i < n; ++i) contacts.max_depth = std::max(contacts.max_depth, static_cast<double>(geoms[i].depth));
    if (!hand_tag && options.max_object_table_contacts > 0 &&
        ((t1->kind == GeomKind::kObject && t2->kind == GeomKind::kTable) || (t1->kind == GeomKind::kTable && t2->kind == GeomKind::kObject))) {
      // Object on the table: collected, then thinned out by flush_plane_contacts().
      for (int i = 0; i < n; ++i) plane_contacts.push_back(PlaneContact{geoms[i], b1, b2});
      return;
    }
    if (hand_tag && other->kind == GeomKind::kObject && options.merge_contact_distance > 0.0) {
      // Hand on the object: collected, duplicates merged by flush_hand_object_contacts().
      dBodyID hand_body = hand_tag == t1 ? b1 : b2;
      for (int i = 0; i < n; ++i) {
        HandObjectContact hc{geoms[i], b1, b2, hand_tag->link, Eigen::Vector3d(geoms[i].normal[0], geoms[i].normal[1], geoms[i].normal[2])};
        if (hand_body != b1) hc.normal_from_hand = -hc.normal_from_hand;  // ODE's normal pushes body 1 off body 2
        hand_object_contacts.push_back(hc);
      }
      return;
    }
    double mu = options.table_friction;
    if (hand_tag && other->kind == GeomKind::kObject) mu = friction;
    const bool pad = hand_tag && other->kind == GeomKind::kObject;
    for (int i = 0; i < n; ++i) add_contact(geoms[i], b1, b2, mu, pad);
    if (hand_tag) {
      const std::size_t l = static_cast<std::size_t>(hand_tag->link);
      if (other->kind == GeomKind::kObject) contacts.object_contacts_per_link[l] += n;
      else if (other->kind == GeomKind::kTable) contacts.table_contacts_per_link[l] += n;
      else if (other->kind == GeomKind::kObstacle) contacts.obstacle_contacts_per_link[l] += n;
    } else if (t1->kind == GeomKind::kObject || t2->kind == GeomKind::kObject) {
      const GeomKind k = (t1->kind == GeomKind::kObject) ? t2->kind : t1->kind;
      if (k == GeomKind::kTable) contacts.object_table_contacts += n;
      else if (k == GeomKind::kObstacle) contacts.object_obstacle_contacts += n;
    }
  }

  /// `pad`: a hand–object contact (the soft-pad rolling and spinning friction apply).
  void add_contact(const dContactGeom& g, dBodyID b1, dBodyID b2, double mu, bool pad = false) {
    dContact c{};
    c.surface.mode = dContactApprox1 | dContactSoftCFM | dContactSoftERP;
    c.surface.mu = mu;
    if (pad && (options.pad_rolling_friction > 0.0 || options.pad_spinning_friction > 0.0)) {
      // ODE reads rho2 and rhoN only with dContactAxisDep; without it rho bounds all three
      // axes. dContactAxisDep is the same bit as dContactMu2, so mu2 must be set too: the
      // second sliding direction keeps the same μ.
      c.surface.mode |= dContactRolling | dContactAxisDep;
      c.surface.mu2 = mu;
      c.surface.rho = c.surface.rho2 = options.pad_rolling_friction;
      c.surface.rhoN = options.pad_spinning_friction;
    }
    c.surface.soft_cfm = options.contact_cfm;
    c.surface.soft_erp = options.contact_erp;
    c.geom = g;
    dJointID j = dJointCreateContact(world, contact_group, &c);
    dJointAttach(j, b1, b2);
  }

  /// Creates the object–table contacts collected this step, at most
  /// max_object_table_contacts of them (select_plane_contacts).
  void flush_plane_contacts() {
    select_plane_contacts(plane_contacts, options.max_object_table_contacts, plane_keep, plane_mark);
    for (int i : plane_keep) {
      const PlaneContact& pc = plane_contacts[static_cast<std::size_t>(i)];
      add_contact(pc.geom, pc.b1, pc.b2, options.table_friction);
    }
    contacts.object_table_contacts += static_cast<int>(plane_keep.size());
    plane_contacts.clear();
  }

  /// Creates the hand–object contacts collected this step. A contact within
  /// merge_contact_distance of an earlier one between the same two bodies, with a normal
  /// within merge_contact_angle of it, is the same contact reported twice (typically by two
  /// adjacent primitives of the object sharing an edge): only the deeper of the two is kept.
  void flush_hand_object_contacts() {
    const double d2 = options.merge_contact_distance * options.merge_contact_distance;
    const double cos_max = std::cos(options.merge_contact_angle);
    kept_hand_object.clear();
    for (std::size_t i = 0; i < hand_object_contacts.size(); ++i) {
      const HandObjectContact& c = hand_object_contacts[i];
      bool merged = false;
      for (std::size_t& k : kept_hand_object) {
        const HandObjectContact& o = hand_object_contacts[k];
        const bool same_bodies = (o.b1 == c.b1 && o.b2 == c.b2) || (o.b1 == c.b2 && o.b2 == c.b1);
        if (!same_bodies || o.link != c.link) continue;
        const Eigen::Vector3d dp(c.geom.pos[0] - o.geom.pos[0], c.geom.pos[1] - o.geom.pos[1], c.geom.pos[2] - o.geom.pos[2]);
        if (dp.squaredNorm() <= d2 && c.normal_from_hand.dot(o.normal_from_hand) >= cos_max) {
          if (c.geom.depth > o.geom.depth) k = i;
          merged = true;
          break;
        }
      }
      if (!merged) kept_hand_object.push_back(i);
    }
    for (std::size_t k : kept_hand_object) {
      const HandObjectContact& c = hand_object_contacts[k];
      add_contact(c.geom, c.b1, c.b2, friction, true);
      ++contacts.object_contacts_per_link[static_cast<std::size_t>(c.link)];
    }
    hand_object_contacts.clear();
  }

  void reset_contacts() {
    const std::size_t nl = static_cast<std::size_t>(hand->num_links());
    contacts.object_contacts_per_link.assign(nl, 0);
    contacts.table_contacts_per_link.assign(nl, 0);
    contacts.obstacle_contacts_per_link.assign(nl, 0);
    contacts.object_table_contacts = 0;
    contacts.object_obstacle_contacts = 0;
    contacts.max_depth = 0.0;
  }

  void check_stability() {
    auto at = [&](const std::string& what) { failure = what + " at t = " + fmt("%.3f s", time); };
    for (std::size_t b = 0; b < bodies.size(); ++b)
      if (!finite_body(bodies[b])) return at("non-finite state of hand body " + layout.bodies[b].name);
    if (object_body && !finite_body(object_body)) return at("non-finite object state");
    if (contacts.max_depth > options.max_penetration)
      return at("deep interpenetration (" + fmt("%.1f mm", 1e3 * contacts.max_depth) + " > " +
                fmt("%.1f mm", 1e3 * options.max_penetration) + ")");
    if (object_body) {
      const double v = vec(dBodyGetLinearVel(object_body)).norm();
      const double w = vec(dBodyGetAngularVel(object_body)).norm();
      if (v > options.max_object_speed) return at("object speed exploded (" + fmt("%.3g m/s", v) + ")");
      if (w > options.max_object_angular_speed) return at("object spin exploded (" + fmt("%.3g rad/s", w) + ")");
      if (vec(dBodyGetPosition(object_body)).z() < -0.05) return at("object fell through the table");
    }
    const Eigen::Vector3d w0 = vec(dBodyGetAngularVel(bodies[0]));
    for (std::size_t b = 1; b < bodies.size(); ++b) {
      const double w = (vec(dBodyGetAngularVel(bodies[b])) - w0).norm();
      if (w > options.max_link_angular_speed)
        return at("hand link " + layout.bodies[b].name + " spin exploded (" + fmt("%.3g rad/s", w) + ")");
      dVector3 a1, a2;
      dJointGetHingeAnchor(hinges[b], a1);
      dJointGetHingeAnchor2(hinges[b], a2);
      const double sep = (vec(a1) - vec(a2)).norm();
      if (!(sep <= options.max_joint_separation))
        return at("hinge " + layout.bodies[b].name + " separated (" + fmt("%.1f mm", 1e3 * sep) + ")");
    }
  }

  bool step() {
    if (!failure.empty()) return false;
    const double h = options.time_step;
    // Kinematic wrist: exact current pose, velocity that reaches the target in one step.
    dBodyID wrist = bodies[0];
    set_body_pose(wrist, wrist_current.position, wrist_current.rotation);
    const Eigen::Vector3d v = (wrist_target.position - wrist_current.position) / h;
    Eigen::Quaterniond dq = wrist_target.rotation * wrist_current.rotation.conjugate();
    const Eigen::Vector3d w = quaternion_log(dq) / h;
    dBodySetLinearVel(wrist, v.x(), v.y(), v.z());
    dBodySetAngularVel(wrist, w.x(), w.y(), w.z());
    sync_chain_bases();
    // Adaptive synergy torques (Eq. 1 of hand/synergy.hpp).
    const hand::Synergy& syn = hand->synergy();
    const Eigen::VectorXd q = configuration();
    const double t = syn.transmission.dot(q);
    tension = std::min(options.max_tendon_tension, options.tendon_stiffness * std::max(0.0, tendon_command - t));
    for (std::size_t b = 1; b < bodies.size(); ++b) {
      const BodySpec& s = layout.bodies[b];
      const double tau = syn.transmission[s.dof] * tension - syn.stiffness[s.dof] * q[s.dof];
      dJointAddHingeTorque(hinges[b], tau / s.gain);
    }
    if (object_body) dBodyAddForce(object_body, object_force.x(), object_force.y(), object_force.z());
    // Contacts (trimesh collision serialised across threads, see trimesh_lock).
    reset_contacts();
    std::unique_lock<std::mutex> collision_lock = trimesh_lock(!trimesh_data.empty());
    if (object_space) {
      dSpaceCollide2(reinterpret_cast<dGeomID>(hand_space), reinterpret_cast<dGeomID>(object_space), this, &Impl::near_callback);
      flush_hand_object_contacts();
      dSpaceCollide2(reinterpret_cast<dGeomID>(object_space), table, this, &Impl::near_callback);
      flush_plane_contacts();
    }
    dSpaceCollide2(reinterpret_cast<dGeomID>(hand_space), table, this, &Impl::near_callback);
    if (dSpaceGetNumGeoms(obstacle_space) > 0) {
      dSpaceCollide2(reinterpret_cast<dGeomID>(hand_space), reinterpret_cast<dGeomID>(obstacle_space), this, &Impl::near_callback);
      if (object_space)
        dSpaceCollide2(reinterpret_cast<dGeomID>(object_space), reinterpret_cast<dGeomID>(obstacle_space), this, &Impl::near_callback);
    }
    if (collision_lock.owns_lock()) collision_lock.unlock();
    if (options.quickstep_iterations > 0) dWorldQuickStep(world, h);
    else dWorldStep(world, h);
    dJointGroupEmpty(contact_group);
    wrist_current = wrist_target;
    set_body_pose(wrist, wrist_current.position, wrist_current.rotation);
    sync_chain_bases();
    time += h;
    ++steps;
    check_stability();
    return failure.empty();
  }
};

// ------------------------------------------------------------------------------------------

Simulation::Simulation(const hand::HandModel& hand, const objects::Object* object, const WorldOptions& options,
                       const Pose& world_T_wrist, double motor, const Pose* world_T_object)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  if (!std::isfinite(motor) || motor < 0.0 || motor > 1.0)
    throw std::invalid_argument("Simulation: motor must be in [0, 1], got " + std::to_string(motor));
  if (!world_T_wrist.position.allFinite() || !world_T_wrist.rotation.coeffs().allFinite())
    throw std::invalid_argument("Simulation: the wrist pose is not finite");
  ensure_ode_for_this_thread();
  Impl& m = *impl_;
  m.hand = &hand;
  m.object = object;
  m.options = options;
  m.layout = HandLayout::build(hand);
  m.friction = options.friction >= 0.0 ? options.friction : (object ? object->friction : objects::Object{}.friction);

  m.world = dWorldCreate();
  // ODE's built-in default job queue is shared by all worlds of the process; give each
  // world its own self-threaded (i.e. single-threaded) implementation so that worlds in
  // different threads do not meet.
  m.threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(m.world, dThreadingImplementationGetFunctions(m.threading), m.threading);
  dWorldSetGravity(m.world, 0, 0, -options.gravity);
  dWorldSetERP(m.world, options.joint_erp);
  dWorldSetCFM(m.world, options.joint_cfm);
  dWorldSetContactSurfaceLayer(m.world, options.surface_layer);
  dWorldSetContactMaxCorrectingVel(m.world, options.max_correcting_velocity);
  dWorldSetAutoDisableFlag(m.world, 0);
  if (options.quickstep_iterations > 0) dWorldSetQuickStepNumIterations(m.world, options.quickstep_iterations);
  m.contact_group = dJointGroupCreate(0);
  m.hand_space = dSimpleSpaceCreate(nullptr);
  m.obstacle_space = dSimpleSpaceCreate(nullptr);
  m.table = dCreatePlane(nullptr, 0, 0, 1, 0);
  dGeomSetData(m.table, m.tag(GeomKind::kTable, -1));

  m.motor = motor;
  m.wrist_current = m.wrist_target = world_T_wrist.normalized();
  m.build_hand(m.wrist_current, hand::free_space_closing(hand, motor));
  if (object) {
    m.object_space = dHashSpaceCreate(nullptr);
    m.build_object(world_T_object ? world_T_object->normalized() : object->table_T_object);
  }
  m.set_tendon_command();
  m.reset_contacts();
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::add_static_box(const Pose& world_T_box, const Eigen::Vector3d& size) {
  if (!(size.array() > 0.0).all() || !size.allFinite()) throw std::invalid_argument("Simulation::add_static_box: sizes must be > 0");
  dGeomID g = dCreateBox(impl_->obstacle_space, size.x(), size.y(), size.z());
  const Pose p = world_T_box.normalized();
  dGeomSetPosition(g, p.position.x(), p.position.y(), p.position.z());
  const dQuaternion dq = {p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()};
  dGeomSetQuaternion(g, dq);
  dGeomSetData(g, impl_->tag(GeomKind::kObstacle, -1));
}

void Simulation::set_wrist_target(const Pose& world_T_wrist) {
  if (!world_T_wrist.position.allFinite() || !world_T_wrist.rotation.coeffs().allFinite() ||
      world_T_wrist.rotation.norm() < 1e-9) {
    fail("non-finite wrist target at t = " + fmt("%.3f s", impl_->time));
    return;
  }
  impl_->wrist_target = world_T_wrist.normalized();
}

void Simulation::set_motor(double sigma) { impl_->set_actuation(impl_->motor, sigma); }
void Simulation::set_squeeze(double s) { impl_->set_actuation(impl_->squeeze, s); }

void Simulation::set_object_force(const Eigen::Vector3d& force) { impl_->object_force = force.allFinite() ? force : Eigen::Vector3d::Zero(); }

bool Simulation::step() { return impl_->step(); }

double Simulation::time() const { return impl_->time; }
long Simulation::steps() const { return impl_->steps; }
bool Simulation::ok() const { return impl_->failure.empty(); }
const std::string& Simulation::failure_reason() const { return impl_->failure; }
void Simulation::fail(const std::string& reason) {
  if (impl_->failure.empty()) impl_->failure = reason.empty() ? std::string("failed") : reason;
}
const hand::HandModel& Simulation::hand() const { return *impl_->hand; }
const objects::Object* Simulation::object() const { return impl_->object; }
const WorldOptions& Simulation::options() const { return impl_->options; }

Pose Simulation::wrist_pose() const { return impl_->wrist_current; }
Eigen::VectorXd Simulation::configuration() const { return impl_->hand->clamp(impl_->configuration()); }
Eigen::VectorXd Simulation::raw_configuration() const { return impl_->configuration(); }
Eigen::VectorXd Simulation::configuration_velocity() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(impl_->hand->num_dofs());
  for (std::size_t b = 1; b < impl_->bodies.size(); ++b) {
    const BodySpec& s = impl_->layout.bodies[b];
    v[s.dof] = dJointGetHingeAngleRate(impl_->hinges[b]) / s.gain;
  }
  return v;
}
double Simulation::motor() const { return impl_->motor; }
double Simulation::squeeze() const { return impl_->squeeze; }
double Simulation::tendon_tension() const { return impl_->tension; }

std::vector<Pose> Simulation::link_poses() const {
  const Impl& m = *impl_;
  std::vector<Pose> world_T_body(m.bodies.size());
  for (std::size_t b = 0; b < m.bodies.size(); ++b) {
    const Pose world_T_com = b == 0 ? m.wrist_current : body_pose(m.bodies[b]);
    world_T_body[b] = world_T_com * Pose(-m.layout.bodies[b].com, Eigen::Quaterniond::Identity());
  }
  return m.layout.link_poses(world_T_body, m.configuration());
}

Pose Simulation::object_pose() const {
  if (!impl_->object_body) return Pose();
  return body_pose(impl_->object_body) * Pose(-impl_->object_com, Eigen::Quaterniond::Identity());
}
Eigen::Vector3d Simulation::object_com() const {
  return impl_->object_body ? vec(dBodyGetPosition(impl_->object_body)) : Eigen::Vector3d::Zero();
}
Eigen::Vector3d Simulation::object_linear_velocity() const {
  return impl_->object_body ? vec(dBodyGetLinearVel(impl_->object_body)) : Eigen::Vector3d::Zero();
}
Eigen::Vector3d Simulation::object_angular_velocity() const {
  return impl_->object_body ? vec(dBodyGetAngularVel(impl_->object_body)) : Eigen::Vector3d::Zero();
}
const ContactSummary& Simulation::contacts() const { return impl_->contacts; }

void Simulation::teleport_object(const Pose& world_T_object) {
  if (!impl_->object_body) return;
  const Pose world_T_com = world_T_object.normalized() * Pose(impl_->object_com, Eigen::Quaterniond::Identity());
  set_body_pose(impl_->object_body, world_T_com.position, world_T_com.rotation);
  dBodySetLinearVel(impl_->object_body, 0, 0, 0);
  dBodySetAngularVel(impl_->object_body, 0, 0, 0);
}

double max_stable_time_step(const hand::HandModel& hand, const WorldOptions& options) {
  const hand::Synergy& syn = hand.synergy();
  const double k = syn.stiffness.maxCoeff() + options.tendon_stiffness * syn.transmission.squaredNorm();
  return 2.0 * options.joint_damping / k;
}

std::vector<Pose> simulated_link_poses(const hand::HandModel& hand, const Pose& world_T_wrist, const Eigen::VectorXd& q) {
  hand.check_configuration(q);
  const HandLayout layout = HandLayout::build(hand);
  return layout.link_poses(layout.body_poses(world_T_wrist, q), q);
}

}  // namespace basin::sim
