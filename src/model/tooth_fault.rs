//! The tooth-face fault (docs/model.md §4): a cylindrical cut through the face width of one gear tooth, and
//! from exact involute geometry its displacement error, contact angle and gear-side arm over the
//! faulty pair's passage, tabulated once.
//!
//! Frame (docs/model.md §0): pinion centre at the origin, gear centre at (a, 0), force on the gear along
//! n = (sin alpha, cos alpha). Pinion involutes of the drive-flank family have base-circle origin
//! angle `beta0(Q) = polar(Q) + inv(arccos(r_bp / |Q|))`; two of them are r_bp (beta0' - beta0)
//! apart along their common normals (docs/model.md appendix A). The pinion's flank at pinion roll s has
//! `beta0 = -alpha + s / r_bp`, so the pinion must still advance `r_bp (beta0(Q) - beta0_flank)`
//! to touch a point Q of the gear held at its conjugate position.

use super::geometry::Geometry;
use super::involute::{self, roll_tangent, InvolutePoint};
use super::parameters::{ParameterError, Parameters};
use super::table::UniformTable;
use crate::maths;
use std::f64::consts::PI;

/// Grid of the fault tables over the path of contact (about 3 um of roll distance on set A).
const FAULT_POINTS: usize = 4097;
const ARC_SAMPLES: usize = 360;

/// Fault tables over the faulty pair's pinion roll distance s in [s_start, s_end].
pub struct ToothFault {
    pub tooth: u32,
    /// Displacement error (<= 0), m. `NO_CONTACT` where no part of the flank can be reached.
    pub displacement_error: UniformTable,
    /// Contact angle of the faulty pair's force to the pitch-circle tangent, rad.
    pub contact_angle: UniformTable,
    /// Arm of the faulty pair's force about the gear centre, m.
    pub gear_arm: UniformTable,
    /// Pinion roll range in which the fault acts (error or angle differ from the healthy flank).
    pub active: (f64, f64),
    /// The cut circle in gear-fixed coordinates, and the gear base radius, for corner contact.
    centre: P2,
    radius: f64,
    gear_base: f64,
}

/// Marks a mesh position where the remaining flank is out of the pinion's reach.
pub const NO_CONTACT: f64 = -1.0;

#[derive(Clone, Copy, Debug)]
struct P2 {
    x: f64,
    y: f64,
}

impl P2 {
    fn dist(self, o: P2) -> f64 {
        maths::hypot(self.x - o.x, self.y - o.y)
    }
}

/// The notched gear flank in gear-fixed polar coordinates about the gear centre, with the angle
/// measured from the flank's involute origin (so the ideal flank is `gamma = -inv(arccos(r_bg/R))`).
struct NotchedFlank {
    /// Candidate contact points of the remaining flank: both cut edges and the arc inside the tooth.
    candidates: Vec<P2>,
    centre: P2,
    radius: f64,
    /// Arc parameter of each candidate on the cut circle (edges too), for local refinement.
    arc_param: Vec<f64>,
    /// Gear base, root and tip radii: the tooth outline that decides which arc points are material.
    radii: (f64, f64, f64),
}

/// `involute::flank_point` as a point of this file's geometry.
fn flank_point(r_b: f64, t: f64) -> P2 {
    let (x, y) = involute::flank_point(r_b, t);
    P2 { x, y }
}

