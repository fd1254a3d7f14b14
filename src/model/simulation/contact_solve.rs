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

    /// The earliest fraction of a step below `before` at which a pair present at both ends
    /// changes its piece of the law (the law names the compression whose sign change moved it;
    /// linear interpolation of it over the step), and the pair's slot at the start. `again`,
    /// (slot at the start, fraction): that pair's changes count only from the fraction on.
    /// `shift` is the step's change of mesh index.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn first_contact_change(
        &self,
        shift: i64,
        p0: &MeshPosition,
        a: &Solution,
        p1: &MeshPosition,
        b: &Solution,
        again: Option<(usize, f64)>,
        before: f64,
    ) -> Option<(f64, usize)> {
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
                let after = again.filter(|&(slot, _)| slot == i).map_or(0.0, |(_, after)| after);
                if c0 != c1 && theta > EDGE && theta >= after && theta < 1.0 - EDGE && theta < first {
                    first = theta;
                    found = Some((theta, i));
                }
            }
        }
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mesh_force::PairKind;
    use crate::model::parameters::ContactModel;

    /// Two path pairs on the line of action whose drive compressions y_0 + e fall through zero
    /// as y_0 goes from 0 to -1 um over a step: at the fractions e / 1 um.
    fn crossing_at(fractions: [f64; 2]) -> (ContactSolve, MeshPosition, Solution, MeshPosition, Solution) {
        let law = ContactLaw { model: ContactModel::Unilateral, clearance: 1e-3 };
        let mut pos = MeshPosition::empty();
        pos.n = 2;
        for (slot, f) in fractions.into_iter().enumerate() {
            pos.pairs[slot] = Pair { kind: PairKind::Path, dir: NOMINAL as u8, stiffness: 1e8, profile_error: f * 1e-6, offset: 0.0 };
        }
        let at = |y0: f64| {
            let y = [y0, 0.0, 0.0, 0.0];
            Solution { y, p: [0.0; MAX_DIRS], eval: law.evaluate(&pos.pairs[..pos.n], &y) }
        };
        let (a, b) = (at(0.0), at(-1e-6));
        (ContactSolve::new(law, 1e8), pos, a, pos, b)
    }

    fn first(fractions: [f64; 2], again: Option<(usize, f64)>) -> Option<(f64, usize)> {
        let (c, p0, a, p1, b) = crossing_at(fractions);
        c.first_contact_change(0, &p0, &a, &p1, &b, again, f64::INFINITY).map(|(theta, slot)| ((theta * 1e6).round() / 1e6, slot))
    }

    #[test]
    fn a_pairs_change_near_the_start_is_passed_over_for_that_pair_only() {
        // The earliest change is found, whichever pair it is.
        assert_eq!(first([0.02, 0.5], None), Some((0.02, 0)));
        // Pair 0's change found again below the fraction: the next event is pair 1's.
        assert_eq!(first([0.02, 0.5], Some((0, 0.05))), Some((0.5, 1)));
        // Another pair's change near the start still counts, before or after the exempt one's.
        assert_eq!(first([0.02, 0.5], Some((1, 0.05))), Some((0.02, 0)));
        assert_eq!(first([0.02, 0.03], Some((0, 0.05))), Some((0.03, 1)));
        // At or beyond the fraction the pair's change counts; a fraction of 0 passes nothing over.
        assert_eq!(first([0.06, 0.5], Some((0, 0.05))), Some((0.06, 0)));
        assert_eq!(first([0.02, 0.5], Some((0, 0.0))), Some((0.02, 0)));
        // Nothing else changing: the passed-over change leaves no event.
        assert_eq!(first([0.02, 2.0], Some((0, 0.05))), None);
    }
}
