//! Mesh force (MODEL §5): the contact law of each tooth pair, and the implicit solve of the mesh
//! force at the end of a step.
//!
//! All healthy pairs act along the nominal line of action, so their approach is one number y1.
//! During its passage the faulty pair's drive flank pushes along a turned line (contact angle psi,
//! gear arm R_g): its approach is y2. So a step solves at most two scalar unknowns.

use serde::{Deserialize, Serialize};

use super::parameters::ContactModel;
use super::tooth_fault::NO_CONTACT;

/// One pair inside the path of contact at the current time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pair {
    pub stiffness: f64,
    /// Profile deviation of the pair along the line of action, e_pinion + e_gear, m.
    pub profile_error: f64,
    /// Fault displacement error (<= 0, or NO_CONTACT); 0 for healthy pairs.
    pub fault_error: f64,
    /// True while the fault acts on this pair: its drive flank then uses y2.
    pub faulty: bool,
}

/// Forces of the pairs at given approaches.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshEval {
    /// Sum of pair forces along the nominal line (drive positive, back flank negative), N.
    pub nominal_force: f64,
    /// Drive-flank force of the faulty pair along its turned line, N.
    pub fault_force: f64,
    /// d(nominal_force)/d(y1) and d(fault_force)/d(y2): the stiffness of the touching pairs.
    pub slope_nominal: f64,
    pub slope_fault: f64,
    pub pairs_in_contact: u32,
    /// Which linear piece each pair is on (drive, none, back; two bits per pair), for Newton.
    pub pieces: u32,
}

#[derive(Clone, Copy, Debug)]
pub struct ContactLaw {
    pub model: ContactModel,
    /// Total clearance 2b between the flanks, m.
    pub clearance: f64,
}

impl ContactLaw {
    /// Drive and back flank of a pair, unilateral: force and slope for drive compression `c` and
    /// back compression `c_back` (the fault is on the drive flank only, so it never opens the back).
    #[inline]
    fn unilateral(k: f64, c: f64, c_back: f64) -> (f64, f64, u32) {
        if c > 0.0 {
            (k * c, k, 1)
        } else if c_back < 0.0 {
            (k * c_back, k, 2)
        } else {
            (0.0, 0.0, 0)
        }
    }

    pub fn evaluate(&self, pairs: &[Pair], y1: f64, y2: f64) -> MeshEval {
        let mut m = MeshEval::default();
        for (i, p) in pairs.iter().enumerate() {
            let e = p.profile_error;
            let cut = p.fault_error == NO_CONTACT;
            let fe = if cut { 0.0 } else { p.fault_error };
            let y_drive = if p.faulty { y2 } else { y1 };
            let piece;
            match self.model {
                ContactModel::Unilateral => {
                    let c = if cut { f64::NEG_INFINITY } else { y_drive + e + fe };
                    let c_back = y1 + e + self.clearance;
                    let (f, k, pc) = Self::unilateral(p.stiffness, c, c_back);
                    piece = pc;
                    if pc == 1 && p.faulty {
                        m.fault_force += f;
                        m.slope_fault += k;
                    } else if pc != 0 {
                        m.nominal_force += f;
                        m.slope_nominal += k;
                    }
                }
                ContactModel::Linear => {
                    piece = 1;
                    if !cut {
                        let f = p.stiffness * (y_drive + e + fe);
                        if p.faulty {
                            m.fault_force += f;
                            m.slope_fault += p.stiffness;
                        } else {
                            m.nominal_force += f;
                            m.slope_nominal += p.stiffness;
                        }
                    }
                }
            }
            if piece != 0 && !(cut && self.model == ContactModel::Linear) {
                m.pairs_in_contact += 1;
            }
            m.pieces |= piece << (2 * i);
        }
        m
    }
}

/// The step's linear relation between the end-of-step approaches and the departure forces:
/// `y = y_free + A P`, with P1 = k_mean y1 - nominal_force (the mean-stiffness spring is in the
/// modes) and P2 = -fault_force. A is symmetric.
#[derive(Clone, Copy, Debug)]
pub struct Coupling {
    pub y1_free: f64,
    pub y2_free: f64,
    pub a11: f64,
    pub a12: f64,
    pub a22: f64,
    pub k_mean: f64,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    pub y1: f64,
    pub y2: f64,
    pub p1: f64,
    pub p2: f64,
    pub eval: MeshEval,
}

/// Solve `y = y_free + A P(y)`. P is piecewise linear, so Newton is exact once the pieces stop
/// changing; `two_d` is false when no faulty pair acts (then y2 is unused).
pub fn solve(law: &ContactLaw, pairs: &[Pair], c: &Coupling, two_d: bool) -> Solution {
    let residual = |y1: f64, y2: f64| {
        let ev = law.evaluate(pairs, y1, y2);
        let p1 = c.k_mean * y1 - ev.nominal_force;
        let p2 = -ev.fault_force;
        let r1 = y1 - c.y1_free - c.a11 * p1 - c.a12 * p2;
        let r2 = if two_d { y2 - c.y2_free - c.a12 * p1 - c.a22 * p2 } else { 0.0 };
        (r1, r2, p1, p2, ev)
    };
    let (mut y1, mut y2) = (c.y1_free, if two_d { c.y2_free } else { 0.0 });
    for _ in 0..40 {
        let (r1, r2, _, _, ev) = residual(y1, y2);
        let d1 = c.k_mean - ev.slope_nominal;
        let d2 = -ev.slope_fault;
        let (n1, n2) = if two_d {
            let (j11, j12, j21, j22) = (1.0 - c.a11 * d1, -c.a12 * d2, -c.a12 * d1, 1.0 - c.a22 * d2);
            let det = j11 * j22 - j12 * j21;
            (y1 - (j22 * r1 - j12 * r2) / det, y2 - (j11 * r2 - j21 * r1) / det)
        } else {
            (y1 - r1 / (1.0 - c.a11 * d1), y2)
        };
        let next = law.evaluate(pairs, n1, n2);
        if next.pieces == ev.pieces || (r1 == 0.0 && r2 == 0.0) {
            let (p1, p2) = (c.k_mean * n1 - next.nominal_force, -next.fault_force);
            return Solution { y1: n1, y2: n2, p1, p2, eval: next };
        }
        y1 = n1;
        y2 = n2;
    }
    // Newton cycled between pieces (never seen at the default step): bisection on y1 with y2 tied
    // to its free value. R1 increases with y1 whenever a11 k_mean < 1, true for any stable step.
    let f = |y1: f64| residual(y1, y2).0;
    let (mut lo, mut hi) = (c.y1_free - 1e-3, c.y1_free + 1e-3);
    while f(lo) > 0.0 {
        lo -= 1e-3;
    }
    while f(hi) < 0.0 {
        hi += 1e-3;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let (_, _, p1, p2, ev) = residual(hi, y2);
    Solution { y1: hi, y2, p1, p2, eval: ev }
}
