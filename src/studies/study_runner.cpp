#include "ird/studies/study_runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "ird/core/parallel.hpp"
#include "ird/core/progress.hpp"
#include "ird/evaluation/evaluation.hpp"
#include "ird/io/formats.hpp"
#include "ird/io/output_files.hpp"
#include "ird/io/settings_json.hpp"
#include "ird/studies/experiment.hpp"
#include "study_csv.hpp"

namespace fs = std::filesystem;

namespace ird {

// --- the run ----------------------------------------------------------------------------------
namespace {

// One training set of the study and the cells (one per designer model) that use it.
struct Variant {
  std::string id;                 ///< "main", "environments-7", "factorial-small-large"
  json factors = json::object();  ///< factor columns → level
  std::uint64_t index = 0;        ///< seeds the variant's cells
};

// Cells whose files are all on disk.
bool cell_done(const fs::path& dir, const std::string& id) { return fs::exists(dir / "cells" / (id + ".json")); }

// Draws the sweep's training sets (the generator's rules; names train-1...).
EnvironmentSet generated(const StudyConfig& c, TrainingSetOptions t, const std::string& cell,
                         const EnvironmentSet* base, json& summary, const Execution& execution) {
  auto [set, s] = generate_training_set(*c.training.domain, c.truth, t, base, execution.quiet());
  if (!s.success)
    throw InputError("study: cell " + cell + ": no training set: " + s.message +
                     " (widen the generator's bounds or raise generator.max_attempts)");
  summary["generator_attempts"] = s.attempts;
  return std::move(set);
}

json set_summary(const EnvironmentSet& envs, const std::vector<ProxyTable>& tables, const Vector& truth, double epsilon,
                 json base) {
  FeasibleSets f = feasible_sets(envs, tables, truth, epsilon);
  json names = json::array(), fractions = json::array();
  for (std::size_t e = 0; e < envs.size(); ++e) {
    names.push_back(envs[e]->name());
    fractions.push_back(f.fraction[e]);
  }
  double mean = 0;
  for (double x : f.fraction) mean += x / static_cast<double>(f.fraction.size());
  base["environments"] = names;
  base["feasible"] = fractions;
  base["mean_feasible"] = mean;
  base["intersection"] = f.intersection;
  return base;
}

// What one simulated participant did and how it scored.
struct ParticipantResult {
  std::array<ConditionMeasures, 2> measures;
  std::array<std::vector<Vector>, 2> proxies;  ///< by Condition (0 independent, 1 joint)
  SubmissionScore independent;
  std::vector<SubmissionScore> joint;  ///< per joint normaliser
};

}  // namespace

StudySummary run_study(const StudyConfig& c, const std::string& out_dir, const Execution& execution,
                       std::vector<std::pair<std::string, std::string>> inputs, const Ranks& ranks) {
  const auto start = std::chrono::steady_clock::now();
  const Domain& domain = *c.training.domain;
  const auto& features = domain.feature_names();
  const int k = domain.num_features();
  const EnvironmentSet& main_set = c.training.environments;
  const int n_main = static_cast<int>(main_set.size());
  check_in_box(c.truth, domain.proxy_space(), "study: truth");
  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir / "cells", ec);
  if (ec) throw InputError("study: --out-dir " + out_dir + ": cannot create: " + ec.message());
  // The study's own files, checked now (a folder or an input where one should be fails before
  // the work) and written together at the end.
  inputs.emplace_back("the study's training set", c.training_path);
  OutputFiles outputs(inputs);
  auto csv_file = [&](DesignerModel m, JointNormaliser n) {
    return dir / ("study-" + std::string(designer_model_name(m)) + "-" + joint_normaliser_name(n) + ".csv");
  };
  for (DesignerModel m : c.models)
    for (JointNormaliser n : c.joint_normalisers) outputs.expect(csv_file(m, n).string(), "--out-dir");
  for (const char* name : {"study.json", "report.md"}) outputs.expect((dir / name).string(), "--out-dir");

  // 1. The settings on disk: a folder holds one study; a run with other settings is refused
  //    rather than mixed with its finished cells.
  const json settings = study_config_json(c, c.training_path);
  const fs::path settings_file = dir / "study-config.json";
  if (fs::exists(settings_file)) {
    if (read_json_file(settings_file.string()) != settings)
      throw InputError("study: --out-dir " + out_dir + " holds a study with other settings (" + settings_file.string() +
                       "); use another folder or remove it");
  } else {
    write_json_file(settings_file.string(), settings);
  }

