//! Outputs from the state (docs/model.md §8): physical DOFs from the modal state, accelerations,
//! the sensor signal and every output of the FMU.

use crate::maths;
use crate::model::dofs::{Vec13, BRAKE_ROT, GEAR_ROT, GEAR_X, GEAR_Y, GEAR_Z, NDOF, PINION_ROT, PINION_X, PINION_Y, PINION_Z};
use crate::model::mesh_force::{Piece, MAX_DIRS};
use crate::model::tooth_fault::NO_CONTACT;

use super::{Outputs, Simulation};

impl Simulation {
    /// Modal accelerations from the equations of motion at the current state and mesh force.
    pub(super) fn modal_acceleration(&self) -> [f64; NDOF] {
        let st = &self.state;
        self.modal.acceleration(st.inputs.brake_torque, &st.mesh_modal, &st.eta, &st.eta_dot)
    }

    /// Whether some pair pushes on its drive flank now (docs/model.md §9's contact fraction): on
    /// its drive piece and compressed. The linear law puts every pair of the path on that piece,
    /// pulling ones too, so the piece alone would not say it.
    pub fn drive_contact(&self) -> bool {
        let (sol, pos) = (&self.state.solution, &self.pos);
        (0..pos.n).any(|i| sol.eval.pieces[i] == Piece::Drive && pos.pairs[i].drive_compression(&sol.y) > 0.0)
    }

    // What the vibration sensor and the online average read after a step (docs/model.md §9),
    // each on its own so that a reader computes only what it uses: the gear angle and
    // vibration.acceleration_y exactly as `outputs` computes them, and the sensor point's velocity.

    /// Gear ("Out" shaft) angle, rad.
    pub fn gear_angle(&self) -> f64 {
        self.state.motor_angle * self.ratio + self.modal.dof(GEAR_ROT, &self.state.eta)
    }

    /// vibration.acceleration_y: both gears' y accelerations summed (the sensor point), m/s².
    pub fn sensor_acceleration(&self) -> f64 {
        let acc = self.modal_acceleration();
        self.modal.dof(PINION_Y, &acc) + self.modal.dof(GEAR_Y, &acc)
    }

    /// The sensor point's velocity, the same sum of the y velocities, m/s.
    pub fn sensor_velocity(&self) -> f64 {
        self.modal.dof(PINION_Y, &self.state.eta_dot) + self.modal.dof(GEAR_Y, &self.state.eta_dot)
    }

    pub fn outputs(&self) -> Outputs {
        let st = &self.state;
        let acc = self.modal_acceleration();
        // Every DOF at once: the values `dof` gives, for less than the cost of the ones read.
        let (q, v, a) = (self.modal.physical(&st.eta), self.modal.physical(&st.eta_dot), self.modal.physical(&acc));
        let (q, v, a) = (|d: usize| q[d], |d: usize| v[d], |d: usize| a[d]);
        let p = &self.params;
        let pin_acc = [a(PINION_X), a(PINION_Y), a(PINION_Z)];
        let gear_acc = [a(GEAR_X), a(GEAR_Y), a(GEAR_Z)];
        let sol = &st.solution;
        let alpha = self.mesh.geo.pressure_angle;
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
            maths::atan2(fx, fy)
        } else {
            maths::atan2(-fx, -fy)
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
            mesh_transmission_error: self.mesh.geo.pinion.base * q(PINION_ROT) - self.mesh.geo.gear.base * q(GEAR_ROT),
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
            damping_power: self.modal.damping_power(&st.eta_dot),
        }
    }

    /// Physical DOF displacements and velocities (for checks against other integrators).
    pub fn physical_state(&self) -> (Vec13, Vec13) {
        let st = &self.state;
        (Vec13::from_fn(|d, _| self.modal.dof(d, &st.eta)), Vec13::from_fn(|d, _| self.modal.dof(d, &st.eta_dot)))
    }
}
