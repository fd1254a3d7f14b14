//! What users and tests inspect of the mesh now: every pair that can touch, with its geometry and
//! force, and the generalised mesh force for an independent integrator.

use crate::model::dofs::Vec13;
use crate::model::mesh_force::{PairKind, Piece, MAX_DIRS};

use super::Simulation;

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

impl Simulation {
    /// Every pair that can touch now, with its geometry and force.
    pub fn pairs(&self) -> Vec<PairReport> {
        let st = &self.state;
        self.pair_reports(st.mesh_index, st.mesh_travel, Some(&st.solution.y))
    }

    /// The pairs at an accumulated motor angle (the rigid mesh position), without forces: the
    /// data an independent static or dynamic solution needs.
    pub fn pairs_at_motor_angle(&self, motor_angle: f64) -> Vec<PairReport> {
        let total = self.mesh.geo.pinion.base * motor_angle;
        let pb = self.mesh.geo.base_pitch;
        let index = (total / pb).floor();
        self.pair_reports(index as i64, total - index * pb, None)
    }

    pub(super) fn pair_reports(&self, index: i64, travel: f64, y: Option<&[f64; MAX_DIRS]>) -> Vec<PairReport> {
        let pos = self.mesh.at(index, travel);
        (0..pos.n)
            .filter(|&i| pos.pairs[i].stiffness > 0.0)
            .map(|i| {
                let p = &pos.pairs[i];
                let nrm = &pos.normals[p.dir as usize];
                let (force, piece) = match y {
                    Some(y) => {
                        let (f, _, piece) = self.contact.law.pair_force(p, y);
                        (f, piece)
                    }
                    None => (0.0, Piece::Open),
                };
                PairReport {
                    kind: p.kind,
                    roll: self.mesh.geo.s_start + travel + (i as f64 - 1.0) * self.mesh.geo.base_pitch,
                    direction: nrm.direction(),
                    stiffness: p.stiffness,
                    drive_offset: p.reachable().then_some(p.profile_error + p.offset),
                    back_offset: self.contact.law.back_offset(p),
                    force,
                    piece,
                }
            })
            .collect()
    }

    /// Generalised mesh force on the DOFs (already with the minus sign: it enters the right-hand
    /// side) for a physical displacement q at a mesh travel, straight from the contact law. For an
    /// independent integrator; the step loop never calls it.
    pub fn mesh_generalised_force(&self, motor_angle: f64, q: &Vec13) -> Vec13 {
        let total = self.mesh.geo.pinion.base * motor_angle;
        let pb = self.mesh.geo.base_pitch;
        let index = (total / pb).floor();
        let pos = self.mesh.at(index as i64, total - index * pb);
        let g: [Vec13; MAX_DIRS] = std::array::from_fn(|d| pos.normals[d].direction());
        let mut y = [0.0; MAX_DIRS];
        for d in (0..MAX_DIRS).filter(|&d| pos.present[d]) {
            y[d] = g[d].dot(q);
        }
        let ev = self.contact.law.evaluate(&pos.pairs[..pos.n], &y);
        -(0..MAX_DIRS).fold(Vec13::zeros(), |acc, d| acc + g[d] * ev.force[d])
    }
}
