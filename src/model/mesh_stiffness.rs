//! Tooth-pair stiffness by the potential energy method (docs/model.md §2, docs/model.md appendix B): bending, shear and
//! axial compression of each tooth as a non-uniform cantilever, the Sainsot–Velex–Duverger fillet
//! foundation, and Hertz contact. Tabulated once over the path of contact.

use super::geometry::{GearRadii, Geometry};
use super::involute::{polar_angle, roll_tangent};
use super::parameters::Parameters;
use super::table::{gauss_legendre, integrate, UniformTable};
use crate::maths;

/// Material and face width, the part of the parameters the compliance integrals need.
#[derive(Clone, Copy, Debug)]
pub struct Material {
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
    pub face_width: f64,
}

/// Compliances (m/N) of one tooth loaded at one point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ToothCompliance {
    pub bending: f64,
    pub shear: f64,
    pub axial: f64,
    pub fillet: f64,
}

impl ToothCompliance {
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.fillet
    }
}

/// Sainsot fillet-foundation coefficients: rows L*, M*, P*, Q*; columns A..F (docs/model.md appendix B).
const SAINSOT: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],
];

fn sainsot(row: usize, theta_f: f64, h_f: f64) -> f64 {
    let [a, b, c, d, e, f] = SAINSOT[row];
    a / (theta_f * theta_f) + b * h_f * h_f + c * h_f / theta_f + d / theta_f + e * h_f + f
}

/// One tooth of a gear, ready to give its compliance at any contact roll distance.
pub struct Tooth {
    radii: GearRadii,
    alpha2: f64,
    bore_radius: f64,
    mat: Material,
    rule: Vec<(f64, f64)>,
}

impl Tooth {
    pub fn new(radii: GearRadii, pressure_angle: f64, bore_radius: f64, mat: Material) -> Self {
        Tooth { radii, alpha2: radii.half_base_angle(pressure_angle), bore_radius, mat, rule: gauss_legendre(12) }
    }

    /// Half tooth angle at the root circle. Where the root lies inside the base circle the flank
    /// continues as a straight radial-thickness section of half-thickness r_b sin(alpha2); its
    /// angle at the root is alpha3 (docs/model.md appendix B, straight section) [choice: docs/model.md appendix B says alpha2;
    /// alpha3 is the angle of that same section at the root radius].
    fn root_half_angle(&self) -> f64 {
        let r = &self.radii;
        if r.root >= r.base {
            self.alpha2 - polar_angle(r.root, r.base)
        } else {
            maths::asin(r.base * maths::sin(self.alpha2) / r.root)
        }
    }

    /// Compliances for a contact at roll distance `s` on this tooth's flank.
    pub fn compliance(&self, s: f64) -> ToothCompliance {
        let Material { youngs_modulus: e, poisson_ratio: nu, face_width: w } = self.mat;
        let r = &self.radii;
        let a2 = self.alpha2;
        let a1 = s / r.base - a2;
        let (c1, s1) = (maths::cos(a1), maths::sin(a1));
        let upper = if r.root >= r.base { a2 - roll_tangent(r.root, r.base) } else { a2 };
        let g = |a: f64| maths::sin(a) + (a2 - a) * maths::cos(a);
        let panels = 8;
        let bending = integrate(&self.rule, panels, -a1, upper, |a| {
            let t = 1.0 + c1 * ((a2 - a) * maths::sin(a) - maths::cos(a));
            3.0 * t * t * (a2 - a) * maths::cos(a) / (2.0 * e * w * maths::powi(g(a), 3))
        });
        let shear = integrate(&self.rule, panels, -a1, upper, |a| 1.2 * (1.0 + nu) * (a2 - a) * maths::cos(a) * c1 * c1 / (e * w * g(a)));
        let axial = integrate(&self.rule, panels, -a1, upper, |a| (a2 - a) * maths::cos(a) * s1 * s1 / (2.0 * e * w * g(a)));
        let mut c = ToothCompliance { bending, shear, axial, fillet: 0.0 };
        if r.root < r.base {
            // Straight section between root and base circle, half-thickness h = r_b sin(alpha2).
            // docs/model.md appendix B writes the shear and axial terms as d1/(E L sin a2), which is not
            // dimensionless; the rectangular-section energy gives d1/(E L r_b sin a2).
            let a3 = maths::asin(r.base * maths::sin(a2) / r.root);
            let d1 = r.base * maths::cos(a2) - r.root * maths::cos(a3);
            let h = r.base * maths::sin(a2);
            let lo = 1.0 - (r.root / r.base) * c1 * maths::cos(a3);
            let hi = 1.0 - c1 * maths::cos(a2);
            c.bending += (maths::powi(lo, 3) - maths::powi(hi, 3)) / (2.0 * e * w * c1 * maths::powi(maths::sin(a2), 3));
            c.shear += 1.2 * (1.0 + nu) * c1 * c1 * d1 / (e * w * h);
            c.axial += s1 * s1 * d1 / (2.0 * e * w * h);
        }
        // Fillet foundation (Sainsot, Velex & Duverger 2004).
        let theta_f = self.root_half_angle();
        let s_f = 2.0 * r.root * theta_f;
        let h_f = r.root / self.bore_radius;
        let x_c = r.base * ((a1 + a2) * s1 + c1);
        let y_c = r.base * ((a1 + a2) * c1 - s1);
        let u_f = x_c - y_c * maths::tan(a1) - r.root * maths::cos(theta_f);
        let q = u_f / s_f;
        let (l, m, p, qq) = (sainsot(0, theta_f, h_f), sainsot(1, theta_f, h_f), sainsot(2, theta_f, h_f), sainsot(3, theta_f, h_f));
        c.fillet = c1 * c1 / (e * w) * (l * q * q + m * q + p * (1.0 + qq * maths::powi(maths::tan(a1), 2)));
        c
    }
}

