// Studio soak (docs/benchmarks.md, "Studio soak"): `ird studio` in its own process on a
// loopback port, driven over HTTP only (as browsers would; nothing here depends on the
// server's internals), by designer clients (many sessions: sliders, Runs, Combines, exports)
// and study participants (start, sliders, Runs, submits, questionnaires) for a bounded time.
// A probe asks for the project list twice a second throughout. Checks, from outside: the
// server's resident memory (VmRSS) and its SQLite WAL stay under bounds, every request is
// answered (no transport failure, no 5xx), and the probe never waits more than a bound.
//
// Usage: studio_soak [--seconds S] [--designers N] [--participants N] [--combine-every K]
//                    [--rss-limit-mb MB] [--rss-growth-mb MB] [--wal-limit-mb MB]
//                    [--probe-limit-s S] [--project FILE] [--ird PATH]
// Prints a report; exits 0 when every bound held, 1 otherwise, 2 on bad flags.
#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

struct Options {
  double seconds = 120;
  int designers = 8;
  int participants = 8;
  int combine_every = 10;      ///< a designer Combines after every K Runs
  double rss_limit_mb = 1500;  ///< the server's VmRSS at any sample
  double rss_growth_mb = 400;  ///< VmRSS at the end minus VmRSS once warm (after a fifth of the time)
  double wal_limit_mb = 64;    ///< the WAL file at any sample
  double probe_limit_s = 5;    ///< the longest a probe request may wait
  std::string project = std::string(IRD_DATA_DIR) + "/examples/studio/grid.json";
  std::string ird = IRD_CLI;
};

// Counters shared by the clients.
struct Tally {
  std::atomic<long> requests{0}, failures{0}, runs{0}, combines{0}, combines_done{0}, combines_failed{0}, sessions{0},
      events{0}, submits{0}, studies{0}, completed{0};
  std::mutex mutex;
  std::vector<std::string> samples;  ///< the first failures, for the report
  void fail(const std::string& what) {
    ++failures;
    std::lock_guard<std::mutex> lock(mutex);
    if (samples.size() < 10) samples.push_back(what);
  }
};

// A client that counts every request and every failure (transport or status >= 500; a 4xx
// the workload did not expect counts too).
struct Client {
  httplib::Client http;
  Tally& tally;
  httplib::Headers headers;
  Client(int port, Tally& t, httplib::Headers h = {}) : http("127.0.0.1", port), tally(t), headers(std::move(h)) {
    http.set_read_timeout(300, 0);
    http.set_keep_alive(true);
  }
  json call(const std::string& method, const std::string& path, const json& body = nullptr, int* status = nullptr) {
    ++tally.requests;
    httplib::Result res = method == "GET"
                              ? http.Get(path, headers)
                              : http.Post(path, headers, body.is_null() ? "{}" : body.dump(), "application/json");
    if (!res) {
      tally.fail(method + " " + path + ": no reply (httplib error " + std::to_string(static_cast<int>(res.error())) +
                 ")");
      return nullptr;
    }
    if (status) *status = res->status;
    if (res->status >= 500 || (!status && res->status >= 400)) {
      tally.fail(method + " " + path + ": " + std::to_string(res->status) + " " + res->body.substr(0, 200));
      return nullptr;
    }
    return json::parse(res->body, nullptr, false);
  }
};

// The server's resident memory in MB (VmRSS), or -1.
double rss_mb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return -1;
}

double file_mb(const fs::path& p) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  return ec ? 0.0 : static_cast<double>(size) / (1 << 20);
}

