// The object catalogue: two training objects (the paper's colander and saucepan), eighteen
// novel test objects (open vessels), twelve extra ones (wide shallow open objects and
// sealed bodies) and fourteen dev ones (open vessels of the test set's kinds, for deciding on
// changes; object.hpp explains the sets and the open/sealed rule), built
// procedurally from revolved wall profiles, swept tubes and boxes (mesh_builder.hpp). A
// revolved wall whose midline ends on the axis (a closed top) is a sealed body: Assembly
// keeps its thin wall for the mass and only its outer skin for the mesh.
//
// Every recipe states its real-world size, its modelled wall thickness and the density
// model. Frames: z up, bottom on z = 0, axis of revolution = z, main handle along +x.
// Walls are revolved with 40–72 angular segments, handles are 8–12-sided tubes; every
// object stays under 6000 triangles. Simulator shapes: see Assembly below.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "basin/objects/mass_properties.hpp"
#include "basin/objects/mesh_builder.hpp"
#include "basin/objects/object.hpp"
#include "basin/objects/shape.hpp"

namespace basin::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- densities (kg/m³) -----------------------------------------------------------------
// Effective densities = real density × real thickness / modelled thickness.
constexpr double kStainlessSheet = 7900.0 * 0.6 / 3.0;  // 0.6 mm stainless sheet as a 3 mm wall: 1580
constexpr double kSteelPot = 7900.0 * 1.0 / 3.0;        // 1 mm steel as a 3 mm wall: 2633
constexpr double kAluminium = 2700.0;                   // cast/pressed aluminium, real ≈ modelled 3–3.5 mm
constexpr double kCeramic = 2400.0;                     // stoneware, real thickness modelled
constexpr double kPolypropylene = 900.0;                // PP, real thickness modelled (2.5–3 mm)
constexpr double kMelamine = 1500.0;                    // melamine resin, real thickness modelled
constexpr double kGlass = 2500.0;                       // soda-lime glass, real thickness modelled
constexpr double kTerracotta = 1800.0;                  // fired clay flower pots, real thickness modelled
constexpr double kPhenolic = 1300.0;                    // solid phenolic (Bakelite) handles and knobs
constexpr double kSteelWire = 7850.0;                   // solid steel wire and rod handles
constexpr double kPet = 1380.0 * 0.3 / 1.5;             // 0.3 mm PET as a 1.5 mm wall: 276
constexpr double kTinplate = 7850.0 * 0.25 / 1.5;       // 0.25 mm tinplate as a 1.5 mm wall: 1308
constexpr double kPaperboard = 700.0 * 0.5 / 2.0;       // 0.5 mm paperboard as a 2 mm wall: 175
constexpr double kWicker = 300.0;                       // woven rattan panel, bulk density of a 6 mm weave
constexpr double kCane = 600.0;                         // solid rattan cane
constexpr double kHdpeCan = 950.0 * 1.5 / 3.0;          // 1.5 mm HDPE as a 3 mm wall: 475
constexpr double kTinplateTin = 7850.0 * 0.3 / 2.0;     // 0.3 mm tinplate as a 2 mm wall: 1178
// A hollow 0.6 mm stainless tube of radius r as a solid rod: 7900 × 2·0.6 mm / r (r = 9 mm).
constexpr double kSpoutTube = 7900.0 * 2.0 * 0.0006 / 0.009;

// ---- profile helpers -------------------------------------------------------------------

