//! First job with the Rust library: simulate set A healthy and with a 3 mm fault, and write one
//! gear revolution after settling (time, gear angle, vibration.acceleration_y, mesh.contact_angle,
//! mesh.force, fault.displacement_error) as CSV.
//! Run: cargo run --release --example simulate [-- OUT_DIR]   (default out/)
use geardyn::model::{Inputs, Parameters, Simulation};
use std::f64::consts::PI;
use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "out".into()));
    std::fs::create_dir_all(&out)?;
    for (name, d) in [("healthy", 0.0), ("fault_3mm", 3e-3)] {
        let mut sim = Simulation::new(Parameters::set_a().with_fault(d))?;
        let inputs = Inputs::default();
        let dt = 4e-5; // 25 kHz, the paper's sampling rate
        sim.advance(0.3, inputs)?; // settle
        let start = sim.outputs().gear_angle;
        let path = out.join(format!("set_a_{name}.csv"));
        let mut f = std::io::BufWriter::new(std::fs::File::create(&path)?);
        writeln!(f, "time_s,gear_angle_rad,vibration_acceleration_y_m_s2,mesh_contact_angle_rad,mesh_force_N,fault_displacement_error_m")?;
        loop {
            sim.advance(dt, inputs)?;
            let o = sim.outputs();
            if o.gear_angle - start > 2.0 * PI {
                break;
            }
            writeln!(
                f,
                "{},{},{},{},{},{}",
                o.time, o.gear_angle, o.vibration_acceleration[1], o.mesh_contact_angle, o.mesh_force, o.fault_displacement_error
            )?;
        }
        println!("wrote {}", path.display());
    }
    Ok(())
}
