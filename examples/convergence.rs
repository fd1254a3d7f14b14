//! Step convergence of the synchronous-average RMS and kurtosis (MODEL §7): set A, healthy and
//! d = 3 mm, settle 0.3 s then z_p gear revolutions sampled at 25 kHz, for several solver steps.
//! Run: cargo run --release --example convergence [-- STEP ...]   (default: 1e-5 down to 1.25e-6)
//! Environment: CONTACT=linear for the linear contact model; REVS_MULT=k for k x z_p revolutions.
use geardyn::diagnostics::{kurtosis, rms, synchronous_average};
use geardyn::model::{Inputs, Parameters, Simulation};

fn sa_moments(p: Parameters) -> (f64, f64) {
    let mut sim = Simulation::new(p).unwrap();
    let mult: f64 = std::env::var("REVS_MULT").map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let (settle, revs) = (0.3, mult * sim.parameters().pinion.teeth as f64 + 1.0);
    let ratio = sim.parameters().pinion.teeth as f64 / sim.parameters().gear.teeth as f64;
    let t_end = settle + revs * 2.0 * std::f64::consts::PI / (Inputs::default().motor_speed * ratio);
    let (mut ang, mut acc) = (vec![], vec![]);
    while sim.time() < t_end {
        sim.advance(4e-5, Inputs::default()).unwrap();
        let o = sim.outputs();
        ang.push(o.gear_angle);
        acc.push(o.vibration_acceleration[1]);
    }
    let start = ang[(settle / 4e-5) as usize];
    let (sa, _) = synchronous_average(&ang, &acc, 1024, start).unwrap();
    (rms(&sa), kurtosis(&sa))
}

fn main() {
    for d in [0.0, 3e-3] {
        let mut prev: Option<(f64, f64)> = None;
        let mut steps: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().expect("step in s")).collect();
        if steps.is_empty() {
            steps = vec![1e-5, 5e-6, 2.5e-6, 1.25e-6];
        }
        for &h in &steps {
            let mut p = Parameters::set_a().with_fault(d);
            p.solver_step = h;
            if std::env::var("CONTACT").is_ok_and(|c| c == "linear") {
                p.contact_model = geardyn::model::ContactModel::Linear;
            }
            let (r, k) = sa_moments(p);
            let change = prev.map(|(pr, pk)| format!("  change vs 2h: RMS {:+.3} %, kurtosis {:+.3} %", (r / pr - 1.0) * 100.0, (k / pk - 1.0) * 100.0));
            println!("d = {:.1} mm, h = {:.2e} s: SA RMS {:.3} m/s^2, kurtosis {:.4}{}", d * 1e3, h, r, k, change.unwrap_or_default());
            prev = Some((r, k));
        }
    }
}
