"""The Python diagnostics on signals with answers known by hand, and against the FMU's online values."""
import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from geardyn import diagnostics as gd

N = 1024
T = 2 * np.pi * np.arange(N) / N


def test_sine():
    x = 3 * np.sin(5 * T)
    assert gd.rms(x) == pytest.approx(3 / math.sqrt(2), rel=1e-12)
    assert gd.kurtosis(x) == pytest.approx(1.5, rel=1e-12)
    assert gd.crest_factor(x) == pytest.approx(math.sqrt(2), rel=1e-12)
    assert gd.fm0(np.sin(49 * T), 49) == pytest.approx(2.0, rel=1e-9)


def test_sine_with_one_impulse():
    x = np.sin(49 * T) + 0.3 * np.sin(T)
    y = x.copy()
    y[500] += 3.0
    hx, hy = gd.indicators(x, 49), gd.indicators(y, 49)
    assert gd.rms(gd.difference(x, 49)) < 1e-12  # the tone alone leaves no difference signal
    assert hy["fm4"] > 50
    assert hy["m8a"] > hy["m6a"] > hy["fm4"]
    assert hy["energy_ratio"] > 10 * max(hx["energy_ratio"], 1e-9)
    assert hy["kurtosis"] > hx["kurtosis"] and hy["crest_factor"] > hx["crest_factor"]
    # The difference signal of the tone plus spike is the spike less its removed orders.
    d = gd.difference(y, 49)
    assert np.argmax(np.abs(d)) == 500


def test_gaussian_noise():
    x = np.random.default_rng(1).standard_normal(200_000)
    assert gd.kurtosis(x) == pytest.approx(3.0, abs=0.05)
    runs = [np.random.default_rng(k).standard_normal(N) for k in range(5)]
    assert gd.na4(runs) == pytest.approx(3.0, abs=0.6)


def test_difference_signal_removes_what_it_should():
    regular_part = 2 * np.sin(T) + 0.5 * np.cos(7 * T) + np.sin(49 * T) + 0.3 * np.cos(98 * T) + 0.2 * np.sin(51 * T)
    assert gd.rms(gd.difference(regular_part, 49)) < 1e-12
    x = np.sin(49 * T) + 0.25 * np.sin(20 * T)
    assert np.allclose(gd.difference(x, 49), 0.25 * np.sin(20 * T), atol=1e-12)


def test_synchronous_average_recovers_an_angle_locked_signal_and_averages_out_the_rest():
    t = np.arange(0, 2.0, 1e-5)
    angle = 80 * t + 0.02 * np.sin(30 * t)
    locked = np.sin(49 * angle)
    other = 0.5 * np.sin(2 * np.pi * 333.3 * t)  # not synchronous with the shaft
    sa, revs = gd.synchronous_average(angle, locked + other, 512)
    assert revs >= 24
    grid = 2 * np.pi * np.arange(512) / 512
    assert np.max(np.abs(sa - np.sin(49 * grid))) < 0.05


def test_auc():
    assert gd.auc([1, 2, 3], [4, 5, 6]) == 1.0
    assert gd.auc([1, 2, 3], [1, 2, 3]) == 0.5
    assert gd.auc([4, 5], [1, 2]) == 0.0


SA_NAMES = ["sa.revolutions", "sa.rms", "sa.kurtosis", "sa.crest_factor", "sa.fm0", "sa.fm4", "sa.m6a", "sa.m8a", "sa.energy_ratio"]


def _sa_run(fmu_path, h, extra=()):
    settle, revs = 0.05, 3
    stop = settle + (revs + 1.2) * 2 * np.pi / (2 * np.pi * 40 * 17 / 49)
    start = {"fault.diameter": 2.5e-3, "sa.settle_time": settle} | dict(extra)
    return simulate_fmu(fmu_path, stop_time=stop, output_interval=h, start_values=start,
                        output=["gear.angle", "vibration.acceleration_y"] + gd.SENSOR_OUTPUTS + SA_NAMES), settle, revs


@pytest.mark.parametrize("h", [4e-5, 8e-6, 2e-5], ids=["25kHz", "every-solver-step", "50kHz"])
def test_online_indicators_equal_the_python_average_of_the_sensor_samples_at_any_output_rate(fmu_path, h):
    # One definition (docs/model.md §9): the FMU averages its sensor's samples, and the outputs
    # carry each sample, so the Python average of the samples read at 25 kHz, at every solver
    # step or at 50 kHz is the FMU's own.
    r, settle, revs = _sa_run(fmu_path, h)
    sa, n = gd.sensor_average(r["sensor.time"], r["sensor.angle"], r["sensor.acceleration"], 1024, settle)
    assert n == r["sa.revolutions"][-1] >= revs
    py = gd.indicators(sa, 49)
    for k, v in py.items():
        assert r[f"sa.{k}"][-1] == pytest.approx(v, rel=1e-9), k


def test_the_average_does_not_depend_on_the_output_rate(fmu_path):
    a, _, _ = _sa_run(fmu_path, 4e-5)
    b, _, _ = _sa_run(fmu_path, 8e-6)
    for k in SA_NAMES:
        assert a[k][-1] == b[k][-1], k


def test_reading_slower_than_the_sensor_is_refused(fmu_path):
    r, settle, _ = _sa_run(fmu_path, 1e-4)
    with pytest.raises(ValueError, match="sensor samples are missing"):
        gd.sensor_average(r["sensor.time"], r["sensor.angle"], r["sensor.acceleration"], 1024, settle)
    # Every other sample read (80 us against 40 us) is refused too, not taken for a slower sensor.
    r, settle, _ = _sa_run(fmu_path, 8e-5)
    with pytest.raises(ValueError, match="sensor samples are missing"):
        gd.sensor_samples(r["sensor.time"], r["sensor.angle"], r["sensor.acceleration"])


def test_sensor_samples_are_the_mean_acceleration_over_their_period(fmu_path):
    # The integrating sensor's sample is the mean of vibration.acceleration_y over its period:
    # against a trapezoidal mean of the point values read at every solver step (8 us, five per
    # 40 us period), within the trapezoid's error.
    r, _, _ = _sa_run(fmu_path, 8e-6)
    t, a, v = gd.sensor_samples(r["sensor.time"], r["sensor.angle"], r["sensor.acceleration"])
    acc = r["vibration.acceleration_y"]
    idx = np.searchsorted(r["time"], t - 1e-12)
    mean = np.array([np.trapezoid(acc[i - 5:i + 1], r["time"][i - 5:i + 1]) / 4e-5 for i in idx[10:]])
    err = np.sqrt(np.mean((mean - v[10:]) ** 2)) / np.sqrt(np.mean(v[10:] ** 2))
    assert err < 0.05, err


def test_point_samples_at_every_solver_step_are_the_average_up_to_0_3_0(fmu_path):
    # sensor.sample_rate = 0: the point value at every internal step is the sample (0.3.0's
    # definition, which its references keep).
    r, settle, revs = _sa_run(fmu_path, 8e-6, {"sensor.sample_rate": 0.0})
    i0 = gd.settle_index(r["time"], settle)
    sa, n = gd.synchronous_average(r["gear.angle"][1:], r["vibration.acceleration_y"][1:], 1024, r["gear.angle"][i0])
    assert n == r["sa.revolutions"][-1] >= revs
    py = gd.indicators(sa, 49)
    for k, v in py.items():
        assert r[f"sa.{k}"][-1] == pytest.approx(v, rel=1e-6), k
