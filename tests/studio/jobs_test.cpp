// The job queue: finished results are bounded by their bytes and expire (issue 15, finding 4:
// each Combine kept ~1 MB and 1000 were remembered, so pressing Combine grew the server by GBs).
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <memory>
#include <thread>

#include "ird/studio/jobs.hpp"

namespace ird::studio {
namespace {

// Waits until job `id` is done; its status.
json wait_done(const Jobs& jobs, const std::string& id) {
  json s;
  for (int i = 0; i < 2000; ++i) {
    s = jobs.status(id);
    if (!s.is_null() && (s["state"] == "done" || s["state"] == "failed")) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return s;
}

// A result of about `bytes` bytes of JSON text.
json big(std::size_t bytes) { return json{{"blob", std::string(bytes, 'x')}}; }

TEST(Jobs, FinishedResultsStayWithinTheMemoryBudgetWhateverTheirNumber) {
  JobsOptions o;
  o.max_result_bytes = 1 << 20;  // 1 MiB
  Jobs jobs(o);
  std::vector<std::string> ids;
  for (int i = 0; i < 40; ++i) {  // 40 results of 100 kB: 4 MB if all were kept
    ids.push_back(jobs.start([](JobProgress&) { return big(100'000); }));
    ASSERT_EQ(wait_done(jobs, ids.back())["state"], "done");
    EXPECT_LE(jobs.result_bytes(), o.max_result_bytes + 100'100) << "after job " << i;
  }
  EXPECT_LE(jobs.result_bytes(), o.max_result_bytes);
  EXPECT_LT(jobs.finished_count(), 40u);
  EXPECT_GE(jobs.finished_count(), 9u);  // as many as fit are kept
  // The oldest were forgotten, the newest is there with its whole result.
  EXPECT_TRUE(jobs.status(ids.front()).is_null());
  EXPECT_EQ(jobs.status(ids.back())["result"]["blob"].get<std::string>().size(), 100'000u);
}

TEST(Jobs, OneResultLargerThanTheBudgetIsStillKeptForItsClient) {
  JobsOptions o;
  o.max_result_bytes = 1000;
  Jobs jobs(o);
  const std::string a = jobs.start([](JobProgress&) { return big(5000); });
  EXPECT_EQ(wait_done(jobs, a)["state"], "done");
  const std::string b = jobs.start([](JobProgress&) { return big(5000); });
  EXPECT_EQ(wait_done(jobs, b)["state"], "done");
  EXPECT_TRUE(jobs.status(a).is_null());  // forgotten for the newer one
  EXPECT_EQ(jobs.finished_count(), 1u);
}

TEST(Jobs, FinishedResultsExpire) {
  JobsOptions o;
  o.keep_for = std::chrono::seconds(1);
  Jobs jobs(o);
  const std::string a = jobs.start([](JobProgress&) { return big(10); });
  ASSERT_EQ(wait_done(jobs, a)["state"], "done");
  std::this_thread::sleep_for(std::chrono::milliseconds(1300));
  EXPECT_TRUE(jobs.status(a).is_null());
  EXPECT_EQ(jobs.result_bytes(), 0u);
}

TEST(Jobs, ResultTextIsCompactJson) {
  Jobs jobs;
  const std::string a = jobs.start([](JobProgress&) { return json{{"a", {1, 2}}, {"b", "c"}}; });
  wait_done(jobs, a);
  EXPECT_EQ(*jobs.status_text(a), R"({"state":"done","result":{"a":[1,2],"b":"c"}})");
  EXPECT_FALSE(jobs.status_text("nope").has_value());
}

// Long-polling (issue 9, the Combine's click to histograms): a status asked with a wait answers
// when the job finishes, not before; with the job still running, after the wait.
TEST(Jobs, AStatusWithAWaitAnswersWhenTheJobFinishes) {
  Jobs jobs;
  std::promise<void> gate;
  std::shared_future<void> open = gate.get_future().share();
  const std::string a = jobs.start([open](JobProgress&) {
    open.wait();
    return json{{"x", 1}};
  });
  for (int i = 0; i < 2000 && jobs.status(a)["state"] != "running"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(jobs.status(a)["state"], "running");
  // Still blocked: a short wait ends with the job running.
  EXPECT_EQ(json::parse(*jobs.status_text(a, 0.05))["state"], "running");
  // A long wait, asked before the job can finish, answers with its result.
  auto asked = std::async(std::launch::async, [&] { return jobs.status_text(a, 60); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  gate.set_value();
  const json s = json::parse(*asked.get());
  EXPECT_EQ(s["state"], "done");
  EXPECT_EQ(s["result"]["x"], 1);
  // Unknown ids answer at once, also with a wait.
  EXPECT_FALSE(jobs.status_text("nope", 60).has_value());
}

// Shutting down wakes a waiting status (the server stops without waiting out every poll).
TEST(Jobs, ShutdownEndsAWait) {
  auto jobs = std::make_unique<Jobs>();
  std::promise<void> gate;
  std::shared_future<void> open = gate.get_future().share();
  const std::string a = jobs->start([open](JobProgress&) {
    open.wait();
    return json{};
  });
  const std::string b = jobs->start([](JobProgress&) { return json{}; });  // queued behind a
  auto asked = std::async(std::launch::async, [&] { return jobs->status_text(b, 60); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::thread stopper([&] { jobs->shutdown(); });
  const json s = json::parse(*asked.get());  // b was dropped by the shutdown: failed
  EXPECT_EQ(s["state"], "failed");
  gate.set_value();
  stopper.join();
}

}  // namespace
}  // namespace ird::studio
