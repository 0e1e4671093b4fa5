#!/usr/bin/python3
"""`ird analyze` against SciPy and statsmodels (Debian's python3-scipy, python3-statsmodels).

Writes seeded study exports in the studio's CSV columns, runs the built `ird analyze` on them
as a user would, and recomputes every number of analysis.json with the reference libraries:
means and SEM (numpy, scipy.stats.sem), the condition effect (scipy.stats.ttest_rel, F = t²),
the mixed ANOVA with two unbalanced between factors (statsmodels OLS with sum-to-zero coding,
anova_lm typ=3, on each participant's mean and difference), Tukey HSD (statsmodels
pairwise_tukeyhsd for the differences, scipy.stats.studentized_range for the adjusted p),
the planned contrasts (ttest_rel per level), Cronbach's α (Hoyt's person × item ANOVA with
statsmodels) and the regressions (scipy.stats.linregress). Exits non-zero on any mismatch.

Usage: reference_check.py IRD_CLI
"""
import csv, json, math, os, subprocess, sys, tempfile

import numpy as np
import pandas as pd
import scipy.stats as st
import statsmodels.formula.api as smf
from statsmodels.stats.anova import anova_lm
from statsmodels.stats.multicomp import pairwise_tukeyhsd

CLI = os.path.abspath(sys.argv[1])
FIXED = ("study,participant,participant_index,stage,condition,position,started_at,submitted_at,total_seconds,"
         "seconds_a,unattributed_seconds,runs_total,runs_a,slider_events,reversals_total,reversals_road,regret_state,"
         "regret_nominal,regret_augmented,regret_risk_averse,sampler_status,q1,q2,q3,q4,q5,q6,proxies").split(",")
MEASURES = ["total_seconds", "runs_total", "regret_nominal", "regret_augmented", "regret_risk_averse", "ease_of_use"]
failures, checks = [], 0


def close(what, got, want, rel=1e-9, abs_=1e-12):
    global checks
    checks += 1
    if got is None or want is None or not math.isclose(got, want, rel_tol=rel, abs_tol=abs_):
        failures.append(f"{what}: ird {got!r}, reference {want!r}")


def study(n, rng, factors):
    """Participants with measures (joint slower, worse) and seven-point answers; per-participant factor levels."""
    people = []
    for i in range(n):
        t = 200 + 40 * rng.standard_normal()
        r = 0.4 + 0.1 * rng.standard_normal()
        level = {name: f(i) for name, f in factors.items()}
        shift = 1 + 0.5 * int(level.get("num_envs", "3")) / 3
        ind = {"total_seconds": t, "runs_total": float(rng.integers(3, 30)), "regret_nominal": r,
               "regret_augmented": None, "regret_risk_averse": r * 0.9 + 0.02 * rng.standard_normal(),
               "likert": list(rng.integers(1, 8, 6))}
        joint = {"total_seconds": t + 60 * shift + 30 * rng.standard_normal(), "runs_total": float(rng.integers(3, 30)),
                 "regret_nominal": r + 0.15 + 0.1 * rng.standard_normal(), "regret_augmented": r + 0.08 + 0.1 * rng.standard_normal(),
                 "regret_risk_averse": r + 0.05 + 0.1 * rng.standard_normal(), "likert": list(rng.integers(1, 8, 6))}
        people.append({"id": f"p{i}", "level": level, "independent": ind, "joint": joint})
    return people


def write_csv(path, people, factor_names):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\r\n")
        w.writerow(FIXED + factor_names)
        for i, p in enumerate(people):
            for pos, c in enumerate(["independent", "joint"]):
                m = p[c]
                num = lambda x: "" if x is None else repr(float(x))
                row = ["s", p["id"], i, "done", c, pos + 1, "", "", num(m["total_seconds"]), "", "", num(m["runs_total"]), "",
                       "", "", "", "done", num(m["regret_nominal"]), num(m["regret_augmented"]), num(m["regret_risk_averse"]),
                       "ok"] + [int(q) for q in m["likert"]] + [""]
                w.writerow(row + [p["level"][f] for f in factor_names])


def value(p, c, measure):
    m = p[c]
    if measure == "ease_of_use":
        q = m["likert"]
        return (q[0] + 8 - q[1] + q[2] + q[3] + 8 - q[4] + 8 - q[5]) / 6
    if measure == "regret_augmented":  # joint's augmented against independent's nominal
        return m["regret_augmented"] if c == "joint" else m["regret_nominal"]
    return m[measure]


