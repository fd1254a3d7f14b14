"""The paper's Figure 3 through the FMU (docs/model.md §4.2): over the faulty pair's passage the
peak displacement error (Figure 3a) and the swing of the contact angle (Figure 3b, max - min)
both grow strictly with the cut's diameter. Gear tooth 0, the faulty one, enters the mesh at t = 0."""
import numpy as np
from fmpy import simulate_fmu

DIAMETERS = [1.5e-3, 2.5e-3, 3.0e-3, 3.5e-3, 4.0e-3]


def passage(fmu_path, d):
    r = simulate_fmu(fmu_path, stop_time=4e-3, output_interval=2.5e-6, start_values={"fault.diameter": d},
                     output=["fault.displacement_error", "fault.contact_angle"])
    return r["fault.displacement_error"], r["fault.contact_angle"]


def test_peak_error_and_contact_angle_swing_grow_with_the_diameter(fmu_path):
    peaks, swings = [], []
    for d in DIAMETERS:
        err, angle = passage(fmu_path, d)
        peaks.append(float(-err.min()))
        swings.append(float(np.degrees(angle.max() - angle.min())))
    print("peak error [um]:", [round(p * 1e6, 1) for p in peaks], "contact-angle swing [deg]:", [round(s, 2) for s in swings])
    assert all(b > a for a, b in zip(peaks, peaks[1:])), peaks
    assert all(b > a for a, b in zip(swings, swings[1:])), swings
    # Small cut: the sum of the two flanks' sagittas over the cut (52.1 um for 1.5 mm on set A).
    assert abs(peaks[0] - 52.1e-6) < 0.05 * 52.1e-6, peaks[0]


def test_a_healthy_gear_reports_alpha_and_no_error(fmu_path):
    err, angle = passage(fmu_path, 0.0)
    assert np.all(err == 0.0)
    assert np.allclose(angle, np.radians(20.0), rtol=0, atol=1e-12)
