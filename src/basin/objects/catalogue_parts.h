// src/basin/objects/catalogue_parts.h — internal to the objects module: what the catalogue's
// recipes are built with (the effective densities, profile helpers, handle paths and the
// Assembly of parts and simulator shapes) and the recipes themselves, one function per
// catalogue object (catalogue_objects.cpp, catalogue_deep.cpp). catalogue.cpp holds the
// registry (names, sets) and make_object.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "basin/objects/mass_properties.hpp"
#include "basin/objects/mesh_builder.hpp"
#include "basin/objects/object.hpp"
#include "basin/objects/shape.hpp"

namespace basin::objects::detail {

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
Profile smooth(const Profile& ctrl, int per);
Profile concat(Profile a, const Profile& b, bool skip_first_of_b = false);

// A point of a revolved wall's mid-surface at height z and angle phi, with the wall's
// outward normal there: where a handle's end is buried (half the wall's thickness deep).
struct Attach {
  Eigen::Vector3d point, normal;
};
Attach attach_on_wall(const Profile& midline, double z, double phi);

// ---- assembly --------------------------------------------------------------------------

// The outer curve of a closed vessel's wall profile, from the axis at the bottom to the
// axis at the top: with the axis it bounds the solid the outer skin encloses.
Profile outer_curve(const ShellProfile& shell);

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
inline thread_local double t_wall_box_width = CatalogueOptions{}.wall_box_width;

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

// An object's metadata: name, description, grasp types, material and wall thickness.
Object meta(const std::string& name, const std::string& description, std::vector<std::string> grasps,
            const std::string& material, double wall);

// A D-shaped handle on a revolved wall from height z_top down to z_bottom at angle phi,
// reaching `reach` (Bézier control length) out from the wall.
Polyline d_handle(const Profile& midline, double z_top, double z_bottom, double phi, double reach);
// A horizontal U loop on a revolved wall at height z, centred on angle phi, its two feet
// ±half_angle apart.
Polyline u_handle(const Profile& midline, double z, double phi, double half_angle, double reach);
// An arch from attachment a over the top to attachment b: a stub of length `stub` along
// each wall normal, joined by a half ellipse in the vertical plane through both stubs'
// ends whose apex is at height z_apex; corners filleted.
Polyline arch_handle(const Attach& a, const Attach& b, double stub, double z_apex, double fillet);

// ---- the recipes -----------------------------------------------------------------------
// One per catalogue object, described where it is defined.
Object colander(), saucepan(), mug_round(), mug_tapered(), cup(), bowl_small();
Object bowl_large(), stock_pot(), jug(), kettle(), bucket(), frying_pan();
Object plate(), box(), bottle(), can(), vase(), basket();
Object teapot(), watering_can(), jerrycan(), paint_tin(), jar(), coffee_tin();
Object flower_pot(), pitcher(), waste_bin(), beer_stein(), measuring_jug(), ice_bucket();
Object crock(), carafe(), tea_mug(), conical_mug(), tankard(), milk_jug();
Object sauce_pot(), wine_cooler(), pail(), tumbler(), storage_jar(), planter();
Object paper_bin(), bud_vase(), biscuit_tin(), pasta_pot();

}  // namespace basin::objects::detail
