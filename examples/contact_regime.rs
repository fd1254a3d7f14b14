//! The contact regime of a healthy pair, per contact law (docs/model.md §5): SA RMS of
//! vibration.acceleration_y, mesh force range, the share of time the drive flanks touch, the most
//! negative pair force (a pull under `linear`), and corner pairs carrying load.
//! Sets A and B at 10 N m, settle 0.3 s, then z_p gear revolutions sampled at every 4e-5 s.
//! Run: cargo run --release --example contact_regime [-- SEED]
use geardyn::diagnostics::{kurtosis, rms, synchronous_average};
use geardyn::model::mesh_force::{PairKind, Piece};
use geardyn::model::{ContactModel, Inputs, Parameters, Simulation};

fn main() {
    let seed: u64 = std::env::args().nth(1).map(|s| s.parse().expect("seed")).unwrap_or(0);
    println!("| set | law | SA RMS [m/s²] | SA kurtosis | mesh force min / mean / max [N] | drive flank in contact | back-flank contact | corner pairs loaded | most negative pair force [N] |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for (set, base) in [("A", Parameters::set_a()), ("B", Parameters::set_b())] {
        for (law, model, corner) in [
            ("unilateral + corner (default)", ContactModel::Unilateral, true),
            ("unilateral, no corner", ContactModel::Unilateral, false),
            ("linear", ContactModel::Linear, false),
        ] {
            let mut p = base.clone().with_seed(seed);
            p.contact_model = model;
            p.corner_contact = corner;
            let mut sim = Simulation::new(p).unwrap();
            let ratio = sim.parameters().pinion.teeth as f64 / sim.parameters().gear.teeth as f64;
            let revs = sim.parameters().pinion.teeth as f64 + 1.0;
            let t_end = 0.3 + revs * 2.0 * std::f64::consts::PI / (Inputs::default().motor_speed * ratio);
            let (mut ang, mut acc) = (vec![], vec![]);
            let (mut fmin, mut fmax, mut fsum, mut n) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0usize);
            let (mut drive, mut back, mut corner_loaded, mut most_negative) = (0usize, 0usize, 0usize, 0.0f64);
            while sim.time() < t_end {
                sim.advance(4e-5, Inputs::default()).unwrap();
                let o = sim.outputs();
                ang.push(o.gear_angle);
                acc.push(o.vibration_acceleration[1]);
                if sim.time() < 0.3 {
                    continue;
                }
                n += 1;
                fmin = fmin.min(o.mesh_force);
                fmax = fmax.max(o.mesh_force);
                fsum += o.mesh_force;
                let pairs = sim.pairs();
                drive += pairs.iter().any(|q| q.piece == Piece::Drive) as usize;
                back += pairs.iter().any(|q| q.piece == Piece::Back) as usize;
                corner_loaded += pairs.iter().any(|q| q.kind != PairKind::Path && q.force > 0.0) as usize;
                for q in &pairs {
                    // Drive-flank pieces push with f >= 0; only the linear law lets a pair pull.
                    if q.piece == Piece::Drive {
                        most_negative = most_negative.min(q.force);
                    }
                }
            }
            let start = ang[(0.3 / 4e-5) as usize];
            let (sa, _) = synchronous_average(&ang, &acc, 1024, start).unwrap();
            let pct = |k: usize| 100.0 * k as f64 / n as f64;
            println!(
                "| {set} | {law} | {:.0} | {:.2} | {:.0} / {:.1} / {:.0} | {:.1} % | {:.1} % | {:.1} % | {:.0} |",
                rms(&sa),
                kurtosis(&sa),
                fmin,
                fsum / n as f64,
                fmax,
                pct(drive),
                pct(back),
                pct(corner_loaded),
                most_negative
            );
        }
    }
}
