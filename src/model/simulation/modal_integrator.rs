//! The modal integrator (docs/model.md §6–7): the active modes of the system linearised with the
//! mean mesh stiffness, their participation in a contact normal, the exact step coefficients for a
//! step length, and the physical DOFs and accelerations read back from the modal state.
//!
//! Per-mode data sit in fixed arrays of NDOF entries, of which the first `na` (the active modes)
//! are used: no heap in a step, no bounds the compiler cannot see (the modes' step constants are
//! allocated once, at the build).

use crate::maths;
use crate::model::contact_normal::Normal;
use crate::model::dofs::{BRAKE_ROT, GEAR_ROT, GEAR_X, GEAR_Y, NDOF, PINION_ROT, PINION_X, PINION_Y};
use crate::model::mesh_force::{MAX_DIRS, NOMINAL};
use crate::model::modal_step::{ModeConstants, SeriesWeights, StepCoefficients};
use crate::model::system::System;

/// Coefficients of a step of length h for every active mode, one array per coefficient (so that
/// the per-mode loops run over contiguous numbers): with `StepCoefficients` c of mode a,
/// `q(h) = c.a[0][0] q + c.a[0][1] v + c.b0[0] f0 + c.b1[0] f1` is `aqq[a] q + aqv[a] v + bq0[a] f0
/// + bq1[a] f1`, and likewise the velocity with `avq`, `avv`, `bv0`, `bv1`.
pub(super) struct StepCache {
    pub(super) h: f64,
    aqq: [f64; NDOF],
    aqv: [f64; NDOF],
    avq: [f64; NDOF],
    avv: [f64; NDOF],
    bq0: [f64; NDOF],
    bv0: [f64; NDOF],
    bq1: [f64; NDOF],
    bv1: [f64; NDOF],
    /// Per mode, the end-of-step response (displacement, velocity) to the force s (s - 1),
    /// s = tau / h: the correction from the force linear over the step to the parabola through
    /// the last step's start force too (third order). Filled only with `has_quad`, else zero; the
    /// pieces after an event stay linear.
    quad_q: [f64; NDOF],
    quad_v: [f64; NDOF],
    pub(super) has_quad: bool,
    /// Compliance of the nominal normal to the end force, sum of b1 b_nom^2, and its part from
    /// the quadratic correction, sum of quad b_nom^2.
    a00: f64,
    a00_quad: f64,
}

impl StepCache {
    pub(super) fn empty() -> Self {
        let z = [0.0; NDOF];
        StepCache {
            h: 0.0,
            aqq: z,
            aqv: z,
            avq: z,
            avv: z,
            bq0: z,
            bv0: z,
            bq1: z,
            bv1: z,
            quad_q: z,
            quad_v: z,
            has_quad: false,
            a00: 0.0,
            a00_quad: 0.0,
        }
    }
}

/// The end-of-step response (displacement, velocity) of each mode to the step's end force: what
/// the implicit solve sees.
pub(super) struct EndWeights {
    pub(super) end_q: [f64; NDOF],
    pub(super) end_v: [f64; NDOF],
    pub(super) a00: f64,
}

/// The modal state at the end of a step with the end-of-step mesh departure force left at zero,
/// and the response to that force.
pub(super) struct FreeResponse {
    pub(super) eta: [f64; NDOF],
    pub(super) eta_dot: [f64; NDOF],
    pub(super) weights: EndWeights,
}

/// The parabola's weights on the last step's start force, this step's start force and its end
/// force (docs/model.md §7): zero for a force linear over the step.
#[derive(Clone, Copy)]
pub(super) struct History {
    pub(super) uses_parabola: bool,
    pub(super) k_prev: f64,
    pub(super) k_start: f64,
    pub(super) k_end: f64,
}

/// Each normal's participation in each active mode: row d for normal d.
pub(super) type Participations = [[f64; NDOF]; MAX_DIRS];

