// The studio server: projects, the store, proxy tables per project, jobs, the designer's and
// the study's services, and the HTTP layer that routes requests to them (hidden in the
// implementation: src/studio/http.hpp). Layers: storage (SQL and rows, src/studio/*_store),
// services (designer.hpp, study.hpp; usable and tested without HTTP), routes (parse → call a
// service → reply).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "ird/studio/jobs.hpp"
#include "ird/studio/project.hpp"
#include "ird/studio/store.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird::studio {

/// Settings of `ird studio` (each flag's default and reason: docs/studio.md, "Server").
struct StudioOptions {
  std::string host = "127.0.0.1";     ///< loopback: the studio has no TLS and no user accounts
  int port = 8080;                    ///< 0: any free port (tests)
  std::string db = "studio.db";       ///< SQLite file (":memory:" for tests without durability)
  std::vector<std::string> projects;  ///< project files; empty: the bundled ones
  std::string web_dir;                ///< front end (web/dist); empty: data_dir()/web/dist
  std::string admin_token;            ///< empty: $IRD_STUDIO_ADMIN_TOKEN, else a random one
  std::string cache_dir;              ///< proxy tables; empty: default_table_cache_dir()
  int http_threads = 256;             ///< httplib workers (one per open connection, idle or slow ones too)
  std::size_t max_body = 8 << 20;     ///< request bodies larger than this get 413 (8 MiB: an imported
                                      ///< ird.posterior of `ird infer`'s default 20000 draws is ~2.5 MB)
  bool build_tables_at_start = true;  ///< once bound, start building every project's tables in the background
  bool quiet = false;                 ///< no notes on stderr (tests)
  /// Called once per answered request with its method, path, status and the seconds from its
  /// routing to its reply being ready (an access log; the load benchmark's server-side timing).
  std::function<void(const std::string& method, const std::string& path, int status, double seconds)> request_log;
};

/// An error with an HTTP status; the reply is {"error": message}.
class HttpError : public std::runtime_error {
 public:
  HttpError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

/// A random token of 128 bits, as 32 hex digits (session, job, participant ids).
std::string new_token();
/// Seconds since the Unix epoch (event timestamps).
double now_seconds();

/// The proxy tables of one project, built once (disk cache) in the background and shared.
class ProjectTables {
 public:
  enum class State { kNotStarted, kBuilding, kReady, kFailed };
  /// `execution`: how the build plans (the studio's pool).
  explicit ProjectTables(Execution execution = {0, false}) : execution_(execution) {}
  /// Starts the build on its own thread unless started already.
  void start(const Project& project, const std::string& cache_dir, bool quiet);
  /// Waits up to `seconds` for the build (starting it if needed): true once it has finished
  /// (ready or failed; get() then returns at once or throws).
  bool wait_for(const Project& project, const std::string& cache_dir, bool quiet, double seconds);
  /// Waits for the tables (starting the build if needed); throws InputError if it failed.
  std::shared_ptr<const std::vector<ProxyTable>> get(const Project& project, const std::string& cache_dir, bool quiet);
  State state() const;
  /// Seconds the build took (0 until ready).
  double seconds() const { return seconds_.load(); }
  ~ProjectTables();

 private:
  mutable std::mutex mutex_;
  State state_ = State::kNotStarted;
  std::shared_future<std::shared_ptr<const std::vector<ProxyTable>>> future_;
  std::thread thread_;
  std::atomic<double> seconds_{0};
  Execution execution_;
};

class DesignerService;
class StudyService;

class Studio {
 public:
  /// Loads the projects, opens the store with every module's schema, creates the services and
  /// registers all routes (designer, admin auth, study, static files). Throws InputError on a
  /// bad project file, a duplicate project id or an unopenable database.
  explicit Studio(StudioOptions options);
  ~Studio();

  const StudioOptions& options() const { return options_; }
  Store& store() { return *store_; }
  Jobs& jobs() { return *jobs_; }
  /// A worker of its own for study scoring, so designers' Combines never delay it.
  Jobs& scoring_jobs() { return *scoring_jobs_; }
  DesignerService& designer() { return *designer_; }
  StudyService& study() { return *study_; }
  /// How requests plan and sample: on the studio's one shared pool of workers (every core),
  /// progress off. Each request's own thread works too, so requests never wait for a worker.
  Execution execution() { return {0, false, &pool_}; }

  const std::vector<std::unique_ptr<Project>>& projects() const { return projects_; }
  /// The project with this id; HttpError 404 if none.
  const Project& project(const std::string& id) const;
  /// Waits up to `seconds` for the project's tables: true once their build has finished.
  bool tables_ready_within(const Project& p, double seconds);
  /// The project's proxy tables (waits for their build); InputError if the build failed.
  std::shared_ptr<const std::vector<ProxyTable>> tables(const Project& p);
  ProjectTables& table_state(const Project& p);

  /// The admin token (from the options, $IRD_STUDIO_ADMIN_TOKEN, or generated).
  const std::string& admin_token() const { return admin_token_; }
  /// True when the token was generated (so the command prints it).
  bool admin_token_generated() const { return admin_token_generated_; }
  /// Throws HttpError 401 unless `authorization` (the header's value) is "Bearer <admin
  /// token>" (the scheme in any case, RFC 7235).
  void require_admin(const std::string& authorization) const;

  /// Binds the listening socket (options().port; 0 picks one) and returns the port; then, with
  /// options().build_tables_at_start, starts every project's table build. Throws InputError
  /// naming --host/--port when it cannot listen (no build started).
  int bind();
  /// Serves until stop() (blocks). bind() first.
  void listen();
  /// Stops listening; listen() returns once open requests are answered.
  void stop();
  int port() const { return port_; }
  const std::string& web_dir() const { return web_dir_; }

 private:
  struct Http;  // cpp-httplib's server and the routes (src/studio/http.hpp)
  StudioOptions options_;
  ThreadPool pool_;  ///< shared by every request's planning and sampling (before the jobs: they use it)
  std::vector<std::unique_ptr<Project>> projects_;
  std::map<std::string, std::unique_ptr<ProjectTables>> tables_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<Jobs> jobs_;
  std::unique_ptr<Jobs> scoring_jobs_;
  std::unique_ptr<DesignerService> designer_;
  std::unique_ptr<StudyService> study_;
  std::unique_ptr<Http> http_;
  std::string admin_token_, web_dir_;
  bool admin_token_generated_ = false;
  int port_ = -1;
};

/// `ird studio`: builds the Studio, binds, prints "ird studio: http://HOST:PORT/" as the first
/// line on stdout (flushed) and the admin token on stderr when generated, serves until SIGINT
/// or SIGTERM, then stops gracefully. Returns the exit code. Throws InputError on bad options.
int run_studio(const StudioOptions& options);

}  // namespace ird::studio