  // 2. The variants (training sets) of the study, and its shared parts: the test environments
  //    from the main set's domain (one distribution for every cell) and the proxy sample.
  std::vector<Variant> variants;
  switch (c.kind) {
    case StudyKind::kMain:
      variants.push_back({"main", json::object(), 0});
      break;
    case StudyKind::kEnvironments:
      for (int n : c.environments)
        variants.push_back(
            {"environments-" + std::to_string(n), json{{"environments", n}}, static_cast<std::uint64_t>(n)});
      break;
    case StudyKind::kFeatures:
      for (int f : c.features_per_environment)
        variants.push_back(
            {"features-" + std::to_string(f), json{{"features_per_environment", f}}, static_cast<std::uint64_t>(f)});
      break;
    case StudyKind::kFactorial:
      for (const char* fsz : {"small", "large"})
        for (const char* isz : {"small", "large"})
          variants.push_back({std::string("factorial-") + fsz + "-" + isz,
                              json{{"feasible_size", fsz}, {"intersection_size", isz}},
                              static_cast<std::uint64_t>(variants.size())});
      break;
  }
  EnvironmentSet tests;
  {
    Rng rng(derive_seed(c.seed, "tests"));
    for (int t = 0; t < c.test_count; ++t)
      tests.push_back(domain.random_environment(rng, "test-" + std::to_string(t + 1)));
  }
  const ProxySamples proxy_sample = sample_proxies(domain.proxy_space(), c.proxies, derive_seed(c.seed, "proxies"));
  bool concurrent = true;
  for (const auto& e : main_set) concurrent = concurrent && e->concurrent_planning();
  // Designers and sampled sets run in parallel only where the planner gains from threads.
  const Execution parallel = concurrent ? execution : execution.serial();
  // The regret reference of every test environment, planned once (when the first cell needs it)
  // and shared by every designer and cell; plans with the same weights in a test environment
  // (e.g. a joint proxy scored under both normalisers) are planned once too.
  std::unique_ptr<RegretReference> reference;
  PolicyPlanCache test_plans;
  auto ensure_reference = [&] {
    if (reference) return;
    EnvironmentSet searched;
    if (c.reference)
      for (const auto& t : tests)
        searched.push_back(c.reference->parse_environment(t->to_json(), "study: reference for " + t->name()));
    reference = std::make_unique<RegretReference>(
        regret_reference(tests, c.truth, c.reference ? &searched : nullptr, execution));
  };

