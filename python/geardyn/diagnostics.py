"""Vibration diagnostics on plain sampled signals (docs/model.md §9, docs/model.md appendix F).

The same definitions as the FMU's online indicators (src/diagnostics). The FMU averages its
sensor's samples (docs/model.md §9): read `sensor.time`, `sensor.angle` and `sensor.acceleration`
at any output rate at or above `sensor.sample_rate`, and `sensor_average` gives the FMU's own
average, whose `indicators` equal its `sa.*` values.

- sensor_samples(time, angle, value): the sensor's samples from outputs read at any such rate;
- sensor_average(time, angle, value, points, settle_time): the FMU's synchronous average;
- synchronous_average(angle, values, points, start_angle): angle-domain average over the whole
  revolutions from the first one starting at or after start_angle;
- rms, kurtosis, crest_factor, normalised_moment;
- residual, difference, regular signals (orders removed in the spectrum of one revolution);
- fm0, indicators (RMS, kurtosis, crest factor, FM0, FM4, M6A, M8A, energy ratio), na4.
"""
import math

import numpy as np

SHAFT_ORDERS = 7
DIFFERENCE_SIDEBANDS = 2


def synchronous_average(angle, values, points=1024, start_angle=None):
    """Average of `values` resampled at `points` angles per revolution of the shaft `angle` (rad).

    Revolutions count from the first whole one starting at or after start_angle, as long as all
    their grid angles lie within the samples. Returns (average, revolutions), or (None, 0).
    """
    angle = np.asarray(angle, dtype=float)
    values = np.asarray(values, dtype=float)
    start = angle[0] if start_angle is None else max(start_angle, angle[0])
    first = math.ceil(start / (2 * math.pi))
    p = np.arange(points) / points
    revs = []
    r = 0
    while 2 * math.pi * ((first + r) + (points - 1) / points) <= angle[-1]:
        targets = 2 * math.pi * ((first + r) + p)
        revs.append(np.interp(targets, angle, values))
        r += 1
    if not revs:
        return None, 0
    return np.sum(revs, axis=0) / len(revs), len(revs)


SENSOR_OUTPUTS = ["sensor.time", "sensor.angle", "sensor.acceleration"]


def sensor_samples(time, angle, value, rate=25_000.0):
    """The sensor's samples from the outputs `sensor.time`, `sensor.angle`, `sensor.acceleration`
    read at a master's output points: each sample once, in order. The outputs hold the latest
    sample, so reading faster than the sensor repeats it; reading slower loses samples, which is
    refused (the average would no longer be the FMU's). `rate` is the FMU's sensor.sample_rate
    (default 25 kHz, its default): it cannot be inferred from the samples read, since reading
    every other sample looks like a sensor at half the rate. Returns (time, angle, value) arrays."""
    time, angle, value = (np.asarray(x, dtype=float) for x in (time, angle, value))
    keep = time > 0
    keep[1:] &= time[1:] != time[:-1]
    time, angle, value = time[keep], angle[keep], value[keep]
    gaps = np.diff(np.rint(time * rate))
    if len(gaps) and gaps.max() > 1:
        raise ValueError(f"sensor samples are missing: {int(np.sum(gaps - 1))} of {int(np.sum(gaps)) + 1} were not read; "
                         f"read the outputs at least as often as sensor.sample_rate ({rate:g} Hz)")
    return time, angle, value


def sensor_average(time, angle, value, points=1024, settle_time=0.3, rate=25_000.0):
    """The FMU's online synchronous average of its sensor's samples (docs/model.md §9): from the
    first whole revolution starting at the first sample at or after the settling time. Takes the
    outputs as read (see sensor_samples). Returns (average, revolutions), or (None, 0)."""
    t, a, v = sensor_samples(time, angle, value, rate)
    if len(t) < 2:
        return None, 0
    i0 = settle_index(t, settle_time)
    if t[i0] + 1e-12 * max(1.0, abs(t[i0])) < settle_time:
        return None, 0
    # The sample before the first one after settling is where the FMU's interpolation starts.
    lo = max(i0 - 1, 0)
    return synchronous_average(a[lo:], v[lo:], points, a[i0])


