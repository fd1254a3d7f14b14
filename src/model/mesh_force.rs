//! Mesh force (docs/model.md §5, §5.1): the contact law of each tooth pair, and the implicit solve
//! of the mesh force at the end of a step.
//!
//! Every pair pushes along one of at most `MAX_DIRS` contact normals, each with its own approach
//! y_d (the bodies' approach projected on that normal):
//! - `NOMINAL`: the line of action, shared by every healthy pair inside the path (and by every
//!   back-flank contact);
//! - `FAULT`: the faulty pair's turned line during its passage (§4.2);
//! - `APPROACH`, `RECESS`: a corner pair before A or after E (§5.1).
//!
//! So a step solves at most four scalar unknowns, whatever the number of pairs.

use serde::{Deserialize, Serialize};

use super::parameters::ContactModel;
use super::tooth_fault::NO_CONTACT;

pub const MAX_DIRS: usize = 4;
pub const NOMINAL: usize = 0;
pub const FAULT: usize = 1;
pub const APPROACH: usize = 2;
pub const RECESS: usize = 3;

/// Where a pair touches: which geometry decides its compression.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PairKind {
    /// Inside the path of contact: involute on involute.
    #[default]
    Path,
    /// Before A: the gear's tip corner against the pinion flank.
    ApproachCorner,
    /// After E: the pinion's tip corner against the gear flank.
    RecessCorner,
}

/// The linear piece of the contact law a pair is on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Piece {
    #[default]
    Open,
    Drive,
    Back,
}

/// Most pairs that can touch at once: one before A, up to three inside the path (contact ratio
/// below 3 for spur gears), and those after E within one base pitch.
pub const MAX_PAIRS: usize = 6;

/// One pair that can touch at the current mesh position.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pair {
    pub kind: PairKind,
    /// Contact normal the drive flank pushes along (NOMINAL, FAULT, APPROACH or RECESS).
    pub dir: u8,
    pub stiffness: f64,
    /// Profile deviation of the pair along its normal, e_pinion + e_gear, m (at the profile ends
    /// for a corner pair).
    pub profile_error: f64,
    /// Geometric offset of the drive flank: the fault's displacement error (<= 0), minus the
    /// corner gap, or NO_CONTACT where nothing can be touched; 0 for a healthy path pair.
    pub offset: f64,
}

impl Pair {
    /// Whether the drive flank can touch at all.
    #[inline]
    pub fn reachable(&self) -> bool {
        self.offset != NO_CONTACT
    }

    /// Drive-flank compression at the approaches y.
    #[inline]
    pub fn drive_compression(&self, y: &[f64; MAX_DIRS]) -> f64 {
        y[self.dir as usize] + self.profile_error + self.offset
    }

    /// Back-flank compression (negative when touching): only inside the path, along the line of
    /// action; the fault is on the drive flank only, so it never opens the back.
    #[inline]
    pub fn back_compression(&self, y: &[f64; MAX_DIRS], clearance: f64) -> Option<f64> {
        (self.kind == PairKind::Path).then(|| y[NOMINAL] + self.profile_error + clearance)
    }
}

/// Forces of the pairs at given approaches.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MeshEval {
    /// Sum of pair forces along each normal (drive positive, back flank negative), N.
    pub force: [f64; MAX_DIRS],
    /// d(force_d)/d(y_d): the stiffness of the pairs touching along each normal.
    pub slope: [f64; MAX_DIRS],
    pub pairs_in_contact: u32,
    /// Which piece each pair slot is on, for Newton and event location.
    pub pieces: [Piece; MAX_PAIRS],
}

impl MeshEval {
    pub fn piece(&self, slot: usize) -> Piece {
        self.pieces[slot]
    }
    pub fn total_force(&self) -> f64 {
        self.force.iter().sum()
    }
    pub fn total_slope(&self) -> f64 {
        self.slope.iter().sum()
    }
}

#[derive(Clone, Copy, Debug)]
pub struct ContactLaw {
    pub model: ContactModel,
    /// Total clearance 2b between the flanks, m.
    pub clearance: f64,
}

