#include "studio_load.hpp"

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <thread>

namespace ird::studio {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

namespace {

using Clock = std::chrono::steady_clock;

// One simulated participant's thread: its client, generator and tallies.
class Simulant {
 public:
  Simulant(const LoadOptions& o, std::uint64_t seed, const std::vector<std::string>& features,
           const std::vector<std::string>& environments, const Vector& lo, const Vector& hi, Clock::time_point end)
      : o_(o),
        rng_(seed),
        features_(features),
        environments_(environments),
        lo_(lo),
        hi_(hi),
        end_(end),
        client_(o.host, o.port) {
    client_.set_keep_alive(true);
    client_.set_tcp_nodelay(true);  // else Nagle + delayed ACKs add ~40 ms to a request sent in two writes
    client_.set_connection_timeout(5);
    client_.set_read_timeout(60);
    client_.set_write_timeout(10);
  }

  // Goes through one link's study; false once the time is up.
  bool study(const std::string& token) {
    token_ = token;
    const std::string base = "/api/study/" + token;
    json state;
    if (!post(base + "/start", json::object(), &state)) return false;
    for (int k = 0; k < 2; ++k) {
      const std::string condition = state.value("current", "");
      const bool joint = condition == "joint";
      Vector w = (lo_ + hi_) / 2;
      std::vector<Vector> per_env(environments_.size(), w);
      for (int run = 0; run < o_.runs_per_condition; ++run) {
        const int env = static_cast<int>(rng_() % environments_.size());
        Vector& x = joint ? w : per_env[static_cast<std::size_t>(env)];
        const int moves = 1 + static_cast<int>(rng_() % static_cast<unsigned>(std::max(1, o_.sliders_per_run)));
        for (int s = 0; s < moves; ++s) {
          const int f = static_cast<int>(rng_() % features_.size());
          std::uniform_real_distribution<double> value(lo_[f], hi_[f]);
          x[f] = value(rng_);
          json ev = {{"type", "slider"},
                     {"environment", joint ? json(nullptr) : json(environments_[static_cast<std::size_t>(env)])},
                     {"feature", features_[static_cast<std::size_t>(f)]},
                     {"value", x[f]}};
          json ack;
          if (!post(base + "/events", ev, &ack)) return false;
          if (ack.value("ok", false)) ++report.acknowledged_events[token];
          if (!think()) return false;
        }
        json body = {{"environment", joint ? json(nullptr) : json(environments_[static_cast<std::size_t>(env)])}};
        const auto t0 = Clock::now();
        json plans;
        if (!post(base + "/run", body, &plans)) return false;
        const double took = std::chrono::duration<double>(Clock::now() - t0).count();
        report.run_client_seconds.push_back(took);
        (joint ? report.run_client_seconds_joint : report.run_client_seconds_one).push_back(took);
        ++report.runs;
        if (!think()) return false;
      }
      json submit = {{"condition", condition}};
      if (joint) {
        submit["proxy"] = weights(w);
      } else {
        json px = json::object();
        for (std::size_t e = 0; e < environments_.size(); ++e) px[environments_[e]] = weights(per_env[e]);
        submit["proxies"] = px;
      }
      if (!post(base + "/submit", submit, &state)) return false;
      ++report.submits;
    }
    json answers = json::object();
    for (const auto& c : state["conditions"]) {
      json q = json::object();
      for (int i = 1; i <= 6; ++i) q["q" + std::to_string(i)] = 1 + static_cast<int>(rng_() % 7);
      answers[c.get<std::string>()] = q;
    }
    if (!post(base + "/questionnaire", {{"answers", answers}}, &state)) return false;
    ++report.studies_completed;
    return Clock::now() < end_;
  }

  LoadReport report;

 private:
  json weights(const Vector& w) const {
    json j = json::object();
    for (std::size_t f = 0; f < features_.size(); ++f) j[features_[f]] = w[static_cast<Eigen::Index>(f)];
    return j;
  }

  // Sleeps a think time; false once the time is up.
  bool think() {
    std::uniform_real_distribution<double> t(o_.think_min, o_.think_max);
    std::this_thread::sleep_for(std::chrono::duration<double>(t(rng_)));
    return Clock::now() < end_;
  }

  bool post(const std::string& path, const json& body, json* reply) {
    ++report.requests;
    auto res = client_.Post(path.c_str(), body.dump(), "application/json");
    if (!res) {
      fail(path + ": " + httplib::to_string(res.error()) + " (request " + std::to_string(report.requests) +
           " of this participant)");
      return false;
    }
    if (res->status < 200 || res->status >= 300) {
      fail(path + ": HTTP " + std::to_string(res->status) + " " + res->body);
      return false;
    }
    try {
      *reply = json::parse(res->body);
    } catch (const std::exception&) {
      fail(path + ": reply is not JSON");
      return false;
    }
    return true;
  }

  void fail(const std::string& what) {
    ++report.errors;
    if (report.error_samples.size() < 5) report.error_samples.push_back(what);
  }

  const LoadOptions& o_;
  Rng rng_;
  const std::vector<std::string>& features_;
  const std::vector<std::string>& environments_;
  Vector lo_, hi_;
  Clock::time_point end_;
  httplib::Client client_;
  std::string token_;
};

}  // namespace

LoadReport run_load(const LoadOptions& o, const std::vector<std::string>& tokens,
                    const std::vector<std::string>& features, const std::vector<std::string>& environments,
                    const Vector& lo, const Vector& hi) {
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  std::atomic<std::size_t> next{0};
  std::vector<LoadReport> reports(static_cast<std::size_t>(o.participants));
  std::vector<std::thread> threads;
  for (int i = 0; i < o.participants; ++i) {
    threads.emplace_back([&, i] {
      Simulant sim(o, derive_seed(o.seed, "participant", static_cast<std::uint64_t>(i)), features, environments, lo, hi,
                   end);
      // Participants arrive spread over ramp_seconds, as people opening links do (and since
      // cpp-httplib listens with a backlog of 5, 50 connections in the same millisecond can
      // overflow the accept queue).
      std::this_thread::sleep_for(std::chrono::duration<double>(o.ramp_seconds * i / std::max(1, o.participants)));
      while (Clock::now() < end) {
        const std::size_t t = next++;
        if (t >= tokens.size()) break;
        if (!sim.study(tokens[t])) break;
      }
      reports[static_cast<std::size_t>(i)] = std::move(sim.report);
    });
  }
  for (auto& t : threads) t.join();
  LoadReport all;
  for (auto& r : reports) {
    all.requests += r.requests;
    all.errors += r.errors;
    for (auto& e : r.error_samples)
      if (all.error_samples.size() < 5) all.error_samples.push_back(e);
    all.runs += r.runs;
    all.submits += r.submits;
    all.studies_completed += r.studies_completed;
    all.run_client_seconds.insert(all.run_client_seconds.end(), r.run_client_seconds.begin(),
                                  r.run_client_seconds.end());
    all.run_client_seconds_one.insert(all.run_client_seconds_one.end(), r.run_client_seconds_one.begin(),
                                      r.run_client_seconds_one.end());
    all.run_client_seconds_joint.insert(all.run_client_seconds_joint.end(), r.run_client_seconds_joint.begin(),
                                        r.run_client_seconds_joint.end());
    for (auto& [token, n] : r.acknowledged_events) all.acknowledged_events[token] += n;
  }
  all.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return all;
}

}  // namespace ird::studio
