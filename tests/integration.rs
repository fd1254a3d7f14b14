//! docs/model.md §7: the fixed-step integrator converges (one smooth run; ensembles over seeds
//! where impacts make single runs chaotic), agrees with an independent adaptive Runge–Kutta
//! integrator, and splits any interval into internal steps.
use geardyn::diagnostics::ensemble::{map_parallel, mean_std};
use geardyn::diagnostics::{kurtosis, rms, synchronous_average};
use geardyn::maths;
use geardyn::model::simulation::BuildCache;
use geardyn::model::system::*;
use geardyn::model::{internal_steps, Inputs, Parameters, Simulation};
use ode_solvers::dop_shared::OutputType;
use ode_solvers::{Dop853, SVector, System as OdeSystem};
use std::f64::consts::PI;

/// The ensembles' seeds of the same gears share their seed-independent tables.
static CACHE: BuildCache = BuildCache::new();

/// SA of vibration.acceleration_y over the gear revolution (docs/model.md §9): settle 0.3 s, then
/// z_p whole gear revolutions, read at 25 kHz whatever the solver step. Returns (RMS, kurtosis).
fn sa_moments(p: Parameters) -> (f64, f64) {
    let (zp, zg) = (p.pinion.teeth as f64, p.gear.teeth as f64);
    let mut sim = Simulation::with_cache(p, Inputs::default(), &CACHE).unwrap();
    let dt = 4e-5;
    let t_end = 0.3 + (zp + 1.0) * 2.0 * PI / (Inputs::default().motor_speed * zp / zg);
    let (mut ang, mut acc) = (vec![], vec![]);
    while sim.time() < t_end {
        sim.advance(dt, Inputs::default()).unwrap();
        let o = sim.outputs();
        ang.push(o.gear_angle);
        acc.push(o.vibration_acceleration[1]);
    }
    let (sa, revs) = synchronous_average(&ang, &acc, 1024, ang[(0.3 / dt) as usize]).unwrap();
    assert!(revs as f64 >= zp);
    (rms(&sa), kurtosis(&sa))
}

/// SA moments of many runs, on every core (each run is independent and deterministic).
fn moments_parallel(sets: Vec<Parameters>) -> Vec<(f64, f64)> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    map_parallel(&sets, threads, |p| sa_moments(p.clone()))
}

/// docs/model.md §7 for runs with impacts: over 12 seeds, halving the default step changes the
/// mean SA RMS and the mean kurtosis by less than 2 % and less than a tenth of their standard
/// deviation over the seeds.
fn ensemble_converges(name: &str, base: Parameters) {
    let h = base.solver_step;
    let runs = |step: f64| {
        let sets = (0..12).map(|seed| {
            let mut p = base.clone().with_seed(seed);
            p.solver_step = step;
            p
        });
        moments_parallel(sets.collect())
    };
    let (a, b) = (runs(h), runs(h / 2.0));
    for (what, f) in [("RMS", 0usize), ("kurtosis", 1)] {
        let pick = |r: &[(f64, f64)]| r.iter().map(|x| if f == 0 { x.0 } else { x.1 }).collect::<Vec<_>>();
        let ((m1, s1), (m2, _)) = (mean_std(&pick(&a)), mean_std(&pick(&b)));
        println!("{name}: mean {what} {m1:.4} -> {m2:.4} ({:+.2} %, {:+.3} sd)", (m2 / m1 - 1.0) * 100.0, (m2 - m1) / s1);
        assert!((m2 / m1 - 1.0).abs() < 0.02, "{name}: mean {what} {m1} -> {m2}");
        assert!((m2 - m1).abs() < 0.1 * s1, "{name}: mean {what} moved {} of a seed sd {s1}", m2 - m1);
    }
}

#[test]
fn ensemble_sa_converges_at_the_default_step_set_a() {
    ensemble_converges("set A healthy", Parameters::set_a());
    ensemble_converges("set A F3", Parameters::set_a().with_fault(3e-3));
}

#[test]
fn ensemble_sa_converges_at_the_default_step_set_b() {
    ensemble_converges("set B healthy", Parameters::set_b());
    ensemble_converges("set B F3", Parameters::set_b().with_fault(3e-3));
}

