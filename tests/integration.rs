//! MODEL §7: the fixed-step integrator converges, agrees with an independent adaptive
//! Runge–Kutta integrator, and splits any interval into internal steps.
use geardyn::diagnostics::{kurtosis, rms, synchronous_average};
use geardyn::model::system::*;
use geardyn::model::{Inputs, Parameters, Simulation};
use ode_solvers::dop_shared::OutputType;
use ode_solvers::{Dop853, SVector, System as OdeSystem};
use std::f64::consts::PI;

/// SA of vibration.acceleration_y over the gear revolution (MODEL §9): settle 0.3 s, then z_p
/// whole gear revolutions, read at 25 kHz. Returns (RMS, kurtosis).
fn sa_moments(p: Parameters) -> (f64, f64) {
    let mut sim = Simulation::new(p).unwrap();
    let dt = 4e-5;
    let t_end = 0.3 + 18.0 * 2.0 * PI / (Inputs::default().motor_speed * 17.0 / 49.0);
    let (mut ang, mut acc) = (vec![], vec![]);
    while sim.time() < t_end {
        sim.advance(dt, Inputs::default()).unwrap();
        let o = sim.outputs();
        ang.push(o.gear_angle);
        acc.push(o.vibration_acceleration[1]);
    }
    let (sa, revs) = synchronous_average(&ang, &acc, 1024, ang[(0.3 / dt) as usize]).unwrap();
    assert!(revs >= 17);
    (rms(&sa), kurtosis(&sa))
}

fn halved(d: f64) -> ((f64, f64), (f64, f64)) {
    let p = Parameters::set_a().with_fault(d);
    let mut half = p.clone();
    half.solver_step = p.solver_step / 2.0;
    (sa_moments(p), sa_moments(half))
}

#[test]
fn halving_the_step_changes_healthy_sa_rms_and_kurtosis_by_less_than_half_a_percent() {
    let ((r1, k1), (r2, k2)) = halved(0.0);
    println!("healthy: RMS {r1:.3} -> {r2:.3}, kurtosis {k1:.4} -> {k2:.4}");
    assert!((r2 / r1 - 1.0).abs() < 0.005, "RMS {r1} -> {r2}");
    assert!((k2 / k1 - 1.0).abs() < 0.005, "kurtosis {k1} -> {k2}");
}

#[test]
fn faulty_sa_signature_is_robust_to_the_step() {
    // d = 3 mm on set A rattles: the fault opens ~0.35 mm of free flight and the impact sequence
    // that follows passes grazing contacts, so its SA kurtosis has no step-converged value
    // (+-15 % between 3e-7 and 1.6e-7 s; README, "Integration"). What must hold at any step is the
    // signature: RMS within 2 %, kurtosis far above healthy.
    let ((r1, k1), (r2, k2)) = halved(3e-3);
    let (_, k_healthy) = sa_moments(Parameters::set_a());
    println!("d = 3 mm: RMS {r1:.3} -> {r2:.3} ({:+.2} %), kurtosis {k1:.3} -> {k2:.3} ({:+.2} %)",
        (r2 / r1 - 1.0) * 100.0, (k2 / k1 - 1.0) * 100.0);
    assert!((r2 / r1 - 1.0).abs() < 0.02, "RMS {r1} -> {r2}");
    assert!(k1 > 5.0 * k_healthy && k2 > 5.0 * k_healthy, "{k1} {k2} vs healthy {k_healthy}");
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

fn reference_te(p: &Parameters, t_end: f64) -> f64 {
    let sim = Simulation::new(p.clone()).unwrap();
    let s = sim.system();
    let sys = Reference { sim: &sim, m: s.mass_matrix(), c: s.damping_matrix(), k: s.k_support, omega: Inputs::default().motor_speed, brake: 10.0 };
    let (q0, v0) = sim.physical_state();
    let mut y0 = Y::zeros();
    for (i, &d) in DOFS.iter().enumerate() {
        y0[i] = q0[d];
        y0[7 + i] = v0[d];
    }
    // Default safety factors; no stiffness test (the contact modes are stiff next to the first
    // trial step, which is only a question of cost here), a generous step budget.
    let mut solver = Dop853::from_param(sys, 0.0, t_end, t_end, y0, 1e-11, 1e-16, 0.9, 0.0, 0.333, 6.0, t_end, 0.0, 10_000_000, u32::MAX, OutputType::Sparse);
    solver.integrate().expect("DOP853");
    let y = solver.y_out().last().unwrap();
    sim.geometry().pinion.base * y[2] - sim.geometry().gear.base * y[5]
}

fn geardyn_te(p: &Parameters, h: f64, t_end: f64) -> f64 {
    let mut q = p.clone();
    q.solver_step = h;
    let mut sim = Simulation::new(q).unwrap();
    sim.advance(t_end, Inputs::default()).unwrap();
    sim.outputs().mesh_transmission_error
}

#[test]
fn agrees_with_an_adaptive_runge_kutta_reference_and_converges_to_it() {
    // 3 ms from the static start: pairs enter and leave, and with profile errors contact is lost
    // and regained; with a fault, the faulty pair's turned force line acts too.
    let t_end = 3e-3;
    for (name, p) in [("healthy", Parameters::set_a()), ("d = 2.5 mm", Parameters::set_a().with_fault(2.5e-3))] {
        let reference = reference_te(&p, t_end);
        let h = p.solver_step;
        let err = |k: f64| (geardyn_te(&p, k * h, t_end) - reference).abs();
        let (e4, e1, e_quarter) = (err(4.0), err(1.0), err(0.25));
        println!("{name}: reference TE {reference:.6e} m; error at 4h {e4:.2e}, h {e1:.2e}, h/4 {e_quarter:.2e}");
        // At the default step within 0.5 % of the reference; second order: each 4x smaller step
        // cuts the error by more than 4 (first order would be 4, second 16).
        assert!(e1 < 5e-3 * reference.abs(), "{name}: error {e1:e} of {reference:e}");
        assert!(e1 < e4 / 4.0 && e_quarter < e1 / 4.0, "{name}: {e4:e} {e1:e} {e_quarter:e}");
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
    for _ in 0..400 {
        b.advance(2.5e-6, Inputs::default()).unwrap();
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
