//! Stepping: the static start, the exact modal step with the implicit mesh force, split at
//! contact and pair-change events (docs/model.md §7).

use crate::model::contact_normal::IN_PLANE;
use crate::model::dofs::NDOF;
use crate::model::mesh_force::{PairKind, APPROACH, FAULT, MAX_DIRS, RECESS};

use super::events::{Event, PairId};
use super::mesh::EMPTY;
use super::modal_integrator::{History, Participations, StepCache};
use super::{Buf, Inputs, SimError, Simulation, State};

/// A history step shorter than this fraction of the step is not used: a parabola through close
/// points amplifies what the force does beyond second order.
const MIN_HISTORY_RATIO: f64 = 0.25;

/// Whether a last step of `rho` times this one is a history the parabola may use.
fn usable_history(rho: f64) -> bool {
    (MIN_HISTORY_RATIO..=1.0 / MIN_HISTORY_RATIO).contains(&rho)
}

/// How an interval `dt` is stepped with `solver_step`: the number of internal steps and their
/// length. Importers compute communication steps as differences of absolute times, a few ulps off
/// a multiple of the solver step: within 1e-6 of a step that is the multiple, stepped with
/// solver.step itself, so the trajectory does not depend on the importer's time arithmetic.
/// Otherwise the interval is split into equal steps no longer than solver.step.
pub fn internal_steps(dt: f64, solver_step: f64) -> (u64, f64) {
    let ratio = dt / solver_step;
    if ratio.round() >= 1.0 && (ratio - ratio.round()).abs() <= 1e-6 {
        (ratio.round() as u64, solver_step)
    } else {
        let n = ratio.ceil().max(1.0) as u64;
        (n, dt / n as f64)
    }
}

/// A step is split at most this many times at its contact or pair-change events.
pub(super) const MAX_SPLITS: u32 = 4;

impl Simulation {
    /// Static equilibrium for the current inputs at the current mesh position (docs/model.md §6).
    pub(super) fn static_equilibrium(&mut self) {
        let m = &self.modal;
        let na = m.na;
        let w2 = m.omega_squared();
        let pos = self.mesh.at(self.state.mesh_index, self.state.mesh_travel);
        *self.pos = pos;
        let c = m.participations(&pos.present, &pos.normals);
        let tb = self.state.inputs.brake_torque;
        let sol = self.contact.static_start(m, &pos, &c, &w2, tb);
        let fm = m.modal_force(&c, &sol.p);
        let st = &mut self.state;
        for a in 0..na {
            let fm = fm[a];
            st.mesh_modal[a] = fm;
            st.eta[a] = (m.b_brake[a] * tb + fm) / w2[a];
            st.eta_dot[a] = 0.0;
        }
        st.mesh_modal_prev = st.mesh_modal;
        st.history_step = 0.0;
        st.solution = sol;
        st.fault_angle = pos.fault_angle;
        st.fault_error = pos.fault_error;
    }

    pub(super) fn coefficients(&mut self, h: f64) {
        if self.cache.as_ref().is_none_or(|c| c.h != h) {
            let mut cache = self.cache.take().unwrap_or_else(|| Box::new(StepCache::empty()));
            self.modal.fill_coefficients(h, self.params.solver_order == 3, &mut cache);
            self.cache = Some(cache);
        }
    }

    /// Advance by `dt` > 0 under `inputs`, held constant over the interval. A change of motor
    /// speed acts at the start of the interval as a step of the prescribed motor: the bodies keep
    /// their absolute velocities, so the deviation velocities jump (the exact impulse response).
    pub fn advance(&mut self, dt: f64, inputs: Inputs) -> Result<(), SimError> {
        self.advance_inner::<false>(dt, inputs, |_: &Simulation| {})
    }

    /// `advance`, handing the simulation to `observe` after every internal step: the sensor, the
    /// online synchronous average and its contact fraction read it there (`gear_angle`,
    /// `sensor_velocity`, `sensor_acceleration`, `drive_contact`; docs/model.md §9).
    pub fn advance_observed(&mut self, dt: f64, inputs: Inputs, observe: impl FnMut(&Simulation)) -> Result<(), SimError> {
        self.advance_inner::<true>(dt, inputs, observe)
    }

