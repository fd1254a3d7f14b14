//! The involute of a base circle (docs/model.md appendix A): its function, the roll tangent of a
//! radius, the point of a flank at a roll tangent, and the involute through a given point with
//! the gap to a flank of the same family. The one place these are written: the gear geometry,
//! the mesh stiffness, the corner contact and the tooth fault take them from here.

use crate::maths;

/// inv(a) = tan a - a.
pub fn involute(a: f64) -> f64 {
    maths::tan(a) - a
}

/// inv of the angle whose tangent is t, t - atan t: the involute's polar angle at roll tangent t.
pub fn involute_of_tangent(t: f64) -> f64 {
    t - maths::atan(t)
}

/// The involute's polar angle at radius r >= r_b, inv(arccos(r_b / r)).
pub fn polar_angle(r: f64, r_b: f64) -> f64 {
    involute(maths::acos(r_b / r))
}

/// Roll tangent of radius r on the base circle r_b, `sqrt((r / r_b)^2 - 1)`: the tangent of the
/// pressure angle there, the roll distance over r_b (NaN inside the base circle).
pub fn roll_tangent(r: f64, r_b: f64) -> f64 {
    (maths::powi(r / r_b, 2) - 1.0).sqrt()
}

/// The point of the involute from angle 0 of base circle r_b at roll tangent t, turned back by
/// its polar angle (the flank below the x axis, as a drive flank lies in its gear's frame).
pub fn flank_point(r_b: f64, t: f64) -> (f64, f64) {
    let r = r_b * (1.0 + t * t).sqrt();
    let g = -involute_of_tangent(t);
    (r * maths::cos(g), r * maths::sin(g))
}

/// The involute of base circle r_b (centre at the origin) through the point (x, y): the point's
/// roll tangent and the polar angle of the involute's origin on the base circle,
/// `polar(Q) + inv(arccos(r_b / |Q|))`. There is none inside the base circle: the callers reject
/// those radii.
#[derive(Clone, Copy, Debug)]
pub struct InvolutePoint {
    pub tangent: f64,
    pub origin: f64,
}

impl InvolutePoint {
    /// The involute through (x, y), or None where `reject` refuses the point's radius: the
    /// callers' own tests of the radius (inside the base circle, beyond a flank), checked before
    /// the angles are computed. A reject test, so that a NaN radius passes as it always has.
    pub fn through_unless(x: f64, y: f64, r_b: f64, reject: impl FnOnce(f64) -> bool) -> Option<Self> {
        let radius = maths::hypot(x, y);
        (!reject(radius))
            .then(|| InvolutePoint { tangent: roll_tangent(radius, r_b), origin: maths::atan2(y, x) + polar_angle(radius, r_b) })
    }

    /// The gap to the flank of the same family whose involute starts at `flank_origin`: two
    /// involutes of one base circle are r_b times their origins' difference apart along every
    /// common normal (the parallel-curve property), m.
    pub fn gap_to(&self, flank_origin: f64, r_b: f64) -> f64 {
        r_b * (self.origin - flank_origin)
    }
}