// Uniform Catmull–Rom spline through `ctrl`, `per` samples per span, end points included.
Profile smooth(const Profile& ctrl, int per) {
  Profile out;
  const int n = static_cast<int>(ctrl.size());
  for (int i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d p0 = ctrl[std::max(0, i - 1)], p1 = ctrl[i], p2 = ctrl[i + 1], p3 = ctrl[std::min(n - 1, i + 2)];
    for (int k = 0; k < per; ++k) {
      const double t = static_cast<double>(k) / per, t2 = t * t, t3 = t2 * t;
      out.push_back(0.5 * ((2.0 * p1) + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                           (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3));
    }
  }
  out.push_back(ctrl.back());
  return out;
}

Profile concat(Profile a, const Profile& b, bool skip_first_of_b = false) {
  a.insert(a.end(), b.begin() + (skip_first_of_b ? 1 : 0), b.end());
  return a;
}

// A point of a revolved wall's mid-surface at height z and angle phi, with the wall's
// outward normal there: where a handle's end is buried (half the wall's thickness deep).
struct Attach {
  Eigen::Vector3d point, normal;
};

Attach attach_on_wall(const Profile& midline, double z, double phi) {
  for (std::size_t k = 0; k + 1 < midline.size(); ++k) {
    const Eigen::Vector2d& a = midline[k];
    const Eigen::Vector2d& b = midline[k + 1];
    if (a.x() <= 0.0 || b.x() <= 0.0) continue;
    const double lo = std::min(a.y(), b.y()), hi = std::max(a.y(), b.y());
    if (z < lo || z > hi || hi - lo < 1e-9) continue;
    const double s = (z - a.y()) / (b.y() - a.y());
    const Eigen::Vector2d m = a + s * (b - a);
    const Eigen::Vector2d d = (b - a).normalized();
    const Eigen::Vector2d n(d.y(), -d.x());
    const double c = std::cos(phi), sn = std::sin(phi);
    return {Eigen::Vector3d(m.x() * c, m.x() * sn, m.y()), Eigen::Vector3d(n.x() * c, n.x() * sn, n.y()).normalized()};
  }
  throw std::logic_error("attach_on_wall: no wall at z = " + std::to_string(z));
}

// ---- assembly --------------------------------------------------------------------------

// The outer curve of a closed vessel's wall profile, from the axis at the bottom to the
// axis at the top: with the axis it bounds the solid the outer skin encloses.
Profile outer_curve(const ShellProfile& shell) {
  Profile outer;
  for (int v : shell.outer_vertex) outer.push_back(shell.polygon[v]);
  return outer;
}

// An object under construction: parts and their simulator shapes. A part has a MATERIAL
// mesh (a closed mesh of the modelled material of one density, voids included: its mass
// properties) and a SURFACE mesh (what becomes part of Object::mesh). For an open part
// the two are the same mesh. For a sealed body (object.hpp) the material mesh is the
// thin wall — outer skin plus the inward-facing skin of the hollow inside — and the
// surface mesh is the outer skin alone, a solid closed mesh.
// Open walls get wall_shapes() of their midline simplified to chords within 1.5 mm (one
// ring of boxes per chord, each about CatalogueOptions::wall_box_width wide: 7.5 mm by default); sealed walls get a stack of frusta on their outer curve
// (their inside is unreachable); tubes get capsule chains along their path simplified to
// within 1.5 mm.
// The wall box width of the make_object call running on this thread (the recipes take no
// arguments; make_object sets it around the recipe's call).
thread_local double t_wall_box_width = CatalogueOptions{}.wall_box_width;

class Assembly {
 public:
  // An open part (or a solid one): material and surface are the same closed mesh.
  void add(const cloud::TriangleMesh& mesh, double density, const std::vector<Shape>& shapes) {
    add_part(mesh, mesh, density, shapes);
  }

  // A sealed body: mass from `material` (the thin wall with its hollow), surface = `outer`.
  void add_sealed(const cloud::TriangleMesh& material, const cloud::TriangleMesh& outer, double density,
                  const std::vector<Shape>& shapes) {
    add_part(material, outer, density, shapes);
    sealed_ = true;
  }

  // A revolved wall; returns the shell for attachments. A midline that ends on the axis
  // (a closed top) is a sealed body: its surface is the revolved outer curve only.
  ShellProfile wall(const Profile& midline, double thickness, int segments, double density,
                    const std::vector<RevolveHole>& holes = {}, int rim_points = 3) {
    const ShellProfile shell = thick_profile(midline, thickness, rim_points);
    const cloud::TriangleMesh material = revolve(shell.polygon, segments, holes);
    if (shell.closed_vessel) {
      if (!holes.empty()) throw std::logic_error("Assembly::wall: a sealed wall cannot have perforations");
      const Profile outer = outer_curve(shell);
      add_sealed(material, revolve(outer, segments), density, revolved_solid_shapes(simplify(outer, 0.001), 24));
    } else {
      add(material, density,
          wall_shapes(simplify(midline, 0.0015, {1}), thickness, t_wall_box_width, 12, wall_max_boxes(t_wall_box_width)));
    }
    return shell;
  }

  // A swept handle; buried ends get cylinders instead of capsule caps.
  void tube(const Polyline& path, double radius, double density, bool start_buried, bool end_buried, int sides = 12) {
    const TubeCap c0 = start_buried ? TubeCap::Flat : TubeCap::Round;
    const TubeCap c1 = end_buried ? TubeCap::Flat : TubeCap::Round;
    add(sweep_tube(path, radius, sides, c0, c1), density,
        tube_shapes(simplify(path, 0.0015), radius, start_buried, end_buried));
  }

  Object finish(Object o) const {
    o.mesh = mesh_;
    o.shapes = shapes_;
    o.sealed = sealed_;
    apply_mass_and_bounds(o, mass_);
    o.table_T_object = Pose::identity();
    return o;
  }

 private:
  void add_part(const cloud::TriangleMesh& material, const cloud::TriangleMesh& surface, double density,
                const std::vector<Shape>& shapes) {
    mass_ += solid_mass_properties(material, density);
    mesh_.append(surface);
    shapes_.insert(shapes_.end(), shapes.begin(), shapes.end());
  }

  cloud::TriangleMesh mesh_;
  std::vector<Shape> shapes_;
  MassProperties mass_;
  bool sealed_ = false;
};

Object meta(const std::string& name, const std::string& description,
            std::vector<std::string> grasps, const std::string& material, double wall) {
  Object o;
  o.name = name;
  o.description = description;
  o.grasp_types = std::move(grasps);
  o.material = material;
  o.wall_thickness_m = wall;
  return o;  // o.friction: Object's default, the SoftHand's pads against any catalogue surface
}

// A D-shaped handle on a revolved wall from height z_top down to z_bottom at angle phi,
// reaching `reach` (Bézier control length) out from the wall.
Polyline d_handle(const Profile& midline, double z_top, double z_bottom, double phi, double reach) {
  const Attach a = attach_on_wall(midline, z_top, phi), b = attach_on_wall(midline, z_bottom, phi);
  return bezier(a.point, a.point + reach * a.normal, b.point + reach * b.normal, b.point, 18);
}

// A horizontal U loop on a revolved wall at height z, centred on angle phi, its two feet
// ±half_angle apart.
Polyline u_handle(const Profile& midline, double z, double phi, double half_angle, double reach) {
  const Attach a = attach_on_wall(midline, z, phi + half_angle), b = attach_on_wall(midline, z, phi - half_angle);
  return bezier(a.point, a.point + reach * a.normal, b.point + reach * b.normal, b.point, 16);
}

// An arch from attachment a over the top to attachment b: a stub of length `stub` along
// each wall normal, joined by a half ellipse in the vertical plane through both stubs'
// ends whose apex is at height z_apex; corners filleted.
Polyline arch_handle(const Attach& a, const Attach& b, double stub, double z_apex, double fillet) {
  const Eigen::Vector3d a1 = a.point + stub * a.normal, b1 = b.point + stub * b.normal;
  const Eigen::Vector3d centre = 0.5 * (a1 + b1);
  const Eigen::Vector3d half = 0.5 * (a1 - b1);
  const double height = z_apex - centre.z();
  Polyline raw = {a.point};
  const int n = 20;
  for (int i = 0; i <= n; ++i) {
    const double th = kPi * i / n;
    raw.push_back(centre + std::cos(th) * half + Eigen::Vector3d(0, 0, height * std::sin(th)));
  }
  raw.push_back(b.point);
  return rounded_polyline(raw, fillet, 4);
}

// ---- training objects ------------------------------------------------------------------

// Colander: a 0.6 mm stainless bowl, 24 cm across the rim, a spherical bowl (mid-surface
// radius 10.5 cm) on a flat 10 cm base, a 1.5 cm flat rim, two small U handles of 8 mm rod.
// Perforations: 4 rows of 16 holes in the bowl and a ring of slots in the base, each one
// cell of the 64-segment revolve grid (about 8 × 9 mm in the bowl, 20 × 4 mm in the base).
// The simulator shapes ignore the holes (fingertips are wider than they are).
Object colander() {
  const double t = 0.003, zb = 0.5 * t, rs = 0.105, rb = 0.05;
  const double zc = zb + std::sqrt(rs * rs - rb * rb);
  Profile mid = {{0.0, zb}, {0.03, zb}, {rb, zb}};
  const int arc_steps = 12;
  mid = concat(mid, arc(Eigen::Vector2d(0.0, zc), rs, std::atan2(zb - zc, rb), 0.0, arc_steps), true);
  mid.push_back({0.12, zc});
  const int segments = 64;
  const double z_handle = zc - 0.02;
  // Midline segment k runs from point k to k + 1: 1 is the outer ring of the base,
  // 2 .. 13 the bowl's arc, 14 the flat rim.
  const ShellProfile shell = thick_profile(mid, t, 3);
  std::vector<RevolveHole> holes;
  for (int j = 0; j < segments; j += 4) holes.push_back({shell.outer_edge(1), shell.inner_edge(1), j});
  int row = 0;
  for (int k = 3; k <= 10; k += 2, ++row) {
    if (std::max(mid[k].y(), mid[k + 1].y()) > z_handle - 0.012) continue;  // keep clear of the handles' feet
    for (int j = 0; j < segments; ++j)
      if ((j + 2 * row) % 4 == 2) holes.push_back({shell.outer_edge(k), shell.inner_edge(k), j});
  }
  Assembly as;
  as.wall(mid, t, segments, kStainlessSheet, holes);
  for (double phi : {0.0, kPi}) as.tube(u_handle(mid, z_handle, phi, 0.27, 0.035), 0.004, kSteelWire, true, true, 10);
  return as.finish(meta("colander",
                        "open: a perforated stainless colander, hemispherical bowl 24 cm across the rim, flat rim, two small side "
                        "loop handles",
                        {"rim", "pinch", "handle"},
                        "0.6 mm stainless sheet modelled as a 3 mm wall (effective 1580 kg/m^3); 8 mm steel rod handles",
                        t));
}

// Saucepan: an 18 cm aluminium pot, 10 cm tall, 3 mm walls, one long phenolic handle
// (22 mm thick, 20 cm long) rising at 12 degrees.
Object saucepan() {
  const double t = 0.003, rm = 0.09 - 0.5 * t, h = 0.10;
  const Profile mid = {{0.0, 0.5 * t}, {rm, 0.5 * t}, {rm, h - 0.5 * t}};
  Assembly as;
  as.wall(mid, t, 64, kAluminium);
  const Attach a = attach_on_wall(mid, 0.08, 0.0);
  const double rise = 12.0 * kPi / 180.0;
  const Eigen::Vector3d bend = a.point + 0.035 * a.normal;
  const Polyline path = rounded_polyline({a.point, bend, bend + 0.17 * Eigen::Vector3d(std::cos(rise), 0, std::sin(rise))}, 0.03, 5);
  as.tube(path, 0.011, kPhenolic, true, false);
  return as.finish(meta("saucepan", "open: an aluminium saucepan without its lid, 18 cm across, 10 cm deep, one long handle",
                        {"handle", "rim"}, "3 mm aluminium walls (2700 kg/m^3); solid phenolic handle (1300 kg/m^3)", t));
}

// ---- test objects ----------------------------------------------------------------------

// Mug: straight stoneware mug, 8.2 cm across, 9.5 cm tall, 4 mm walls, D handle.
Object mug_round() {
  const double t = 0.004, rm = 0.041 - 0.5 * t;
  const Profile mid = {{0.0, 0.5 * t}, {rm, 0.5 * t}, {rm, 0.095 - 0.5 * t}};
  Assembly as;
  as.wall(mid, t, 48, kCeramic);
  as.tube(d_handle(mid, 0.075, 0.027, 0.0, 0.05), 0.0055, kCeramic, true, true);
  return as.finish(meta("mug_round", "open: a straight-sided stoneware mug, 8.2 cm across, 9.5 cm tall, D handle",
                        {"handle", "rim", "pinch"}, "stoneware, 4 mm walls (2400 kg/m^3)", t));
}

// Tapered mug: a flared stoneware mug, 7 cm across the foot and 9 cm across the rim,
// 12 cm tall, with a tall narrow handle.
Object mug_tapered() {
  const double t = 0.004;
  const Profile mid = {{0.0, 0.5 * t}, {0.033, 0.5 * t}, {0.043, 0.12 - 0.5 * t}};
  Assembly as;
  as.wall(mid, t, 48, kCeramic);
  as.tube(d_handle(mid, 0.10, 0.025, 0.0, 0.04), 0.006, kCeramic, true, true);
  return as.finish(meta("mug_tapered", "open: a flared stoneware mug, 9 cm across the rim, 12 cm tall, tall loop handle",
                        {"handle", "rim", "pinch"}, "stoneware, 4 mm walls (2400 kg/m^3)", t));
}

// Cup: a tall drinking glass, 6 cm across the base, 7.4 cm across the rim, 14 cm tall.
Object cup() {
  const double t = 0.003;
  const Profile mid = {{0.0, 0.5 * t}, {0.0285, 0.5 * t}, {0.0355, 0.14 - 0.5 * t}};
  Assembly as;
  as.wall(mid, t, 48, kGlass);
  return as.finish(meta("cup", "open: a tall drinking glass without handle, 7.4 cm across the rim, 14 cm tall",
                        {"rim", "pinch"}, "soda-lime glass, 3 mm walls (2500 kg/m^3)", t));
}

// Soup bowl: a stoneware bowl 15 cm across, 6.5 cm deep, elliptical profile.
Object bowl_small() {
  const double t = 0.004, zb = 0.5 * t;
  Profile mid = {{0.0, zb}};
  const int n = 10;
  for (int i = 0; i <= n; ++i) {
    const double s = 0.5 * kPi * i / n;
    mid.push_back({0.033 + 0.040 * std::sin(s), zb + 0.061 * (1.0 - std::cos(s))});
  }
  Assembly as;
  as.wall(mid, t, 56, kCeramic);
  return as.finish(meta("bowl_small", "open: a stoneware soup bowl, 15 cm across, 6.5 cm deep",
                        {"rim", "pinch"}, "stoneware, 4 mm walls (2400 kg/m^3)", t));
}

// Mixing bowl: a melamine bowl 29 cm across and 13 cm deep with a flat rolled lip.
Object bowl_large() {
  const double t = 0.004, zb = 0.5 * t;
  Profile mid = {{0.0, zb}};
  const int n = 12;
  for (int i = 0; i <= n; ++i) {
    const double s = 0.5 * kPi * i / n;
    mid.push_back({0.07 + 0.065 * std::sin(s), zb + 0.12 * (1.0 - std::cos(s))});
  }
  mid.push_back({0.143, mid.back().y() + 0.004});
  Assembly as;
  as.wall(mid, t, 64, kMelamine);
  return as.finish(meta("bowl_large", "open: a melamine mixing bowl, 29 cm across, 13 cm deep, narrow flat lip",
                        {"rim", "pinch"}, "melamine, 4 mm walls (1500 kg/m^3)", t));
}

// Stock pot: a 24 cm steel stock pot, 25 cm tall, two U handles of 12 mm rod.
Object stock_pot() {
  const double t = 0.003, rm = 0.12 - 0.5 * t;
  const Profile mid = {{0.0, 0.5 * t}, {rm, 0.5 * t}, {rm, 0.25 - 0.5 * t}};
  Assembly as;
  as.wall(mid, t, 72, kSteelPot);
  for (double phi : {0.0, kPi}) as.tube(u_handle(mid, 0.22, phi, 0.32, 0.045), 0.006, kSteelWire, true, true);
  return as.finish(meta("stock_pot", "open: a large steel stock pot without its lid, 24 cm across, 25 cm tall, two side loop handles",
                        {"handle", "rim"}, "1 mm steel modelled as a 3 mm wall (effective 2633 kg/m^3); 12 mm steel rod handles",
                        t));
}

// Jug: a stoneware pitcher, 13 cm across the belly, 20.5 cm tall, large D handle.
Object jug() {
  const double t = 0.003, zb = 0.5 * t;
  const Profile ctrl = {{0.058, zb}, {0.063, 0.010}, {0.066, 0.04}, {0.066, 0.09}, {0.061, 0.14},
                        {0.056, 0.17}, {0.058, 0.19}, {0.065, 0.205 - 0.5 * t}};
  const Profile mid = concat({{0.0, zb}}, smooth(ctrl, 2));
  Assembly as;
  as.wall(mid, t, 56, kCeramic);
  as.tube(d_handle(mid, 0.175, 0.06, 0.0, 0.065), 0.008, kCeramic, true, true);
  return as.finish(meta("jug", "open: a stoneware water jug, 13 cm across the belly, 20.5 cm tall, large D handle",
                        {"handle", "rim"}, "stoneware, 3 mm walls (2400 kg/m^3)", t));
}

// Kettle: a closed stovetop kettle, 19 cm across, 18.5 cm tall body with a lid knob, an
// arched phenolic handle over the top and a spout.
Object kettle() {
  const double t = 0.003;
  const Profile mid = {{0.0, 0.0015},  {0.086, 0.0015}, {0.092, 0.004},  {0.095, 0.012},  {0.096, 0.03},
                       {0.0955, 0.05}, {0.094, 0.07},   {0.09, 0.09},    {0.085, 0.108},  {0.078, 0.124},
                       {0.07, 0.138},  {0.061, 0.15},   {0.053, 0.159},  {0.05, 0.163},   {0.046, 0.168},
                       {0.037, 0.175}, {0.026, 0.18},   {0.014, 0.1835}, {0.0, 0.1835}};
  Assembly as;
  as.wall(mid, t, 40, kStainlessSheet);
  // Knob: a small solid of revolution whose base sits inside the lid wall.
  const Profile knob = {{0.0, 0.183}, {0.011, 0.183}, {0.011, 0.193}, {0.008, 0.197}, {0.0, 0.198}};
  as.add(revolve(knob, 24), kPhenolic,
         {make_cylinder(Eigen::Vector3d(0, 0, 0.183), Eigen::Vector3d(0, 0, 0.198), 0.0112)});
  // Handle arch from the front shoulder over the lid to the back shoulder.
  as.tube(arch_handle(attach_on_wall(mid, 0.13, 0.0), attach_on_wall(mid, 0.13, kPi), 0.02, 0.28, 0.02), 0.01,
          kPhenolic, true, true);
  // Spout: out from the belly, then up and away (a solid tube; a real spout is hollow).
  const Attach s = attach_on_wall(mid, 0.06, 0.0);
  const Eigen::Vector3d s1 = s.point + 0.02 * s.normal;
  const double up = 50.0 * kPi / 180.0;
  as.tube(rounded_polyline({s.point, s1, s1 + 0.09 * Eigen::Vector3d(std::cos(up), 0, std::sin(up))}, 0.02, 4), 0.009,
          kSpoutTube, true, false);
  return as.finish(meta("kettle",
                        "sealed: a stovetop kettle with its lid on, 19 cm across, arched handle over the lid, spout at the front",
                        {"handle"}, "0.6 mm stainless sheet as a 3 mm wall (effective 1580 kg/m^3); phenolic handle and knob",
                        t));
}

// Bucket: a 10-litre polypropylene bucket, 23 cm across the top, 29 cm tall, with a raised
// steel-wire bail handle.
Object bucket() {
  const double t = 0.003;
  const Profile mid = {{0.0, 0.5 * t}, {0.095 - 0.5 * t, 0.5 * t}, {0.115 - 0.5 * t, 0.29 - 0.5 * t}};
  Assembly as;
  as.wall(mid, t, 72, kPolypropylene);
  as.tube(arch_handle(attach_on_wall(mid, 0.265, 0.5 * kPi), attach_on_wall(mid, 0.265, -0.5 * kPi), 0.012, 0.40, 0.015),
          0.0035, kSteelWire, true, true, 10);
  return as.finish(meta("bucket", "open: a plastic bucket, 23 cm across the top, 29 cm tall, raised wire bail handle",
                        {"handle", "rim"}, "polypropylene, 3 mm walls (900 kg/m^3); 7 mm steel wire bail", t));
}

// Frying pan: a 26 cm aluminium pan, 5.5 cm deep with flared sides, 20 cm phenolic handle.
Object frying_pan() {
  const double t = 0.0035, zb = 0.5 * t;
  const Profile ctrl = {{0.10, zb}, {0.108, 0.006}, {0.116, 0.016}, {0.123, 0.03}, {0.128, 0.045}, {0.1305, 0.0535}};
  const Profile mid = concat({{0.0, zb}}, smooth(ctrl, 2));
  Assembly as;
  as.wall(mid, t, 72, kAluminium);
  const Attach a = attach_on_wall(mid, 0.03, 0.0);
  const Eigen::Vector3d bend = a.point + 0.025 * a.normal;
  const double rise = 10.0 * kPi / 180.0;
  as.tube(rounded_polyline({a.point, bend, bend + 0.2 * Eigen::Vector3d(std::cos(rise), 0, std::sin(rise))}, 0.03, 5),
          0.012, kPhenolic, true, false);
  return as.finish(meta("frying_pan", "open: an aluminium frying pan, 26 cm across, 5.5 cm deep, long handle",
                        {"handle"}, "3.5 mm aluminium walls (2700 kg/m^3); solid phenolic handle (1300 kg/m^3)", t));
}

// Plate: a stoneware dinner plate, 27 cm across, 2.6 cm tall, 5 mm thick.
Object plate() {
  const double t = 0.005, zb = 0.5 * t;
  const Profile ctrl = {{0.08, zb}, {0.09, 0.004}, {0.10, 0.008}, {0.11, 0.014}, {0.12, 0.018}, {0.132, 0.021}};
  const Profile mid = concat({{0.0, zb}}, smooth(ctrl, 2));
  Assembly as;
  as.wall(mid, t, 72, kCeramic);
  return as.finish(meta("plate", "open: a stoneware dinner plate, 27 cm across", {"pinch", "rim"},
                        "stoneware, 5 mm thick (2400 kg/m^3)", t));
}

// Box: an empty paperboard box (a cereal box), 20 × 8 × 25 cm.
Object box() {
  const double t = 0.002;
  const Eigen::Vector3d size(0.20, 0.08, 0.25);
  const Pose centre(Eigen::Vector3d(0, 0, 0.5 * size.z()), Eigen::Quaterniond::Identity());
  const cloud::TriangleMesh outer = transformed(box_mesh(size, 0.02), centre);
  cloud::TriangleMesh material = outer;
  material.append(flipped(transformed(box_mesh(size - Eigen::Vector3d::Constant(2 * t), 0.02), centre)));
  Assembly as;
  as.add_sealed(material, outer, kPaperboard, {make_box(centre, size)});
  return as.finish(meta("box", "sealed: an empty closed paperboard box, 20 x 8 x 25 cm", {"pinch"},
                        "0.5 mm paperboard modelled as a 2 mm wall (effective 175 kg/m^3), hollow", t));
}

// Bottle: an empty, capped 0.5 l PET water bottle, 6.6 cm across, 21.5 cm tall.
Object bottle() {
  const double t = 0.0015, h = 0.5 * t;
  Profile mid = {{0.0, h}, {0.033 - h, h}, {0.033 - h, 0.135}};
  const Profile shoulder = smooth({{0.033 - h, 0.135}, {0.031, 0.155}, {0.024, 0.172}, {0.0165, 0.183}, {0.0125, 0.19}}, 3);
  mid = concat(mid, shoulder, true);
  for (const Eigen::Vector2d& p : Profile{{0.0125, 0.196}, {0.0155, 0.196}, {0.0155, 0.215 - h}, {0.0, 0.215 - h}})
    mid.push_back(p);
  Assembly as;
  as.wall(mid, t, 48, kPet);
  return as.finish(meta("bottle", "sealed: an empty capped 0.5 l plastic water bottle, 6.6 cm across, 21.5 cm tall",
                        {"pinch"}, "0.3 mm PET modelled as a 1.5 mm wall (effective 276 kg/m^3), hollow", t));
}

// Can: an empty sealed steel food can, 6.6 cm across, 12.2 cm tall (the analytic check:
// a hollow cylinder).
Object can() {
  const double t = 0.0015, h = 0.5 * t, r = 0.033, height = 0.122;
  const Profile mid = {{0.0, h}, {r - h, h}, {r - h, height - h}, {0.0, height - h}};
  Assembly as;
  as.wall(mid, t, 48, kTinplate);
  return as.finish(meta("can", "sealed: an empty sealed steel food can, 6.6 cm across, 12.2 cm tall", {"pinch"},
                        "0.25 mm tinplate modelled as a 1.5 mm wall (effective 1308 kg/m^3), hollow", t));
}

// Vase: a stoneware vase, 15 cm across the belly, 25 cm tall, a narrow neck and a lip.
Object vase() {
  const double t = 0.004, zb = 0.5 * t;
  const Profile ctrl = {{0.04, zb},  {0.05, 0.02}, {0.068, 0.06}, {0.072, 0.09}, {0.062, 0.13},
                        {0.04, 0.17}, {0.03, 0.20}, {0.032, 0.225}, {0.04, 0.25 - 0.5 * t}};
  const Profile mid = concat({{0.0, zb}}, smooth(ctrl, 2));
  Assembly as;
  as.wall(mid, t, 56, kCeramic);
  return as.finish(meta("vase", "open: a stoneware vase, 15 cm across the belly, 25 cm tall, narrow neck with a lip",
                        {"rim", "pinch"}, "stoneware, 4 mm walls (2400 kg/m^3)", t));
}

// Basket: a rectangular wicker basket, 32 × 22 × 12 cm, 6 mm walls, with an arched handle
// across its width.
Object basket() {
  const double t = 0.006, lx = 0.32, ly = 0.22, lz = 0.12;
  Assembly as;
  auto panel = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
    const Pose pose(centre, Eigen::Quaterniond::Identity());
    as.add(transformed(box_mesh(size, 0.02), pose), kWicker, {make_box(pose, size)});
  };
  panel(Eigen::Vector3d(0, 0, 0.5 * t), Eigen::Vector3d(lx, ly, t));
  const double wall_h = lz - t, wall_z = t + 0.5 * wall_h;
  for (double s : {-1.0, 1.0}) {
    panel(Eigen::Vector3d(0, s * (0.5 * ly - 0.5 * t), wall_z), Eigen::Vector3d(lx, t, wall_h));
    panel(Eigen::Vector3d(s * (0.5 * lx - 0.5 * t), 0, wall_z), Eigen::Vector3d(t, ly - 2 * t, wall_h));
  }
  const Attach a{Eigen::Vector3d(0, -0.5 * ly + 0.5 * t, 0.09), -Eigen::Vector3d::UnitY()};
  const Attach b{Eigen::Vector3d(0, 0.5 * ly - 0.5 * t, 0.09), Eigen::Vector3d::UnitY()};
  as.tube(arch_handle(a, b, 0.015, 0.25, 0.02), 0.008, kCane, true, true);
  return as.finish(meta("basket", "open: a rectangular wicker basket, 32 x 22 x 12 cm, arched handle across the top",
                        {"handle", "rim"}, "woven rattan, 6 mm panels (bulk 300 kg/m^3); solid cane handle (600 kg/m^3)",
                        t));
}

