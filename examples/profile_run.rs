//! A long run for profiling (perf record ./target/release/examples/profile_run).
use geardyn::model::{Inputs, Parameters, Simulation};
fn main() {
    let mut sim = Simulation::new(Parameters::set_a().with_fault(3e-3)).unwrap();
    let mut s = 0.0;
    for _ in 0..(4.0f64 / 4e-5) as usize {
        sim.advance(4e-5, Inputs::default()).unwrap();
        s += sim.outputs().vibration_acceleration[1];
    }
    println!("{s}");
}