impl ContactLaw {
    /// Force of one pair on its normal (drive positive), its slope and its piece.
    #[inline]
    pub fn pair_force(&self, p: &Pair, y: &[f64; MAX_DIRS]) -> (f64, f64, Piece) {
        match self.model {
            ContactModel::Unilateral => {
                if p.reachable() {
                    let c = p.drive_compression(y);
                    if c > 0.0 {
                        return (p.stiffness * c, p.stiffness, Piece::Drive);
                    }
                }
                match p.back_compression(y, self.clearance) {
                    Some(cb) if cb < 0.0 => (p.stiffness * cb, p.stiffness, Piece::Back),
                    _ => (0.0, 0.0, Piece::Open),
                }
            }
            ContactModel::Linear => {
                if p.reachable() && p.kind == PairKind::Path {
                    (p.stiffness * p.drive_compression(y), p.stiffness, Piece::Drive)
                } else {
                    (0.0, 0.0, Piece::Open)
                }
            }
        }
    }

    /// The normal a pair's force acts along on a given piece (back-flank: the line of action).
    #[inline]
    fn force_dir(p: &Pair, piece: Piece) -> usize {
        if piece == Piece::Back {
            NOMINAL
        } else {
            p.dir as usize
        }
    }

    pub fn evaluate(&self, pairs: &[Pair], y: &[f64; MAX_DIRS]) -> MeshEval {
        let mut m = MeshEval::default();
        for (i, p) in pairs.iter().enumerate() {
            let (f, k, piece) = self.pair_force(p, y);
            if piece != Piece::Open {
                let d = Self::force_dir(p, piece);
                m.force[d] += f;
                m.slope[d] += k;
                m.pairs_in_contact += 1;
            }
            m.pieces[i] = piece;
        }
        m
    }

    /// The compression whose sign change moves a pair between two pieces, for event location:
    /// the drive compression between Open and Drive, the back one between Open and Back.
    /// None where the law has no such event: the linear law never changes a pair's piece
    /// inside the path.
    pub fn switching_compression(&self, p: &Pair, y: &[f64; MAX_DIRS], from: Piece, to: Piece) -> Option<f64> {
        match self.model {
            ContactModel::Unilateral => {
                if from == to {
                    return None;
                }
                if (from == Piece::Drive) != (to == Piece::Drive) {
                    return p.reachable().then(|| p.drive_compression(y));
                }
                p.back_compression(y, self.clearance)
            }
            ContactModel::Linear => None,
        }
    }

    /// The constant part of a pair's back-flank compression (profile errors + 2b), where the law
    /// has a back flank and the pair can touch with it.
    pub fn back_offset(&self, p: &Pair) -> Option<f64> {
        match self.model {
            ContactModel::Unilateral => (p.kind == PairKind::Path).then_some(p.profile_error + self.clearance),
            ContactModel::Linear => None,
        }
    }

    /// Whether a tip corner outside the path of contact can touch under the law (docs/model.md
    /// §5.1): only where flanks can separate, so that a pair may lose contact and meet again
    /// early or late. The linear law has no contact loss to limit.
    pub fn has_corner_contact(model: ContactModel) -> bool {
        match model {
            ContactModel::Unilateral => true,
            ContactModel::Linear => false,
        }
    }
}

/// The step's linear relation between the end-of-step approaches and the departure forces:
/// `y = y_free + A P`, with P_0 = k_mean y_0 - force_0 (the mean-stiffness spring is in the modes)
/// and P_d = -force_d on the other normals. A is symmetric; only the `present` normals are solved.
#[derive(Clone, Copy, Debug, Default)]
pub struct Coupling {
    pub y_free: [f64; MAX_DIRS],
    pub a: [[f64; MAX_DIRS]; MAX_DIRS],
    pub k_mean: f64,
    pub present: [bool; MAX_DIRS],
}

/// The present normals as a short list, so the loops of the solve touch only those.
#[derive(Clone, Copy, Debug)]
struct Dirs {
    idx: [usize; MAX_DIRS],
    n: usize,
}

