// Shared plans on the arm (docs/algorithms.md, "Shared plans"; issue 12 item 2): a table's
// proxies re-planned from the best trajectory another proxy found. Checked on the bundled
// training scenes against the tables of each proxy's own plan.
#include <gtest/gtest.h>

#include "ird/io/world_file.hpp"
#include "ird/tables/proxy_table.hpp"
#include "support/sanitized.hpp"

namespace ird {
namespace {

TEST(SharedPlansArm, EveryProxyKeepsOrRaisesItsObjectiveWhateverTheThreadCount) {
  const World w = read_world(std::string(IRD_DATA_DIR) + "/examples/arm/train3.json");
  const ProxySamples proxies = sample_proxies(w.domain->proxy_space(), test::full_or_sanitized(30, 15), 5);
  const std::vector<ProxyTable> own = plan_tables(w.environments, proxies, {2, false});
  const std::vector<ProxyTable> shared = build_tables(w.environments, proxies, {2, false});
  auto objective = [&](const ProxyTable& t, int p) {
    const int a = t.assignment[p];
    return t.features.row(a).dot(proxies.weights.row(p)) + t.fixed_reward[a];
  };
  int improved = 0, compared = 0;
  double gain = 0;
  for (std::size_t e = 0; e < own.size(); ++e)
    for (int p = 0; p < proxies.size(); ++p) {
      if (own[e].status[own[e].assignment[p]] == PlanStatus::kInfeasible) continue;
      const double before = objective(own[e], p), after = objective(shared[e], p);
      EXPECT_GE(after, before - 1e-9) << w.environments[e]->name() << ", proxy " << p;
      ++compared;
      if (after > before + 1e-3) {
        ++improved;
        gain += after - before;
      }
    }
  EXPECT_GT(compared, 0);
  EXPECT_GT(improved, 0) << "no proxy gained: the test would show nothing";
  std::printf("shared plans: %d of %d proxy plans improved, mean gain %.4f\n", improved, compared,
              improved ? gain / improved : 0.0);
  EXPECT_EQ(tables_npz(proxies, build_tables(w.environments, proxies, {1, false})), tables_npz(proxies, shared));
}

}  // namespace
}  // namespace ird
