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

Jobs::Jobs(std::size_t keep) : keep_(keep), worker_([this] { loop(); }) {}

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

json Jobs::status(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = jobs_.find(id);
  if (it == jobs_.end()) return nullptr;
  const Job& job = *it->second;
  if (job.state == "done") return {{"state", "done"}, {"result", job.result}};
  if (job.state == "failed") return {{"state", "failed"}, {"error", job.error}};
  return {{"state", job.state}, {"progress", job.progress.fraction()}, {"stage", job.progress.stage()}};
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
    json result;
    std::string error;
    try {
      result = job->work(job->progress);
    } catch (const InputError& e) {
      error = e.what();
    } catch (const HttpError& e) {
      error = e.what();
    } catch (const std::exception&) {
      error = "internal error";
    }
    std::lock_guard<std::mutex> lock(mutex_);
    job->work = nullptr;
    if (error.empty()) {
      job->state = "done";
      job->result = std::move(result);
    } else {
      job->state = "failed";
      job->error = error;
    }
    // Forget the oldest finished jobs beyond `keep_`.
    finished_.push_back(job->id);
    while (finished_.size() > keep_) {
      jobs_.erase(finished_.front());
      finished_.pop_front();
    }
  }
}

}  // namespace ird::studio
