// Deterministic data parallelism: work item i always writes slot i, so results do not depend
// on the thread count or the scheduling. How work runs (threads, progress, a shared pool) is
// one setting, Execution, passed down to every stage that plans or samples.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace ird {

class ThreadPool;

/// How a stage runs; never changes its results.
struct Execution {
  int threads = 0;       ///< threads working at once, the caller's included (0: all cores)
  bool progress = true;  ///< progress lines on stderr (only when stderr is a terminal)
  /// Not a setting: workers to borrow instead of starting threads (a server owns one pool for
  /// all its requests); nullptr: parallel_for starts its own threads.
  ThreadPool* pool = nullptr;

  /// The same, without progress lines.
  Execution quiet() const { return {threads, false, pool}; }
  /// The same, on the calling thread only.
  Execution serial() const { return {1, progress, pool}; }
};

/// A fixed set of worker threads that run submitted tasks in order. parallel_for borrows them
/// (the caller always works too), so nested and concurrent parallel_for calls never wait for a
/// worker: when all are busy the caller does the work itself.
class ThreadPool {
 public:
  /// Starts `threads` workers (0: one per hardware thread).
  explicit ThreadPool(int threads = 0);
  /// Finishes the tasks already submitted, then joins the workers.
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  int size() const { return static_cast<int>(workers_.size()); }
  /// Queues a task; it must not throw (parallel_for's tasks catch everything).
  void submit(std::function<void()> task);

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

/// Number of threads to use: `requested` if positive, else all hardware threads.
int resolve_threads(int requested);

/// Calls body(i) for i in [0, n) on up to `execution.threads` threads (work-stealing by atomic
/// counter; the pool's workers when it has one). The first exception thrown by a body is
/// rethrown after every started body has returned.
void parallel_for(int n, const Execution& execution, const std::function<void(int)>& body);

}  // namespace ird
