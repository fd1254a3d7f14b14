//! The simulation value (MODEL §6–7): owns the state, advances by any interval under given
//! inputs, and reports every output of MODEL §8.
//!
//! Time integration: the linear system with the mean mesh stiffness is propagated exactly in modal
//! coordinates (force linear over each step), and the mesh force's departure from that spring is
//! solved implicitly at the end of each step (`mesh_force::solve`). O(modes) per step and
//! unconditionally stable.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::geometry::Geometry;
use super::mesh_force::{self, ContactLaw, Coupling, Pair, Solution};
use super::mesh_stiffness::MeshStiffness;
use super::modal_step::StepCoefficients;
use super::parameters::{check_ranges, ParameterError, Parameters};
use super::profile_deviation::ProfileDeviations;
use super::system::*;
use super::tooth_fault::{ToothFault, NO_CONTACT};

/// Inputs of MODEL §8, held constant over an interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// rad/s
    pub motor_speed: f64,
    /// N m, the brake's load on the output shaft (positive opposes normal rotation).
    pub brake_torque: f64,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs { motor_speed: 2.0 * PI * 40.0, brake_torque: 10.0 }
    }
}

/// Every output of MODEL §8 at the current time. SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    pub time: f64,
    /// Spring force each bearing takes from its gear, x/y/z, N.
    pub pinion_bearing_force: [f64; 3],
    pub gear_bearing_force: [f64; 3],
    pub pinion_acceleration: [f64; 3],
    pub gear_acceleration: [f64; 3],
    /// Sum of both gears' accelerations (the sensor of the paper group's code), m/s^2.
    pub vibration_acceleration: [f64; 3],
    /// Angle of the resultant mesh force to the pitch-circle tangent (alpha without contact), rad.
    pub mesh_contact_angle: f64,
    /// Sum of the pair forces (drive positive), N.
    pub mesh_force: f64,
    /// Stiffness of the pairs in contact now, N/m.
    pub mesh_stiffness: f64,
    /// Dynamic transmission error r_bp phi_p - r_bg phi_g (positive: pinion ahead), m.
    pub mesh_transmission_error: f64,
    pub mesh_pairs_in_contact: u32,
    pub mesh_in_contact: bool,
    /// Displacement error of the faulty pair now (0 when it is out of mesh or healthy), m.
    pub fault_displacement_error: f64,
    pub pinion_angle: f64,
    pub pinion_speed: f64,
    pub gear_angle: f64,
    pub gear_speed: f64,
    pub brake_speed: f64,
    /// Torque the motor delivers to the input shaft (spring torque at the flange), N m.
    pub motor_torque: f64,
}

/// Errors while advancing.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// Interval or input not a finite usable number.
    BadArgument { name: &'static str, value: f64, allowed: &'static str },
    /// The state left the finite numbers (should not happen for valid parameters).
    NotFinite { time: f64 },
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::BadArgument { name, value, allowed } => write!(f, "{name} = {value} is out of range: allowed {allowed}"),
            SimError::NotFinite { time } => write!(f, "the state became non-finite at t = {time} s"),
        }
    }
}
impl std::error::Error for SimError {}

/// The evolving state: plain numbers, nothing derived from the tables. Cloning it is a snapshot;
/// serialising it (serde) gives the FMU state by value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub time: f64,
    /// Accumulated motor angle, rad.
    pub motor_angle: f64,
    pub inputs: Inputs,
    /// Travel of the mesh along the line of action: `mesh_index` base pitches plus `mesh_travel`.
    pub mesh_index: i64,
    pub mesh_travel: f64,
    /// Modal displacements and velocities.
    pub eta: [f64; NDOF],
    pub eta_dot: [f64; NDOF],
    /// Modal mesh force at the current time (the step's starting force).
    pub mesh_modal: [f64; NDOF],
    pub solution: Solution,
    /// Faulty pair's contact angle and fault error at the current time (alpha, 0 when healthy).
    pub fault_angle: f64,
    pub fault_error: f64,
}

