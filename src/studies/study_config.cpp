#include "ird/studies/study_config.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include "ird/io/formats.hpp"
#include "ird/io/settings_json.hpp"

namespace fs = std::filesystem;

namespace ird {

// --- names ------------------------------------------------------------------------------------
const char* study_kind_name(StudyKind k) {
  switch (k) {
    case StudyKind::kMain:
      return "main";
    case StudyKind::kEnvironments:
      return "environments";
    case StudyKind::kFeatures:
      return "features";
    case StudyKind::kFactorial:
      return "factorial";
  }
  return "?";
}

const char* designer_model_name(DesignerModel m) { return m == DesignerModel::kSlider ? "slider" : "boltzmann"; }

namespace {

StudyKind parse_kind(const std::string& s, const std::string& where) {
  for (auto k : {StudyKind::kMain, StudyKind::kEnvironments, StudyKind::kFeatures, StudyKind::kFactorial})
    if (s == study_kind_name(k)) return k;
  throw InputError(where + ": expected one of main, environments, features, factorial, got \"" + s + "\"");
}

DesignerModel parse_model(const std::string& s, const std::string& where) {
  if (s == "slider") return DesignerModel::kSlider;
  if (s == "boltzmann") return DesignerModel::kBoltzmann;
  throw InputError(where + ": expected \"slider\" or \"boltzmann\", got \"" + s + "\"");
}

// A non-empty array of strings without repeats, each read by `parse`.
template <class T, class F>
std::vector<T> parse_list(const json& j, const std::string& where, F parse) {
  require_array(j, where);
  if (j.empty()) throw InputError(where + ": expected at least one entry");
  std::vector<T> out;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!j[i].is_string()) throw InputError(at + ": expected a string");
    if (!seen.insert(j[i].get<std::string>()).second)
      throw InputError(at + ": \"" + j[i].get<std::string>() + "\" repeated");
    out.push_back(parse(j[i].get<std::string>(), at));
  }
  return out;
}

// A non-empty array of distinct integers in [lo, hi].
std::vector<int> parse_ints(const json& j, const std::string& where, int lo, int hi, const std::string& why) {
  require_array(j, where);
  if (j.empty()) throw InputError(where + ": expected at least one entry");
  std::vector<int> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!j[i].is_number_integer()) throw InputError(at + ": expected an integer");
    const long v = j[i].get<long>();
    if (v < lo || v > hi)
      throw InputError(at + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]" + why +
                       ", got " + std::to_string(v));
    if (std::count(out.begin(), out.end(), static_cast<int>(v)))
      throw InputError(at + ": " + std::to_string(v) + " repeated");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

// The slider designer's settings, read and written by their field list; at most k sliders a Run.
SliderDesignerOptions parse_slider(const json& j, const std::string& where, SliderDesignerOptions o, int features) {
  o = read_settings<SliderDesignerOptions>(j, where, o);
  if (o.sliders_per_run > features)
    throw InputError(where + ".sliders_per_run: expected at most the domain's " + std::to_string(features) +
                     " features, got " + std::to_string(o.sliders_per_run));
  return o;
}

// The regret reference's domain: the training domain's settings with `patch` merged over them
// (RFC 7396). It must plan the same problem: same kind, features, proxy space and ε.
std::shared_ptr<const Domain> reference_domain(const json& patch, const std::string& where, const Domain& domain) {
  if (!patch.is_object()) throw InputError(where + ": expected an object of domain settings");
  if (patch.empty()) return nullptr;
  if (patch.contains("kind"))
    throw InputError(where + ".kind: the reference plans in the training set's domain (" + domain.kind() +
                     "); leave it out");
  json merged = domain.to_json();
  merged.merge_patch(patch);
  std::shared_ptr<const Domain> d = make_domain(merged, where);
  auto same = [&](bool ok, const std::string& what) {
    if (!ok)
      throw InputError(where + ": changes the " + what +
                       "; only settings of how plans are searched for (e.g. planner.restarts) may differ");
  };
  same(d->feature_names() == domain.feature_names(), "features");
  same(d->proxy_space().lower == domain.proxy_space().lower && d->proxy_space().upper == domain.proxy_space().upper,
       "proxy space");
  same(d->feasible_epsilon() == domain.feasible_epsilon(), "feasible_epsilon");
  // The rest of what defines the problem (the arm's margin, smoothness weight, waypoints,
  // feature scales): a reference for another problem would score plans it cannot compare.
  const json problem = d->problem_json(), training = domain.problem_json();
  if (problem != training) {
    const json diff = json::diff(training, problem);
    std::string path = diff.empty() ? std::string() : diff[0].value("path", "");  // "/planner/margin"
    std::replace(path.begin(), path.end(), '/', '.');
    throw InputError(where + path +
                     ": changes a setting of the planning problem; only settings of how plans are searched for (e.g. "
                     "planner.restarts) may differ");
  }
  return d;
}

bool domain_reports_presence(const Domain& d, std::uint64_t seed) {
  Rng rng(seed);
  return !d.random_environment(rng, "probe")->features_present().empty();
}
}  // namespace

long distinct_feature_sets(int k, int present, bool allow_all) {
  auto choose = [](int n, int r) {
    long c = 1;
    for (int i = 1; i <= r; ++i) c = c * (n - r + i) / i;
    return c;
  };
  if (present > 0) return choose(k, present);
  long total = (1L << std::min(k, 40)) - 1;  // non-empty subsets
  return allow_all ? total : total - 1;
}

