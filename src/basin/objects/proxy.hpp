// basin/objects/proxy.hpp — a body guessed from one partial view, for trying grasps on it.
//
// The planner sees one depth view of a novel object; the trial that judges a grasp needs a
// whole rigid body. proxy_from_cloud guesses one from the cloud alone, with the priors a
// household open vessel on a table allows (docs/decisions.md, the verification step):
//   * the vessel stands upright on the table (world z up, table top z = 0) and is a body of
//     revolution about a vertical axis: the axis is a circle fitted to the cloud's points in
//     the horizontal plane (Kasa's algebraic fit, refitted four times on the points within
//     max(1 cm, 3 × the median residual) of the last circle), so the near wall and the far
//     inner wall seen over the rim agree on it;
//   * its radius at each height is the median radial distance of the points in a band of
//     `band` metres (points more than 4 cm off the fitted radius left out: handles); a band
//     with fewer than 5 points takes its nearest band's radius, and the radius may change by
//     at most 0.6 m per m of height between bands (so the wall's corners stay gentle);
//   * the wall ends at the rim (rim_fraction > 0): seen from above, an open
//     vessel's rim is the densest horizontal slab of its cloud (every dev object's view shows
//     it: the counts per 5 mm slab peak there, then one partial slab), so the wall ends one
//     slab of `rim_slab` over the highest slab holding rim_fraction of the densest one's
//     points, and what stands above it (a pail's raised bail, a handle over the top) is not
//     wall but boxes, as below. With rim_fraction 0 (the default) the wall reaches the cloud's
//     highest point (up to the top of a pail's bail);
//   * the wall is a thin open shell of `wall_thickness` (a flat bottom on the table, open at
//     the top), built as the catalogue builds its open vessels (thick_profile, revolve,
//     wall_shapes), so the simulator treats it like a catalogue object;
//   * points above the wall's top or more than `handle_margin` outside it (a handle, a spout, a bail) become
//     boxes of `handle_voxel` on the occupied voxels, of `handle_density_fraction` of the
//     wall's density (a voxel is only partly material);
//   * a handle's hidden back (handle_depth > 0; an experiment, off by default): one
//     view sees the near side of a handle only, so its boxes are one voxel deep along the view;
//     with handle_depth d every point taken as a handle's also stands for material up to d
//     behind it along the ray from the cloud's viewpoint (its camera), and the voxels on that
//     segment are boxes too (the catalogue's dev handles are 6–17 mm across, median 10.5 mm);
//   * mass from an areal density (kg per m² of wall mid-surface), since a view gives no
//     weight: the default, kDevArealDensity, is the median of mass / (half the mesh area) over
//     the dev set's first twelve objects (the two at its ends of mass are not in the fit; the
//     upper of the two middle values, tea_mug's, 9.56 kg/m²; they range 2.7–12.9), kept to all
//     its digits so that the measurement that chose it is reproduced bit for bit — chosen on the dev set,
//     never on the test set (a test checks it against the catalogue). With mass_exponent
//     b != 1 (an experiment, off by default) the mass is areal_density * A^b
//     instead, A being the area today's prior multiplies (the wall's mid-surface area plus the
//     handle boxes' share, m^2): kDevMassCoefficient and kDevMassExponent, the least-squares fit
//     of log(mass) on log(half the mesh area) over the same twelve dev objects (mass grows with
//     about the square root of the size: the large dev vessels are thin, the small ones
//     thick), make a size-aware prior; the densities are scaled together, so the centre of
//     mass and the inertia's shape are today's (a rule written before the runs: +3/-3 of 72
//     fresh dev trials against the linear prior, not adopted; docs/history.md);
// What it cannot know: the hidden side (a body of revolution is assumed; a second handle, an
// uneven wall or a sealed top are not seen), the real mass and its distribution, the
// material's friction (the catalogue's 1.0 is kept). It is a guess for ranking grasps, not a
// model of the object. The proxy's frame: z up, the fitted axis on the z axis, the bottom at
// z = 0; table_T_object puts the axis where it was fitted.
#pragma once
#include <cstddef>

