//! The contact solve (docs/model.md §5, §7): the mesh force of the pairs under the contact law, and
//! the implicit solve of the end-of-step approaches on the normals present (at most four scalar
//! unknowns), given the modes' response to them; the static start's solve; and where inside a
//! step a pair changes its piece of the law. The law itself (`ContactLaw`) and the departure
//! force are written in `mesh_force.rs`.

use crate::model::contact_normal::Normal;
use crate::model::dofs::NDOF;
use crate::model::mesh_force::{self, ContactLaw, Coupling, Pair, Solution, MAX_DIRS, MAX_PAIRS, NOMINAL};

use super::mesh::MeshPosition;
use super::modal_integrator::{EndWeights, ModalIntegrator, Participations};

pub(super) struct ContactSolve {
    pub(super) law: ContactLaw,
    /// The mean mesh stiffness, which the modes already hold as a spring, N/m.
    k_mean: f64,
}

impl ContactSolve {
    pub(super) fn new(law: ContactLaw, k_mean: f64) -> Self {
        ContactSolve { law, k_mean }
    }

    /// The implicit mesh-force solve of one step over the `present` normals: approaches
    /// `y = y_free + A P` with the free response `eta_f` and the end weights `w`; `c`, whose
    /// nominal row holds the nominal participation, receives the other normals'. The solution is
    /// written to `out`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn step(
        &self,
        modal: &ModalIntegrator,
        pairs: &[Pair],
        present: &[bool; MAX_DIRS],
        normals: &[Normal; MAX_DIRS],
        eta_f: &[f64; NDOF],
        w: &EndWeights,
        c: &mut Participations,
        out: &mut Solution,
    ) {
        let na = modal.na;
        modal.moving_participations_into(present, normals, c);
        let mut cp = Coupling { k_mean: self.k_mean, present: *present, ..Default::default() };
        for d in (0..MAX_DIRS).filter(|&d| present[d]) {
            cp.y_free[d] = (0..na).map(|a| c[d][a] * eta_f[a]).sum();
            for e in (d..MAX_DIRS).filter(|&e| present[e]) {
                let v = if d == NOMINAL && e == NOMINAL { w.a00 } else { (0..na).map(|a| w.end_q[a] * c[d][a] * c[e][a]).sum() };
                cp.a[d][e] = v;
                cp.a[e][d] = v;
            }
        }
        mesh_force::solve_into(&self.law, pairs, &cp, out)
    }

    /// The static solve at a mesh position under brake torque `tb` (docs/model.md §6): the modes
    /// at rest, each deflected by its share of the torque and the mesh force over omega^2.
    pub(super) fn static_start(
        &self,
        modal: &ModalIntegrator,
        pos: &MeshPosition,
        c: &Participations,
        w2: &[f64; NDOF],
        tb: f64,
    ) -> Solution {
        let na = modal.na;
        let mut cp = Coupling { k_mean: self.k_mean, present: pos.present, ..Default::default() };
        for d in (0..MAX_DIRS).filter(|&d| pos.present[d]) {
            for a in 0..na {
                cp.y_free[d] += c[d][a] * modal.b_brake[a] * tb / w2[a];
            }
            for e in (0..MAX_DIRS).filter(|&e| pos.present[e]) {
                cp.a[d][e] = (0..na).map(|a| c[d][a] * c[e][a] / w2[a]).sum();
            }
        }
        mesh_force::solve(&self.law, &pos.pairs[..pos.n], &cp)
    }

    /// The mesh force at approaches y, no solve: the law's forces and their departure.
    pub(super) fn at_approaches(&self, pos: &MeshPosition, y: [f64; MAX_DIRS]) -> Solution {
        let ev = self.law.evaluate(&pos.pairs[..pos.n], &y);
        let p = mesh_force::departure(self.k_mean, &pos.present, &y, &ev);
        Solution { y, p, eval: ev }
    }

    /// The earliest fraction of a step, from `after` on and below `before`, at which a pair
    /// present at both ends changes its piece of the law (the law names the compression whose
    /// sign change moved it; linear interpolation of it over the step). `shift` is the step's
    /// change of mesh index.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn first_contact_change(
        &self,
        shift: i64,
        p0: &MeshPosition,
        a: &Solution,
        p1: &MeshPosition,
        b: &Solution,
        after: f64,
        before: f64,
    ) -> Option<f64> {
        const EDGE: f64 = 1e-9;
        let unchanged = (0..MAX_PAIRS).all(|i| {
            let j = i as i64 + shift;
            !(0..MAX_PAIRS as i64).contains(&j) || a.eval.piece(i) == b.eval.piece(j as usize)
        });
        if unchanged {
            return None;
        }
        let mut first = before;
        let mut found = None;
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
                if c0 != c1 && theta > EDGE && theta >= after && theta < 1.0 - EDGE && theta < first {
                    first = theta;
                    found = Some(theta);
                }
            }
        }
        found
    }
}