  // The factorial study's sampled sets, split at the medians (drawn only if a cell needs them).
  std::vector<int> quadrant_pick(4, -1);
  std::vector<EnvironmentSet> factorial_sets;
  std::vector<json> factorial_summaries;
  auto sample_factorial = [&] {
    if (!factorial_sets.empty()) return;
    const int s_count = c.factorial_samples;
    std::vector<EnvironmentSet> sets(s_count);
    std::vector<TrainingSetSummary> sums(s_count);
    Progress progress("study: sampling training sets", s_count, execution.progress);
    parallel_for(s_count, parallel, [&](int s) {
      TrainingSetOptions t = c.generator;
      t.count = n_main;
      t.seed = derive_seed(c.seed, "training sample", static_cast<std::uint64_t>(s));
      auto [set, sum] = generate_training_set(domain, c.truth, t, nullptr, Execution{1, false, execution.pool});
      sets[s] = std::move(set);
      sums[s] = sum;
      progress.advance();
    });
    progress.finish();
    std::vector<double> mean_feasible, intersection;
    std::vector<int> ok;
    for (int s = 0; s < s_count; ++s) {
      if (!sums[s].success) continue;
      double m = 0;
      for (double x : sums[s].feasible) m += x / static_cast<double>(sums[s].feasible.size());
      ok.push_back(s);
      mean_feasible.push_back(m);
      intersection.push_back(sums[s].intersection);
    }
    auto median = [](std::vector<double> v) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      const std::size_t h = v.size() / 2;
      return v.size() % 2 ? v[h] : (v[h - 1] + v[h]) / 2;
    };
    const double mf = median(mean_feasible), mi = median(intersection);
    std::vector<std::vector<int>> quadrant(4);  // small/large feasible × small/large intersection
    for (std::size_t i = 0; i < ok.size(); ++i)
      quadrant[(mean_feasible[i] > mf ? 2 : 0) + (intersection[i] > mi ? 1 : 0)].push_back(static_cast<int>(i));
    Rng rng(derive_seed(c.seed, "quadrant choice"));
    for (int q = 0; q < 4; ++q) {
      if (quadrant[q].empty()) continue;
      const int pick =
          quadrant[q][std::uniform_int_distribution<int>(0, static_cast<int>(quadrant[q].size()) - 1)(rng)];
      quadrant_pick[q] = static_cast<int>(factorial_sets.size());
      factorial_sets.push_back(std::move(sets[ok[pick]]));
      factorial_summaries.push_back({{"sampled_sets", s_count},
                                     {"accepted_sets", ok.size()},
                                     {"median_mean_feasible", mf},
                                     {"median_intersection", mi},
                                     {"sample", ok[pick]}});
    }
    if (factorial_sets.empty()) factorial_sets.emplace_back();  // mark as sampled
  };

  StudySummary summary;
  // Under MPI, cell j (variant-major) is this rank's when j mod ranks == rank; rank 0 gathers
  // the others' cells at the end (from the cells folder, which every rank must see).
  const int n_models = static_cast<int>(c.models.size());
  auto mine = [&](std::size_t vi, int mi) {
    return static_cast<int>((vi * static_cast<std::size_t>(n_models) + static_cast<std::size_t>(mi)) %
                            static_cast<std::size_t>(ranks.size())) == ranks.rank();
  };
  long my_cells = 0;
  for (std::size_t vi = 0; vi < variants.size(); ++vi)
    for (int mi = 0; mi < n_models; ++mi) my_cells += mine(vi, mi);
  Progress progress("study: designers", my_cells * c.designers, execution.progress);
  for (std::size_t vi = 0; vi < variants.size(); ++vi) {
    const Variant& v = variants[vi];
    // 3. Cells of this variant already on disk are kept; the rest run now.
    std::vector<DesignerModel> todo;
    for (int mi = 0; mi < n_models; ++mi) {
      const DesignerModel m = c.models[mi];
      if (!mine(vi, mi)) continue;
      const std::string id = v.id + "-" + designer_model_name(m);
      if (cell_done(dir, id)) {
        StudyCell cell;
        cell.id = id;
        cell.model = m;
        cell.factors = v.factors;
        cell.resumed = true;
        cell.training_summary = read_json_file((dir / "cells" / (id + ".json")).string()).at("training");
        summary.cells.push_back(cell);
        progress.advance(c.designers);
      } else {
        todo.push_back(m);
      }
    }
    if (todo.empty()) continue;
    const auto cell_start = std::chrono::steady_clock::now();
    const std::string cell_names = v.id + "-" + designer_model_name(todo[0]);

    // 4. The variant's training set.
    EnvironmentSet envs;
    json training = json::object();
    auto copy_of = [&](const Environment& e) { return domain.parse_environment(e.to_json(), "study: " + e.name()); };
    if (c.kind == StudyKind::kMain) {
      for (const auto& e : main_set) envs.push_back(copy_of(*e));
    } else if (c.kind == StudyKind::kEnvironments) {
      const int n = v.factors.at("environments").get<int>();
      if (n <= n_main) {
        // Environments removed at random from the main set (order kept).
        std::vector<int> index(n_main);
        for (int i = 0; i < n_main; ++i) index[i] = i;
        Rng rng(derive_seed(c.seed, "environment subset", static_cast<std::uint64_t>(v.index)));
        std::shuffle(index.begin(), index.end(), rng);
        index.resize(n);
        std::sort(index.begin(), index.end());
        for (int i : index) envs.push_back(copy_of(*main_set[i]));
        training["from"] = "main set, environments removed at random";
      } else {
        TrainingSetOptions t = c.generator;
        t.count = n;
        t.seed = derive_seed(c.seed, "training", static_cast<std::uint64_t>(v.index));
        envs = generated(c, t, cell_names, &main_set, training, execution);
        training["from"] = "main set, environments added by the generator";
      }
    } else if (c.kind == StudyKind::kFeatures) {
      const int f = v.factors.at("features_per_environment").get<int>();
      TrainingSetOptions t = c.generator;
      t.count = n_main;
      t.features_present = f;
      t.allow_all_features = f == k;
      // Fewer feature sets of this size than environments: they cannot all differ.
      t.allow_alike = distinct_feature_sets(k, f, true) < n_main;
      t.seed = derive_seed(c.seed, "training by features", static_cast<std::uint64_t>(v.index));
      envs = generated(c, t, cell_names, nullptr, training, execution);
      training["from"] = "generator, " + std::to_string(f) + " features in every environment" +
                         (t.allow_alike ? " (feature sets may repeat)" : "");
    } else {
      sample_factorial();
      const int q = static_cast<int>(v.index);
      if (quadrant_pick[q] < 0)
        throw InputError("study: cell " + cell_names + ": none of the " + std::to_string(c.factorial_samples) +
                         " sampled training sets falls in this quadrant; raise factorial.samples");
      for (const auto& e : factorial_sets[quadrant_pick[q]]) envs.push_back(copy_of(*e));
      training = factorial_summaries[quadrant_pick[q]];
      training["from"] = "generator, one of the sampled sets in this quadrant";
    }
    std::vector<std::string> env_names;
    for (const auto& e : envs) env_names.push_back(e->name());
    ensure_reference();
    const auto tables = build_tables(envs, proxy_sample, execution);
    training = set_summary(envs, tables, c.truth, domain.feasible_epsilon(), training);

    // 5. The designers of every remaining cell, in parallel (cell-major), each cell written as
    //    soon as its last designer is done.
    std::unique_ptr<SliderDesigner> slider;
    std::unique_ptr<SimulatedDesigner> boltzmann;
    for (DesignerModel m : todo) {
      if (m == DesignerModel::kSlider) slider = std::make_unique<SliderDesigner>(domain, envs, c.truth, c.slider);
      if (m == DesignerModel::kBoltzmann) {
        DesignerOptions d = c.boltzmann;
        d.seed = derive_seed(c.seed, "candidates");
        boltzmann = std::make_unique<SimulatedDesigner>(domain, envs, c.truth, d, execution.quiet());
      }
    }
    const Vector initial = (domain.proxy_space().lower + domain.proxy_space().upper) / 2;
    const int cells = static_cast<int>(todo.size());
    std::vector<std::vector<ParticipantResult>> results(cells, std::vector<ParticipantResult>(c.designers));
    std::vector<std::atomic<int>> remaining(cells);
    for (auto& r : remaining) r = c.designers;
    std::mutex write_mutex;

    auto write_cell = [&](int ci) {
      const DesignerModel m = todo[ci];
      const std::string id = v.id + "-" + designer_model_name(m);
      for (std::size_t ni = 0; ni < c.joint_normalisers.size(); ++ni) {
        std::vector<ExportRow> rows;
        for (int i = 0; i < c.designers; ++i) {
          const ParticipantResult& pr = results[ci][i];
          for (int p = 0; p < 2; ++p) {
            ExportRow row;
            row.study = study_kind_name(c.kind);
            row.participant = id + "-" + std::to_string(i + 1);
            row.participant_index = i;
            row.stage = "questionnaire";  // both conditions submitted; Likert answers are not simulated
            row.measures = pr.measures[p];
            const DesignMode cond = row.measures.condition;
            const int ci2 = cond == DesignMode::kJoint ? 1 : 0;
            row.proxies = proxies_json({cond, pr.proxies[ci2]}, env_names, features);
            row.regret.state = RegretState::State::kDone;
            row.regret.score = cond == DesignMode::kJoint ? pr.joint[ni] : pr.independent;
            rows.push_back(std::move(row));
          }
        }
        write_text_file((dir / "cells" / (id + "-" + joint_normaliser_name(c.joint_normalisers[ni]) + ".csv")).string(),
                        export_csv(rows, env_names, features));
      }
      // Scorings (designer × condition × normaliser) in which a plan beat the shared reference.
      int beaten = 0;
      for (const ParticipantResult& pr : results[ci]) {
        beaten += pr.independent.reference_beaten > 0;
        for (const SubmissionScore& j : pr.joint) beaten += j.reference_beaten > 0;
      }
      // The cell's record last: its presence marks the cell finished.
      write_json_file((dir / "cells" / (id + ".json")).string(), {{"format", "ird.study_cell"},
                                                                  {"id", id},
                                                                  {"model", designer_model_name(m)},
                                                                  {"factors", v.factors},
                                                                  {"training", training},
                                                                  {"scorings_beating_reference", beaten},
                                                                  {"training_set", world_json(domain, envs)}});
    };

    const std::uint64_t variant_seed = derive_seed(c.seed, "variant", static_cast<std::uint64_t>(v.index));
    parallel_for(cells * c.designers, parallel, [&](int item) {
      const int ci = item / c.designers, i = item % c.designers;
      const DesignerModel m = todo[ci];
      // Every designer is its own person: its own generator, the same in every cell model.
      const std::uint64_t seed_i = derive_seed(variant_seed, "designer", static_cast<std::uint64_t>(i));
      Rng rng(derive_seed(seed_i, "choices"));
      ParticipantResult& pr = results[ci][i];
      const auto order = condition_order(c.order, i);
      std::vector<StudyEvent> log;
      std::int64_t clock = 0;
      StudyEvent begin;
      begin.type = StudyEvent::Type::kStart;
      log.push_back(begin);
      for (DesignMode cond : order) {
        const int slot = cond == DesignMode::kJoint ? 1 : 0;
        if (m == DesignerModel::kSlider) {
          pr.proxies[slot] = slider->design(cond, rng, log, clock).proxies;
          // The submission is what the log replays to, as the studio would store it.
          IRD_CHECK(replay_proxies(log, cond, env_names, features, initial) == pr.proxies[slot],
                    "slider designer's log replays to its submission");
        } else {
          pr.proxies[slot] = boltzmann->design(cond, rng);
          StudyEvent submit;
          submit.type = StudyEvent::Type::kSubmit;
          submit.time_ms = clock;
          submit.condition = cond;
          log.push_back(submit);
        }
      }
      pr.measures = derive_measures(log, order, features, initial);
      // Scored as the studio scores a participant, one thread per designer.
      ScoringSetup setup;
      setup.domain = &domain;
      setup.training = &envs;
      setup.tables = &tables;
      setup.tests = &tests;
      setup.beta = c.beta;
      setup.prior = c.prior;
      setup.sampler = c.sampler;
      setup.risk = c.risk;
      setup.risk_averse = c.risk_averse_regret;
      setup.reference = reference.get();
      setup.plans = &test_plans;
      setup.execution = {1, false};
      setup.sampler.seed = derive_seed(seed_i, "posterior.independent");
      pr.independent = score_submission(setup, c.truth, DesignMode::kIndependent, pr.proxies[0]);
      setup.sampler.seed = derive_seed(seed_i, "posterior.augmented");
      for (JointNormaliser n : c.joint_normalisers) {
        setup.joint_normaliser = n;
        pr.joint.push_back(score_submission(setup, c.truth, DesignMode::kJoint, pr.proxies[1]));
      }
      progress.advance();
      if (--remaining[ci] == 0) {
        std::lock_guard<std::mutex> lock(write_mutex);
        write_cell(ci);
      }
    });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - cell_start).count();
    for (DesignerModel m : todo) {
      StudyCell cell;
      cell.id = v.id + "-" + designer_model_name(m);
      cell.model = m;
      cell.factors = v.factors;
      cell.training_summary = training;
      cell.seconds = seconds;
      summary.cells.push_back(cell);
    }
  }
  progress.finish();
  // The other ranks' cells, on rank 0 (they are on disk, like resumed cells); the other ranks
  // are done.
  json sent = json::array();
  for (const StudyCell& cell : summary.cells)
    sent.push_back({{"id", cell.id},
                    {"model", designer_model_name(cell.model)},
                    {"factors", cell.factors},
                    {"training", cell.training_summary},
                    {"resumed", cell.resumed},
                    {"seconds", cell.seconds}});
  const std::vector<std::string> gathered = ranks.gather(ranks.root() ? std::string() : sent.dump());
  if (!ranks.root()) return summary;
  for (std::size_t r = 1; r < gathered.size(); ++r)
    for (const json& j : json::parse(gathered[r])) {
      StudyCell cell;
      cell.id = j.at("id").get<std::string>();
      for (DesignerModel m : c.models)
        if (j.at("model") == designer_model_name(m)) cell.model = m;
      cell.factors = j.at("factors");
      cell.training_summary = j.at("training");
      cell.resumed = j.at("resumed").get<bool>();
      cell.seconds = j.at("seconds").get<double>();
      if (!cell_done(dir, cell.id))
        throw InputError("study: cell " + cell.id + ", finished by rank " + std::to_string(r) + ", is not in " +
                         (dir / "cells").string() + ": under MPI, --out-dir must be on a file system every rank sees");
      summary.cells.push_back(std::move(cell));
    }
  // Cells in the study's order (resumed ones were listed as met).
  std::vector<StudyCell> ordered;
  for (const Variant& v : variants)
    for (DesignerModel m : c.models)
      for (const StudyCell& cell : summary.cells)
        if (cell.id == v.id + "-" + designer_model_name(m)) ordered.push_back(cell);
  summary.cells = ordered;

  // 6. One CSV per designer model × joint normaliser: the cells' rows under the union of their
  //    columns (cells may differ in their environments), then the factor columns.
  std::ostringstream report;
  report << "# Simulated study: " << study_kind_name(c.kind) << "\n\n"
         << c.designers << " designers per cell, " << c.test_count << " test environments, seed " << c.seed
         << ". Means per cell and condition; regret of the independent condition's posterior (nominal) against "
            "the joint proxy (nominal) and the augmented joint posterior.\n";
  std::vector<std::string> factor_names;
  for (const auto& [key, value] : variants[0].factors.items()) factor_names.push_back(key);
  for (DesignerModel m : c.models)
    for (JointNormaliser n : c.joint_normalisers) {
      const std::string out = merged_csv(summary.cells, m, n, dir / "cells", factor_names, features, report);
      const fs::path file = csv_file(m, n);
      outputs.add(file.string(), out, "--out-dir");
      summary.csv_files.push_back(file.string());
    }

  // 7. The study's record and its short report.
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  json cells = json::array();
  for (const StudyCell& cell : summary.cells)
    cells.push_back({{"id", cell.id},
                     {"model", designer_model_name(cell.model)},
                     {"factors", cell.factors},
                     {"training", cell.training_summary},
                     {"resumed", cell.resumed}});
  json files = json::array();
  for (const auto& f : summary.csv_files) files.push_back(fs::path(f).filename().string());
  // The shared regret reference: how far the planner's own plan under θ* fell short of it.
  ensure_reference();
  long beaten = 0;
  for (const StudyCell& cell : summary.cells)
    beaten += read_json_file((dir / "cells" / (cell.id + ".json")).string()).value("scorings_beating_reference", 0);
  json per_test = json::array();
  PlanCounts planned_counts, searched_counts;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    per_test.push_back({{"environment", tests[t]->name()},
                        {"planned", num(reference->planned[static_cast<Eigen::Index>(t)])},
                        {"planned_status", plan_status_name(reference->planned_status[t])},
                        {"searched", num(reference->searched[static_cast<Eigen::Index>(t)])},
                        {"best", num(reference->best[static_cast<Eigen::Index>(t)])}});
    planned_counts.add(reference->planned_status[t]);
    if (c.reference) searched_counts.add(reference->searched_status[t]);
  }
  const double gap = reference->planner_gap();
  const json reference_record = {{"searched", c.reference ? json(c.reference_domain) : json(nullptr)},
                                 {"planner_gap", std::isfinite(gap) ? json(gap) : json(nullptr)},
                                 {"improved", reference->improved()},
                                 {"planned", planned_counts.to_json()},
                                 {"searched_plans", searched_counts.to_json()},
                                 {"scorings_beating_reference", beaten},
                                 {"tests", per_test}};
  {
    std::ostringstream g;
    g.setf(std::ios::fixed);
    g.precision(3);
    g << gap;
    report << "\nRegret reference: "
           << (c.reference
                   ? "the better of the planner's plan under the truth and the searched plan (reference_domain " +
                         c.reference_domain.dump() + ")"
                   : std::string("the planner's plan under the truth"))
           << ", or a better plan that a scoring compared with it. The planner's own plan under the truth falls short "
              "of it by "
           << (std::isfinite(gap) ? g.str() : "–") << " on average (in " << reference->improved() << " of "
           << tests.size()
           << " test environments): the regret of planning with the truth itself. Scorings in which a plan beat the "
              "reference: "
           << beaten << ".\n";
  }
  const json record = {{"format", "ird.study_result"},
                       {"config", settings},
                       {"cells", cells},
                       {"reference", reference_record},
                       {"csv", files}};
  outputs.add((dir / "study.json").string(), record.dump(1) + "\n", "--out-dir");
  summary.report_file = (dir / "report.md").string();
  outputs.add(summary.report_file, report.str(), "--out-dir");
  outputs.commit();
  return summary;
}

}  // namespace ird
