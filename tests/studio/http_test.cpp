// The studio's server under real clients (issue 9, items 2-4 and 15): the WAL stays bounded,
// replies are gzip (not Brotli) and hashed assets cacheable, slow clients do not stall others,
// small things a new user hit, and empty bodies answered at once.
#include <gtest/gtest.h>

#include "studio_fixture.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sqlite3.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using ird::json;
using namespace ird::testing;

namespace {

// --- issue 9, items 2-4 and 15: the server under real clients ------------------------------

// A raw TCP connection to the server on loopback (for requests httplib's client cannot send).
int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Sends `request` and reads the reply until the server closes or `seconds` pass.
std::string raw_exchange(int port, const std::string& request, double seconds) {
  const int fd = connect_to(port);
  if (fd < 0) return "";
  timeval tv{static_cast<time_t>(seconds), static_cast<suseconds_t>((seconds - std::floor(seconds)) * 1e6)};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  (void)!::write(fd, request.data(), request.size());
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    if (out.find("\r\n\r\n") != std::string::npos && out.find("Content-Length: ") != std::string::npos) {
      const auto at = out.find("Content-Length: ") + 16;
      const auto head = out.find("\r\n\r\n") + 4;
      if (out.size() >= head + std::stoul(out.substr(at))) break;
    }
  }
  ::close(fd);
  return out;
}

TEST(StudioStore, TheWalStaysBoundedOverManyCombinesAndEvents) {
  TempDir tmp;
  const std::string db = (tmp.path / "s.db").string();
  {
    Server s(db);
    auto& c = s.client();
    const std::string id = new_session(c);
    // Many acknowledged writes (each its own transaction), with reads in between, and Combines
    // (each stores a posterior, ~0.25 MB compressed).
    for (int combine = 0; combine < 3; ++combine) {
      for (int i = 0; i < 700; ++i) {
        ASSERT_EQ(
            post(
                c, "/api/sessions/" + id + "/events",
                json{{"type", "slider"}, {"environment", "train-1"}, {"feature", "road"}, {"value", -0.1 - 0.0001 * i}})
                .status,
            200);
        if (i % 50 == 0) {
          ASSERT_EQ(get(c, "/api/sessions/" + id).status, 200);
        }
      }
      Reply job = post(c, "/api/sessions/" + id + "/combine", json{{"mode", "independent"}});
      ASSERT_EQ(job.status, 202) << job.raw;
      ASSERT_EQ(wait_job(c, job.body["job"])["state"], "done");
    }
    // No read snapshot is held open between requests: a checkpoint from another connection
    // copies every frame of the log (the server's statements once held one, and 38 of 8586
    // frames could be copied).
    sqlite3* other = nullptr;
    ASSERT_EQ(sqlite3_open(db.c_str(), &other), SQLITE_OK);
    // A first read makes the connection see the database's WAL mode.
    ASSERT_EQ(sqlite3_exec(other, "SELECT COUNT(*) FROM sqlite_master", nullptr, nullptr, nullptr), SQLITE_OK);
    int log = -1, moved = -1;
    EXPECT_EQ(sqlite3_wal_checkpoint_v2(other, nullptr, SQLITE_CHECKPOINT_PASSIVE, &log, &moved), SQLITE_OK);
    EXPECT_GT(log, 0);
    EXPECT_EQ(moved, log) << "frames in the log " << log << ", copied " << moved;
    sqlite3_close(other);
    // The log file stays near SQLite's automatic checkpoint size (1000 pages of 4 KB) plus the
    // largest transactions (a posterior is ~1 MB): measured 9.5 MB. Without checkpoints it keeps
    // every write (the issue's server: 35 MB after 20 minutes, 38 of 8586 frames copyable).
    EXPECT_LT(fs::file_size(db + "-wal"), 14u << 20) << fs::file_size(db + "-wal");
  }
  // Closing the store checkpoints and cuts the log.
  EXPECT_TRUE(!fs::exists(db + "-wal") || fs::file_size(db + "-wal") == 0);
}

