//! The packed FMU through a second, independent importer: fmi-rs (`fmi` crate). It must give the
//! same outputs as fmpy for the same inputs and seed, bit for bit.
//! Needs target/fmu/GearDyn.fmu and the Python environment: `./test.sh` builds both and runs it.
use geardyn::maths;
use std::path::{Path, PathBuf};
use std::process::Command;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::import;

const STEPS: usize = 400;
const H: f64 = 4e-5;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// (vr of vibration.acceleration_y, mesh.force, gear.angle), from the checked-in XML via the table.
fn vrs() -> [u32; 3] {
    let t = <geardyn::fmu::GearDynFmu as geardyn::fmi_layer::CoSimulation>::table();
    ["vibration.acceleration_y", "mesh.force", "gear.angle"].map(|n| t.vars()[t.index(n)].vr)
}

fn with_fmi_rs(fmu: &PathBuf) -> Vec<[f64; 3]> {
    let imp: Fmi2Import = import::from_path(fmu).expect("fmi-rs imports GearDyn.fmu");
    let mut cs = imp.instantiate_cs("fmi-rs", false, false).expect("instantiate");
    let t = <geardyn::fmu::GearDynFmu as geardyn::fmi_layer::CoSimulation>::table();
    let vr = |n: &str| t.vars()[t.index(n)].vr;
    cs.setup_experiment(None, 0.0, None).unwrap();
    cs.enter_initialization_mode().unwrap();
    cs.set_integer(&[vr("seed")], &[3]).unwrap();
    cs.set_real(&[vr("fault.diameter"), vr("brake.torque")], &[1.5e-3, 12.0]).unwrap();
    cs.exit_initialization_mode().unwrap();
    let mut out = Vec::with_capacity(STEPS);
    let mut time = 0.0;
    for k in 0..STEPS {
        if k == STEPS / 2 {
            cs.set_real(&[vr("motor.speed")], &[2.0 * std::f64::consts::PI * 42.0]).unwrap();
        }
        cs.do_step(time, H, true).unwrap();
        time += H;
        let mut v = [0.0; 3];
        cs.get_real(&vrs(), &mut v).unwrap();
        out.push(v);
    }
    cs.terminate().unwrap();
    out
}

const FMPY: &str = r#"
import math, sys
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave
fmu, steps, h = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
vrs = [int(x) for x in sys.argv[4:7]]
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier="GearDyn", instanceName="fmpy")
s.instantiate()
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
s.setInteger([vr["seed"]], [3])
s.setReal([vr["fault.diameter"], vr["brake.torque"]], [1.5e-3, 12.0])
s.exitInitializationMode()
t = 0.0
for k in range(steps):
    if k == steps // 2:
        s.setReal([vr["motor.speed"]], [2 * math.pi * 42.0])
    s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    t += h
    print(" ".join(x.hex() for x in s.getReal(vrs)))
s.terminate()
"#;

fn with_fmpy(fmu: &Path) -> Vec<[f64; 3]> {
    let python = std::env::var("GEARDYN_PYTHON").map(PathBuf::from).unwrap_or_else(|_| root().join(".venv/bin/python"));
    let [a, b, c] = vrs();
    let out = Command::new(&python)
        .args(["-c", FMPY, fmu.to_str().unwrap(), &STEPS.to_string(), &format!("{H:?}"), &a.to_string(), &b.to_string(), &c.to_string()])
        .output()
        .unwrap_or_else(|e| panic!("cannot run {} (set GEARDYN_PYTHON or run ./test.sh): {e}", python.display()));
    assert!(out.status.success(), "fmpy run failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split(' ').map(hex_to_f64).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

/// Python's float.hex() text back to the exact f64.
fn hex_to_f64(s: &str) -> f64 {
    let (neg, s) = s.strip_prefix('-').map_or((false, s), |r| (true, r));
    if s == "0x0.0p+0" {
        return if neg { -0.0 } else { 0.0 };
    }
    let s = s.strip_prefix("0x").expect("hex float");
    let (mant, exp) = s.split_once('p').unwrap();
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    let mut bits: u64 = u64::from_str_radix(int, 16).unwrap();
    for ch in frac.chars() {
        bits = (bits << 4) | ch.to_digit(16).unwrap() as u64;
    }
    // Scale by powers of two in stages: each is exact, and 2^-1074 itself is not a powi result.
    let mut e = exp.parse::<i32>().unwrap() - 4 * frac.len() as i32;
    let mut v = bits as f64;
    while e < -500 {
        v *= maths::powi(2f64, -500);
        e += 500;
    }
    while e > 500 {
        v *= maths::powi(2f64, 500);
        e -= 500;
    }
    v *= maths::powi(2f64, e);
    if neg {
        -v
    } else {
        v
    }
}

#[test]
#[ignore = "needs target/fmu/GearDyn.fmu and the Python venv: run ./test.sh"]
fn fmi_rs_and_fmpy_give_the_same_outputs_bit_for_bit() {
    let fmu = root().join("target/fmu/GearDyn.fmu");
    assert!(fmu.exists(), "{} is missing: cargo run --release -p fmu-build", fmu.display());
    let (a, b) = (with_fmi_rs(&fmu), with_fmpy(&fmu));
    assert_eq!(a.len(), STEPS);
    assert_eq!(b.len(), STEPS);
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "step {k}: fmi-rs {x:?} vs fmpy {y:?}");
    }
    // And the run is not trivial: the gear turned and the mesh carried load.
    assert!(a[STEPS - 1][2] > 0.1 && a.iter().any(|v| v[1] > 100.0));
}