// Teapot: a closed stoneware teapot, 15 cm across the belly, 13 cm tall with its lid and
// knob, a D handle at the back and a spout at the front.
Object teapot() {
  const double t = 0.004, zb = 0.5 * t;
  const Profile belly = smooth({{0.055, zb}, {0.066, 0.012}, {0.074, 0.04}, {0.073, 0.07}, {0.062, 0.095},
                                {0.048, 0.108}, {0.044, 0.112}},
                               2);
  Profile mid = concat({{0.0, zb}}, belly);
  for (const Eigen::Vector2d& p : Profile{{0.040, 0.118}, {0.030, 0.124}, {0.015, 0.127}, {0.0, 0.127}}) mid.push_back(p);
  Assembly as;
  as.wall(mid, t, 48, kCeramic);
  const Profile knob = {{0.0, 0.126}, {0.009, 0.126}, {0.009, 0.133}, {0.006, 0.137}, {0.0, 0.138}};
  as.add(revolve(knob, 20), kCeramic, {make_cylinder(Eigen::Vector3d(0, 0, 0.126), Eigen::Vector3d(0, 0, 0.138), 0.0092)});
  as.tube(d_handle(mid, 0.095, 0.03, kPi, 0.06), 0.007, kCeramic, true, true);
  // Spout: an S curve from the lower belly to above the lid line (solid; a real spout is a
  // 4 mm ceramic tube: effective density 2400 × (1 − (5/9)²)).
  const Attach s = attach_on_wall(mid, 0.035, 0.0);
  as.tube(bezier(s.point, s.point + 0.05 * s.normal, s.point + Eigen::Vector3d(0.06, 0, 0.07), s.point + Eigen::Vector3d(0.085, 0, 0.095), 14),
          0.009, kCeramic * (1.0 - 25.0 / 81.0), true, false);
  return as.finish(meta("teapot", "sealed: a stoneware teapot with its lid on, 15 cm across, knob, side handle, spout",
                        {"handle"}, "stoneware, 4 mm walls (2400 kg/m^3), hollow", t));
}

