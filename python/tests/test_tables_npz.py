"""Binary proxy tables (.npz): NumPy reads what ird writes with the same numbers, ird reads what
NumPy writes in that layout, and bad archives end with exit code 2 naming the file."""
import json
import subprocess

import numpy as np
import pytest

import ird
from conftest import CLI, SMALL, read_json, run_cli, write_json


@pytest.fixture(scope="module")
def cli_tables(train_path, tmp_path_factory):
    """The same tables from `ird tables`, as JSON and as .npz."""
    d = tmp_path_factory.mktemp("npz")
    js, npz = str(d / "t.json"), str(d / "t.npz")
    run_cli("tables", "-w", train_path, "-m", "400", "--seed", "5", "-o", js)
    run_cli("tables", "-w", train_path, "-m", "400", "--seed", "5", "-o", npz)
    return read_json(js), npz, js


def test_numpy_reads_the_numbers_of_the_json_tables(cli_tables):
    doc, npz, _ = cli_tables
    with np.load(npz) as z:
        assert sorted(z.files) == sorted(["header.json", "proxies", "assignment"] +
                                         [f"features_{e}" for e in range(5)])
        header = json.loads(z["header.json"])
        proxies, assignment = z["proxies"], z["assignment"]
        features = [z[f"features_{e}"] for e in range(5)]
    assert header["format"] == "ird.proxy_tables_npz" and header["version"] == 1
    assert header["proxies"] == 400 and header["features"] == 5 and header["proxy_seed"] == doc["proxy_seed"] == 5
    assert proxies.dtype == np.float64 and proxies.shape == (400, 5)
    # JSON writes 17 significant digits, so its numbers are the same doubles, bit for bit.
    assert np.array_equal(proxies, np.array(doc["proxies"]))
    assert assignment.dtype == np.int32 and assignment.shape == (5, 400)
    for e, t in enumerate(doc["tables"]):
        h = header["tables"][e]
        assert h["environment"] == t["environment"] and h["fingerprint"] == t["fingerprint"]
        assert h["plan_status"] == t["plan_status"]
        assert [x["trajectory"] for x in h["trajectories"]] == [x["trajectory"] for x in t["trajectories"]]
        assert [x["status"] for x in h["trajectories"]] == [x["status"] for x in t["trajectories"]]
        assert [x["fixed_reward"] for x in h["trajectories"]] == [x["fixed_reward"] for x in t["trajectories"]]
        assert np.array_equal(features[e], np.array([x["features"] for x in t["trajectories"]]))
        assert np.array_equal(assignment[e], np.array(t["assignment"]))
        # The counts are the assignment's tallies.
        assert np.array_equal(np.bincount(assignment[e], minlength=len(t["trajectories"])),
                              [x["count"] for x in t["trajectories"]])


def test_module_loads_both_formats_alike(world, cli_tables, tmp_path):
    doc, npz, js = cli_tables
    a, b = ird.load_tables(npz, world), ird.load_tables(js, world)
    assert a.to_json() == b.to_json() == doc
    saved = str(tmp_path / "saved.npz")
    a.save(saved)
    with open(saved, "rb") as f, open(npz, "rb") as g:
        assert f.read() == g.read()  # same tables, same bytes


def numpy_archive(path, npz, header=None, **changes):
    """Writes tables with numpy.savez (NumPy's default int64 assignment) and the header with
    zipfile, from ird's archive with some arrays changed (None: left out)."""
    import zipfile
    with np.load(npz) as z:
        members = {name: z[name] for name in z.files if name != "header.json"}
        header = header if header is not None else json.loads(z["header.json"])
    members["assignment"] = members["assignment"].astype(np.int64)
    members.update(changes)
    np.savez(path, **{k: v for k, v in members.items() if v is not None})
    with zipfile.ZipFile(path, "a") as zf:
        zf.writestr("header.json", json.dumps(header))
    return str(path)


def test_ird_reads_tables_numpy_wrote_and_infers_the_same(world, train_path, truth, cli_tables, tmp_path):
    _, npz, js = cli_tables
    mine = numpy_archive(tmp_path / "numpy.npz", npz)
    assert ird.load_tables(mine, world).to_json() == ird.load_tables(js, world).to_json()
    proxies = ird.simulate_designer(world, truth, "independent", seed=3, candidates=200)
    design = write_json(tmp_path / "design.json", {
        "format": "ird.proxies", "mode": "independent",
        "proxies": {env.name: dict(zip(world.domain.feature_names, p)) for env, p in zip(world, proxies)}})
    flags = [f"--{k}={v}" for k, v in SMALL.items()]
    posts = []
    for tables in (js, mine):
        out = str(tmp_path / "post.json")
        run_cli("infer", "-w", train_path, "-d", design, "-t", tables, "--seed", "2", *flags, "-o", out)
        posts.append(read_json(out))
    assert posts[0]["draws"] == posts[1]["draws"] and posts[0]["mean"] == posts[1]["mean"]


def run_bad(train_path, tables, tmp_path):
    truth = write_json(tmp_path / "truth.json", {"format": "ird.weights", "weights": [-0.1, -0.35, -0.5, -0.7, -0.95]})
    r = subprocess.run([CLI, "feasible", "-w", train_path, "-t", tables, "--truth", truth], capture_output=True,
                       text=True)
    return r.returncode, r.stderr


@pytest.mark.parametrize("change, message", [
    ("nan_proxy", "proxies.npy[3, 1]: nan is not finite"),
    ("inf_feature", "features_2.npy[0, 0]: inf is not finite"),
    ("short_proxies", "proxies.npy: shape (399, 5), expected (400, 5)"),
    ("fortran", "proxies.npy: Fortran order"),
    ("float32", "proxies.npy: dtype '<f4', expected '<f8'"),
    ("big_index", "assignment.npy: value 4294967296 at index 7 is outside int32"),
    ("no_features", "features_4.npy: missing member"),
    ("version", "version: format version 7"),
])
def test_bad_archives_exit_2_naming_the_file(train_path, cli_tables, tmp_path, change, message):
    _, npz, _ = cli_tables
    with np.load(npz) as z:
        proxies, assignment = z["proxies"].copy(), z["assignment"].astype(np.int64)
        header = json.loads(z["header.json"])
        f2 = z["features_2"].copy()
    changes = {}
    if change == "nan_proxy":
        proxies[3, 1] = np.nan
        changes["proxies"] = proxies
    elif change == "inf_feature":
        f2[0, 0] = np.inf
        changes["features_2"] = f2
    elif change == "short_proxies":
        changes["proxies"] = proxies[:399]
    elif change == "fortran":
        changes["proxies"] = np.asfortranarray(proxies)
    elif change == "float32":
        changes["proxies"] = proxies.astype(np.float32)
    elif change == "big_index":
        assignment.flat[7] = 2 ** 32
        changes["assignment"] = assignment
    elif change == "no_features":
        changes["features_4"] = None
    elif change == "version":
        header["version"] = 7
    path = numpy_archive(tmp_path / "bad.npz", npz, header=header, **changes)
    code, err = run_bad(train_path, path, tmp_path)
    assert code == 2, err
    assert path in err and message in err, err
