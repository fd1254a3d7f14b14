//! The modal integrator (docs/model.md §6–7): the active modes of the system linearised with the
//! mean mesh stiffness, their participation in a contact normal, the exact step coefficients for a
//! step length, and the physical DOFs and accelerations read back from the modal state.
//!
//! Per-mode data sit in fixed arrays of NDOF entries, of which the first `na` (the active modes)
//! are used: no heap, no bounds the compiler cannot see.

use crate::maths;
use crate::model::contact_normal::Normal;
use crate::model::modal_step::StepCoefficients;
use crate::model::system::{System, BRAKE_ROT, GEAR_ROT, GEAR_X, GEAR_Y, NDOF, PINION_ROT, PINION_X, PINION_Y};

/// Coefficients of a step of length h for every active mode.
pub(super) struct StepCache {
    pub(super) h: f64,
    pub(super) coeff: [StepCoefficients; NDOF],
    /// Per mode, the end-of-step response to the force s (s - 1), s = tau / h: the correction
    /// from the force linear over the step to the parabola through the last step's start force
    /// too (third order). Filled only with `has_quad`; the pieces after an event stay linear.
    pub(super) quad: [[f64; 2]; NDOF],
    pub(super) has_quad: bool,
    /// Compliance of the nominal normal to the end force, sum of b1 b_nom^2, and its part from
    /// the quadratic correction, sum of quad b_nom^2.
    pub(super) a00: f64,
    pub(super) a00_quad: f64,
}

impl StepCache {
    pub(super) fn empty() -> Self {
        StepCache { h: 0.0, coeff: [StepCoefficients::default(); NDOF], quad: [[0.0; 2]; NDOF], has_quad: false, a00: 0.0, a00_quad: 0.0 }
    }
}

/// The end-of-step response to the step's end force: what the implicit solve sees.
pub(super) struct EndWeights {
    pub(super) end: [[f64; 2]; NDOF],
    pub(super) a00: f64,
}

pub(super) struct ModalIntegrator {
    /// Number of active modes: those a force of the model reaches (`System::active`).
    pub(super) na: usize,
    /// Per active mode: its circular frequency, its participation in the nominal mesh direction,
    /// in the brake torque, and in a motor-speed jump.
    omega: [f64; NDOF],
    pub(super) b_nom: [f64; NDOF],
    pub(super) b_brake: [f64; NDOF],
    pub(super) b_speed: [f64; NDOF],
    /// Row d: DOF d's share of each active mode (the mode shapes, transposed).
    rows: [[f64; NDOF]; NDOF],
    zeta: f64,
}

impl ModalIntegrator {
    /// `ratio`: z_p / z_g, the rigid rotation's gear-to-pinion speed ratio.
    pub(super) fn new(system: &System, ratio: f64) -> Self {
        let modes = &system.active;
        let phi = &system.modes;
        let col = |f: &dyn Fn(usize) -> f64| {
            let mut out = [0.0; NDOF];
            for (o, &i) in out.iter_mut().zip(modes) {
                *o = f(i);
            }
            out
        };
        ModalIntegrator {
            na: modes.len(),
            omega: col(&|i| system.omega[i]),
            b_nom: col(&|i| phi.column(i).dot(&system.g_nominal)),
            b_brake: col(&|i| -phi[(BRAKE_ROT, i)]),
            // Mass-weighted participation of the rigid rotation: a motor speed step changes the
            // deviation velocities by -d_omega (pinion) and -d_omega z_p/z_g (gear, brake).
            b_speed: col(&|i| {
                system.mass[PINION_ROT] * phi[(PINION_ROT, i)]
                    + ratio * (system.mass[GEAR_ROT] * phi[(GEAR_ROT, i)] + system.mass[BRAKE_ROT] * phi[(BRAKE_ROT, i)])
            }),
            rows: std::array::from_fn(|d| col(&|i| phi[(d, i)])),
            zeta: system.damping_ratio,
        }
    }

    /// omega^2 of each active mode.
    pub(super) fn omega_squared(&self) -> [f64; NDOF] {
        self.omega.map(|w| maths::powi(w, 2))
    }

    /// Physical displacement (or velocity, acceleration) of a DOF from modal ones.
    #[inline]
    pub(super) fn dof(&self, d: usize, modal: &[f64; NDOF]) -> f64 {
        self.rows[d][..self.na].iter().zip(modal).map(|(r, m)| r * m).sum()
    }

    /// Participation of each active mode in a contact normal: the normal's approach
    /// (`Normal::approach`) of the mode's in-plane shape.
    pub(super) fn participation(&self, nrm: &Normal, out: &mut [f64; NDOF]) {
        let r = &self.rows;
        for (a, o) in out.iter_mut().enumerate().take(self.na) {
            *o = nrm.approach(&[r[PINION_X][a], r[PINION_Y][a], r[PINION_ROT][a], r[GEAR_X][a], r[GEAR_Y][a], r[GEAR_ROT][a]]);
        }
    }

    /// Coefficients for a step of length h; with `quadratic`, also the third-order correction.
    pub(super) fn fill_coefficients(&self, h: f64, quadratic: bool, out: &mut StepCache) {
        let (na, zeta) = (self.na, self.zeta);
        out.h = h;
        for (c, &w) in out.coeff[..na].iter_mut().zip(&self.omega) {
            *c = StepCoefficients::new(w, zeta, h);
        }
        out.a00 = out.coeff[..na].iter().zip(&self.b_nom).map(|(c, b)| c.b1[0] * b * b).sum();
        out.has_quad = quadratic;
        out.a00_quad = 0.0;
        if quadratic {
            for ((r, c), &w) in out.quad[..na].iter_mut().zip(&out.coeff).zip(&self.omega) {
                *r = c.quadratic(w, zeta, h);
            }
            out.a00_quad = out.quad[..na].iter().zip(&self.b_nom).map(|(r, b)| r[0] * b * b).sum();
        }
    }

    /// Modal accelerations from the equations of motion: brake torque `tb`, modal mesh force,
    /// displacements and velocities.
    pub(super) fn acceleration(&self, tb: f64, mesh_modal: &[f64; NDOF], eta: &[f64; NDOF], eta_dot: &[f64; NDOF]) -> [f64; NDOF] {
        let zeta = self.zeta;
        let mut acc = [0.0; NDOF];
        for a in 0..self.na {
            let w = self.omega[a];
            acc[a] = self.b_brake[a] * tb + mesh_modal[a] - 2.0 * zeta * w * eta_dot[a] - w * w * eta[a];
        }
        acc
    }

    /// Power the modal damping dissipates at modal velocities `eta_dot`: sum of 2 zeta omega v^2.
    pub(super) fn damping_power(&self, eta_dot: &[f64; NDOF]) -> f64 {
        self.omega[..self.na].iter().zip(eta_dot).map(|(w, v)| 2.0 * self.zeta * w * v * v).sum()
    }
}
