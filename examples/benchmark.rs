//! Speed of the gear dynamics core (issue: simulated seconds per wall second).
//! Set A with a 3 mm fault at the default solver step, outputs read at 25 kHz, one core.
//! Run: cargo run --release --example benchmark [-- SOLVER_STEP]
use geardyn::model::{Inputs, Parameters, Simulation};
use std::time::Instant;

fn peak_memory_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines().find(|l| l.starts_with("VmHWM"))?.split_whitespace().nth(1)?.parse().ok()
}

fn main() {
    let mut p = Parameters::set_a().with_fault(3e-3);
    if let Some(h) = std::env::args().nth(1) {
        p.solver_step = h.parse().expect("solver step in s");
    }
    if std::env::var("CORNER").is_ok_and(|v| v == "off") {
        p.corner_contact = false;
    }
    let h = p.solver_step;
    let (sim_time, dt, repeats): (f64, f64, usize) = (1.0, 4e-5, 5);
    let t0 = Instant::now();
    let _ = Simulation::new(p.clone()).unwrap();
    let init = t0.elapsed().as_secs_f64();
    // A study's next seed of the same geometry and fault: the seed-independent tables come from
    // the process's build cache.
    let t0 = Instant::now();
    let _ = Simulation::new(p.clone().with_seed(p.seed + 1)).unwrap();
    let init_cached = t0.elapsed().as_secs_f64();
    let mut rates = vec![];
    let mut sink = 0.0;
    for _ in 0..repeats {
        let mut sim = Simulation::new(p.clone()).unwrap();
        let t = Instant::now();
        for _ in 0..(sim_time / dt).round() as usize {
            sim.advance(dt, Inputs::default()).unwrap();
            sink += sim.outputs().vibration_acceleration[1];
        }
        rates.push(sim_time / t.elapsed().as_secs_f64());
    }
    rates.sort_by(f64::total_cmp);
    let median = rates[repeats / 2];
    println!("set A, d = 3 mm, solver.step = {h:e} s, outputs at 25 kHz, {repeats} runs of {sim_time} s");
    println!("  median {:.1} simulated s per wall s (min {:.1}, max {:.1})", median, rates[0], rates[repeats - 1]);
    println!("  per internal step {:.1} ns ({:.0} steps per simulated s)", 1e9 / (median / h), 1.0 / h);
    println!(
        "  initialisation (tables, modes, static start) {:.1} ms; another seed of the same gears {:.2} ms",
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