#include "basin/cloud/mesh.hpp"
#include "basin/objects/object.hpp"

namespace basin::objects {

/// The dev objects' median areal density (see the header comment), kg/m².
inline constexpr double kDevArealDensity = 9.5613884024928097;

/// The size-aware mass prior (see the header comment): mass = kDevMassCoefficient *
/// A^kDevMassExponent, the least-squares fit over the dev objects (a test recomputes both).
inline constexpr double kDevMassExponent = 0.43959191809263981;
inline constexpr double kDevMassCoefficient = 1.5219448548959127;

/// The largest ProxyOptions::handle_depth accepted, m (a handle is not 10 cm thick).
inline constexpr double kMaxHandleDepth = 0.1;

struct ProxyOptions {
  double wall_thickness = 0.004;          ///< m
  double band = 0.015;                    ///< m, height of one radius band
  double areal_density = kDevArealDensity;  ///< kg/m² of wall mid-surface (with mass_exponent b: kg/m^(2b))
  /// 1 (the default): mass = areal_density * A; otherwise areal_density * A^mass_exponent (the
  /// size-aware prior with kDevMassCoefficient, kDevMassExponent). Finite, > 0.
  double mass_exponent = 1.0;
  double handle_margin = 0.012;           ///< m outside the wall for a point to be a handle's
  double handle_voxel = 0.008;            ///< m, the handle boxes' size
  double handle_density_fraction = 0.3;   ///< of the wall's density
  /// m behind each handle point along the ray from cloud.viewpoint also taken as the handle's
  /// (the header comment); 0 (the default): the seen voxels only. Finite, >= 0, at most
  /// kMaxHandleDepth; with d > 0 the viewpoint must be above the table (z > 0) and outside the
  /// points' bounding box (a camera, not the default origin), else proxy_from_cloud throws.
  double handle_depth = 0.0;
  /// The wall's top: the highest slab of rim_slab metres holding at least
  /// rim_fraction of the densest slab's points is the rim's, the wall ends one slab over it;
  /// 0 (the default): the wall reaches the cloud's highest point; 0.25 was
  /// measured on the dev pail and not adopted (docs/decisions.md).
  double rim_slab = 0.005;                ///< m
  double rim_fraction = 0.0;
  int segments = 48;                      ///< of the revolved mesh
  /// The wall's collision shapes (an experiment; 0, off, by default): > 0 builds
  /// them on the midline simplified to chords within this many metres (objects::simplify,
  /// the bottom's corner kept), as the catalogue builds its walls (1.5 mm), instead of on one
  /// midline point per band; the mesh, the mass and the inertia stay those of the full
  /// midline. Finite, >= 0, at most kMaxWallChordTolerance.
  double wall_chord_tolerance = 0.0;
  /// About how wide (m) each flat box of the wall's rings is, as CatalogueOptions::wall_box_width
  /// for the catalogue's walls (the catalogue's default, kDefaultWallBoxWidth, by default).
  /// In [kMinWallBoxWidth, kMaxWallBoxWidth].
  double wall_box_width = kDefaultWallBoxWidth;
  /// Throws std::invalid_argument naming the field and the value.
  void validate() const;
};

/// The largest ProxyOptions::wall_chord_tolerance accepted, m.
inline constexpr double kMaxWallChordTolerance = 0.01;

/// Points of the cloud a proxy needs at the least (above the table's first 5 mm).
inline constexpr std::size_t kMinProxyPoints = 10;

/// The proxy body of the header comment, from a world-frame cloud of an object standing on
/// the table. name "proxy", set "user". Throws std::invalid_argument for bad options, fewer
/// than kMinProxyPoints points above 5 mm, non-finite points, or a circle that cannot be
/// fitted.
Object proxy_from_cloud(const cloud::PointCloud& cloud, const ProxyOptions& options = {});

}  // namespace basin::objects