/// Most pairs inside the path of contact at once (contact ratio below 3 for spur gears).
const MAX_PAIRS: usize = 4;

struct StepCache {
    h: f64,
    coeff: [StepCoefficients; NDOF],
    a11: f64,
}

/// A step is split at most this many times at its contact or pair-change events.
const MAX_SPLITS: u32 = 4;

pub struct Simulation {
    params: Parameters,
    geo: Geometry,
    stiffness: MeshStiffness,
    profiles: ProfileDeviations,
    fault: Option<ToothFault>,
    system: System,
    law: ContactLaw,
    ratio: f64,
    // Per active mode: participation in the nominal mesh direction, the brake torque, the
    // motor-speed jump, and rows of the physical DOFs the outputs and the faulty direction need.
    modes: Vec<usize>,
    b_nom: Vec<f64>,
    b_brake: Vec<f64>,
    b_speed: Vec<f64>,
    rows: [Vec<f64>; NDOF],
    cache: Option<StepCache>,
    /// Travel (modulo the base pitch) at which the oldest pair leaves the path: a pair-change
    /// threshold, with 0 (a pair enters).
    exit_travel: f64,
    state: State,
}

impl Simulation {
    /// Build from a parameter set checked up front, at static equilibrium for the default inputs.
    pub fn new(params: Parameters) -> Result<Self, ParameterError> {
        Self::with_inputs(params, Inputs::default())
    }

    /// Build at static equilibrium for the given start inputs.
    pub fn with_inputs(params: Parameters, inputs: Inputs) -> Result<Self, ParameterError> {
        check_ranges(&params)?;
        for (name, v) in [("motor.speed", inputs.motor_speed), ("brake.torque", inputs.brake_torque)] {
            if !v.is_finite() {
                return Err(ParameterError::new(name, v, "a finite number", ""));
            }
        }
        let geo = Geometry::new(&params)?;
        let exit_travel = geo.length - geo.base_pitch * (geo.length / geo.base_pitch).floor();
        let fault = ToothFault::new(&params, &geo)?;
        let stiffness = MeshStiffness::new(&params, &geo);
        let profiles = ProfileDeviations::new(&params);
        let system = System::new(&params, &geo, stiffness.mean);
        let ratio = params.pinion.teeth as f64 / params.gear.teeth as f64;
        let modes = system.active.clone();
        let col = |f: &dyn Fn(usize) -> f64| modes.iter().map(|&i| f(i)).collect::<Vec<_>>();
        let phi = &system.modes;
        let b_nom = col(&|i| phi.column(i).dot(&system.g_nominal));
        let b_brake = col(&|i| -phi[(BRAKE_ROT, i)]);
        // Mass-weighted participation of the rigid rotation: a motor speed step changes the
        // deviation velocities by -d_omega (pinion) and -d_omega z_p/z_g (gear, brake).
        let b_speed = col(&|i| {
            system.mass[PINION_ROT] * phi[(PINION_ROT, i)]
                + ratio * (system.mass[GEAR_ROT] * phi[(GEAR_ROT, i)] + system.mass[BRAKE_ROT] * phi[(BRAKE_ROT, i)])
        });
        let rows = std::array::from_fn(|d| col(&|i| phi[(d, i)]));
        let law = ContactLaw { model: params.contact_model, clearance: 2.0 * params.half_backlash };
        let state = State {
            time: 0.0,
            motor_angle: 0.0,
            inputs,
            mesh_index: 0,
            mesh_travel: 0.0,
            eta: [0.0; NDOF],
            eta_dot: [0.0; NDOF],
            mesh_modal: [0.0; NDOF],
            solution: Solution::default(),
            fault_angle: geo.pressure_angle,
            fault_error: 0.0,
        };
        let mut sim = Simulation {
            params,
            geo,
            stiffness,
            profiles,
            fault,
            system,
            law,
            ratio,
            modes,
            b_nom,
            b_brake,
            b_speed,
            rows,
            cache: None,
            exit_travel,
            state,
        };
        sim.static_equilibrium();
        Ok(sim)
    }

