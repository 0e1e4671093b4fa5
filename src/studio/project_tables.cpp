// A project's proxy tables, built (or loaded from the cache) once, on a thread of their own, so
// the studio answers while they are planned; every Combine and study score waits for them.
#include <chrono>
#include <future>
#include <iostream>

#include "ird/studio/server.hpp"
#include "ird/tables/table_cache.hpp"

namespace ird::studio {

void ProjectTables::start(const Project& project, const std::string& cache_dir, bool quiet) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (state_ != State::kNotStarted) return;
  state_ = State::kBuilding;
  auto promise = std::make_shared<std::promise<std::shared_ptr<const std::vector<ProxyTable>>>>();
  future_ = promise->get_future().share();
  thread_ = std::thread([this, &project, cache_dir, quiet, promise, execution = execution_] {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const ProxySamples proxies =
          sample_proxies(project.domain().proxy_space(), project.inference.proxies, project.inference.proxy_seed);
      // On the studio's pool (every core; one thread when the planner is not thread-safe).
      bool hit = false;
      auto tables = std::make_shared<const std::vector<ProxyTable>>(
          cached_tables(project.domain(), project.world.environments, proxies, execution, cache_dir, &hit));
      seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!quiet)
        std::cerr << "ird studio: project " << project.id << ": proxy tables (" << project.inference.proxies
                  << " proxies) " << (hit ? "loaded from the cache" : "built and cached") << " in " << seconds_.load()
                  << " s\n";
      {
        std::lock_guard<std::mutex> l(mutex_);
        state_ = State::kReady;
      }
      promise->set_value(std::move(tables));
    } catch (const std::exception& e) {
      if (!quiet) std::cerr << "ird studio: project " << project.id << ": proxy tables failed: " << e.what() << "\n";
      {
        std::lock_guard<std::mutex> l(mutex_);
        state_ = State::kFailed;
      }
      promise->set_exception(std::make_exception_ptr(InputError(std::string("proxy tables: ") + e.what())));
    }
  });
}

std::shared_ptr<const std::vector<ProxyTable>> ProjectTables::get(const Project& project, const std::string& cache_dir,
                                                                  bool quiet) {
  start(project, cache_dir, quiet);
  std::shared_future<std::shared_ptr<const std::vector<ProxyTable>>> f;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    f = future_;
  }
  return f.get();
}

bool ProjectTables::wait_for(const Project& project, const std::string& cache_dir, bool quiet, double seconds) {
  start(project, cache_dir, quiet);
  std::shared_future<std::shared_ptr<const std::vector<ProxyTable>>> f;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    f = future_;
  }
  return f.wait_for(std::chrono::duration<double>(seconds)) == std::future_status::ready;
}

ProjectTables::State ProjectTables::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

ProjectTables::~ProjectTables() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace ird::studio
