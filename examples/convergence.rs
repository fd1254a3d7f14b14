//! Step convergence of the synchronous-average RMS and kurtosis (docs/model.md §7), on ensembles:
//! sets A and B, healthy and F3 (d = 3 mm), SEEDS seeds each (default 12); settle 0.3 s, then
//! z_p gear revolutions of vibration.acceleration_y sampled at 25 kHz. For each step h of the
//! ladder it prints the seed mean and standard deviation, and, where the ladder also holds 2h,
//! the change of the means from 2h to h against the criterion: |change| < 2 % and < 0.1
//! standard deviations. A smooth reference (profile errors off, the pair stays in contact) is
//! held to 0.5 %.
//!
//! The runs advance by the 4e-5 s sampling interval, which the simulation splits into equal steps
//! no longer than solver.step: a step that does not divide 4e-5 s runs at the next one that does
//! (1.6e-5 s at 4e-5/3 s). The ladder prints and compares the step that runs.
//!
//! Run: cargo run --release --example convergence [-- STEP ...]
//! (default 2e-5 1e-5 8e-6 5e-6 4e-6 2e-6: halvings 2e-5 → 1e-5 → 5e-6 and 8e-6 → 4e-6 → 2e-6)
//! Environment: SEEDS=n; CONTACT=linear | nocorner; ORDER=2 | 3 (solver.order, default 3);
//! THREADS=n (default: available cores); CASES=text (only the cases whose name contains it);
//! ROUGHNESS=n (roughness_points, default 50: fewer points, a slower roughness forcing).
use geardyn::diagnostics::ensemble::{map_parallel, mean_std};
use geardyn::diagnostics::{kurtosis, rms, synchronous_average};
use geardyn::model::simulation::BuildCache;
use geardyn::model::{internal_steps, ContactModel, Inputs, Parameters, Simulation};

/// The seeds of the same gears share their seed-independent tables.
static CACHE: BuildCache = BuildCache::new();

/// The sampling interval: every run advances by it.
const SAMPLE: f64 = 4e-5;

/// Mean and standard deviation over the seeds.
type Moments = (f64, f64);

/// SA RMS and kurtosis of one run, sampled at 25 kHz whatever the solver step.
pub fn sa_moments(p: Parameters) -> (f64, f64) {
    let mut sim = Simulation::with_cache(p, Inputs::default(), &CACHE).unwrap();
    let (settle, revs) = (0.3, sim.parameters().pinion.teeth as f64 + 1.0);
    let ratio = sim.parameters().pinion.teeth as f64 / sim.parameters().gear.teeth as f64;
    let t_end = settle + revs * 2.0 * std::f64::consts::PI / (Inputs::default().motor_speed * ratio);
    let (mut ang, mut acc) = (vec![], vec![]);
    while sim.time() < t_end {
        sim.advance(SAMPLE, Inputs::default()).unwrap();
        let o = sim.outputs();
        ang.push(o.gear_angle);
        acc.push(o.vibration_acceleration[1]);
    }
    let start = ang[(settle / SAMPLE) as usize];
    let (sa, _) = synchronous_average(&ang, &acc, 1024, start).unwrap();
    (rms(&sa), kurtosis(&sa))
}

/// Runs every parameter set on `threads` threads; results in order.
fn run_all(sets: Vec<Parameters>, threads: usize) -> Vec<(f64, f64)> {
    map_parallel(&sets, threads, |p| sa_moments(p.clone()))
}

