"""The paper's grid pipeline end to end from Python: world -> tables -> simulated designer ->
independent and joint inference -> regret on test environments (docs/python.md).

Run from a build tree with PYTHONPATH=build/python, or after `cmake --install --prefix P` with
PYTHONPATH=P/lib/python3/dist-packages.
"""
import os

import numpy as np

import ird

here = os.path.dirname(os.path.abspath(__file__))
world = ird.load_world(os.path.join(here, "..", "grid", "train5.json"))  # 5 training environments
names = world.domain.feature_names
truth = np.array([-0.1, -0.35, -0.5, -0.7, -0.95])  # the true weights θ*, one per terrain

tables = ird.build_tables(world, proxies=2000, seed=1)  # Monte Carlo sample behind Ẑ(θ)
independent = ird.simulate_designer(world, truth, "independent", seed=1)  # one proxy per environment
joint = ird.simulate_designer(world, truth, "joint", seed=1, joint_beta=4)  # one for all, harder

sampler = dict(chains=4, warmup=1000, samples=1000)
post_ind = ird.infer(world, tables, independent, seed=1, **sampler)
post_joint = ird.infer(world, tables, joint, seed=1, **sampler)
print("independent:", post_ind.status, "R-hat", max(post_ind.summary["rhat"].values()))
print("posterior mean:", dict(zip(names, post_ind.mean.round(3))))

tests = world.domain.random_environments(50, seed=2, prefix="test-")
r = ird.regret(tests, truth, {"nominal joint": joint, "independent": post_ind, "augmented joint": post_joint})
for policy, mean, sd in zip(r["policies"], r["mean"], r["sd"]):
    print(f"{policy:28s} regret {mean:.4f} ± {sd:.4f}")
assert r["regret"].shape == (50, 5) and np.all(r["regret"] >= 0)
