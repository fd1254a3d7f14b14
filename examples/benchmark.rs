//! Speed of the gear dynamics core (issue: simulated seconds per wall second).
//! Set A with a 3 mm fault, outputs read at 25 kHz, one core. Paired in one run: the default
//! (third-order step at the default solver.step) against the previous default (second order,
//! 2.5e-6 s, the method of 0.1.0), in alternating repeats, so the ratio is fair on a noisy machine.
//! Run: cargo run --release --example benchmark [-- SOLVER_STEP [SOLVER_ORDER]]
//! (with a step, that configuration is measured against the previous default instead).
use geardyn::model::simulation::BuildCache;
use geardyn::model::{Inputs, Parameters, Simulation};
use std::time::Instant;

fn peak_memory_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines().find(|l| l.starts_with("VmHWM"))?.split_whitespace().nth(1)?.parse().ok()
}

/// Simulated seconds per wall second of one run of `sim_time` from a fresh simulation.
fn rate(p: &Parameters, sim_time: f64, sink: &mut f64) -> f64 {
    let dt = 4e-5;
    let mut sim = Simulation::new(p.clone()).unwrap();
    let t = Instant::now();
    for _ in 0..(sim_time / dt).round() as usize {
        sim.advance(dt, Inputs::default()).unwrap();
        *sink += sim.outputs().vibration_acceleration[1];
    }
    sim_time / t.elapsed().as_secs_f64()
}

fn median(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[0], v[v.len() - 1])
}

fn main() {
    let mut p = Parameters::set_a().with_fault(3e-3);
    let mut args = std::env::args().skip(1);
    if let Some(h) = args.next() {
        p.solver_step = h.parse().expect("solver step in s");
    }
    if let Some(o) = args.next() {
        p.solver_order = o.parse().expect("solver order, 2 or 3");
    }
    if std::env::var("CORNER").is_ok_and(|v| v == "off") {
        p.corner_contact = false;
    }
    let mut previous = p.clone();
    previous.solver_step = 2.5e-6;
    previous.solver_order = 2;
    // Every event found split, as 0.1.0 did (0.6.0's default leaves a re-found one unsplit).
    previous.solver_event_tolerance = 0.0;
    let (sim_time, repeats) = (1.0, 5);
    // A study's first build of its gears fills the cache; each next seed takes the
    // seed-independent tables from it (as the FMU does for its process).
    let cache = BuildCache::new();
    let t0 = Instant::now();
    let _ = Simulation::with_cache(p.clone(), Inputs::default(), &cache).unwrap();
    let init = t0.elapsed().as_secs_f64();
    // The median of 31 seeds: one build is too short to time alone on a shared machine.
    let init_cached = median(
        (1..=31)
            .map(|k| {
                let t0 = Instant::now();
                let _ = Simulation::with_cache(p.clone().with_seed(p.seed + k), Inputs::default(), &cache).unwrap();
                t0.elapsed().as_secs_f64()
            })
            .collect(),
    )
    .0;
    let mut sink = 0.0;
    let (mut new, mut old, mut ratios) = (vec![], vec![], vec![]);
    for _ in 0..repeats {
        let a = rate(&p, sim_time, &mut sink);
        let b = rate(&previous, sim_time, &mut sink);
        new.push(a);
        old.push(b);
        ratios.push(a / b);
    }
    println!("set A, d = 3 mm, outputs at 25 kHz, {repeats} alternating pairs of runs of {sim_time} s");
    for (name, q, r) in [("this", &p, new), ("previous default", &previous, old)] {
        let (m, lo, hi) = median(r);
        println!(
            "  {name:>16}: solver.step = {:e} s, order {}: median {m:.1} simulated s per wall s (min {lo:.1}, max {hi:.1}), {:.1} ns per internal step",
            q.solver_step,
            q.solver_order,
            1e9 * q.solver_step / m
        );
    }
    let (m, lo, hi) = median(ratios);
    println!("  ratio this / previous default: median {m:.2} (min {lo:.2}, max {hi:.2}) over the pairs");
    println!(
        "  initialisation (tables, modes, static start) {:.1} ms; another seed of the same gears {:.2} ms (median of 31)",
        init * 1e3,
        init_cached * 1e3
    );
    if let Some(kib) = peak_memory_kib() {
        println!("  peak memory (VmHWM) {:.1} MiB", kib as f64 / 1024.0);
    }
    if !sink.is_finite() {
        println!("non-finite output");
    }
}
