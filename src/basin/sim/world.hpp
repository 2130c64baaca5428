// basin/sim/world.hpp — the rigid-body world: a table, one object, the adaptive-synergy hand.
//
// The simulator is ODE 0.16 (double precision), used through this header only: no ODE
// type appears here. A `Simulation` owns one ODE world; it is single-threaded, steps with
// a fixed time step and is deterministic: the same inputs (options, initial state, the
// sequence of set_* calls) give the same states, bit for bit. It draws no random numbers.
// Several Simulations may live in different threads at once (ODE is initialised once per
// process, reference-counted; each thread allocates its own collision data, and each
// world gets its own single-threaded step job queue). ODE's informational messages (e.g.
// "LCP internal error, s <= 0", a skipped degenerate pivot) are silenced.
//
// The world
//   * gravity (0, 0, −g); the table is the plane z = 0 (static, friction `table_friction`);
//   * one object (optional), a dynamic body at `world_T_object` (by default its rest pose
//     table_T_object). Its geometry is the catalogue's primitive decomposition (boxes,
//     capsules, cylinders, spheres, convex pieces; objects/shape.hpp), or, for a user mesh
//     without shapes, its triangle mesh as an ODE trimesh. Its mass, centre of mass and
//     inertia are the Object's;
//   * optional static boxes ("obstacles", add_static_box) for tests and fixtures;
//   * the hand (below). There is no hand self-collision (fingers pass through each other
//     and through the palm), and the kinematic wrist body does not collide with the table.
//
// Contacts. Every step the broad phase (ODE spaces) finds hand–object, hand–table,
// object–table and obstacle pairs; dCollide reports at most `max_contacts_per_pair` points
// per pair, and contact joints are created in one joint group that is emptied after the
// step. Two kinds of redundant points are dropped before that (each costs three bounded LCP
// rows, six with the pads, and a step costs about (bounded rows) × (rows)² of its island):
//   * object on the table: all its points share the table's normal, so beyond
//     `max_object_table_contacts` (16) only the deepest and the extreme points along 15
//     evenly spaced horizontal directions are kept — the support polygon keeps ≥ 0.978 of
//     its inradius (the colander's foot ring gave 84 points, ~1.3 ms a step at rest; every
//     other catalogue object gives ≤ 8 and is unaffected);
//   * hand on the object: a point within `merge_contact_distance` (1 mm) of an earlier one
//     of the same link, with a normal within `merge_contact_angle` (0.1 rad), is the same
//     contact reported twice (two adjacent primitives sharing an edge): the deeper is kept.
// The deepest point of the step (instability check) is taken before either. ContactSummary
// counts the contact joints created. Contact parameters:
// Coulomb friction μ (`friction`, default: the object's Object::friction, 1.0: the pads; the
// friction pyramid approximation dContactApprox1); on hand–object contacts also the
// soft-pad rolling and spinning friction (`pad_rolling_friction`, `pad_spinning_friction`:
// three more LCP rows a contact, bounded by ρ times its normal force — the soft-finger
// contact model; trials cost about twice as much); soft contact CFM `contact_cfm` and ERP
// `contact_erp`, no bounce; world ERP/CFM for the joints `joint_erp`/`joint_cfm`; ODE's
// contact surface layer `surface_layer` and maximum correcting velocity
// `max_correcting_velocity`. The solver is dWorldStep (the exact "big matrix" LCP; ODE's
// iterative dWorldQuickStep dropped grasps in tests, see FACTS), step `time_step` ≤ 1 ms
// (larger steps inside the stability bound below change the trial's verdicts on 12–25 % of
// plans: docs/performance-trial.md).
//
// The hand as rigid bodies. The wrist link and every link attached to it by fixed joints
// form one KINEMATIC body (dBodySetKinematic): it follows the wrist pose set with
// set_wrist_target exactly, with the velocity that carries it there in one step, and it
// is not moved by contacts. Islands: ODE solves one LCP per island of bodies connected by
// joints, and it walks through kinematic bodies too, so one wrist body carrying all five
// chains made the whole hand one 114-row island at every step. Each chain (thumb, each
// finger) therefore hangs from its own geometry-less kinematic twin of the wrist body (same
// pose and velocity, set every step); the palm geometry stays on the wrist body, which has
// no joints. The dynamics are the same (a kinematic body has no inverse mass, so the LCP
// matrix had no coupling through it), but chains not touching the object are solved apart
// (free space: 64 → 18 µs a step). Every other link is a dynamic body joined to its parent
// body by a hinge with the joint's limits — one hinge per synergy coordinate:
//   * a plain revolute joint becomes a hinge at the URDF joint with angle φ = q_k;
//   * a ROLLING joint — an actuated hinge, a frameless link ("roll" link, no geometry) and
//     a mimic hinge of the same coordinate (multiplier 1, offset 0) with a parallel axis a
//     and an offset d perpendicular to it, as the SoftHand's flexion joints — becomes ONE
//     hinge turning by φ = 2·q_k, with the roll link's mass merged into the child. The
//     child's rotation is exact. Its position: with the hinge at h (from the first
//     half-hinge) the child's origin is h + R(2q)(d − h) instead of R(q)·d; the hinge is
//     placed at h = d/2 + ½·tan(θ*/2)·(a × d), θ* the coordinate's limit of largest
//     magnitude, which makes it exact at q = 0 and at q = θ* and off by at most about
//     0.08·|d| in between (1.1 mm per rolling joint for the SoftHand, d = 13 mm,
//     θ* = π/4; ≤ 2.6 mm at a fingertip, where three add up; tests/sim checks it against
//     forward_kinematics). One hinge instead of two keeps the constraint rows (and the
//     cost of dWorldStep) down and avoids the 1 g roll bodies.
//   * other mimic joints and prismatic joints are not supported (std::invalid_argument).
//   Links keep their URDF collision shapes: boxes and spheres as such, cylinders as ODE
//   cylinders (only the SoftHand's wrist coupler is one, on the kinematic body). Each
//   body's mass, centre of mass and inertia are those of its links (URDF <inertial>);
//   ODE bodies have their origin at the centre of mass, the geoms are offset accordingly.
//
// Actuation: the adaptive synergy (hand/synergy.hpp) with a position-controlled motor and
// a series-elastic tendon. The motor position σ ∈ [0, 1] commands the tendon displacement
//         t_cmd(σ) = σ·λ₁/k_t + R·q_free(σ),          q_free(σ) = free_space_closing(σ),
// and the tendon tension is that of a stiff spring, saturated by the motor's torque limit:
//         λ = min(λ_max, k_t·max(0, t_cmd(σ) − R·q)),
// with q the current configuration. Joint torques are Eq. (1) of synergy.hpp,
//         τ_k = R_k·λ − K_k·q_k              (generalised force on coordinate k),
// applied to the hinge as τ_k / gain (gain 2 for a rolling joint: the same virtual work).
// In free space the equilibrium is exactly q_free(σ) (there λ = σ·λ₁). When a phalanx is
// blocked, R·q falls short of t_cmd, the tension rises (up to λ_max) and the free joints
// keep closing — to their free-space values or beyond, up to their limits (at σ = 1 every
// closed joint's free-space value is its limit). The hinge stops sit `limit_margin` outside
// the coordinate limits, so that a joint held at a limit by its spring (the open hand at
// σ = 0, the closed one at σ = 1) does not keep an LCP limit row active; configuration()
// clamps what it reports into the limits. Viscous joint damping b (`joint_damping`,
// N·m·s/rad) is applied IMPLICITLY, as an ODE angular motor row with target velocity 0 and
// constraint-force mixing 1/b: the joints then relax as b·q̇ ≈ τ, stable at a 1 ms step
// whatever the (tiny) link inertias, provided h·(max K + k_t·|R|²)/b < 2
// (max_stable_time_step: 2.36 ms for the SoftHand). A damper row is unbounded (lo = −∞,
// hi = +∞): ODE's Dantzig solver factorises it with the hinge rows once a step, and it costs
// no pivot; the hand island's LCP is 114 such rows (19 hinges × 5, 19 dampers) plus the
// contacts' and active limits' bounded rows.
//
// Instability is detected after every step and ends the simulation (ok() false, step()
// returns false, failure_reason() says why, with the time): a non-finite body state;
// an object speed above `max_object_speed` (m/s) or `max_object_angular_speed` (rad/s); a
// hand link spinning faster than `max_link_angular_speed` (rad/s) relative to the
// wrist; a hinge whose two anchors drift apart by more than `max_joint_separation` (m); a
// contact deeper than `max_penetration` (m) (tunnelling, a body teleported into another,
// or a start pose inside the object); an object that falls below the table by more than
// 5 cm. Nothing throws during stepping.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/core/pose.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/objects/object.hpp"