impl Dirs {
    fn of(present: &[bool; MAX_DIRS]) -> Self {
        let mut d = Dirs { idx: [0; MAX_DIRS], n: 0 };
        for (i, &p) in present.iter().enumerate() {
            if p {
                d.idx[d.n] = i;
                d.n += 1;
            }
        }
        d
    }
    fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.idx[..self.n].iter().copied()
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    pub y: [f64; MAX_DIRS],
    pub p: [f64; MAX_DIRS],
    pub eval: MeshEval,
}

/// The mesh force's departure from the mean-stiffness spring the modes already hold, on each
/// present normal at approaches y: P_0 = k_mean y_0 - force_0 along the line of action, and
/// P_d = -force_d on the others (docs/model.md §7). The one place it is written.
pub fn departure(k_mean: f64, present: &[bool; MAX_DIRS], y: &[f64; MAX_DIRS], ev: &MeshEval) -> [f64; MAX_DIRS] {
    let mut p = [0.0; MAX_DIRS];
    for d in 0..MAX_DIRS {
        if present[d] {
            p[d] = if d == NOMINAL { nominal_departure(k_mean, y[d], ev.force[d]) } else { -ev.force[d] };
        }
    }
    p
}

/// `departure` along the line of action alone: the scalar solve's.
#[inline]
fn nominal_departure(k_mean: f64, y0: f64, force0: f64) -> f64 {
    k_mean * y0 - force0
}

impl Coupling {
    fn departure(&self, y: &[f64; MAX_DIRS], ev: &MeshEval) -> [f64; MAX_DIRS] {
        departure(self.k_mean, &self.present, y, ev)
    }

    fn residual(&self, dirs: &Dirs, y: &[f64; MAX_DIRS], p: &[f64; MAX_DIRS]) -> [f64; MAX_DIRS] {
        let mut r = [0.0; MAX_DIRS];
        for d in dirs.iter() {
            let mut s = 0.0;
            for e in dirs.iter() {
                s += self.a[d][e] * p[e];
            }
            r[d] = y[d] - self.y_free[d] - s;
        }
        r
    }

    /// dP_d/dy_d on the current pieces.
    fn slope(&self, ev: &MeshEval, d: usize) -> f64 {
        if d == NOMINAL {
            self.k_mean - ev.slope[d]
        } else {
            -ev.slope[d]
        }
    }
}

/// Solve `J x = r` for the present normals by Gaussian elimination with partial pivoting.
fn solve_small(j: &mut [[f64; MAX_DIRS]; MAX_DIRS], r: &mut [f64; MAX_DIRS], dirs: &Dirs) -> [f64; MAX_DIRS] {
    let (idx, n) = (&dirs.idx, dirs.n);
    let mut x = [0.0; MAX_DIRS];
    if n == 1 {
        x[idx[0]] = r[idx[0]] / j[idx[0]][idx[0]];
        return x;
    }
    for c in 0..n {
        let piv = (c..n).max_by(|&x, &y| j[idx[x]][idx[c]].abs().total_cmp(&j[idx[y]][idx[c]].abs())).unwrap_or(c);
        if piv != c {
            j.swap(idx[piv], idx[c]);
            r.swap(idx[piv], idx[c]);
        }
        let d = j[idx[c]][idx[c]];
        for row in c + 1..n {
            let f = j[idx[row]][idx[c]] / d;
            for col in c..n {
                j[idx[row]][idx[col]] -= f * j[idx[c]][idx[col]];
            }
            r[idx[row]] -= f * r[idx[c]];
        }
    }
    for c in (0..n).rev() {
        let mut s = r[idx[c]];
        for col in c + 1..n {
            s -= j[idx[c]][idx[col]] * x[idx[col]];
        }
        x[idx[c]] = s / j[idx[c]][idx[c]];
    }
    x
}

