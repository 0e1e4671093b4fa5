// Shared inputs of the benchmarks, built once on first use (outside any timed region).
#pragma once

#include <vector>

#include "ird/inference/likelihood.hpp"
#include "ird/studies/experiment.hpp"
#include "ird/tables/proxy_table.hpp"

namespace ird::bench {

/// Proxies per environment in the table and likelihood benchmarks (the demo's M).
inline constexpr int kProxies = 10000;

/// The bundled experiment (examples/grid/demo.json) with its training world train5.json.
const ExperimentFile& demo();
/// The training world examples/grid/train5.json (5 environments).
const World& train5();
/// kProxies proxies drawn with the seed the demo derives for its tables.
const ProxySamples& proxies();
/// Tables of train5 over proxies() (built once, progress off).
const std::vector<ProxyTable>& tables();
/// Independent-design observations: the demo's true weights planned in each environment.
const std::vector<Observation>& observations();
/// The likelihood over tables() and observations() with the demo's β.
const LogLikelihood& loglik();
/// kBoxPoints points of the proxy box (fixed seed), cycled by the benchmarks so no single θ
/// (and its branch pattern) is measured alone.
inline constexpr int kBoxPoints = 1024;
const std::vector<Vector>& box_points();

}  // namespace ird::bench