fn main() {
    let env = |k: &str| std::env::var(k).ok();
    let seeds: u64 = env("SEEDS").map(|s| s.parse().unwrap()).unwrap_or(12);
    let threads = env("THREADS").map(|s| s.parse().unwrap()).unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let mut steps: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().expect("step in s")).collect();
    if steps.is_empty() {
        steps = vec![2e-5, 1e-5, 8e-6, 5e-6, 4e-6, 2e-6];
    }
    // Each solver.step with the internal step it runs at: the simulation's own split of SAMPLE.
    let steps: Vec<(f64, f64)> = steps.into_iter().map(|h| (h, internal_steps(SAMPLE, h).1)).collect();
    for &(h, run) in steps.iter().filter(|(h, run)| run != h) {
        println!("solver.step {h:e} s does not divide the {SAMPLE:e} s sampling interval: it runs at {run:.4e} s");
    }
    let order: u32 = env("ORDER").map(|s| s.parse().expect("ORDER: 2 or 3")).unwrap_or(3);
    let law = |p: &mut Parameters| match env("CONTACT").as_deref() {
        Some("linear") => p.contact_model = ContactModel::Linear,
        Some("nocorner") => p.corner_contact = false,
        _ => {}
    };
    let cases: Vec<(&str, Parameters, u64)> = vec![
        ("A healthy", Parameters::set_a(), seeds),
        ("A F3", Parameters::set_a().with_fault(3e-3), seeds),
        ("B healthy", Parameters::set_b(), seeds),
        ("B F3", Parameters::set_b().with_fault(3e-3), seeds),
        ("A smooth (no profile errors)", Parameters::set_a().with_profile_errors(false), 1),
    ];
    println!(
        "ensemble step convergence, {seeds} seeds, contact {}, solver.order {order}",
        env("CONTACT").unwrap_or("unilateral + corner".into())
    );
    let only = env("CASES");
    let roughness: Option<u32> = env("ROUGHNESS").map(|n| n.parse().expect("ROUGHNESS: roughness points"));
    for (name, base, n) in cases.into_iter().filter(|c| only.as_deref().is_none_or(|o| c.0.contains(o))) {
        // Per step run, the moments of RMS and kurtosis, to compare h with 2h.
        let mut done: Vec<(f64, Moments, Moments)> = vec![];
        for &(h, run) in &steps {
            let sets: Vec<Parameters> = (0..n)
                .map(|seed| {
                    let mut p = base.clone().with_seed(seed);
                    p.solver_step = h;
                    p.solver_order = order;
                    law(&mut p);
                    if let Some(n) = roughness {
                        p.roughness_points = n;
                    }
                    p
                })
                .collect();
            let t = std::time::Instant::now();
            let r = run_all(sets, threads);
            let (rm, rs) = mean_std(&r.iter().map(|x| x.0).collect::<Vec<_>>());
            let (km, ks) = mean_std(&r.iter().map(|x| x.1).collect::<Vec<_>>());
            let twice = done.iter().find(|d| (d.0 / (2.0 * run) - 1.0).abs() < 1e-9);
            let change = twice.map(|&(_, (pr, _), (pk, _))| {
                let (dr, dk) = (rm / pr - 1.0, km / pk - 1.0);
                let smooth = n == 1;
                let ok = if smooth {
                    dr.abs() < 0.005 && dk.abs() < 0.005
                } else {
                    dr.abs() < 0.02 && dk.abs() < 0.02 && (rm - pr).abs() < 0.1 * rs && (km - pk).abs() < 0.1 * ks
                };
                let verdict = if ok { "meets" } else { "FAILS" };
                if smooth {
                    // One run: no spread over seeds to measure the change against.
                    format!("  halved from 2h: RMS {:+.2} %, kurtosis {:+.2} % {verdict}", dr * 100.0, dk * 100.0)
                } else {
                    format!(
                        "  halved from 2h: RMS {:+.2} % ({:+.2} sd), kurtosis {:+.2} % ({:+.2} sd) {verdict}",
                        dr * 100.0,
                        (rm - pr) / rs,
                        dk * 100.0,
                        (km - pk) / ks
                    )
                }
            });
            println!(
                "{name:>28}, h = {run:.3e} s: RMS {rm:.1} ± {rs:.1} m/s², kurtosis {km:.3} ± {ks:.3} ({:.1} s){}",
                t.elapsed().as_secs_f64(),
                change.unwrap_or_default()
            );
            done.push((run, (rm, rs), (km, ks)));
        }
    }
}
