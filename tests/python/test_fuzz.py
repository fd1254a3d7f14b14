"""The fuzzer of the FMU's C interface (tests/fuzz/fuzz_fmi.py): its regressions (sequences that
failed on earlier builds) and a bounded run over the seeded corpus, its mutations and random
sequences. GEARDYN_FUZZ_SECONDS sets the budget (default 15 s; longer runs:
`.venv/bin/python tests/fuzz/fuzz_fmi.py --seconds 600`)."""
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "fuzz"))
import fuzz_fmi  # noqa: E402


def test_regressions_and_corpus_replay_clean(fmu_path):
    assert list(fuzz_fmi.REGRESSIONS.glob("*.json")), "the regressions are part of the repository"
    n_seq, n_calls, failures = fuzz_fmi.fuzz(fmu_path, 0, 1, replay_only=True)
    print(f"replayed {n_seq} sequences, {n_calls} calls")
    assert failures == [], failures[:5]


def test_a_bounded_fuzz_run_finds_no_crash_hang_or_wrong_ok(fmu_path, capsys):
    seconds = float(os.environ.get("GEARDYN_FUZZ_SECONDS", "15"))
    n_seq, n_calls, failures = fuzz_fmi.fuzz(fmu_path, seconds, 7)
    with capsys.disabled():  # the figures belong in CI's log, passed or not
        print(f"\nfuzz: {n_seq} sequences, {n_calls} calls, {len(failures)} failures in {seconds} s")
    assert n_seq > 100
    assert failures == [], failures[:5]
