"""The GIL is released in long calls: another Python thread runs meanwhile, and plans made from
two Python threads at once equal the serial ones. (Speed is measured by bench/python_threads.py,
never asserted here.)"""
import threading
import time

import numpy as np

import ird
from conftest import SMALL


def test_python_runs_while_the_sampler_runs(world, tables, truth):
    proxies = ird.simulate_designer(world, truth, seed=1, candidates=200)
    started = threading.Event()
    result = {}

    def sample():
        started.set()
        result["post"] = ird.infer(world, tables, proxies, seed=1, threads=1, chains=1, warmup=1000, samples=40000)

    worker = threading.Thread(target=sample)
    worker.start()
    started.wait()
    # With the GIL held through the call, this loop could not run until the call returned.
    ticks = 0
    while worker.is_alive():
        time.sleep(0.001)
        ticks += 1
    worker.join()
    assert result["post"].draws.shape == (40000, 5)
    print(f"{ticks} ticks of this thread while the sampler ran")
    assert ticks >= 10, f"only {ticks} ticks of this thread while the sampler ran"


def test_plans_from_two_threads_equal_serial_plans(world):
    lower, upper = world.domain.proxy_space
    thetas = np.random.default_rng(3).uniform(lower, upper, size=(200, 5))
    serial = [[env.plan(t).features for t in thetas] for env in world]
    parallel = [None] * len(world)

    def plan(i):
        parallel[i] = [world[i].plan(t).features for t in thetas]

    workers = [threading.Thread(target=plan, args=(i,)) for i in range(len(world))]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    for s, p in zip(serial, parallel):
        assert np.array_equal(np.array(s), np.array(p))
