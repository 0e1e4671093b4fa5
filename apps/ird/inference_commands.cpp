// `ird infer`, `ird evaluate`, `ird feasible` and `ird demo`: posteriors, regret, feasible
// sets and the demo study.
#include "commands.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include "command_support.hpp"
#include "ird/core/data_dir.hpp"
#include "ird/evaluation/evaluation.hpp"
#include "ird/evaluation/posterior_planning.hpp"
#include "ird/io/formats.hpp"
#include "ird/io/plot.hpp"
#include "ird/studies/experiment.hpp"
#include "mpi_ranks.hpp"

namespace ird::cli {

Command add_infer(CLI::App& app) {
  struct State : Common {
    std::string world, design, prior, plot;
    TableFlags tables;
    double beta = 20.0;
    std::string joint_normaliser = "product";
    SamplerOptions so;
  };
  auto s = std::make_shared<State>();
  app.add_option("-w,--world", s->world, "Training environments file")->required();
  app.add_option("-d,--design", s->design, "Designed proxies file (ird.proxies, as `ird design` writes)")->required();
  app.add_option("--joint-normaliser", s->joint_normaliser,
                 "Joint proxies: product (of the environments' normalisers) or joint (one normaliser)")
      ->capture_default_str();
  add_table_flags(app, s->tables);
  app.add_option("--beta", s->beta, "Observation model's rationality beta")
      ->check(kPositiveNumber)
      ->capture_default_str();
  app.add_option("--prior", s->prior, "Prior file ({\"kind\": \"uniform\"} or gaussian); default uniform");
  add_flags(app, s->so);
  app.add_option("--plot", s->plot, "Also write the posterior marginals as SVG");
  add_seed(app, *s);
  add_threads(app, *s);
  add_out(app, *s);
  return [s] {
    OutputFiles out(
        {{"--world", s->world}, {"--design", s->design}, {"--tables", s->tables.file}, {"--prior", s->prior}});
    expect_out(out, *s);
    if (!s->plot.empty()) out.expect(s->plot, "--plot");
    s->so.seed = s->seed;
    check_flags(s->so, "infer");
    const JointNormaliser normaliser = parse_joint_normaliser(s->joint_normaliser, "infer: --joint-normaliser");
    World w = read_world(s->world);
    const Domain& d = *w.domain;
    ProxySet p = parse_proxies(read_json_file(s->design), s->design, env_names(w), d.feature_names(), d.proxy_space());
    auto tables = load_or_build_tables(s->tables, w, s->seed, s->threads);
    Prior prior = s->prior.empty()
                      ? Prior::uniform(d.proxy_space())
                      : parse_prior(read_json_file(s->prior), s->prior, d.proxy_space(), d.feature_names());
    SamplerResult r =
        infer_posterior(d, w.environments, tables, p.proxies, p.mode, s->beta, prior, s->so, normaliser, execution(*s));
    std::cerr << r.summary.BriefReport() << "\n";
    if (!s->plot.empty()) {
      Vector none = Vector::Constant(d.num_features(), NAN);
      out.add(s->plot,
              posterior_svg(d.feature_names(), {{mode_name(p.mode), &r.posterior.draws}}, none, d.proxy_space(),
                            "posterior (" + mode_name(p.mode) + ")"),
              "--plot");
    }
    emit(out, *s, posterior_json(r, p.mode, s->beta, d.feature_names()));
    out.commit();
  };
}

Command add_evaluate(CLI::App& app) {
  struct State : Common {
    std::string world, test, truth, plot;
    std::vector<std::string> posteriors, weights;
    int test_count = 100;
    RiskAverseOptions risk;
  };
  auto s = std::make_shared<State>();
  app.add_option("-w,--world", s->world, "Any environments file of the domain (its settings are used)")->required();
  app.add_option("--truth", s->truth, "True weights file")->required();
  app.add_option("--test", s->test, "Test environments file (default: --test-count random ones)");
  app.add_option("-n,--test-count", s->test_count, "Random test environments")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--posterior", s->posteriors, "Posterior file; adds its mean and risk-averse plans (repeatable)");
  app.add_option("--weights", s->weights,
                 "Weights file, or a joint design (ird.proxies), planned as is: nominal (repeatable)");
  FlagOptions risk_flags;
  risk_flags.prefix = "risk_averse.";
  add_flags(app, s->risk, risk_flags);
  app.add_option("--plot", s->plot, "Also write the regret comparison as SVG");
  add_seed(app, *s);
  add_threads(app, *s);
  add_out(app, *s);
  app.get_option("--out")->description("Output JSON file ('-': standard output; default: none, only the table)");
  return [s] {
    std::vector<std::pair<std::string, std::string>> inputs{
        {"--world", s->world}, {"--truth", s->truth}, {"--test", s->test}};
    for (const auto& f : s->posteriors) inputs.emplace_back("--posterior", f);
    for (const auto& f : s->weights) inputs.emplace_back("--weights", f);
    OutputFiles out(inputs);
    if (!s->out.empty()) expect_out(out, *s);
    if (!s->plot.empty()) out.expect(s->plot, "--plot");
    World w = read_world(s->world);
    const Domain& d = *w.domain;
    Vector truth = read_weights(s->truth, d);
    EnvironmentSet tests;
    if (!s->test.empty()) {
      World t = read_world(s->test);
      if (t.domain->to_json() != d.to_json()) throw InputError(s->test + ": domain: differs from " + s->world + "'s");
      tests = std::move(t.environments);
    } else {
      Rng rng(s->seed);
      for (int i = 0; i < s->test_count; ++i)
        tests.push_back(d.random_environment(rng, "test-" + std::to_string(i + 1)));
    }
    if (s->posteriors.empty() && s->weights.empty())
      throw InputError("evaluate: give at least one --posterior or --weights");
    // Policies keep what they plan with alive in shared state.
    std::vector<Policy> policies;
    auto risk = s->risk;
    for (const auto& f : s->weights) {
      json j = read_json_file(f);
      // A joint design file (ird.proxies, mode joint) is a set of weights too.
      const bool design = j.is_object() && j.contains("format") && j["format"] == "ird.proxies";
      if (design && j.contains("mode") && j["mode"] == "independent")
        throw InputError(f +
                         ": mode: --weights needs one set of weights; an independent design has one per "
                         "environment (infer a posterior from it and pass --posterior)");
      auto theta = std::make_shared<Vector>(
          design ? parse_proxies(j, f, env_names(w), d.feature_names(), d.proxy_space()).proxies.at(0)
                 : parse_weights(j, f, d.feature_names(), d.proxy_space()));
      policies.push_back(
          {std::filesystem::path(f).stem().string(), [theta](const Environment& e) { return e.plan(*theta); }});
    }
    for (const auto& f : s->posteriors) {
      auto post =
          std::make_shared<PosteriorFile>(parse_posterior(read_json_file(f), f, d.feature_names(), d.proxy_space()));
      auto mean = std::make_shared<Vector>(post->posterior.mean());
      std::string label = std::filesystem::path(f).stem().string();
      policies.push_back({label + ", mean", [mean](const Environment& e) { return plan_with_mean(e, *mean); }});
      policies.push_back({label + ", risk-averse", [post, mean, risk](const Environment& e) {
                            return plan_risk_averse(e, post->posterior.draws, *mean, risk);
                          }});
    }
    RegretReport r = evaluate_regret(tests, truth, policies, execution(*s));
    const bool json_to_stdout = s->out == "-";
    (json_to_stdout ? std::cerr : std::cout) << regret_table(r);
    std::vector<std::string> test_names;
    for (const auto& t : tests) test_names.push_back(t->name());
    if (!s->plot.empty())
      out.add(s->plot, regret_svg(r, "regret on " + std::to_string(tests.size()) + " test environments"), "--plot");
    json rows = json::array();
    Vector mean = r.mean(), sd = r.sd();
    for (std::size_t p = 0; p < r.policies.size(); ++p)
      rows.push_back({{"policy", r.policies[p]},
                      {"mean", mean[static_cast<Eigen::Index>(p)]},
                      {"sd", sd[static_cast<Eigen::Index>(p)]},
                      {"per_environment", to_json_array(r.regret.col(static_cast<Eigen::Index>(p)))}});
    if (!s->out.empty())
      emit(out, *s,
           {{"format", "ird.regret"},
            {"test_count", tests.size()},
            {"regret", rows},
            {"reference", regret_reference_json(r)},
            {"plan_status", regret_status_json(r, test_names)}});
    out.commit();
  };
}

Command add_feasible(CLI::App& app) {
  struct State : Common {
    std::string world, truth;
    TableFlags tables;
  };
  auto s = std::make_shared<State>();
  app.add_option("-w,--world", s->world, "Environments file")->required();
  app.add_option("--truth", s->truth, "True weights file")->required();
  add_table_flags(app, s->tables);
  add_seed(app, *s);
  add_threads(app, *s);
  add_out(app, *s);
  return [s] {
    OutputFiles out({{"--world", s->world}, {"--truth", s->truth}, {"--tables", s->tables.file}});
    expect_out(out, *s);
    World w = read_world(s->world);
    auto tables = load_or_build_tables(s->tables, w, s->seed, s->threads);
    FeasibleSets f =
        feasible_sets(w.environments, tables, read_weights(s->truth, *w.domain), w.domain->feasible_epsilon());
    json per = json::object();
    for (std::size_t e = 0; e < w.environments.size(); ++e) per[w.environments[e]->name()] = f.fraction[e];
    emit(out, *s,
         {{"format", "ird.feasible_sets"},
          {"epsilon", w.domain->feasible_epsilon()},
          {"proxies", tables[0].num_proxies()},
          {"per_environment", per},
          {"intersection", f.intersection}});
    out.commit();
  };
}

Command add_demo(CLI::App& app) {
  struct State {
    std::string config;  // empty: the bundled one, found when the command runs
    std::string out_dir = "results";
    ExperimentConfig overrides;  ///< the flags given replace the file's values
    int threads = 0;
  };
  auto s = std::make_shared<State>();
  app.add_option("--config", s->config,
                 "Experiment file (ird.experiment; default: examples/grid/demo.json of the bundled data)");
  app.add_option("--out-dir", s->out_dir, "Folder for results.json, regret.svg, posterior.svg")->capture_default_str();
  const std::set<std::string> overridable = {"seed", "test_count", "designers"};
  FlagOptions override_flags;
  override_flags.only = overridable;
  override_flags.aliases = {{"test_count", "-n"}};
  override_flags.override_help = true;
  add_flags(app, s->overrides, override_flags);
  app.add_option("--threads", s->threads, "Threads (0: all cores); results do not depend on it")
      ->check(kNonNegativeInteger);
  return [s, &app, overridable] {
    // Before the study runs: an output folder (or a folder above it) that is a file.
    for (std::filesystem::path p(s->out_dir); !p.empty(); p = p.parent_path()) {
      std::error_code ec;
      auto status = std::filesystem::status(p, ec);
      if (std::filesystem::exists(status)) {
        if (!std::filesystem::is_directory(status))
          throw InputError("demo: --out-dir: " + p.string() + " is a file, expected a directory");
        break;
      }
      if (p == p.parent_path()) break;
    }
    ExperimentFile f = read_experiment(s->config.empty() ? data_dir() + "/examples/grid/demo.json" : s->config);
    OutputFiles out({{"--config", s->config}, {"the experiment's training set", f.training_path}});
    for (const char* name : {"/results.json", "/regret.svg", "/posterior.svg"})
      out.expect(s->out_dir + name, "--out-dir");
    ExperimentConfig& c = f.config;
    apply_given_flags(app, s->overrides, c, overridable);
    const Domain& d = *f.training.domain;
    const Ranks& cluster = ranks();  // under mpirun: tables and regret split across ranks; rank 0 writes
    if (cluster.root())
      std::cout << "ird demo: " << f.training.environments.size() << " training environments (" << f.training_path
                << "), " << c.proxies << " proxies, " << c.test_count << " test environments, seed " << c.seed
                << (cluster.size() > 1 ? ", " + std::to_string(cluster.size()) + " ranks" : std::string()) << "\n";
    ExperimentResult r = run_experiment(f.training, c, {s->threads, cluster.root()}, cluster);
    if (!cluster.root()) return;
    int poor = 0;
    for (const auto& run : r.designers) poor += !run.independent.is_success() + !run.augmented.is_success();
    const DesignerRun& first = r.designers[0];
    std::cout << "designer 1, independent posterior:     " << first.independent.summary.BriefReport() << "\n"
              << "designer 1, augmented joint posterior: " << first.augmented.summary.BriefReport() << "\n"
              << "posteriors whose sampler reported a problem: " << poor << " of " << 2 * r.designers.size() << "\n"
              << "feasible-set intersection of the training set: " << r.feasible.intersection << "\n";
    for (const auto& [env, counts] : r.table_status)
      if (!counts.all_converged()) std::cout << "proxy table of " << env << ": " << counts.brief() << "\n";
    std::cout << "\n"
              << "regret over " << r.designers.size() << " simulated designers x " << c.test_count
              << " test environments:\n"
              << regret_table(r.regret);
    out.add(s->out_dir + "/results.json", experiment_result_json(r, f.training, c).dump(1) + "\n", "--out-dir");
    out.add(s->out_dir + "/regret.svg",
            regret_svg(r.regret, "regret: " + std::to_string(r.designers.size()) + " simulated designers x " +
                                     std::to_string(c.test_count) + " test environments"),
            "--out-dir");
    out.add(s->out_dir + "/posterior.svg",
            posterior_svg(d.feature_names(),
                          {{"independent", &first.independent.posterior.draws},
                           {"augmented joint", &first.augmented.posterior.draws}},
                          c.truth, d.proxy_space(), "posterior marginals of designer 1"),
            "--out-dir");
    out.commit();
    std::cout << "\nwrote " << s->out_dir << "/results.json, regret.svg, posterior.svg (" << r.wall_seconds << " s)\n";
  };
}

}  // namespace ird::cli