impl ToothFault {
    /// None for a healthy gear (d = 0).
    pub fn new(p: &Parameters, geo: &Geometry) -> Result<Option<Self>, ParameterError> {
        let d = p.fault_diameter;
        if d == 0.0 {
            return Ok(None);
        }
        let thickness = PI * p.module / 2.0;
        if p.fault_depth_ratio * d >= thickness {
            return Err(ParameterError::new(
                "fault.diameter",
                d,
                format!("[0, {:.6}) m", thickness / p.fault_depth_ratio),
                format!("a cut {:.3} mm deep would go through the {:.3} mm thick tooth", p.fault_depth_ratio * d * 1e3, thickness * 1e3),
            ));
        }
        let g = &geo.gear;
        let rb = g.base;
        let t_lo = roll_tangent(g.root.max(rb), rb);
        let t_tip = roll_tangent(g.tip, rb);
        // Centre: the pitch point moved along the flank by an arc length (r_b t^2 / 2 is the arc).
        let t_pitch = maths::tan(geo.pressure_angle);
        let tc2 = t_pitch * t_pitch + 2.0 * p.fault_center_offset / rb;
        let arc_lo = rb * t_lo * t_lo / 2.0 - rb * t_pitch * t_pitch / 2.0;
        let arc_hi = rb * t_tip * t_tip / 2.0 - rb * t_pitch * t_pitch / 2.0;
        if tc2 <= t_lo * t_lo || tc2 >= t_tip * t_tip {
            return Err(ParameterError::new(
                "fault.center_offset",
                p.fault_center_offset,
                format!("({arc_lo:.6}, {arc_hi:.6}) m"),
                "the cut's centre must lie on the involute flank",
            ));
        }
        let tc = tc2.sqrt();
        let pc = flank_point(rb, tc);
        // Outward normal (out of the material, toward the pinion): from the tangent point to the flank point.
        let tang = P2 { x: rb * maths::cos(-tc), y: rb * maths::sin(-tc) };
        let len = pc.dist(tang);
        let n_out = P2 { x: (pc.x - tang.x) / len, y: (pc.y - tang.y) / len };
        let radius = d / 2.0;
        let lift = radius - p.fault_depth_ratio * d;
        let centre = P2 { x: pc.x + lift * n_out.x, y: pc.y + lift * n_out.y };
        let flank = NotchedFlank::new(rb, g.root, g.tip, t_lo, t_tip, tc, centre, radius);

        let (rbp, alpha) = (geo.pinion.base, geo.pressure_angle);
        let r_min = geo.pinion.root.max(rbp);
        let r_max = geo.pinion.tip;
        let a = geo.centre_distance;
        let loa = geo.line_of_action();
        let mut err = vec![0.0; FAULT_POINTS];
        let mut ang = vec![alpha; FAULT_POINTS];
        let ds = geo.length / (FAULT_POINTS - 1) as f64;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..FAULT_POINTS {
            let s = geo.s_start + ds * i as f64;
            let s_g = loa - s;
            // The conjugate point on the healthy flank; outside the cut the error is exactly 0.
            if flank_point(rb, s_g / rb).dist(centre) >= radius {
                continue;
            }
            let gamma0 = (PI - alpha) + s_g / rb;
            let beta0_flank = -alpha + s / rbp;
            let advance = |q: P2| -> Option<(f64, f64)> {
                let (c, sn) = (maths::cos(gamma0), maths::sin(gamma0));
                let x = a + c * q.x - sn * q.y;
                let y = sn * q.x + c * q.y;
                let inv = InvolutePoint::through_unless(x, y, rbp, |r| r < r_min || r > r_max)?;
                Some((inv.gap_to(beta0_flank, rbp), inv.tangent - inv.origin))
            };
            match flank.closest(&advance) {
                Some((dist, psi)) => {
                    err[i] = -dist.max(0.0);
                    ang[i] = psi;
                }
                None => err[i] = NO_CONTACT,
            }
            lo = lo.min(s - ds);
            hi = hi.max(s + ds);
        }
        let arm: Vec<f64> = ang.iter().map(|&psi| a * maths::cos(psi) - rbp).collect();
        Ok(Some(ToothFault {
            tooth: p.fault_tooth,
            displacement_error: UniformTable::from_values(geo.s_start, geo.s_end, err),
            contact_angle: UniformTable::from_values(geo.s_start, geo.s_end, ang),
            gear_arm: UniformTable::from_values(geo.s_start, geo.s_end, arm),
            active: (lo, hi),
            centre,
            radius,
            gear_base: rb,
        }))
    }

    /// True where the cut has removed the ideal gear flank at this gear roll distance.
    pub fn cut_contains_flank_roll(&self, roll: f64) -> bool {
        flank_point(self.gear_base, roll / self.gear_base).dist(self.centre) < self.radius
    }

    /// Peak of |displacement error| over the passage, m (reachable points only).
    pub fn peak_error(&self) -> f64 {
        self.displacement_error.values().iter().filter(|&&e| e != NO_CONTACT).fold(0.0, |m, &e| m.max(-e))
    }

