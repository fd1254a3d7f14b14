"""Trends the paper reports, through the FMU (issue: diagnostics and the paper's study).
These assert physics: each can fail, and none is tuned to pass."""
import json
import pathlib
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "examples"))
import geardyn_diagnostics as gd  # noqa: E402
import paper_study as ps  # noqa: E402

CASES = dict(ps.FAULTS)


def _run(job):
    return ps.run_case(*job)


@pytest.fixture(scope="module")
def runs(fmu_path):
    set_b = json.loads(ps.SET_B.read_text())
    jobs = []
    for s, grade in [("A", 10), ("B", 7)]:
        for case in ["H", "F1", "F3", "F5"]:
            jobs += [(fmu_path, s, grade, case, CASES[case], seed, set_b) for seed in range(6)]
    # Set A's geometry at grades 7 and 10, twelve seeds per case.
    for grade in [7, 10]:
        for case in ["H", "F1", "F2", "F3"]:
            jobs += [(fmu_path, "A", grade, case, CASES[case], 100 + seed, set_b) for seed in range(12)]
    with ProcessPoolExecutor(max_workers=2) as pool:
        rows = list(pool.map(_run, jobs))
    return rows


def values(rows, s, grade, case, key, seeds=None):
    return [r[key] for r in rows if r["set"] == s and r["grade"] == grade and r["case"] == case and (seeds is None or r["seed"] in seeds)]


def medians(runs, s, grade, key):
    return [np.median(values(runs, s, grade, c, key, range(6))) for c in ["H", "F1", "F3", "F5"]]


@pytest.mark.parametrize("key", ["kurtosis", "rms"])
def test_set_b_median_rises_from_healthy_through_f1_f3_f5(runs, key):
    med = medians(runs, "B", 7, key)
    assert all(b > a for a, b in zip(med, med[1:])), f"set B median {key}: H, F1, F3, F5 = {med}"


@pytest.mark.parametrize("key", ["kurtosis", "rms"])
def test_set_a_median_rises_through_f1_f3_f5_and_above_healthy_from_f3(runs, key):
    h, f1, f3, f5 = medians(runs, "A", 10, key)
    assert f1 < f3 < f5 and h < f3, f"set A median {key}: H, F1, F3, F5 = {[h, f1, f3, f5]}"


@pytest.mark.xfail(strict=True, reason="GearDyn finding: at DIN 10 the profile errors mask F1 completely, so "
                   "the median does not rise from healthy to F1 on set A (README, 'Where GearDyn and the paper differ')")
@pytest.mark.parametrize("key", ["kurtosis", "rms"])
def test_set_a_median_rises_from_healthy_to_f1(runs, key):
    h, f1, _, _ = medians(runs, "A", 10, key)
    assert f1 > h, f"set A median {key}: H {h}, F1 {f1}"


def test_better_grade_separates_small_faults_at_least_as_well(runs):
    seeds = range(100, 112)
    auc = {g: {c: gd.auc(values(runs, "A", g, "H", "kurtosis", seeds), values(runs, "A", g, c, "kurtosis", seeds)) for c in ["F1", "F2", "F3"]} for g in [7, 10]}
    msg = f"AUC of kurtosis, faulty vs healthy, set A geometry: {auc}"
    assert all(auc[7][c] >= auc[10][c] for c in ["F1", "F2", "F3"]), msg
    assert any(auc[7][c] > auc[10][c] for c in ["F1", "F2", "F3"]), msg


def test_grade_10_f1_does_not_separate_fully(runs):
    seeds = range(100, 112)
    assert gd.auc(values(runs, "A", 10, "H", "kurtosis", seeds), values(runs, "A", 10, "F1", "kurtosis", seeds)) < 1.0


def test_healthy_seeds_scatter(runs):
    for s, grade in [("A", 10), ("B", 7)]:
        k = values(runs, s, grade, "H", "kurtosis", range(6))
        assert len(set(k)) == 6, k
        assert np.std(k) > 0.01 * np.mean(k), k