StudyConfig read_study_config(const std::string& path) {
  json j = read_json_file(path);
  ObjectReader r(j, path);
  if (r.string("format") != "ird.study") throw InputError(r.path("format") + ": expected \"ird.study\"");
  StudyConfig c;
  c.kind = parse_kind(r.string("kind"), r.path("kind"));
  fs::path p(r.string("training"));
  if (p.is_relative()) p = fs::path(path).parent_path() / p;
  c.training_path = p.lexically_normal().string();
  c.training = read_world(c.training_path);
  const Domain& domain = *c.training.domain;
  const auto& names = domain.feature_names();
  const int k = domain.num_features();
  const int n_main = static_cast<int>(c.training.environments.size());
  c.truth = require_named_vector(r.required("truth"), r.path("truth"), names);
  check_in_box(c.truth, domain.proxy_space(), r.path("truth"));
  if (const json* m = r.optional("models")) c.models = parse_list<DesignerModel>(*m, r.path("models"), parse_model);
  if (const json* m = r.optional("joint_normalisers"))
    c.joint_normalisers = parse_list<JointNormaliser>(*m, r.path("joint_normalisers"), parse_joint_normaliser);
  c.prior = Prior::uniform(domain.proxy_space());
  if (const json* pr = r.optional("prior")) c.prior = parse_prior(*pr, r.path("prior"), domain.proxy_space(), names);
  if (const json* s = r.optional("slider")) c.slider = parse_slider(*s, r.path("slider"), c.slider, k);
  // The generator's count is each cell's; the features study sets the presence rules per cell.
  if (const json* g = r.optional("generator"); g && g->is_object()) {
    std::vector<std::string> per_cell{"count"};
    if (c.kind == StudyKind::kFeatures)
      per_cell.insert(per_cell.end(), {"features_present", "allow_all_features", "allow_alike"});
    for (const auto& key : per_cell)
      if (g->contains(key))
        throw InputError(r.path("generator") + "." + key + ": set per cell by the " + study_kind_name(c.kind) +
                         " study; leave it out");
  }
  read_fields(r, c);
  // The sweeps' cells, checked against what the domain can have.
  const bool presence = domain_reports_presence(domain, 1);
  if (const json* e = r.optional("environments")) {
    const long limit = presence ? distinct_feature_sets(k, 0, false) : 100000;
    c.environments = parse_ints(*e, r.path("environments"), 2, static_cast<int>(std::min(limit, 100000L)),
                                presence ? " (environments must show different sets of the " + std::to_string(k) +
                                               " features, never all of them)"
                                         : "");
  }
  if (const json* f = r.optional("features_per_environment")) {
    if (!presence && c.kind == StudyKind::kFeatures)
      throw InputError(r.path("features_per_environment") + ": the " + domain.kind() +
                       " domain's environments always show every feature; no cell can vary them");
    c.features_per_environment = parse_ints(*f, r.path("features_per_environment"), 1, k,
                                            " (the domain has " + std::to_string(k) + " features)");
  } else if (c.kind == StudyKind::kFeatures && !presence) {
    throw InputError(
        r.path("kind") + ": the " + domain.kind() +
        " domain's environments always show every feature; a features study needs a domain that varies them");
  }
  if (c.kind == StudyKind::kFeatures)
    for (int f : c.features_per_environment)
      if (f > k)
        throw InputError(r.path("features_per_environment") + ": " + std::to_string(f) +
                         " features per environment, but the domain has " + std::to_string(k));
  if (const json* f = r.optional("factorial")) {
    ObjectReader fr(*f, r.path("factorial"));
    c.factorial_samples = static_cast<int>(fr.integer("samples", c.factorial_samples, 4, 100000));
    fr.finish();
  }
  if (const json* rd = r.optional("reference_domain"))
    c.reference = reference_domain(*rd, r.path("reference_domain"), domain);
  if (c.reference) c.reference_domain = *r.optional("reference_domain");
  if (c.kind == StudyKind::kEnvironments && presence)
    for (int n : c.environments)
      if (n > n_main && n > distinct_feature_sets(k, 0, false))
        throw InputError(r.path("environments") + ": " + std::to_string(n) +
                         " environments cannot show different sets of " + std::to_string(k) + " features");
  r.finish();
  validate_settings(c, r);
  return c;
}

json study_config_json(const StudyConfig& c, const std::string& training) {
  const auto& names = c.training.domain->feature_names();
  json models = json::array(), normalisers = json::array();
  for (auto m : c.models) models.push_back(designer_model_name(m));
  for (auto n : c.joint_normalisers) normalisers.push_back(joint_normaliser_name(n));
  json j = {{"format", "ird.study"},
            {"kind", study_kind_name(c.kind)},
            {"training", training},
            {"truth", named_vector(c.truth, names)},
            {"models", models},
            {"joint_normalisers", normalisers},
            {"prior", prior_json(c.prior, names)},
            {"slider", settings_json(c.slider)},
            {"environments", c.environments},
            {"features_per_environment", c.features_per_environment},
            {"factorial", {{"samples", c.factorial_samples}}}};
  write_fields(j, c);
  if (!c.reference_domain.empty()) j["reference_domain"] = c.reference_domain;
  // What each cell sets is not the file's to give (read_study_config refuses it).
  j["generator"].erase("count");
  if (c.kind == StudyKind::kFeatures)
    for (const char* key : {"features_present", "allow_all_features", "allow_alike"}) j["generator"].erase(key);
  return j;
}

}  // namespace ird
