#include "ird/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>

namespace ird {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

ThreadPool::ThreadPool(int threads) {
  const int n = resolve_threads(threads);
  for (int t = 0; t < n; ++t)
    workers_.emplace_back([this] {
      for (;;) {
        std::function<void()> task;
        {
          std::unique_lock<std::mutex> lock(mutex_);
          wake_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
          if (tasks_.empty()) return;  // stopping, nothing left
          task = std::move(tasks_.front());
          tasks_.pop_front();
        }
        task();
      }
    });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::submit(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tasks_.push_back(std::move(task));
  }
  wake_.notify_one();
}

namespace {

// One parallel_for's shared state. A helper that starts after the caller has finished (closed)
// leaves at once, so the caller waits only for helpers that are running a body.
struct Loop {
  const std::function<void(int)>* body = nullptr;
  int n = 0;
  std::atomic<int> next{0};
  std::mutex mutex;
  std::condition_variable idle;
  int active = 0;
  bool closed = false;
  std::exception_ptr error;

  void work() {
    for (int i = next++; i < n; i = next++) {
      try {
        (*body)(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next = n;  // stop handing out work
      }
    }
  }
  // A borrowed worker's share: only while the loop is open.
  void help() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (closed) return;
      ++active;
    }
    work();
    std::lock_guard<std::mutex> lock(mutex);
    if (--active == 0) idle.notify_all();
  }
};

}  // namespace

void parallel_for(int n, const Execution& execution, const std::function<void(int)>& body) {
  if (n <= 0) return;
  const int threads = std::max(1, std::min(resolve_threads(execution.threads), n));
  auto loop = std::make_shared<Loop>();
  loop->body = &body;
  loop->n = n;
  if (threads == 1) {
    loop->work();
  } else if (execution.pool) {
    // Borrow up to threads − 1 of the pool's workers; the calling thread works too.
    const int helpers = std::min(threads - 1, execution.pool->size());
    for (int h = 0; h < helpers; ++h) execution.pool->submit([loop] { loop->help(); });
    loop->work();
    std::unique_lock<std::mutex> lock(loop->mutex);
    loop->closed = true;
    loop->idle.wait(lock, [&] { return loop->active == 0; });
  } else {
    std::vector<std::thread> own;
    for (int t = 1; t < threads; ++t) own.emplace_back([&] { loop->work(); });
    loop->work();
    for (auto& t : own) t.join();
  }
  // Take the error out of the loop: a pool worker may drop the last reference to the loop after
  // this returns, and must not be the one to free the exception the caller is handling (its
  // reference count lives in uninstrumented libstdc++, so ThreadSanitizer sees a race there).
  std::exception_ptr error;
  {
    std::lock_guard<std::mutex> lock(loop->mutex);
    std::swap(error, loop->error);
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace ird
