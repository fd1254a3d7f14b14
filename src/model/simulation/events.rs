//! Event location inside a step: the first pair-zone change or contact change, found from the
//! contact law's switching compressions, and the mesh position just after it.

use super::*;

impl Simulation {
    /// The mesh position just after the pair `m` slots old at `index` passes the zone boundary
    /// `bound` (travel `target`, unwrapped relative to `index`) in the direction of `delta`.
    pub(super) fn after_event(&self, index: i64, target: f64, m: i64, bound: f64, delta: f64) -> (i64, f64) {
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

    /// Fraction of the step at which its first event happens, if one lies inside it, and for a
    /// zone change the exact mesh position just after it.
    pub(super) fn first_event(&self, s0: &State, p0: &MeshPosition, s1: &State, p1: &MeshPosition) -> Option<(f64, Option<(i64, f64)>)> {
        const EDGE: f64 = 1e-9;
        let pb = self.geo.base_pitch;
        let shift = s1.mesh_index - s0.mesh_index;
        let delta = shift as f64 * pb + (s1.mesh_travel - s0.mesh_travel);
        let mut first = f64::INFINITY;
        let mut kin: Option<(f64, i64, f64)> = None;
        // A pair changes zone where the travel passes a boundary modulo the base pitch.
        if delta != 0.0 {
            let t0 = s0.mesh_travel;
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
                if theta > 0.0 && theta < 1.0 && theta < first {
                    first = theta;
                    // The pair at the boundary: travel target + m pb = bound.
                    let m = ((bound - target) / pb).round();
                    kin = Some((target, m as i64, bound));
                }
            }
        }
        // Contact changes of pairs present at both ends: the contact law names the compression
        // whose sign change moved the pair between pieces.
        let (a, b) = (&s0.solution, &s1.solution);
        let unchanged = (0..MAX_PAIRS).all(|i| {
            let j = i as i64 + shift;
            !(0..MAX_PAIRS as i64).contains(&j) || a.eval.piece(i) == b.eval.piece(j as usize)
        });
        if !unchanged {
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
                    if c0 != c1 && theta > EDGE && theta < 1.0 - EDGE && theta < first {
                        first = theta;
                        kin = None;
                    }
                }
            }
        }
        let kinematic = kin.map(|(target, m, bound)| self.after_event(s0.mesh_index, target, m, bound, delta));
        first.is_finite().then_some((first, kinematic))
    }
}
