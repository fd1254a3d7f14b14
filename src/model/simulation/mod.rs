//! The simulation value (docs/model.md §6–7): owns the state, advances by any interval under given
//! inputs, and reports every output of docs/model.md §8.
//!
//! Time integration: the linear system with the mean mesh stiffness is propagated exactly in modal
//! coordinates (force linear over each step), and the mesh force's departure from that spring is
//! solved implicitly at the end of each step (`mesh_force::solve`). O(modes) per step and
//! unconditionally stable.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::corner_contact::{CornerContact, COS, GAP, GEAR_ARM, PINION_ARM, SIN};
use super::geometry::Geometry;
use super::mesh_force::{self, ContactLaw, Coupling, Pair, PairKind, Piece, Solution, APPROACH, FAULT, MAX_DIRS, NOMINAL, RECESS};
use super::mesh_stiffness::MeshStiffness;
use super::modal_step::StepCoefficients;
use super::parameters::{check_ranges, ParameterError, Parameters};
use super::profile_deviation::ProfileDeviations;
use super::system::*;
use super::tooth_fault::{ToothFault, NO_CONTACT};

/// Inputs of docs/model.md §8, held constant over an interval.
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

/// Every output of docs/model.md §8 at the current time. SI units.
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
    /// Geometric contact angle of the faulty pair (alpha when it is out of mesh or healthy), rad.
    pub fault_contact_angle: f64,
    pub pinion_angle: f64,
    pub pinion_speed: f64,
    pub gear_angle: f64,
    pub gear_speed: f64,
    pub brake_speed: f64,
    /// Torque the motor delivers to the input shaft (spring torque at the flange), N m.
    pub motor_torque: f64,
    /// Power the modal damping dissipates, W: the sum over modes of 2 zeta omega (d eta/dt)^2
    /// (mass-normalised modes). With the motor's and the brake's power it closes the energy
    /// balance of a co-simulated rig (docs/model.md §6).
    pub damping_power: f64,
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
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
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

/// Most pairs that can touch at once: one before A, up to three inside the path (contact ratio
/// below 3 for spur gears), and those after E within one base pitch.
pub const MAX_PAIRS: usize = 6;

/// A contact normal: its angle psi to the pitch-circle tangent (as sin and cos) and its arms
/// about both centres.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Normal {
    pub sin: f64,
    pub cos: f64,
    pub pinion_arm: f64,
    pub gear_arm: f64,
}

impl Normal {
    fn from_angle(psi: f64, pinion_arm: f64, gear_arm: f64) -> Self {
        let (sin, cos) = psi.sin_cos();
        Normal { sin, cos, pinion_arm, gear_arm }
    }
    fn direction(&self) -> Vec13 {
        mesh_direction_sc(self.sin, self.cos, self.pinion_arm, self.gear_arm)
    }
}

/// Everything the contact law needs at one mesh position. Slot i holds the pair m = i - 1 base
/// pitches older than the newest pair inside the path, so slots shift with the mesh index exactly
/// as the pairs do; an empty slot holds a pair that never touches.
#[derive(Clone, Copy, Debug)]
struct MeshPosition {
    pairs: [Pair; MAX_PAIRS],
    n: usize,
    normals: [Normal; MAX_DIRS],
    present: [bool; MAX_DIRS],
    fault_angle: f64,
    fault_error: f64,
}

const EMPTY: Pair = Pair { kind: PairKind::ApproachCorner, dir: APPROACH as u8, stiffness: 0.0, profile_error: 0.0, offset: NO_CONTACT };

impl MeshPosition {
    fn empty() -> Self {
        MeshPosition {
            pairs: [EMPTY; MAX_PAIRS],
            n: 0,
            normals: [Normal::default(); MAX_DIRS],
            present: [true, false, false, false],
            fault_angle: 0.0,
            fault_error: 0.0,
        }
    }
}

/// The DOFs a contact normal involves, in the order `in_plane_approach` reads them.
const IN_PLANE: [usize; 6] = [PINION_X, PINION_Y, PINION_ROT, GEAR_X, GEAR_Y, GEAR_ROT];

/// Approach along a normal from the in-plane displacements (the gradient of `mesh_direction`).
#[inline]
fn in_plane_approach(n: &Normal, q: &[f64; 6]) -> f64 {
    n.sin * (q[0] - q[3]) + n.cos * (q[1] - q[4]) + n.pinion_arm * q[2] - n.gear_arm * q[5]
}