TEST(StudioHttp, RepliesAreGzipNotBrotliAndHashedAssetsAreCacheable) {
  TempDir tmp;
  fs::create_directories(tmp.path / "web" / "assets");
  std::ofstream(tmp.path / "web" / "index.html") << "<!doctype html><title>t</title>" << std::string(3000, ' ');
  std::string script;
  for (int i = 0; i < 20000; ++i) script += "let x" + std::to_string(i) + " = " + std::to_string(i) + ";\n";
  std::ofstream(tmp.path / "web" / "assets" / "main-AbC123.js") << script;
  Server s((tmp.path / "db").string(), {kData + "/examples/studio/grid.json"}, (tmp.path / "web").string());
  auto& c = s.client();
  c.set_decompress(false);
  const httplib::Headers browser{{"Accept-Encoding", "gzip, deflate, br"}};
  // JSON: gzip (cheap), never br (cpp-httplib's Brotli at quality 11 took seconds per MB).
  auto projects = c.Get("/api/projects/grid", browser);
  ASSERT_TRUE(projects);
  EXPECT_EQ(projects->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(projects->get_header_value_count("Content-Encoding"), 1u);
  // A page (text/html) too: gzip once, never br.
  auto index = c.Get("/", browser);
  ASSERT_TRUE(index);
  EXPECT_EQ(index->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(index->get_header_value_count("Content-Encoding"), 1u);
  // A hashed bundle: gzip, immutable for a year; the same bytes on every request.
  auto js = c.Get("/assets/main-AbC123.js", browser);
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_EQ(js->get_header_value("Content-Encoding"), "gzip");
  EXPECT_EQ(js->get_header_value_count("Content-Encoding"), 1u);  // compressed once (httplib would add br)
  EXPECT_NE(js->get_header_value("Cache-Control").find("immutable"), std::string::npos);
  EXPECT_LT(js->body.size(), script.size() / 3);
  auto again = c.Get("/assets/main-AbC123.js", browser);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->body, js->body);
  // Decompressed by a client that asks to: the file as written.
  httplib::Client plain("127.0.0.1", s.studio().port());
  auto decoded = plain.Get("/assets/main-AbC123.js");
  ASSERT_TRUE(decoded);
  EXPECT_EQ(decoded->body, script);
  // A page: revalidated by its ETag.
  auto page = c.Get("/", browser);
  ASSERT_TRUE(page);
  EXPECT_EQ(page->get_header_value("Cache-Control"), "no-cache");
  const std::string etag = page->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  auto same = c.Get("/", {{"If-None-Match", etag}});
  ASSERT_TRUE(same);
  EXPECT_EQ(same->status, 304);
}

TEST(StudioHttp, SlowClientsDoNotStallOthers) {
  TempDir tmp;
  ird::studio::StudioOptions o;
  o.port = 0;
  o.db = (tmp.path / "db").string();
  o.projects = {kData + "/examples/studio/grid.json"};
  o.quiet = true;
  o.build_tables_at_start = false;
  ird::studio::Studio studio(o);  // the default worker count and timeouts
  const int port = studio.bind();
  std::thread server([&] { studio.listen(); });
  // 100 slow-loris connections: half a request line, then nothing (the issue's 80 made
  // GET /api/projects take 11.5 s).
  std::vector<int> slow;
  for (int i = 0; i < 100; ++i) {
    const int fd = connect_to(port);
    ASSERT_GE(fd, 0);
    (void)!::write(fd, "GET /api/projects HTTP/1.1\r\nHost: x\r\n", 38);
    slow.push_back(fd);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // Others are answered meanwhile (a generous bound: a functional check, not a timing).
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(5);
  c.set_connection_timeout(5);
  for (int i = 0; i < 5; ++i) {
    auto r = c.Get("/api/projects");
    ASSERT_TRUE(r) << "request " << i << ": " << httplib::to_string(r.error());
    EXPECT_EQ(r->status, 200);
  }
  // A body shorter than its Content-Length holds a worker only for the read timeout.
  const auto t0 = std::chrono::steady_clock::now();
  const std::string lie = raw_exchange(port,
                                       "POST /api/sessions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
                                       "Content-Length: 100\r\n\r\n{\"pro",
                                       20);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(9)) << lie;
  // A POST without a length is answered at once (411), not after the read timeout.
  const std::string nolength =
      raw_exchange(port, "POST /api/sessions HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", 20);
  EXPECT_NE(nolength.find(" 411 "), std::string::npos) << nolength;
  EXPECT_NE(nolength.find("Content-Length"), std::string::npos);
  for (int fd : slow) ::close(fd);
  studio.stop();
  server.join();
}

TEST(StudioHttp, SmallThingsOfIssue9) {
  TempDir tmp;
  Server s((tmp.path / "db").string());
  auto& c = s.client();
  // The bearer scheme in any case (RFC 7235).
  EXPECT_EQ(get(c, "/api/admin/studies", {{"Authorization", "bearer " + kToken}}).status, 200);
  EXPECT_EQ(get(c, "/api/admin/studies", {{"Authorization", "BEARER " + kToken}}).status, 200);
  expect_error(get(c, "/api/admin/studies", {{"Authorization", "Basic " + kToken}}), 401);
  // An error quotes at most ~200 characters of the input: a 1 MB name gives a short reply.
  Reply big = post(c, "/api/sessions", json{{"project", std::string(1 << 20, 'x')}});
  expect_error(big, 404);
  EXPECT_LT(big.raw.size(), 600u);
  Reply bigkey = post(c, "/api/sessions", json{{std::string(1 << 20, 'k'), 1}, {"project", "grid"}});
  EXPECT_EQ(bigkey.status, 400);
  EXPECT_LT(bigkey.raw.size(), 600u) << bigkey.raw.substr(0, 300);
  // Numbers in messages in shortest form.
  const std::string id = new_session(c);
  Reply tiny = post(c, "/api/sessions/" + id + "/events",
                    std::string(R"({"type": "slider", "environment": null, "feature": "road", "value": -5e-324})"));
  expect_error(tiny, 400, "-5e-324");
  EXPECT_EQ(tiny.raw.find("0.000000"), std::string::npos) << tiny.raw;
}

// Issue 9, item 10: the goal (plans of chosen true weights) without a session; equal to `plan`.
TEST(StudioHttp, TheGoalIsPlannedWithoutASession) {
  TempDir tmp;
  Server s((tmp.path / "db").string());
  auto& c = s.client();
  const std::string id = new_session(c);
  const json w = grid_weights(-0.1, -0.4, -0.6, -0.8, -1.0);
  Reply r = post(c, "/api/projects/grid/plan", json{{"weights", w}});
  ASSERT_EQ(r.status, 200) << r.raw;
  ASSERT_EQ(r.body["plans"].size(), 5u);
  const ird::studio::Project& p = s.studio().project("grid");
  const ird::Vector v = p.weights(w, "w");
  for (std::size_t e = 0; e < 5; ++e) {
    EXPECT_FALSE(r.body["plans"][e].contains("reward"));
    EXPECT_EQ(r.body["plans"][e]["trajectory"], p.world.environments[e]->plan(v).trajectory->to_json());
  }
  // Nothing of any session changed.
  EXPECT_EQ(get(c, "/api/sessions/" + id).body["runs"]["train-1"], 0);
  expect_error(post(c, "/api/projects/grid/plan", json{{"weights", grid_weights(0.5, -0.4, -0.6, -0.8, -1.0)}}), 400,
               "road");
  expect_error(post(c, "/api/projects/grid/plan", json{{"weights", w}, {"x", 1}}), 400, "x");
  expect_error(post(c, "/api/projects/nope/plan", json{{"weights", w}}), 404);
}

// An empty body (Content-Length: 0) to a route that takes one is a 400 naming what the route
// expects, and a POST without any length a 411 saying to send one; both JSON.
TEST(StudioHttp, AnEmptyBodyIsA400NamingWhatTheRouteExpects) {
  TempDir tmp;
  Server s((tmp.path / "db").string());
  auto& c = s.client();
  const std::string id = new_session(c);
  const std::vector<std::pair<std::string, std::string>> routes = {
      {"/api/projects/grid/plan", "\"weights\""},        {"/api/sessions", "\"project\""},
      {"/api/sessions/" + id + "/events", "\"slider\""}, {"/api/sessions/" + id + "/run", "\"environment\""},
      {"/api/sessions/" + id + "/combine", "\"mode\""},  {"/api/sessions/" + id + "/import", "ird.proxies"},
  };
  for (const auto& [path, expected] : routes) {
    SCOPED_TRACE(path);
    const Reply empty = post(c, path, std::string());
    expect_error(empty, 400, "empty body");
    EXPECT_NE(empty.body.value("error", "").find(expected), std::string::npos) << empty.raw;
    const Reply array = post(c, path, std::string("[]"));
    expect_error(array, 400, "got array");
    EXPECT_NE(array.body.value("error", "").find(expected), std::string::npos) << array.raw;
    const std::string nolength =
        raw_exchange(s.port(), "POST " + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", 20);
    EXPECT_NE(nolength.find(" 411 "), std::string::npos) << nolength;
    EXPECT_NE(nolength.find("application/json"), std::string::npos) << nolength;
    EXPECT_NE(nolength.find("an empty body is Content-Length: 0"), std::string::npos) << nolength;
  }
}

}  // namespace
