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
