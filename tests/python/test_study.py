"""The study's own logic: the detectability rule and the output files, on a small grid."""

from geardyn import study as ps


def rows_with(values):
    return [{"set": "A", "grade": 10, "case": c, "kurtosis": v} for c, vs in values.items() for v in vs]


def test_detectable_is_the_smallest_fault_with_every_value_outside_the_healthy_range():
    rows = rows_with({"H": [3, 4, 5], "F1": [4, 6, 7], "F2": [6, 7, 8], "F3": [9, 9, 9]})
    assert ps.detectable(rows, "A", 10, "kurtosis") == "F2"
    assert ps.detectable(rows_with({"H": [3, 4, 5], "F1": [1, 2, 2.5]}), "A", 10, "kurtosis") == "F1"  # all below
    assert ps.detectable(rows_with({"H": [3, 4, 5], "F1": [3, 6, 7], "F2": [5, 9, 9]}), "A", 10, "kurtosis") == "none"


def test_the_study_writes_its_figures_and_table(tmp_path, fmu_path):
    ps.main(["--seeds", "2", "--out", str(tmp_path)])
    for name in ["runs.csv", "figure_sa.png", "figure_rms_kurtosis.png", "detectability.md", "detectability.csv"]:
        assert (tmp_path / name).stat().st_size > 0, name
    lines = (tmp_path / "runs.csv").read_text().splitlines()
    assert len(lines) == 1 + 3 * 2 * 6 * 2  # header + laws x sets x cases x seeds
    assert "GearDyn, linear" in (tmp_path / "detectability.md").read_text()
    assert "| B | 7 | kurtosis |" in (tmp_path / "detectability.md").read_text()


def test_the_runner_records_what_fmpy_s_own_calls_return_bit_for_bit(fmu_path):
    # Runner.run calls fmi2DoStep / fmi2GetReal / fmi2GetInteger through ctypes arrays built once;
    # the same calls through fmpy's wrappers, in the same order, must give the same numbers.
    import numpy as np

    r = ps.runner(fmu_path)
    start = ps.start_values("A", 10, 3e-3, 1)
    names = ["gear.angle", "vibration.acceleration_y", "mesh.pairs_in_contact", "mesh.force"]
    stop, steps = 0.02, 500
    got = r.run(start, stop, steps, names)
    s = r.slave
    r.start(start, stop)
    reals = [n for n in names if r.vars[n].type == "Real"]
    ints = [n for n in names if n not in reals]
    want = {n: np.empty(steps) for n in names}
    h = stop / steps
    for k in range(steps):
        s.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        for n, x in zip(reals, s.getReal([r.vars[n].valueReference for n in reals])):
            want[n][k] = x
        for n, x in zip(ints, s.getInteger([r.vars[n].valueReference for n in ints])):
            want[n][k] = x
    s.terminate()
    assert ints == ["mesh.pairs_in_contact"] and want["mesh.pairs_in_contact"].max() >= 1
    for n in names:
        assert got[n].tobytes() == want[n].tobytes(), n
    assert np.array_equal(got["time"], h * np.arange(1, steps + 1))


def test_the_runner_raises_when_a_step_fails(fmu_path):
    import pytest
    from fmpy.fmi1 import FMICallException

    # A stop time the run's steps pass: the FMU refuses the step past it with fmi2Error.
    r = ps.runner(fmu_path)
    r.start({}, 1e-3)
    r.calls.do_step(0.0, 1e-3)
    with pytest.raises(FMICallException, match="fmi2DoStep"):
        r.calls.do_step(1e-3, 1e-3)
    r.slave.reset()