def analyze(dir_, csv_name, *args):
    out = os.path.join(dir_, csv_name + ".out")
    subprocess.run([CLI, "analyze", os.path.join(dir_, csv_name), "--out-dir", out, *args], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "analysis.json")) as f:
        return json.load(f)


def effect(a, measure, name):
    hits = [e for e in a["anova"] if e["measure"] == measure and e["effect"] == name]
    assert len(hits) == 1, (measure, name)
    return hits[0]


def check_tukey(a, measure, people, factor_names):
    """Groups condition × between cell, as ird names them; differences and adjusted p."""
    y, groups = [], []
    for p in people:
        for c in ["independent", "joint"]:
            y.append(value(p, c, measure))
            groups.append(json.dumps({"condition": c, **{f: p["level"][f] for f in factor_names}}, sort_keys=True))
    ref = pairwise_tukeyhsd(np.array(y), np.array(groups))
    names = list(ref.groupsunique)
    k = len(names)
    df = len(y) - k
    by_pair = {}
    for i, j, diff in zip(*ref._multicomp.pairindices, ref.meandiffs):
        by_pair[(names[i], names[j])] = diff  # mean_j − mean_i
    mse = sum((yy - np.mean([y2 for y2, g2 in zip(y, groups) if g2 == g])) ** 2 for yy, g in zip(y, groups)) / df
    rows = [r for r in a["posthoc"] if r["measure"] == measure]
    assert rows and all(r["status"] == "ok" for r in rows), rows[:1]
    for r in rows:
        ga, gb = json.dumps(r["a"], sort_keys=True), json.dumps(r["b"], sort_keys=True)
        want = by_pair[(ga, gb)] * -1 if (ga, gb) in by_pair else by_pair[(gb, ga)]
        close(f"{measure} tukey diff {ga} - {gb}", r["diff"], want)
        na, nb = groups.count(ga), groups.count(gb)
        q = abs(want) / math.sqrt(mse / 2 * (1 / na + 1 / nb))
        close(f"{measure} tukey q", r["q"], q)
        close(f"{measure} tukey p_adjusted (scipy studentized_range)", r["p_adjusted"], st.studentized_range.sf(q, k, df),
              rel=1e-6, abs_=1e-8)
    close(f"{measure} tukey df", rows[0]["df"], df)
    return len(rows)


def main():
    with tempfile.TemporaryDirectory(prefix="ird-reference-") as tmp:
        return check(tmp)


