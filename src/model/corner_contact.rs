//! Contact outside the path of contact (docs/model.md §5.1): a pair just before the path start A
//! can touch with the gear's tip corner against the pinion flank, a pair just after the path end
//! E with the pinion's tip corner against the gear flank. Rigid, nominal geometry, tabulated once
//! over the pair's (virtual) pinion roll distance s outside the path.
//!
//! The gap is measured along the facing involute's normal with the parallel-curve property of
//! involutes (docs/model.md appendix A, as for the fault in `tooth_fault.rs`): the involute of the flank's family
//! through the corner Q and the flank itself are `r_b (angle difference)` apart along their common
//! normal. That normal is tangent to the flank gear's base circle, so the arm on the flank's gear is
//! its base radius; the other arm is `a cos(psi) - r_b` (the line passes between the centres).

use crate::maths;
use std::f64::consts::PI;

use super::geometry::{GearRadii, Geometry};
use super::involute::{involute_of_tangent, roll_tangent, InvolutePoint};
use super::table::UniformTableN;
use super::tooth_fault::ToothFault;

/// Gaps up to this are tabulated: past it no compression that the profile errors, the fault's
/// free flight (under 1 mm) and the backlash allow can close the corner.
pub const GAP_REACH: f64 = 1.5e-3;
/// Grid of each side's tables.
const CORNER_POINTS: usize = 2049;
/// Search step for the reach, m of pinion roll.
const REACH_STEP: f64 = 1e-6;

/// Rigid geometry of one corner at a pair position s: gap, contact angle, arms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CornerPoint {
    /// Distance from the corner to the facing flank along its normal (>= 0 outside the path), m.
    pub gap: f64,
    /// Angle of the contact normal to the pitch-circle tangent, rad (alpha at the path end).
    pub contact_angle: f64,
    pub pinion_arm: f64,
    pub gear_arm: f64,
    /// Roll distance of the touched point on the facing flank, in that gear's own roll, m.
    pub flank_roll: f64,
}

/// One side: before A (gear tip corner on the pinion flank) or after E (pinion tip corner on the
/// gear flank).
pub struct CornerSide {
    /// Pinion roll range [from, to] of pair positions tabulated (the path end is one of them).
    pub from: f64,
    pub to: f64,
    /// Per pair position: gap, sin and cos of the contact angle, pinion arm, gear arm.
    pub table: UniformTableN<5>,
    /// Pair stiffness used for the corner: k_pair at this path end ([choice], docs/model.md §5.1).
    pub stiffness: f64,
    /// For the faulty gear tooth: grid points where the cut removes the touched material.
    fault_blocked: Vec<bool>,
}

/// Columns of `CornerSide::table`.
pub const GAP: usize = 0;
pub const SIN: usize = 1;
pub const COS: usize = 2;
pub const PINION_ARM: usize = 3;
pub const GEAR_ARM: usize = 4;

impl CornerSide {
    /// Gap at pair position s, m.
    pub fn gap(&self, s: f64) -> f64 {
        self.table.eval(s)[GAP]
    }

    /// True where the faulty gear tooth has no material at the corner contact.
    #[inline]
    pub fn blocked_for_fault(&self, s: f64) -> bool {
        let n = self.fault_blocked.len();
        if n == 0 {
            return false;
        }
        let t = (s - self.from) / (self.to - self.from) * (n - 1) as f64;
        let i = (t.round().max(0.0) as usize).min(n - 1);
        self.fault_blocked[i]
    }

    /// Length of pinion roll the side reaches beyond its path end, m.
    pub fn reach(&self) -> f64 {
        self.to - self.from
    }
}

pub struct CornerContact {
    pub approach: CornerSide,
    pub recess: CornerSide,
}

/// Roll distance of the form circle: where the rack-generated involute of a gear starts (below it
/// lies the fillet, which the corner model does not touch). Standard rack, no profile shift.
pub fn form_roll(g: &GearRadii, pressure_angle: f64, module: f64, dedendum: f64, fillet: f64) -> f64 {
    let (s, _) = maths::sin_cos(pressure_angle);
    let rack_tip = (dedendum - fillet * (1.0 - s)) * module;
    (g.pitch * s - rack_tip / s).max(0.0)
}

/// Exact rigid geometry (the functions the tables sample; also used by the tests).
pub struct CornerGeometry<'a> {
    geo: &'a Geometry,
    form_pinion: f64,
    form_gear: f64,
}

impl<'a> CornerGeometry<'a> {
    pub fn new(geo: &'a Geometry, module: f64, dedendum: f64, fillet: f64) -> Self {
        let a = geo.pressure_angle;
        CornerGeometry {
            geo,
            form_pinion: form_roll(&geo.pinion, a, module, dedendum, fillet),
            form_gear: form_roll(&geo.gear, a, module, dedendum, fillet),
        }
    }

    /// Gear tip corner, world frame (pinion centre at the origin, gear centre at (a, 0)), for
    /// the pair at pinion roll s: the gear is turned to its conjugate position for s.
    pub fn gear_tip_corner(&self, s: f64) -> (f64, f64) {
        let g = &self.geo.gear;
        let t = roll_tangent(g.tip, g.base);
        let gamma = (PI - self.geo.pressure_angle) + (self.geo.line_of_action() - s) / g.base;
        let phi = gamma - involute_of_tangent(t);
        (self.geo.centre_distance + g.tip * maths::cos(phi), g.tip * maths::sin(phi))
    }