    /// Length of pinion roll distance over which the error is non-zero, m.
    pub fn duration_roll(&self) -> f64 {
        let v = self.displacement_error.values();
        let ds = self.displacement_error.x(1) - self.displacement_error.x(0);
        v.iter().filter(|&&e| e < 0.0).count() as f64 * ds
    }

    /// Swing of the contact angle over the passage, max - min, rad (the excursion of the paper's
    /// Figure 3b: the force turns one way at the near cut edge and the other way at the far edge).
    pub fn angle_excursion(&self) -> f64 {
        let v = self.contact_angle.values();
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - v.iter().cloned().fold(f64::INFINITY, f64::min)
    }
}

impl NotchedFlank {
    #[allow(clippy::too_many_arguments)]
    fn new(rb: f64, root: f64, tip: f64, t_lo: f64, t_tip: f64, tc: f64, centre: P2, radius: f64) -> Self {
        let inside = |t: f64| flank_point(rb, t).dist(centre) < radius;
        let mut candidates = Vec::new();
        let mut arc_param = Vec::new();
        let angle_of = |q: P2| maths::atan2(q.y - centre.y, q.x - centre.x);
        // Cut edges: where the circle crosses the ideal flank, found by bisection from the centre out.
        for end in [t_lo, t_tip] {
            if inside(end) {
                continue; // the cut runs off the flank on this side; the arc takes over
            }
            let (mut a, mut b) = (tc, end);
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if inside(m) {
                    a = m
                } else {
                    b = m
                }
            }
            let q = flank_point(rb, b);
            candidates.push(q);
            arc_param.push(angle_of(q));
        }
        // The arc inside the tooth: behind the ideal flank, inside the tip circle, above the root.
        for k in 0..ARC_SAMPLES {
            let tau = -PI + 2.0 * PI * (k as f64 + 0.5) / ARC_SAMPLES as f64;
            let q = P2 { x: centre.x + radius * maths::cos(tau), y: centre.y + radius * maths::sin(tau) };
            if Self::in_tooth(rb, root, tip, q) {
                candidates.push(q);
                arc_param.push(tau);
            }
        }
        NotchedFlank { candidates, centre, radius, arc_param, radii: (rb, root, tip) }
    }

    fn in_tooth(rb: f64, root: f64, tip: f64, q: P2) -> bool {
        let r = maths::hypot(q.x, q.y);
        if r > tip || r < root {
            return false;
        }
        let gamma = maths::atan2(q.y, q.x);
        let flank_gamma = if r > rb { -involute::polar_angle(r, rb) } else { 0.0 };
        gamma < flank_gamma
    }

    /// Smallest pinion advance over the remaining flank and the contact angle there; the best
    /// sample is refined by golden-section search along the arc.
    fn closest(&self, advance: &impl Fn(P2) -> Option<(f64, f64)>) -> Option<(f64, f64)> {
        let mut best: Option<(f64, f64, usize)> = None;
        for (i, &q) in self.candidates.iter().enumerate() {
            if let Some((dist, psi)) = advance(q) {
                if best.is_none_or(|b| dist < b.0) {
                    best = Some((dist, psi, i));
                }
            }
        }
        let (mut dist, mut psi, i) = best?;
        let on_arc = |tau: f64| P2 { x: self.centre.x + self.radius * maths::cos(tau), y: self.centre.y + self.radius * maths::sin(tau) };
        // Points of the circle outside the tooth are air, not flank: they never touch.
        let (rb, root, tip) = self.radii;
        let eval = |tau: f64| {
            let q = on_arc(tau);
            if Self::in_tooth(rb, root, tip, q) {
                advance(q)
            } else {
                None
            }
        };
        let h = 2.0 * PI / ARC_SAMPLES as f64;
        let (mut a, mut b) = (self.arc_param[i] - h, self.arc_param[i] + h);
        let gr = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..40 {
            let (x1, x2) = (b - gr * (b - a), a + gr * (b - a));
            let (f1, f2) = (eval(x1).map_or(f64::INFINITY, |v| v.0), eval(x2).map_or(f64::INFINITY, |v| v.0));
            if f1 < f2 {
                b = x2
            } else {
                a = x1
            }
        }
        let tau = 0.5 * (a + b);
        if let Some((d2, p2)) = eval(tau) {
            if d2 < dist {
                dist = d2;
                psi = p2;
            }
        }
        Some((dist, psi))
    }
}
