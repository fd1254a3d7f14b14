//! The parameter set of docs/model.md §1–7 and §8, with set A as default and set B as a preset.
//! Every value is checked up front; an error names the parameter, its value and the allowed range.

use std::fmt;

pub use super::as_manufactured::{DeviationLevel, DEVIATION_LEVELS};

/// The (name, value, description) items of an enumeration table, as an enumeration type lists them.
macro_rules! enum_items {
    ($table:expr) => {{
        let mut out = [("", 0, ""); $table.len()];
        let mut i = 0;
        while i < out.len() {
            out[i] = $table[i].1;
            i += 1;
        }
        out
    }};
}

/// Contact law of a tooth pair (docs/model.md §5).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactModel {
    /// Drive-flank contact, clearance 2b, back-flank contact (the paper).
    Unilateral,
    /// `k c` for any sign of c, no backlash (the paper group's published simplification).
    Linear,
}

/// The one table of contact laws: each law with its (name, value, description). The FMU's
/// enumeration type and its decoding, the parameters and the study all read it, so a law is
/// added in one row (and one match arm of the contact law).
pub const CONTACT_MODELS: [(ContactModel, (&str, i32, &str)); 2] = [
    (
        ContactModel::Unilateral,
        (
            "unilateral",
            1,
            "drive-flank contact, clearance 2b, back-flank contact; tip corners outside the path with mesh.corner_contact (the default)",
        ),
    ),
    (ContactModel::Linear, ("linear", 2, "k c for any sign, no backlash: the paper group's published simplification (pairs can pull)")),
];

/// The (name, value, description) items of `CONTACT_MODELS`, as an enumeration type lists them.
pub const CONTACT_MODEL_ITEMS: [(&str, i32, &str); CONTACT_MODELS.len()] = enum_items!(CONTACT_MODELS);

impl ContactModel {
    /// The law's value in the FMU's enumeration.
    pub fn value(self) -> i32 {
        enum_value(&CONTACT_MODELS, self)
    }
    /// The law of an enumeration value; an unknown value is an error naming the allowed ones.
    pub fn from_value(v: i32) -> Result<Self, ParameterError> {
        enum_from_value(&CONTACT_MODELS, "mesh.contact_model", v)
    }
}

/// How the gears' profile and pitch deviations are made (docs/model.md §3, §3.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProfileModel {
    /// Gears that pass inspection as their grade: per-gear shape, per-tooth scatter, pitch and
    /// runout (§3.1, the default).
    AsManufactured,
    /// Every tooth at the grade's values with its own form phase (§3, the paper's model).
    Paper,
}

/// The one table of profile models: (model, (name, value, description)).
pub const PROFILE_MODELS: [(ProfileModel, (&str, i32, &str)); 2] = [
    (
        ProfileModel::AsManufactured,
        (
            "as_manufactured",
            1,
            "gears that pass inspection as their grade (ISO 1328-1:2013): per-gear slope and form, per-tooth scatter, pitch and runout (the default)",
        ),
    ),
    (ProfileModel::Paper, ("paper", 2, "every tooth at the grade's DIN 3962 values with its own form phase (the paper's model)")),
];

pub const PROFILE_MODEL_ITEMS: [(&str, i32, &str); PROFILE_MODELS.len()] = enum_items!(PROFILE_MODELS);
pub const DEVIATION_LEVEL_ITEMS: [(&str, i32, &str); DEVIATION_LEVELS.len()] = enum_items!(DEVIATION_LEVELS);

/// An enumeration's value from its table, or an error naming the parameter and the allowed values.
pub fn enum_from_value<T: Copy>(table: &[(T, (&str, i32, &str))], name: &str, v: i32) -> Result<T, ParameterError> {
    table.iter().find(|r| r.1 .1 == v).map(|r| r.0).ok_or_else(|| {
        let items: Vec<String> = table.iter().map(|r| format!("{} = {}", r.1 .1, r.1 .0)).collect();
        ParameterError::new(name, v as f64, items.join(", "), "unknown value")
    })
}

