// What the studio's in-process API tests share: a Studio on port 0 in a thread with an
// httplib::Client for it, replies parsed as JSON, the error-reply check, and small helpers.
#pragma once

#include <gtest/gtest.h>

#include "ird/studio/server.hpp"

// After ird's headers (Eigen): httplib.h pulls in <resolv.h>, whose `_res` macro breaks Eigen.
#include <httplib.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace ird::testing {

namespace fs = std::filesystem;

inline const std::string kData = IRD_DATA_DIR;
inline const std::string kToken = "test-admin-token";

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A temporary folder removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    char name[] = "/tmp/ird-studio-test-XXXXXX";
    path = mkdtemp(name);
  }
  ~TempDir() { fs::remove_all(path); }
};

// A running studio and a client for it.
class Server {
 public:
  explicit Server(const std::string& db, std::vector<std::string> projects = {kData + "/examples/studio/grid.json"},
                  const std::string& web = "") {
    ird::studio::StudioOptions o;
    o.port = 0;
    o.db = db;
    o.projects = std::move(projects);
    o.web_dir = web;
    o.admin_token = kToken;
    o.quiet = true;
    o.http_threads = 8;
    o.build_tables_at_start = false;
    if (const char* c = std::getenv("IRD_CACHE_DIR")) o.cache_dir = c;
    studio_ = std::make_unique<ird::studio::Studio>(o);
    port_ = studio_->bind();
    thread_ = std::thread([this] { studio_->listen(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(60);
  }
  ~Server() {
    studio_->stop();
    thread_.join();
  }
  httplib::Client& client() { return *client_; }
  ird::studio::Studio& studio() { return *studio_; }
  int port() const { return port_; }

 private:
  std::unique_ptr<ird::studio::Studio> studio_;
  int port_ = 0;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

// A reply: status and parsed body (null if the body is not JSON).
struct Reply {
  int status = 0;
  ird::json body;
  std::string raw, content_type;
};

inline Reply wrap(const httplib::Result& r) {
  Reply out;
  if (!r) {
    ADD_FAILURE() << "request failed: " << httplib::to_string(r.error());
    return out;
  }
  out.status = r->status;
  out.raw = r->body;
  out.content_type = r->get_header_value("Content-Type");
  try {
    out.body = json::parse(r->body);
  } catch (const std::exception&) {
    out.body = nullptr;
  }
  return out;
}

inline Reply get(httplib::Client& c, const std::string& path, const httplib::Headers& h = {}) {
  return wrap(c.Get(path, h));
}
inline Reply post(httplib::Client& c, const std::string& path, const std::string& body,
                  const httplib::Headers& h = {}) {
  return wrap(c.Post(path, h, body, "application/json"));
}
inline Reply post(httplib::Client& c, const std::string& path, const json& body) { return post(c, path, body.dump()); }

// An error reply: the status, JSON with a non-empty "error" string, never an internal detail.
inline void expect_error(const Reply& r, int status, const std::string& contains = "") {
  EXPECT_EQ(r.status, status) << r.raw;
  EXPECT_EQ(r.content_type, "application/json; charset=utf-8") << r.raw;
  ASSERT_TRUE(r.body.is_object() && r.body.contains("error") && r.body["error"].is_string()) << r.raw;
  EXPECT_FALSE(r.body["error"].get<std::string>().empty());
  if (!contains.empty()) {
    EXPECT_NE(r.raw.find(contains), std::string::npos) << r.raw;
  }
}

inline std::string new_session(httplib::Client& c, const std::string& project = "grid") {
  Reply r = post(c, "/api/sessions", json{{"project", project}});
  EXPECT_EQ(r.status, 201) << r.raw;
  return r.body.value("session", "");
}

inline ird::json grid_weights(double road, double grass, double sand, double water, double lava) {
  return {{"road", road}, {"grass", grass}, {"sand", sand}, {"water", water}, {"lava", lava}};
}

// Polls a job until it is done or failed (at most `seconds`).
inline ird::json wait_job(httplib::Client& c, const std::string& job, double seconds = 120) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  ird::json last;
  while (std::chrono::steady_clock::now() < until) {
    Reply r = get(c, "/api/jobs/" + job);
    EXPECT_EQ(r.status, 200) << r.raw;
    last = r.body;
    if (last.value("state", "") == "done" || last.value("state", "") == "failed") return last;
    EXPECT_GE(last.value("progress", -1.0), 0.0);
    EXPECT_LE(last.value("progress", 2.0), 1.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ADD_FAILURE() << "job did not finish: " << last.dump();
  return last;
}

}  // namespace ird::testing