// Watering can: a 5-litre plastic can, 16 cm across, 22 cm tall, whose top is a flat
// shoulder ring around a 10 cm filling opening (open: its inside is real surface), a long
// spout low at the front and a carrying handle from the front of the shoulder ring over the
// opening to the back wall.
Object watering_can() {
  const double t = 0.003, h = 0.5 * t, r = 0.08, height = 0.22, r_open = 0.05;
  const Profile mid = {{0.0, h}, {r - h, h}, {r - h, height - h}, {r_open, height - h}};
  Assembly as;
  as.wall(mid, t, 56, kPolypropylene);
  const double up = 40.0 * kPi / 180.0;
  const Attach s = attach_on_wall(mid, 0.03, 0.0);
  const Eigen::Vector3d s1 = s.point + 0.02 * s.normal;
  as.tube(rounded_polyline({s.point, s1, s1 + 0.30 * Eigen::Vector3d(std::cos(up), 0, std::sin(up))}, 0.03, 5), 0.01,
          kPolypropylene * 0.5, true, false);
  const Attach top{Eigen::Vector3d(0.066, 0, height - h), Eigen::Vector3d::UnitZ()};
  const Attach back = attach_on_wall(mid, 0.17, kPi);
  as.tube(bezier(top.point, top.point + 0.12 * top.normal, back.point + 0.12 * back.normal, back.point, 18), 0.011,
          kPolypropylene, true, true);
  return as.finish(meta("watering_can",
                        "open: a plastic watering can, 16 cm across, 22 cm tall, 10 cm filling opening in the top, long "
                        "spout, carrying handle over the opening",
                        {"handle", "rim"}, "polypropylene, 3 mm walls (900 kg/m^3); spout a 3 mm tube (effective 450 kg/m^3)",
                        t));
}

