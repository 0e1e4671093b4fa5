// Simulated study participants for the load test (studio_load_bench.cpp) and its CTest
// smoke run: each is a thread with its own HTTP client that goes through the participant
// protocol like a person would, with short think times: start, then per condition move
// sliders, Run, look, repeat, submit; then the questionnaire; then the next link.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ird/core/common.hpp"

namespace ird::studio {

struct LoadOptions {
  std::string host = "127.0.0.1";
  int port = 0;
  int participants = 50;       ///< concurrent simulated participants (threads)
  double seconds = 10;         ///< the load phase's bound; a participant stops mid-study at it
  int runs_per_condition = 6;  ///< Runs before submitting a condition
  int sliders_per_run = 3;     ///< slider events before each Run (1..this, uniformly)
  double think_min = 0.02;     ///< seconds between actions, uniform in [min, max]
  double think_max = 0.1;
  double ramp_seconds = 1;  ///< participant i starts after i/participants × this (within seconds)
  std::uint64_t seed = 1;
};

/// What the simulated participants did and saw (client side).
struct LoadReport {
  long requests = 0;
  long errors = 0;                         ///< transport failures and replies other than 2xx
  std::vector<std::string> error_samples;  ///< the first few errors, for messages
  long runs = 0;                           ///< Runs answered 200
  long submits = 0, studies_completed = 0;
  double wall_seconds = 0;
  std::vector<double> run_client_seconds;                                ///< round trip of each answered Run
  std::vector<double> run_client_seconds_one, run_client_seconds_joint;  ///< the same, by kind
  /// Per participant token: slider events acknowledged with {"ok": true}.
  std::map<std::string, long> acknowledged_events;
};

/// Runs `options.participants` simulated participants over the links (tokens) of a study,
/// each taking the next unused token when it finishes one; stops at options.seconds (or when
/// the tokens run out). `features`, `environments`, `lo`, `hi`: the project's, for slider
/// values. Thread-safe against a server in the same process.
LoadReport run_load(const LoadOptions& options, const std::vector<std::string>& tokens,
                    const std::vector<std::string>& features, const std::vector<std::string>& environments,
                    const Vector& lo, const Vector& hi);

/// The q-quantile (0..1, linear interpolation) of values; NaN when empty.
double quantile(std::vector<double> values, double q);

}  // namespace ird::studio
