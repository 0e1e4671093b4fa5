"""Proxy tables and inference: views without copies, the file format, the CLI's numbers."""
import os

import numpy as np
import pytest

import ird
from conftest import SMALL, TRUTH, read_json, run_cli, write_json


def test_tables_shapes_dtypes_and_views(world, tables):
    assert len(tables) == len(world)
    p = tables.proxies
    assert p.dtype == np.float64 and p.shape == (300, 5) and p.flags["C_CONTIGUOUS"]
    assert not p.flags["WRITEABLE"] and not p.flags["OWNDATA"]  # a view of the library's matrix
    assert p.base is not None
    lower, upper = world.domain.proxy_space
    assert np.all(p >= lower) and np.all(p <= upper)
    for t, env in zip(tables, world):
        assert t.environment == env.name and t.fingerprint == env.fingerprint()
        assert t.features.shape == (t.num_distinct, 5) and t.features.dtype == np.float64
        assert not t.features.flags["OWNDATA"]
        assert t.counts.dtype == np.int32 and t.counts.sum() == 300
        assert t.assignment.shape == (300,) and t.assignment.max() < t.num_distinct
        assert np.array_equal(np.bincount(t.assignment, minlength=t.num_distinct), t.counts)
        assert len(t.status) == t.num_distinct and set(t.status) == {"optimal"}
        assert t.plan_counts["optimal"] == 300
    # A view keeps its tables alive after the Python objects are gone.
    view = ird.build_tables(world[:1] if isinstance(world, list) else [world[0]], proxies=10, seed=1)[0].features
    import gc

    gc.collect()
    assert view.shape[1] == 5 and np.isfinite(view).all()


def test_tables_do_not_depend_on_threads(world):
    a = ird.build_tables(world, proxies=100, seed=5, threads=1)
    b = ird.build_tables(world, proxies=100, seed=5, threads=2)
    assert a.to_json() == b.to_json()
    c = ird.build_tables(world, proxies=100, seed=6, threads=2)
    assert not np.array_equal(a.proxies, c.proxies)


def test_tables_equal_cli_tables_and_round_trip(world, train_path, tmp_path):
    mine = ird.build_tables(world, proxies=200, seed=4)
    out = str(tmp_path / "cli-tables.json")
    run_cli("tables", "-w", train_path, "-m", "200", "--seed", "4", "-o", out)
    assert mine.to_json() == read_json(out)
    saved = str(tmp_path / "py-tables.json")
    mine.save(saved)
    loaded = ird.load_tables(saved, world)
    assert np.array_equal(loaded.proxies, mine.proxies) and loaded.seed == 4
    for a, b in zip(loaded, mine):
        assert np.array_equal(a.features, b.features) and np.array_equal(a.counts, b.counts)


def test_given_proxies(world):
    proxies = np.full((3, 5), -0.5)
    proxies[1, 0] = -0.9
    t = ird.build_tables(world, proxies=proxies, seed=0)
    assert np.array_equal(t.proxies, proxies) and t[0].num_proxies == 3
    with pytest.raises(ValueError, match=r"proxies\[0\]"):
        ird.build_tables(world, proxies=np.zeros((2, 5)))
    with pytest.raises(ValueError, match=r"\(M, 5\)"):
        ird.build_tables(world, proxies=np.full((2, 3), -0.5))


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(proxies=0), "build_tables: proxies: expected an integer in [1, 10000000]"),
        (dict(proxies=5, seed=-1), "build_tables: seed: expected an integer in [0, 18446744073709551615], got -1"),
        (dict(proxies=5, threads=-2), "build_tables: threads: expected an integer >= 0"),
        (dict(proxies="many"), "build_tables: proxies: expected an array of numbers"),
    ],
)
def test_build_tables_bad_input(world, kwargs, message):
    with pytest.raises(ValueError) as e:
        ird.build_tables(world, **kwargs)
    assert message in str(e.value)


def test_load_tables_of_other_environments_is_refused(world, tables, tmp_path):
    path = str(tmp_path / "t.json")
    tables.save(path)
    other = ird.GridDomain().random_environments(5, seed=1)
    with pytest.raises(ValueError, match="t.json"):
        ird.load_tables(path, other)


