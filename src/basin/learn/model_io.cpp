// Model files (grasp_model.hpp) and the small pure helpers of the learned models.
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/formats/json_io.h"
#include "basin/learn/grasp_model.hpp"

namespace basin::learn {

using nlohmann::json;

void LearnOptions::validate() const {
  contact.validate();
  configuration.validate();
  if (!(feature_radius > 0) || !std::isfinite(feature_radius))
    throw std::invalid_argument("learn: feature_radius must be finite and > 0, got " + std::to_string(feature_radius));
  if (!(feature_voxel >= 0) || !std::isfinite(feature_voxel))
    throw std::invalid_argument("learn: feature_voxel must be finite and >= 0, got " + std::to_string(feature_voxel));
  if (waypoints < 2) throw std::invalid_argument("learn: waypoints must be >= 2, got " + std::to_string(waypoints));
}

density::VectorDensity TypeModel::configuration_model() const {
  std::vector<Eigen::VectorXd> eq;
  for (const ExampleModel& e : examples) eq.push_back(e.configuration);
  return learn_configuration_model(eq, ConfigurationOptions{configuration_sigma});
}

int TypeModel::max_contact_models() const {
  int n = 0;
  for (const ExampleModel& e : examples) n = std::max(n, static_cast<int>(e.contact_models.size()));
  return n;
}

const TypeModel* GraspModels::type(const std::string& name) const {
  for (const TypeModel& t : types)
    if (t.name == name) return &t;
  return nullptr;
}

ReachTrajectory resample_trajectory(const std::vector<double>& t, const std::vector<Pose>& final_T_wrist,
                                    const std::vector<Eigen::VectorXd>& configuration,
                                    const std::vector<double>& motor, int n) {
  const std::size_t m = t.size();
  if (m == 0) throw std::invalid_argument("resample: empty trajectory");
  if (final_T_wrist.size() != m || configuration.size() != m || motor.size() != m)
    throw std::invalid_argument("resample: trajectory components have different lengths");
  if (n < 2) throw std::invalid_argument("resample: need at least 2 waypoints, got " + std::to_string(n));
  for (std::size_t i = 1; i < m; ++i)
    if (!(t[i] > t[i - 1])) throw std::invalid_argument("resample: times do not increase at sample " + std::to_string(i));
  ReachTrajectory out;
  out.duration = t.back() - t.front();
  std::size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double tk = t.front() + out.duration * k / double(n - 1);
    while (seg + 2 < m && t[seg + 1] < tk) ++seg;
    std::size_t a = seg, b = std::min(seg + 1, m - 1);
    double s = 0.0;
    if (b != a) s = std::clamp((tk - t[a]) / (t[b] - t[a]), 0.0, 1.0);
    if (k == n - 1) {  // land exactly on the final sample
      a = b = m - 1;
      s = 0.0;
    }
    const Pose& pa = final_T_wrist[a];
    const Pose& pb = final_T_wrist[b];
    out.final_T_wrist.emplace_back((1 - s) * pa.position + s * pb.position, pa.rotation.slerp(s, pb.rotation).normalized());
    out.configuration.push_back((1 - s) * configuration[a] + s * configuration[b]);
    out.motor.push_back((1 - s) * motor[a] + s * motor[b]);
  }
  return out;
}

using formats::pose_json;
using formats::vector_json;