    pub fn parameters(&self) -> &Parameters {
        &self.params
    }
    pub fn geometry(&self) -> &Geometry {
        &self.geo
    }
    pub fn mesh_stiffness(&self) -> &MeshStiffness {
        &self.stiffness
    }
    pub fn profile_deviations(&self) -> &ProfileDeviations {
        &self.profiles
    }
    pub fn tooth_fault(&self) -> Option<&ToothFault> {
        self.fault.as_ref()
    }
    pub fn system(&self) -> &System {
        &self.system
    }
    pub fn state(&self) -> &State {
        &self.state
    }
    pub fn time(&self) -> f64 {
        self.state.time
    }
    /// Restore a snapshot taken from this simulation (same parameters).
    pub fn set_state(&mut self, s: State) {
        self.state = s;
    }

    /// Pairs inside the path of contact for a mesh travel, with the faulty pair's direction.
    /// Returns (pairs, count, fault angle, fault arm, fault error, faulty pair active).
    fn pairs_at(&self, index: i64, travel: f64) -> ([Pair; MAX_PAIRS], usize, f64, f64, f64, bool) {
        let geo = &self.geo;
        let (zp, zg) = (self.params.pinion.teeth as i64, self.params.gear.teeth as i64);
        let mut pairs = [Pair::default(); MAX_PAIRS];
        let mut n = 0;
        let (mut psi, mut arm, mut ferr, mut active) = (geo.pressure_angle, geo.gear.base, 0.0, false);
        let mut m = 0i64;
        let (mut j, mut k) = (index.rem_euclid(zp), index.rem_euclid(zg));
        // Membership is decided in travel space, the same arithmetic as the event thresholds.
        while travel + m as f64 * geo.base_pitch <= geo.length && n < MAX_PAIRS {
            let s = geo.s_start + travel + m as f64 * geo.base_pitch;
            // Older pairs hold the previous teeth of both gears.
            if m > 0 {
                j = if j == 0 { zp - 1 } else { j - 1 };
                k = if k == 0 { zg - 1 } else { k - 1 };
            }
            let (j, k) = (j as usize, k as usize);
            let (u_p, u_g) = geo.normalised_roll(s);
            let mut pair = Pair {
                stiffness: self.stiffness.pair.eval(s),
                profile_error: self.profiles.pair_error(j, u_p, k, u_g),
                fault_error: 0.0,
                faulty: false,
            };
            if let Some(f) = &self.fault {
                if k as u32 == f.tooth && s >= f.active.0 && s <= f.active.1 {
                    ferr = f.displacement_error.eval(s);
                    // Interpolating next to an unreachable grid point: treat as unreachable.
                    if ferr < -0.5 {
                        ferr = NO_CONTACT;
                    }
                    psi = f.contact_angle.eval(s);
                    arm = f.gear_arm.eval(s);
                    pair.fault_error = ferr;
                    pair.faulty = true;
                    active = true;
                }
            }
            pairs[n] = pair;
            n += 1;
            m += 1;
        }
        (pairs, n, psi, arm, ferr, active)
    }

    /// Participation of each active mode in the faulty pair's direction.
    fn fault_participation(&self, psi: f64, arm: f64, out: &mut [f64; NDOF]) {
        let (s, c) = psi.sin_cos();
        let rbp = self.geo.pinion.base;
        let r = &self.rows;
        for a in 0..self.modes.len() {
            out[a] = s * (r[PINION_X][a] - r[GEAR_X][a]) + c * (r[PINION_Y][a] - r[GEAR_Y][a]) + rbp * r[PINION_ROT][a]
                - arm * r[GEAR_ROT][a];
        }
    }

