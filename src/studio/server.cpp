#include "http.hpp"

#include <signal.h>
#include <sys/socket.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "designer_store.hpp"
#include "ird/core/data_dir.hpp"
#include "ird/io/json_text.hpp"
#include "ird/studio/designer.hpp"
#include "ird/studio/study.hpp"
#include "ird/tables/table_cache.hpp"
#include "study_store.hpp"

namespace ird::studio {

namespace {

const char* status_text(int status) {
  switch (status) {
    case 400:
      return "bad request";
    case 401:
      return "admin token missing or wrong (header Authorization: Bearer <token>)";
    case 404:
      return "not found";
    case 405:
      return "method not allowed";
    case 409:
      return "wrong stage";
    case 411:
      return "length required: send Content-Length (an empty body is Content-Length: 0)";
    case 413:
      return "request body too large";
    case 414:
      return "request URI too long";
    case 500:
      return "internal error";
    case 503:
      return "server stopping";
    default:
      return "error";
  }
}

// Constant-time comparison, so the token cannot be guessed byte by byte from timing.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

json read_body(const httplib::Request& req, const std::string& expected) {
  if (req.body.empty()) throw HttpError(400, "body: expected a JSON object " + expected + ", got an empty body");
  json j = parse_json_text(req.body, "body");
  if (!j.is_object())
    throw HttpError(400, "body: expected a JSON object " + expected + ", got " + std::string(j.type_name()));
  return j;
}

// gzip of `data` at `level` (1 fast .. 9 small); empty on failure.
std::string gzip(const std::string& data, int level) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) return {};
  std::string out(deflateBound(&z, static_cast<uLong>(data.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return rc == Z_STREAM_END ? out : std::string();
}

// Whether the request being answered on this worker thread accepts gzip. cpp-httplib
// compresses text replies itself, preferring Brotli at quality 11 (seconds per megabyte, on every
// request), and has no switch to turn that off: the pre-routing handler notes what the client
// accepts here and takes its Accept-Encoding header away, so every reply is compressed once,
// by set_body or the static files' cache. (httplib runs a request's pre-routing handler, its
// route and its logger on one worker thread.)
thread_local bool client_accepts_gzip = false;

namespace {
// Sets `body` as the reply, gzip-compressed at `level` when the client accepts it and it pays.
void set_body(httplib::Response& res, std::string body, const std::string& type, int level) {
  if (body.size() > 1024 && client_accepts_gzip) {
    std::string z = gzip(body, level);
    if (!z.empty()) {
      res.set_header("Content-Encoding", "gzip");
      res.set_header("Vary", "Accept-Encoding");
      body = std::move(z);
    }
  }
  res.body = std::move(body);
  res.set_header("Content-Type", type);
}

// When the request being answered on this worker thread began its routing (the request log).
thread_local std::chrono::steady_clock::time_point request_start;
}  // namespace

void send_json(httplib::Response& res, const json& j, int status) {
  // Replace invalid UTF-8 rather than throw while replying.
  send_json_text(res, j.dump(-1, ' ', false, json::error_handler_t::replace), status);
}

void send_json_text(httplib::Response& res, std::string text, int status) {
  res.status = status;
  set_body(res, std::move(text), "application/json; charset=utf-8", 1);
}

std::string new_token() {
  static std::mutex mutex;
  static std::random_device device;
  std::lock_guard<std::mutex> lock(mutex);
  static const char* hex = "0123456789abcdef";
  std::string s;
  for (int i = 0; i < 4; ++i) {
    std::uint32_t x = device();
    for (int b = 0; b < 8; ++b, x >>= 4) s += hex[x & 15];
  }
  return s;
}

double now_seconds() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

// ---------------------------------------------------------------------------------------------
namespace {

// An "Authorization" value's scheme is case-insensitive (RFC 7235): "bearer X" is "Bearer X".
bool bearer_token(const std::string& header, std::string* token) {
  if (header.size() < 7) return false;
  std::string scheme = header.substr(0, 7);
  std::transform(scheme.begin(), scheme.end(), scheme.begin(), [](unsigned char c) { return std::tolower(c); });
  if (scheme != "bearer ") return false;
  *token = header.substr(7);
  return true;
}

}  // namespace

Studio::Studio(StudioOptions options) : options_(std::move(options)), http_(std::make_unique<Http>()) {
  if (options_.projects.empty()) options_.projects = bundled_projects();
  if (options_.cache_dir.empty()) options_.cache_dir = default_table_cache_dir();
  web_dir_ = options_.web_dir.empty() ? data_dir() + "/web/dist" : options_.web_dir;
  for (const auto& path : options_.projects) {
    auto p = read_project(path);
    for (const auto& q : projects_)
      if (q->id == p->id) throw InputError(path + ": id: \"" + p->id + "\" is also the id of " + q->path);
    tables_[p->id] = std::make_unique<ProjectTables>(execution());
    projects_.push_back(std::move(p));
  }
  // The admin token: given, from the environment, or generated (and printed by the command).
  admin_token_ = options_.admin_token;
  if (admin_token_.empty())
    if (const char* env = std::getenv("IRD_STUDIO_ADMIN_TOKEN")) admin_token_ = env;
  if (admin_token_.empty()) {
    admin_token_ = new_token();
    admin_token_generated_ = true;
  }
  // One schema list per module; each statement is idempotent.
  std::vector<std::string> schema = designer_schema();
  for (auto& s : study_schema()) schema.push_back(std::move(s));
  store_ = std::make_unique<Store>(options_.db, schema);
  jobs_ = std::make_unique<Jobs>();
  scoring_jobs_ = std::make_unique<Jobs>();
  designer_ = std::make_unique<DesignerService>(*this);
  study_ = std::make_unique<StudyService>(*this);

  httplib::Server& http = http_->server;
  // httplib keeps one worker per open connection, so slow or idle clients each hold one: many
  // workers (an idle thread costs a stack's address space, not memory) and short timeouts (a
  // browser sends a request at once; one that trickles or lies about its length is cut off).
  const int threads = std::max(4, options_.http_threads);
  http.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  http.set_payload_max_length(options_.max_body);
  http.set_keep_alive_timeout(2);
  http.set_read_timeout(3);
  http.set_write_timeout(10);
  // A reply written in two pieces would otherwise wait ~40 ms for the client's delayed ACK
  // (Nagle); measured by the load test: one participant's p99 44 -> 4 ms with it on the client.
  http.set_tcp_nodelay(true);
  // httplib's default socket options set SO_REUSEPORT, so a second studio on a busy port would
  // bind too and silently share its connections; SO_REUSEADDR alone still allows a restart on
  // a port in TIME_WAIT. The socket is kept to raise the listen backlog after bind().
  http.set_socket_options([h = http_.get()](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    h->listen_socket = sock;
  });
  // Every error is JSON: handlers that set a body keep it; httplib's own errors (404 of an
  // unknown route, 413 of a too-large body, 400 of a bad request line) get a message here.
  http.set_error_handler(
      httplib::Server::HandlerWithResponse([max = options_.max_body](const httplib::Request&, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        std::string message = status_text(res.status);
        if (res.status == 413) message += " (at most " + std::to_string(max) + " bytes)";
        send_json(res, {{"error", message}}, res.status);
        return httplib::Server::HandlerResponse::Handled;
      }));
  http.set_exception_handler(
      [quiet = options_.quiet](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
        try {
          std::rethrow_exception(ep);
        } catch (const HttpError& e) {
          send_json(res, {{"error", e.what()}}, e.status());
        } catch (const InputError& e) {
          send_json(res, {{"error", e.what()}}, 400);
        } catch (const std::exception& e) {
          // Never a stack trace or internals in the reply; the note goes to the server's stderr.
          if (!quiet)
            std::cerr << "ird studio: internal error on " << req.method << " " << req.path << ": " << e.what() << "\n";
          send_json(res, {{"error", "internal error"}}, 500);
        } catch (...) {
          send_json(res, {{"error", "internal error"}}, 500);
        }
      });
  // Before routing: the request's start (for the request log), a body without a length
  // refused at once (else httplib reads it until the read timeout), and the admin token, so
  // no /api/admin/ route can forget it.
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    request_start = std::chrono::steady_clock::now();
    // Compression is ours (see client_accepts_gzip): note what the client takes, then hide it
    // from httplib. (The Request is httplib's own non-const object, handed over as const.)
    client_accepts_gzip = req.get_header_value("Accept-Encoding").find("gzip") != std::string::npos;
    const_cast<httplib::Request&>(req).headers.erase("Accept-Encoding");
    if ((req.method == "POST" || req.method == "PUT" || req.method == "PATCH") && !req.has_header("Content-Length") &&
        req.get_header_value("Transfer-Encoding") != "chunked") {
      send_json(res, {{"error", status_text(411)}}, 411);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.path == "/api/admin" || req.path.rfind("/api/admin/", 0) == 0) {
      try {
        require_admin(req.get_header_value("Authorization"));
      } catch (const HttpError& e) {
        send_json(res, {{"error", e.what()}}, e.status());
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
    client_accepts_gzip = false;  // a request httplib refuses before routing is never compressed
    if (!options_.request_log) return;
    options_.request_log(req.method, req.path, res.status,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - request_start).count());
  });

  add_designer_routes(http, *this);
  add_study_routes(http, *this);
  add_static_routes(http, web_dir_);
}

Studio::~Studio() {
  stop();
  jobs_.reset();  // finishes the running job before the services and projects go
  scoring_jobs_.reset();
  tables_.clear();  // joins table builds
}

const Project& Studio::project(const std::string& id) const {
  for (const auto& p : projects_)
    if (p->id == id) return *p;
  throw HttpError(404, "project: no project \"" + id.substr(0, 200) + "\"");
}

ProjectTables& Studio::table_state(const Project& p) { return *tables_.at(p.id); }

bool Studio::tables_ready_within(const Project& p, double seconds) {
  return table_state(p).wait_for(p, options_.cache_dir, options_.quiet, seconds);
}

std::shared_ptr<const std::vector<ProxyTable>> Studio::tables(const Project& p) {
  return table_state(p).get(p, options_.cache_dir, options_.quiet);
}

void Studio::require_admin(const std::string& authorization) const {
  std::string token;
  if (!bearer_token(authorization, &token) || !same_secret(token, admin_token_))
    throw HttpError(401, "admin token missing or wrong (header Authorization: Bearer <token>)");
}

int Studio::bind() {
  if (options_.port < 0 || options_.port > 65535) throw InputError("--port: expected an integer in [0, 65535]");
  httplib::Server& http = http_->server;
  if (options_.port == 0) {
    port_ = http.bind_to_any_port(options_.host);
  } else {
    port_ = http.bind_to_port(options_.host, options_.port) ? options_.port : -1;
  }
  if (port_ < 0)
    throw InputError("--host/--port: cannot listen on " + options_.host + ":" + std::to_string(options_.port) +
                     " (in use, or not an address of this machine)");
  // httplib 0.11.4 listens with a backlog of 5: 50 participants connecting at once had first
  // requests refused (docs/benchmarks.md, "Studio"). listen() again on the bound socket raises it.
  if (http_->listen_socket >= 0) ::listen(http_->listen_socket, SOMAXCONN);
  // Only a studio that can serve builds its tables: one that cannot listen fails at once
  // instead of waiting for builds (minutes for the arm under a sanitizer) on its way out.
  if (options_.build_tables_at_start)
    for (const auto& p : projects_) tables_.at(p->id)->start(*p, options_.cache_dir, options_.quiet);
  return port_;
}

void Studio::listen() { http_->server.listen_after_bind(); }

void Studio::stop() {
  if (http_ && http_->server.is_running()) http_->server.stop();
}

// ---------------------------------------------------------------------------------------------
int run_studio(const StudioOptions& options) {
  // SIGINT/SIGTERM are taken by one thread with sigwait; every other thread (httplib's
  // workers, jobs, table builds) inherits the blocked mask. A closed client socket must not
  // kill the server (SIGPIPE).
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  signal(SIGPIPE, SIG_IGN);

  auto studio = std::make_unique<Studio>(options);
  const int port = studio->bind();
  // An IPv6 address goes in brackets in a URL.
  const std::string host = options.host.find(':') != std::string::npos ? "[" + options.host + "]" : options.host;
  std::cout << "ird studio: http://" << host << ":" << port << "/" << std::endl;
  if (studio->admin_token_generated())
    std::cerr << "ird studio: admin token " << studio->admin_token() << " (set IRD_STUDIO_ADMIN_TOKEN to choose one)"
              << std::endl;
  std::thread waiter([s = studio.get(), stop_signals] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    std::cerr << "ird studio: stopping (" << (sig == SIGINT ? "SIGINT" : "SIGTERM") << ")" << std::endl;
    s->stop();
  });
  waiter.detach();
  studio->listen();
  // Requests in flight are answered (httplib's stop joins its workers). Every acknowledged
  // write is committed already, so nothing needs flushing; a background Combine or table build
  // still running is abandoned rather than waited for (its table cache file is written
  // atomically, so a half-built one never exists). Hence exit without running destructors.
  // The log's frames go into the database file, so a copy of the .db alone is complete.
  studio->store().checkpoint();
  std::cerr << "ird studio: stopped" << std::endl;
  std::cout << std::flush;
  std::_Exit(0);
}

}  // namespace ird::studio
