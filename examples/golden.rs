//! Prints a hash of every output of a fixed run: a behaviour-preserving change must keep it.
//! Run: cargo run --release --example golden
use geardyn::model::{Inputs, Parameters, Simulation};
use std::hash::{Hash, Hasher};
fn main() {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    for (p, inp) in [
        (Parameters::set_a().with_fault(3e-3).with_seed(4), Inputs::default()),
        (Parameters::set_b().with_fault(1.5e-3), Inputs { motor_speed: 200.0, brake_torque: 25.0 }),
        (Parameters::set_a(), Inputs { motor_speed: -150.0, brake_torque: -10.0 }),
    ] {
        let mut p = p;
        // LEGACY=1: the model before corner contact and smooth roughness.
        if std::env::var("LEGACY").is_ok() {
            p.corner_contact = false;
            p.roughness_spline = false;
        }
        let mut sim = Simulation::with_inputs(p, inp).unwrap();
        for _ in 0..12_500 {
            sim.advance(4e-5, inp).unwrap();
            let o = sim.outputs();
            for v in [o.vibration_acceleration[1], o.mesh_force, o.gear_angle, o.mesh_contact_angle, o.motor_torque, o.gear_bearing_force[0]] {
                v.to_bits().hash(&mut h);
            }
            o.mesh_pairs_in_contact.hash(&mut h);
        }
    }
    println!("{:016x}", h.finish());
}
