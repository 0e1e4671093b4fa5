"""Posterior planning, regret, feasible sets, training sets, the experiment, the analysis, stubs."""
import ast
import os

import numpy as np
import pytest

import ird
from conftest import SMALL, SOURCE, TRUTH, read_json, run_cli, write_json


@pytest.fixture(scope="module")
def posterior(world, tables, truth):
    proxies = ird.simulate_designer(world, truth, seed=2, candidates=300)
    return ird.infer(world, tables, proxies, seed=5, **SMALL)


def test_posterior_planning(world, posterior):
    env = world[0]
    mean_plan = ird.plan_with_mean(env, posterior)
    assert np.array_equal(mean_plan.features, env.plan(posterior.mean).features)
    risky = ird.plan_risk_averse(env, posterior, samples=8, quantile=0.2)
    assert risky.features.shape == (5,) and risky.status == "optimal"
    with pytest.raises(ValueError, match="plan_risk_averse: quantile: expected a number in \\[0, 1\\], got 2"):
        ird.plan_risk_averse(env, posterior, quantile=2)


def test_regret_equals_cli_evaluate(world, train_path, truth, posterior, tmp_path):
    tests = world.domain.random_environments(6, seed=3, prefix="test-")
    nominal = np.full(5, -0.5)
    mine = ird.regret(tests, truth, {"nominal": nominal, "post": posterior}, threads=2)
    weights = write_json(tmp_path / "nominal.json", {"format": "ird.weights",
                                                     "weights": dict(zip(TRUTH, map(float, nominal)))})
    truth_file = write_json(tmp_path / "truth.json", {"format": "ird.weights", "weights": TRUTH})
    post_file = str(tmp_path / "post.json")
    posterior.save(post_file)
    out = str(tmp_path / "regret.json")
    run_cli("evaluate", "-w", train_path, "--truth", truth_file, "-n", "6", "--seed", "3", "--weights", weights,
            "--posterior", post_file, "-o", out)
    cli = read_json(out)
    assert mine["policies"] == [r["policy"] for r in cli["regret"]] == ["nominal", "post, mean", "post, risk-averse"]
    assert mine["regret"].shape == (6, 3) and mine["regret"].dtype == np.float64
    assert mine["mean"].shape == (3,)
    for p, row in enumerate(cli["regret"]):
        assert np.array_equal(mine["regret"][:, p], np.array(row["per_environment"]))
        assert mine["mean"][p] == row["mean"]
    assert np.all(mine["regret"] >= 0)
    assert mine["plan_status"] == cli["plan_status"]


def test_regret_bad_input(world, truth):
    with pytest.raises(ValueError, match="regret: policies: expected at least one"):
        ird.regret(world, truth, {})
    with pytest.raises(ValueError, match=r"regret: policies\['zero'\]"):
        ird.regret(world, truth, {"zero": np.zeros(5)})
    with pytest.raises(ValueError, match="regret: samples: expected an integer in \\[1, 100000\\], got 0"):
        ird.regret(world, truth, {"n": truth}, samples=0)


def test_feasible_sets_equal_cli_feasible(world, train_path, truth, tables, tmp_path):
    mine = ird.feasible_sets(world, tables, truth)
    tables_path = str(tmp_path / "t.json")
    tables.save(tables_path)
    truth_file = write_json(tmp_path / "truth.json", {"format": "ird.weights", "weights": TRUTH})
    out = str(tmp_path / "f.json")
    run_cli("feasible", "-w", train_path, "--truth", truth_file, "--tables", tables_path, "-o", out)
    cli = read_json(out)
    assert mine["fraction"] == [cli["per_environment"][n] for n in world.names]
    assert mine["intersection"] == cli["intersection"]
    member = mine["member"]
    assert member.dtype == np.bool_ and member.shape == (5, 300)
    assert np.allclose(member.mean(axis=1), mine["fraction"])
    assert member.all(axis=0).mean() == pytest.approx(mine["intersection"])


def test_generate_training_set_equals_cli(truth, tmp_path):
    d = ird.GridDomain()
    world, summary = ird.generate_training_set(d, truth, seed=2, count=3, proxies=300, min_intersection=0)
    truth_file = write_json(tmp_path / "truth.json", {"format": "ird.weights", "weights": TRUTH})
    out = str(tmp_path / "train.json")
    run_cli("generate", "--training", "--truth", truth_file, "-n", "3", "--seed", "2", "--proxies", "300",
            "--min-intersection", "0", "-o", out)
    assert summary["success"] and summary["attempts"] >= 1 and len(summary["feasible"]) == 3
    assert world.to_json() == read_json(out)
    with pytest.raises(ValueError, match="generate_training_set: max_feasible"):
        ird.generate_training_set(d, truth, max_feasible=2)


def without_wall_seconds(doc):
    if isinstance(doc, dict):
        return {k: without_wall_seconds(v) for k, v in doc.items() if k != "wall_seconds"}
    if isinstance(doc, list):
        return [without_wall_seconds(v) for v in doc]
    return doc


