"""Trends the paper reports, through the FMU, under two contact laws (docs/model.md §5, §10) and
two profile models (§3, §3.1):
- `linear` with the paper's profile model, the paper group's published simplification with which
  the paper's figures were made: every trend must hold;
- `unilateral` (GearDyn's law, with corner contact) with the paper's profile model, and with the
  default gears as manufactured: the same tests run, and each trend that does not hold is a
  strict xfail whose reason gives the measured figure (docs/results.md).
These assert physics: each can fail, and none is tuned to pass."""
import json
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from geardyn import diagnostics as gd
from geardyn import study as ps

CASES = dict(ps.FAULTS)
# (contact law, profile model), as "law-model" ids.
VARIANTS = [("linear", "paper"), ("unilateral", "paper"), ("unilateral", "as_manufactured")]

# Measured with 0.4.0 under the unilateral law (6 seeds; 12 for the grade comparison), with the
# command `.venv/bin/python -m pytest tests/python/test_trends.py -k unilateral --runxfail`.
# 0.7.0 gives these figures to within a unit of their last digit, except set A's kurtosis as
# manufactured, whose figures are 0.7.0's (0.6.0 gave 4.57, 5.355, 5.347).
DEFAULT_FAILS = {
    "test_medians_rise_from_healthy_through_f3_and_f5[unilateral-paper-A-kurtosis]":
        "set A median kurtosis H, F3, F5 = 4.35, 4.44, 4.33: the DIN 10 pair rattles at 10 N m and corner "
        "contact catches the gears inside the cut (2.5 um of flight instead of 44), so F5 does not rise",
    "test_medians_rise_from_healthy_through_f3_and_f5[unilateral-paper-A-rms]":
        "set A median RMS H, F3, F5 = 602.2, 607.3, 604.7 m/s2: the rattling of DIN 10 at 10 N m drowns every fault",
    "test_detectability_masks_a_f1_and_gives_b_from_f1_by_kurtosis[unilateral-paper]":
        "detectable by kurtosis (6 seeds): set A none up to F5, set B from F2; the experiment saw F3 and F1",
    # Gears as manufactured (the default): the pitch deviations give some healthy pairs a
    # once-per-revolution impulse of their own, and some pairs mask the fault at every size.
    "test_medians_rise_from_healthy_through_f3_and_f5[unilateral-as_manufactured-A-kurtosis]":
        "set A median kurtosis H, F3, F5 = 4.58, 5.360, 5.347: F3 rises, F5 no further (contact fraction 0.35-0.62: the pair rattles)",
    "test_medians_rise_from_healthy_through_f3_and_f5[unilateral-as_manufactured-A-rms]":
        "set A median RMS H, F3, F5 = 650, 693, 688 m/s2: F3 rises, F5 no further",
    "test_medians_rise_from_healthy_through_f3_and_f5[unilateral-as_manufactured-B-kurtosis]":
        "set B median kurtosis H, F3, F5 = 3.84, 15.6, 15.0: a fourfold rise by F3, none after",
    "test_detectability_masks_a_f1_and_gives_b_from_f1_by_kurtosis[unilateral-as_manufactured]":
        "detectable by kurtosis (6 seeds): none on either set; healthy set B spans 2.7-6.5 and seed 2 stays at 3.9-4.3 up to F5",
}


def _run(job):
    return ps.run_case(*job)


@pytest.fixture(scope="module", params=VARIANTS, ids=[f"{law}-{model}" for law, model in VARIANTS])
def variant(request):
    return request.param


@pytest.fixture(scope="module")
def runs(fmu_path, variant):
    law, model = variant
    start = ps.contact_laws(fmu_path)[law] | ps.profile_models(fmu_path)[model]
    set_b = json.loads(ps.SET_B.read_text())
    jobs = []
    # The paper's Table 4: both sets at their grades, healthy and F1-F5, six seeds.
    for s, grade in [("A", 10), ("B", 7)]:
        for case, d in ps.FAULTS:
            jobs += [(fmu_path, s, grade, case, d, seed, set_b, start, law, model) for seed in range(6)]
    # Set A's geometry at grades 7 and 10, twelve seeds per case.
    for grade in [7, 10]:
        for case in ["H", "F1", "F2", "F3"]:
            jobs += [(fmu_path, "A", grade, case, CASES[case], 100 + seed, set_b, start, law, model) for seed in range(12)]
    with ProcessPoolExecutor(max_workers=2) as pool:
        return list(pool.map(_run, jobs))


