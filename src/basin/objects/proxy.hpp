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
//   * the wall reaches the cloud's highest point (up to the top of a pail's bail);
//   * the wall is a thin open shell of `wall_thickness` (a flat bottom on the table, open at
//     the top), built as the catalogue builds its open vessels (thick_profile, revolve,
//     wall_shapes), so the simulator treats it like a catalogue object;
//   * points more than `handle_margin` outside the wall (a handle, a spout, a bail) become
//     boxes of `handle_voxel` on the occupied voxels, of `handle_density_fraction` of the
//     wall's density (a voxel is only partly material); one view sees the near side of a
//     handle only, so its boxes are one voxel deep along the view;
//   * mass from an areal density (kg per m² of wall mid-surface), since a view gives no
//     weight: the default, kDevArealDensity, is the median of mass / (half the mesh area) over
//     the dev set's first twelve objects (the two at its ends of mass are not in the fit; the
//     upper of the two middle values, tea_mug's, 9.56 kg/m²; they range 2.7–12.9), kept to all
//     its digits so that the measurement that chose it is reproduced bit for bit — chosen on the dev set,
//     never on the test set (a test checks it against the catalogue);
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

struct ProxyOptions {
  double wall_thickness = 0.004;          ///< m
  double band = 0.015;                    ///< m, height of one radius band
  double areal_density = kDevArealDensity;  ///< kg/m² of wall mid-surface
  double handle_margin = 0.012;           ///< m outside the wall for a point to be a handle's
  double handle_voxel = 0.008;            ///< m, the handle boxes' size
  double handle_density_fraction = 0.3;   ///< of the wall's density
  int segments = 48;                      ///< of the revolved mesh
  /// The wall's collision shapes (0, the default: on one midline point per band): > 0 builds
  /// them on the midline simplified to chords within this many metres (objects::simplify,
  /// the bottom's corner kept), as the catalogue builds its walls (1.5 mm); the mesh, the
  /// mass and the inertia stay those of the full midline. A measurement's knob
  /// (benchmarks/proxy_factorial.cpp), not a choice of the method: as a speed lever it was
  /// measured on the dev set and not adopted (docs/history.md). Finite, >= 0, at most
  /// kMaxWallChordTolerance.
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