    /// Static equilibrium for the current inputs at the current mesh position (MODEL §6 start).
    fn static_equilibrium(&mut self) {
        let na = self.modes.len();
        let w2: Vec<f64> = self.modes.iter().map(|&i| self.system.omega[i].powi(2)).collect();
        let (pairs, n, psi, arm, ferr, two_d) = self.pairs_at(self.state.mesh_index, self.state.mesh_travel);
        let mut c = [0.0; NDOF];
        self.fault_participation(psi, arm, &mut c);
        let tb = self.state.inputs.brake_torque;
        let mut cp = Coupling { y1_free: 0.0, y2_free: 0.0, a11: 0.0, a12: 0.0, a22: 0.0, k_mean: self.stiffness.mean };
        for a in 0..na {
            let ext = self.b_brake[a] * tb / w2[a];
            cp.y1_free += self.b_nom[a] * ext;
            cp.y2_free += c[a] * ext;
            cp.a11 += self.b_nom[a] * self.b_nom[a] / w2[a];
            cp.a12 += self.b_nom[a] * c[a] / w2[a];
            cp.a22 += c[a] * c[a] / w2[a];
        }
        let sol = mesh_force::solve(&self.law, &pairs[..n], &cp, two_d);
        let st = &mut self.state;
        for a in 0..na {
            let fm = self.b_nom[a] * sol.p1 + c[a] * sol.p2;
            st.mesh_modal[a] = fm;
            st.eta[a] = (self.b_brake[a] * tb + fm) / w2[a];
            st.eta_dot[a] = 0.0;
        }
        st.solution = sol;
        st.fault_angle = psi;
        st.fault_error = ferr;
    }

    fn fresh_coefficients(&self, h: f64) -> StepCache {
        let zeta = self.system.damping_ratio;
        let mut coeff = [StepCoefficients::default(); NDOF];
        for (c, &i) in coeff.iter_mut().zip(&self.modes) {
            *c = StepCoefficients::new(self.system.omega[i], zeta, h);
        }
        let a11 = coeff.iter().zip(&self.b_nom).map(|(c, b)| c.b1[0] * b * b).sum();
        StepCache { h, coeff, a11 }
    }

    fn coefficients(&mut self, h: f64) {
        if self.cache.as_ref().is_none_or(|c| c.h != h) {
            self.cache = Some(self.fresh_coefficients(h));
        }
    }

    /// Advance by `dt` > 0 under `inputs`, held constant over the interval. A change of motor
    /// speed acts at the start of the interval as a step of the prescribed motor: the bodies keep
    /// their absolute velocities, so the deviation velocities jump (the exact impulse response).
    pub fn advance(&mut self, dt: f64, inputs: Inputs) -> Result<(), SimError> {
        self.advance_inner::<false>(dt, inputs, |_, _, _| {})
    }

    /// `advance`, calling `observe(time, gear angle, vibration.acceleration_y)` after every
    /// internal step: the sampling an online synchronous average needs (MODEL §9).
    pub fn advance_observed(&mut self, dt: f64, inputs: Inputs, observe: impl FnMut(f64, f64, f64)) -> Result<(), SimError> {
        self.advance_inner::<true>(dt, inputs, observe)
    }

