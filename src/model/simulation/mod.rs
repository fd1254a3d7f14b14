//! The simulation value (docs/model.md §6–7): owns the state, advances by any interval under given
//! inputs, and reports every output of docs/model.md §8.
//!
//! Time integration: the linear system with the mean mesh stiffness is propagated exactly in modal
//! coordinates (the force over each step a parabola through the last step's too, or a line), and
//! the mesh force's departure from that spring is solved implicitly at the end of each step
//! (`mesh_force::solve`). O(modes) per step.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::corner_contact::CornerContact;
use super::dofs::{BRAKE_ROT, GEAR_ROT, GEAR_TILT_X, GEAR_TILT_Y, NDOF, PINION_ROT, PINION_TILT_X, PINION_TILT_Y};
use super::geometry::Geometry;
use super::inspection::GearInspection;
use super::mesh_force::{ContactLaw, Solution};
use super::mesh_stiffness::MeshStiffness;
use super::parameters::{check_ranges, ParameterError, Parameters};
use super::profile_deviation::ProfileDeviations;
use super::system::System;
use super::tooth_fault::ToothFault;

mod build_cache;
mod contact_solve;
mod events;
mod mesh;
mod modal_integrator;
mod outputs;
mod reports;
mod step;

pub use build_cache::BuildCache;
use contact_solve::ContactSolve;
use mesh::{Mesh, MeshPosition};
use modal_integrator::{ModalIntegrator, Participations, StepCache};
pub use reports::PairReport;
pub use step::internal_steps;

/// Inputs of docs/model.md §8, held constant over an interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// rad/s
    pub motor_speed: f64,
    /// N m, the brake's load on the output shaft (positive opposes normal rotation).
    pub brake_torque: f64,
}

impl Inputs {
    /// Largest |motor speed|, rad/s, and |brake torque|, N m: the FMU's input ranges, and the
    /// bounds a restored state's inputs are checked against.
    pub const MAX_MOTOR_SPEED: f64 = 1e4;
    pub const MAX_BRAKE_TORQUE: f64 = 1e5;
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
    /// Modal mesh force at the start of the last step, and that step's length: the history of
    /// the third-order step (docs/model.md §7). 0 after an event or a change of inputs.
    pub mesh_modal_prev: [f64; NDOF],
    pub history_step: f64,
    pub solution: Solution,
    /// Faulty pair's contact angle and fault error at the current time (alpha, 0 when healthy).
    pub fault_angle: f64,
    pub fault_error: f64,
}

pub use super::mesh_force::MAX_PAIRS;

/// Largest |mesh index| a state may hold (`check_state`).
const MAX_MESH_INDEX: u64 = 1 << 53;

/// A simulation composes three parts, each in its own file: the mesh (which pairs touch where,
/// `mesh.rs`), the modal integrator (the modes and their exact step, `modal_integrator.rs`) and
/// the contact solve (the mesh force under the contact law, `contact_solve.rs`); it owns the
/// state and steps it (`step.rs`, `events.rs`) and reads the outputs from it (`outputs.rs`).
pub struct Simulation {
    params: Parameters,
    /// Geometry, stiffness, profiles, fault and corner tables, zones.
    mesh: Mesh,
    system: std::sync::Arc<System>,
    /// The contact law and the implicit solve of the mesh force.
    contact: ContactSolve,
    /// Gear-to-pinion speed ratio of the rigid rotation, z_p / z_g.
    ratio: f64,
    /// The active modes, their participations and their step coefficients.
    modal: ModalIntegrator,
    // Boxed: refilled in place when the step length changes; the step loop only borrows it.
    cache: Option<Box<StepCache>>,
    /// Coefficients of the pieces of a split step, filled in place.
    piece: Option<Box<StepCache>>,
    // Boxed, and swapped with the step buffers rather than copied: a step only moves pointers.
    state: Box<State>,
    /// The mesh position of `state`, kept so event location need not rebuild it.
    pos: Box<MeshPosition>,
    /// Buffers for the end of a step and for the first piece of a split step.
    next: Option<Buf>,
    spare: Option<Buf>,
    /// Static mesh deflection under the start brake torque, m.
    static_deflection: f64,
    /// The gears' inspected classes and the pair's kinematic error: a few ms to compute and fixed
    /// once built, so computed at most once (the FMU reads them at every build and restore).
    derived: std::sync::OnceLock<([Option<u32>; 2], f64)>,
}

/// A state with its mesh position: a step's result.
struct Buf {
    state: Box<State>,
    pos: Box<MeshPosition>,
    /// Scratch for the step's participations, the nominal row kept filled.
    part: Box<Participations>,
}

