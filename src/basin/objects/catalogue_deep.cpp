// The catalogue's deep open test vessels and its dev objects, one recipe each
// (catalogue_parts.h; the sets: catalogue.cpp and object.hpp).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "catalogue_parts.h"

namespace basin::objects::detail {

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

}  // namespace basin::objects::detail