def design_file(tmp_path, world, proxies, mode):
    names = world.domain.feature_names
    if mode == "joint":
        doc = {"format": "ird.proxies", "mode": "joint", "proxy": dict(zip(names, map(float, proxies)))}
    else:
        doc = {
            "format": "ird.proxies",
            "mode": "independent",
            "proxies": {e.name: dict(zip(names, map(float, p))) for e, p in zip(world, proxies)},
        }
    return write_json(tmp_path / f"proxies-{mode}.json", doc)


@pytest.mark.parametrize("mode", ["independent", "joint"])
def test_infer_equals_cli_infer(world, train_path, truth, tmp_path, mode):
    """Same tables, proxies and seed: the CLI's posterior file has exactly the module's draws."""
    proxies = ird.simulate_designer(world, truth, mode, seed=3, candidates=300)
    assert proxies.shape == ((5, 5) if mode == "independent" else (5,))
    tables = ird.build_tables(world, proxies=300, seed=9)
    tables_path = str(tmp_path / "tables.json")
    tables.save(tables_path)
    post = ird.infer(world, tables, proxies, seed=11, threads=2, **SMALL)
    out = str(tmp_path / "post.json")
    flags = [f"--{k}={v}" for k, v in SMALL.items()]
    run_cli("infer", "-w", train_path, "-d", design_file(tmp_path, world, proxies, mode), "--tables", tables_path,
            "--seed", "11", *flags, "-o", out)
    cli = read_json(out)
    assert post.mode == cli["mode"] == mode
    draws = post.draws
    assert draws.dtype == np.float64 and draws.shape == (2 * 300, 5) and not draws.flags["OWNDATA"]
    assert np.array_equal(draws, np.array(cli["draws"]))
    assert post.summary["acceptance"] == cli["summary"]["acceptance"]
    assert post.summary["rhat"] == cli["summary"]["rhat"]
    assert post.summary["seed"] == 11 and post.status == cli["summary"]["status"]
    # Loaded back from the CLI's file: the same draws.
    loaded = ird.load_posterior(out, world.domain)
    assert np.array_equal(loaded.draws, draws) and loaded.mode == mode


def test_infer_same_draws_for_any_thread_count_and_seed_changes_them(world, tables, truth):
    proxies = ird.simulate_designer(world, truth, seed=1, candidates=200)
    a = ird.infer(world, tables, proxies, seed=2, threads=1, **SMALL)
    b = ird.infer(world, tables, proxies, seed=2, threads=2, **SMALL)
    c = ird.infer(world, tables, proxies, seed=3, threads=2, **SMALL)
    assert np.array_equal(a.draws, b.draws)
    assert not np.array_equal(a.draws, c.draws)
    assert a.mean.shape == (5,) and a.sd.shape == (5,)
    assert set(a.summary) >= {"status", "message", "seed", "acceptance", "rhat", "ess"}


def test_designer_equals_cli_design(world, train_path, truth, tmp_path):
    mine = ird.simulate_designer(world, truth, "independent", seed=5, candidates=500, beta=10)
    weights = write_json(tmp_path / "t.json", {"format": "ird.weights", "weights": TRUTH})
    out = str(tmp_path / "p.json")
    run_cli("design", "-w", train_path, "--truth", weights, "--seed", "5", "--candidates", "500", "--beta", "10",
            "-o", out)
    cli = read_json(out)["proxies"]
    names = world.domain.feature_names
    assert np.array_equal(mine, np.array([[cli[e.name][n] for n in names] for e in world]))
    proxies, mode = ird.load_proxies(out, world)
    assert mode == "independent" and np.array_equal(proxies, mine)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(chains=0), "infer: chains: expected an integer in [1, 1024], got 0"),
        (dict(chains=2000), "infer: chains: expected an integer in [1, 1024], got 2000"),
        (dict(samples=3), "infer: samples: expected an integer in [4, 100000000], got 3"),
        (dict(max_rhat=0.5), "infer: max_rhat: expected a number >= 1, got 0.5"),
        (dict(chains="4"), "infer: chains: expected an integer in [1, 1024], got \"4\""),
        (dict(chains=True), "infer: chains: expected an integer in [1, 1024], got true"),
        (dict(chain=4), "infer: chain: unknown field"),
        (dict(beta=0), "infer: beta: expected a finite number > 0, got 0"),
        (dict(mode="both"), "infer: mode"),
        (dict(joint_normaliser="sum"), "infer: joint_normaliser"),
        (dict(seed=-1), "infer: seed: expected an integer in [0, 18446744073709551615], got -1"),
        (dict(prior={"kind": "laplace"}), "infer: prior"),
    ],
)
def test_infer_bad_settings_are_value_errors(world, tables, truth, kwargs, message):
    proxies = np.tile(truth, (5, 1))
    with pytest.raises(ValueError) as e:
        ird.infer(world, tables, proxies, **{**SMALL, **kwargs})
    assert message in str(e.value)


