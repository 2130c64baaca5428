// The ODE world: table, object, adaptive-synergy hand. See world.hpp; the hand, the object,
// the collision pass and the step are in world_hand.cpp, world_object.cpp, world_contacts.cpp
// and world_step.cpp (world_impl.h).
#include "basin/sim/world.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <Eigen/Geometry>
#include <ode/ode.h>

#include "basin/hand/synergy.hpp"
#include "basin/sim/hand_layout.hpp"
#include "basin/sim/world_impl.h"

namespace basin::sim {

static_assert(std::is_same_v<dReal, double>, "world_impl.h passes ODE's vectors as double");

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

void ensure_ode_for_this_thread() {
  static OdeLibrary library;
  thread_local bool allocated = false;
  if (!allocated) {
    if (!dAllocateODEDataForThread(dAllocateMaskAll)) throw std::runtime_error("ODE: cannot allocate data for this thread");
    allocated = true;
  }
}

void check_positive(double v, const char* name) {
  if (!std::isfinite(v) || v <= 0.0) throw std::invalid_argument(std::string("WorldOptions: ") + name + " must be finite and > 0, got " + std::to_string(v));
}
void check_nonnegative(double v, const char* name) {
  if (!std::isfinite(v) || v < 0.0) throw std::invalid_argument(std::string("WorldOptions: ") + name + " must be finite and >= 0, got " + std::to_string(v));
}

}  // namespace

namespace detail {

std::unique_lock<std::mutex> trimesh_lock(bool has_trimesh) {
  if (!has_trimesh || !trimesh_needs_lock()) return {};
  return std::unique_lock<std::mutex>(trimesh_mutex());
}

std::string fmt(const char* format, double a) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), format, a);
  return buf;
}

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

}  // namespace detail

namespace {

using detail::body_pose;
using detail::fmt;
using detail::set_body_pose;
using detail::trimesh_lock;
using detail::vec;
using GeomKind = detail::GeomKind;
using GeomTag = detail::GeomTag;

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

void Simulation::Impl::destroy_world() {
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

Simulation::Impl::GeomTag* Simulation::Impl::tag(GeomKind kind, int link) {
  tags.push_back(GeomTag{kind, link});
  return &tags.back();
}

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