bool parse_flags(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) return false;
    const char* v = argv[++i];
    if (flag == "--seconds")
      o.seconds = std::atof(v);
    else if (flag == "--designers")
      o.designers = std::atoi(v);
    else if (flag == "--participants")
      o.participants = std::atoi(v);
    else if (flag == "--combine-every")
      o.combine_every = std::atoi(v);
    else if (flag == "--rss-limit-mb")
      o.rss_limit_mb = std::atof(v);
    else if (flag == "--rss-growth-mb")
      o.rss_growth_mb = std::atof(v);
    else if (flag == "--wal-limit-mb")
      o.wal_limit_mb = std::atof(v);
    else if (flag == "--probe-limit-s")
      o.probe_limit_s = std::atof(v);
    else if (flag == "--project")
      o.project = v;
    else if (flag == "--ird")
      o.ird = v;
    else
      return false;
  }
  return o.seconds > 0 && o.designers >= 0 && o.participants >= 0 && o.combine_every > 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_flags(argc, argv, o)) {
    std::cerr << "usage: studio_soak [--seconds S] [--designers N] [--participants N] [--combine-every K] "
                 "[--rss-limit-mb MB] [--rss-growth-mb MB] [--wal-limit-mb MB] [--probe-limit-s S] "
                 "[--project FILE] [--ird PATH]\n";
    return 2;
  }
  char dir_template[] = "/tmp/ird-soak-XXXXXX";
  const fs::path dir = mkdtemp(dir_template);
  const fs::path db = dir / "studio.db";

  // The server: `ird studio` on a free port; its first stdout line names the URL.
  int out[2];
  if (pipe(out) != 0) return 1;
  const pid_t server = fork();
  if (server == 0) {
    dup2(out[1], 1);
    close(out[0]);
    setenv("IRD_STUDIO_ADMIN_TOKEN", "soak", 1);
    setenv("IRD_CACHE_DIR", (dir / "cache").c_str(), 1);
    execl(o.ird.c_str(), o.ird.c_str(), "studio", "--port", "0", "--db", db.c_str(), "--project", o.project.c_str(),
          "--web", dir.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out[1]);
  std::string first;
  for (char c; read(out[0], &c, 1) == 1 && c != '\n';) first += c;
  const auto colon = first.rfind(':');
  if (first.rfind("ird studio: http://", 0) != 0 || colon == std::string::npos) {
    std::cerr << "studio_soak: the server did not start (" << first << ")\n";
    kill(server, SIGTERM);
    waitpid(server, nullptr, 0);
    return 1;
  }
  const int port = std::atoi(first.c_str() + colon + 1);
  std::thread([fd = out[0]] {  // keep reading the server's stdout, so it never blocks on it
    for (char buffer[4096]; read(fd, buffer, sizeof buffer) > 0;) {
    }
  })
      .detach();

  Tally tally;
  Client setup(port, tally, {{"Authorization", "Bearer soak"}});
  const json projects = setup.call("GET", "/api/projects");
  if (!projects.is_object() || projects["projects"].empty()) {
    std::cerr << "studio_soak: no project\n";
    kill(server, SIGTERM);
    waitpid(server, nullptr, 0);
    return 1;
  }
  const json project = projects["projects"][0];
  const std::string project_id = project["id"];
  const std::vector<std::string> features = project["features"];
  const std::vector<std::string> environments = project["environments"];
  // The proxy space's bounds, keyed by feature (or, in older servers, in feature order).
  std::vector<double> lo, hi;
  for (std::size_t f = 0; f < features.size(); ++f)
    for (auto [bound, side] : {std::pair{&lo, "lo"}, std::pair{&hi, "hi"}}) {
      const json& b = project["proxy_space"][side];
      bound->push_back(b.is_object() ? b.at(features[f]).get<double>() : b.at(f).get<double>());
    }
  auto weights = [&](std::mt19937_64& rng) {
    json w = json::object();
    for (std::size_t f = 0; f < features.size(); ++f)
      w[features[f]] = std::uniform_real_distribution<double>(lo[f], hi[f])(rng);
    return w;
  };

  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration<double>(o.seconds);
  auto running = [&] { return Clock::now() < deadline; };
  std::vector<std::thread> clients;

  // Designers: a session of Runs with sliders, a Combine every K Runs (polled to the end, then
  // exported), and a new session after every Combine.
  for (int d = 0; d < o.designers; ++d)
    clients.emplace_back([&, d] {
      std::mt19937_64 rng(1000 + d);
      Client c(port, tally);
      while (running()) {
        const json s = c.call("POST", "/api/sessions", {{"project", project_id}});
        if (!s.is_object()) return;
        ++tally.sessions;
        const std::string base = "/api/sessions/" + s["session"].get<std::string>();
        for (int r = 0; r < o.combine_every && running(); ++r) {
          const std::string env = environments[rng() % environments.size()];
          for (int k = 0; k < 3; ++k) {
            const std::string f = features[rng() % features.size()];
            const std::size_t fi =
                static_cast<std::size_t>(std::find(features.begin(), features.end(), f) - features.begin());
            c.call("POST", base + "/events",
                   {{"type", "slider"},
                    {"environment", env},
                    {"feature", f},
                    {"value", std::uniform_real_distribution<double>(lo[fi], hi[fi])(rng)}});
            ++tally.events;
          }
          c.call("POST", base + "/run", {{"environment", env}, {"weights", weights(rng)}});
          ++tally.runs;
        }
        if (!running()) break;
        int status = 0;
        const json job = c.call("POST", base + "/combine", {{"mode", rng() % 2 ? "independent" : "joint"}}, &status);
        if (status != 202 || !job.is_object() || !job.contains("job")) {
          if (status != 0 && status < 500) tally.fail("combine: " + std::to_string(status));
          continue;
        }
        ++tally.combines;
        for (;;) {
          std::this_thread::sleep_for(std::chrono::milliseconds(250));
          const json state = c.call("GET", "/api/jobs/" + job["job"].get<std::string>());
          if (!state.is_object()) break;
          if (state["state"] == "done") {
            ++tally.combines_done;
            c.call("GET", base + "/export");
            break;
          }
          if (state["state"] == "failed") {
            ++tally.combines_failed;
            tally.fail("combine failed: " + state.value("error", std::string()));
            break;
          }
        }
      }
    });

  // Participants: a study of one participant each time, taken through every stage.
  for (int p = 0; p < o.participants; ++p)
    clients.emplace_back([&, p] {
      std::mt19937_64 rng(2000 + p);
      Client admin(port, tally, {{"Authorization", "Bearer soak"}});
      Client c(port, tally);
      json truth = weights(rng);
      while (running()) {
        const json created = admin.call("POST", "/api/admin/studies",
                                        {{"title", "soak"},
                                         {"project", project_id},
                                         {"truth", truth},
                                         {"order", "counterbalanced"},
                                         {"participants", 1}});
        if (!created.is_object()) return;
        ++tally.studies;
        const std::string link = created["participants"][0]["link"];
        const std::string base = "/api/study/" + link.substr(link.rfind('/') + 1);
        json state = c.call("POST", base + "/start", json::object());
        while (state.is_object() && state["stage"] == "condition" && running()) {
          const std::string condition = state["current"];
          const bool joint = condition == "joint";
          for (int r = 0; r < 4 && running(); ++r) {
            const std::string f = features[rng() % features.size()];
            const std::size_t fi =
                static_cast<std::size_t>(std::find(features.begin(), features.end(), f) - features.begin());
            const json env = joint ? json(nullptr) : json(environments[rng() % environments.size()]);
            c.call("POST", base + "/events",
                   {{"type", "slider"},
                    {"environment", env},
                    {"feature", f},
                    {"value", std::uniform_real_distribution<double>(lo[fi], hi[fi])(rng)}});
            ++tally.events;
            c.call("POST", base + "/run", {{"environment", env}});
            ++tally.runs;
          }
          // The submission is the sliders as logged (the server refuses others, issue 9.6): read
          // back from the participant's state, as the study page does.
          const json now = c.call("GET", base);
          if (!now.is_object()) break;
          json submit = {{"condition", condition}};
          if (joint)
            submit["proxy"] = now["proxy"];
          else
            submit["proxies"] = now["proxies"];
          state = c.call("POST", base + "/submit", submit);
          ++tally.submits;
        }
        if (state.is_object() && state["stage"] == "questionnaire") {
          json answers = json::object();
          for (const char* cond : {"independent", "joint"}) {
            json a = json::object();
            for (int q = 1; q <= 6; ++q) a["q" + std::to_string(q)] = static_cast<int>(1 + rng() % 7);
            answers[cond] = a;
          }
          state = c.call("POST", base + "/questionnaire", {{"answers", answers}});
          if (state.is_object() && state["stage"] == "done") ++tally.completed;
        }
      }
    });

  // The probe and the samples of memory and WAL, every half second.
  double rss_max = 0, rss_warm = -1, rss_end = 0, wal_max = 0, db_end = 0, probe_max = 0;
  long probes = 0, probe_failures = 0;
  Client probe(port, tally);
  while (running()) {
    const auto t0 = Clock::now();
    if (!probe.call("GET", "/api/projects").is_object()) ++probe_failures;
    const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
    probe_max = std::max(probe_max, waited);
    ++probes;
    const double rss = rss_mb(server);
    rss_max = std::max(rss_max, rss);
    if (rss_warm < 0 && Clock::now() - start > std::chrono::duration<double>(o.seconds / 5)) rss_warm = rss;
    rss_end = rss;
    wal_max = std::max(wal_max, file_mb(fs::path(db.string() + "-wal")));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  for (auto& t : clients) t.join();
  rss_end = rss_mb(server);
  db_end = file_mb(db);
  const double wal_end = file_mb(fs::path(db.string() + "-wal"));
  wal_max = std::max(wal_max, wal_end);
  kill(server, SIGTERM);
  int status = 0;
  waitpid(server, &status, 0);
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();

  const double growth = rss_end - std::max(rss_warm, 0.0);
  const bool ok = tally.failures == 0 && probe_failures == 0 && rss_max <= o.rss_limit_mb &&
                  growth <= o.rss_growth_mb && wal_max <= o.wal_limit_mb && probe_max <= o.probe_limit_s &&
                  WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::printf("studio soak: %.0f s, %d designers, %d participants, project %s\n", wall, o.designers, o.participants,
              project_id.c_str());
  std::printf("  requests %ld (failures %ld), sessions %ld, slider events %ld, runs %ld\n", tally.requests.load(),
              tally.failures.load(), tally.sessions.load(), tally.events.load(), tally.runs.load());
  std::printf("  combines %ld (done %ld, failed %ld), studies %ld, submits %ld, completed %ld\n", tally.combines.load(),
              tally.combines_done.load(), tally.combines_failed.load(), tally.studies.load(), tally.submits.load(),
              tally.completed.load());
  std::printf(
      "  server VmRSS: max %.0f MB (limit %.0f), once warm %.0f MB, at the end %.0f MB (growth %.0f, limit %.0f)\n",
      rss_max, o.rss_limit_mb, rss_warm, rss_end, growth, o.rss_growth_mb);
  std::printf("  WAL: max %.1f MB (limit %.0f), at the end %.1f MB; database %.1f MB\n", wal_max, o.wal_limit_mb,
              wal_end, db_end);
  std::printf("  probe: %ld requests, %ld failed, longest wait %.3f s (limit %.1f)\n", probes, probe_failures,
              probe_max, o.probe_limit_s);
  std::printf("  server exit: %s %d\n", WIFEXITED(status) ? "code" : "signal",
              WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status));
  for (const auto& s : tally.samples) std::printf("  failure: %s\n", s.c_str());
  std::printf("%s\n", ok ? "ok: every bound held" : "FAILED: a bound did not hold");
  std::error_code ec;
  fs::remove_all(dir, ec);
  return ok ? 0 : 1;
}