def test_infer_messages_are_the_cli_messages(world, train_path, tables, truth, tmp_path):
    """The words after the flag or keyword are the same: the one reader writes both."""
    import subprocess

    from conftest import CLI

    p = design_file(tmp_path, world, np.tile(truth, (5, 1)), "independent")
    r = subprocess.run([CLI, "infer", "-w", train_path, "-d", p, "--chains", "2000"], capture_output=True, text=True)
    assert r.returncode == 2
    with pytest.raises(ValueError) as e:
        ird.infer(world, tables, np.tile(truth, (5, 1)), chains=2000)
    assert str(e.value).replace("infer: chains", "--chains") in r.stderr, (str(e.value), r.stderr)


def test_infer_bad_proxies(world, tables, truth):
    with pytest.raises(ValueError, match="independent design expects 5 proxies, got 2"):
        ird.infer(world, tables, np.tile(truth, (2, 1)), **SMALL)
    with pytest.raises(ValueError, match=r"proxies\[0\]"):
        ird.infer(world, tables, np.zeros(5), **SMALL)
    other = ird.build_tables(world, proxies=20, seed=1)
    with pytest.raises(ValueError, match="tables: expected 5 tables"):
        ird.infer(world, ird.Tables([other[0]]), np.tile(truth, (5, 1)), **SMALL)


def test_gaussian_prior_as_arrays_equals_named(world, tables, truth):
    proxies = np.tile(truth, (5, 1))
    named = {"kind": "gaussian", "mean": TRUTH, "sd": {n: 0.3 for n in TRUTH}}
    arrays = {"kind": "gaussian", "mean": truth, "sd": np.full(5, 0.3)}
    a = ird.infer(world, tables, proxies, prior=named, **SMALL)
    b = ird.infer(world, tables, proxies, prior=arrays, **SMALL)
    u = ird.infer(world, tables, proxies, **SMALL)
    assert np.array_equal(a.draws, b.draws) and not np.array_equal(a.draws, u.draws)


def test_infer_from_tables_equals_infer(world, tables, truth):
    """Bring-your-own tables: the same features as arrays give the same draws as infer."""
    proxies = ird.simulate_designer(world, truth, seed=4, candidates=200)
    own = ird.Tables([ird.ProxyTable(t.features, counts=t.counts) for t in tables])
    observations = np.array([env.plan(p).features for env, p in zip(world, proxies)])
    lower, upper = world.domain.proxy_space
    a = ird.infer_from_tables(own, observations, lower=lower, upper=upper, seed=8, **SMALL)
    b = ird.infer(world, tables, proxies, seed=8, **SMALL)
    assert np.array_equal(a.draws, b.draws)


def test_proxy_table_from_arrays_bad_input():
    with pytest.raises(ValueError, match=r"counts: expected 2 entries"):
        ird.ProxyTable(np.zeros((2, 3)), counts=[1])
    with pytest.raises(ValueError, match=r"counts\[1\]: expected an integer >= 1"):
        ird.ProxyTable(np.zeros((2, 3)), counts=[1, 0])
    with pytest.raises(ValueError, match=r"assignment\[1\]: expected a row in \[0, 1\]"):
        ird.ProxyTable(np.zeros((2, 3)), assignment=[0, 2])
    with pytest.raises(ValueError, match="row 1 has no proxy"):
        ird.ProxyTable(np.zeros((2, 3)), assignment=[0, 0])
    t = ird.ProxyTable(np.eye(2), assignment=[1, 0, 1])
    assert list(t.counts) == [1, 2] and t.num_proxies == 3
    with pytest.raises(ValueError, match="no trajectories"):
        ird.Tables([t]).save("never-written.json")
    assert not os.path.exists("never-written.json")