#[test]
fn smooth_runs_converge_to_half_a_percent_at_the_default_step() {
    // Ideal involutes: the pair stays in contact and one run has a step-converged SA.
    let p = Parameters::set_a().with_profile_errors(false);
    let mut half = p.clone();
    half.solver_step /= 2.0;
    let ((r1, k1), (r2, k2)) = (sa_moments(p), sa_moments(half));
    println!("smooth: RMS {r1:.3} -> {r2:.3}, kurtosis {k1:.4} -> {k2:.4}");
    assert!((r2 / r1 - 1.0).abs() < 0.005, "RMS {r1} -> {r2}");
    assert!((k2 / k1 - 1.0).abs() < 0.005, "kurtosis {k1} -> {k2}");
}

#[test]
fn the_smooth_criterion_bites_at_larger_steps_and_at_second_order() {
    // The same check fails at 2e-5 s (kurtosis +1.5 % measured), and at second order already at
    // 1e-5 s (RMS +1.4 %): the tests above can fail.
    for (h, order, what) in [(2e-5, 3, 1), (1e-5, 2, 0)] {
        let mut p = Parameters::set_a().with_profile_errors(false);
        p.solver_step = h;
        p.solver_order = order;
        let mut half = p.clone();
        half.solver_step /= 2.0;
        let (a, b) = (sa_moments(p), sa_moments(half));
        let (x1, x2) = if what == 0 { (a.0, b.0) } else { (a.1, b.1) };
        assert!((x2 / x1 - 1.0).abs() > 0.005, "h = {h}, order {order}: {x1} -> {x2}");
    }
}

/// The in-plane equations of motion in physical coordinates, straight from M, C, K and the
/// contact law: nothing of the modal step or the implicit solve.
struct Reference<'a> {
    sim: &'a Simulation,
    m: Mat,
    c: Mat,
    k: Mat,
    omega: f64,
    brake: f64,
}

const DOFS: [usize; 7] = [PINION_X, PINION_Y, PINION_ROT, GEAR_X, GEAR_Y, GEAR_ROT, BRAKE_ROT];
type Y = SVector<f64, 14>;

impl OdeSystem<f64, Y> for Reference<'_> {
    fn system(&self, t: f64, y: &Y, dy: &mut Y) {
        let mut q = Vec13::zeros();
        let mut v = Vec13::zeros();
        for (i, &d) in DOFS.iter().enumerate() {
            q[d] = y[i];
            v[d] = y[7 + i];
        }
        let mut f = self.sim.mesh_generalised_force(self.omega * t, &q) - self.c * v - self.k * q;
        f[BRAKE_ROT] -= self.brake;
        for (i, &d) in DOFS.iter().enumerate() {
            dy[i] = v[d];
            dy[7 + i] = f[d] / self.m[(d, d)];
        }
    }
}

/// The reference's transmission error every `dx` up to `t_end`: one integration per interval,
/// each from where the last ended (the crate's dense output is not accurate enough here).
fn reference_te(p: &Parameters, t_end: f64, dx: f64) -> Vec<f64> {
    let sim = Simulation::new(p.clone()).unwrap();
    let s = sim.system();
    let (q0, v0) = sim.physical_state();
    let mut y = Y::zeros();
    for (i, &d) in DOFS.iter().enumerate() {
        y[i] = q0[d];
        y[7 + i] = v0[d];
    }
    let (rp, rg) = (sim.geometry().pinion.base, sim.geometry().gear.base);
    let n = (t_end / dx).round() as usize;
    let mut te = vec![];
    for k in 0..n {
        let (t0, t1) = (k as f64 * dx, (k + 1) as f64 * dx);
        let sys = Reference {
            sim: &sim,
            m: s.mass_matrix(),
            c: s.damping_matrix(),
            k: s.k_support,
            omega: Inputs::default().motor_speed,
            brake: 10.0,
        };
        // Default safety factors; no stiffness test (the contact modes are stiff next to the
        // first trial step, which is only a question of cost here), a generous step budget.
        let mut solver =
            Dop853::from_param(sys, t0, t1, dx, y, 1e-11, 1e-16, 0.9, 0.0, 0.333, 6.0, dx, 0.0, 10_000_000, u32::MAX, OutputType::Sparse);
        solver.integrate().expect("DOP853");
        y = *solver.y_out().last().unwrap();
        te.push(rp * y[2] - rg * y[5]);
    }
    te
}