def test_run_experiment_equals_cli_demo(world, train_path, truth, tmp_path):
    settings = dict(designers=2, proxies=200, test_count=3, sampler=SMALL, designer={"candidates": 200}, seed=4)
    mine = ird.run_experiment(world, truth, threads=2, **settings)
    experiment = write_json(tmp_path / "exp.json", {"format": "ird.experiment", "training": train_path,
                                                    "truth": TRUTH, **settings})
    run_cli("demo", "--config", experiment, "--out-dir", str(tmp_path / "out"))
    cli = read_json(str(tmp_path / "out" / "results.json"))
    assert mine["format"] == "ird.experiment_result" and len(mine["designers"]) == 2
    assert without_wall_seconds(mine) == without_wall_seconds(cli)
    with pytest.raises(ValueError, match="run_experiment: sampler.chains: expected an integer in \\[1, 1024\\]"):
        ird.run_experiment(world, truth, sampler={"chains": 0})


def test_analyze_equals_cli_analyze(tmp_path):
    export = os.path.join(SOURCE, "examples/study/study.csv")
    mine = ird.analyze(export)
    run_cli("analyze", export, "--out-dir", str(tmp_path))
    cli = read_json(str(tmp_path / "analysis.json"))
    cli.pop("figures", None)
    mine.pop("figures", None)
    assert mine == cli
    with pytest.raises(ValueError, match="missing.csv"):
        ird.analyze("missing.csv")


def test_settings_fields_are_the_cli_defaults():
    """Python's settings fields are the CLI's (`ird defaults`): names, types, defaults, docs."""
    import json
    import subprocess

    from conftest import CLI

    cli = json.loads(subprocess.run([CLI, "defaults"], capture_output=True, text=True, check=True).stdout)
    mine = ird.settings_fields()
    assert len(mine) == 8
    for name, fields in mine.items():
        theirs = cli[name]["fields"]
        assert [f["name"] for f in fields] == [f["name"] for f in theirs], name
        for a, b in zip(fields, theirs):
            assert (a["type"], a["default"], a["expected"], a["doc"]) == (b["type"], b["default"], b["expected"],
                                                                          b["doc"]), (name, a["name"])


def stub_functions():
    with open(os.path.join(os.path.dirname(ird.__file__), "__init__.pyi")) as f:
        tree = ast.parse(f.read())
    out = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef):
            out.setdefault(node.name, node)
    return out


def test_stubs_name_every_public_binding():
    stubs = stub_functions()
    with open(os.path.join(os.path.dirname(ird.__file__), "__init__.pyi")) as f:
        text = f.read()
    for name in dir(ird):
        if name.startswith("_") or name in ("have_ipopt",):
            continue
        assert f"def {name}(" in text or f"class {name}" in text, name
    assert "infer" in stubs


@pytest.mark.parametrize("function, struct", [("infer", "SamplerOptions"), ("simulate_designer", "DesignerOptions"),
                                              ("generate_training_set", "TrainingSetOptions"),
                                              ("plan_risk_averse", "RiskAverseOptions"),
                                              ("simulate_slider_designer", "SliderDesignerOptions")])
def test_stub_keyword_defaults_are_the_field_lists(function, struct):
    """The stubs spell the keywords out for editors; they must keep the field lists' defaults."""
    node = stub_functions()[function]
    kw = {a.arg: d for a, d in zip(node.args.kwonlyargs, node.args.kw_defaults)}
    fields = [f for f in ird.settings_fields()[struct] if "." not in f["name"]]
    for f in fields:
        assert f["name"] in kw, (function, f["name"])
        assert ast.literal_eval(kw[f["name"]]) == f["default"], (function, f["name"])


def test_slider_designer(world, truth):
    a = ird.simulate_slider_designer(world, truth, "independent", seed=3)
    b = ird.simulate_slider_designer(world, truth, "independent", seed=3)
    c = ird.simulate_slider_designer(world, truth, "independent", seed=4)
    assert a["proxies"].shape == (5, 5) and a["proxies"].dtype == np.float64
    assert np.array_equal(a["proxies"], b["proxies"]) and a["events"] == b["events"]
    assert a["events"] != c["events"]
    assert 0 <= a["matched"] <= 5 and a["runs"] == sum(e["type"] == "run" for e in a["events"])
    assert a["seconds"] > 0 and a["events"][-1]["type"] == "submit"
    joint = ird.simulate_slider_designer(world, truth, "joint", seed=3, sliders_per_run=2)
    assert joint["proxies"].shape == (5,)
    lower, upper = world.domain.proxy_space
    assert np.all(joint["proxies"] >= lower) and np.all(joint["proxies"] <= upper)
    with pytest.raises(ValueError, match="simulate_slider_designer: patience: expected an integer"):
        ird.simulate_slider_designer(world, truth, patience=0)
