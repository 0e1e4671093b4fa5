"""Domains, worlds, environments and plans: shapes, dtypes, bad input, equality with the CLI."""
import json
import os

import numpy as np
import pytest

import ird
from conftest import TRUTH, SOURCE, read_json, run_cli, write_json


def test_module_has_version_and_docstrings():
    assert ird.__version__.count(".") == 2
    for name in ["load_world", "build_tables", "infer", "regret", "GridDomain", "simulate_designer"]:
        assert getattr(ird, name).__doc__, name
    # Keyword docs come from the field lists: every SamplerOptions field is named in infer's doc.
    for f in ird.settings_fields()["SamplerOptions"]:
        assert f["name"] + ": " in ird.infer.__doc__, f["name"]


def test_load_world(world):
    assert len(world) == 5
    assert world.domain.kind == "grid"
    assert world.domain.feature_names == list(TRUTH)
    assert [e.name for e in world] == world.names
    assert world[-1].name == world.names[4]
    with pytest.raises(IndexError):
        world[5]
    lower, upper = world.domain.proxy_space
    assert lower.dtype == np.float64 and lower.shape == (5,)
    assert np.all(upper > lower)


def test_world_round_trips_through_json(world, tmp_path):
    path = str(tmp_path / "w.json")
    world.save(path)
    again = ird.load_world(path)
    assert again.to_json() == world.to_json()
    assert ird.world_from_json(world.to_json()).to_json() == world.to_json()


def test_plan_shapes_and_cli_equality(world, truth, tmp_path):
    plans = [env.plan(truth) for env in world]
    weights = write_json(tmp_path / "t.json", {"format": "ird.weights", "weights": TRUTH})
    out = str(tmp_path / "plans.json")
    run_cli("plan", "-w", os.path.join(SOURCE, "examples/grid/train5.json"), "--weights", weights, "-o", out)
    cli = read_json(out)["plans"]
    assert len(cli) == len(plans)
    for p, c in zip(plans, cli):
        assert p.features.dtype == np.float64 and p.features.shape == (5,)
        assert p.status == c["status"] == "optimal"
        assert p.feasible and p.message == ""
        assert list(p.features) == [c["features"][n] for n in TRUTH]
        assert p.reward(truth) == pytest.approx(c["reward"], rel=0, abs=1e-12)
        path = p.trajectory.path
        assert path.dtype == np.int32 and path.shape[1] == 2
        assert p.trajectory.to_json() == c["trajectory"]
        assert p.trajectory.kind == "grid" and p.trajectory.waypoints is None


def test_plan_bad_theta_is_value_error(world):
    with pytest.raises(ValueError, match="outside the proxy space|expected 5"):
        world[0].plan(np.zeros(5))
    with pytest.raises(ValueError):
        world[0].plan(np.full(3, -0.5))


def test_random_environments_equal_cli_generate(tmp_path):
    d = ird.GridDomain()
    mine = d.random_environments(4, seed=7)
    out = str(tmp_path / "gen.json")
    run_cli("generate", "-n", "4", "--seed", "7", "-o", out)
    assert mine.to_json() == read_json(out)
    assert d.random_environments(4, seed=8).to_json() != mine.to_json()
    tests = d.random_environments(2, seed=7, prefix="test-")
    assert tests.names == ["test-1", "test-2"]


def test_grid_domain_keywords_are_the_json_fields():
    d = ird.GridDomain(weight_min=-2.0, random={"rows": 6, "cols": 7})
    spec = d.to_json()
    assert spec["weight_min"] == -2.0 and spec["random"]["rows"] == 6 and spec["random"]["cols"] == 7
    env = d.random_environments(1, seed=1)[0]
    assert env.to_json()["rows"] if "rows" in env.to_json() else True
    # Defaults are GridSpec's: the field lists' defaults.
    defaults = {f["name"]: f["default"] for f in ird.settings_fields()["GridSpec"]}
    base = ird.GridDomain().to_json()
    assert base["weight_max"] == defaults["weight_max"]
    assert base["random"]["patches"] == defaults["random.patches"]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(weight_max=0.5), "weight_max: expected a number < 0, got 0.5"),
        (dict(random={"rows": 1}), "random.rows: expected an integer in [2, 200], got 1"),
        (dict(random={"rows": 2.5}), "random.rows: expected an integer in [2, 200], got 2.5"),
        (dict(colour="red"), "colour"),
        (dict(kind="arm"), "kind"),
    ],
)
def test_grid_domain_bad_keywords_are_value_errors(kwargs, message):
    with pytest.raises(ValueError) as e:
        ird.GridDomain(**kwargs)
    assert message in str(e.value)
    assert "GridDomain" in str(e.value)


def test_grid_domain_message_is_the_cli_message(tmp_path):
    """The same bad value in a spec file given to the CLI prints the same words."""
    spec = write_json(tmp_path / "spec.json", {"kind": "grid", "random": {"rows": 1}})
    import subprocess

    from conftest import CLI

    r = subprocess.run([CLI, "generate", "--spec", spec, "-n", "1"], capture_output=True, text=True)
    assert r.returncode == 2
    with pytest.raises(ValueError) as e:
        ird.GridDomain(random={"rows": 1})
    tail = str(e.value).split(": ", 1)[1]  # after "GridDomain: "
    assert tail in r.stderr, (tail, r.stderr)


def test_load_world_missing_file_names_it():
    with pytest.raises(ValueError, match="no-such-world.json"):
        ird.load_world("no-such-world.json")


def test_environments_of_two_domains_are_refused(world):
    other = ird.GridDomain(weight_min=-2.0).random_environments(1, seed=1)[0]
    with pytest.raises(ValueError, match="another domain"):
        ird.build_tables([world[0], other], proxies=5)
    with pytest.raises(ValueError, match=r"envs\[0\]: expected an ird.Environment"):
        ird.build_tables([1, 2], proxies=5)
    with pytest.raises(ValueError, match="at least one"):
        ird.build_tables([], proxies=5)


def test_arm_domain_plans_waypoints():
    world = ird.load_world(os.path.join(SOURCE, "examples/arm/train3.json"))
    assert world.domain.kind == "arm"
    env = world[0]
    p = env.plan(np.zeros(world.domain.num_features))
    assert p.status in ("locally_optimal", "not_converged", "infeasible")
    w = p.trajectory.waypoints
    assert w.dtype == np.float64 and w.ndim == 2 and w.shape[1] == 7
    assert p.trajectory.end_effector.shape == (w.shape[0], 3)
    assert p.trajectory.path is None
    assert ird.ArmDomain().feature_names == world.domain.feature_names
    with pytest.raises(ValueError, match="ArmDomain: feasible_epsilon"):
        ird.ArmDomain(feasible_epsilon=-1)
