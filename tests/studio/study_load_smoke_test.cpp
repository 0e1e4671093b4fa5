// Smoke run of the load test (CTest studio_load_smoke): a few simulated participants for a
// couple of seconds against an in-process studio; no errors, and every event the server
// acknowledged is in the database when it is reopened after the server stopped. No timing
// assertions (speed is the benchmark's business).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "ird/studio/server.hpp"
#include "ird/studio/store.hpp"
#include "studio_load.hpp"

// After ird's headers (Eigen): httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen.
#include <httplib.h>

namespace ird::studio {
namespace {

namespace fs = std::filesystem;

TEST(StudyLoadSmoke, NoErrorsAndEveryAcknowledgedEventStored) {
  const fs::path dir = fs::temp_directory_path() / ("ird-study-smoke-" + new_token().substr(0, 8));
  fs::create_directories(dir);
  const fs::path project = dir / "grid-small.json";
  std::ofstream(project) << json{
      {"format", "ird.project"},
      {"id", "grid"},
      {"world", std::string(IRD_DATA_DIR) + "/examples/grid/train5.json"},
      {"preview", {{"count", 1}}},
      {"inference",
       {{"proxies", 150},
        {"sampler", {{"chains", 2}, {"warmup", 200}, {"samples", 200}}},
        {"risk_averse", {{"samples", 4}}}}},
      {"study",
       {{"test_count", 3}}}}.dump();
  StudioOptions o;
  o.port = 0;
  o.db = (dir / "studio.db").string();
  o.projects = {project.string()};
  o.web_dir = dir.string();
  o.admin_token = "smoke";
  o.http_threads = 16;
  o.quiet = true;
  if (const char* c = std::getenv("IRD_CACHE_DIR")) o.cache_dir = c;

  LoadReport r;
  {
    Studio studio(o);
    const Project& p = studio.project("grid");
    const int port = studio.bind();
    std::thread server([&] { studio.listen(); });
    httplib::Client admin("127.0.0.1", port);
    auto created = admin.Post("/api/admin/studies", {{"Authorization", "Bearer smoke"}},
                              json{{"title", "smoke"},
                                   {"project", "grid"},
                                   {"truth", p.weights_json(p.default_weights())},
                                   {"order", "counterbalanced"},
                                   {"participants", 40}}
                                  .dump(),
                              "application/json");
    ASSERT_TRUE(created);
    ASSERT_EQ(created->status, 201) << created->body;
    std::vector<std::string> tokens;
    const json reply = json::parse(created->body);
    for (const auto& x : reply["participants"]) tokens.push_back(x["link"].get<std::string>().substr(7));
    LoadOptions lo;
    lo.port = port;
    lo.participants = 6;
    lo.seconds = 2.5;
    lo.runs_per_condition = 2;
    lo.think_min = 0.005;
    lo.think_max = 0.02;
    r = run_load(lo, tokens, p.features(), p.environment_names(), p.domain().proxy_space().lower,
                 p.domain().proxy_space().upper);
    admin.stop();
    studio.stop();
    server.join();
  }
  for (const auto& e : r.error_samples) ADD_FAILURE() << e;
  EXPECT_EQ(r.errors, 0) << r.requests << " requests";
  EXPECT_GT(r.runs, 0);
  EXPECT_GT(r.submits, 0);
  ASSERT_FALSE(r.acknowledged_events.empty());

  // Reopened from the file: every acknowledged slider event is there (and no more: no request
  // failed, so none was committed without its acknowledgement).
  Store store(o.db, {});
  long total = 0;
  for (const auto& entry : r.acknowledged_events) {
    // Named copies: clang 14 does not let a lambda capture a structured binding.
    const auto& token = entry.first;
    const auto acked = entry.second;
    const long stored = store.read([&](Store& s) {
      Statement& q = s.query("SELECT COUNT(*) FROM study_events WHERE participant = ? AND type = 'slider'");
      q.bind_all(token);
      q.step();
      return static_cast<long>(q.integer(0));
    });
    EXPECT_EQ(stored, acked) << token;
    total += acked;
  }
  EXPECT_GT(total, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ird::studio