/// GearDyn's transmission error every `dx` up to `t_end`, at solver step h.
fn geardyn_te(p: &Parameters, h: f64, t_end: f64, dx: f64) -> Vec<f64> {
    let mut q = p.clone();
    q.solver_step = h;
    let mut sim = Simulation::new(q).unwrap();
    (0..(t_end / dx).round() as usize)
        .map(|_| {
            sim.advance(dx, Inputs::default()).unwrap();
            sim.outputs().mesh_transmission_error
        })
        .collect()
}

/// RMS over the samples of the difference, relative to the reference's RMS.
fn relative_error(a: &[f64], reference: &[f64]) -> f64 {
    let d: f64 = a.iter().zip(reference).map(|(x, r)| maths::powi(x - r, 2)).sum();
    let n: f64 = reference.iter().map(|r| r * r).sum();
    (d / n).sqrt()
}

#[test]
fn agrees_with_an_adaptive_runge_kutta_reference_and_converges_to_it() {
    // 3.2 ms from the static start, the transmission error compared every 0.32 ms (a whole
    // number of steps at every h below): pairs enter and leave, with profile errors contact is
    // lost and regained, and with a fault the faulty pair's turned force line acts too.
    let (t_end, dx) = (3.2e-3, 3.2e-4);
    let cases = [
        ("healthy", Parameters::set_a(), false),
        ("d = 2.5 mm", Parameters::set_a().with_fault(2.5e-3), true),
        ("smooth", Parameters::set_a().with_profile_errors(false), true),
    ];
    for (name, p, finest) in cases {
        let reference = reference_te(&p, t_end, dx);
        assert_eq!(reference.len(), 10);
        let h = p.solver_step;
        let err = |k: f64, order: u32| {
            let mut q = p.clone();
            q.solver_order = order;
            relative_error(&geardyn_te(&q, k * h, t_end, dx), &reference)
        };
        let (e4, e1, e_quarter) = (err(4.0, 3), err(1.0, 3), err(0.25, 3));
        let s1 = err(1.0, 2);
        println!("{name}: error at 4h {e4:.2e}, h {e1:.2e}, h/4 {e_quarter:.2e}; second order at h {s1:.2e}");
        // At the default step within 0.5 % of the reference, and several times closer than the
        // second-order step at the same h (measured 5 to 30 times).
        assert!(e1 < 5e-3, "{name}: relative error {e1:e}");
        assert!(e1 < s1 / 3.0, "{name}: third order {e1:e}, second {s1:e}");
        // Third order: each 4x smaller step cuts the error by more than 16, second order's
        // factor (measured 37 to 86). The healthy run and the reference part by 7e-5 at the
        // finest steps of both orders, a floor their different resolution of a grazing contact
        // leaves, so there only the coarser pair of steps is judged.
        assert!(e1 < e4 / 16.0, "{name}: {e4:e} -> {e1:e}");
        if finest {
            assert!(e_quarter < e1 / 16.0, "{name}: {e1:e} -> {e_quarter:e}");
        }
    }
}

#[test]
fn any_interval_is_split_into_internal_steps() {
    // One long interval or many short ones over the same time: the same internal steps when the
    // interval is a multiple of the step, so the same state bit for bit.
    let p = Parameters::set_a();
    let mut a = Simulation::new(p.clone()).unwrap();
    let mut b = Simulation::new(p.clone()).unwrap();
    a.advance(1e-3, Inputs::default()).unwrap();
    let n = (1e-3 / p.solver_step).round() as usize;
    assert!(n > 10 && (n as f64 * p.solver_step - 1e-3).abs() < 1e-15, "1 ms is a multiple of the step");
    for _ in 0..n {
        b.advance(p.solver_step, Inputs::default()).unwrap();
    }
    assert_eq!(a.outputs().mesh_transmission_error, b.outputs().mesh_transmission_error);
    // An interval shorter than the step and one that is no multiple of it both work and agree
    // with the fine solution closely.
    let mut c = Simulation::new(p).unwrap();
    c.advance(1.3e-6, Inputs::default()).unwrap();
    c.advance(1e-3 - 1.3e-6, Inputs::default()).unwrap();
    let (ta, tc) = (a.outputs().mesh_transmission_error, c.outputs().mesh_transmission_error);
    assert!((ta - tc).abs() < 1e-3 * ta.abs(), "{ta} {tc}");
    assert!(c.advance(0.0, Inputs::default()).is_err());
    assert!(c.advance(-1e-3, Inputs::default()).is_err());
    assert!(c.advance(f64::NAN, Inputs::default()).is_err());
}

