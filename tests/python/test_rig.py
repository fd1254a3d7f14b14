"""The test rig as a co-simulation (docs/rig.md): Motor.fmu and Brake.fmu on their own, then the
whole rig through fmpy's SSP master and through the container FMU built from the same SSP."""
import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from geardyn import rig
from geardyn.paths import fmu

TEETH = (17, 49)
STOP = rig.SETTLE + 1.3  # settled window of more than z_p gear revolutions (1.22 s)
STEP = 1e-4


@pytest.mark.parametrize("name", ["Motor", "Brake", "GearDyn"])
def test_each_fmu_passes_fmpy_validation(name):
    assert validate_fmu(str(fmu(name))) == []


def test_motor_holds_its_set_point_under_a_constant_load_torque():
    for load in [0.0, 3.47, 12.0]:
        r = simulate_fmu(str(fmu("Motor")), stop_time=3.0, step_size=1e-3, output_interval=1e-3,
                         start_values={"shaft_torque": load}, output=["speed", "electromagnetic_torque", "speed_reference"])
        speed, set_point = r["speed"][-1], r["speed_reference"][-1]
        assert abs(speed - set_point) < 1e-3 * set_point, (load, speed, set_point)
        assert abs(r["electromagnetic_torque"][-1] - load) < 0.01 * max(load, 1.0)


def test_motor_refuses_a_rated_point_above_synchronous_speed():
    with pytest.raises(FMICallException):
        simulate_fmu(str(fmu("Motor")), stop_time=0.01, step_size=1e-3, start_values={"rated_speed": 2 * math.pi * 26})


def test_brake_reaches_its_set_point_with_its_time_constant():
    tau, set_point, speed = 0.05, 10.0, 87.0
    r = simulate_fmu(str(fmu("Brake")), stop_time=0.5, step_size=1e-3, output_interval=1e-3,
                     start_values={"speed": speed, "initial_speed": speed, "time_constant": tau, "torque_setpoint": set_point},
                     output=["electromagnetic_torque", "torque"])
    at_tau = np.interp(tau, r["time"], r["electromagnetic_torque"])
    assert abs(at_tau - set_point * (1 - math.exp(-1))) < 1e-3 * set_point
    assert abs(r["torque"][-1] - set_point) < 0.01 * set_point, "the coupling carries the set-point in steady state"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    work = tmp_path_factory.mktemp("rig")
    ssp = rig.run_ssp(rig.SSP, STOP, STEP)
    cont = rig.run_container(rig.container(rig.SSP, STEP, work), STOP, STEP)
    half = rig.run_ssp(rig.SSP, STOP, STEP / 2)
    box3 = rig.container_fmi3(rig.SSP, STEP, work)
    assert validate_fmu(str(box3)) == []
    cont3 = rig.run_container(box3, STOP, STEP)
    return {"ssp": ssp, "container": cont, "half": half, "container3": cont3}


@pytest.mark.parametrize("engine", ["ssp", "container", "container3"])
def test_the_rig_settles_at_40_rps_and_carries_the_brake_torque_through_the_gear_ratio(runs, engine):
    s = rig.summary(runs[engine])
    assert abs(s["drive.speed"] - rig.SPEED) < 0.005 * rig.SPEED, s
    expected = s["load.torque"] * TEETH[0] / TEETH[1]
    assert abs(s["gearbox.motor_torque"] - expected) < 0.01 * expected, s
    assert abs(s["load.torque"] - rig.BRAKE_TORQUE) < 0.01 * rig.BRAKE_TORQUE, s


def _structured(res, names):
    return np.array(list(zip(res["time"], *(res[n] for n in names))), dtype=[("time", float)] + [(n, float) for n in names])


def test_ssp_and_container_agree(runs):
    names = ["drive.speed", "gearbox.motor_torque", "load.torque", "gearbox.acceleration_y"]
    a, b = runs["ssp"], runs["container"]
    assert np.allclose(a["time"], b["time"], rtol=0, atol=1e-9)
    problems = validate_result(result=_structured(b, names), reference=_structured(a, names), t_start=STEP, t_stop=STOP - STEP)
    assert not problems, problems
    # Closer than the tolerance: both are Jacobi masters of the same FMUs.
    for n in names:
        assert np.max(np.abs(a[n] - b[n])) < 1e-6 * np.max(np.abs(a[n])), n


def test_the_fmi3_container_of_the_fmi3_fmus_gives_the_ssp_run_s_values(runs):
    # fmpy.container_fmu steps its components on the values exchanged at the last communication
    # point, as fmpy's SSP master does: the same values through the FMI 3.0 FMUs, equal to the
    # last bit (array_equal: the motor's power at rest is -0.0 in one and 0.0 in the other).
    a, b = runs["ssp"], runs["container3"]
    assert np.allclose(a["time"], b["time"], rtol=0, atol=1e-9)
    shown = [n for n in b if n != "time"]
    assert "gearbox.acceleration_y" in shown and "load.torque_setpoint" not in shown and len(shown) >= 15
    for n in shown:
        assert np.array_equal(a[n], b[n]), n


@pytest.mark.parametrize("engine", ["ssp", "container", "container3"])
def test_energy_motor_power_is_brake_power_plus_damping_loss(runs, engine):
    s = rig.summary(runs[engine])
    motor, brake, damping = s["drive.shaft_power"], s["load.power"], s["gearbox.damping_power"]
    assert damping > 0
    assert abs(motor - (brake + damping)) < 0.02 * motor, s


def test_halving_the_communication_step_changes_speed_and_sa_rms_little(runs):
    a, b = rig.summary(runs["ssp"]), rig.summary(runs["half"])
    assert a["sa_revolutions"] >= TEETH[0] and b["sa_revolutions"] == a["sa_revolutions"]
    assert abs(a["drive.speed"] - b["drive.speed"]) < 1e-3 * b["drive.speed"], (a, b)
    assert abs(a["sa_rms"] - b["sa_rms"]) < 0.02 * b["sa_rms"], (a, b)


