#include "ird/studies/experiment.hpp"

#include "ird/io/formats.hpp"
#include "ird/io/settings_json.hpp"
#include "ird/tables/table_chunks.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

namespace ird {

ExperimentFile read_experiment(const std::string& path) {
  json j = read_json_file(path);
  ObjectReader r(j, path);
  if (r.string("format") != "ird.experiment") throw InputError(r.path("format") + ": expected \"ird.experiment\"");
  ExperimentFile f;
  f.training_path = r.string("training");
  std::filesystem::path p(f.training_path);
  if (p.is_relative()) p = std::filesystem::path(path).parent_path() / p;
  f.training_path = p.lexically_normal().string();
  f.training = read_world(f.training_path);
  const Domain& domain = *f.training.domain;
  const auto& names = domain.feature_names();
  ExperimentConfig& c = f.config;
  c.truth = require_named_vector(r.required("truth"), r.path("truth"), names);
  check_in_box(c.truth, domain.proxy_space(), r.path("truth"));
  c.prior = Prior::uniform(domain.proxy_space());
  if (const json* pr = r.optional("prior")) c.prior = parse_prior(*pr, r.path("prior"), domain.proxy_space(), names);
  read_fields(r, c);
  r.finish();
  validate_settings(c, r);
  return f;
}

json experiment_json(const ExperimentConfig& c, const std::vector<std::string>& names, const std::string& training) {
  json j = {{"format", "ird.experiment"},
            {"training", training},
            {"truth", named_vector(c.truth, names)},
            {"prior", prior_json(c.prior, names)}};
  write_fields(j, c);
  return j;
}

// --- the study ------------------------------------------------------------------------------
namespace {

// The regret of `policies` on this rank's share of the test environments (t on rank t mod
// size), gathered on rank 0 into the report of all of them: the same numbers as one
// evaluate_regret over all (each test environment is planned on its own, its reference
// included). Other ranks get their share. NaN (an infeasible plan) travels as JSON null.
RegretReport regret_on_ranks(EnvironmentSet& tests, const Vector& truth, const std::vector<Policy>& policies,
                             const Execution& execution, const Ranks& ranks) {
  const int n = static_cast<int>(tests.size());
  EnvironmentSet mine;
  std::vector<int> index;
  for (int t = ranks.rank(); t < n; t += ranks.size()) {
    mine.push_back(std::move(tests[t]));
    index.push_back(t);
  }
  RegretReport part = evaluate_regret(mine, truth, policies, execution);
  for (std::size_t k = 0; k < index.size(); ++k) tests[index[k]] = std::move(mine[k]);  // given back
  auto number = [](double x) { return std::isnan(x) ? json(nullptr) : json(x); };
  json rows = json::array();
  for (std::size_t k = 0; k < index.size(); ++k) {
    const auto e = static_cast<Eigen::Index>(k);
    json regret = json::array(), status = json::array();
    for (Eigen::Index p = 0; p < part.regret.cols(); ++p) regret.push_back(number(part.regret(e, p)));
    for (PlanStatus st : part.status[k]) status.push_back(plan_status_name(st));
    rows.push_back({{"test", index[k]},
                    {"planned", number(part.planned[e])},
                    {"reference", number(part.reference[e])},
                    {"planned_status", plan_status_name(part.planned_status[k])},
                    {"regret", regret},
                    {"status", status}});
  }
  const std::vector<std::string> gathered = ranks.gather(rows.dump());
  if (!ranks.root()) return part;
  auto value = [](const json& x) { return x.is_null() ? std::numeric_limits<double>::quiet_NaN() : x.get<double>(); };
  const auto p_count = static_cast<Eigen::Index>(policies.size());
  RegretReport all;
  all.policies = part.policies;
  all.planned = Vector::Constant(n, std::numeric_limits<double>::quiet_NaN());
  all.reference = all.planned;
  all.regret = Matrix::Constant(n, p_count, std::numeric_limits<double>::quiet_NaN());
  all.status.assign(static_cast<std::size_t>(n), {});
  all.planned_status.assign(static_cast<std::size_t>(n), PlanStatus::kOptimal);
  int filled = 0;
  for (const std::string& g : gathered)
    for (const json& row : json::parse(g)) {
      const int t = row.at("test").get<int>();
      all.planned[t] = value(row.at("planned"));
      all.reference[t] = value(row.at("reference"));
      all.planned_status[static_cast<std::size_t>(t)] =
          parse_plan_status(row.at("planned_status").get<std::string>(), "regret rows");
      for (Eigen::Index p = 0; p < p_count; ++p) all.regret(t, p) = value(row.at("regret")[p]);
      for (const json& st : row.at("status"))
        all.status[static_cast<std::size_t>(t)].push_back(parse_plan_status(st.get<std::string>(), "regret rows"));
      ++filled;
    }
  IRD_CHECK(filled == n, "regret: a test environment was never gathered");
  return all;
}

}  // namespace

ExperimentResult run_experiment(const World& training, const ExperimentConfig& c, const Execution& execution,
                                const Ranks& ranks) {
  auto start = std::chrono::steady_clock::now();
  const Domain& domain = *training.domain;
  const EnvironmentSet& envs = training.environments;
  check_in_box(c.truth, domain.proxy_space(), "experiment: truth");
  if (c.designers < 1) throw InputError("experiment: designers: expected >= 1");
  Prior prior = c.prior.support.dim() == domain.num_features() ? c.prior : Prior::uniform(domain.proxy_space());
  ExperimentResult r;

  // Shared by every designer: the candidate pool, the proxy tables (common random numbers),
  // and the random test environments.
  // Every random stream is derived by name from the master seed (docs/algorithms.md).
  DesignerOptions d = c.designer;
  d.seed = derive_seed(c.seed, "candidates");
  SimulatedDesigner designer(domain, envs, c.truth, d, execution);
  ProxySamples proxies = sample_proxies(domain.proxy_space(), c.proxies, derive_seed(c.seed, "proxies"));
  std::vector<ProxyTable> tables;
  if (ranks.size() == 1) {
    tables = build_tables(envs, proxies, execution);
  } else {
    // Planned in chunks across the ranks, then every rank infers with the same tables.
    tables = build_tables_in_chunks(envs, domain, proxies, execution, ranks, {});
    const std::string shared = ranks.broadcast(ranks.root() ? tables_json(proxies, tables).dump() : std::string());
    if (!ranks.root()) tables = parse_tables(json::parse(shared), "proxy tables from rank 0", domain, envs).second;
  }
  for (const auto& t : tables) r.table_status.emplace_back(t.environment, t.plan_counts);
  r.feasible = feasible_sets(envs, tables, c.truth, domain.feasible_epsilon());
  Rng test_rng(derive_seed(c.seed, "tests"));
  EnvironmentSet tests;
  for (int t = 0; t < c.test_count; ++t)
    tests.push_back(domain.random_environment(test_rng, "test-" + std::to_string(t + 1)));

  for (int i = 0; i < c.designers; ++i) {
    // 1. One participant designs independently and jointly.
    DesignerRun run;
    const std::uint64_t seed_i = derive_seed(c.seed, "designer", static_cast<std::uint64_t>(i));
    Rng rng(derive_seed(seed_i, "choices"));
    run.independent_proxies = designer.design(DesignMode::kIndependent, rng);
    run.joint_proxy = designer.design(DesignMode::kJoint, rng)[0];
    // 2. The two posteriors.
    SamplerOptions so = c.sampler;
    so.seed = derive_seed(seed_i, "posterior.independent");
    run.independent = infer_posterior(domain, envs, tables, run.independent_proxies, DesignMode::kIndependent, c.beta,
                                      prior, so, JointNormaliser::kProduct, execution);
    so.seed = derive_seed(seed_i, "posterior.augmented");
    run.augmented = infer_posterior(domain, envs, tables, {run.joint_proxy}, DesignMode::kJoint, c.beta, prior, so,
                                    c.joint_normaliser, execution);
    r.designers.push_back(std::move(run));
  }
  // 3. Regret of every designer's five ways of planning, in one evaluation, so that each test
  // environment has one reference (the best trajectory known for θ*) shared by all designers.
  std::vector<Policy> policies;
  const RiskAverseOptions risk = c.risk;
  for (const DesignerRun& run : r.designers) {
    const Vector ind_mean = run.independent.posterior.mean(), aug_mean = run.augmented.posterior.mean();
    const FeatureMatrix* ind = &run.independent.posterior.draws;
    const FeatureMatrix* aug = &run.augmented.posterior.draws;
    const Vector joint = run.joint_proxy;
    policies.push_back({"nominal joint", [joint](const Environment& e) { return e.plan(joint); }});
    policies.push_back(
        {"augmented joint, mean", [aug_mean](const Environment& e) { return plan_with_mean(e, aug_mean); }});
    policies.push_back({"augmented joint, risk-averse", [aug, aug_mean, risk](const Environment& e) {
                          return plan_risk_averse(e, *aug, aug_mean, risk);
                        }});
    policies.push_back({"independent, mean", [ind_mean](const Environment& e) { return plan_with_mean(e, ind_mean); }});
    policies.push_back({"independent, risk-averse", [ind, ind_mean, risk](const Environment& e) {
                          return plan_risk_averse(e, *ind, ind_mean, risk);
                        }});
  }
  RegretReport all = ranks.size() == 1 ? evaluate_regret(tests, c.truth, policies, execution)
                                       : regret_on_ranks(tests, c.truth, policies, execution, ranks);
  if (!ranks.root()) return r;  // rank 0 holds the regret of every test environment
  // Rows (designer, test environment), designer-major; columns the five methods.
  constexpr Eigen::Index kMethods = 5;
  r.regret.policies.assign(all.policies.begin(), all.policies.begin() + kMethods);
  r.regret.planned = all.planned.replicate(c.designers, 1);
  r.regret.reference = all.reference.replicate(c.designers, 1);
  r.regret.regret.resize(static_cast<Eigen::Index>(c.designers) * c.test_count, kMethods);
  r.regret.status.assign(static_cast<std::size_t>(c.designers) * c.test_count, {});
  r.regret.planned_status.clear();
  for (int i = 0; i < c.designers; ++i) {
    r.regret.regret.middleRows(static_cast<Eigen::Index>(i) * c.test_count, c.test_count) =
        all.regret.middleCols(static_cast<Eigen::Index>(i) * kMethods, kMethods);
    for (int t = 0; t < c.test_count; ++t) {
      const auto& row = all.status[static_cast<std::size_t>(t)];
      r.regret.status[static_cast<std::size_t>(i) * c.test_count + t].assign(row.begin() + i * kMethods,
                                                                             row.begin() + (i + 1) * kMethods);
    }
    r.regret.planned_status.insert(r.regret.planned_status.end(), all.planned_status.begin(), all.planned_status.end());
  }
  for (const auto& t : tests) r.test_names.push_back(t->name());
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

namespace {
json posterior_summary(const SamplerResult& s, const std::vector<std::string>& names) {
  json j = sampler_summary_json(s.summary, names);
  j["mean"] = named_vector(s.posterior.mean(), names);
  j["sd"] = named_vector(s.posterior.sd(), names);
  return j;
}
}  // namespace

json experiment_result_json(const ExperimentResult& r, const World& training, const ExperimentConfig& c) {
  const auto& names = training.domain->feature_names();
  json designers = json::array();
  for (const auto& run : r.designers) {
    json ind = json::object();
    for (std::size_t e = 0; e < training.environments.size(); ++e)
      ind[training.environments[e]->name()] = named_vector(run.independent_proxies[e], names);
    designers.push_back({{"proxies", {{"independent", ind}, {"joint", named_vector(run.joint_proxy, names)}}},
                         {"posteriors",
                          {{"independent", posterior_summary(run.independent, names)},
                           {"augmented_joint", posterior_summary(run.augmented, names)}}}});
  }
  json regret = json::array();
  Vector mean = r.regret.mean(), sd = r.regret.sd();
  const Eigen::Index per = c.test_count;
  for (std::size_t p = 0; p < r.regret.policies.size(); ++p) {
    const auto col = r.regret.regret.col(static_cast<Eigen::Index>(p));
    json per_designer = json::array();
    for (std::size_t i = 0; i < r.designers.size(); ++i)
      per_designer.push_back(mean_of_finite(col.segment(static_cast<Eigen::Index>(i) * per, per)));
    regret.push_back({{"policy", r.regret.policies[p]},
                      {"mean", mean[static_cast<Eigen::Index>(p)]},
                      {"sd", sd[static_cast<Eigen::Index>(p)]},
                      {"per_designer_mean", per_designer}});
  }
  json feasible = json::object();
  for (std::size_t e = 0; e < training.environments.size(); ++e)
    feasible[training.environments[e]->name()] = r.feasible.fraction[e];
  // Rows of the regret report are (designer, test environment), designer-major.
  std::vector<std::string> rows;
  for (std::size_t i = 0; i < r.designers.size(); ++i)
    for (const auto& name : r.test_names) rows.push_back("designer " + std::to_string(i + 1) + ", " + name);
  json tables_status = json::object();
  for (const auto& t : r.table_status) tables_status[t.first] = t.second.to_json();
  return {{"format", "ird.experiment_result"},
          {"seed", c.seed},
          {"truth", named_vector(c.truth, names)},
          {"designers", designers},
          {"feasible_sets", {{"per_environment", feasible}, {"intersection", r.feasible.intersection}}},
          {"regret", regret},
          {"reference", regret_reference_json(r.regret)},
          {"plan_status", {{"proxy_tables", tables_status}, {"regret", regret_status_json(r.regret, rows)}}},
          {"test_count", c.test_count},
          {"wall_seconds", r.wall_seconds}};
}

json regret_reference_json(const RegretReport& r) {
  const double n = std::max<double>(1.0, static_cast<double>(r.planned.size()));
  const double shortfall = mean_of_finite(r.reference - r.planned);  // NaN where the plan under θ* is infeasible
  return {{"beaten_fraction", r.reference_improved() / n},
          {"mean_shortfall", std::isfinite(shortfall) ? shortfall : 0.0}};
}

std::string regret_table(const RegretReport& r) {
  std::ostringstream os;
  Vector mean = r.mean(), sd = r.sd();
  char line[160];
  std::snprintf(line, sizeof line, "%-32s %10s %10s\n", "method", "regret", "sd");
  os << line;
  for (std::size_t p = 0; p < r.policies.size(); ++p) {
    std::snprintf(line, sizeof line, "%-32s %10.4f %10.4f\n", r.policies[p].c_str(), mean[static_cast<Eigen::Index>(p)],
                  sd[static_cast<Eigen::Index>(p)]);
    os << line;
  }
  os << regret_status_note(r);
  if (r.reference_improved() > 0) {
    const json ref = regret_reference_json(r);
    os << "(the planner's own plan under the true weights was beaten by another plan in "
       << std::lround(100 * ref["beaten_fraction"].get<double>()) << " % of test environments, by "
       << ref["mean_shortfall"].get<double>() << " on average; regret is measured against the best plan known)\n";
  }
  return os.str();
}

}  // namespace ird
