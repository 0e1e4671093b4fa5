// Background jobs (Combine, study scoring): one worker thread runs them in order (inference is
// CPU-bound and uses every core itself), clients poll GET /api/jobs/{id} for progress and the
// result. A finished job's result is kept as compact JSON text, within a memory budget (bytes,
// not a count: a Combine's result is ~0.1-1 MB) and for a limited time.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "ird/core/common.hpp"

namespace ird::studio {

/// What a running job reports: a fraction in [0, 1] and the name of its current stage.
class JobProgress {
 public:
  void set(double fraction, const std::string& stage);
  void set_fraction(double fraction);
  double fraction() const { return fraction_.load(); }
  std::string stage() const;

 private:
  std::atomic<double> fraction_{0};
  mutable std::mutex mutex_;
  std::string stage_ = "queued";
};

/// How long and how much finished jobs are remembered.
struct JobsOptions {
  /// Results kept at most this many bytes in all (their JSON text); the oldest finished job is
  /// forgotten first. 64 MiB: dozens of designers' last Combines at ~1 MB each.
  std::size_t max_result_bytes = std::size_t{64} << 20;
  /// A finished job is forgotten this long after it finished (a client polls within seconds;
  /// the designer keeps what it fetched). 10 minutes.
  std::chrono::seconds keep_for{600};
};

class Jobs {
 public:
  /// A job's work: returns its result, or throws (InputError: its message is the job's error;
  /// anything else: "internal error").
  using Work = std::function<json(JobProgress&)>;

  explicit Jobs(JobsOptions options = {});
  /// Finishes the running job, drops queued ones, joins the worker.
  ~Jobs();
  /// Queues `work` and returns the job's id (random, unguessable). `owner` (e.g. a session
  /// token) may have one job queued or running at a time: a second is refused with HTTP 409,
  /// so no client can fill the queue ahead of everyone else's jobs.
  std::string start(Work work, const std::string& owner = "");
  /// {"state": "queued"|"running", "progress", "stage"}, {"state": "done", "result"} or
  /// {"state": "failed", "error"} as compact JSON text; nullopt when the id is unknown (never
  /// started, or forgotten).
  std::optional<std::string> status_text(const std::string& id) const;
  /// The same, once the job is done or failed, or after `wait_seconds` (>= 0) if it is still
  /// queued or running then: a client long-polls instead of asking every few hundred ms, and
  /// has the result as soon as it exists.
  std::optional<std::string> status_text(const std::string& id, double wait_seconds) const;
  /// The same, parsed; null when the id is unknown.
  json status(const std::string& id) const;
  /// Bytes of the finished results remembered now.
  std::size_t result_bytes() const;
  /// Finished jobs remembered now.
  std::size_t finished_count() const;
  /// Stops accepting jobs and lets the worker finish the current one.
  void shutdown();

 private:
  struct Job {
    std::string id, owner;
    Work work;
    JobProgress progress;
    std::string state = "queued";
    std::string result;  ///< compact JSON text, when done
    std::string error;
    std::chrono::steady_clock::time_point finished;
  };
  void loop();
  void forget_old();  ///< call with mutex_ held
  JobsOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  mutable std::condition_variable finished_cv_;  ///< a job finished, or the queue stops
  std::deque<std::shared_ptr<Job>> queue_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::deque<std::shared_ptr<Job>> finished_;  ///< oldest first
  std::size_t result_bytes_ = 0;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace ird::studio
