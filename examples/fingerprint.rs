//! A fingerprint of every output bit of the step kernel, in seconds: for a refactor or an
//! optimisation of the kernel, run it before and after; the two must print the same lines
//! (docs/contributing.md, "Changing the step kernel"). It does not replace the committed
//! references (tests/reference/, checked through the FMU by the test command): it is the quick
//! look between edits.
//!   cargo run --release -q --example fingerprint
//!
//! Each case runs 0.1 s under inputs that change every few communication steps (a speed ramp, a
//! torque step), reads every output after each, and folds their bits (FNV-1a over `to_bits`).
use geardyn::model::parameters::ContactModel;
use geardyn::model::{Inputs, Outputs, Parameters, Simulation};

fn fold(h: &mut u64, x: f64) {
    for b in x.to_bits().to_le_bytes() {
        *h ^= b as u64;
        *h = h.wrapping_mul(0x100_0000_01b3);
    }
}

/// Every output's bits.
fn fold_outputs(h: &mut u64, o: &Outputs) {
    let arrays = [o.pinion_bearing_force, o.gear_bearing_force, o.pinion_acceleration, o.gear_acceleration, o.vibration_acceleration];
    for x in arrays.iter().flatten() {
        fold(h, *x);
    }
    for x in [
        o.time,
        o.mesh_contact_angle,
        o.mesh_force,
        o.mesh_stiffness,
        o.mesh_transmission_error,
        o.fault_displacement_error,
        o.fault_contact_angle,
        o.pinion_angle,
        o.pinion_speed,
        o.gear_angle,
        o.gear_speed,
        o.brake_speed,
        o.motor_torque,
        o.damping_power,
        o.mesh_pairs_in_contact as f64,
    ] {
        fold(h, x);
    }
}

fn run(p: Parameters) -> (u64, usize) {
    let mut sim = Simulation::new(p).expect("valid case");
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let (mut sensor, mut n) = (0.0, 0);
    for k in 0..2500 {
        // 4e-5 s communication steps, a slow speed ramp and a torque step at 0.05 s.
        let inputs = Inputs {
            motor_speed: Inputs::default().motor_speed * (1.0 + 1e-4 * (k / 5) as f64),
            brake_torque: if k < 1250 { 10.0 } else { 20.0 },
        };
        sim.advance_observed(4e-5, inputs, |s| {
            sensor += s.sensor_acceleration() + s.sensor_velocity() + s.gear_angle();
            n += s.drive_contact() as usize;
        })
        .expect("finite");
        fold_outputs(&mut h, &sim.outputs());
    }
    fold(&mut h, sensor);
    // What the build derives from the drawn gears: the inspection's classes and the pair's
    // kinematic error.
    for pinion in [true, false] {
        fold(&mut h, sim.inspected_grade(pinion).map_or(-1.0, |c| c as f64));
    }
    fold(&mut h, sim.kinematic_error());
    (h, n)
}

/// The motor turned back and forth and a snapshot restored in the middle: the mesh index falls
/// and rises, and the step buffers meet positions from before the restore.
fn run_reversing(p: Parameters) -> u64 {
    let mut sim = Simulation::new(p).expect("valid case");
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let speed = Inputs::default().motor_speed;
    let mut snapshot = None;
    for k in 0..1500 {
        // Forward, then backward past the start (the index goes negative), then forward again.
        let sign = if k < 300 {
            1.0
        } else if k < 1000 {
            -1.0
        } else {
            1.0
        };
        if k == 200 {
            snapshot = Some(*sim.state());
        }
        if k == 1200 {
            sim.set_state(snapshot.take().expect("taken at step 200"));
        }
        sim.advance(4e-5, Inputs { motor_speed: sign * speed, brake_torque: 10.0 }).expect("finite");
        fold_outputs(&mut h, &sim.outputs());
    }
    h
}

/// The per-seed build's bits: every node of both gears' tables and every value of both gears'
/// inspection (the draw's at level 1 and a fresh one), over seeds, grades and draw settings.
fn build_fingerprint() -> u64 {
    use geardyn::model::as_manufactured::DeviationLevel;
    use geardyn::model::gear_flanks::GearFlanks;
    use geardyn::model::parameters::ProfileModel;
    use geardyn::model::profile_deviation::ProfileDeviations;
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for seed in 0..12u64 {
        let set = if seed < 8 { Parameters::set_a() } else { Parameters::set_b() };
        let mut p = set.with_grade(4 + (seed % 8) as u32).with_seed(seed);
        p.deviation_level = if seed % 3 == 1 { DeviationLevel::Top } else { DeviationLevel::Uniform };
        p.pitch_deviations = seed % 4 != 2;
        p.roughness_spline = seed % 5 != 3;
        if seed == 11 {
            p = p.with_profile_model(ProfileModel::Paper);
        }
        let d = ProfileDeviations::new(&p).expect("valid case");
        for (pinion, g) in [(true, &d.pinion), (false, &d.gear)] {
            for k in 0..g.teeth() {
                d.table(pinion, k).values().iter().for_each(|&v| fold(&mut h, v));
            }
            let mut inspections = vec![d.inspection(pinion)];
            if let GearFlanks::AsManufactured(m) = g {
                inspections.push(m.unit_inspection().clone());
            }
            // Debug prints every f64 as its shortest round trip: the bits, as text.
            for b in format!("{inspections:?}").bytes() {
                h ^= b as u64;
                h = h.wrapping_mul(0x100_0000_01b3);
            }
        }
    }
    h
}

fn main() {
    let a = Parameters::set_a();
    let mut linear = a.clone().with_fault(3e-3);
    linear.contact_model = ContactModel::Linear;
    let mut no_corner = a.clone().with_fault(3e-3);
    no_corner.corner_contact = false;
    let mut second = a.clone().with_fault(3e-3);
    second.solver_order = 2;
    let cases = [
        ("set A, d = 3 mm (the default case)", a.clone().with_fault(3e-3)),
        ("set A healthy", a.clone()),
        ("set A linear law, d = 3 mm", linear),
        ("set A without corner contact, d = 3 mm", no_corner),
        ("set A second order, d = 3 mm", second),
        ("set B, d = 1 mm, seed 7", Parameters::set_b().with_fault(1e-3).with_seed(7)),
    ];
    for (name, p) in cases {
        let (h, n) = run(p);
        println!("{h:016x} {n:6}  {name}");
    }
    let h = run_reversing(a.with_fault(3e-3));
    println!("{h:016x} {:>6}  set A, d = 3 mm, the motor reversed and a snapshot restored", "-");
    println!("{:016x} {:>6}  the per-seed build: tables and inspections of 12 drawn pairs", build_fingerprint(), "-");
}
