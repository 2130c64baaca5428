// The catalogue's training objects and most of its test and extra objects, one recipe each
// (catalogue_parts.h; the sets: catalogue.cpp and object.hpp).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "catalogue_parts.h"

namespace basin::objects::detail {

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

}  // namespace basin::objects::detail
