//! Prints the fault tables' summary for the paper's fault diameters (docs/model.md §4.2).
//! Run: cargo run --release --example fault
use geardyn::model::{Geometry, Parameters, ToothFault};

fn main() {
    for d in [1.5e-3, 2.5e-3, 3.0e-3, 3.5e-3, 4.0e-3] {
        let p = Parameters::set_a().with_fault(d);
        let geo = Geometry::new(&p).unwrap();
        let t0 = std::time::Instant::now();
        let f = ToothFault::new(&p, &geo).unwrap().unwrap();
        println!(
            "d = {:.1} mm: peak {:.1} um, duration {:.3} mm of roll, angle excursion {:.2} deg  ({:.1} ms)",
            d * 1e3,
            f.peak_error() * 1e6,
            f.duration_roll() * 1e3,
            f.angle_excursion().to_degrees(),
            t0.elapsed().as_secs_f64() * 1e3
        );
    }
}