pub(super) struct ModalIntegrator {
    /// Number of active modes: those a force of the model reaches (`System::active`).
    pub(super) na: usize,
    /// Per active mode: its circular frequency, its participation in the nominal mesh direction,
    /// in the brake torque, and in a motor-speed jump.
    omega: [f64; NDOF],
    pub(super) b_nom: [f64; NDOF],
    pub(super) b_brake: [f64; NDOF],
    pub(super) b_speed: [f64; NDOF],
    /// Row a: active mode a's shape over the DOFs (zero rows past the active modes).
    shapes: [[f64; NDOF]; NDOF],
    /// Each active mode's constants for its step coefficients (powers of its oscillator matrix
    /// for the power series of short steps, the closed forms' constants).
    constants: Vec<ModeConstants>,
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
            shapes: std::array::from_fn(|a| if a < modes.len() { std::array::from_fn(|d| phi[(d, modes[a])]) } else { [0.0; NDOF] }),
            zeta: system.damping_ratio,
            constants: modes.iter().map(|&i| ModeConstants::new(system.omega[i], system.damping_ratio)).collect(),
        }
    }

    /// omega^2 of each active mode.
    pub(super) fn omega_squared(&self) -> [f64; NDOF] {
        self.omega.map(|w| maths::powi(w, 2))
    }

    /// Physical displacement (or velocity, acceleration) of a DOF from modal ones.
    #[inline]
    pub(super) fn dof(&self, d: usize, modal: &[f64; NDOF]) -> f64 {
        self.shapes[..self.na].iter().zip(modal).map(|(shape, m)| shape[d] * m).sum()
    }

    /// Every DOF's physical value from modal ones: `dof` for each d, in one pass over the modes.
    /// Each DOF's sum runs over the modes in the same order from the same start (-0.0, where
    /// an iterator's `sum` starts), so each is `dof`'s value to the bit.
    #[inline]
    pub(super) fn physical(&self, modal: &[f64; NDOF]) -> [f64; NDOF] {
        let mut x = [-0.0; NDOF];
        for (shape, &m) in self.shapes[..self.na].iter().zip(modal) {
            for (x, s) in x.iter_mut().zip(shape) {
                *x += s * m;
            }
        }
        x
    }

    /// Participation of each active mode in a contact normal: the normal's approach
    /// (`Normal::approach`) of the mode's in-plane shape.
    pub(super) fn participation(&self, nrm: &Normal, out: &mut [f64; NDOF]) {
        for (o, r) in out.iter_mut().zip(&self.shapes[..self.na]) {
            *o = nrm.approach(&[r[PINION_X], r[PINION_Y], r[PINION_ROT], r[GEAR_X], r[GEAR_Y], r[GEAR_ROT]]);
        }
    }

    /// Modal participation of every present normal (the nominal one precomputed).
    pub(super) fn participations(&self, present: &[bool; MAX_DIRS], normals: &[Normal; MAX_DIRS]) -> Participations {
        let mut c = [[0.0; NDOF]; MAX_DIRS];
        self.participations_into(present, normals, &mut c);
        c
    }

    /// `participations`, into `c`.
    pub(super) fn participations_into(&self, present: &[bool; MAX_DIRS], normals: &[Normal; MAX_DIRS], c: &mut Participations) {
        c[NOMINAL] = self.b_nom;
        self.moving_participations_into(present, normals, c);
    }

    /// The participations of the present normals other than the line of action, into `c`, whose
    /// row NOMINAL already holds the nominal one (a step's buffer keeps it from `participation_rows`).
    #[inline]
    pub(super) fn moving_participations_into(&self, present: &[bool; MAX_DIRS], normals: &[Normal; MAX_DIRS], c: &mut Participations) {
        for d in 1..MAX_DIRS {
            if present[d] {
                self.participation(&normals[d], &mut c[d]);
            }
        }
    }

    /// A buffer of participations with the nominal row filled, for `moving_participations_into`.
    pub(super) fn participation_rows(&self) -> Box<Participations> {
        let mut c = Box::new([[0.0; NDOF]; MAX_DIRS]);
        c[NOMINAL] = self.b_nom;
        c
    }

    /// Coefficients for a step of length h; with `quadratic`, also the third-order correction.
    pub(super) fn fill_coefficients(&self, h: f64, quadratic: bool, out: &mut StepCache) {
        let (na, zeta) = (self.na, self.zeta);
        out.h = h;
        out.has_quad = quadratic;
        out.a00 = 0.0;
        out.a00_quad = 0.0;
        let mut a00 = [0.0; NDOF];
        let mut a00_quad = [0.0; NDOF];
        // The step's weights in the power series, shared by the modes that take it (the
        // parabola's only where it is filled).
        let weights = if quadratic { SeriesWeights::new(h) } else { SeriesWeights::linear(h) };
        for (a, mode) in self.constants.iter().enumerate().take(na) {
            let (w, b) = (self.omega[a], self.b_nom[a]);
            let c = StepCoefficients::with_series(w, zeta, h, mode, &weights);
            [[out.aqq[a], out.aqv[a]], [out.avq[a], out.avv[a]]] = c.a;
            [out.bq0[a], out.bv0[a]] = c.b0;
            [out.bq1[a], out.bv1[a]] = c.b1;
            a00[a] = c.b1[0] * b * b;
            [out.quad_q[a], out.quad_v[a]] = if quadratic { c.quadratic_with_series(w, zeta, h, mode, &weights) } else { [0.0; 2] };
            a00_quad[a] = out.quad_q[a] * b * b;
        }
        // Summed as iterators sum, in mode order.
        out.a00 = a00[..na].iter().sum();
        if quadratic {
            out.a00_quad = a00_quad[..na].iter().sum();
        }
    }

    /// The free response of a step from modal displacements `eta`, velocities `eta_dot`, start
    /// mesh force `m0` and the last step's `m_prev`, under brake torque `tb`: the end of the step
    /// with its end-of-step departure force at zero, and the response to that force.
    // Always: so its result is built in the caller's frame, not copied there (424 bytes a substep).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn free_response(
        &self,
        cache: &StepCache,
        eta: &[f64; NDOF],
        eta_dot: &[f64; NDOF],
        m0: &[f64; NDOF],
        m_prev: &[f64; NDOF],
        tb: f64,
        hist: History,
    ) -> FreeResponse {
        let History { uses_parabola, k_prev, k_start, k_end } = hist;
        let c = cache;
        // Without the parabola the correction's terms are zeros times zero, as they always were.
        const ZERO: [f64; NDOF] = [0.0; NDOF];
        let (quad_q, quad_v) = if uses_parabola { (&c.quad_q, &c.quad_v) } else { (&ZERO, &ZERO) };
        let mut out = FreeResponse {
            eta: [0.0; NDOF],
            eta_dot: [0.0; NDOF],
            weights: EndWeights { end_q: [0.0; NDOF], end_v: [0.0; NDOF], a00: c.a00 + k_end * c.a00_quad },
        };
        // Two modes at a time, as two identical chains the compiler pairs into vector lanes: each
        // lane's operations are the scalar ones, so the same bits. The arrays hold NDOF entries,
        // zero beyond the active modes, so the pair past an odd count stays inside them.
        let lane = |a: usize| {
            let ext = self.b_brake[a] * tb;
            let f0 = ext + m0[a];
            let corr = k_prev * m_prev[a] - k_start * m0[a];
            (
                c.aqq[a] * eta[a] + c.aqv[a] * eta_dot[a] + c.bq0[a] * f0 + c.bq1[a] * ext + quad_q[a] * corr,
                c.avq[a] * eta[a] + c.avv[a] * eta_dot[a] + c.bv0[a] * f0 + c.bv1[a] * ext + quad_v[a] * corr,
                c.bq1[a] + k_end * quad_q[a],
                c.bv1[a] + k_end * quad_v[a],
            )
        };
        let mut a = 0;
        while a < self.na && a + 1 < NDOF {
            let (l0, l1) = (lane(a), lane(a + 1));
            (out.eta[a], out.eta_dot[a], out.weights.end_q[a], out.weights.end_v[a]) = l0;
            (out.eta[a + 1], out.eta_dot[a + 1], out.weights.end_q[a + 1], out.weights.end_v[a + 1]) = l1;
            a += 2;
        }
        // All NDOF modes active and NDOF odd: the last alone.
        if a < self.na {
            (out.eta[a], out.eta_dot[a], out.weights.end_q[a], out.weights.end_v[a]) = lane(a);
        }
        out
    }

    /// The modal mesh force of departure forces `p` on every normal (participations `c`; a
    /// normal that is absent has zero participation and force).
    pub(super) fn modal_force(&self, c: &Participations, p: &[f64; MAX_DIRS]) -> [f64; NDOF] {
        let mut fm = [0.0; NDOF];
        for (a, f) in fm.iter_mut().enumerate().take(self.na) {
            *f = (0..MAX_DIRS).map(|d| c[d][a] * p[d]).sum();
        }
        fm
    }

    /// The end of a step: the free response plus the response to the departure forces `p` on
    /// the `present` normals (participations `c`); the modal mesh force is the forces' sum.
    // Always: called up to twice per step from one place, where the free response is at hand.
    // The three outputs are the state's own arrays, written in place.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn end_of_step(
        &self,
        free: &FreeResponse,
        c: &Participations,
        present: &[bool; MAX_DIRS],
        p: &[f64; MAX_DIRS],
        eta: &mut [f64; NDOF],
        eta_dot: &mut [f64; NDOF],
        mesh_modal: &mut [f64; NDOF],
    ) {
        // The present normals after the line of action, which is always present.
        let mut dirs = [0usize; MAX_DIRS - 1];
        let mut nd = 0;
        for (d, _) in present.iter().enumerate().skip(1).filter(|(_, &on)| on) {
            dirs[nd] = d;
            nd += 1;
        }
        let dirs = &dirs[..nd];
        let w = &free.weights;
        let lane = |a: usize| {
            // In normal order, as a sum from -0.0 would add them: the same bits.
            let mut fm = c[NOMINAL][a] * p[NOMINAL];
            for &d in dirs {
                fm += c[d][a] * p[d];
            }
            (free.eta[a] + w.end_q[a] * fm, free.eta_dot[a] + w.end_v[a] * fm, fm)
        };
        // Two modes at a time, as in `free_response`; past the active modes nothing is written.
        let mut a = 0;
        while a + 1 < self.na {
            let (l0, l1) = (lane(a), lane(a + 1));
            (eta[a], eta_dot[a], mesh_modal[a]) = l0;
            (eta[a + 1], eta_dot[a + 1], mesh_modal[a + 1]) = l1;
            a += 2;
        }
        if a < self.na {
            (eta[a], eta_dot[a], mesh_modal[a]) = lane(a);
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