def test_the_loop_goes_unstable_past_the_drive_shafts_mode():
    # The top torsional mode (drive rotor against pinion and gear on the input shaft) sets the
    # limit of the explicit coupling: fine at h 2 pi f = 0.5, lost by about 2.4.
    top = rig.torsional_modes()[-1]
    assert 700 < top < 800, top
    rows = {h: (mean, sd, err) for h, mean, sd, err in rig.step_sweep([1e-4, 6e-4], stop=1.6)}
    mean, sd, err = rows[1e-4]
    assert not err and sd < 1.0 and abs(mean - rig.SPEED) < 0.005 * rig.SPEED
    mean, sd, err = rows[6e-4]
    assert err or sd > 10 * rows[1e-4][1], rows


def test_the_rig_study_command_writes_its_figure_and_table(tmp_path):
    from geardyn import rig_study

    rig_study.main(["--out", str(tmp_path), "--step", "1e-4", "--no-sweep"])
    text = (tmp_path / "rig_study.md").read_text()
    assert (tmp_path / "rig_study.png").stat().st_size > 0
    rows = [line for line in text.splitlines() if line.startswith("| healthy") or line.startswith("| F3")]
    assert len(rows) == 4, text
    for row in rows:
        assert row.split("|")[3].strip() in ("40.000", "39.999", "40.001"), row  # settled speed, rps


def test_the_container_follows_a_brake_torque_profile_from_a_csv(tmp_path):
    # The rig as a reusable block: a load profile read from a CSV drives the container's input
    # load.torque_setpoint. A step from 10 to 20 N m raises the settled mean motor torque by
    # 10 x 17/49 N m (the gear ratio), within 1 %.
    from fmpy.util import read_csv

    t_step = rig.SETTLE + 0.8
    stop = t_step + 1.6
    profile = tmp_path / "load.csv"
    profile.write_text(f"time,load.torque_setpoint\n0,10\n{t_step},10\n{t_step},20\n{stop},20\n")
    box = rig.container(rig.SSP, STEP, tmp_path)
    r = rig.run_container(box, stop, STEP, input=read_csv(str(profile)))
    t, torque = r["time"], r["gearbox.motor_torque"]
    before = np.mean(torque[(t >= rig.SETTLE) & (t < t_step)])
    after = np.mean(torque[t >= t_step + 0.6])
    expected = 10.0 * TEETH[0] / TEETH[1]
    assert abs((after - before) - expected) < 0.01 * expected, (before, after)
    assert abs(np.mean(r["load.torque"][t >= t_step + 0.6]) - 20.0) < 0.2


def test_the_container_s_parameters_reach_the_embedded_fmus(tmp_path):
    # Each exposed parameter on its own against the default run: the drive's set-point settles
    # the rig at 30 rps; GearDyn's seed, fault, grades and contact law change its vibration (and
    # a value GearDyn refuses is refused through the container).
    box = rig.container(rig.SSP, STEP, tmp_path)
    stop = rig.SETTLE + 0.2
    base = rig.run_container(box, stop, STEP)["gearbox.acceleration_y"]
    slow = rig.run_container(box, rig.SETTLE + 0.4, STEP, start_values={"drive.speed_setpoint": 2 * math.pi * 30})
    w = slow["time"] >= rig.SETTLE
    assert abs(np.mean(slow["drive.speed"][w]) - 2 * math.pi * 30) < 0.005 * 2 * math.pi * 30
    for name, value in [("gearbox.seed", 7), ("gearbox.fault.diameter", 3e-3), ("gearbox.gear.grade", 6),
                        ("gearbox.pinion.grade", 6), ("gearbox.mesh.contact_model", 2)]:
        other = rig.run_container(box, stop, STEP, start_values={name: value})["gearbox.acceleration_y"]
        assert not np.array_equal(base, other), name
    same = rig.run_container(box, stop, STEP, start_values={"gearbox.seed": 0})["gearbox.acceleration_y"]
    assert np.array_equal(base, same), "the default seed reproduces the default run"
    with pytest.raises(FMICallException):
        rig.run_container(box, 0.01, STEP, start_values={"gearbox.gear.grade": 99})


def test_the_fmi3_container_s_inputs_and_parameters_reach_the_embedded_fmus(tmp_path):
    # The Float64 ones of EXPOSED: the drive's set-point settles the rig at 30 rps, the fault
    # changes the vibration, and a load profile on the input moves the torque.
    box = rig.container_fmi3(rig.SSP, STEP, tmp_path)
    slow = rig.run_container(box, rig.SETTLE + 0.4, STEP, start_values={"drive.speed_setpoint": 2 * math.pi * 30})
    w = slow["time"] >= rig.SETTLE
    assert abs(np.mean(slow["drive.speed"][w]) - 2 * math.pi * 30) < 0.005 * 2 * math.pi * 30
    stop = rig.SETTLE + 0.2
    base = rig.run_container(box, stop, STEP)["gearbox.acceleration_y"]
    faulty = rig.run_container(box, stop, STEP, start_values={"gearbox.fault.diameter": 3e-3})["gearbox.acceleration_y"]
    assert not np.array_equal(base, faulty)
    profile = np.array([(0.0, 10.0), (rig.SETTLE, 10.0), (rig.SETTLE, 20.0), (stop, 20.0)],
                       dtype=[("time", float), ("load.torque_setpoint", float)])
    loaded = rig.run_container(box, stop, STEP, input=profile)
    assert np.mean(loaded["load.torque"][-100:]) > 15.0