/// Zone of a pair at travel-space position x = s - s_start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Zone {
    Outside,
    Approach,
    Path,
    Recess,
}

/// One pair as the tests and users inspect it: where it is, how it touches and what it carries.
#[derive(Clone, Debug, PartialEq)]
pub struct PairReport {
    pub kind: PairKind,
    /// Pinion roll distance of the pair's (virtual) contact point on the line of action, m.
    pub roll: f64,
    /// Gradient of the drive-flank approach with respect to the 13 DOFs (its contact normal).
    pub direction: Vec13,
    pub stiffness: f64,
    /// Constant part of the drive compression: profile errors + fault error - corner gap, m;
    /// None where the drive flank cannot touch (cut away).
    pub drive_offset: Option<f64>,
    /// Constant part of the back compression (profile errors + 2b) for pairs inside the path.
    pub back_offset: Option<f64>,
    /// Force now, positive pushing on the drive flank, negative pushing on the back flank, N.
    pub force: f64,
    pub piece: Piece,
}

struct StepCache {
    h: f64,
    coeff: [StepCoefficients; NDOF],
    a00: f64,
}

/// A step is split at most this many times at its contact or pair-change events.
const MAX_SPLITS: u32 = 4;

pub struct Simulation {
    params: Parameters,
    geo: Geometry,
    stiffness: MeshStiffness,
    profiles: ProfileDeviations,
    fault: Option<ToothFault>,
    corner: Option<CornerContact>,
    system: System,
    law: ContactLaw,
    ratio: f64,
    // Per active mode: participation in the nominal mesh direction, the brake torque, the
    // motor-speed jump, and rows of the physical DOFs the outputs and the other normals need.
    modes: Vec<usize>,
    b_nom: Vec<f64>,
    b_brake: Vec<f64>,
    b_speed: Vec<f64>,
    rows: [Vec<f64>; NDOF],
    cache: Option<StepCache>,
    /// Zone boundaries in travel space (s - s_start): corner reach before A, the path, corner
    /// reach after E. Without corner contact the outer two equal the inner two.
    bounds: [f64; 4],
    /// The bounds modulo the base pitch: the travels at which some pair changes zone.
    thresholds: [f64; 4],
    // Boxed, and swapped with the step buffers rather than copied: a step only moves pointers.
    state: Box<State>,
    /// The mesh position of `state`, kept so event location need not rebuild it.
    pos: Box<MeshPosition>,
    /// Buffers for the end of a step and for the first piece of a split step.
    next: Option<Buf>,
    spare: Option<Buf>,
}