/// The common case, only the line of action: scalar Newton into `out`. False if it cycles
/// (`out` untouched).
// Always: the solution is then written straight to its place, not copied out of an Option.
#[inline(always)]
fn solve_nominal(law: &ContactLaw, pairs: &[Pair], c: &Coupling, out: &mut Solution) -> bool {
    let (a, k) = (c.a[NOMINAL][NOMINAL], c.k_mean);
    let mut y = [c.y_free[NOMINAL], 0.0, 0.0, 0.0];
    let mut ev = law.evaluate(pairs, &y);
    for _ in 0..40 {
        let p = nominal_departure(k, y[0], ev.force[0]);
        let r = y[0] - c.y_free[0] - a * p;
        if r == 0.0 {
            *out = Solution { y, p: [p, 0.0, 0.0, 0.0], eval: ev };
            return true;
        }
        let mut next = y;
        next[0] = y[0] - r / (1.0 - a * (k - ev.slope[0]));
        let nev = law.evaluate(pairs, &next);
        if nev.pieces == ev.pieces {
            let p = nominal_departure(k, next[0], nev.force[0]);
            *out = Solution { y: next, p: [p, 0.0, 0.0, 0.0], eval: nev };
            return true;
        }
        y = next;
        ev = nev;
    }
    false
}

/// Solve `y = y_free + A P(y)`. P is piecewise linear, so Newton is exact once the pieces stop
/// changing.
pub fn solve(law: &ContactLaw, pairs: &[Pair], c: &Coupling) -> Solution {
    let mut s = Solution::default();
    solve_into(law, pairs, c, &mut s);
    s
}

/// `solve`, into `out` (the step's state: no copy of the solution on the way).
pub fn solve_into(law: &ContactLaw, pairs: &[Pair], c: &Coupling, out: &mut Solution) {
    let dirs = Dirs::of(&c.present);
    if dirs.n == 1 && dirs.idx[0] == NOMINAL && solve_nominal(law, pairs, c, out) {
        return;
    }
    let mut y = c.y_free;
    let mut ev = law.evaluate(pairs, &y);
    for _ in 0..40 {
        let p = c.departure(&y, &ev);
        let mut r = c.residual(&dirs, &y, &p);
        if r.iter().all(|&x| x == 0.0) {
            *out = Solution { y, p, eval: ev };
            return;
        }
        let mut j = [[0.0; MAX_DIRS]; MAX_DIRS];
        for d in dirs.iter() {
            for e in dirs.iter() {
                j[d][e] = (d == e) as u8 as f64 - c.a[d][e] * c.slope(&ev, e);
            }
        }
        let dx = solve_small(&mut j, &mut r, &dirs);
        let mut next = y;
        for d in 0..MAX_DIRS {
            next[d] -= dx[d];
        }
        let nev = law.evaluate(pairs, &next);
        if nev.pieces == ev.pieces {
            let p = c.departure(&next, &nev);
            *out = Solution { y: next, p, eval: nev };
            return;
        }
        y = next;
        ev = nev;
    }
    // Newton cycled between pieces (rare): nonlinear Gauss-Seidel, each normal's residual solved
    // by bisection with the others held. R_d grows with y_d (for the line of action whenever
    // a_00 k_mean < 1, true for any stable step), and the coupling between normals is weak.
    // In the static start with every pair open the Jacobian is singular (a_00 k_mean = 1: the
    // gear and brake turn freely until a flank touches), and Newton may have left y far beyond
    // any approach a gear makes: the search then starts again from the free approach.
    if y.iter().any(|v| !v.is_finite() || v.abs() >= 1e-2) {
        y = c.y_free;
    }
    for _ in 0..200 {
        let before = y;
        for d in (0..MAX_DIRS).filter(|&d| c.present[d]) {
            let f = |v: f64, y: &[f64; MAX_DIRS]| {
                let mut t = *y;
                t[d] = v;
                let ev = law.evaluate(pairs, &t);
                c.residual(&dirs, &t, &c.departure(&t, &ev))[d]
            };
            let (mut lo, mut hi) = (y[d] - 1e-4, y[d] + 1e-4);
            let mut grow = 1e-4;
            while f(lo, &y) > 0.0 && grow < 1.0 {
                grow *= 2.0;
                lo -= grow;
            }
            grow = 1e-4;
            while f(hi, &y) < 0.0 && grow < 1.0 {
                grow *= 2.0;
                hi += grow;
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid == lo || mid == hi {
                    break;
                }
                if f(mid, &y) > 0.0 {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            y[d] = hi;
        }
        if y == before {
            break;
        }
    }
    let ev = law.evaluate(pairs, &y);
    let p = c.departure(&y, &ev);
    *out = Solution { y, p, eval: ev };
}