    /// Pinion tip corner, world frame, for the pair at pinion roll s.
    pub fn pinion_tip_corner(&self, s: f64) -> (f64, f64) {
        let p = &self.geo.pinion;
        let t = roll_tangent(p.tip, p.base);
        let phi = -self.geo.pressure_angle + s / p.base - involute_of_tangent(t);
        (p.tip * maths::cos(phi), p.tip * maths::sin(phi))
    }

    /// Before A: gear tip corner against the pinion flank. None where the touched point would lie
    /// below the pinion's form circle (or inside its base circle).
    pub fn approach(&self, s: f64) -> Option<CornerPoint> {
        let geo = self.geo;
        let rbp = geo.pinion.base;
        let (x, y) = self.gear_tip_corner(s);
        let q = InvolutePoint::through_unless(x, y, rbp, |r| r <= rbp)?;
        let beta0_flank = -geo.pressure_angle + s / rbp;
        let gap = q.gap_to(beta0_flank, rbp);
        let psi = q.tangent - q.origin;
        let flank_roll = rbp * q.tangent;
        if flank_roll < self.form_pinion {
            return None;
        }
        Some(CornerPoint { gap, contact_angle: psi, pinion_arm: rbp, gear_arm: geo.centre_distance * maths::cos(psi) - rbp, flank_roll })
    }

    /// After E: pinion tip corner against the gear flank.
    pub fn recess(&self, s: f64) -> Option<CornerPoint> {
        let geo = self.geo;
        let rbg = geo.gear.base;
        let (x, y) = self.pinion_tip_corner(s);
        let q = InvolutePoint::through_unless(x - geo.centre_distance, y, rbg, |r| r <= rbg)?;
        let gamma_flank = (PI - geo.pressure_angle) + (geo.line_of_action() - s) / rbg;
        // The gear flank leads the corner; the gear must fall back (gamma grow) to close the gap.
        let gap = q.gap_to(gamma_flank, rbg);
        let psi = PI - (q.origin - q.tangent);
        let flank_roll = rbg * q.tangent;
        if flank_roll < self.form_gear {
            return None;
        }
        Some(CornerPoint { gap, contact_angle: psi, pinion_arm: geo.centre_distance * maths::cos(psi) - rbg, gear_arm: rbg, flank_roll })
    }
}

impl CornerContact {
    pub fn new(geo: &Geometry, module: f64, dedendum: f64, fillet: f64, stiffness: (f64, f64), fault: Option<&ToothFault>) -> Self {
        let cg = CornerGeometry::new(geo, module, dedendum, fillet);
        let limit = geo.base_pitch;
        // Walk out from the path end until the gap exceeds the reach or the flank ends.
        let reach = |f: &dyn Fn(f64) -> Option<CornerPoint>, end: f64, dir: f64| {
            let mut d = 0.0;
            while d + REACH_STEP < limit {
                match f(end + dir * (d + REACH_STEP)) {
                    Some(c) if c.gap <= GAP_REACH => d += REACH_STEP,
                    Some(_) => {
                        d += REACH_STEP;
                        break;
                    }
                    None => break,
                }
            }
            d
        };
        let ra = reach(&|s| cg.approach(s), geo.s_start, -1.0);
        let re = reach(&|s| cg.recess(s), geo.s_end, 1.0);
        let side = |from: f64, to: f64, f: &dyn Fn(f64) -> Option<CornerPoint>, k: f64, blocked: &dyn Fn(&CornerPoint) -> bool| {
            let xs: Vec<f64> = (0..CORNER_POINTS).map(|i| from + (to - from) * i as f64 / (CORNER_POINTS - 1) as f64).collect();
            // The path end itself is exact: gap 0, angle alpha (rounding aside).
            let pts: Vec<CornerPoint> =
                xs.iter().map(|&s| f(s).or_else(|| f(s.clamp(from + REACH_STEP, to - REACH_STEP))).expect("inside the reach")).collect();
            // sin and cos are tabulated rather than the angle, so the step loop needs no sin_cos.
            let rows = pts
                .iter()
                .map(|c| [c.gap.max(0.0), maths::sin(c.contact_angle), maths::cos(c.contact_angle), c.pinion_arm, c.gear_arm])
                .collect();
            CornerSide {
                from,
                to,
                table: UniformTableN::from_values(from, to, rows),
                stiffness: k,
                fault_blocked: if fault.is_some() { pts.iter().map(blocked).collect() } else { vec![] },
            }
        };
        // Faulty gear tooth: before A its tip corner, after E its flank at the touched point,
        // may lie inside the cut; there it has no material to touch with.
        let gear_tip_cut = fault.is_some_and(|f| {
            let g = &geo.gear;
            f.cut_contains_flank_roll(g.roll_distance(g.tip))
        });
        let approach = side(geo.s_start - ra, geo.s_start, &|s| cg.approach(s), stiffness.0, &|_| gear_tip_cut);
        let recess = side(geo.s_end, geo.s_end + re, &|s| cg.recess(s), stiffness.1, &|c| {
            fault.is_some_and(|f| f.cut_contains_flank_roll(c.flank_roll))
        });
        CornerContact { approach, recess }
    }
}