namespace basin::sim {

struct WorldOptions {
  double time_step = 0.001;            ///< s, fixed; (0, 0.001] unless allow_large_step
  bool allow_large_step = false;       ///< accept any positive step (to test instability detection)
  double gravity = 9.81;               ///< m/s², along −z
  double friction = -1.0;              ///< μ hand–object; < 0: the object's Object::friction
  double table_friction = 0.5;         ///< μ against the table (object and fingers)
  /// Soft-pad friction of hand–object contacts (the soft-finger contact model): the moment
  /// a contact resists per newton of its normal force (m), about the two tangent axes
  /// (rolling) and about the normal (spinning; ODE's dContactRolling, rho = rho2 and rhoN).
  /// The SoftHand's phalanges carry soft pads whose contact patch (radius a ≈ 5 mm assumed)
  /// resists rolling and twisting, which a rigid box-on-wall point contact does not: a
  /// uniform-pressure patch twists at (2/3)·μ·a·N (3.3 mm at the pads' μ = 1.0) and its
  /// pressure centre can shift by about a/2 before it peels (rolling 3 mm, rounded up). 0 and
  /// 0: rigid point contacts, as the simulator had before. Measured effect: NOTES.md, "The
  /// soft-pad contact". Spinning is 3 mm (rhoN, read by ODE only with dContactAxisDep, which
  /// the contacts set).
  double pad_rolling_friction = 0.003;
  double pad_spinning_friction = 0.003;
  double contact_cfm = 1e-5;           ///< soft contact constraint-force mixing
  double contact_erp = 0.3;            ///< soft contact error reduction
  double joint_erp = 0.2;              ///< world ERP (hinges, limits)
  double joint_cfm = 1e-9;             ///< world CFM
  double surface_layer = 1e-4;         ///< m, ODE contact surface layer
  double max_correcting_velocity = 0.5;///< m/s, ODE contact max correcting velocity
  int max_contacts_per_pair = 8;
  /// At most this many contact joints between the object and the table per step (the
  /// deepest contact and the extreme points of the support polygon, see the header
  /// comment); 0: no limit. In [4, 1024] otherwise.
  int max_object_table_contacts = 16;
  /// Hand–object contacts between the same link and the object closer than this (m), with
  /// normals within merge_contact_angle (rad), are merged into the deeper one; 0: no merging.
  double merge_contact_distance = 0.001;
  double merge_contact_angle = 0.1;
  /// 0: dWorldStep (exact LCP, the default); n > 0: dWorldQuickStep with n iterations
  /// (faster, less accurate: check that the grasps you care about still hold).
  int quickstep_iterations = 0;