/// An interval within rounding of a multiple of solver.step is stepped with
/// solver.step itself, so an importer's time arithmetic (t1 - t0 a few ulps off) does not move the
/// trajectory; any other interval is split into equal steps no longer than solver.step.
#[test]
fn intervals_split_into_solver_steps_whatever_the_importers_rounding() {
    assert_eq!(internal_steps(4e-5, 8e-6), (5, 8e-6));
    let off = 0.3f64 + 4e-5 - 0.3; // 4e-5 as a difference of absolute times: not 4e-5 exactly
    assert_ne!(off, 4e-5);
    assert_eq!(internal_steps(off, 8e-6), (5, 8e-6));
    // 1.6e-5 does not divide 4e-5: three equal steps of 4e-5/3.
    assert_eq!(internal_steps(4e-5, 1.6e-5), (3, 4e-5 / 3.0));
    assert_eq!(internal_steps(1e-6, 8e-6), (1, 1e-6));
    // The trajectory: the off interval gives the exact one's state bit for bit, but for the time.
    let p = Parameters::set_a().with_fault(3e-3);
    let (mut a, mut b) = (Simulation::new(p.clone()).unwrap(), Simulation::new(p).unwrap());
    for _ in 0..50 {
        a.advance(4e-5, Inputs::default()).unwrap();
        b.advance(off, Inputs::default()).unwrap();
    }
    assert_eq!(a.state().eta, b.state().eta);
    assert_eq!(a.state().eta_dot, b.state().eta_dot);
    assert_ne!(a.time(), b.time());
}

#[test]
fn every_allowed_step_stays_bounded_at_both_orders() {
    // Coarse steps are inaccurate, not unstable: from 2.5 times the default up to solver.step's
    // upper bound (1e-3 s), both orders, with impacts (set A F3, set B) and without (smooth). An
    // unstable step grows without bound; here the gear's mean speed must still follow the motor
    // through the ratio (its deviation angle stays bounded) and the mesh force stay finite and
    // within 1000 times the static force (coarse steps overshoot impacts: up to about 170 times
    // was seen at 8e-5 s, 15 times at the default).
    let cases = [Parameters::set_a().with_fault(3e-3), Parameters::set_b(), Parameters::set_a().with_profile_errors(false)];
    for base in cases {
        let ratio = base.pinion.teeth as f64 / base.gear.teeth as f64;
        for h in [2e-5, 4e-5, 8e-5, 1.6e-4, 3.2e-4, 6.4e-4, 1e-3] {
            for order in [2, 3] {
                let mut p = base.clone();
                p.solver_step = h;
                p.solver_order = order;
                let mut sim = Simulation::new(p).unwrap();
                let f_static = sim.outputs().mesh_force;
                let dt = h.max(4e-5);
                let (mut max_force, mut angle_start) = (0.0f64, None);
                while sim.time() < 1.0 {
                    sim.advance(dt, Inputs::default()).unwrap_or_else(|e| panic!("h = {h}, order {order}: {e}"));
                    let o = sim.outputs();
                    max_force = max_force.max(o.mesh_force.abs());
                    if angle_start.is_none() && sim.time() >= 0.5 {
                        angle_start = Some((sim.time(), o.gear_angle));
                    }
                }
                let (t0, a0) = angle_start.unwrap();
                let mean_speed = (sim.outputs().gear_angle - a0) / (sim.time() - t0);
                let rigid = Inputs::default().motor_speed * ratio;
                assert!((mean_speed / rigid - 1.0).abs() < 1e-3, "h = {h}, order {order}: mean gear speed {mean_speed} against {rigid}");
                assert!(max_force < 1e3 * f_static, "h = {h}, order {order}: mesh force up to {max_force} N, static {f_static} N");
            }
        }
    }
}
