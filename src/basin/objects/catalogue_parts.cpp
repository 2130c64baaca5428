// The catalogue's parts: profile helpers, attachments and handle paths (catalogue_parts.h).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "catalogue_parts.h"

namespace basin::objects::detail {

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

Profile concat(Profile a, const Profile& b, bool skip_first_of_b) {
  a.insert(a.end(), b.begin() + (skip_first_of_b ? 1 : 0), b.end());
  return a;
}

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

Profile outer_curve(const ShellProfile& shell) {
  Profile outer;
  for (int v : shell.outer_vertex) outer.push_back(shell.polygon[v]);
  return outer;
}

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

Polyline d_handle(const Profile& midline, double z_top, double z_bottom, double phi, double reach) {
  const Attach a = attach_on_wall(midline, z_top, phi), b = attach_on_wall(midline, z_bottom, phi);
  return bezier(a.point, a.point + reach * a.normal, b.point + reach * b.normal, b.point, 18);
}

Polyline u_handle(const Profile& midline, double z, double phi, double half_angle, double reach) {
  const Attach a = attach_on_wall(midline, z, phi + half_angle), b = attach_on_wall(midline, z, phi - half_angle);
  return bezier(a.point, a.point + reach * a.normal, b.point + reach * b.normal, b.point, 16);
}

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

}  // namespace basin::objects::detail