  // actuation (see the header comment)
  double tendon_stiffness = 1.0;       ///< k_t, N·m per rad of tendon displacement
  double max_tendon_tension = 4.0;     ///< λ_max, N·m (≥ λ₁ so free space closes fully)
  double joint_damping = 0.02;         ///< b, N·m·s/rad, implicit
  double limit_margin = 0.01;          ///< rad: hinge stops sit this far outside the coordinate limits

  // instability thresholds
  double max_penetration = 0.01;           ///< m
  double max_object_speed = 5.0;           ///< m/s
  double max_object_angular_speed = 100.0; ///< rad/s
  double max_link_angular_speed = 500.0;   ///< rad/s relative to the wrist
  double max_joint_separation = 0.005;     ///< m

  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// Who touched what in one step.
struct ContactSummary {
  std::vector<int> object_contacts_per_link;  ///< per hand link (HandModel order): contacts with the object
  std::vector<int> table_contacts_per_link;   ///< per hand link: contacts with the table
  std::vector<int> obstacle_contacts_per_link;///< per hand link: contacts with static boxes
  int object_table_contacts = 0;
  int object_obstacle_contacts = 0;
  double max_depth = 0.0;                     ///< m, deepest contact of the step
};

class Simulation {
 public:
  /// A world with the hand at `world_T_wrist`, its configuration the free-space closing
  /// at `motor` (hand/synergy.hpp), at rest, and `object` (may be null: no object) at
  /// `world_T_object` (null: its rest pose table_T_object). The HandModel and the Object
  /// must outlive the Simulation. Throws std::invalid_argument for bad options, a motor
  /// value outside [0, 1], or a hand the simulator does not support (see above).
  Simulation(const hand::HandModel& hand, const objects::Object* object, const WorldOptions& options,
             const Pose& world_T_wrist, double motor, const Pose* world_T_object = nullptr);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  /// A static box of full extents `size` at `world_T_box` (before or between steps).
  void add_static_box(const Pose& world_T_box, const Eigen::Vector3d& size);

