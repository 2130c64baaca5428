// The collision pass of a Simulation: the near callback, the contact joints it creates, and
// the thinning of redundant contacts (world.hpp, "Contacts"). See world_impl.h.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <ode/ode.h>

#include "basin/sim/world_impl.h"

namespace basin::sim {
namespace detail {

struct PlaneContact {
  dContactGeom geom;
  dBodyID b1, b2;
};

struct HandObjectContact {
  dContactGeom geom;
  dBodyID b1, b2;
  int link;
  Eigen::Vector3d normal_from_hand;  // unit, the direction that pushes the hand link off the object
};

}  // namespace detail

namespace {

using detail::PlaneContact;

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

// The contact buffers' element types are complete here (world_impl.h).
Simulation::Impl::Impl() = default;
Simulation::Impl::~Impl() { destroy_world(); }

void Simulation::Impl::near_callback(void* data, dGeomID g1, dGeomID g2) {
  static_cast<Impl*>(data)->collide(g1, g2);
}

void Simulation::Impl::collide(dGeomID g1, dGeomID g2) {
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
void Simulation::Impl::add_contact(const dContactGeom& g, dBodyID b1, dBodyID b2, double mu, bool pad) {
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
void Simulation::Impl::flush_plane_contacts() {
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
void Simulation::Impl::flush_hand_object_contacts() {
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

void Simulation::Impl::reset_contacts() {
  const std::size_t nl = static_cast<std::size_t>(hand->num_links());
  contacts.object_contacts_per_link.assign(nl, 0);
  contacts.table_contacts_per_link.assign(nl, 0);
  contacts.obstacle_contacts_per_link.assign(nl, 0);
  contacts.object_table_contacts = 0;
  contacts.object_obstacle_contacts = 0;
  contacts.max_depth = 0.0;
}

}  // namespace basin::sim