    /// OBSERVE = false skips the sensor computation in the step loop.
    fn advance_inner<const OBSERVE: bool>(&mut self, dt: f64, inputs: Inputs, mut observe: impl FnMut(f64, f64, f64)) -> Result<(), SimError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SimError::BadArgument { name: "communication step", value: dt, allowed: "> 0" });
        }
        for (name, v) in [("motor.speed", inputs.motor_speed), ("brake.torque", inputs.brake_torque)] {
            if !v.is_finite() {
                return Err(SimError::BadArgument { name, value: v, allowed: "a finite number" });
            }
        }
        let d_omega = inputs.motor_speed - self.state.inputs.motor_speed;
        if d_omega != 0.0 {
            for a in 0..self.modes.len() {
                self.state.eta_dot[a] -= d_omega * self.b_speed[a];
            }
        }
        self.state.inputs = inputs;
        // Importers compute communication steps as differences of absolute times, a few ulps off
        // a multiple of the solver step: within 1e-6 of a step that is the multiple, stepped with
        // solver.step itself, so the trajectory does not depend on the importer's time arithmetic.
        // Otherwise the interval is split into equal steps no longer than solver.step.
        let ratio = dt / self.params.solver_step;
        let (n, h) = if ratio.round() >= 1.0 && (ratio - ratio.round()).abs() <= 1e-6 {
            (ratio.round() as u64, self.params.solver_step)
        } else {
            let n = ratio.ceil().max(1.0) as u64;
            (n, dt / n as f64)
        };
        self.coefficients(h);
        let t0 = self.state.time;
        for k in 1..=n {
            self.step(h);
            self.state.time = if k == n { t0 + dt } else { t0 + dt * (k as f64 / n as f64) };
            if OBSERVE {
                let (angle, acc_y) = self.sensor();
                observe(self.state.time, angle, acc_y);
            }
        }
        self.state.time = t0 + dt;
        let ok = self.state.eta.iter().chain(&self.state.eta_dot).all(|x| x.is_finite());
        if ok {
            Ok(())
        } else {
            Err(SimError::NotFinite { time: self.state.time })
        }
    }

    /// One internal step of length h. Mesh-stiffness jumps (a pair entering or leaving the path)
    /// and contact changes are non-smooth: resolved only to the step grid they would cost O(h)
    /// impulse errors with a large constant, so the step is split at its first event (kinematic
    /// events exactly, contact events by linear interpolation of the compression) and the rest
    /// is stepped again, up to MAX_SPLITS times.
    fn step(&mut self, h: f64) {
        let cache = self.cache.take().expect("coefficients set");
        let next = self.substep(&self.state, h, &cache);
        self.cache = Some(cache);
        self.finish_piece(next, h, 0);
    }

    fn finish_piece(&mut self, next: State, h: f64, depth: u32) {
        if depth < MAX_SPLITS {
            if let Some((theta, kinematic)) = self.first_event(&self.state, &next) {
                let first = self.fresh_coefficients(theta * h);
                self.state = self.substep(&self.state, theta * h, &first);
                if let Some((index, travel)) = kinematic {
                    // Land exactly after the pair change; the displacement is continuous, the
                    // force jumps: start the rest of the step from its right-hand limit.
                    self.state.mesh_index = index;
                    self.state.mesh_travel = travel;
                    self.refresh_mesh_force();
                }
                let rest_h = (1.0 - theta) * h;
                let rest = self.fresh_coefficients(rest_h);
                let next = self.substep(&self.state, rest_h, &rest);
                self.finish_piece(next, rest_h, depth + 1);
                return;
            }
        }
        self.state = next;
    }

    /// The mesh position just after the travel passes `target` (unwrapped, relative to the
    /// current index) in the direction of `delta`: the pair set of the far side.
    fn after_event(&self, index: i64, target: f64, delta: f64) -> (i64, f64) {
        let pb = self.geo.base_pitch;
        let k = (target / pb).floor();
        let (mut index, mut travel) = (index + k as i64, target - k * pb);
        let count = |tr: f64| (0..MAX_PAIRS).take_while(|&m| tr + m as f64 * pb <= self.geo.length).count();
        let before = count(travel);
        // Nudge across the threshold in floating point until the pair set has changed.
        for _ in 0..64 {
            if travel >= pb {
                travel = 0.0;
                index += 1;
            }
            if travel < 0.0 {
                travel = pb.next_down();
                index -= 1;
            }
            if delta > 0.0 && (travel == 0.0 && k != 0.0 || count(travel) != before) {
                break;
            }
            if delta < 0.0 && count(travel) != before {
                break;
            }
            travel = if delta > 0.0 { travel.next_up() } else { travel.next_down() };
        }
        (index, travel)
    }

    /// Re-evaluate the mesh force at the current displacement (after a change of the pair set).
    fn refresh_mesh_force(&mut self) {
        let na = self.modes.len();
        let st = &self.state;
        let (pairs, n, psi, arm, ferr, two_d) = self.pairs_at(st.mesh_index, st.mesh_travel);
        let mut c = [0.0; NDOF];
        self.fault_participation(psi, arm, &mut c);
        let y1: f64 = (0..na).map(|a| self.b_nom[a] * st.eta[a]).sum();
        let y2: f64 = if two_d { (0..na).map(|a| c[a] * st.eta[a]).sum() } else { 0.0 };
        let ev = self.law.evaluate(&pairs[..n], y1, y2);
        let (p1, p2) = (self.stiffness.mean * y1 - ev.nominal_force, -ev.fault_force);
        let st = &mut self.state;
        for a in 0..na {
            st.mesh_modal[a] = self.b_nom[a] * p1 + if two_d { c[a] * p2 } else { 0.0 };
        }
        st.solution = Solution { y1, y2, p1, p2, eval: ev };
        st.fault_angle = psi;
        st.fault_error = ferr;
    }

    /// Fraction of the step at which its first event happens, if one lies inside it, and for a
    /// pair change the exact mesh position just after it.
    fn first_event(&self, s0: &State, s1: &State) -> Option<(f64, Option<(i64, f64)>)> {
        const EDGE: f64 = 1e-9;
        let geo = &self.geo;
        let pb = geo.base_pitch;
        let shift = s1.mesh_index - s0.mesh_index;
        let delta = shift as f64 * pb + (s1.mesh_travel - s0.mesh_travel);
        let mut first = f64::INFINITY;
        let mut kin: Option<f64> = None;
        // A pair enters or leaves where the travel passes s_start or s_end modulo the base pitch.
        if delta != 0.0 {
            for e in [0.0, self.exit_travel] {
                let k = (s0.mesh_travel - e) / pb;
                let target = if delta > 0.0 { e + pb * (k.floor() + 1.0) } else { e + pb * (k.ceil() - 1.0) };
                let theta = (target - s0.mesh_travel) / delta;
                if theta > 0.0 && theta < 1.0 && theta < first {
                    first = theta;
                    kin = Some(target);
                }
            }
        }
        let mut consider = |theta: f64| {
            if theta > EDGE && theta < 1.0 - EDGE && theta < first {
                first = theta;
                kin = None;
            }
        };
        // Contact changes: only when some pair present at both ends changed its piece.
        let (a, b) = (&s0.solution, &s1.solution);
        let aligned = if shift >= 0 { a.eval.pieces << (2 * shift as u32).min(31) } else { a.eval.pieces >> (2 * (-shift) as u32).min(31) };
        let mask = if shift >= 0 { !((1u32 << (2 * shift as u32).min(31)) - 1) } else { u32::MAX };
        let changed = (aligned ^ b.eval.pieces) & mask != 0;
        if changed && self.law.model == super::parameters::ContactModel::Unilateral {
            let (p0, n0, ..) = self.pairs_at(s0.mesh_index, s0.mesh_travel);
            let (p1, n1, ..) = self.pairs_at(s1.mesh_index, s1.mesh_travel);
            let clearance = self.law.clearance;
            for m0 in 0..n0 {
                let m1 = m0 as i64 + shift;
                if m1 < 0 || m1 >= n1 as i64 {
                    continue;
                }
                let m1 = m1 as usize;
                let piece0 = (a.eval.pieces >> (2 * m0)) & 3;
                let piece1 = (b.eval.pieces >> (2 * m1)) & 3;
                if piece0 == piece1 {
                    continue;
                }
                let (q0, q1) = (&p0[m0], &p1[m1]);
                let drive = |p: &Pair, sol: &Solution| {
                    let y = if p.faulty { sol.y2 } else { sol.y1 };
                    y + p.profile_error + p.fault_error
                };
                let back = |p: &Pair, sol: &Solution| sol.y1 + p.profile_error + clearance;
                if (piece0 == 1) != (piece1 == 1) && q0.fault_error != NO_CONTACT && q1.fault_error != NO_CONTACT {
                    let (c0, c1) = (drive(q0, a), drive(q1, b));
                    if c0 != c1 {
                        consider(c0 / (c0 - c1));
                    }
                }
                if (piece0 == 2) != (piece1 == 2) {
                    let (c0, c1) = (back(q0, a), back(q1, b));
                    if c0 != c1 {
                        consider(c0 / (c0 - c1));
                    }
                }
            }
        }
        let kinematic = kin.map(|target| self.after_event(s0.mesh_index, target, delta));
        first.is_finite().then_some((first, kinematic))
    }

    /// The state after a step of length h from `from` (coefficients for h in `cache`).
    fn substep(&self, from: &State, h: f64, cache: &StepCache) -> State {
        let na = self.modes.len();
        let omega = from.inputs.motor_speed;
        let tb = from.inputs.brake_torque;
        let pb = self.geo.base_pitch;
        let mut st = from.clone();
        // Rigid-body kinematics: the mesh advances with the motor angle.
        st.motor_angle += omega * h;
        st.mesh_travel += self.geo.pinion.base * omega * h;
        while st.mesh_travel >= pb {
            st.mesh_travel -= pb;
            st.mesh_index += 1;
        }
        while st.mesh_travel < 0.0 {
            st.mesh_travel += pb;
            st.mesh_index -= 1;
        }
        // Free response: the step with the end-of-step mesh departure force left at zero.
        let mut eta_f = [0.0; NDOF];
        let mut v_f = [0.0; NDOF];
        let mut y1_free = 0.0;
        for a in 0..na {
            let c = &cache.coeff[a];
            let ext = self.b_brake[a] * tb;
            let f0 = ext + st.mesh_modal[a];
            eta_f[a] = c.a[0][0] * st.eta[a] + c.a[0][1] * st.eta_dot[a] + c.b0[0] * f0 + c.b1[0] * ext;
            v_f[a] = c.a[1][0] * st.eta[a] + c.a[1][1] * st.eta_dot[a] + c.b0[1] * f0 + c.b1[1] * ext;
            y1_free += self.b_nom[a] * eta_f[a];
        }
        let (pairs, np, psi, arm, ferr, two_d) = self.pairs_at(st.mesh_index, st.mesh_travel);
        let mut c = [0.0; NDOF];
        let mut cp = Coupling { y1_free, y2_free: 0.0, a11: cache.a11, a12: 0.0, a22: 0.0, k_mean: self.stiffness.mean };
        if two_d {
            self.fault_participation(psi, arm, &mut c);
            for a in 0..na {
                let b1 = cache.coeff[a].b1[0];
                cp.y2_free += c[a] * eta_f[a];
                cp.a12 += b1 * self.b_nom[a] * c[a];
                cp.a22 += b1 * c[a] * c[a];
            }
        }
        let sol = mesh_force::solve(&self.law, &pairs[..np], &cp, two_d);
        for a in 0..na {
            let co = &cache.coeff[a];
            let fm = self.b_nom[a] * sol.p1 + c[a] * sol.p2;
            st.eta[a] = eta_f[a] + co.b1[0] * fm;
            st.eta_dot[a] = v_f[a] + co.b1[1] * fm;
            st.mesh_modal[a] = fm;
        }
        st.solution = sol;
        st.fault_angle = psi;
        st.fault_error = ferr;
        st
    }

    /// Physical displacement of a DOF from the modal state.
    fn dof(&self, d: usize, modal: &[f64; NDOF]) -> f64 {
        self.rows[d].iter().zip(modal).map(|(r, m)| r * m).sum()
    }

    /// Modal accelerations from the equations of motion at the current state and mesh force.
    fn modal_acceleration(&self) -> [f64; NDOF] {
        let st = &self.state;
        let zeta = self.system.damping_ratio;
        let tb = st.inputs.brake_torque;
        let mut acc = [0.0; NDOF];
        for a in 0..self.modes.len() {
            let w = self.system.omega[self.modes[a]];
            acc[a] = self.b_brake[a] * tb + st.mesh_modal[a] - 2.0 * zeta * w * st.eta_dot[a] - w * w * st.eta[a];
        }
        acc
    }

    /// Gear angle and vibration.acceleration_y, computed exactly as `outputs` computes them.
    pub fn sensor(&self) -> (f64, f64) {
        let acc = self.modal_acceleration();
        let angle = self.state.motor_angle * self.ratio + self.dof(GEAR_ROT, &self.state.eta);
        (angle, self.dof(PINION_Y, &acc) + self.dof(GEAR_Y, &acc))
    }

    pub fn outputs(&self) -> Outputs {
        let st = &self.state;
        let acc = self.modal_acceleration();
        let q = |d| self.dof(d, &st.eta);
        let v = |d| self.dof(d, &st.eta_dot);
        let a = |d| self.dof(d, &acc);
        let p = &self.params;
        let pin_acc = [a(PINION_X), a(PINION_Y), a(PINION_Z)];
        let gear_acc = [a(GEAR_X), a(GEAR_Y), a(GEAR_Z)];
        let sol = &st.solution;
        let alpha = self.geo.pressure_angle;
        let (fn_, ff) = (sol.eval.nominal_force, sol.eval.fault_force);
        let fx = fn_ * alpha.sin() + ff * st.fault_angle.sin();
        let fy = fn_ * alpha.cos() + ff * st.fault_angle.cos();
        // Angle of the resultant's line; a back-flank resultant points the other way along it.
        let contact_angle = if fx == 0.0 && fy == 0.0 {
            alpha
        } else if fy >= 0.0 {
            fx.atan2(fy)
        } else {
            (-fx).atan2(-fy)
        };
        Outputs {
            time: st.time,
            pinion_bearing_force: [PINION_X, PINION_Y, PINION_Z].map(|d| p.pinion.bearing_stiffness * q(d)),
            gear_bearing_force: [GEAR_X, GEAR_Y, GEAR_Z].map(|d| p.gear.bearing_stiffness * q(d)),
            pinion_acceleration: pin_acc,
            gear_acceleration: gear_acc,
            vibration_acceleration: [0, 1, 2].map(|i| pin_acc[i] + gear_acc[i]),
            mesh_contact_angle: contact_angle,
            mesh_force: fn_ + ff,
            mesh_stiffness: sol.eval.slope_nominal + sol.eval.slope_fault,
            mesh_transmission_error: self.geo.pinion.base * q(PINION_ROT) - self.geo.gear.base * q(GEAR_ROT),
            mesh_pairs_in_contact: sol.eval.pairs_in_contact,
            mesh_in_contact: sol.eval.pairs_in_contact > 0,
            fault_displacement_error: if st.fault_error == NO_CONTACT { 0.0 } else { st.fault_error },
            pinion_angle: st.motor_angle + q(PINION_ROT),
            pinion_speed: st.inputs.motor_speed + v(PINION_ROT),
            gear_angle: st.motor_angle * self.ratio + q(GEAR_ROT),
            gear_speed: st.inputs.motor_speed * self.ratio + v(GEAR_ROT),
            brake_speed: st.inputs.motor_speed * self.ratio + v(BRAKE_ROT),
            motor_torque: -p.pinion.shaft_stiffness * q(PINION_ROT),
        }
    }

    /// Physical DOF displacements and velocities (for checks against other integrators).
    pub fn physical_state(&self) -> (Vec13, Vec13) {
        let st = &self.state;
        (Vec13::from_fn(|d, _| self.dof(d, &st.eta)), Vec13::from_fn(|d, _| self.dof(d, &st.eta_dot)))
    }

    /// Generalised mesh force on the DOFs (already with the minus sign: it enters the right-hand
    /// side) for a physical displacement q at a mesh travel, straight from the contact law. For an
    /// independent integrator; the step loop never calls it.
    pub fn mesh_generalised_force(&self, motor_angle: f64, q: &Vec13) -> Vec13 {
        let total = self.geo.pinion.base * motor_angle;
        let pb = self.geo.base_pitch;
        let index = (total / pb).floor();
        let (pairs, n, psi, arm, _, two_d) = self.pairs_at(index as i64, total - index * pb);
        let g0 = self.system.g_nominal;
        let gf = mesh_direction(psi, self.geo.pinion.base, arm);
        let ev = self.law.evaluate(&pairs[..n], g0.dot(q), if two_d { gf.dot(q) } else { 0.0 });
        -(g0 * ev.nominal_force + gf * ev.fault_force)
    }
}