  // --- inputs, held until changed -------------------------------------------------------
  /// The wrist pose to reach at the end of the next step (the kinematic body moves there
  /// with the matching linear and angular velocity).
  void set_wrist_target(const Pose& world_T_wrist);
  /// Motor position σ, clamped into [0, 1] (a non-finite value is taken as 0).
  void set_motor(double sigma);
  /// The squeeze s ∈ [0, 1] (clamped; a non-finite value is taken as 0): the motor driven on
  /// past its position command until the tendon pulls at its cap. It adds
  /// s·(λ_max − λ₁)/k_t to the tendon command t_cmd(σ), so at σ = 1, s = 1 the free-space
  /// tension is λ_max and a blocked hand's, min(λ_max, λ_max + k_t·deficit), is λ_max too:
  /// what a position-controlled motor commanded to close fully on an object ends at (its
  /// current limit). 0, the default, leaves the motor model as it was.
  void set_squeeze(double s);
  /// A force (N, world frame) applied at the object's centre of mass at every step.
  void set_object_force(const Eigen::Vector3d& force);

  /// One step of `time_step`. Returns ok(): false once the simulation is unstable (then
  /// it does nothing more).
  bool step();

  // --- state ----------------------------------------------------------------------------
  double time() const;
  long steps() const;
  bool ok() const;
  /// Empty while ok(); else what went wrong and when.
  const std::string& failure_reason() const;
  /// Marks the simulation failed with `reason` (used by callers that detect trouble).
  void fail(const std::string& reason);

  const hand::HandModel& hand() const;
  const objects::Object* object() const;
  const WorldOptions& options() const;

  Pose wrist_pose() const;
  /// The configuration q (num_dofs values): each hinge angle / its gain, clamped into the
  /// hand's limits (the stops sit `limit_margin` outside them).
  Eigen::VectorXd configuration() const;
  /// The same without the clamp.
  Eigen::VectorXd raw_configuration() const;
  /// Joint velocities q̇ (rad/s).
  Eigen::VectorXd configuration_velocity() const;
  double motor() const;
  double squeeze() const;
  /// The tendon tension λ of the last step (N·m).
  double tendon_tension() const;
  /// world_T_link for every link of the hand model (roll links: the first half-hinge).
  std::vector<Pose> link_poses() const;

  /// world_T_object (identity when there is no object).
  Pose object_pose() const;
  /// The object's centre of mass in the world.
  Eigen::Vector3d object_com() const;
  Eigen::Vector3d object_linear_velocity() const;
  Eigen::Vector3d object_angular_velocity() const;
  /// Contacts of the last step.
  const ContactSummary& contacts() const;

  /// Test hook: moves the object to `world_T_object` at rest, without any check.
  void teleport_object(const Pose& world_T_object);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The simulator's kinematics of the hand (the merged-hinge model above): world_T_link
/// for every link at configuration q. Equals forward_kinematics except for the position
/// error of rolling joints described above. Throws std::invalid_argument like
/// forward_kinematics for a bad q, or for an unsupported hand.
std::vector<Pose> simulated_link_poses(const hand::HandModel& hand, const Pose& world_T_wrist, const Eigen::VectorXd& q);

/// The stability bound of the header comment: the largest time step (s) at which the joints'
/// springs, applied explicitly against the implicit damper, stay stable,
/// 2·b / (max K + k_t·|R|²) (b = joint_damping, K, R the synergy's stiffness and transmission,
/// k_t = tendon_stiffness). 2.36 ms for the SoftHand at the defaults. Does not validate.
double max_stable_time_step(const hand::HandModel& hand, const WorldOptions& options);

}  // namespace basin::sim