void save_models(const std::string& path, const GraspModels& models) {
  const LearnOptions& o = models.options;
  json root;
  root["format_version"] = kModelFormatVersion;
  root["generator"] = models.generator;
  root["hand"] = models.hand;
  root["joint_names"] = models.joint_names;
  root["link_names"] = models.link_names;
  root["options"] = {
      {"contact",
       {{"cutoff_m", o.contact.cutoff_m}, {"lambda", o.contact.effective_lambda()}, {"min_features", o.contact.min_features},
        {"sigma_position", o.contact.sigma_position}, {"kappa", o.contact.kappa},
        {"sigma_descriptor", o.contact.sigma_descriptor}, {"min_sigma_descriptor", o.contact.min_sigma_descriptor},
        {"symmetrise_half_turn", o.contact.symmetrise_half_turn}, {"cutoff_sigmas", o.contact.truncation.cutoff_sigmas}}},
      {"configuration", {{"sigma", o.configuration.sigma}}},
      {"features", {{"radius", o.feature_radius}, {"voxel", o.feature_voxel}}},
      {"waypoints", o.waypoints}};
  json types = json::array();
  for (const TypeModel& t : models.types) {
    json jt{{"name", t.name}, {"configuration_sigma", t.configuration_sigma}};
    json examples = json::array();
    for (const ExampleModel& e : t.examples) {
      json je{{"index", e.index}, {"object", e.object}, {"object_T_wrist", pose_json(e.object_T_wrist)},
              {"configuration", vector_json(e.configuration)}, {"motor", e.motor}};
      json cms = json::array();
      for (const ContactModel& c : e.contact_models) {
        const density::Bandwidth& bw = c.density.bandwidth();
        json kernels = json::array();
        for (std::size_t k = 0; k < c.density.size(); ++k) {
          const density::Feature& f = c.density.kernels()[k];
          kernels.push_back({f.pose.position.x(), f.pose.position.y(), f.pose.position.z(), f.pose.rotation.w(),
                             f.pose.rotation.x(), f.pose.rotation.y(), f.pose.rotation.z(), f.r.x(), f.r.y(),
                             c.raw_weights[k]});
        }
        cms.push_back({{"link", c.link_name}, {"features", c.feature_count},
                       {"bandwidth", {bw.position, bw.kappa, bw.descriptor}}, {"kernels", kernels}});
      }
      je["contact_models"] = cms;
      json trajs = json::array();
      for (const ReachTrajectory& r : e.trajectories) {
        json poses = json::array(), configs = json::array();
        for (const Pose& p : r.final_T_wrist) poses.push_back(pose_json(p));
        for (const Eigen::VectorXd& q : r.configuration) configs.push_back(vector_json(q));
        trajs.push_back({{"duration", r.duration}, {"final_T_wrist", poses}, {"configuration", configs}, {"motor", r.motor}});
      }
      je["trajectories"] = trajs;
      examples.push_back(je);
    }
    jt["examples"] = examples;
    types.push_back(jt);
  }
  root["types"] = types;
  write_file_atomic(path, root.dump() + "\n");
}

namespace {

// The file holds every number at full precision: its quaternions are unit to rounding.
constexpr double kQuaternionTolerance = 1e-6;

using formats::JsonReader;

/// "options": the learning options the models were made with, checked as learn checks them.
void read_options(const JsonReader& rd, const json& root, const std::string& path, LearnOptions& o) {
  const json& jo = rd.at(root, "options", "");
  const json& jc = rd.at(jo, "contact", "options");
  o.contact.cutoff_m = rd.number(jc, "cutoff_m", "options.contact");
  o.contact.lambda = rd.number(jc, "lambda", "options.contact");
  o.contact.min_features = static_cast<int>(rd.number(jc, "min_features", "options.contact"));
  o.contact.sigma_position = rd.number(jc, "sigma_position", "options.contact");
  o.contact.kappa = rd.number(jc, "kappa", "options.contact");
  o.contact.sigma_descriptor = rd.number(jc, "sigma_descriptor", "options.contact");
  o.contact.min_sigma_descriptor = rd.number(jc, "min_sigma_descriptor", "options.contact");
  o.contact.symmetrise_half_turn = rd.boolean(jc, "symmetrise_half_turn", "options.contact");
  o.contact.truncation.cutoff_sigmas = rd.number(jc, "cutoff_sigmas", "options.contact");
  o.configuration.sigma = rd.number(rd.at(jo, "configuration", "options"), "sigma", "options.configuration");
  const json& jf = rd.at(jo, "features", "options");
  o.feature_radius = rd.number(jf, "radius", "options.features");
  o.feature_voxel = rd.number(jf, "voxel", "options.features");
  o.waypoints = static_cast<int>(rd.number(jo, "waypoints", "options"));
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw FileError(path, std::string("options: ") + e.what());
  }
}