// Jerrycan: an empty 10-litre plastic jerrycan, 25 × 13 × 30 cm, a carrying handle moulded
// along the top and a screw cap at one corner.
Object jerrycan() {
  const double t = 0.003;
  const Eigen::Vector3d size(0.25, 0.13, 0.30);
  const Pose centre(Eigen::Vector3d(0, 0, 0.5 * size.z()), Eigen::Quaterniond::Identity());
  const cloud::TriangleMesh outer = transformed(box_mesh(size, 0.025), centre);
  cloud::TriangleMesh material = outer;
  material.append(flipped(transformed(box_mesh(size - Eigen::Vector3d::Constant(2 * t), 0.025), centre)));
  Assembly as;
  as.add_sealed(material, outer, kHdpeCan, {make_box(centre, size)});
  const double z_top = size.z() - 0.5 * t;
  const Attach a{Eigen::Vector3d(-0.075, 0, z_top), Eigen::Vector3d::UnitZ()};
  const Attach b{Eigen::Vector3d(0.045, 0, z_top), Eigen::Vector3d::UnitZ()};
  as.tube(arch_handle(a, b, 0.01, size.z() + 0.05, 0.015), 0.012, kPolypropylene, true, true);
  const Profile cap = {{0.0, z_top}, {0.02, z_top}, {0.02, size.z() + 0.03}, {0.0, size.z() + 0.03}};
  const Pose corner(Eigen::Vector3d(0.095, 0, 0), Eigen::Quaterniond::Identity());
  as.add(transformed(revolve(cap, 24), corner), kPolypropylene,
         {make_cylinder(Eigen::Vector3d(0.095, 0, z_top), Eigen::Vector3d(0.095, 0, size.z() + 0.03), 0.02)});
  return as.finish(meta("jerrycan", "sealed: an empty capped plastic jerrycan, 25 x 13 x 30 cm, carrying handle along the top",
                        {"handle"}, "1.5 mm HDPE modelled as a 3 mm wall (effective 475 kg/m^3), hollow; solid handle", t));
}

// Paint tin: an empty, closed 4-litre tin, 17 cm across, 19 cm tall, a chime rim around the
// recessed lid and a raised wire bail. Its simulator shape is one cylinder up to the
// chime's top (the 8 mm recess of the lid is filled in).
Object paint_tin() {
  const double t = 0.002, h = 0.5 * t, r = 0.085, height = 0.19;
  const Profile mid = {{0.0, h},
                       {r - h, h},
                       {r - h, height - h},
                       {r - h, height + 0.004},
                       {r - 0.006, height + 0.004},
                       {r - 0.006, height - 0.004},
                       {0.0, height - 0.004}};
  const ShellProfile shell = thick_profile(mid, t, 0);
  Assembly as;
  as.add_sealed(revolve(shell.polygon, 64), revolve(outer_curve(shell), 64), kTinplateTin,
                {make_cylinder(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, height + 0.004 + h), r)});
  as.tube(arch_handle(attach_on_wall(mid, height - 0.02, 0.5 * kPi), attach_on_wall(mid, height - 0.02, -0.5 * kPi), 0.008,
                      height + 0.10, 0.012),
          0.0025, kSteelWire, true, true, 8);
  return as.finish(meta("paint_tin", "sealed: a closed (lidded) paint tin, 17 cm across, 19 cm tall, chime rim, raised wire bail",
                        {"handle", "pinch"}, "0.3 mm tinplate modelled as a 2 mm wall (effective 1178 kg/m^3), hollow", t));
}

