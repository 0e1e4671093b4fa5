#include "ird/io/formats.hpp"

#include <set>

namespace ird {

namespace {
void expect_format(ObjectReader& r, const char* format) {
  std::string f = r.string("format");
  if (f != format) throw InputError(r.path("format") + ": expected \"" + format + "\", got \"" + f + "\"");
}
}  // namespace

json weights_json(const Vector& w, const std::vector<std::string>& names) {
  return {{"format", "ird.weights"}, {"weights", named_vector(w, names)}};
}

Vector parse_weights(const json& j, const std::string& where, const std::vector<std::string>& names, const Box& box) {
  ObjectReader r(j, where);
  expect_format(r, "ird.weights");
  Vector w = require_named_vector(r.required("weights"), r.path("weights"), names);
  check_in_box(w, box, r.path("weights"));
  r.finish();
  return w;
}

std::string mode_name(DesignMode m) { return m == DesignMode::kJoint ? "joint" : "independent"; }

DesignMode parse_mode(const std::string& s, const std::string& where) {
  if (s == "independent") return DesignMode::kIndependent;
  if (s == "joint") return DesignMode::kJoint;
  throw InputError(where + ": expected \"independent\" or \"joint\", got \"" + s + "\"");
}

json proxies_json(const ProxySet& p, const std::vector<std::string>& env_names, const std::vector<std::string>& names) {
  json out = {{"format", "ird.proxies"}, {"mode", mode_name(p.mode)}};
  if (p.mode == DesignMode::kJoint) {
    out["proxy"] = named_vector(p.proxies.at(0), names);
  } else {
    json per = json::object();
    for (std::size_t e = 0; e < env_names.size(); ++e) per[env_names[e]] = named_vector(p.proxies.at(e), names);
    out["proxies"] = per;
  }
  return out;
}

ProxySet parse_proxies(const json& j, const std::string& where, const std::vector<std::string>& env_names,
                       const std::vector<std::string>& names, const Box& box) {
  ObjectReader r(j, where);
  expect_format(r, "ird.proxies");
  ProxySet p;
  p.mode = parse_mode(r.string("mode"), r.path("mode"));
  if (p.mode == DesignMode::kJoint) {
    Vector w = require_named_vector(r.required("proxy"), r.path("proxy"), names);
    check_in_box(w, box, r.path("proxy"));
    p.proxies.push_back(w);
  } else {
    ObjectReader per(r.required("proxies"), r.path("proxies"));
    for (const auto& e : env_names) {
      Vector w = require_named_vector(per.required(e), per.path(e), names);
      check_in_box(w, box, per.path(e));
      p.proxies.push_back(w);
    }
    per.finish();  // a proxy for an environment the world does not have is an error
  }
  r.finish();
  return p;
}

json sampler_summary_json(const SamplerSummary& s, const std::vector<std::string>& names) {
  return {{"status", SamplerSummary::status_name(s.status)},
          {"message", s.message},
          {"seed", s.seed},
          {"acceptance", s.acceptance},
          {"proposal_scale", s.final_scale},
          {"rhat", named_vector(s.rhat, names)},
          {"ess", named_vector(s.ess, names)},
          {"steps", s.steps},
          {"wall_seconds", s.wall_seconds}};
}

json posterior_json(const SamplerResult& r, DesignMode mode, double beta, const std::vector<std::string>& names) {
  json draws = json::array();
  for (Eigen::Index i = 0; i < r.posterior.draws.rows(); ++i)
    draws.push_back(to_json_array(r.posterior.draws.row(i).transpose()));
  return {{"format", "ird.posterior"},
          {"mode", mode_name(mode)},
          {"beta", beta},
          {"features", names},
          {"mean", named_vector(r.posterior.mean(), names)},
          {"sd", named_vector(r.posterior.sd(), names)},
          {"summary", sampler_summary_json(r.summary, names)},
          {"chains", r.posterior.chains},
          {"draws", draws}};
}

PosteriorFile parse_posterior(const json& j, const std::string& where, const std::vector<std::string>& names,
                              const Box& box) {
  ObjectReader r(j, where);
  expect_format(r, "ird.posterior");
  PosteriorFile f;
  f.mode = parse_mode(r.string("mode"), r.path("mode"));
  f.beta = r.number("beta");
  if (!(f.beta > 0)) throw InputError(r.path("beta") + ": expected a positive number");
  const json& feats = r.required("features");
  if (feats != json(names))
    throw InputError(r.path("features") + ": expected " + json(names).dump() + ", got " + feats.dump());
  r.required("mean");  // derived from draws; read for completeness, recomputed below
  r.required("sd");
  f.summary = r.required("summary");
  f.posterior.chains = static_cast<int>(r.integer("chains", 1, 1024));
  const json& draws = require_array(r.required("draws"), r.path("draws"));
  if (draws.empty()) throw InputError(r.path("draws") + ": expected at least one draw");
  const int k = static_cast<int>(names.size());
  f.posterior.draws.resize(static_cast<Eigen::Index>(draws.size()), k);
  for (std::size_t i = 0; i < draws.size(); ++i) {
    std::string at = r.path("draws") + "[" + std::to_string(i) + "]";
    Vector d = require_vector(draws[i], at, k);
    check_in_box(d, box, at);
    f.posterior.draws.row(static_cast<Eigen::Index>(i)) = d.transpose();
  }
  r.finish();
  return f;
}

}  // namespace ird
