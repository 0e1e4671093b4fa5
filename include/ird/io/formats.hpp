// The small JSON files that pass between CLI steps (and later the studio):
//   weights    {"format": "ird.weights", "weights": {"road": -0.1, ...}}
//   proxies    {"format": "ird.proxies", "mode": "independent", "proxies": {"env": {...}, ...}}
//              {"format": "ird.proxies", "mode": "joint", "proxy": {...}}
//   posterior  {"format": "ird.posterior", "mode", "beta", "features", "mean", "sd",
//               "summary", "chains", "draws": [[...], ...]}
// Weights are objects keyed by feature name, so a file cannot silently permute features.
#pragma once

#include <string>
#include <vector>

#include "ird/inference/metropolis.hpp"
#include "ird/io/json_reader.hpp"
#include "ird/studies/designer.hpp"

namespace ird {

json weights_json(const Vector& w, const std::vector<std::string>& names);
/// Reads a weights file; checks names, finiteness and that the weights lie in `box`.
Vector parse_weights(const json& j, const std::string& where, const std::vector<std::string>& names, const Box& box);

struct ProxySet {
  DesignMode mode = DesignMode::kIndependent;
  std::vector<Vector> proxies;  ///< independent: one per environment, in the world's order
};
json proxies_json(const ProxySet& p, const std::vector<std::string>& env_names, const std::vector<std::string>& names);
/// Checks the environment names against the world's (every one exactly once).
ProxySet parse_proxies(const json& j, const std::string& where, const std::vector<std::string>& env_names,
                       const std::vector<std::string>& names, const Box& box);

std::string mode_name(DesignMode m);
DesignMode parse_mode(const std::string& s, const std::string& where);

struct PosteriorFile {
  DesignMode mode = DesignMode::kIndependent;
  double beta = 0;
  PosteriorSamples posterior;
  json summary;  ///< the sampler's summary as written
};
json posterior_json(const SamplerResult& r, DesignMode mode, double beta, const std::vector<std::string>& names);
PosteriorFile parse_posterior(const json& j, const std::string& where, const std::vector<std::string>& names,
                              const Box& box);
json sampler_summary_json(const SamplerSummary& s, const std::vector<std::string>& names);

}  // namespace ird