/// A state with its mesh position: a step's result.
struct Buf {
    state: Box<State>,
    pos: Box<MeshPosition>,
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
        let fault = ToothFault::new(&params, &geo)?;
        let stiffness = MeshStiffness::new(&params, &geo);
        let profiles = ProfileDeviations::new(&params);
        let system = System::new(&params, &geo, stiffness.mean);
        let ratio = params.pinion.teeth as f64 / params.gear.teeth as f64;
        let law = ContactLaw { model: params.contact_model, clearance: 2.0 * params.half_backlash };
        // Corner contact belongs to the unilateral law; the linear law has no contact loss to limit.
        let corner = (params.corner_contact && law.model == super::parameters::ContactModel::Unilateral).then(|| {
            let k = (stiffness.pair.eval(geo.s_start), stiffness.pair.eval(geo.s_end));
            CornerContact::new(&geo, params.module, params.dedendum_coefficient, params.fillet_radius_coefficient, k, fault.as_ref())
        });
        let bounds = match &corner {
            Some(c) => [-c.approach.reach(), 0.0, geo.length, geo.length + c.recess.reach()],
            None => [0.0, 0.0, geo.length, geo.length],
        };
        let geo_pb = geo.base_pitch;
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
            corner,
            system,
            law,
            ratio,
            modes,
            b_nom,
            b_brake,
            b_speed,
            rows,
            cache: None,
            bounds,
            thresholds: bounds.map(|b| b - geo_pb * (b / geo_pb).floor()),
            state: Box::new(state),
            pos: Box::new(MeshPosition::empty()),
            next: Some(Buf { state: Box::new(state), pos: Box::new(MeshPosition::empty()) }),
            spare: Some(Buf { state: Box::new(state), pos: Box::new(MeshPosition::empty()) }),
        };
        *sim.pos = sim.mesh_at(0, 0.0);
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
    /// Corner-contact tables (None with `corner_contact` off or the linear law).
    pub fn corner_contact(&self) -> Option<&CornerContact> {
        self.corner.as_ref()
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
    /// Whether a state could belong to this simulation: finite, the mesh position inside its
    /// base pitch, and the bodies within a physical bound of their rigid motion (10 mm, 1 rad,
    /// 1e4 m/s or rad/s; far beyond any deflection the model makes). For states from bytes.
    pub fn check_state(&self, s: &State) -> Result<(), String> {
        let na = self.modes.len();
        let nums = [s.time, s.motor_angle, s.mesh_travel, s.inputs.motor_speed, s.inputs.brake_torque, s.fault_angle, s.fault_error];
        let arrays = s.eta.iter().chain(&s.eta_dot).chain(&s.mesh_modal).chain(&s.solution.y).chain(&s.solution.p);
        if !nums.iter().chain(arrays).all(|x| x.is_finite()) {
            return Err("the model state holds a non-finite number".into());
        }
        if !(s.mesh_travel >= 0.0 && s.mesh_travel < self.geo.base_pitch) {
            return Err(format!("mesh travel {} m in the state lies outside the base pitch", s.mesh_travel));
        }
        if s.eta[na..].iter().chain(&s.eta_dot[na..]).any(|&x| x != 0.0) {
            return Err("the state moves modes that no force reaches".into());
        }
        for d in 0..NDOF {
            let (q, v) = (self.dof(d, &s.eta), self.dof(d, &s.eta_dot));
            let bound = if matches!(d, PINION_ROT | GEAR_ROT | BRAKE_ROT | PINION_TILT_X | PINION_TILT_Y | GEAR_TILT_X | GEAR_TILT_Y) {
                1.0
            } else {
                0.01
            };
            if q.abs() > bound || v.abs() > 1e4 {
                return Err(format!("degree of freedom {d} in the state is at {q:e} (velocity {v:e}), beyond the physical bound {bound}"));
            }
        }
        Ok(())
    }

    /// Restore a snapshot taken from this simulation (same parameters).
    pub fn set_state(&mut self, s: State) {
        *self.pos = self.mesh_at(s.mesh_index, s.mesh_travel);
        *self.state = s;
    }

    #[inline]
    fn zone(&self, x: f64) -> Zone {
        let b = &self.bounds;
        if x < b[0] {
            Zone::Outside
        } else if x < b[1] {
            Zone::Approach
        } else if x <= b[2] {
            Zone::Path
        } else if x <= b[3] {
            Zone::Recess
        } else {
            Zone::Outside
        }
    }

    /// The pairs that can touch at a mesh travel, with their normals.
    fn mesh_at(&self, index: i64, travel: f64) -> MeshPosition {
        let mut pos = MeshPosition::empty();
        self.mesh_at_into(index, travel, &mut pos);
        pos
    }

    fn mesh_at_into(&self, index: i64, travel: f64, pos: &mut MeshPosition) {
        let geo = &self.geo;
        let (zp, zg) = (self.params.pinion.teeth as i64, self.params.gear.teeth as i64);
        let alpha = geo.pressure_angle;
        let nominal = Normal::from_angle(alpha, geo.pinion.base, geo.gear.base);
        // Slot 0 holds the pair one base pitch younger than the newest in the path: the next teeth.
        let (mut j, mut k) = ((index + 1).rem_euclid(zp), (index + 1).rem_euclid(zg));
        pos.n = 0;
        pos.normals[NOMINAL] = nominal;
        pos.present = [true, false, false, false];
        pos.fault_angle = alpha;
        pos.fault_error = 0.0;
        for slot in 0..MAX_PAIRS {
            let m = slot as i64 - 1;
            // Older pairs hold the previous teeth of both gears.
            if slot > 0 {
                j = if j == 0 { zp - 1 } else { j - 1 };
                k = if k == 0 { zg - 1 } else { k - 1 };
            }
            // Membership is decided in travel space, the same arithmetic as the event thresholds.
            let x = travel + m as f64 * geo.base_pitch;
            let zone = self.zone(x);
            if zone == Zone::Outside {
                if x > self.bounds[3] {
                    break;
                }
                pos.pairs[slot] = EMPTY;
                pos.n = slot + 1;
                continue;
            }
            pos.n = slot + 1;
            let s = geo.s_start + x;
            let (j, k) = (j as usize, k as usize);
            let (u_p, u_g) = geo.normalised_roll(s);
            // Outside the path the corner sits at the profile's end: the tables clamp u to [0, 1].
            let profile_error = self.profiles.pair_error(j, u_p, k, u_g);
            let faulty_tooth = self.fault.as_ref().is_some_and(|f| k as u32 == f.tooth);
            let pair = match zone {
                Zone::Path => {
                    let mut pair = Pair {
                        kind: PairKind::Path,
                        dir: NOMINAL as u8,
                        stiffness: self.stiffness.pair.eval(s),
                        profile_error,
                        offset: 0.0,
                    };
                    if let Some(f) = self.fault.as_ref().filter(|f| faulty_tooth && s >= f.active.0 && s <= f.active.1) {
                        let mut ferr = f.displacement_error.eval(s);
                        // Interpolating next to an unreachable grid point: treat as unreachable.
                        if ferr < -0.5 {
                            ferr = NO_CONTACT;
                        }
                        let psi = f.contact_angle.eval(s);
                        pos.normals[FAULT] = Normal::from_angle(psi, geo.pinion.base, f.gear_arm.eval(s));
                        pos.present[FAULT] = true;
                        pos.fault_angle = psi;
                        pos.fault_error = ferr;
                        pair.dir = FAULT as u8;
                        pair.offset = ferr;
                    }
                    pair
                }
                Zone::Approach | Zone::Recess => {
                    let corner = self.corner.as_ref().expect("corner zones exist only with corner contact");
                    let (side, dir, kind) = if zone == Zone::Approach {
                        (&corner.approach, APPROACH, PairKind::ApproachCorner)
                    } else {
                        (&corner.recess, RECESS, PairKind::RecessCorner)
                    };
                    let v = side.table.eval(s);
                    pos.normals[dir] = Normal { sin: v[SIN], cos: v[COS], pinion_arm: v[PINION_ARM], gear_arm: v[GEAR_ARM] };
                    pos.present[dir] = true;
                    let blocked = faulty_tooth && side.blocked_for_fault(s);
                    let offset = if blocked { NO_CONTACT } else { -v[GAP] };
                    Pair { kind, dir: dir as u8, stiffness: side.stiffness, profile_error, offset }
                }
                Zone::Outside => unreachable!(),
            };
            pos.pairs[slot] = pair;
        }
    }

    /// Participation of each active mode in a contact normal: delta = sin psi (x_p - x_g) +
    /// cos psi (y_p - y_g) + R_p phi_p - R_g phi_g (the same gradient as `mesh_direction`).
    fn participation(&self, nrm: &Normal, out: &mut [f64; NDOF]) {
        let (s, c) = (nrm.sin, nrm.cos);
        let r = &self.rows;
        for a in 0..self.modes.len() {
            out[a] = s * (r[PINION_X][a] - r[GEAR_X][a]) + c * (r[PINION_Y][a] - r[GEAR_Y][a]) + nrm.pinion_arm * r[PINION_ROT][a]
                - nrm.gear_arm * r[GEAR_ROT][a];
        }
    }

    /// Modal participation of every present normal (the nominal one precomputed).
    fn participations(&self, pos: &MeshPosition) -> [[f64; NDOF]; MAX_DIRS] {
        let mut c = [[0.0; NDOF]; MAX_DIRS];
        self.participations_into(&pos.present, &pos.normals, &mut c);
        c
    }

    fn participations_into(&self, present: &[bool; MAX_DIRS], normals: &[Normal; MAX_DIRS], c: &mut [[f64; NDOF]; MAX_DIRS]) {
        c[NOMINAL][..self.modes.len()].copy_from_slice(&self.b_nom);
        for d in 1..MAX_DIRS {
            if present[d] {
                self.participation(&normals[d], &mut c[d]);
            }
        }
    }

    /// Static equilibrium for the current inputs at the current mesh position (docs/model.md §6).
    fn static_equilibrium(&mut self) {
        let na = self.modes.len();
        let w2: Vec<f64> = self.modes.iter().map(|&i| self.system.omega[i].powi(2)).collect();
        let pos = self.mesh_at(self.state.mesh_index, self.state.mesh_travel);
        *self.pos = pos;
        let c = self.participations(&pos);
        let tb = self.state.inputs.brake_torque;
        let mut cp = Coupling { k_mean: self.stiffness.mean, present: pos.present, ..Default::default() };
        for d in (0..MAX_DIRS).filter(|&d| pos.present[d]) {
            for a in 0..na {
                cp.y_free[d] += c[d][a] * self.b_brake[a] * tb / w2[a];
            }
            for e in (0..MAX_DIRS).filter(|&e| pos.present[e]) {
                cp.a[d][e] = (0..na).map(|a| c[d][a] * c[e][a] / w2[a]).sum();
            }
        }
        let sol = mesh_force::solve(&self.law, &pos.pairs[..pos.n], &cp);
        let st = &mut self.state;
        for a in 0..na {
            let fm: f64 = (0..MAX_DIRS).map(|d| c[d][a] * sol.p[d]).sum();
            st.mesh_modal[a] = fm;
            st.eta[a] = (self.b_brake[a] * tb + fm) / w2[a];
            st.eta_dot[a] = 0.0;
        }
        st.solution = sol;
        st.fault_angle = pos.fault_angle;
        st.fault_error = pos.fault_error;
    }

    fn fresh_coefficients(&self, h: f64) -> StepCache {
        let zeta = self.system.damping_ratio;
        let mut coeff = [StepCoefficients::default(); NDOF];
        for (c, &i) in coeff.iter_mut().zip(&self.modes) {
            *c = StepCoefficients::new(self.system.omega[i], zeta, h);
        }
        let a00 = coeff.iter().zip(&self.b_nom).map(|(c, b)| c.b1[0] * b * b).sum();
        StepCache { h, coeff, a00 }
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
    /// internal step: the sampling an online synchronous average needs (docs/model.md §9).
    pub fn advance_observed(&mut self, dt: f64, inputs: Inputs, observe: impl FnMut(f64, f64, f64)) -> Result<(), SimError> {
        self.advance_inner::<true>(dt, inputs, observe)
    }

    /// OBSERVE = false skips the sensor computation in the step loop.
    fn advance_inner<const OBSERVE: bool>(
        &mut self,
        dt: f64,
        inputs: Inputs,
        mut observe: impl FnMut(f64, f64, f64),
    ) -> Result<(), SimError> {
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

    /// One internal step of length h. Zone changes (a pair entering or leaving the path or a
    /// corner reach) and contact changes are non-smooth: resolved only to the step grid they
    /// would cost O(h) impulse errors with a large constant, so the step is split at its first
    /// event (kinematic events exactly, contact events by linear interpolation of the
    /// compression) and the rest is stepped again, up to MAX_SPLITS times.
    fn step(&mut self, h: f64) {
        let cache = self.cache.take().expect("coefficients set");
        let mut next = self.next.take().expect("step buffer");
        self.substep(&self.state, h, &cache, &mut next);
        self.cache = Some(cache);
        self.finish_piece(next, h, 0);
    }

    fn finish_piece(&mut self, mut next: Buf, h: f64, depth: u32) {
        if depth < MAX_SPLITS {
            if let Some((theta, kinematic)) = self.first_event(&self.state, &self.pos, &next.state, &next.pos) {
                let first = self.fresh_coefficients(theta * h);
                let mut spare = self.spare.take().expect("step buffer");
                self.substep(&self.state, theta * h, &first, &mut spare);
                std::mem::swap(&mut self.state, &mut spare.state);
                std::mem::swap(&mut self.pos, &mut spare.pos);
                self.spare = Some(spare);
                if let Some((index, travel)) = kinematic {
                    // Land exactly after the zone change; the displacement is continuous, the
                    // force may jump: start the rest of the step from its right-hand limit.
                    self.state.mesh_index = index;
                    self.state.mesh_travel = travel;
                    self.refresh_mesh_force();
                }
                let rest_h = (1.0 - theta) * h;
                let rest = self.fresh_coefficients(rest_h);
                self.substep(&self.state, rest_h, &rest, &mut next);
                self.finish_piece(next, rest_h, depth + 1);
                return;
            }
        }
        std::mem::swap(&mut self.state, &mut next.state);
        std::mem::swap(&mut self.pos, &mut next.pos);
        self.next = Some(next);
    }

    /// The mesh position just after the pair `m` slots old at `index` passes the zone boundary
    /// `bound` (travel `target`, unwrapped relative to `index`) in the direction of `delta`.
    fn after_event(&self, index: i64, target: f64, m: i64, bound: f64, delta: f64) -> (i64, f64) {
        let pb = self.geo.base_pitch;
        let pair = index - m; // the pair's identity does not change with the index
        let k = (target / pb).floor();
        let (mut index, mut travel) = (index + k as i64, target - k * pb);
        let far = self.zone(bound + delta.signum() * 1e-12);
        // Nudge across the threshold in floating point until the pair is on the far side.
        for _ in 0..64 {
            if travel >= pb {
                travel = 0.0;
                index += 1;
            }
            if travel < 0.0 {
                travel = pb.next_down();
                index -= 1;
            }
            if self.zone(travel + (index - pair) as f64 * pb) == far {
                break;
            }
            travel = if delta > 0.0 { travel.next_up() } else { travel.next_down() };
        }
        (index, travel)
    }

    /// Re-evaluate the mesh force at the current displacement (after a zone change).
    fn refresh_mesh_force(&mut self) {
        let na = self.modes.len();
        let pos = self.mesh_at(self.state.mesh_index, self.state.mesh_travel);
        *self.pos = pos;
        let c = self.participations(&pos);
        let st = &self.state;
        let mut y = [0.0; MAX_DIRS];
        for d in (0..MAX_DIRS).filter(|&d| pos.present[d]) {
            y[d] = (0..na).map(|a| c[d][a] * st.eta[a]).sum();
        }
        let ev = self.law.evaluate(&pos.pairs[..pos.n], &y);
        let mut p = [0.0; MAX_DIRS];
        for d in (0..MAX_DIRS).filter(|&d| pos.present[d]) {
            p[d] = if d == NOMINAL { self.stiffness.mean * y[d] - ev.force[d] } else { -ev.force[d] };
        }
        let st = &mut self.state;
        for (a, m) in st.mesh_modal.iter_mut().enumerate().take(na) {
            *m = (0..MAX_DIRS).map(|d| c[d][a] * p[d]).sum();
        }
        st.solution = Solution { y, p, eval: ev };
        st.fault_angle = pos.fault_angle;
        st.fault_error = pos.fault_error;
    }

    /// Fraction of the step at which its first event happens, if one lies inside it, and for a
    /// zone change the exact mesh position just after it.
    fn first_event(&self, s0: &State, p0: &MeshPosition, s1: &State, p1: &MeshPosition) -> Option<(f64, Option<(i64, f64)>)> {
        const EDGE: f64 = 1e-9;
        let pb = self.geo.base_pitch;
        let shift = s1.mesh_index - s0.mesh_index;
        let delta = shift as f64 * pb + (s1.mesh_travel - s0.mesh_travel);
        let mut first = f64::INFINITY;
        let mut kin: Option<(f64, i64, f64)> = None;
        // A pair changes zone where the travel passes a boundary modulo the base pitch.
        if delta != 0.0 {
            let t0 = s0.mesh_travel;
            for (&bound, &e) in self.bounds.iter().zip(&self.thresholds) {
                // The next travel at which it passes e (t0 and e both lie in [0, pb)): comparisons
                // give what (t0 - e) / pb rounded towards the motion would, without a division.
                let target = if delta > 0.0 {
                    if t0 < e {
                        e
                    } else {
                        e + pb
                    }
                } else if t0 > e {
                    e
                } else {
                    e - pb
                };
                let dist = target - t0;
                if dist.abs() >= delta.abs() {
                    continue;
                }
                let theta = dist / delta;
                if theta > 0.0 && theta < 1.0 && theta < first {
                    first = theta;
                    // The pair at the boundary: travel target + m pb = bound.
                    let m = ((bound - target) / pb).round();
                    kin = Some((target, m as i64, bound));
                }
            }
        }
        // Contact changes of pairs present at both ends: the contact law names the compression
        // whose sign change moved the pair between pieces.
        let (a, b) = (&s0.solution, &s1.solution);
        let unchanged = (0..MAX_PAIRS).all(|i| {
            let j = i as i64 + shift;
            !(0..MAX_PAIRS as i64).contains(&j) || a.eval.piece(i) == b.eval.piece(j as usize)
        });
        if !unchanged {
            for i in 0..p0.n {
                let j = i as i64 + shift;
                if j < 0 || j >= p1.n as i64 {
                    continue;
                }
                let j = j as usize;
                let (from, to) = (a.eval.piece(i), b.eval.piece(j));
                let c0 = self.law.switching_compression(&p0.pairs[i], &a.y, from, to);
                let c1 = self.law.switching_compression(&p1.pairs[j], &b.y, from, to);
                if let (Some(c0), Some(c1)) = (c0, c1) {
                    let theta = c0 / (c0 - c1);
                    if c0 != c1 && theta > EDGE && theta < 1.0 - EDGE && theta < first {
                        first = theta;
                        kin = None;
                    }
                }
            }
        }
        let kinematic = kin.map(|(target, m, bound)| self.after_event(s0.mesh_index, target, m, bound, delta));
        first.is_finite().then_some((first, kinematic))
    }

    /// The state after a step of length h from `from` (coefficients for h in `cache`).
    fn substep(&self, from: &State, h: f64, cache: &StepCache, out: &mut Buf) {
        let na = self.modes.len();
        let omega = from.inputs.motor_speed;
        let tb = from.inputs.brake_torque;
        let pb = self.geo.base_pitch;
        let st = &mut *out.state;
        *st = *from;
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
        for a in 0..na {
            let c = &cache.coeff[a];
            let ext = self.b_brake[a] * tb;
            let f0 = ext + st.mesh_modal[a];
            eta_f[a] = c.a[0][0] * st.eta[a] + c.a[0][1] * st.eta_dot[a] + c.b0[0] * f0 + c.b1[0] * ext;
            v_f[a] = c.a[1][0] * st.eta[a] + c.a[1][1] * st.eta_dot[a] + c.b0[1] * f0 + c.b1[1] * ext;
        }
        let pos = &mut *out.pos;
        self.mesh_at_into(st.mesh_index, st.mesh_travel, pos);
        let corners = pos.present[APPROACH] || pos.present[RECESS];
        let mut c = [[0.0; NDOF]; MAX_DIRS];
        // Corner pairs carry load a small share of the time. First solve without them; if their
        // exact end-of-step compressions are then all <= 0 they are open, contribute nothing to
        // the other equations, and the reduced solution is the full one. Else solve with all.
        // The end of the step for a solution: free response plus the departure force's.
        let apply = |st: &mut State, c: &[[f64; NDOF]; MAX_DIRS], sol: &Solution| {
            for a in 0..na {
                let co = &cache.coeff[a];
                let fm: f64 = (0..MAX_DIRS).filter(|&d| pos.present[d]).map(|d| c[d][a] * sol.p[d]).sum();
                st.eta[a] = eta_f[a] + co.b1[0] * fm;
                st.eta_dot[a] = v_f[a] + co.b1[1] * fm;
                st.mesh_modal[a] = fm;
            }
        };
        let sol = if corners {
            let mut reduced = pos.pairs;
            for p in reduced[..pos.n].iter_mut().filter(|p| p.kind != PairKind::Path) {
                *p = EMPTY;
            }
            let present = [true, pos.present[FAULT], false, false];
            let mut sol = self.coupled_solve(&reduced[..pos.n], &present, &pos.normals, &eta_f, cache, &mut c);
            apply(st, &c, &sol);
            let q = IN_PLANE.map(|d| self.dof(d, &st.eta));
            for d in [APPROACH, RECESS].into_iter().filter(|&d| pos.present[d]) {
                sol.y[d] = in_plane_approach(&pos.normals[d], &q);
            }
            let closed = pos.pairs[..pos.n].iter().any(|p| p.kind != PairKind::Path && p.reachable() && p.drive_compression(&sol.y) > 0.0);
            if closed {
                sol = self.coupled_solve(&pos.pairs[..pos.n], &pos.present, &pos.normals, &eta_f, cache, &mut c);
                apply(st, &c, &sol);
            }
            sol
        } else {
            let sol = self.coupled_solve(&pos.pairs[..pos.n], &pos.present, &pos.normals, &eta_f, cache, &mut c);
            apply(st, &c, &sol);
            sol
        };
        st.solution = sol;
        st.fault_angle = pos.fault_angle;
        st.fault_error = pos.fault_error;
    }

    /// The implicit mesh-force solve of one step over the normals present in `pos`, with their
    /// modal participations.
    #[allow(clippy::too_many_arguments)]
    fn coupled_solve(
        &self,
        pairs: &[Pair],
        present: &[bool; MAX_DIRS],
        normals: &[Normal; MAX_DIRS],
        eta_f: &[f64; NDOF],
        cache: &StepCache,
        c: &mut [[f64; NDOF]; MAX_DIRS],
    ) -> Solution {
        let na = self.modes.len();
        self.participations_into(present, normals, c);
        let mut cp = Coupling { k_mean: self.stiffness.mean, present: *present, ..Default::default() };
        for d in (0..MAX_DIRS).filter(|&d| present[d]) {
            cp.y_free[d] = (0..na).map(|a| c[d][a] * eta_f[a]).sum();
            for e in (d..MAX_DIRS).filter(|&e| present[e]) {
                let v =
                    if d == NOMINAL && e == NOMINAL { cache.a00 } else { (0..na).map(|a| cache.coeff[a].b1[0] * c[d][a] * c[e][a]).sum() };
                cp.a[d][e] = v;
                cp.a[e][d] = v;
            }
        }
        mesh_force::solve(&self.law, pairs, &cp)
    }

    /// Every pair that can touch now, with its geometry and force.
    pub fn pairs(&self) -> Vec<PairReport> {
        let st = &self.state;
        self.pair_reports(st.mesh_index, st.mesh_travel, Some(&st.solution.y))
    }

    /// The pairs at an accumulated motor angle (the rigid mesh position), without forces: the
    /// data an independent static or dynamic solution needs.
    pub fn pairs_at_motor_angle(&self, motor_angle: f64) -> Vec<PairReport> {
        let total = self.geo.pinion.base * motor_angle;
        let pb = self.geo.base_pitch;
        let index = (total / pb).floor();
        self.pair_reports(index as i64, total - index * pb, None)
    }

    fn pair_reports(&self, index: i64, travel: f64, y: Option<&[f64; MAX_DIRS]>) -> Vec<PairReport> {
        let pos = self.mesh_at(index, travel);
        (0..pos.n)
            .filter(|&i| pos.pairs[i].stiffness > 0.0)
            .map(|i| {
                let p = &pos.pairs[i];
                let nrm = &pos.normals[p.dir as usize];
                let (force, piece) = match y {
                    Some(y) => {
                        let (f, _, piece) = self.law.pair_force(p, y);
                        (f, piece)
                    }
                    None => (0.0, Piece::Open),
                };
                PairReport {
                    kind: p.kind,
                    roll: self.geo.s_start + travel + (i as f64 - 1.0) * self.geo.base_pitch,
                    direction: nrm.direction(),
                    stiffness: p.stiffness,
                    drive_offset: p.reachable().then_some(p.profile_error + p.offset),
                    back_offset: (p.kind == PairKind::Path && self.law.model == super::parameters::ContactModel::Unilateral)
                        .then_some(p.profile_error + self.law.clearance),
                    force,
                    piece,
                }
            })
            .collect()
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
        for (a, (x, &mode)) in acc.iter_mut().zip(&self.modes).enumerate() {
            let w = self.system.omega[mode];
            *x = self.b_brake[a] * tb + st.mesh_modal[a] - 2.0 * zeta * w * st.eta_dot[a] - w * w * st.eta[a];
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
        let pos = &self.pos;
        let (mut fx, mut fy) = (0.0, 0.0);
        for d in 0..MAX_DIRS {
            fx += sol.eval.force[d] * pos.normals[d].sin;
            fy += sol.eval.force[d] * pos.normals[d].cos;
        }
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
            mesh_force: sol.eval.total_force(),
            mesh_stiffness: sol.eval.total_slope(),
            mesh_transmission_error: self.geo.pinion.base * q(PINION_ROT) - self.geo.gear.base * q(GEAR_ROT),
            mesh_pairs_in_contact: sol.eval.pairs_in_contact,
            mesh_in_contact: sol.eval.pairs_in_contact > 0,
            fault_displacement_error: if st.fault_error == NO_CONTACT { 0.0 } else { st.fault_error },
            fault_contact_angle: st.fault_angle,
            pinion_angle: st.motor_angle + q(PINION_ROT),
            pinion_speed: st.inputs.motor_speed + v(PINION_ROT),
            gear_angle: st.motor_angle * self.ratio + q(GEAR_ROT),
            gear_speed: st.inputs.motor_speed * self.ratio + v(GEAR_ROT),
            brake_speed: st.inputs.motor_speed * self.ratio + v(BRAKE_ROT),
            motor_torque: -p.pinion.shaft_stiffness * q(PINION_ROT),
            damping_power: self
                .modes
                .iter()
                .zip(&st.eta_dot)
                .map(|(&i, v)| 2.0 * self.system.damping_ratio * self.system.omega[i] * v * v)
                .sum(),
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
        let pos = self.mesh_at(index as i64, total - index * pb);
        let g: [Vec13; MAX_DIRS] = std::array::from_fn(|d| pos.normals[d].direction());
        let mut y = [0.0; MAX_DIRS];
        for d in (0..MAX_DIRS).filter(|&d| pos.present[d]) {
            y[d] = g[d].dot(q);
        }
        let ev = self.law.evaluate(&pos.pairs[..pos.n], &y);
        -(0..MAX_DIRS).fold(Vec13::zeros(), |acc, d| acc + g[d] * ev.force[d])
    }
}
