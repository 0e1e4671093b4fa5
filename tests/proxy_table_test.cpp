#include "ird/proxy_table.hpp"

#include <gtest/gtest.h>

#include "ird/io/world_file.hpp"

namespace ird {
namespace {

World bundled() { return read_world(std::string(IRD_DATA_DIR) + "/examples/grid/train5.json"); }

TEST(ProxyTables, CommonRandomNumbersAreReproducible) {
  World w = bundled();
  ProxySamples a = sample_proxies(w.domain->proxy_space(), 100, 3), b = sample_proxies(w.domain->proxy_space(), 100, 3);
  EXPECT_TRUE(a.weights == b.weights);
  EXPECT_FALSE(a.weights == sample_proxies(w.domain->proxy_space(), 100, 4).weights);
  for (int m = 0; m < a.size(); ++m) EXPECT_TRUE(w.domain->proxy_space().contains(a.weights.row(m).transpose()));
}

TEST(ProxyTables, DeduplicationKeepsEveryProxysTrajectory) {
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 2000, 8);
  auto tables = build_tables(w.environments, proxies, {2, false});
  ASSERT_EQ(tables.size(), w.environments.size());
  for (std::size_t e = 0; e < tables.size(); ++e) {
    const ProxyTable& t = tables[e];
    int total = 0;
    for (int c : t.counts) total += c;
    EXPECT_EQ(total, proxies.size());
    EXPECT_LT(t.num_distinct(), proxies.size() / 10);  // a few dozen paths from 2000 proxies
    for (int m = 0; m < proxies.size(); m += 37) {
      Plan p = w.environments[e]->plan(proxies.weights.row(m).transpose());
      EXPECT_EQ(p.trajectory->key(), t.trajectories[t.assignment[m]]->key());
      EXPECT_TRUE(p.features == t.features.row(t.assignment[m]).transpose());
    }
  }
}

TEST(ProxyTables, IdenticalForAnyThreadCount) {
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 3000, 2);
  auto one = build_tables(w.environments, proxies, {1, false});
  auto two = build_tables(w.environments, proxies, {2, false});
  EXPECT_EQ(tables_json(proxies, one), tables_json(proxies, two));
}

TEST(ProxyTables, RoundTripAndFingerprintCheck) {
  World w = bundled();
  ProxySamples proxies = sample_proxies(w.domain->proxy_space(), 300, 2);
  auto tables = build_tables(w.environments, proxies, {0, false});
  json j = tables_json(proxies, tables);
  auto [p2, t2] = parse_tables(j, "tables.json", *w.domain, w.environments);
  EXPECT_EQ(tables_json(p2, t2), j);
  // Tables of another world are refused, naming the field.
  EnvironmentSet reversed;
  for (auto it = w.environments.rbegin(); it != w.environments.rend(); ++it)
    reversed.push_back(w.domain->parse_environment((*it)->to_json(), "copy"));
  try {
    parse_tables(j, "tables.json", *w.domain, reversed);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tables.json: tables[0].fingerprint"), std::string::npos) << e.what();
  }
  json bad = j;
  bad["tables"][0]["assignment"][0] = 999999;
  EXPECT_THROW(parse_tables(bad, "tables.json", *w.domain, w.environments), InputError);
  bad = j;
  bad["proxies"][0][0] = 0.5;  // outside the proxy box
  EXPECT_THROW(parse_tables(bad, "tables.json", *w.domain, w.environments), InputError);
}

}  // namespace
}  // namespace ird
