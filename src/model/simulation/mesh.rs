//! The mesh (docs/model.md §1–5, §7): the gears' geometry, mesh stiffness, profile deviations,
//! tooth fault and corner-contact tables, and from them which pairs can touch at a mesh position,
//! with their contact normals, stiffness and offsets; the zones a pair passes through and the
//! exact mesh position after it changes zone. Knows nothing of modes or of the contact law.

use std::sync::Arc;

use crate::model::contact_normal::Normal;
use crate::model::corner_contact::{CornerContact, COS, GAP, GEAR_ARM, PINION_ARM, SIN};
use crate::model::geometry::Geometry;
use crate::model::mesh_force::{Pair, PairKind, APPROACH, FAULT, MAX_DIRS, MAX_PAIRS, NOMINAL, RECESS};
use crate::model::mesh_stiffness::MeshStiffness;
use crate::model::profile_deviation::ProfileDeviations;
use crate::model::tooth_fault::{ToothFault, NO_CONTACT};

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
    /// The mesh index `at_into` last filled this buffer for, and the teeth of its slot 0 (pinion,
    /// gear): always ((index + 1) mod z_p, (index + 1) mod z_g), written by `at_into` alone. The
    /// next `at_into` on this buffer, at the same index or one on, takes its teeth from them
    /// without the two integer divisions of a remainder. None until then.
    found: Option<(i64, (i64, i64))>,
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
            found: None,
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

pub(super) struct Mesh {
    pub(super) geo: Arc<Geometry>,
    pub(super) stiffness: Arc<MeshStiffness>,
    pub(super) profiles: ProfileDeviations,
    pub(super) fault: Option<Arc<ToothFault>>,
    pub(super) corner: Option<Arc<CornerContact>>,
    /// Teeth of the pinion and the gear.
    teeth: (i64, i64),
    /// The faulty gear tooth, or u32::MAX (no tooth) without a fault.
    fault_tooth: u32,
    /// The line of action as a contact normal: fixed, so computed once rather than every step.
    nominal: Normal,
    /// Zone boundaries in travel space (s - s_start): corner reach before A, the path, corner
    /// reach after E. Without corner contact the outer two equal the inner two.
    bounds: [f64; 4],
    /// The bounds modulo the base pitch: the travels at which some pair changes zone.
    thresholds: [f64; 4],
}

/// The next zone change inside a motion of the mesh: the fraction of the motion at which it
/// happens, and the mesh position just after it.
#[derive(Clone, Copy)]
pub(super) struct ZoneChange {
    pub(super) theta: f64,
    target: f64,
    m: i64,
    bound: f64,
}

impl Mesh {
    pub(super) fn new(
        geo: Arc<Geometry>,
        stiffness: Arc<MeshStiffness>,
        profiles: ProfileDeviations,
        fault: Option<Arc<ToothFault>>,
        corner: Option<Arc<CornerContact>>,
        teeth: (u32, u32),
    ) -> Self {
        let bounds = match &corner {
            Some(c) => [-c.approach.reach(), 0.0, geo.length, geo.length + c.recess.reach()],
            None => [0.0, 0.0, geo.length, geo.length],
        };
        let pb = geo.base_pitch;
        Mesh {
            nominal: Normal::from_angle(geo.pressure_angle, geo.pinion.base, geo.gear.base),
            thresholds: bounds.map(|b| b - pb * (b / pb).floor()),
            bounds,
            teeth: (teeth.0 as i64, teeth.1 as i64),
            fault_tooth: fault.as_ref().map_or(u32::MAX, |f| f.tooth),
            geo,
            stiffness,
            profiles,
            fault,
            corner,
        }
    }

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
    pub(super) fn at(&self, index: i64, travel: f64) -> MeshPosition {
        let mut pos = MeshPosition::empty();
        self.at_into(index, travel, &mut pos);
        pos
    }

    pub(super) fn at_into(&self, index: i64, travel: f64, pos: &mut MeshPosition) {
        let geo = &self.geo;
        let (zp, zg) = self.teeth;
        let alpha = geo.pressure_angle;
        let nominal = self.nominal;
        // Slot 0 holds the pair one base pitch younger than the newest in the path: the next teeth,
        // (index + 1) modulo each gear's teeth.
        let (mut j, mut k) = match pos.found {
            Some((i, teeth)) if i == index => teeth,
            // One on; not onto i64::MAX, where index + 1 below wraps (as it always has).
            Some((i, (j, k))) if index < i64::MAX && i.checked_add(1) == Some(index) => {
                (if j + 1 == zp { 0 } else { j + 1 }, if k + 1 == zg { 0 } else { k + 1 })
            }
            _ => ((index + 1).rem_euclid(zp), (index + 1).rem_euclid(zg)),
        };
        pos.found = Some((index, (j, k)));
        pos.n = 0;
        pos.normals[NOMINAL] = nominal;
        pos.present = [true, false, false, false];
        pos.fault_angle = alpha;
        pos.fault_error = 0.0;
        let (pb, b) = (geo.base_pitch, &self.bounds);
        for slot in 0..MAX_PAIRS {
            let m = slot as i64 - 1;
            // Older pairs hold the previous teeth of both gears.
            if slot > 0 {
                j = if j == 0 { zp - 1 } else { j - 1 };
                k = if k == 0 { zg - 1 } else { k - 1 };
            }
            // Membership is decided in travel space, the same arithmetic as the event thresholds.
            let x = travel + m as f64 * pb;
            let zone = self.zone(x);
            if zone == Zone::Outside {
                // x grows with the slot: past the last bound no later slot is inside.
                if x > b[3] {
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
            let faulty_tooth = k as u32 == self.fault_tooth;
            let slot_pair = &mut pos.pairs[slot];
            if zone == Zone::Path {
                *slot_pair =
                    Pair { kind: PairKind::Path, dir: NOMINAL as u8, stiffness: self.stiffness.pair.eval(s), profile_error, offset: 0.0 };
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
                    slot_pair.dir = FAULT as u8;
                    slot_pair.offset = ferr;
                }
            } else {
                // A corner reach, before the path (approach) or after it (recess).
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
                *slot_pair = Pair { kind, dir: dir as u8, stiffness: side.stiffness, profile_error, offset };
            }
        }
    }

    /// The mesh position just after a zone change of a motion by `delta` from mesh index `index`:
    /// the pair `m` slots old at `index` passes the zone boundary `bound` at travel `target`
    /// (unwrapped relative to `index`).
    pub(super) fn after_zone_change(&self, index: i64, c: &ZoneChange, delta: f64) -> (i64, f64) {
        let ZoneChange { target, m, bound, .. } = *c;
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

    /// The first zone change of a motion from travel `t0` by `delta` (a pair passes a zone
    /// boundary where the travel passes it modulo the base pitch), if one lies strictly inside.
    pub(super) fn next_zone_change(&self, t0: f64, delta: f64) -> Option<ZoneChange> {
        let pb = self.geo.base_pitch;
        let mut first: Option<ZoneChange> = None;
        if delta == 0.0 {
            return None;
        }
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
            if theta > 0.0 && theta < 1.0 && first.as_ref().is_none_or(|f| theta < f.theta) {
                // The pair at the boundary: travel target + m pb = bound.
                let m = ((bound - target) / pb).round();
                first = Some(ZoneChange { theta, target, m: m as i64, bound });
            }
        }
        first
    }
}
