// What the study route tests share: a Studio on loopback in this process with a small grid
// project, an admin and participant client, and the scan of every reply a participant receives
// for the hidden truth, its rewards and other participants' ids and tokens.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "ird/io/world_file.hpp"
#include "ird/studio/server.hpp"
#include "ird/studio/study.hpp"
#include "ird/studio/study_analysis.hpp"

// After ird's headers (Eigen): httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen.
#include <httplib.h>

namespace ird::studio::testing {

namespace fs = std::filesystem;
inline const std::string kAdmin = "study-test-admin-token";

// A grid project with small inference settings, so scoring takes well under a second;
// `previews` posterior previews per Combine.
inline std::string write_project(const fs::path& dir, int previews = 1) {
  const fs::path p = dir / "grid-small.json";
  std::ofstream(p) << json{{"format", "ird.project"},
                           {"id", "grid"},
                           {"title", "grid (small)"},
                           {"world", std::string(IRD_DATA_DIR) + "/examples/grid/train5.json"},
                           {"preview", {{"count", previews}, {"seed", 3}}},
                           {"inference",
                            {{"beta", 20},
                             {"proxies", 150},
                             {"seed", 1},
                             {"sampler", {{"chains", 2}, {"warmup", 200}, {"samples", 200}}},
                             {"risk_averse", {{"samples", 4}}}}},
                           {"study", {{"test_count", 4}, {"seed", 5}}}}
                          .dump();
  return p.string();
}

// Truth values that no slider, feature count or layout number of the flow below can equal.
inline json truth_json() {
  return {
      {"road", -0.1234567}, {"grass", -0.3456789}, {"sand", -0.5678912}, {"water", -0.7891234}, {"lava", -0.9123456}};
}

struct Reply {
  int status = 0;
  std::string body;
  json j;
};

class StudyApi : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ird-study-api-" + new_token().substr(0, 8));
    fs::create_directories(dir_);
    start();
    // The truth's rewards of the desired trajectories: never to be sent either.
    World w = read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json");
    const Vector t = require_named_vector(truth_json(), "truth", w.domain->feature_names());
    for (double x : t) secrets_.push_back(x);
    for (const auto& e : w.environments) secrets_.push_back(reward(t, e->plan(t).features));
  }
  void TearDown() override {
    stop();
    fs::remove_all(dir_);
  }
  void start() {
    StudioOptions o;
    o.port = 0;
    o.db = (dir_ / "studio.db").string();
    o.projects = {write_project(dir_)};
    o.web_dir = dir_.string();
    o.admin_token = kAdmin;
    o.http_threads = 8;
    o.quiet = true;
    if (const char* c = std::getenv("IRD_CACHE_DIR")) o.cache_dir = c;
    studio_ = std::make_unique<Studio>(o);
    port_ = studio_->bind();
    server_ = std::thread([this] { studio_->listen(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(60);
  }
  void stop() {
    client_.reset();
    studio_->stop();
    server_.join();
    studio_.reset();
  }

  Reply call(const std::string& method, const std::string& path, const std::string& body, const std::string& token) {
    httplib::Headers h;
    if (!token.empty()) h.emplace("Authorization", "Bearer " + token);
    httplib::Result r = method == "GET"      ? client_->Get(path.c_str(), h)
                        : method == "DELETE" ? client_->Delete(path.c_str(), h)
                                             : client_->Post(path.c_str(), h, body, "application/json");
    EXPECT_TRUE(r) << method << " " << path;
    if (!r) return {};
    Reply out{r->status, r->body, nullptr};
    if (r->get_header_value("Content-Type").rfind("application/json", 0) == 0) out.j = json::parse(r->body);
    if (r->status >= 400) {
      EXPECT_TRUE(out.j.is_object() && out.j.contains("error") && out.j["error"].is_string())
          << method << " " << path << " → " << r->status << " " << r->body;
    }
    return out;
  }
  Reply admin(const std::string& method, const std::string& path, const json& body = nullptr) {
    return call(method, path, body.is_null() ? "" : body.dump(), kAdmin);
  }
  // A participant's request: its reply is kept for the leak scan.
  Reply participant(const std::string& method, const std::string& path, const std::string& body = "") {
    Reply r = call(method, path, body, "");
    participant_replies_.push_back(r.body);
    return r;
  }
  Reply participant(const std::string& method, const std::string& path, const json& body) {
    return participant(method, path, body.dump());
  }

  // Creates a study with n participants; returns (study id, [(id, token)]).
  std::pair<std::string, std::vector<std::pair<std::string, std::string>>> create(int n, const std::string& order) {
    Reply r =
        admin("POST", "/api/admin/studies",
              {{"title", "t"}, {"project", "grid"}, {"truth", truth_json()}, {"order", order}, {"participants", n}});
    EXPECT_EQ(r.status, 201) << r.body;
    std::vector<std::pair<std::string, std::string>> people;
    for (const auto& p : r.j["participants"]) {
      const std::string link = p["link"];
      EXPECT_EQ(link.rfind("/study/", 0), 0u);
      people.emplace_back(p["id"], link.substr(7));
    }
    return {r.j["study"], people};
  }

  // Every number in every participant reply must differ from every secret; no key "truth" or
  // "reward"; no other participant's token or id in the text.
  void scan(const std::vector<std::string>& foreign) {
    std::function<void(const json&)> walk = [&](const json& j) {
      if (j.is_number()) {
        for (double s : secrets_)
          EXPECT_GT(std::abs(j.get<double>() - s), 1e-9) << "a participant reply carries a secret value " << s;
      } else if (j.is_object()) {
        for (const auto& [k, v] : j.items()) {
          EXPECT_NE(k, "truth");
          EXPECT_NE(k, "reward");
          EXPECT_NE(k, "regret");
          walk(v);
        }
      } else if (j.is_array()) {
        for (const auto& v : j) walk(v);
      }
    };
    ASSERT_FALSE(participant_replies_.empty());
    for (const auto& body : participant_replies_) {
      if (!body.empty()) walk(json::parse(body));
      for (const auto& f : foreign) EXPECT_EQ(body.find(f), std::string::npos) << "foreign id or token in " << body;
    }
  }

  // Waits (bounded) until every submission of the study is scored.
  json wait_scored(const std::string& study, int submissions) {
    for (int i = 0; i < 600; ++i) {
      Reply d = admin("GET", "/api/admin/studies/" + study);
      int done = 0;
      for (const auto& p : d.j["participants"])
        for (const auto& [c, r] : p["regret"].items()) done += r["state"] == "done" || r["state"] == "failed";
      if (done >= submissions) return d.j;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << "scoring did not finish in 60 s";
    return nullptr;
  }

  fs::path dir_;
  std::unique_ptr<Studio> studio_;
  std::thread server_;
  int port_ = 0;
  std::unique_ptr<httplib::Client> client_;
  std::vector<double> secrets_;
  std::vector<std::string> participant_replies_;
};

inline json slider(const json& env, const std::string& feature, double value) {
  return {{"type", "slider"}, {"environment", env}, {"feature", feature}, {"value", value}};
}

inline json all_weights(double v) { return {{"road", v}, {"grass", v}, {"sand", v}, {"water", v}, {"lava", v}}; }

}  // namespace ird::studio::testing
