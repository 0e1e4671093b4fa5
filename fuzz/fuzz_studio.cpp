// Studio request bodies: an in-process studio (the bundled grid project, an in-memory
// database) on a loopback port, driven over HTTP only, as a browser would. The input's first
// byte picks the route, the rest is the body. Every reply must be a JSON answer below 500: a
// 5xx, a dropped connection or a non-JSON reply is a finding.
// ird's headers (Eigen) before httplib.h, whose <resolv.h> defines a macro that breaks Eigen.
#include "fuzz_support.hpp"
#include "ird/studio/server.hpp"

#include <httplib.h>

#include <cstdlib>
#include <memory>
#include <thread>

namespace {

using ird::json;

struct Fixture {
  std::unique_ptr<ird::studio::Studio> studio;
  std::thread thread;
  std::unique_ptr<httplib::Client> client;
  httplib::Headers admin;
  std::string session, study, participant;

  Fixture() {
    ird::studio::StudioOptions o;
    o.port = 0;
    o.db = ":memory:";
    o.projects = {std::string(IRD_DATA_DIR) + "/examples/studio/grid.json"};
    o.web_dir = ird::fuzz::scratch().string();
    o.admin_token = "fuzz-admin";
    o.quiet = true;
    o.http_threads = 4;
    if (const char* c = std::getenv("IRD_CACHE_DIR")) o.cache_dir = c;
    studio = std::make_unique<ird::studio::Studio>(o);
    const int port = studio->bind();
    thread = std::thread([this] { studio->listen(); });
    client = std::make_unique<httplib::Client>("127.0.0.1", port);
    client->set_read_timeout(60, 0);
    admin = {{"Authorization", "Bearer fuzz-admin"}};
    session = post("/api/sessions", R"({"project": "grid"})").at("session").get<std::string>();
    const json truth = {{"road", -0.1}, {"grass", -0.35}, {"sand", -0.5}, {"water", -0.7}, {"lava", -0.95}};
    const json created = post("/api/admin/studies",
                              json{{"title", "fuzz"},
                                   {"project", "grid"},
                                   {"truth", truth},
                                   {"order", "independent_first"},
                                   {"participants", 1}}
                                  .dump(),
                              admin);
    study = created.at("study").get<std::string>();
    const std::string link = created.at("participants").at(0).at("link").get<std::string>();
    participant = link.substr(link.rfind('/') + 1);
    post("/api/study/" + participant + "/start", "{}");
  }
  ~Fixture() {
    studio->stop();
    thread.join();
  }
  json post(const std::string& path, const std::string& body, const httplib::Headers& headers = {}) {
    auto res = client->Post(path, headers, body, "application/json");
    if (!res) {
      std::fprintf(stderr, "fuzz_studio: no reply to POST %s\n", path.c_str());
      std::abort();
    }
    if (res->status >= 500) {
      std::fprintf(stderr, "fuzz_studio: %d from POST %s: %s\n", res->status, path.c_str(), res->body.c_str());
      std::abort();
    }
    json j = json::parse(res->body, nullptr, false);
    if (j.is_discarded()) {
      std::fprintf(stderr, "fuzz_studio: a reply that is not JSON from POST %s: %s\n", path.c_str(), res->body.c_str());
      std::abort();
    }
    return j;
  }
};

Fixture* fixture = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fixture = new Fixture;  // left to the process's exit: libFuzzer never returns from main
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Fixture& f = *fixture;
  const std::string body(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string s = "/api/sessions/" + f.session, p = "/api/study/" + f.participant;
  // Not fuzzed: Combine (each accepted body starts a posterior job of seconds) and the
  // questionnaire (reached only after both submissions; in another stage the body is not read).
  switch (data[0] % 10) {
    case 0:
      f.post("/api/sessions", body);
      break;
    case 1:
      f.post(s + "/events", body);
      break;
    case 2:
      f.post(s + "/run", body);
      break;
    case 3:
      f.post(s + "/import", body);
      break;
    case 4:
      f.post("/api/admin/studies", body, f.admin);
      break;
    case 5:
      f.post("/api/admin/studies/" + f.study + "/participants", body, f.admin);
      break;
    case 6:
      f.post(p + "/events", body);
      break;
    case 7:
      f.post(p + "/run", body);
      break;
    case 8:
      f.post(p + "/submit", body);
      break;
    case 9:
      f.post("/api/projects/grid/plan", body);
      break;
  }
  return 0;
}