/// An enumeration's item name in its table.
pub fn enum_name<T: Copy + PartialEq>(table: &[(T, (&'static str, i32, &str))], x: T) -> &'static str {
    table.iter().find(|r| r.0 == x).expect("every item has a row").1 .0
}

/// An enumeration's value in its table.
pub fn enum_value<T: Copy + PartialEq>(table: &[(T, (&str, i32, &str))], x: T) -> i32 {
    table.iter().find(|r| r.0 == x).expect("every item has a row").1 .1
}

/// Parameters of one gear (pinion or gear).
#[derive(Clone, Debug, PartialEq)]
pub struct GearParameters {
    pub teeth: u32,
    /// m, bore of the gear body for the Sainsot fillet foundation.
    pub bore_radius: f64,
    /// kg
    pub mass: f64,
    /// kg m^2, about the rotation axis.
    pub polar_inertia: f64,
    /// kg m^2, about a diameter (tilt).
    pub transverse_inertia: f64,
    /// N/m, the same on x, y and z.
    pub bearing_stiffness: f64,
    /// N m/rad, on both tilts.
    pub tilt_stiffness: f64,
    /// N m/rad: pinion: motor to pinion; gear: gear to brake.
    pub shaft_stiffness: f64,
    /// Precision grade 1..12: DIN 3962 for the paper model, the ISO 1328-1:2013 class as manufactured.
    pub grade: u32,
    /// Nominal number of sine cycles of the profile form deviation over the active flank (paper model).
    pub profile_cycles: f64,
    /// A measured-gear file (docs/measured-gears.md) to use instead of a drawn gear; empty: none.
    pub measured_file: String,
}

/// Everything that defines one simulation (docs/model.md §1–7). Angles in rad, lengths in m.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    pub pinion: GearParameters,
    pub gear: GearParameters,
    pub module: f64,
    pub face_width: f64,
    pub pressure_angle: f64,
    pub addendum_coefficient: f64,
    pub dedendum_coefficient: f64,
    pub fillet_radius_coefficient: f64,
    pub youngs_modulus: f64,
    pub poisson_ratio: f64,
    pub brake_inertia: f64,
    pub damping_ratio: f64,
    pub half_backlash: f64,
    pub contact_model: ContactModel,
    /// Contact of tip corners outside the path of contact (docs/model.md §5.1); unilateral only.
    pub corner_contact: bool,
    pub profile_scatter: f64,
    pub roughness_points: u32,
    pub profile_errors: bool,
    /// How the deviations are made (docs/model.md §3, §3.1).
    pub profile_model: ProfileModel,
    /// As manufactured: where in the grade's window the gear's level lies.
    pub deviation_level: DeviationLevel,
    /// As manufactured: pitch deviations and eccentricity on (false: teeth at ideal positions).
    pub pitch_deviations: bool,
    /// Roughness points joined by a natural cubic spline (true) or straight lines (false).
    pub roughness_spline: bool,
    pub fault_diameter: f64,
    pub fault_tooth: u32,
    pub fault_center_offset: f64,
    pub fault_depth_ratio: f64,
    pub seed: u64,
    pub solver_step: f64,
    /// Order of the step between events: 3, the force a parabola through the last step's too
    /// (the default), or 2, the force linear over each step (the only method up to 0.1.0, kept
    /// so that its results can be reproduced). docs/model.md §7.
    pub solver_order: u32,
    /// The rest of a step just split at a pair's contact change is not split again at a change
    /// of the same pair closer to its start than this fraction of its length: the event counts
    /// as located (docs/model.md §7). 0 splits at every event found, up to four times a step, the
    /// method up to 0.5.0.
    pub solver_event_tolerance: f64,
}

/// Default internal step (docs/model.md §7): at order 3 the largest step tried that meets both
/// convergence criteria (the ensembles over seeds, and 0.5 % for a smooth run; tests/integration.rs).
pub const DEFAULT_SOLVER_STEP: f64 = 8e-6;

/// Default `solver_event_tolerance` (docs/model.md §7, docs/model-choices.md §7): the pair's
/// change re-found within 5 % of a split step's rest is not split again.
pub const DEFAULT_EVENT_TOLERANCE: f64 = 0.05;

/// Solid disc of the tip radius with the given polar inertia (docs/model.md §6 [choice]).
pub fn disc_mass(polar_inertia: f64, tip_radius: f64) -> f64 {
    2.0 * polar_inertia / (tip_radius * tip_radius)
}

impl Parameters {
    /// Set A of the paper (Table 1, DIN 10): the default.
    pub fn set_a() -> Self {
        let module = 2.5e-3;
        let tip = |z: u32| module * z as f64 / 2.0 + module;
        let gear = |teeth, polar, transverse, shaft, cycles| GearParameters {
            teeth,
            bore_radius: 10e-3,
            mass: disc_mass(polar, tip(teeth)),
            polar_inertia: polar,
            transverse_inertia: transverse,
            bearing_stiffness: 1.9e8,
            tilt_stiffness: 1.0e8,
            shaft_stiffness: shaft,
            grade: 10,
            profile_cycles: cycles,
            measured_file: String::new(),
        };
        Parameters {
            pinion: gear(17, 6.0e-5, 6.4e-5, 7.9e3, 2.5),
            gear: gear(49, 2.6e-3, 1.4e-3, 1.9e3, 3.5),
            module,
            face_width: 15e-3,
            pressure_angle: 20f64.to_radians(),
            addendum_coefficient: 1.0,
            dedendum_coefficient: 1.25,
            fillet_radius_coefficient: 0.38,
            youngs_modulus: 210e9,
            poisson_ratio: 0.3,
            brake_inertia: 4.5e-3,
            damping_ratio: 0.05,
            half_backlash: 50e-6,
            contact_model: ContactModel::Unilateral,
            corner_contact: true,
            profile_scatter: 0.10,
            roughness_points: 50,
            profile_errors: true,
            profile_model: ProfileModel::AsManufactured,
            deviation_level: DeviationLevel::Uniform,
            pitch_deviations: true,
            roughness_spline: true,
            fault_diameter: 0.0,
            fault_tooth: 0,
            fault_center_offset: 0.0,
            fault_depth_ratio: 0.5,
            seed: 0,
            solver_step: DEFAULT_SOLVER_STEP,
            solver_order: 3,
            solver_event_tolerance: DEFAULT_EVENT_TOLERANCE,
        }
    }

    /// Set B of the paper (Table 1, DIN 7): 17/38, m = 3 mm, masses 0.271 and 1.500 kg (docs/model.md §8).
    pub fn set_b() -> Self {
        let mut p = Self::set_a();
        p.module = 3e-3;
        p.gear.teeth = 38;
        p.pinion.polar_inertia = 1.1e-4;
        p.pinion.transverse_inertia = 9.8e-5;
        p.gear.polar_inertia = 2.7e-3;
        p.gear.transverse_inertia = 1.6e-3;
        p.pinion.mass = 0.271;
        p.gear.mass = 1.500;
        p.pinion.grade = 7;
        p.gear.grade = 7;
        p
    }

    /// Both gears at one DIN grade.
    pub fn with_grade(mut self, grade: u32) -> Self {
        self.pinion.grade = grade;
        self.gear.grade = grade;
        self
    }

    pub fn with_fault(mut self, diameter: f64) -> Self {
        self.fault_diameter = diameter;
        self
    }

    /// Profile deviations on or off (off: ideal involutes, the smooth reference).
    pub fn with_profile_errors(mut self, on: bool) -> Self {
        self.profile_errors = on;
        self
    }

    pub fn with_profile_model(mut self, model: ProfileModel) -> Self {
        self.profile_model = model;
        self
    }

    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
}

impl Default for Parameters {
    fn default() -> Self {
        Self::set_a()
    }
}

/// A parameter outside its allowed range, or a combination that makes no gear pair.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterError {
    /// Interface name of the parameter (docs/model.md §8), e.g. `pinion.teeth`.
    pub name: String,
    /// The value as the message shows it.
    pub value: String,
    /// Human-readable allowed range, e.g. `[1, 12]` or `>= 18 (no interference)`.
    pub allowed: String,
    /// Why, where the range alone does not say it.
    pub reason: String,
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {} is out of range: allowed {}", self.name, self.value, self.allowed)?;
        if !self.reason.is_empty() {
            write!(f, " ({})", self.reason)?;
        }
        Ok(())
    }
}

impl std::error::Error for ParameterError {}

impl ParameterError {
    pub fn new(name: &str, value: f64, allowed: impl Into<String>, reason: impl Into<String>) -> Self {
        ParameterError { name: name.into(), value: value.to_string(), allowed: allowed.into(), reason: reason.into() }
    }

    /// A refused text value (a file name), quoted in the message.
    pub fn text(name: &str, value: &str, allowed: impl Into<String>, reason: impl Into<String>) -> Self {
        ParameterError { name: name.into(), value: format!("{value:?}"), allowed: allowed.into(), reason: reason.into() }
    }
}

/// The allowed range of a scalar parameter, both ends included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

/// The allowed range of each scalar parameter, by its interface name (docs/model.md §8): the one
/// place a range is written. `check_ranges` refuses a value outside it when a simulation is
/// built, and the FMU's variable table declares it (modelDescription.xml's min and max) and
/// refuses it when it is set. Where the physics needs a strict bound (a mass, a module, a damping
/// ratio above 0, a Poisson ratio below 1/2), the range stops at a small admissible value short of
/// it. Ranges that depend on other parameters are checked beside them in `check_ranges`.
pub fn range(name: &str) -> Option<Range> {
    let r = |min: f64, max: f64| Some(Range { min, max });
    // The per-gear parameters: the same range for "pinion.<name>" and "gear.<name>".
    let gear = name.strip_prefix("pinion.").or_else(|| name.strip_prefix("gear."));
    if let Some(g) = gear {
        return match g {
            "teeth" => r(5.0, 1000.0),
            "bore_radius" => r(1e-4, 10.0),
            "mass" => r(1e-6, 1e5),
            "polar_inertia" | "transverse_inertia" => r(1e-12, 1e4),
            "bearing_stiffness" | "tilt_stiffness" => r(1.0, 1e12),
            "shaft_stiffness" => r(1e-3, 1e12),
            "grade" => r(1.0, 12.0),
            "profile_cycles" => r(0.0, 50.0),
            _ => None,
        };
    }
    match name {
        "module" => r(1e-4, 0.1),
        "face_width" => r(1e-4, 1.0),
        "pressure_angle" => r(10f64.to_radians(), 35f64.to_radians()),
        "addendum_coefficient" => r(0.5, 1.5),
        "dedendum_coefficient" => r(0.8, 2.0),
        "fillet_radius_coefficient" => r(0.0, 0.5),
        "youngs_modulus" => r(1e9, 1e12),
        "poisson_ratio" => r(0.0, 0.49),
        "brake.inertia" => r(1e-12, 1e4),
        "damping_ratio" => r(1e-4, 0.99),
        "mesh.half_backlash" => r(0.0, 1e-3),
        // Uniform within nominal x (1 +/- sqrt(3) cv) stays positive only for cv < 1/sqrt(3).
        "profile_scatter" => r(0.0, 0.5),
        "roughness_points" => r(2.0, 10000.0),
        "fault.diameter" => r(0.0, 0.1),
        // At most gear.teeth - 1 too (check_ranges).
        "fault.tooth" => r(0.0, 999.0),
        "fault.center_offset" => r(-0.1, 0.1),
        // 0 would leave the cut outside the flank, 1 would sink the circle until it only touches it.
        "fault.depth_ratio" => r(0.01, 0.99),
        "solver.step" => r(1e-9, 1e-3),
        "solver.order" => r(2.0, 3.0),
        "solver.event_tolerance" => r(0.0, 0.5),
        _ => None,
    }
}

/// The range of a parameter that has one: a name without is a programming error, which the
/// tests meet first (every check and every row of the FMU's table asks).
pub fn range_of(name: &str) -> Range {
    range(name).unwrap_or_else(|| panic!("{name} has a range in parameters::range"))
}

/// `v` inside the range of the parameter `name` (`range`).
fn check(name: &str, v: f64) -> Result<(), ParameterError> {
    let Range { min, max } = range_of(name);
    if v.is_finite() && v >= min && v <= max {
        Ok(())
    } else {
        Err(ParameterError::new(name, v, format!("[{min}, {max}]"), ""))
    }
}

/// Allowed ranges of the scalar parameters (`range`), and the limits between them. Geometry-dependent
/// limits (interference, contact ratio, bore, fault size) are checked where the geometry is known:
/// `Geometry::new` and `ToothFault::new`.
pub fn check_ranges(p: &Parameters) -> Result<(), ParameterError> {
    for (prefix, g) in [("pinion", &p.pinion), ("gear", &p.gear)] {
        let n = |s: &str| format!("{prefix}.{s}");
        check(&n("teeth"), g.teeth as f64)?;
        check(&n("bore_radius"), g.bore_radius)?;
        check(&n("mass"), g.mass)?;
        check(&n("polar_inertia"), g.polar_inertia)?;
        check(&n("transverse_inertia"), g.transverse_inertia)?;
        check(&n("bearing_stiffness"), g.bearing_stiffness)?;
        check(&n("tilt_stiffness"), g.tilt_stiffness)?;
        check(&n("shaft_stiffness"), g.shaft_stiffness)?;
        check(&n("grade"), g.grade as f64)?;
        if g.measured_file.contains('\0') {
            return Err(ParameterError::text(&n("measured_file"), &g.measured_file, "a file name", "it holds a NUL character"));
        }
        check(&n("profile_cycles"), g.profile_cycles)?;
    }
    check("module", p.module)?;
    check("face_width", p.face_width)?;
    check("pressure_angle", p.pressure_angle)?;
    check("addendum_coefficient", p.addendum_coefficient)?;
    check("dedendum_coefficient", p.dedendum_coefficient)?;
    if p.dedendum_coefficient <= p.addendum_coefficient {
        return Err(ParameterError::new(
            "dedendum_coefficient",
            p.dedendum_coefficient,
            format!("> addendum_coefficient = {}", p.addendum_coefficient),
            "the mating tip needs a root clearance",
        ));
    }
    check("fillet_radius_coefficient", p.fillet_radius_coefficient)?;
    check("youngs_modulus", p.youngs_modulus)?;
    check("poisson_ratio", p.poisson_ratio)?;
    check("brake.inertia", p.brake_inertia)?;
    check("damping_ratio", p.damping_ratio)?;
    check("mesh.half_backlash", p.half_backlash)?;
    check("profile_scatter", p.profile_scatter)?;
    check("roughness_points", p.roughness_points as f64)?;
    check("fault.depth_ratio", p.fault_depth_ratio)?;
    check("fault.diameter", p.fault_diameter)?;
    check("fault.center_offset", p.fault_center_offset)?;
    // The gear's own last tooth first: the tighter bound, and the message that helps.
    if p.fault_tooth >= p.gear.teeth {
        return Err(ParameterError::new(
            "fault.tooth",
            p.fault_tooth as f64,
            format!("[0, {}]", p.gear.teeth as i64 - 1),
            "at most gear.teeth - 1",
        ));
    }
    check("fault.tooth", p.fault_tooth as f64)?;
    check("solver.step", p.solver_step)?;
    check("solver.order", p.solver_order as f64)?;
    check("solver.event_tolerance", p.solver_event_tolerance)?;
    Ok(())
}