/// Hertz compliance of a pair, `4 (1 - nu^2) / (pi E b)` (Yang & Lin 1987).
pub fn hertz_compliance(mat: &Material) -> f64 {
    4.0 * (1.0 - maths::powi(mat.poisson_ratio, 2)) / (std::f64::consts::PI * mat.youngs_modulus * mat.face_width)
}

/// Pair stiffness over the path of contact, with its summary figures.
pub struct MeshStiffness {
    /// k_pair(s) for pinion roll distance s in [s_start, s_end], N/m.
    pub pair: UniformTable,
    /// Mean over one base pitch of the sum over pairs in contact, N/m.
    pub mean: f64,
    /// Minimum of the mesh stiffness while one pair is in contact.
    pub single_pair_min: f64,
    /// Maximum of the mesh stiffness while two pairs are in contact.
    pub double_pair_max: f64,
}

/// Points of the pair-stiffness table over the path of contact.
const STIFFNESS_POINTS: usize = 1025;

impl MeshStiffness {
    pub fn new(p: &Parameters, geo: &Geometry) -> Self {
        let mat = Material { youngs_modulus: p.youngs_modulus, poisson_ratio: p.poisson_ratio, face_width: p.face_width };
        let pinion = Tooth::new(geo.pinion, geo.pressure_angle, p.pinion.bore_radius, mat);
        let gear = Tooth::new(geo.gear, geo.pressure_angle, p.gear.bore_radius, mat);
        let kh = hertz_compliance(&mat);
        let pair = UniformTable::from_fn(geo.s_start, geo.s_end, STIFFNESS_POINTS, |s| {
            1.0 / (kh + pinion.compliance(s).total() + gear.compliance(geo.gear_roll(s)).total())
        });
        // Mesh stiffness over one base pitch: pairs sit p_b apart along the path.
        let n = 4000;
        let (mut sum, mut single_min, mut double_max) = (0.0, f64::INFINITY, 0.0f64);
        for i in 0..n {
            let x = geo.s_start + geo.base_pitch * (i as f64 + 0.5) / n as f64;
            let mut k = 0.0;
            let mut pairs = 0;
            let mut s = x;
            while s <= geo.s_end {
                k += pair.eval(s);
                pairs += 1;
                s += geo.base_pitch;
            }
            sum += k;
            match pairs {
                1 => single_min = single_min.min(k),
                2 => double_max = double_max.max(k),
                _ => {}
            }
        }
        MeshStiffness { pair, mean: sum / n as f64, single_pair_min: single_min, double_pair_max: double_max }
    }
}

/// ISO 6336-1 method B single-pair stiffness c' and mesh stiffness c_gamma_alpha (docs/model.md appendix C), N/m
/// for the given face width; the cross-check of docs/model.md §2.
pub fn iso6336_stiffness(p: &Parameters, contact_ratio: f64) -> (f64, f64) {
    let (z1, z2) = (p.pinion.teeth as f64, p.gear.teeth as f64);
    let q = 0.04723 + 0.15551 / z1 + 0.25791 / z2; // no profile shift
    let c_th = 1.0 / q; // N/(mm um)
    let h_fp = p.dedendum_coefficient;
    let alpha_deg = p.pressure_angle.to_degrees();
    let c_b = (1.0 + 0.5 * (1.2 - h_fp)) * (1.0 - 0.02 * (20.0 - alpha_deg));
    let c1 = c_th * 0.8 * 1.0 * c_b * (p.youngs_modulus / 206e9);
    let c_gamma = c1 * (0.75 * contact_ratio + 0.25);
    // N/(mm um) x b[mm] = N/um = 1e6 N/m.
    let scale = p.face_width * 1e3 * 1e6;
    (c1 * scale, c_gamma * scale)
}
