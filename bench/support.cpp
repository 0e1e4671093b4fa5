#include "support.hpp"

#include "ird/inference/posterior.hpp"

namespace ird::bench {

const ExperimentFile& demo() {
  static const ExperimentFile f = read_experiment(IRD_DATA_DIR "/examples/grid/demo.json");
  return f;
}

const World& train5() {
  static const World w = read_world(IRD_DATA_DIR "/examples/grid/train5.json");
  return w;
}

const ProxySamples& proxies() {
  static const ProxySamples p =
      sample_proxies(train5().domain->proxy_space(), kProxies, derive_seed(demo().config.seed, "proxies"));
  return p;
}

const std::vector<ProxyTable>& tables() {
  static const std::vector<ProxyTable> t = build_tables(train5().environments, proxies(), Execution{0, false});
  return t;
}

const std::vector<Observation>& observations() {
  static const std::vector<Observation> o = [] {
    const World& w = train5();
    std::vector<Vector> truth(w.environments.size(), demo().config.truth);
    return observe_proxies(*w.domain, w.environments, truth, DesignMode::kIndependent);
  }();
  return o;
}

const LogLikelihood& loglik() {
  static const LogLikelihood l(tables(), observations(), demo().config.beta);
  return l;
}

const std::vector<Vector>& box_points() {
  static const std::vector<Vector> points = [] {
    Rng rng(12345);
    std::vector<Vector> v;
    for (int i = 0; i < kBoxPoints; ++i) v.push_back(train5().domain->proxy_space().sample(rng));
    return v;
  }();
  return points;
}

}  // namespace ird::bench
