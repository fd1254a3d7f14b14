//! Mesh kinematics: which pairs can touch at a mesh position, their contact normals, stiffness
//! and offsets (docs/model.md §5), their participation in the modes, and reports of them.

use super::*;

/// Everything the contact law needs at one mesh position. Slot i holds the pair m = i - 1 base
/// pitches older than the newest pair inside the path, so slots shift with the mesh index exactly
/// as the pairs do; an empty slot holds a pair that never touches.
#[derive(Clone, Copy, Debug)]
pub(super) struct MeshPosition {
    pub(super) pairs: [Pair; MAX_PAIRS],
    pub(super) n: usize,
    pub(super) normals: [Normal; MAX_DIRS],
    pub(super) present: [bool; MAX_DIRS],
    pub(super) fault_angle: f64,
    pub(super) fault_error: f64,
}

pub(super) const EMPTY: Pair =
    Pair { kind: PairKind::ApproachCorner, dir: APPROACH as u8, stiffness: 0.0, profile_error: 0.0, offset: NO_CONTACT };

impl MeshPosition {
    pub(super) fn empty() -> Self {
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

/// Zone of a pair at travel-space position x = s - s_start.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Zone {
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

impl Simulation {
    #[inline]
    pub(super) fn zone(&self, x: f64) -> Zone {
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
    pub(super) fn mesh_at(&self, index: i64, travel: f64) -> MeshPosition {
        let mut pos = MeshPosition::empty();
        self.mesh_at_into(index, travel, &mut pos);
        pos
    }

    pub(super) fn mesh_at_into(&self, index: i64, travel: f64, pos: &mut MeshPosition) {
        let geo = &self.geo;
        let (zp, zg) = (self.params.pinion.teeth as i64, self.params.gear.teeth as i64);
        let alpha = geo.pressure_angle;
        let nominal = self.nominal;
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

    /// Modal participation of every present normal (the nominal one precomputed).
    pub(super) fn participations(&self, pos: &MeshPosition) -> [[f64; NDOF]; MAX_DIRS] {
        let mut c = [[0.0; NDOF]; MAX_DIRS];
        self.participations_into(&pos.present, &pos.normals, &mut c);
        c
    }

    pub(super) fn participations_into(&self, present: &[bool; MAX_DIRS], normals: &[Normal; MAX_DIRS], c: &mut [[f64; NDOF]; MAX_DIRS]) {
        let na = self.modal.na;
        c[NOMINAL][..na].copy_from_slice(&self.modal.b_nom[..na]);
        for d in 1..MAX_DIRS {
            if present[d] {
                self.modal.participation(&normals[d], &mut c[d]);
            }
        }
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

    pub(super) fn pair_reports(&self, index: i64, travel: f64, y: Option<&[f64; MAX_DIRS]>) -> Vec<PairReport> {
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
                    back_offset: self.law.back_offset(p),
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
