//! One gear's drive flanks, however they came about (docs/model.md §3, §3.1): drawn by the paper's
//! model, drawn as manufactured, or read from a measured-gear file. Each tooth's deviation from
//! the ideal involute along the line of action, as a function of its normalised roll distance u
//! in [0, 1] (0 at the start of active profile, 1 at the tip), position (pitch) included.

use std::f64::consts::PI;

use super::as_manufactured::ManufacturedGear;
use super::geometry::{GearRadii, Geometry};
use super::measured_gear::MeasuredGear;
use super::profile_deviation::ToothProfile;

/// Share of the active flank over which a profile is evaluated, from the start of active profile:
/// the tip's last 5 % are left out (ISO 1328-1:2013's default evaluation range L_alpha; docs/model.md
/// §3.1).
pub const EVALUATION_RANGE: f64 = 0.95;

/// Where a gear's flanks lie: what the draw and the inspection need of the geometry.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FlankFrame {
    pub teeth: u32,
    /// Normal module and reference (pitch) diameter, m: the tolerances' arguments.
    pub module: f64,
    pub reference_diameter: f64,
    pub base_radius: f64,
    pub pressure_angle: f64,
    /// Functional flank length L (roll length from the start of active profile to the tip), m.
    pub length: f64,
    /// Roll distance at the start of active profile, m (u = 0).
    pub start_roll: f64,
    /// u at the reference circle, where pitch is measured.
    pub reference_u: f64,
    /// +1 for the driving pinion (contact moves from root to tip as it turns), -1 for the gear.
    pub sense: f64,
}

impl FlankFrame {
    fn new(r: &GearRadii, geo: &Geometry, module: f64, driving: bool) -> Self {
        let start_roll = if driving { geo.s_start } else { geo.line_of_action() - geo.s_end };
        FlankFrame {
            teeth: r.teeth,
            module,
            reference_diameter: 2.0 * r.pitch,
            base_radius: r.base,
            pressure_angle: geo.pressure_angle,
            length: geo.length,
            start_roll,
            reference_u: (r.roll_distance(r.pitch) - start_roll) / geo.length,
            sense: if driving { 1.0 } else { -1.0 },
        }
    }

    pub fn pinion(geo: &Geometry, module: f64) -> Self {
        Self::new(&geo.pinion, geo, module, true)
    }

    pub fn gear(geo: &Geometry, module: f64) -> Self {
        Self::new(&geo.gear, geo, module, false)
    }

    /// Rotation of the gear, rad (up to a constant), at which tooth k touches at u: teeth enter
    /// the mesh in the order of their index, one base pitch apart.
    pub fn rotation(&self, tooth: usize, u: f64) -> f64 {
        self.tooth_angle(tooth) + self.turn(u)
    }

    /// The part of `rotation` that is tooth k's: its angle on the gear, rad.
    pub fn tooth_angle(&self, tooth: usize) -> f64 {
        2.0 * PI * tooth as f64 / self.teeth as f64
    }

    /// The part of `rotation` that is u's: the turn from a tooth's first contact to u, rad.
    pub fn turn(&self, u: f64) -> f64 {
        let along = if self.sense > 0.0 { u } else { 1.0 - u };
        along * self.length / self.base_radius
    }

    /// Roll distance of u, m (the abscissa of a profile trace).
    pub fn roll_length(&self, u: f64) -> f64 {
        self.start_roll + u * self.length
    }

    /// u of a roll distance, m.
    pub fn u_of_roll(&self, roll: f64) -> f64 {
        (roll - self.start_roll) / self.length
    }
}

/// A gear's flanks by their origin.
#[derive(Clone, Debug, PartialEq)]
pub enum GearFlanks {
    /// docs/model.md §3: every tooth at the grade's values (the paper's model).
    Paper(Vec<ToothProfile>),
    /// docs/model.md §3.1: a gear that passes inspection as its grade.
    AsManufactured(ManufacturedGear),
    /// A gear measured on a gear measuring machine, from its file.
    Measured(MeasuredGear),
}

impl GearFlanks {
    pub fn teeth(&self) -> usize {
        match self {
            GearFlanks::Paper(t) => t.len(),
            GearFlanks::AsManufactured(g) => g.teeth.len(),
            GearFlanks::Measured(g) => g.teeth.len(),
        }
    }

    /// Deviation of tooth k at u along the line of action, m (positive: more material), its
    /// position included: what the mesh sees.
    pub fn deviation(&self, tooth: usize, u: f64) -> f64 {
        match self {
            GearFlanks::Paper(t) => t[tooth].deviation(u),
            GearFlanks::AsManufactured(g) => g.deviation(tooth, u),
            GearFlanks::Measured(g) => g.deviation(tooth, u),
        }
    }

    /// `deviation` of tooth k as a function of u: for sampling a tooth many times, with what does
    /// not depend on u computed once where the model allows it.
    pub fn deviation_of(&self, tooth: usize) -> Box<dyn Fn(f64) -> f64 + '_> {
        match self {
            GearFlanks::Paper(t) => Box::new(move |u| t[tooth].deviation(u)),
            GearFlanks::AsManufactured(g) => Box::new(g.deviation_of(tooth)),
            GearFlanks::Measured(g) => Box::new(move |u| g.deviation(tooth, u)),
        }
    }

    /// A ball probe's radial reading in each gap (None where runout is not known: the paper's
    /// model has none, a gear file may have none).
    pub fn runout_readings(&self) -> Option<Vec<f64>> {
        match self {
            GearFlanks::AsManufactured(g) => Some(g.runout_readings()),
            GearFlanks::Measured(g) => g.runout.clone(),
            GearFlanks::Paper(_) => None,
        }
    }

    /// The paper model's teeth (None for other origins).
    pub fn paper(&self) -> Option<&[ToothProfile]> {
        match self {
            GearFlanks::Paper(t) => Some(t),
            _ => None,
        }
    }
}