def check(tmp):
    rng = np.random.default_rng(20261215)

    # 1. No between factor: the condition effect is the paired t.
    people = study(11, rng, {})
    write_csv(os.path.join(tmp, "plain.csv"), people, [])
    a = analyze(tmp, "plain.csv")
    for m in MEASURES:
        x = np.array([value(p, "independent", m) for p in people])
        z = np.array([value(p, "joint", m) for p in people])
        for c, v in (("independent", x), ("joint", z)):
            close(f"{m} {c} mean", a["measures"][m][c]["mean"], float(np.mean(v)))
            close(f"{m} {c} sem", a["measures"][m][c]["sem"], float(st.sem(v)))
        close(f"{m} relative_change", a["measures"][m]["relative_change"], (np.mean(z) - np.mean(x)) / np.mean(z))
        t = st.ttest_rel(x, z)
        e = effect(a, m, "condition")
        close(f"{m} condition F = t²", e["F"], float(t.statistic) ** 2)
        close(f"{m} condition p", e["p"], float(t.pvalue), rel=1e-7)
        check_tukey(a, m, people, [])

    # Cronbach's α, Hoyt: 1 − MS(person × item) / MS(person) of a two-way ANOVA without interaction.
    for c in ["independent", "joint"]:
        rows = []
        for i, p in enumerate(people):
            q = p[c]["likert"]
            scored = [q[0], 8 - q[1], q[2], q[3], 8 - q[4], 8 - q[5]]
            rows += [{"person": i, "item": j, "y": float(s)} for j, s in enumerate(scored)]
        t = anova_lm(smf.ols("y ~ C(person) + C(item)", data=pd.DataFrame(rows)).fit())
        ms = t["sum_sq"] / t["df"]
        close(f"cronbach {c} (Hoyt)", a["likert"]["cronbach_alpha"][c], 1 - ms["Residual"] / ms["C(person)"], rel=1e-9)

    # 2. Two unbalanced between factors, and the regression columns.
    people = study(31, rng, {"num_envs": lambda i: str([3, 5, 8][i % 3]), "size": lambda i: ["small", "large"][(i * 7 // 5) % 2],
                             "feasible_size": lambda i: str(10 + (i * 13) % 37), "intersection_size": lambda i: str(2 + (i * 5) % 11)})
    names = ["num_envs", "size", "feasible_size", "intersection_size"]
    write_csv(os.path.join(tmp, "mixed.csv"), people, names)
    a = analyze(tmp, "mixed.csv", "--factors", "num_envs,size")
    cells = {(p["level"]["num_envs"], p["level"]["size"]) for p in people}
    assert len(cells) == 6, cells
    counts = [sum(1 for p in people if (p["level"]["num_envs"], p["level"]["size"]) == c) for c in cells]
    assert len(set(counts)) > 1, "the design should be unbalanced"
    tukey_pairs = 0
    for m in MEASURES:
        df = pd.DataFrame([{"a": p["level"]["num_envs"], "b": p["level"]["size"],
                            "mean": (value(p, "independent", m) + value(p, "joint", m)) / 2,
                            "diff": value(p, "independent", m) - value(p, "joint", m)} for p in people])
        between = anova_lm(smf.ols("mean ~ C(a, Sum) * C(b, Sum)", data=df).fit(), typ=3)
        within = anova_lm(smf.ols("diff ~ C(a, Sum) * C(b, Sum)", data=df).fit(), typ=3)
        pairs = {"condition": (within, "Intercept"), "num_envs": (between, "C(a, Sum)"), "size": (between, "C(b, Sum)"),
                 "num_envs:size": (between, "C(a, Sum):C(b, Sum)"), "condition:num_envs": (within, "C(a, Sum)"),
                 "condition:size": (within, "C(b, Sum)"), "condition:num_envs:size": (within, "C(a, Sum):C(b, Sum)")}
        for name, (table, row) in pairs.items():
            e = effect(a, m, name)
            assert e["status"] == "ok", e
            close(f"{m} {name} F", e["F"], float(table.loc[row, "F"]), rel=1e-8)
            close(f"{m} {name} p", e["p"], float(table.loc[row, "PR(>F)"]), rel=1e-6, abs_=1e-12)
            close(f"{m} {name} df1", e["df1"], float(table.loc[row, "df"]))
            close(f"{m} {name} df2", e["df2"], float(table.loc["Residual", "df"]))
        tukey_pairs += check_tukey(a, m, people, ["num_envs", "size"])
        # Planned contrasts: the paired t of each level's participants.
        for c in [c for c in a["contrasts"] if c["measure"] == m and c["level"]]:
            (f, level), = c["level"].items()
            sub = [p for p in people if p["level"][f] == level]
            t = st.ttest_rel([value(p, "independent", m) for p in sub], [value(p, "joint", m) for p in sub])
            close(f"{m} contrast {f}={level} t", c["t"], float(t.statistic))
            close(f"{m} contrast {f}={level} p", c["p"], float(t.pvalue), rel=1e-7)
    assert tukey_pairs == 6 * 66, tukey_pairs  # 12 groups: 66 pairs per measure
    for r in a["regressions"]:
        cond = r["condition"]
        fit = st.linregress([float(p["level"][r["on"]]) for p in people], [value(p, cond, "total_seconds") for p in people])
        close(f"regression on {r['on']} slope", r["slope"], fit.slope)
        close(f"regression on {r['on']} intercept", r["intercept"], fit.intercept)
        close(f"regression on {r['on']} r2", r["r2"], fit.rvalue ** 2)
        close(f"regression on {r['on']} p", r["p"], fit.pvalue, rel=1e-7)
    assert len(a["regressions"]) == 2, a["regressions"]

    for f in failures:
        print("FAIL ", f)
    print(f"reference_check: {checks} numbers compared with SciPy {__import__('scipy').__version__} and statsmodels "
          f"{__import__('statsmodels').__version__}, {len(failures)} differ")
    return 1 if failures or checks < 500 else 0


if __name__ == "__main__":
    sys.exit(main())
