//! A long run for profiling: cargo build --profile profiling --example profile_run, then
//! perf record ./target/profiling/examples/profile_run (the release profile is stripped).
use geardyn::model::simulation::BuildCache;
use geardyn::model::{Inputs, Parameters, Simulation};
fn main() {
    let mut p = Parameters::set_a().with_fault(3e-3);
    // CORNER=off: without corner contact, to compare the cost of the corner pairs.
    if std::env::var("CORNER").is_ok_and(|v| v == "off") {
        p.corner_contact = false;
    }
    // BUILDS=n: only build n more seeds of the same gears (the per-seed build, from the build
    // cache), for its profile; with DERIVED=1 each also computes what the FMU publishes of it
    // after its build (the inspected classes and the kinematic error).
    let fmu = std::env::var("FMU").is_ok_and(|v| v == "1");
    if let (false, Ok(n)) = (fmu, std::env::var("BUILDS")) {
        let n: u64 = n.parse().expect("builds");
        let derived = std::env::var("DERIVED").is_ok_and(|v| v == "1");
        let cache = BuildCache::new();
        let _ = Simulation::with_cache(p.clone(), Inputs::default(), &cache).unwrap();
        for seed in 1..=n {
            let sim = Simulation::with_cache(p.clone().with_seed(seed), Inputs::default(), &cache).unwrap();
            if derived {
                std::hint::black_box((sim.inspected_grade(true), sim.kinematic_error()));
            }
        }
        return;
    }
    // FMU=1: through the FMU's model (the sensor and the online synchronous average after every
    // internal step, the outputs published every communication step), 20 steps a second.
    if fmu {
        use geardyn::fmi_layer::{CoSimulation, Value};
        use geardyn::fmu::GearDynFmu;
        let table = GearDynFmu::table();
        let mut values = table.start_values();
        values.set(table.index("fault.diameter"), Value::Real(3e-3));
        let mut m = GearDynFmu::build(&values).unwrap();
        // With BUILDS=n: only build n more seeds through the FMU's model (its process cache),
        // each published once after its build, as an importer reads a new instance's values.
        if let Ok(n) = std::env::var("BUILDS") {
            m.publish(&mut values);
            for seed in 1..=n.parse::<i32>().expect("builds") {
                values.set(table.index("seed"), Value::Integer(seed));
                m = GearDynFmu::build(&values).unwrap();
                m.publish(&mut values);
            }
            println!("{}", values.real(table.index("sa.rms")));
            return;
        }
        let seconds: f64 = std::env::var("SECONDS").map(|s| s.parse().expect("seconds")).unwrap_or(1.0);
        let n = (seconds / 0.05).round().max(1.0) as usize;
        for _ in 0..n {
            m.do_step(seconds / n as f64, &values).unwrap();
            m.publish(&mut values);
        }
        println!("{}", values.real(table.index("sa.rms")));
        return;
    }
    let mut sim = Simulation::new(p).unwrap();
    let mut s = 0.0;
    // SECONDS: simulated time (default 4 s); a short run suits valgrind --tool=callgrind.
    let seconds: f64 = std::env::var("SECONDS").map(|s| s.parse().expect("seconds")).unwrap_or(4.0);
    for _ in 0..(seconds / 4e-5) as usize {
        sim.advance(4e-5, Inputs::default()).unwrap();
        s += sim.outputs().vibration_acceleration[1];
    }
    println!("{s}");
}