// Jar: an open glass storage jar, 10 cm across, 16.5 cm tall, with a 7 cm threaded mouth.
Object jar() {
  const double t = 0.004, zb = 0.5 * t;
  const Profile ctrl = {{0.046, zb}, {0.049, 0.008}, {0.05, 0.03}, {0.05, 0.11}, {0.047, 0.128},
                        {0.038, 0.142}, {0.034, 0.15}, {0.034, 0.156}, {0.037, 0.159}, {0.034, 0.163}};
  const Profile mid = concat({{0.0, zb}}, smooth(ctrl, 2));
  Assembly as;
  as.wall(mid, t, 48, kGlass);
  return as.finish(meta("jar", "open: a glass storage jar without its lid, 10 cm across, 16.5 cm tall, threaded 7 cm mouth",
                        {"rim", "pinch"}, "soda-lime glass, 4 mm walls (2500 kg/m^3)", t));
}

// ---- further open test objects: deep vessels -------------------------------------------
// Deep open vessels show a single view little of their inside: the near inner wall hides
// behind the rim and the bottom behind the near wall.

// Coffee tin: an opened tinplate coffee tin (its lid removed), 10 cm across, 15 cm tall,
// with a rolled bead round the rim.
Object coffee_tin() {
  const double t = 0.002, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.05 - h, h}, {0.05 - h, 0.15 - h}};
  Assembly as;
  as.wall(mid, t, 56, kTinplateTin);
  return as.finish(meta("coffee_tin", "open: an opened coffee tin without its lid, 10 cm across, 15 cm tall",
                        {"rim", "pinch"}, "0.3 mm tinplate modelled as a 2 mm wall (effective 1178 kg/m^3)", t));
}

// Flower pot: a tall ("long tom") terracotta pot, 10 cm across the base, 13.2 cm across
// the collar, 17.5 cm tall; the collar (the thick band round the top) is a 7 mm ledge and
// a 3.5 cm band.
Object flower_pot() {
  const double t = 0.006, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.05 - h, h}, {0.057 - h, 0.14}, {0.064 - h, 0.14}, {0.066 - h, 0.175 - h}};
  Assembly as;
  as.wall(mid, t, 56, kTerracotta);
  return as.finish(meta("flower_pot", "open: a tall terracotta flower pot, 13 cm across the collar, 17.5 cm tall",
                        {"rim", "pinch"}, "terracotta, 6 mm walls (1800 kg/m^3)", t));
}

// Pitcher: a 1.5-litre glass water pitcher, 11 cm across the base, 24 cm tall, slightly
// waisted with a flared lip, a large D handle.
Object pitcher() {
  const double t = 0.003, h = 0.5 * t;
  const Profile mid = concat({{0.0, h}, {0.054, h}}, smooth({{0.0555, 0.01}, {0.053, 0.10}, {0.049, 0.20}, {0.053, 0.24 - h}}, 3));
  Assembly as;
  as.wall(mid, t, 56, kGlass);
  as.tube(d_handle(mid, 0.205, 0.06, 0.0, 0.075), 0.009, kGlass, true, true);
  return as.finish(meta("pitcher", "open: a glass water pitcher, 11 cm across, 24 cm tall, large D handle",
                        {"handle", "rim"}, "soda-lime glass, 3 mm walls (2500 kg/m^3); solid glass handle", t));
}

// Waste bin: a round polypropylene waste-paper bin, 17 cm across the base, 21 cm across the
// top, 32 cm tall, with an outward lip.
Object waste_bin() {
  const double t = 0.003, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.085 - h, h}, {0.105 - h, 0.315}, {0.112, 0.32 - h}};
  Assembly as;
  as.wall(mid, t, 72, kPolypropylene);
  return as.finish(meta("waste_bin", "open: a plastic waste-paper bin, 21 cm across the top, 32 cm tall, outward lip",
                        {"rim", "pinch"}, "polypropylene, 3 mm walls (900 kg/m^3)", t));
}

// Beer stein: a half-litre stoneware stein, 8.4 cm across the foot, 9 cm across the rim,
// 15.5 cm tall, 5 mm walls, a thick D handle.
Object beer_stein() {
  const double t = 0.005, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.042 - h, h}, {0.045 - h, 0.155 - h}};
  Assembly as;
  as.wall(mid, t, 48, kCeramic);
  as.tube(d_handle(mid, 0.13, 0.04, 0.0, 0.06), 0.008, kCeramic, true, true);
  return as.finish(meta("beer_stein", "open: a stoneware beer stein, 9 cm across, 15.5 cm tall, thick D handle",
                        {"handle", "rim"}, "stoneware, 5 mm walls (2400 kg/m^3)", t));
}

// Measuring jug: a 1-litre polypropylene measuring jug, 11 cm across the base, 12.4 cm
// across the rim, 15 cm tall, an open D handle.
Object measuring_jug() {
  const double t = 0.003, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.055 - h, h}, {0.062 - h, 0.15 - h}};
  Assembly as;
  as.wall(mid, t, 56, kPolypropylene);
  as.tube(d_handle(mid, 0.13, 0.035, 0.0, 0.06), 0.0085, kPolypropylene, true, true);
  return as.finish(meta("measuring_jug", "open: a plastic 1-litre measuring jug, 12.4 cm across the rim, 15 cm tall, D handle",
                        {"handle", "rim"}, "polypropylene, 3 mm walls (900 kg/m^3); solid handle", t));
}

// Ice bucket: a stainless-steel ice bucket, 15 cm across the base, 18 cm across the rim,
// 20 cm tall, two ring handles of 6 mm rod high on its sides.
Object ice_bucket() {
  const double t = 0.003, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.075 - h, h}, {0.09 - h, 0.20 - h}};
  Assembly as;
  as.wall(mid, t, 64, kStainlessSheet);
  for (double phi : {0.0, kPi}) as.tube(u_handle(mid, 0.165, phi, 0.25, 0.04), 0.003, kSteelWire, true, true, 10);
  return as.finish(meta("ice_bucket", "open: a stainless-steel ice bucket, 18 cm across, 20 cm tall, two side ring handles",
                        {"handle", "rim"}, "0.6 mm stainless sheet modelled as a 3 mm wall (effective 1580 kg/m^3); 6 mm steel rod handles",
                        t));
}

// Utensil crock: a stoneware utensil holder, 12 cm across the belly, 17.5 cm tall, slightly
// bellied, 6 mm walls.
Object crock() {
  const double t = 0.006, h = 0.5 * t;
  const Profile mid = concat({{0.0, h}}, smooth({{0.051 - h, h}, {0.056, 0.03}, {0.058, 0.09}, {0.055, 0.15}, {0.057, 0.175 - h}}, 3));
  Assembly as;
  as.wall(mid, t, 56, kCeramic);
  return as.finish(meta("crock", "open: a stoneware utensil crock, 12 cm across, 17.5 cm tall", {"rim", "pinch"},
                        "stoneware, 6 mm walls (2400 kg/m^3)", t));
}

// Carafe: a glass coffee carafe, 13 cm across the belly, 18 cm tall, an 8.5 cm neck with a
// flared lip and a D handle from the neck to the belly.
Object carafe() {
  const double t = 0.003, h = 0.5 * t;
  const Profile mid = concat({{0.0, h}}, smooth({{0.058, h}, {0.064, 0.015}, {0.066, 0.05}, {0.060, 0.09}, {0.045, 0.13},
                                                  {0.042, 0.16}, {0.046, 0.18 - h}}, 3));
  Assembly as;
  as.wall(mid, t, 56, kGlass);
  as.tube(d_handle(mid, 0.155, 0.06, 0.0, 0.07), 0.008, kPolypropylene, true, true);
  return as.finish(meta("carafe", "open: a glass coffee carafe, 13 cm across the belly, 18 cm tall, narrow neck, D handle",
                        {"handle", "rim"}, "soda-lime glass, 3 mm walls (2500 kg/m^3); solid plastic handle (900 kg/m^3)", t));
}

