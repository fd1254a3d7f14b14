//! Gear geometry (docs/model.md §1): radii, path of contact, base pitch and contact ratio.

// The involute function lives in `involute.rs`; re-exported here, where it used to be.
pub use super::involute::involute;
use super::parameters::{ParameterError, Parameters};
use crate::maths;
use std::f64::consts::PI;

/// Radii of one gear, m.
#[derive(Clone, Copy, Debug)]
pub struct GearRadii {
    pub teeth: u32,
    pub pitch: f64,
    pub base: f64,
    pub tip: f64,
    pub root: f64,
}

impl GearRadii {
    fn new(z: u32, p: &Parameters) -> Self {
        let pitch = p.module * z as f64 / 2.0;
        GearRadii {
            teeth: z,
            pitch,
            base: pitch * maths::cos(p.pressure_angle),
            tip: pitch + p.addendum_coefficient * p.module,
            root: pitch - p.dedendum_coefficient * p.module,
        }
    }

    /// Roll distance of a point at radius r: `sqrt(r^2 - r_b^2)` (paper eq. 2).
    pub fn roll_distance(&self, r: f64) -> f64 {
        (r * r - self.base * self.base).max(0.0).sqrt()
    }

    /// Half tooth angle on the base circle, `pi/(2z) + inv(alpha)` (docs/model.md appendix A).
    pub fn half_base_angle(&self, pressure_angle: f64) -> f64 {
        PI / (2.0 * self.teeth as f64) + involute(pressure_angle)
    }
}

/// Geometry of the pair. Roll distances are the pinion's unless named otherwise.
#[derive(Clone, Debug)]
pub struct Geometry {
    pub pinion: GearRadii,
    pub gear: GearRadii,
    pub pressure_angle: f64,
    pub centre_distance: f64,
    /// Start of the path of contact (gear tip), pinion roll distance.
    pub s_start: f64,
    /// End of the path of contact (pinion tip), pinion roll distance.
    pub s_end: f64,
    /// Functional flank length L = s_end - s_start (both flanks).
    pub length: f64,
    pub base_pitch: f64,
    pub contact_ratio: f64,
}

impl Geometry {
    pub fn new(p: &Parameters) -> Result<Self, ParameterError> {
        let pinion = GearRadii::new(p.pinion.teeth, p);
        let gear = GearRadii::new(p.gear.teeth, p);
        let alpha = p.pressure_angle;
        let a = p.module * (p.pinion.teeth + p.gear.teeth) as f64 / 2.0;
        let loa = a * maths::sin(alpha);
        let s_start = loa - gear.roll_distance(gear.tip);
        let s_end = pinion.roll_distance(pinion.tip);
        let base_pitch = PI * p.module * maths::cos(alpha);
        let length = s_end - s_start;
        let g = Geometry {
            pinion,
            gear,
            pressure_angle: alpha,
            centre_distance: a,
            s_start,
            s_end,
            length,
            base_pitch,
            contact_ratio: length / base_pitch,
        };
        if s_start <= 0.0 {
            let min = (5..=1000)
                .find(|&z| {
                    let mut q = p.clone();
                    q.pinion.teeth = z;
                    Geometry::raw_s_start(&q) > 0.0
                })
                .unwrap_or(1000);
            return Err(ParameterError::new(
                "pinion.teeth",
                p.pinion.teeth as f64,
                format!(">= {min} with these gear teeth, module and pressure angle"),
                format!("interference: the gear tip reaches below the pinion base circle (path start s_A = {:.3} mm <= 0)", s_start * 1e3),
            ));
        }
        if g.contact_ratio < 1.0 {
            return Err(ParameterError::new(
                "addendum_coefficient",
                p.addendum_coefficient,
                "a value giving contact ratio >= 1",
                format!("contact ratio {:.4} < 1: the mesh would lose contact every base pitch", g.contact_ratio),
            ));
        }
        if pinion.root <= 0.0 || gear.root <= 0.0 {
            return Err(ParameterError::new("dedendum_coefficient", p.dedendum_coefficient, "a root radius > 0", ""));
        }
        for (name, r, bore) in
            [("pinion.bore_radius", pinion.root, p.pinion.bore_radius), ("gear.bore_radius", gear.root, p.gear.bore_radius)]
        {
            if bore >= 0.9 * r {
                return Err(ParameterError::new(
                    name,
                    bore,
                    format!("(0, {:.6}) m: below 0.9 x root radius", 0.9 * r),
                    "the rim under the teeth must carry the fillet foundation",
                ));
            }
        }
        Ok(g)
    }

    fn raw_s_start(p: &Parameters) -> f64 {
        let gear = GearRadii::new(p.gear.teeth, p);
        let a = p.module * (p.pinion.teeth + p.gear.teeth) as f64 / 2.0;
        a * maths::sin(p.pressure_angle) - gear.roll_distance(gear.tip)
    }

    /// Length of the line of action between the base-circle tangent points, a sin(alpha).
    pub fn line_of_action(&self) -> f64 {
        self.centre_distance * maths::sin(self.pressure_angle)
    }

    /// Gear roll distance of the contact point at pinion roll distance s.
    pub fn gear_roll(&self, s: f64) -> f64 {
        self.line_of_action() - s
    }

    /// Normalised roll distance u in [0, 1] of the pinion and the gear flank at pinion roll s (docs/model.md §3).
    pub fn normalised_roll(&self, s: f64) -> (f64, f64) {
        let u = (s - self.s_start) / self.length;
        (u, 1.0 - u)
    }
}
