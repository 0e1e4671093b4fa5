#include "ird/studio/jobs.hpp"

#include <algorithm>

#include "ird/studio/server.hpp"

namespace ird::studio {

void JobProgress::set(double fraction, const std::string& stage) {
  std::lock_guard<std::mutex> lock(mutex_);
  stage_ = stage;
  fraction_ = std::clamp(fraction, 0.0, 1.0);
}
void JobProgress::set_fraction(double fraction) { fraction_ = std::clamp(fraction, 0.0, 1.0); }
std::string JobProgress::stage() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stage_;
}

Jobs::Jobs(JobsOptions options) : options_(options), worker_([this] { loop(); }) {}

Jobs::~Jobs() { shutdown(); }

void Jobs::shutdown() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_ && !worker_.joinable()) return;
    stopping_ = true;
    for (auto& job : queue_) {
      job->state = "failed";
      job->error = "the server stopped before the job ran";
    }
    queue_.clear();
  }
  cv_.notify_all();
  finished_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

std::string Jobs::start(Work work, const std::string& owner) {
  auto job = std::make_shared<Job>();
  job->id = new_token();
  job->owner = owner;
  job->work = std::move(work);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) throw HttpError(503, "the server is stopping");
    if (!owner.empty())
      for (const auto& [id, other] : jobs_)
        if (other->owner == owner && (other->state == "queued" || other->state == "running"))
          throw HttpError(409, "a job of this session is still " + other->state + " (job " + id +
                                   "); wait for it (GET /api/jobs/" + id + ")");
    jobs_[job->id] = job;
    queue_.push_back(job);
  }
  cv_.notify_one();
  return job->id;
}

std::optional<std::string> Jobs::status_text(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const_cast<Jobs*>(this)->forget_old();
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return std::nullopt;
  const Job& job = *it->second;
  // The result is spliced in as text: a ~1 MB result is neither parsed nor re-serialised.
  if (job.state == "done") return R"({"state":"done","result":)" + job.result + "}";
  if (job.state == "failed") return json{{"state", "failed"}, {"error", job.error}}.dump();
  return json{{"state", job.state}, {"progress", job.progress.fraction()}, {"stage", job.progress.stage()}}.dump();
}

std::optional<std::string> Jobs::status_text(const std::string& id, double wait_seconds) const {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    auto it = jobs_.find(id);
    if (it != jobs_.end() && wait_seconds > 0) {
      const std::shared_ptr<Job> job = it->second;
      finished_cv_.wait_for(lock, std::chrono::duration<double>(wait_seconds),
                            [&] { return stopping_ || job->state == "done" || job->state == "failed"; });
    }
  }
  return status_text(id);
}

json Jobs::status(const std::string& id) const {
  auto text = status_text(id);
  return text ? json::parse(*text) : json(nullptr);
}

std::size_t Jobs::result_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return result_bytes_;
}

std::size_t Jobs::finished_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return finished_.size();
}

void Jobs::forget_old() {
  const auto now = std::chrono::steady_clock::now();
  // Over budget, the newest result is kept all the same, so the client polling it gets it.
  while (!finished_.empty() && (now - finished_.front()->finished > options_.keep_for ||
                                (result_bytes_ > options_.max_result_bytes && finished_.size() > 1))) {
    result_bytes_ -= finished_.front()->result.size();
    jobs_.erase(finished_.front()->id);
    finished_.pop_front();
  }
}

void Jobs::loop() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping
      job = queue_.front();
      queue_.pop_front();
      job->state = "running";
    }
    std::string result;
    std::string error;
    try {
      result = job->work(job->progress).dump(-1, ' ', false, json::error_handler_t::replace);
    } catch (const InputError& e) {
      error = e.what();
    } catch (const HttpError& e) {
      error = e.what();
    } catch (const std::exception&) {
      error = "internal error";
    }
    std::unique_lock<std::mutex> lock(mutex_);
    job->work = nullptr;
    if (error.empty()) {
      job->state = "done";
      job->result = std::move(result);
    } else {
      job->state = "failed";
      job->error = error;
    }
    job->finished = std::chrono::steady_clock::now();
    result_bytes_ += job->result.size();
    finished_.push_back(job);
    forget_old();
    lock.unlock();
    finished_cv_.notify_all();
  }
}

}  // namespace ird::studio