// ---- development objects ---------------------------------------------------------------
// Open vessels of the test set's kinds (mugs, a tankard, a jug, pots with side handles, a
// pail, a glass, a jar, a planter, a bin, a vase), none of them a test object, at the sizes and materials of real
// ones: the set a change is decided on before the test set is measured (`--objects dev`).
// Like the test objects, each one's default view sees under 30 % of its surface.

// Tea mug: a wide, low stoneware mug, 9.6 cm across, 9 cm tall, 4 mm walls, D handle.
Object tea_mug() {
  const double t = 0.004, h = 0.5 * t, rm = 0.048 - h;
  const Profile mid = {{0.0, h}, {rm, h}, {rm, 0.09 - h}};
  Assembly as;
  as.wall(mid, t, 48, kCeramic);
  as.tube(d_handle(mid, 0.068, 0.022, 0.0, 0.045), 0.0055, kCeramic, true, true);
  return as.finish(meta("tea_mug", "open: a wide, low stoneware mug, 9.6 cm across, 9 cm tall, D handle",
                        {"handle", "rim", "pinch"}, "stoneware, 4 mm walls (2400 kg/m^3)", t));
}

// Conical mug: a stoneware mug narrowing upwards, 9 cm across the foot, 7.6 cm across the
// rim, 10.5 cm tall, D handle.
Object conical_mug() {
  const double t = 0.004, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.045 - h, h}, {0.038 - h, 0.105 - h}};
  Assembly as;
  as.wall(mid, t, 48, kCeramic);
  as.tube(d_handle(mid, 0.088, 0.03, 0.0, 0.05), 0.006, kCeramic, true, true);
  return as.finish(meta("conical_mug", "open: a stoneware mug narrowing upwards, 7.6 cm across the rim, 10.5 cm tall, D handle",
                        {"handle", "rim", "pinch"}, "stoneware, 4 mm walls (2400 kg/m^3)", t));
}

// Tankard: a glass beer tankard, 8.6 cm across, 13.5 cm tall, 5 mm walls, thick D handle.
Object tankard() {
  const double t = 0.005, h = 0.5 * t, rm = 0.043 - h;
  const Profile mid = {{0.0, h}, {rm, h}, {rm, 0.135 - h}};
  Assembly as;
  as.wall(mid, t, 48, kGlass);
  as.tube(d_handle(mid, 0.115, 0.03, 0.0, 0.055), 0.0085, kGlass, true, true);
  return as.finish(meta("tankard", "open: a glass beer tankard, 8.6 cm across, 13.5 cm tall, thick D handle",
                        {"handle", "rim"}, "soda-lime glass, 5 mm walls (2500 kg/m^3); solid glass handle", t));
}

// Milk jug: a stainless-steel frothing jug, 8 cm across the base, 9 cm across the rim,
// 13 cm tall, an open D handle of folded sheet (modelled as a solid tube).
Object milk_jug() {
  const double t = 0.003, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.04 - h, h}, {0.045 - h, 0.13 - h}};
  Assembly as;
  as.wall(mid, t, 56, kStainlessSheet);
  as.tube(d_handle(mid, 0.115, 0.035, 0.0, 0.055), 0.006, kStainlessSheet, true, true);
  return as.finish(meta("milk_jug", "open: a stainless-steel milk jug, 9 cm across the rim, 13 cm tall, D handle",
                        {"handle", "rim"}, "0.6 mm stainless sheet as a 3 mm wall (effective 1580 kg/m^3)", t));
}

// Sauce pot: a 16 cm steel pot, 14 cm tall, two U handles of 10 mm rod.
Object sauce_pot() {
  const double t = 0.003, rm = 0.08 - 0.5 * t;
  const Profile mid = {{0.0, 0.5 * t}, {rm, 0.5 * t}, {rm, 0.14 - 0.5 * t}};
  Assembly as;
  as.wall(mid, t, 64, kSteelPot);
  for (double phi : {0.0, kPi}) as.tube(u_handle(mid, 0.12, phi, 0.3, 0.035), 0.005, kSteelWire, true, true);
  return as.finish(meta("sauce_pot", "open: a steel pot without its lid, 16 cm across, 14 cm tall, two side loop handles",
                        {"handle", "rim"}, "1 mm steel modelled as a 3 mm wall (effective 2633 kg/m^3); 10 mm steel rod handles",
                        t));
}

// Wine cooler: a stainless-steel bottle cooler, 12.5 cm across, 21 cm tall, a rolled rim,
// two small ring handles of 6 mm rod.
Object wine_cooler() {
  const double t = 0.003, h = 0.5 * t, rm = 0.0625 - h;
  const Profile mid = {{0.0, h}, {rm, h}, {rm, 0.205}, {rm + 0.004, 0.21 - h}};
  Assembly as;
  as.wall(mid, t, 56, kStainlessSheet);
  for (double phi : {0.0, kPi}) as.tube(u_handle(mid, 0.17, phi, 0.3, 0.03), 0.003, kSteelWire, true, true, 10);
  return as.finish(meta("wine_cooler", "open: a stainless-steel wine cooler, 12.5 cm across, 21 cm tall, two side ring handles",
                        {"handle", "rim"}, "0.6 mm stainless sheet modelled as a 3 mm wall (effective 1580 kg/m^3); 6 mm steel rod handles",
                        t));
}

// Pail: a 5-litre polypropylene pail, 16 cm across the base, 19 cm across the top, 24 cm
// tall, a raised steel-wire bail.
Object pail() {
  const double t = 0.003;
  const Profile mid = {{0.0, 0.5 * t}, {0.08 - 0.5 * t, 0.5 * t}, {0.095 - 0.5 * t, 0.24 - 0.5 * t}};
  Assembly as;
  as.wall(mid, t, 64, kPolypropylene);
  as.tube(arch_handle(attach_on_wall(mid, 0.22, 0.5 * kPi), attach_on_wall(mid, 0.22, -0.5 * kPi), 0.012, 0.34, 0.015),
          0.0035, kSteelWire, true, true, 10);
  return as.finish(meta("pail", "open: a plastic pail, 19 cm across the top, 24 cm tall, raised wire bail handle",
                        {"handle", "rim"}, "polypropylene, 3 mm walls (900 kg/m^3); 7 mm steel wire bail", t));
}

// Tumbler: a glass tumbler, 6.6 cm across the base, 7.6 cm across the rim, 11.5 cm tall.
Object tumbler() {
  const double t = 0.003, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.033 - h, h}, {0.038 - h, 0.115 - h}};
  Assembly as;
  as.wall(mid, t, 48, kGlass);
  return as.finish(meta("tumbler", "open: a glass tumbler without handle, 7.6 cm across the rim, 11.5 cm tall",
                        {"rim", "pinch"}, "soda-lime glass, 3 mm walls (2500 kg/m^3)", t));
}

// Storage jar: a straight glass jar without its lid, 11 cm across, 13 cm tall, a 9 cm
// mouth.
Object storage_jar() {
  const double t = 0.004, zb = 0.5 * t;
  const Profile ctrl = {{0.051, zb}, {0.054, 0.008}, {0.055, 0.03}, {0.055, 0.10}, {0.051, 0.113}, {0.046, 0.12},
                        {0.046, 0.13 - zb}};
  const Profile mid = concat({{0.0, zb}}, smooth(ctrl, 2));
  Assembly as;
  as.wall(mid, t, 48, kGlass);
  return as.finish(meta("storage_jar", "open: a glass storage jar without its lid, 11 cm across, 13 cm tall, 9 cm mouth",
                        {"rim", "pinch"}, "soda-lime glass, 4 mm walls (2500 kg/m^3)", t));
}