impl Simulation {
    /// Build from a parameter set checked up front, at static equilibrium for the default inputs.
    pub fn new(params: Parameters) -> Result<Self, ParameterError> {
        Self::with_inputs(params, Inputs::default())
    }

    /// Build at static equilibrium for the given start inputs.
    pub fn with_inputs(params: Parameters, inputs: Inputs) -> Result<Self, ParameterError> {
        Self::build(params, inputs, None)
    }

    /// `with_inputs`, taking the seed-independent tables from `cache` (or building them into it):
    /// for many seeds of the same gears, each build then costs its own profile deviations and
    /// static start. The same trajectory, bit for bit, as without the cache.
    pub fn with_cache(params: Parameters, inputs: Inputs, cache: &BuildCache) -> Result<Self, ParameterError> {
        Self::build(params, inputs, Some(cache))
    }

    fn build(params: Parameters, inputs: Inputs, cache: Option<&BuildCache>) -> Result<Self, ParameterError> {
        check_ranges(&params)?;
        for (name, v) in [("motor.speed", inputs.motor_speed), ("brake.torque", inputs.brake_torque)] {
            if !v.is_finite() {
                return Err(ParameterError::new(name, v, "a finite number", ""));
            }
        }
        let shared = match cache {
            Some(c) => c.shared(&params)?,
            None => build_cache::build(&params)?,
        };
        let build_cache::Shared { geo, fault, stiffness, system, corner } = shared;
        let profiles = ProfileDeviations::with_geometry(&params, &geo)?;
        let ratio = params.pinion.teeth as f64 / params.gear.teeth as f64;
        let law = ContactLaw { model: params.contact_model, clearance: 2.0 * params.half_backlash };
        let modal = ModalIntegrator::new(&system, ratio);
        let rows = modal.participation_rows();
        let state = State {
            time: 0.0,
            motor_angle: 0.0,
            inputs,
            mesh_index: 0,
            mesh_travel: 0.0,
            eta: [0.0; NDOF],
            eta_dot: [0.0; NDOF],
            mesh_modal: [0.0; NDOF],
            mesh_modal_prev: [0.0; NDOF],
            history_step: 0.0,
            solution: Solution::default(),
            fault_angle: geo.pressure_angle,
            fault_error: 0.0,
        };
        let (geo_gear_base, stiffness_mean) = (geo.gear.base, stiffness.mean);
        let teeth = (params.pinion.teeth, params.gear.teeth);
        let mut sim = Simulation {
            params,
            mesh: Mesh::new(geo, stiffness, profiles, fault, corner, teeth),
            system,
            contact: ContactSolve::new(law, stiffness_mean),
            ratio,
            modal,
            cache: None,
            piece: Some(Box::new(StepCache::empty())),
            state: Box::new(state),
            pos: Box::new(MeshPosition::empty()),
            next: Some(Buf { state: Box::new(state), pos: Box::new(MeshPosition::empty()), part: rows.clone() }),
            spare: Some(Buf { state: Box::new(state), pos: Box::new(MeshPosition::empty()), part: rows }),
            static_deflection: inputs.brake_torque / geo_gear_base / stiffness_mean,
            derived: std::sync::OnceLock::new(),
        };
        *sim.pos = sim.mesh.at(0, 0.0);
        sim.static_equilibrium();
        // Bodies far beyond a gear pair's scale (a pinion of 1e4 kg m2, 1e8 times set A's, is in
        // range) can leave the static mesh solve without a finite equilibrium: refuse the
        // combination here rather than start from NaN (the fuzzer found it).
        if sim.check_state(sim.state()).is_err() {
            let (jp, jg) = (sim.params.pinion.polar_inertia, sim.params.gear.polar_inertia);
            return Err(ParameterError {
                name: "pinion.polar_inertia and gear.polar_inertia".into(),
                value: format!("{jp:e} and {jg:e} kg.m2"),
                allowed: "a gear pair whose static start under brake.torque is finite".into(),
                reason: "the static mesh solve found no finite equilibrium: the bodies are far beyond the gear pair's scale".into(),
            });
        }
        Ok(sim)
    }

    pub fn parameters(&self) -> &Parameters {
        &self.params
    }

    pub fn geometry(&self) -> &Geometry {
        &self.mesh.geo
    }

    pub fn mesh_stiffness(&self) -> &MeshStiffness {
        &self.mesh.stiffness
    }

    pub fn profile_deviations(&self) -> &ProfileDeviations {
        &self.mesh.profiles
    }

    /// The inspection of the pinion (true) or the gear (docs/model.md §3.1).
    pub fn inspection(&self, pinion: bool) -> GearInspection {
        self.mesh.profiles.inspection(pinion)
    }