    /// OBSERVE = false skips the sensor computation in the step loop.
    pub(super) fn advance_inner<const OBSERVE: bool>(
        &mut self,
        dt: f64,
        inputs: Inputs,
        mut observe: impl FnMut(&Simulation),
    ) -> Result<(), SimError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SimError::BadArgument { name: "communication step", value: dt, allowed: "> 0" });
        }
        for (name, v) in [("motor.speed", inputs.motor_speed), ("brake.torque", inputs.brake_torque)] {
            if !v.is_finite() {
                return Err(SimError::BadArgument { name, value: v, allowed: "a finite number" });
            }
        }
        if inputs != self.state.inputs {
            // The force's slope may kink here: no parabola across it.
            self.state.history_step = 0.0;
        }
        let d_omega = inputs.motor_speed - self.state.inputs.motor_speed;
        if d_omega != 0.0 {
            for a in 0..self.modal.na {
                self.state.eta_dot[a] -= d_omega * self.modal.b_speed[a];
            }
        }
        self.state.inputs = inputs;
        let (n, h) = internal_steps(dt, self.params.solver_step);
        self.coefficients(h);
        let t0 = self.state.time;
        for k in 1..=n {
            self.step(h);
            self.state.time = if k == n { t0 + dt } else { t0 + dt * (k as f64 / n as f64) };
            if OBSERVE {
                observe(self);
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
    pub(super) fn step(&mut self, h: f64) {
        let mut next = self.next.take().expect("step buffer");
        self.substep(&self.state, h, self.cache.as_deref().expect("coefficients set"), &mut next);
        self.finish_piece(next, h, 0, None);
    }

    /// `split_at`: the pair whose contact change this piece, the rest of a step, was split at.
    pub(super) fn finish_piece(&mut self, mut next: Buf, h: f64, depth: u32, split_at: Option<PairId>) {
        if depth < MAX_SPLITS {
            // In the rest of a step split at a pair's contact change, a change of the same pair
            // near the rest's start is that event found again: linear interpolation had put the
            // split a little before it. That is the error of a split a little after it, which is
            // never refined, so it counts as located (solver.event_tolerance; docs/model.md §7).
            // Other pairs' changes and zone changes are split at as always. The next step's
            // parabola may run through this piece and the kink near its start: dropping it costs
            // more (docs/model-choices.md §7).
            let again = split_at.map(|pair| (pair, self.params.solver_event_tolerance));
            if let Some(event) = self.first_event(&self.state, &self.pos, &next.state, &next.pos, again) {
                let theta = event.theta();
                // The parabola's term only where substep will use it: most first pieces follow
                // another event or are too short for their history.
                let first_h = theta * h;
                let quadratic = self.params.solver_order == 3 && usable_history(self.state.history_step / first_h);
                let mut piece = self.piece.take().expect("piece coefficients");
                self.modal.fill_coefficients(first_h, quadratic, &mut piece);
                let mut spare = self.spare.take().expect("step buffer");
                self.substep(&self.state, first_h, &piece, &mut spare);
                std::mem::swap(&mut self.state, &mut spare.state);
                std::mem::swap(&mut self.pos, &mut spare.pos);
                self.spare = Some(spare);
                // The force is smooth up to the event (the first piece may take the parabola),
                // not across it: the rest of the step takes it linear, and the step after that
                // the parabola from the rest on.
                self.state.history_step = 0.0;
                if let Event::Zone { index, travel, .. } = event {
                    // Land exactly after the zone change; the displacement is continuous, the
                    // force may jump: start the rest of the step from its right-hand limit.
                    self.state.mesh_index = index;
                    self.state.mesh_travel = travel;
                    self.refresh_mesh_force();
                }
                let rest_h = (1.0 - theta) * h;
                self.modal.fill_coefficients(rest_h, false, &mut piece);
                self.substep(&self.state, rest_h, &piece, &mut next);
                self.piece = Some(piece);
                let split_at = match event {
                    Event::Contact { pair, .. } => Some(pair),
                    Event::Zone { .. } => None,
                };
                self.finish_piece(next, rest_h, depth + 1, split_at);
                return;
            }
        }
        std::mem::swap(&mut self.state, &mut next.state);
        std::mem::swap(&mut self.pos, &mut next.pos);
        self.next = Some(next);
    }

    /// Re-evaluate the mesh force at the current displacement (after a zone change).
    pub(super) fn refresh_mesh_force(&mut self) {
        let na = self.modal.na;
        let pos = self.mesh.at(self.state.mesh_index, self.state.mesh_travel);
        *self.pos = pos;
        let c = self.modal.participations(&pos.present, &pos.normals);
        let st = &self.state;
        let mut y = [0.0; MAX_DIRS];
        for d in (0..MAX_DIRS).filter(|&d| pos.present[d]) {
            y[d] = (0..na).map(|a| c[d][a] * st.eta[a]).sum();
        }
        let sol = self.contact.at_approaches(&pos, y);
        let fm = self.modal.modal_force(&c, &sol.p);
        let st = &mut self.state;
        st.mesh_modal[..na].copy_from_slice(&fm[..na]);
        st.solution = sol;
        st.fault_angle = pos.fault_angle;
        st.fault_error = pos.fault_error;
    }

    /// The state after a step of length h from `from` (coefficients for h in `cache`).
    pub(super) fn substep(&self, from: &State, h: f64, cache: &StepCache, out: &mut Buf) {
        let omega = from.inputs.motor_speed;
        let tb = from.inputs.brake_torque;
        let pb = self.mesh.geo.base_pitch;
        let st = &mut *out.state;
        // Field by field rather than a copy of the whole state: the modal arrays are written
        // below for the active modes, and beyond them every state holds zeros (`check_state`).
        st.time = from.time;
        st.inputs = from.inputs;
        st.mesh_index = from.mesh_index;
        // Rigid-body kinematics: the mesh advances with the motor angle.
        st.motor_angle = from.motor_angle + omega * h;
        st.mesh_travel = from.mesh_travel + self.mesh.geo.pinion.base * omega * h;
        while st.mesh_travel >= pb {
            st.mesh_travel -= pb;
            st.mesh_index += 1;
        }
        while st.mesh_travel < 0.0 {
            st.mesh_travel += pb;
            st.mesh_index -= 1;
        }
        // The force over the step: the line through its start and end values, plus, where the
        // last step ended here without an event and was not much shorter, the parabola's
        // correction through that step's start too. With rho the last step's length over h, the
        // parabola through f(-rho h), f(0), f(h) adds c s (s - 1) to the line, where
        // c = (f(-rho h) - f(0) + rho (f(h) - f(0))) / (rho (1 + rho)).
        // Most steps follow one of the same length: rho = 1, whose weights are exact constants
        // (the same bits as the divisions give, without their latency).
        let rho = if from.history_step == h { 1.0 } else { from.history_step / h };
        let uses_parabola = cache.has_quad && usable_history(rho);
        let (k_prev, k_start, k_end) = if !uses_parabola {
            (0.0, 0.0, 0.0)
        } else if rho == 1.0 {
            (0.5, 1.0, 0.5)
        } else {
            (1.0 / (rho * (1.0 + rho)), 1.0 / rho, 1.0 / (1.0 + rho))
        };
        st.mesh_modal_prev = from.mesh_modal;
        st.history_step = h;
        // Free response: the step with the end-of-step mesh departure force left at zero.
        let free = self.modal.free_response(
            cache,
            &from.eta,
            &from.eta_dot,
            &from.mesh_modal,
            &from.mesh_modal_prev,
            tb,
            History { uses_parabola, k_prev, k_start, k_end },
        );
        let (eta_f, w) = (&free.eta, &free.weights);
        let pos = &mut *out.pos;
        self.mesh.at_into(st.mesh_index, st.mesh_travel, pos);
        let corners = pos.present[APPROACH] || pos.present[RECESS];
        let c = &mut *out.part;
        // The end of the step for a solution: free response plus the departure force's.
        let m = &self.modal;
        // The solve writes the state's own solution: no copy of it at the end.
        let State { eta, eta_dot, mesh_modal, solution, .. } = st;
        let apply = |c: &Participations, p: &[f64; MAX_DIRS], eta: &mut [f64; NDOF], eta_dot: &mut [f64; NDOF], fm: &mut [f64; NDOF]| {
            m.end_of_step(&free, c, &pos.present, p, eta, eta_dot, fm)
        };
        // Corner pairs carry load a small share of the time. First solve without them; if their
        // exact end-of-step compressions are then all <= 0 they are open, contribute nothing to
        // the other equations, and the reduced solution is the full one. Else solve with all.
        if corners {
            let mut reduced = pos.pairs;
            for p in reduced[..pos.n].iter_mut().filter(|p| p.kind != PairKind::Path) {
                *p = EMPTY;
            }
            let present = [true, pos.present[FAULT], false, false];
            // The corner normals take no force in the reduced solve: zero participations, as
            // the terms of their (zero) forces in the modal sum have always been.
            c[APPROACH] = [0.0; NDOF];
            c[RECESS] = [0.0; NDOF];
            self.contact.step(m, &reduced[..pos.n], &present, &pos.normals, eta_f, w, c, solution);
            apply(c, &solution.p, eta, eta_dot, mesh_modal);
            let x = m.physical(eta);
            let q = IN_PLANE.map(|d| x[d]);
            for d in [APPROACH, RECESS].into_iter().filter(|&d| pos.present[d]) {
                solution.y[d] = pos.normals[d].approach(&q);
            }
            let closed =
                pos.pairs[..pos.n].iter().any(|p| p.kind != PairKind::Path && p.reachable() && p.drive_compression(&solution.y) > 0.0);
            if closed {
                self.contact.step(m, &pos.pairs[..pos.n], &pos.present, &pos.normals, eta_f, w, c, solution);
                apply(c, &solution.p, eta, eta_dot, mesh_modal);
            }
        } else {
            self.contact.step(m, &pos.pairs[..pos.n], &pos.present, &pos.normals, eta_f, w, c, solution);
            apply(c, &solution.p, eta, eta_dot, mesh_modal);
        }
        st.fault_angle = pos.fault_angle;
        st.fault_error = pos.fault_error;
    }
}
