// Load test of study mode (issue #4): the studio in this process on loopback, 50 simulated
// participants (threads with their own keep-alive HTTP clients) moving sliders, running and
// submitting with short think times for a bounded time. Reports throughput and the
// server-side latency of Run (routing to reply ready, from the studio's request log) for the
// bundled grid and arm projects, and the client's round trips split by one/joint Run. Targets: grid Run p99 ≤ 20 ms,
// arm Run p99 ≤ 100 ms. Environment: IRD_STUDIO_LOAD_SECONDS (default 20) bounds each load phase.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "ird/studio/server.hpp"
#include "ird/studio/study.hpp"
#include "studio_load.hpp"

// After Eigen (through the ird headers): httplib includes glibc's <resolv.h>, whose macro `_res`
// is a parameter name in Eigen's product kernels.
#include <httplib.h>

namespace ird::studio {
namespace {

namespace fs = std::filesystem;

// One load phase: `participants` simulated participants thinking think_min..think_max
// seconds between actions.
void BM_StudioLoad(benchmark::State& state, const std::string& project_id, int participants, double think_min,
                   double think_max) {
  const double seconds =
      std::getenv("IRD_STUDIO_LOAD_SECONDS") ? std::atof(std::getenv("IRD_STUDIO_LOAD_SECONDS")) : 20;
  for (auto _ : state) {
    // Outside the timed phase: a fresh database, the project's tables (for scoring submits).
    state.PauseTiming();
    const fs::path dir = fs::temp_directory_path() / ("ird-studio-load-" + new_token().substr(0, 8));
    fs::create_directories(dir);
    StudioOptions o;
    o.port = 0;
    o.db = (dir / "studio.db").string();
    o.projects = {std::string(IRD_DATA_DIR) + "/examples/studio/" + project_id + ".json"};
    o.web_dir = dir.string();
    o.admin_token = "bench";
    o.quiet = true;
    o.build_tables_at_start = false;
    // Server-side durations of participant Runs, from the request log.
    auto server_runs = std::make_shared<std::pair<std::mutex, std::vector<double>>>();
    o.request_log = [server_runs](const std::string& method, const std::string& path, int status, double took) {
      if (method != "POST" || status != 200 || path.rfind("/api/study/", 0) != 0 || path.size() < 4 ||
          path.compare(path.size() - 4, 4, "/run") != 0)
        return;
      std::lock_guard<std::mutex> lock(server_runs->first);
      server_runs->second.push_back(took);
    };
    auto studio = std::make_unique<Studio>(o);
    const Project& p = studio->project(project_id);
    studio->tables(p);
    const int port = studio->bind();
    std::thread server([&] { studio->listen(); });
    httplib::Client admin("127.0.0.1", port);
    admin.set_read_timeout(60);
    const httplib::Headers auth{{"Authorization", "Bearer bench"}};
    json truth = p.weights_json(p.default_weights());
    auto created = admin.Post("/api/admin/studies", auth,
                              json{{"title", "load"},
                                   {"project", project_id},
                                   {"truth", truth},
                                   {"order", "counterbalanced"},
                                   {"participants", 500}}
                                  .dump(),
                              "application/json");
    if (!created || created->status != 201) {
      state.SkipWithError("could not create the study");
      break;
    }
    std::vector<std::string> tokens;
    const json reply = json::parse(created->body);
    for (const auto& x : reply["participants"]) tokens.push_back(x["link"].get<std::string>().substr(7));
    {
      std::lock_guard<std::mutex> lock(server_runs->first);
      server_runs->second.clear();
    }
    LoadOptions lo;
    lo.port = port;
    lo.participants = participants;
    lo.seconds = seconds;
    lo.think_min = think_min;
    lo.think_max = think_max;
    if (const char* r = std::getenv("IRD_STUDIO_LOAD_RUNS")) lo.runs_per_condition = std::atoi(r);
    state.ResumeTiming();

    LoadReport r = run_load(lo, tokens, p.features(), p.environment_names(), p.domain().proxy_space().lower,
                            p.domain().proxy_space().upper);

    state.PauseTiming();
    std::vector<double> server_run;
    {
      std::lock_guard<std::mutex> lock(server_runs->first);
      server_run = server_runs->second;
    }
    const std::vector<double>& one = r.run_client_seconds_one;
    const std::vector<double>& joint = r.run_client_seconds_joint;
    double load1 = 0;
    if (FILE* f = std::fopen("/proc/loadavg", "r")) {
      if (std::fscanf(f, "%lf", &load1) != 1) load1 = -1;
      std::fclose(f);
    }
    state.counters["participants"] = participants;
    state.counters["requests_per_s"] = static_cast<double>(r.requests) / r.wall_seconds;
    state.counters["runs_per_s"] = static_cast<double>(r.runs) / r.wall_seconds;
    state.counters["runs"] = static_cast<double>(r.runs);
    state.counters["submits"] = static_cast<double>(r.submits);
    state.counters["errors"] = static_cast<double>(r.errors);
    state.counters["run_p50_ms"] = 1e3 * quantile(server_run, 0.5);
    state.counters["run_p99_ms"] = 1e3 * quantile(server_run, 0.99);
    state.counters["run_max_ms"] = 1e3 * quantile(server_run, 1.0);
    state.counters["client_one_env_run_p99_ms"] = 1e3 * quantile(one, 0.99);
    state.counters["client_joint_run_p99_ms"] = 1e3 * quantile(joint, 0.99);
    state.counters["client_run_p99_ms"] = 1e3 * quantile(r.run_client_seconds, 0.99);
    state.counters["loadavg_1min_after"] = load1;
    for (const auto& e : r.error_samples) std::cerr << "studio load: " << e << "\n";
    admin.stop();
    studio->stop();
    server.join();
    studio.reset();
    fs::remove_all(dir);
    state.ResumeTiming();
  }
}

// The load: 50 participants with short think times (20–100 ms between actions, far
// busier than people); then one participant alone (the service time without queueing); then
// 50 with human-like think times (0.5–2 s).
#define IRD_STUDIO_LOAD(name, project, n, lo, hi)                         \
  BENCHMARK_CAPTURE(BM_StudioLoad, name, std::string(project), n, lo, hi) \
      ->Iterations(1)                                                     \
      ->Unit(benchmark::kSecond)                                          \
      ->UseRealTime()
IRD_STUDIO_LOAD(grid_50_fast, "grid", 50, 0.02, 0.1);
IRD_STUDIO_LOAD(grid_1_fast, "grid", 1, 0.02, 0.1);
IRD_STUDIO_LOAD(grid_50_human, "grid", 50, 0.5, 2.0);
IRD_STUDIO_LOAD(arm_50_fast, "arm", 50, 0.02, 0.1);
IRD_STUDIO_LOAD(arm_1_fast, "arm", 1, 0.02, 0.1);
IRD_STUDIO_LOAD(arm_50_human, "arm", 50, 0.5, 2.0);

}  // namespace
}  // namespace ird::studio
