#include "basin/learn/contact_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "basin/cloud/object_model.hpp"
#include "basin/hand/geometry.hpp"

namespace basin::learn {

void ContactOptions::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("contact model: " + what); };
  if (!(cutoff_m > 0) || !std::isfinite(cutoff_m)) bad("cutoff_m must be finite and > 0, got " + std::to_string(cutoff_m));
  if (!(lambda >= 0) || !std::isfinite(lambda)) bad("lambda must be finite and >= 0, got " + std::to_string(lambda));
  if (min_features < 1) bad("min_features must be >= 1, got " + std::to_string(min_features));
  if (!(sigma_position > 0) || !std::isfinite(sigma_position)) bad("sigma_position must be finite and > 0, got " + std::to_string(sigma_position));
  if (!(kappa > 0) || !std::isfinite(kappa)) bad("kappa must be finite and > 0, got " + std::to_string(kappa));
  if (!(sigma_descriptor >= 0) || !std::isfinite(sigma_descriptor)) bad("sigma_descriptor must be finite and >= 0, got " + std::to_string(sigma_descriptor));
  if (!(min_sigma_descriptor > 0) || !std::isfinite(min_sigma_descriptor)) bad("min_sigma_descriptor must be finite and > 0, got " + std::to_string(min_sigma_descriptor));
}

double contact_weight(double distance, const ContactOptions& options) {
  const double d = std::abs(distance);
  if (!(d < options.cutoff_m)) return 0.0;  // Eq. 14 (also 0 for NaN)
  return std::exp(-options.effective_lambda() * d * d);
}

Pose half_turn_about_normal() { return Pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(0.0, 0.0, 0.0, 1.0)); }

std::optional<ContactModel> learn_contact_model(const hand::HandModel& model, hand::HandData& data, int link,
                                                const std::vector<density::Feature>& features,
                                                const ContactOptions& options) {
  options.validate();
  if (link < 0 || link >= model.num_links())
    throw std::invalid_argument("contact model: link index " + std::to_string(link) + " out of range");
  if (model.link(link).shapes.empty())
    throw std::invalid_argument("contact model: link '" + model.link(link).name + "' has no collision geometry");
  const Pose& world_T_link = data.world_T_link[static_cast<std::size_t>(link)];
  const Pose feature_half_turn = half_turn_about_normal();

  std::vector<density::Feature> kernels;
  std::vector<double> weights;
  int count = 0;
  for (const density::Feature& x : features) {
    const hand::SurfacePoint a = hand::closest_point_on_link(model, data, link, x.pose.position);
    const double w = contact_weight((x.pose.position - a.point).norm(), options);  // Eq. 14
    if (w <= 0.0) continue;
    ++count;
    density::Feature k;
    k.pose = x.pose.inverse() * world_T_link;  // u_ij = v_j⁻¹ ∘ s_i (Eq. 15)
    k.r = x.r;
    if (options.symmetrise_half_turn) {
      density::Feature twin = k;
      twin.pose = (feature_half_turn.inverse() * k.pose).normalized();  // the frame turned by H
      kernels.push_back(k);
      weights.push_back(0.5 * w);
      kernels.push_back(twin);
      weights.push_back(0.5 * w);
    } else {
      kernels.push_back(k);
      weights.push_back(w);
    }
  }
  if (count < options.min_features) return std::nullopt;

  density::Bandwidth bw;
  bw.position = options.sigma_position;
  bw.kappa = options.kappa;
  bw.descriptor = options.sigma_descriptor > 0
                      ? options.sigma_descriptor
                      : cloud::descriptor_bandwidth_from_spread(kernels, options.min_sigma_descriptor);
  std::vector<double> raw = weights;
  ContactModel m{link, model.link(link).name, count, std::move(raw),
                 density::FeatureDensity(std::move(kernels), std::move(weights), bw, options.truncation)};  // Eq. 16
  return m;
}

std::vector<ContactModel> learn_contact_models(const hand::HandModel& model, hand::HandData& data,
                                               const std::vector<density::Feature>& features,
                                               const ContactOptions& options) {
  std::vector<ContactModel> out;
  for (int link : model.contact_links()) {
    if (model.link(link).shapes.empty()) continue;
    if (auto m = learn_contact_model(model, data, link, features, options)) out.push_back(std::move(*m));
  }
  return out;
}

}  // namespace basin::learn