#[test]
fn hex_floats_read_back_exactly() {
    for x in [1.0f64, -0.1, 123.456e-7, 0.0, 5e-324, f64::MAX] {
        let text = py_hex(x);
        assert_eq!(hex_to_f64(&text).to_bits(), x.to_bits(), "{text}");
    }
}

/// float.hex() as Python writes it, for the self-check above.
fn py_hex(x: f64) -> String {
    if x == 0.0 {
        return if x.is_sign_negative() { "-0x0.0p+0".into() } else { "0x0.0p+0".into() };
    }
    let bits = x.to_bits();
    let sign = if x < 0.0 { "-" } else { "" };
    let exp = ((bits >> 52) & 0x7ff) as i32;
    let mant = bits & ((1u64 << 52) - 1);
    let (lead, e) = if exp == 0 { (0, -1022) } else { (1, exp - 1023) };
    let frac = format!("{mant:013x}");
    let frac = frac.trim_end_matches('0');
    let frac = if frac.is_empty() { "0" } else { frac };
    format!("{sign}0x{lead}.{frac}p{}{e}", if e >= 0 { "+" } else { "" })
}

/// The same run as `with_fmi_rs` through fmi-rs's FMI 3.0 import of GearDyn3.fmu, and at the end
/// sa.waveform and sa.rms.
fn with_fmi_rs_fmi3(fmu: &PathBuf) -> (Vec<[f64; 3]>, Vec<f64>, f64) {
    use fmi::fmi3::import::Fmi3Import;
    use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
    let imp: Fmi3Import = import::from_path(fmu).expect("fmi-rs imports GearDyn3.fmu");
    let mut cs = imp.instantiate_cs("fmi-rs", false, false, false, false, &[]).expect("instantiate");
    let t = <geardyn::fmu::GearDynFmu as geardyn::fmi_layer::CoSimulation>::table();
    let vr = |n: &str| t.vars()[t.index(n)].vr;
    cs.enter_initialization_mode(None, 0.0, None).unwrap();
    cs.set_int32(&[vr("seed")], &[3]).unwrap();
    // The average from the start (no settling): it has whole revolutions within the run below.
    // The physics does not depend on it.
    cs.set_float64(&[vr("fault.diameter"), vr("brake.torque"), vr("sa.settle_time")], &[1.5e-3, 12.0, 0.0]).unwrap();
    cs.exit_initialization_mode().unwrap();
    let mut out = Vec::with_capacity(STEPS);
    let mut time = 0.0;
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    for k in 0..STEPS {
        if k == STEPS / 2 {
            cs.set_float64(&[vr("motor.speed")], &[2.0 * std::f64::consts::PI * 42.0]).unwrap();
        }
        cs.do_step(time, H, true, &mut event, &mut terminate, &mut early, &mut last).unwrap();
        assert!(!event && !terminate && !early, "step {k}: no event, no termination, no early return");
        time += H;
        assert_eq!(last, time, "lastSuccessfulTime is the step's end");
        let mut v = [0.0; 3];
        cs.get_float64(&vrs(), &mut v).unwrap();
        out.push(v);
    }
    // On to two whole gear revolutions (13.9 rev/s), then the arrays against their scalars.
    for _ in STEPS..4000 {
        cs.do_step(time, H, true, &mut event, &mut terminate, &mut early, &mut last).unwrap();
        time += H;
    }
    let arrays = t.arrays();
    let by_name = |n: &str| arrays.iter().find(|a| a.name == n).expect(n).vr;
    let mut waveform = vec![0.0; 1024];
    cs.get_float64(&[by_name("sa.waveform")], &mut waveform).unwrap();
    let (mut vector, mut scalars) = ([0.0; 3], [0.0; 3]);
    cs.get_float64(&[by_name("pinion.bearing_force")], &mut vector).unwrap();
    cs.get_float64(&["x", "y", "z"].map(|c| vr(&format!("pinion.bearing_force_{c}"))), &mut scalars).unwrap();
    assert_eq!(vector.map(f64::to_bits), scalars.map(f64::to_bits), "the vector is its scalars");
    let (mut rms, mut revolutions) = ([0.0], [0]);
    cs.get_float64(&[vr("sa.rms")], &mut rms).unwrap();
    cs.get_int32(&[vr("sa.revolutions")], &mut revolutions).unwrap();
    assert!(revolutions[0] >= 1, "{revolutions:?}");
    cs.terminate().unwrap();
    (out, waveform, rms[0])
}

#[test]
#[ignore = "needs target/fmu/GearDyn3.fmu: run ./test.sh"]
fn fmi_rs_runs_the_fmi3_fmu_as_the_fmi2_one_bit_for_bit() {
    let (fmu2, fmu3) = (root().join("target/fmu/GearDyn.fmu"), root().join("target/fmu/GearDyn3.fmu"));
    assert!(fmu3.exists(), "{} is missing: cargo run --release -p fmu-build", fmu3.display());
    let (a, (b, waveform, rms)) = (with_fmi_rs(&fmu2), with_fmi_rs_fmi3(&fmu3));
    assert_eq!(b.len(), STEPS);
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "step {k}: FMI 2.0 {x:?} vs FMI 3.0 {y:?}");
    }
    // sa.waveform is the average sa.rms is the RMS of (docs/model.md §9), and not a flat line.
    let rms_of_waveform = (waveform.iter().map(|w| w * w).sum::<f64>() / waveform.len() as f64).sqrt();
    assert!((rms_of_waveform - rms).abs() < 1e-12 * rms && rms > 1.0, "{rms_of_waveform} vs sa.rms {rms}");
    let (lo, hi) = waveform.iter().fold((f64::MAX, f64::MIN), |(a, b), &w| (a.min(w), b.max(w)));
    assert!(hi - lo > rms, "the waveform varies over the revolution");
}
