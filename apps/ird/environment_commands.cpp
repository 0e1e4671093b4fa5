// `ird generate`, `ird plan`, `ird tables` and `ird design`: environments, plans, proxy tables
// and simulated designs.
#include "commands.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include "command_support.hpp"
#include "ird/io/formats.hpp"
#include "ird/studies/experiment.hpp"
#include "ird/studies/training_set.hpp"
#include "ird/tables/table_chunks.hpp"
#include "mpi_ranks.hpp"

namespace ird::cli {

Command add_generate(CLI::App& app) {
  struct State : Common {
    std::string spec, truth, cache_dir;
    int count = 100;
    bool training = false;
    TrainingSetOptions t;
  };
  auto s = std::make_shared<State>();
  app.add_option("--spec", s->spec, "Domain settings JSON ({\"kind\": \"grid\", ...}); default: the grid defaults");
  app.add_option("-n,--count", s->count, "Number of environments (default: 100, or 5 with --training)")
      ->check(CLI::Range(1, 1000000));
  app.add_flag("--training", s->training, "Draw a training set by rejection (needs --truth)");
  app.add_option("--truth", s->truth, "True weights file (for --training)");
  app.add_option("--cache-dir", s->cache_dir,
                 "With --training: keep each drawn environment's proxy tables in this folder, so a re-run with the "
                 "same seed and proxies (e.g. other bounds) plans nothing twice (default: none)");
  FlagOptions training_flags;
  training_flags.skip = {"count"};  // -n serves plain sets too, with its own default
  add_flags(app, s->t, training_flags);
  add_seed(app, *s);
  add_threads(app, *s);
  add_out(app, *s);
  return [s, &app] {
    OutputFiles out({{"--spec", s->spec}, {"--truth", s->truth}});
    expect_out(out, *s);
    auto domain = s->spec.empty() ? make_domain(json{{"kind", "grid"}}, "default grid")
                                  : make_domain(read_json_file(s->spec), s->spec);
    EnvironmentSet envs;
    if (s->training) {
      if (s->truth.empty()) throw InputError("generate: --training needs --truth FILE");
      s->t.count = app.count("--count") ? s->count : TrainingSetOptions{}.count;
      check_flags(s->t, "generate");
      s->t.seed = s->seed;
      auto [set, summary] =
          generate_training_set(*domain, read_weights(s->truth, *domain), s->t, nullptr, execution(*s), s->cache_dir);
      if (!summary.success)
        throw InputError("generate: " + summary.message +
                         "; widen --min/--max-feasible or --min/--max-intersection, lower --count, or --allow-alike");
      std::cerr << "training set accepted after " << summary.attempts
                << (s->t.search == SetSearch::kPool ? " environments planned" : " attempts") << "; intersection "
                << summary.intersection << "\n";
      envs = std::move(set);
    } else {
      Rng rng(s->seed);
      for (int i = 0; i < s->count; ++i)
        envs.push_back(domain->random_environment(rng, "env-" + std::to_string(i + 1)));
    }
    emit(out, *s, world_json(*domain, envs));
    out.commit();
  };
}

Command add_plan(CLI::App& app) {
  struct State : Common {
    std::string world, weights;
  };
  auto s = std::make_shared<State>();
  app.add_option("-w,--world", s->world, "Environments file")->required();
  app.add_option("--weights", s->weights, "Weights file (ird.weights)")->required();
  add_out(app, *s);
  return [s] {
    OutputFiles out({{"--world", s->world}, {"--weights", s->weights}});
    expect_out(out, *s);
    World w = read_world(s->world);
    Vector theta = read_weights(s->weights, *w.domain);
    json plans = json::array();
    PlanCounts counts;
    for (const auto& env : w.environments) {
      Plan p = env->plan(theta);
      counts.add(p.status);
      if (!p.message.empty())
        std::cerr << env->name() << ": " << plan_status_name(p.status) << ": " << p.message << "\n";
      // The environment's own JSON travels with its plan, so a viewer needs nothing else
      // (grid rows; the arm's scene primitives next to every frame's pose per waypoint).
      json plan = {{"environment", env->name()},
                   {"layout", env->to_json()},
                   {"status", plan_status_name(p.status)},
                   {"message", p.message},
                   {"trajectory", p.trajectory ? p.trajectory->to_json() : json(nullptr)},
                   {"features", named_vector(p.features, w.domain->feature_names())},
                   {"reward", reward(theta, p.features)}};
      if (p.trajectory) {  // what the planner maximised: θ·φ plus the reward not under design
        const double fixed = env->fixed_reward(*p.trajectory);
        plan["fixed_reward"] = fixed;
        plan["objective"] = reward(theta, p.features) + fixed;
      } else {
        plan["reward"] = plan["fixed_reward"] = plan["objective"] = nullptr;
      }
      plans.push_back(std::move(plan));
    }
    if (!counts.all_converged()) std::cerr << "plan: " << counts.brief() << "\n";
    emit(out, *s,
         {{"format", "ird.plans"},
          {"weights", named_vector(theta, w.domain->feature_names())},
          {"plan_status", counts.to_json()},
          {"plans", plans}});
    out.commit();
  };
}

Command add_tables(CLI::App& app) {
  struct State : Common {
    std::string world;
    int proxies = 10000;
    int chunk_proxies = 1000;
  };
  auto s = std::make_shared<State>();
  app.add_option("-w,--world", s->world, "Environments file")->required();
  add_proxies_flag(app, s->proxies, "Proxies M sampled from the proxy space");
  app.add_option("--chunk-proxies", s->chunk_proxies,
                 "Proxies per chunk: the unit split across MPI ranks and kept in OUT.chunks/ until the tables "
                 "are written, so a killed run resumes")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  add_seed(app, *s);
  add_threads(app, *s);
  add_out(app, *s, true);
  return [s] {
    OutputFiles out({{"--world", s->world}});
    expect_out(out, *s);
    World w = read_world(s->world);
    ProxySamples proxies = sample_proxies(w.domain->proxy_space(), s->proxies, s->seed);
    // Chunks beside the output file, removed once the tables are written (none for standard
    // output or a device).
    std::error_code ec;
    const bool file =
        s->out != "-" && (!std::filesystem::exists(s->out, ec) || std::filesystem::is_regular_file(s->out, ec));
    const std::string folder = file ? s->out + ".chunks" : std::string();
    const Ranks& r = ranks();
    auto tables = build_tables_in_chunks(w.environments, *w.domain, proxies, {s->threads, r.root()}, r,
                                         {folder, s->chunk_proxies});
    if (!r.root()) return;  // rank 0 writes
    for (const auto& t : tables)
      std::cerr << t.environment << ": " << t.num_distinct() << " distinct trajectories from " << t.num_proxies()
                << " proxies" << (r.size() > 1 ? " (" + std::to_string(r.size()) + " ranks)" : std::string())
                << (t.shared > 0 ? "; " + std::to_string(t.shared) + " re-plans from other proxies' trajectories"
                                 : std::string())
                << "\n";
    std::cerr << tables_status_note(tables);
    // -o FILE.npz: binary tables; else JSON.
    out.add(out_path(*s), tables_file_bytes(out_path(*s), proxies, tables), "--out");
    out.commit();
    if (!folder.empty()) std::filesystem::remove_all(folder, ec);  // a leftover folder only costs disk
  };
}

Command add_design(CLI::App& app) {
  struct State : Common {
    std::string world, truth, mode = "independent";
    DesignerOptions d;
  };
  auto s = std::make_shared<State>();
  app.add_option("-w,--world", s->world, "Training environments file")->required();
  app.add_option("--truth", s->truth, "True weights file")->required();
  app.add_option("--mode", s->mode, "independent (a proxy per environment) or joint (one for all)")
      ->check(CLI::IsMember({"independent", "joint"}))
      ->capture_default_str();
  add_flags(app, s->d);
  add_seed(app, *s);
  add_threads(app, *s);
  add_out(app, *s);
  return [s] {
    OutputFiles out({{"--world", s->world}, {"--truth", s->truth}});
    expect_out(out, *s);
    World w = read_world(s->world);
    s->d.seed = s->seed;
    ProxySet p{parse_mode(s->mode, "--mode"), {}};
    p.proxies =
        simulate_designer(*w.domain, w.environments, read_weights(s->truth, *w.domain), p.mode, s->d, execution(*s));
    emit(out, *s, proxies_json(p, env_names(w), w.domain->feature_names()));
    out.commit();
  };
}

}  // namespace ird::cli