def settle_index(time, settle_time):
    """First sample at or after the settling time (the FMU's rule)."""
    time = np.asarray(time)
    return int(np.argmax(time + 1e-12 * np.maximum(1.0, np.abs(time)) >= settle_time))


def rms(x):
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x * x)))


def normalised_moment(x, k):
    """N^(k/2-1) sum (x-m)^k / (sum (x-m)^2)^(k/2): k = 4 kurtosis (3 Gaussian, 1.5 sine)."""
    x = np.asarray(x, dtype=float)
    d = x - x.mean()
    n = len(x)
    return float(n ** (k // 2 - 1) * np.sum(d**k) / np.sum(d * d) ** (k // 2))


def kurtosis(x):
    return normalised_moment(x, 4)


def crest_factor(x):
    x = np.asarray(x, dtype=float)
    return float(np.max(np.abs(x)) / rms(x))


def _mesh_related(k, mesh_order, sidebands):
    h = (k + mesh_order // 2) // mesh_order
    return h >= 1 and abs(k - h * mesh_order) <= sidebands


def _filtered(x, mesh_order, keep):
    """keep: ('without', sidebands) or 'regular'."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    spec = np.fft.fft(x)
    for k in range(n // 2 + 1):
        shaft = 1 <= k <= SHAFT_ORDERS
        if keep == "regular":
            kept = shaft or _mesh_related(k, mesh_order, 1)
        else:
            kept = k != 0 and not shaft and not _mesh_related(k, mesh_order, keep[1])
        if not kept:
            spec[k] = 0
            if k != 0 and k != n - k:
                spec[n - k] = 0
    return np.real(np.fft.ifft(spec))


def residual(x, mesh_order):
    """Without shaft orders 1..7 and the mesh harmonics."""
    return _filtered(x, mesh_order, ("without", 0))


def difference(x, mesh_order):
    """Also without two sidebands on each side of every mesh harmonic."""
    return _filtered(x, mesh_order, ("without", DIFFERENCE_SIDEBANDS))


def regular(x, mesh_order):
    """Only shaft orders 1..7, mesh harmonics and their first sidebands."""
    return _filtered(x, mesh_order, "regular")


def fm0(x, mesh_order):
    """Peak-to-peak over the sum of the mesh harmonics' amplitudes (Stewart 1977)."""
    x = np.asarray(x, dtype=float)
    n = len(x)
    spec = np.fft.fft(x)
    amp = sum(abs(spec[k]) * (1 if 2 * k == n else 2) / n for k in range(mesh_order, n // 2 + 1, mesh_order))
    return float((x.max() - x.min()) / amp)


def indicators(x, mesh_order):
    d = difference(x, mesh_order)
    return {
        "rms": rms(x),
        "kurtosis": kurtosis(x),
        "crest_factor": crest_factor(x),
        "fm0": fm0(x, mesh_order),
        "fm4": kurtosis(d),
        "m6a": normalised_moment(d, 6),
        "m8a": normalised_moment(d, 8),
        "energy_ratio": rms(d) / rms(regular(x, mesh_order)),
    }


def na4(residuals):
    """NA4 of the last run: its residual's 4th central moment over the square of the residual
    variance averaged over the ensemble so far (Zakrajsek, Townsend & Decker 1993)."""
    rs = [np.asarray(r, dtype=float) for r in residuals]
    last = rs[-1]
    mean_var = np.mean([np.mean((r - r.mean()) ** 2) for r in rs])
    return float(np.mean((last - last.mean()) ** 4) / mean_var**2)


def auc(healthy, faulty):
    """Area under the ROC curve of an indicator, faulty against healthy (ties count half)."""
    h = np.asarray(healthy, dtype=float)[:, None]
    f = np.asarray(faulty, dtype=float)[None, :]
    return float(np.mean((f > h) + 0.5 * (f == h)))


def clopper_pearson(k, n, level=0.95):
    """Exact (Clopper-Pearson) binomial confidence interval of a proportion k/n: (low, high).
    With n = 0 the whole [0, 1]."""
    from scipy.stats import beta

    if n == 0:
        return 0.0, 1.0
    a = (1 - level) / 2
    low = 0.0 if k == 0 else float(beta.ppf(a, k, n - k + 1))
    high = 1.0 if k == n else float(beta.ppf(1 - a, k + 1, n - k))
    return low, high