/// One contact model (`wc` names it in errors): its link, bandwidth and weighted kernels.
void read_contact_model(const JsonReader& rd, const json& c, const std::string& wc, const GraspModels& m,
                        std::vector<ContactModel>& out) {
  const std::string link_name = rd.text(c, "link", wc);
  int link = -1;
  for (std::size_t l = 0; l < m.link_names.size(); ++l)
    if (m.link_names[l] == link_name) link = static_cast<int>(l);
  if (link < 0) rd.fail(wc, "unknown link '" + link_name + "'");
  const int feature_count = static_cast<int>(rd.number(c, "features", wc));
  const Eigen::VectorXd bwv = rd.vector(rd.at(c, "bandwidth", wc), wc + ".bandwidth", 3);
  density::Bandwidth bw{bwv[0], bwv[1], bwv[2]};
  const json& jk = rd.array(c, "kernels", wc);
  std::vector<density::Feature> kernels;
  std::vector<double> weights;
  kernels.reserve(jk.size());
  for (std::size_t k = 0; k < jk.size(); ++k) {
    const Eigen::VectorXd v = rd.vector(jk[k], wc + ".kernels[" + std::to_string(k) + "]", 10);
    density::Feature f;
    f.pose = Pose(v.head<3>(), Eigen::Quaterniond(v[3], v[4], v[5], v[6]));
    f.r = Eigen::Vector2d(v[7], v[8]);
    kernels.push_back(f);
    weights.push_back(v[9]);
  }
  try {
    std::vector<double> raw = weights;
    out.push_back(ContactModel{link, link_name, feature_count, std::move(raw),
                               density::FeatureDensity(std::move(kernels), std::move(weights), bw,
                                                       m.options.contact.truncation)});
  } catch (const std::invalid_argument& err) {
    rd.fail(wc, err.what());
  }
}

/// One reach-to-grasp trajectory (`wr` names it in errors), of at least 2 waypoints.
ReachTrajectory read_trajectory(const JsonReader& rd, const json& jr, const std::string& wr, std::size_t dofs) {
  ReachTrajectory r;
  r.duration = rd.number(jr, "duration", wr);
  const json& jp = rd.array(jr, "final_T_wrist", wr);
  const json& jq = rd.array(jr, "configuration", wr, jp.size());
  const json& jm = rd.array(jr, "motor", wr, jp.size());
  for (std::size_t k = 0; k < jp.size(); ++k) {
    r.final_T_wrist.push_back(rd.pose(jp[k], wr + ".final_T_wrist[" + std::to_string(k) + "]", kQuaternionTolerance));
    r.configuration.push_back(rd.vector(jq[k], wr + ".configuration[" + std::to_string(k) + "]", dofs));
    r.motor.push_back(rd.number(jm[k], wr + ".motor[" + std::to_string(k) + "]"));
  }
  if (r.size() < 2) rd.fail(wr, "a trajectory needs at least 2 waypoints");
  return r;
}

/// One example (`we` names it in errors): its grasp, contact models and trajectories.
ExampleModel read_example(const JsonReader& rd, const json& je, const std::string& we, const GraspModels& m) {
  const std::size_t dofs = m.joint_names.size();
  ExampleModel e;
  e.index = static_cast<int>(rd.number(je, "index", we));
  e.object = rd.text(je, "object", we);
  e.object_T_wrist = rd.pose(rd.at(je, "object_T_wrist", we), we + ".object_T_wrist", kQuaternionTolerance);
  e.configuration = rd.vector(rd.at(je, "configuration", we), we + ".configuration", dofs);
  e.motor = rd.number(je, "motor", we);
  const json& jcm = rd.array(je, "contact_models", we);
  for (std::size_t ci = 0; ci < jcm.size(); ++ci)
    read_contact_model(rd, jcm[ci], we + ".contact_models[" + std::to_string(ci) + "]", m, e.contact_models);
  const json& jtr = rd.array(je, "trajectories", we);
  for (std::size_t ri = 0; ri < jtr.size(); ++ri)
    e.trajectories.push_back(read_trajectory(rd, jtr[ri], we + ".trajectories[" + std::to_string(ri) + "]", dofs));
  return e;
}

