"""The fuzzer of the FMU's C interface (tests/fuzz/fuzz_fmi.py): its regressions (sequences that
failed on earlier builds) and a bounded run over the seeded corpus, its mutations and random
sequences, through FMI 2.0 (GearDyn.fmu) and FMI 3.0 (GearDyn3.fmu). GEARDYN_FUZZ_SECONDS sets
the budget of each (default 15 s, 10 s for 3.0; longer runs:
`.venv/bin/python tests/fuzz/fuzz_fmi.py --seconds 600 [--fmi 3]`)."""
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "fuzz"))
import fuzz_fmi  # noqa: E402
import pytest  # noqa: E402

FMU3 = str(ROOT / "target" / "fmu" / "GearDyn3.fmu")


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_regressions_and_corpus_replay_clean(fmu_path, version):
    assert list(fuzz_fmi.REGRESSIONS.glob("*.json")), "the regressions are part of the repository"
    n_seq, n_calls, failures = fuzz_fmi.fuzz(fmu_path if version == "2.0" else FMU3, 0, 1, replay_only=True)
    print(f"replayed {n_seq} sequences, {n_calls} calls")
    assert failures == [], failures[:5]


def test_a_bounded_fuzz_run_finds_no_crash_hang_or_wrong_ok(fmu_path, capsys):
    seconds = float(os.environ.get("GEARDYN_FUZZ_SECONDS", "15"))
    n_seq, n_calls, failures = fuzz_fmi.fuzz(fmu_path, seconds, 7)
    with capsys.disabled():  # the figures belong in CI's log, passed or not
        print(f"\nfuzz: {n_seq} sequences, {n_calls} calls, {len(failures)} failures in {seconds} s")
    assert n_seq > 100
    assert failures == [], failures[:5]


def test_a_bounded_fuzz_run_through_fmi3_finds_no_crash_hang_or_wrong_ok(capsys):
    seconds = float(os.environ.get("GEARDYN_FUZZ_SECONDS", "10"))
    n_seq, n_calls, failures = fuzz_fmi.fuzz(FMU3, seconds, 11)
    with capsys.disabled():
        print(f"\nfuzz (FMI 3.0): {n_seq} sequences, {n_calls} calls, {len(failures)} failures in {seconds} s")
    assert n_seq > 100
    assert failures == [], failures[:5]
