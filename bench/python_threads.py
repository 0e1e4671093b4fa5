"""Benchmark (not a test): the Python module releases the GIL while it plans, so two Python
threads planning at once finish sooner than the same work in series (docs/benchmarks.md).

    PYTHONPATH=build/python python3 bench/python_threads.py [--repeats 5] [--domain grid|arm]

Each repeat plans the same list of weights twice: once on one thread after the other (series),
once split over two threading.Thread workers (parallel). Prints wall-clock medians, the speed-up
and the CPU time of the process (both modes plan the same thetas, so CPU time is about equal).
Results are the same plans either way (checked).
"""
import argparse
import hashlib
import os
import statistics
import sys
import threading
import time

import numpy as np

import ird


def plan_all(env, thetas, out, offset):
    for i, theta in enumerate(thetas):
        out[offset + i] = env.plan(theta).features


def run(env, thetas, threads):
    out = [None] * len(thetas)
    chunks = np.array_split(np.arange(len(thetas)), threads)
    start, cpu = time.perf_counter(), time.process_time()
    if threads == 1:
        plan_all(env, thetas, out, 0)
    else:
        workers = [threading.Thread(target=plan_all, args=(env, thetas[c[0]:c[-1] + 1], out, c[0])) for c in chunks]
        for w in workers:
            w.start()
        for w in workers:
            w.join()
    return time.perf_counter() - start, time.process_time() - cpu, np.array(out)


def reference(repeats):
    """The same series/parallel comparison on hashlib.sha256 of 8 MB blocks, which releases the
    GIL: what two threads can gain on this machine at this moment (a loaded machine gains less)."""
    data = b"x" * (8 << 20)

    def work(n):
        for _ in range(n):
            hashlib.sha256(data).digest()

    series, parallel = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        work(8)
        series.append(time.perf_counter() - start)
        workers = [threading.Thread(target=work, args=(4,)) for _ in range(2)]
        start = time.perf_counter()
        for w in workers:
            w.start()
        for w in workers:
            w.join()
        parallel.append(time.perf_counter() - start)
    return statistics.median(series) / statistics.median(parallel)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--domain", choices=["grid", "arm"], default="grid")
    p.add_argument("--plans", type=int, default=0, help="plans per repeat (default: 1000 grid (100 x 100 cells), 16 arm)")
    a = p.parse_args()
    here = os.path.dirname(os.path.abspath(__file__))
    if a.domain == "grid":
        env = ird.GridDomain(random={"rows": 100, "cols": 100}).random_environments(1, seed=1)[0]
        n = a.plans or 1000
    else:
        env = ird.load_world(os.path.join(here, "..", "examples", "arm", "train3.json"))[0]
        n = a.plans or 16
    lower, upper = env.domain.proxy_space
    thetas = np.random.default_rng(1).uniform(lower, upper, size=(n, len(lower)))
    series, parallel, cpu_s, cpu_p = [], [], [], []
    for _ in range(a.repeats):
        t1, c1, r1 = run(env, thetas, 1)
        t2, c2, r2 = run(env, thetas, 2)
        assert np.array_equal(r1, r2), "plans differ between series and parallel"
        series.append(t1), parallel.append(t2), cpu_s.append(c1), cpu_p.append(c2)
    ms, mp = statistics.median(series), statistics.median(parallel)
    print(f"{a.domain}: {n} plans per repeat, {a.repeats} repeats, {os.cpu_count()} CPUs, "
          f"load {os.getloadavg()[0]:.2f}")
    print(f"series   (1 thread):  median {ms * 1e3:9.1f} ms wall, {statistics.median(cpu_s) * 1e3:9.1f} ms CPU")
    print(f"parallel (2 threads): median {mp * 1e3:9.1f} ms wall, {statistics.median(cpu_p) * 1e3:9.1f} ms CPU")
    print(f"speed-up {ms / mp:.2f}x (2.00x would be perfect; 1.00x: the GIL serialises planning)")
    print(f"reference: hashlib.sha256 (releases the GIL) speed-up {reference(a.repeats):.2f}x on this machine now")
    return 0


if __name__ == "__main__":
    sys.exit(main())