/// One grasp type (`wt` names it in errors), with at least one example.
TypeModel read_type(const JsonReader& rd, const json& jt, const std::string& wt, const GraspModels& m) {
  TypeModel t;
  t.name = rd.text(jt, "name", wt);
  t.configuration_sigma = rd.number(jt, "configuration_sigma", wt);
  const json& jex = rd.array(jt, "examples", wt);
  if (jex.empty()) rd.fail(wt, "grasp type '" + t.name + "' has no examples");
  for (std::size_t ei = 0; ei < jex.size(); ++ei)
    t.examples.push_back(read_example(rd, jex[ei], wt + ".examples[" + std::to_string(ei) + "]", m));
  return t;
}

}  // namespace

GraspModels load_models(const std::string& path) {
  const formats::JsonReader rd(path);
  const json root = rd.parse(read_file(path));
  rd.check_format_version(root, kModelFormatVersion, "model file");
  GraspModels m;
  if (root.contains("generator")) m.generator = rd.text(root, "generator", "");
  m.hand = rd.text(root, "hand", "");
  for (const json& n : rd.array(root, "joint_names", "")) m.joint_names.push_back(rd.text(n, "joint_names"));
  for (const json& n : rd.array(root, "link_names", "")) m.link_names.push_back(rd.text(n, "link_names"));
  read_options(rd, root, path, m.options);
  const json& jtypes = rd.array(root, "types", "");
  for (std::size_t ti = 0; ti < jtypes.size(); ++ti)
    m.types.push_back(read_type(rd, jtypes[ti], "types[" + std::to_string(ti) + "]", m));
  if (m.types.empty()) rd.fail("types", "no grasp types");
  return m;
}

std::string models_table(const GraspModels& models) {
  std::ostringstream out;
  for (const TypeModel& t : models.types) {
    out << "grasp type " << t.name << ": " << t.examples.size() << " examples, configuration sigma "
        << t.configuration_sigma << " rad\n";
    out << "  example  object      contact models  trajectories  links (features)\n";
    for (const ExampleModel& e : t.examples) {
      char head[96];
      std::snprintf(head, sizeof head, "  %-7d  %-10s  %-14zu  %-12zu  ", e.index, e.object.c_str(), e.contact_models.size(),
                    e.trajectories.size());
      out << head;
      for (std::size_t i = 0; i < e.contact_models.size(); ++i)
        out << (i ? ", " : "") << e.contact_models[i].link_name << " (" << e.contact_models[i].feature_count << ")";
      out << "\n";
    }
  }
  return out.str();
}

std::string models_summary_json(const GraspModels& models) {
  json types = json::array();
  for (const TypeModel& t : models.types) {
    json ex = json::array();
    for (const ExampleModel& e : t.examples) {
      json links = json::array(), features = json::array();
      for (const ContactModel& c : e.contact_models) {
        links.push_back(c.link_name);
        features.push_back(c.feature_count);
      }
      ex.push_back({{"index", e.index}, {"object", e.object}, {"contact_models", e.contact_models.size()}, {"links", links},
                    {"features", features}, {"trajectories", e.trajectories.size()}});
    }
    types.push_back({{"name", t.name}, {"examples", ex}});
  }
  return json{{"format_version", models.format_version}, {"hand", models.hand}, {"types", types}}.dump(2) + "\n";
}

}  // namespace basin::learn