// Planter: a terracotta pot, 9 cm across the base, 12 cm across the rim band, 17 cm
// tall; the band a 4 mm ledge and 3 cm tall.
Object planter() {
  const double t = 0.006, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.045 - h, h}, {0.056 - h, 0.14}, {0.06 - h, 0.14}, {0.061 - h, 0.17 - h}};
  Assembly as;
  as.wall(mid, t, 56, kTerracotta);
  return as.finish(meta("planter", "open: a terracotta plant pot, 12 cm across the rim, 17 cm tall", {"rim", "pinch"},
                        "terracotta, 6 mm walls (1800 kg/m^3)", t));
}

// Paper bin: a straight round polypropylene bin, 20 cm across, 27 cm tall, a rolled lip.
Object paper_bin() {
  const double t = 0.003, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.1 - h, h}, {0.1 - h, 0.265}, {0.105, 0.27 - h}};
  Assembly as;
  as.wall(mid, t, 72, kPolypropylene);
  return as.finish(meta("paper_bin", "open: a straight plastic paper bin, 20 cm across, 27 cm tall, rolled lip",
                        {"rim", "pinch"}, "polypropylene, 3 mm walls (900 kg/m^3)", t));
}

// Vase: a stoneware vase, 12 cm across the belly, 20 cm tall, a 7 cm neck with a flared lip.
Object bud_vase() {
  const double t = 0.005, h = 0.5 * t;
  const Profile mid = concat({{0.0, h}}, smooth({{0.045 - h, h}, {0.058, 0.04}, {0.06, 0.08}, {0.045, 0.14}, {0.035, 0.17},
                                                  {0.036, 0.19}, {0.041, 0.20 - h}}, 3));
  Assembly as;
  as.wall(mid, t, 48, kCeramic);
  return as.finish(meta("bud_vase", "open: a stoneware vase, 12 cm across the belly, 20 cm tall, narrow neck", {"rim", "pinch"},
                        "stoneware, 5 mm walls (2400 kg/m^3)", t));
}

// The dev set's two ends of mass: the first twelve span 0.20-0.83 kg, the test
// set 0.125-2.0 kg, so a change decided on the twelve was never tried where the proxy's one
// areal density is most wrong. These two were chosen by the physical range the catalogue's
// open vessels span (mass, size, wall), not by which test objects fail, and are left out of
// the priors fitted on the twelve (proxy.hpp).

// Biscuit tin: an opened tinplate biscuit tin (its lid removed), 10.5 cm across, 13 cm tall,
// a small outward bead round the rim: light for its size (0.12 kg).
Object biscuit_tin() {
  const double t = 0.002, h = 0.5 * t;
  const Profile mid = {{0.0, h}, {0.0525 - h, h}, {0.0525 - h, 0.126}, {0.055, 0.13 - h}};
  Assembly as;
  as.wall(mid, t, 56, kTinplateTin);
  return as.finish(meta("biscuit_tin", "open: an opened biscuit tin without its lid, 10.5 cm across, 13 cm tall, beaded rim",
                        {"rim", "pinch"}, "0.3 mm tinplate modelled as a 2 mm wall (effective 1178 kg/m^3)", t));
}

// Pasta pot: a cast-aluminium pot without its lid, 22 cm across, 18 cm tall, 3.5 mm walls,
// two U handles of 10 mm steel rod: heavy for a vessel the hand can hold (1.6 kg).
Object pasta_pot() {
  const double t = 0.0035, h = 0.5 * t, rm = 0.11 - h;
  const Profile mid = {{0.0, h}, {rm, h}, {rm, 0.18 - h}};
  Assembly as;
  as.wall(mid, t, 72, kAluminium);
  for (double phi : {0.0, kPi}) as.tube(u_handle(mid, 0.155, phi, 0.3, 0.04), 0.005, kSteelWire, true, true);
  return as.finish(meta("pasta_pot", "open: a cast-aluminium pot without its lid, 22 cm across, 18 cm tall, two side loop handles",
                        {"handle", "rim"}, "cast aluminium, 3.5 mm walls (2700 kg/m^3); 10 mm steel rod handles", t));
}

using Recipe = Object (*)();
struct Entry {
  const char* name;
  const char* set;
  Recipe make;
};
const std::vector<Entry>& recipes() {
  static const std::vector<Entry> table = {
      {"colander", "train", colander},          {"saucepan", "train", saucepan},
      // test: open vessels whose default view sees < 30 % of their surface
      {"mug_round", "test", mug_round},         {"mug_tapered", "test", mug_tapered},
      {"cup", "test", cup},                     {"jar", "test", jar},
      {"vase", "test", vase},                   {"jug", "test", jug},
      {"watering_can", "test", watering_can},   {"stock_pot", "test", stock_pot},
      {"bucket", "test", bucket},               {"coffee_tin", "test", coffee_tin},
      {"flower_pot", "test", flower_pot},       {"pitcher", "test", pitcher},
      {"waste_bin", "test", waste_bin},         {"beer_stein", "test", beer_stein},
      {"measuring_jug", "test", measuring_jug}, {"ice_bucket", "test", ice_bucket},
      {"crock", "test", crock},                 {"carafe", "test", carafe},
      // extra: wide shallow open objects and sealed bodies (object.hpp)
      {"bowl_small", "extra", bowl_small},      {"bowl_large", "extra", bowl_large},
      {"plate", "extra", plate},                {"frying_pan", "extra", frying_pan},
      {"basket", "extra", basket},              {"teapot", "extra", teapot},
      {"kettle", "extra", kettle},              {"paint_tin", "extra", paint_tin},
      {"jerrycan", "extra", jerrycan},          {"bottle", "extra", bottle},
      {"can", "extra", can},                    {"box", "extra", box},
      // dev: open vessels of the test set's kinds, for deciding on changes
      {"tea_mug", "dev", tea_mug},              {"conical_mug", "dev", conical_mug},
      {"tankard", "dev", tankard},              {"milk_jug", "dev", milk_jug},
      {"sauce_pot", "dev", sauce_pot},          {"wine_cooler", "dev", wine_cooler},
      {"pail", "dev", pail},                    {"tumbler", "dev", tumbler},
      {"storage_jar", "dev", storage_jar},      {"planter", "dev", planter},
      {"paper_bin", "dev", paper_bin},          {"bud_vase", "dev", bud_vase},
      {"biscuit_tin", "dev", biscuit_tin},      {"pasta_pot", "dev", pasta_pot}};
  return table;
}

}  // namespace

const std::vector<std::string>& catalogue_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Entry& e : recipes()) out.emplace_back(e.name);
    return out;
  }();
  return names;
}

std::vector<std::string> catalogue_names(const std::string& set) {
  std::vector<std::string> out;
  for (const Entry& e : recipes())
    if (set == e.set) out.emplace_back(e.name);
  return out;
}

std::vector<std::string> paper_test_names() {
  std::vector<std::string> out = catalogue_names("test");
  if (out.size() > kPaperTestObjects) out.resize(kPaperTestObjects);
  return out;
}

std::vector<std::string> validation_names() {
  std::vector<std::string> out = catalogue_names("train");
  for (const std::string& n : catalogue_names("extra")) out.push_back(n);
  const std::vector<std::string> test = catalogue_names("test");
  for (std::size_t i = kPaperTestObjects; i < test.size(); ++i) out.push_back(test[i]);
  return out;
}

bool is_catalogue_name(const std::string& name) {
  const auto& names = catalogue_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

Object make_object(const std::string& name, const CatalogueOptions& options) {
  const double w = options.wall_box_width;
  check_wall_box_width(w, "make_object");
  for (const Entry& e : recipes()) {
    if (name != e.name) continue;
    struct Restore {
      double saved = t_wall_box_width;
      ~Restore() { t_wall_box_width = saved; }
    } restore;
    t_wall_box_width = w;
    Object o = e.make();
    o.set = e.set;
    return o;
  }
  std::string valid;
  for (const auto& n : catalogue_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown object '" + name + "'; valid names: " + valid);
}

}  // namespace basin::objects
