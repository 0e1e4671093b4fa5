"""Inference only, on feature tables you bring: no domain, no planner (docs/python.md).

Each environment's table lists the features φ of the distinct trajectories its proxies lead
to, with how many proxies lead to each; an observation is the features of the trajectory the
designer's proxy produced there. Here a toy problem with 2 features and 3 environments.
"""
import numpy as np

import ird

rng = np.random.default_rng(1)
tables = []
for env in range(3):
    features = rng.uniform(0, 5, size=(20, 2))  # 20 distinct trajectories, 2 features
    counts = rng.integers(1, 50, size=20)  # proxies leading to each
    tables.append(ird.ProxyTable(features, counts=counts, name=f"env-{env}"))
tables = ird.Tables(tables)

# The designer's proxy in each environment led to that table's row 0.
observations = np.array([t.features[0] for t in tables])
post = ird.infer_from_tables(tables, observations, lower=[-1, -1], upper=[1, 1], beta=5.0,
                             seed=3, chains=4, warmup=500, samples=1000)
print(post.status, post.summary["acceptance"])
print("posterior mean", post.mean, "sd", post.sd)
assert post.draws.shape == (4000, 2)