@pytest.fixture(autouse=True)
def expected_failures(request):
    reason = DEFAULT_FAILS.get(request.node.name)
    if reason:
        request.applymarker(pytest.mark.xfail(strict=True, reason=reason))


def values(rows, s, grade, case, key, seeds=None):
    return [r[key] for r in rows if r["set"] == s and r["grade"] == grade and r["case"] == case and (seeds is None or r["seed"] in seeds)]


def median(runs, s, grade, case, key):
    return float(np.median(values(runs, s, grade, case, key, range(6))))


PAPER_GRADE = {"A": 10, "B": 7}


@pytest.mark.parametrize("key", ["kurtosis", "rms"])
@pytest.mark.parametrize("gear_set", ["A", "B"])
def test_medians_rise_from_healthy_through_f3_and_f5(runs, gear_set, key):
    med = [median(runs, gear_set, PAPER_GRADE[gear_set], c, key) for c in ["H", "F3", "F5"]]
    assert med[0] < med[1] < med[2], f"set {gear_set} median {key}: H, F3, F5 = {med}"


@pytest.mark.parametrize("key", ["kurtosis", "rms"])
def test_set_b_median_rises_from_healthy_to_f1(runs, key):
    h, f1 = median(runs, "B", 7, "H", key), median(runs, "B", 7, "F1", key)
    assert f1 > h, f"set B median {key}: H {h}, F1 {f1}"


def test_set_a_f1_is_masked_by_the_profile_errors(runs):
    # The paper's simulation: at DIN 10 the F1 median lies inside the healthy seeds' range.
    healthy = values(runs, "A", 10, "H", "kurtosis", range(6))
    f1 = median(runs, "A", 10, "F1", "kurtosis")
    assert min(healthy) <= f1 <= max(healthy), f"set A: F1 median kurtosis {f1}, healthy range {min(healthy)}..{max(healthy)}"


def test_better_grade_separates_small_faults_at_least_as_well(runs):
    seeds = range(100, 112)
    auc = {g: {c: gd.auc(values(runs, "A", g, "H", "kurtosis", seeds), values(runs, "A", g, c, "kurtosis", seeds)) for c in ["F1", "F2", "F3"]} for g in [7, 10]}
    msg = f"AUC of kurtosis, faulty vs healthy, set A geometry: {auc}"
    assert all(auc[7][c] >= auc[10][c] for c in ["F1", "F2", "F3"]), msg
    assert any(auc[7][c] > auc[10][c] for c in ["F1", "F2", "F3"]), msg


def test_grade_10_f1_does_not_separate_fully(runs):
    seeds = range(100, 112)
    a = gd.auc(values(runs, "A", 10, "H", "kurtosis", seeds), values(runs, "A", 10, "F1", "kurtosis", seeds))
    assert a < 1.0, f"AUC {a}"


def test_healthy_seeds_scatter(runs):
    for s, grade in [("A", 10), ("B", 7)]:
        k = values(runs, s, grade, "H", "kurtosis", range(6))
        assert len(set(k)) == 6, k
        assert np.std(k) > 0.01 * np.mean(k), k


def test_detectability_masks_a_f1_and_gives_b_from_f1_by_kurtosis(runs):
    # The paper's simulation (docs/model.md §10): set A's F1 is masked by the profile errors, a
    # larger fault shows; set B shows F1. (Its experiment saw set A from F3: with 6 seeds the
    # first detectable size turns on the extremes of two small samples, F3 with 0.3.0's SA and
    # F2 with 0.4.0's sensor under the linear law.)
    six = [r for r in runs if r["seed"] < 6]
    found = {s: ps.detectable(six, s, PAPER_GRADE[s], "kurtosis") for s in ["A", "B"]}
    assert found["B"] == "F1" and found["A"] in ("F2", "F3", "F4", "F5"), f"detectable by kurtosis: {found}"