    fn derived(&self) -> &([Option<u32>; 2], f64) {
        self.derived.get_or_init(|| {
            let p = &self.mesh.profiles;
            ([p.inspected_class(true), p.inspected_class(false)], p.kinematic_error(&self.mesh.geo))
        })
    }

    /// The ISO 1328-1:2013 class the pinion's (true) or the gear's inspection gives (None: beyond 12).
    pub fn inspected_grade(&self, pinion: bool) -> Option<u32> {
        self.derived().0[if pinion { 0 } else { 1 }]
    }

    /// The pair's unloaded transmission error at the mesh's scale, m (`ProfileDeviations::kinematic_error`).
    pub fn kinematic_error(&self) -> f64 {
        self.derived().1
    }

    /// Static mesh deflection under the start brake torque: the mesh force it needs over the mean
    /// mesh stiffness, m.
    pub fn static_deflection(&self) -> f64 {
        self.static_deflection
    }

    pub fn tooth_fault(&self) -> Option<&ToothFault> {
        self.mesh.fault.as_deref()
    }

    /// Corner-contact tables (None with `corner_contact` off or the linear law).
    pub fn corner_contact(&self) -> Option<&CornerContact> {
        self.mesh.corner.as_deref()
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
        let na = self.modal.na;
        let nums = [
            s.time,
            s.motor_angle,
            s.history_step,
            s.mesh_travel,
            s.inputs.motor_speed,
            s.inputs.brake_torque,
            s.fault_angle,
            s.fault_error,
        ];
        let arrays =
            s.eta.iter().chain(&s.eta_dot).chain(&s.mesh_modal).chain(&s.mesh_modal_prev).chain(&s.solution.y).chain(&s.solution.p);
        if !nums.iter().chain(arrays).all(|x| x.is_finite()) {
            return Err("the model state holds a non-finite number".into());
        }
        if !(s.mesh_travel >= 0.0 && s.mesh_travel < self.mesh.geo.base_pitch) {
            return Err(format!("mesh travel {} m in the state lies outside the base pitch", s.mesh_travel));
        }
        // The mesh index counts base pitches run (about 700 a second): 2^53 of them take 400 000
        // years. Past that bound the index's arithmetic (index + 1 for the next teeth) could
        // overflow.
        if s.mesh_index.unsigned_abs() > MAX_MESH_INDEX {
            return Err(format!("mesh index {} in the state lies beyond the bound ±2^53 base pitches", s.mesh_index));
        }
        if s.history_step < 0.0 {
            return Err(format!("the state's last step length {} s is negative", s.history_step));
        }
        if s.eta[na..].iter().chain(&s.eta_dot[na..]).chain(&s.mesh_modal[na..]).chain(&s.mesh_modal_prev[na..]).any(|&x| x != 0.0) {
            return Err("the state moves modes that no force reaches".into());
        }
        // The inputs the state was stepped with: a speed jump from an absurd one would be absurd.
        if s.inputs.motor_speed.abs() > Inputs::MAX_MOTOR_SPEED || s.inputs.brake_torque.abs() > Inputs::MAX_BRAKE_TORQUE {
            return Err(format!(
                "the state's inputs (motor speed {} rad/s, brake torque {} N m) lie beyond the inputs' ranges (±{} rad/s, ±{} N m)",
                s.inputs.motor_speed,
                s.inputs.brake_torque,
                Inputs::MAX_MOTOR_SPEED,
                Inputs::MAX_BRAKE_TORQUE
            ));
        }
        // Mesh forces (N) and approaches (m) far beyond any gear's: a step from them would send the
        // velocities, and the damping power that squares them, past f64.
        let mut forces = s.solution.p.iter().chain(&s.mesh_modal).chain(&s.mesh_modal_prev).chain(&s.solution.eval.force);
        if forces.any(|x| x.abs() > 1e10) || s.solution.y.iter().any(|y| y.abs() > 1.0) {
            return Err("the state holds mesh forces or approaches beyond the physical bounds (1e10 N, 1 m)".into());
        }
        let (qs, vs) = (self.modal.physical(&s.eta), self.modal.physical(&s.eta_dot));
        for (d, (&q, &v)) in qs.iter().zip(&vs).enumerate() {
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
    pub fn set_state(&mut self, mut s: State) {
        // Beyond the active modes a state holds zeros (`check_state`), which the step relies on
        // (it writes the active modes only): a snapshot from this simulation has them already.
        let na = self.modal.na;
        for x in [&mut s.eta, &mut s.eta_dot, &mut s.mesh_modal, &mut s.mesh_modal_prev] {
            x[na..].fill(0.0);
        }
        *self.pos = self.mesh.at(s.mesh_index, s.mesh_travel);
        *self.state = s;
    }
}
