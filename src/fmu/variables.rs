//! GearDyn's variable table (docs/model.md §8): the single source of truth for value references, the
//! modelDescription.xml, the start values and the get/set mapping. Start values are taken from
//! `Parameters::set_a()` and `Inputs::default()`, so the FMU's defaults are the library's.

use crate::diagnostics::{Indicators, Sample};
use crate::model::parameters::{
    enum_from_value, enum_value, range_of, ParameterError, CONTACT_MODELS, CONTACT_MODEL_ITEMS, DEVIATION_LEVELS, DEVIATION_LEVEL_ITEMS,
    PROFILE_MODELS, PROFILE_MODEL_ITEMS,
};
use crate::model::simulation::Outputs;
use crate::model::{Inputs, Parameters, Simulation};
use fmi_layer::{ArrayLength, ArrayVariable, Capabilities, Causality, EnumType, ModelInfo, Start, Unit, VarType, Variability, Variable};

/// A parameter: its row and how it maps onto `Parameters`.
pub struct Param {
    pub name: &'static str,
    pub vr: u32,
    pub kind: ParamKind,
    pub unit: Option<&'static str>,
    pub display: Option<&'static str>,
    pub min: f64,
    pub max: f64,
    pub description: &'static str,
}

pub enum ParamKind {
    Real(fn(&Parameters) -> f64, fn(&mut Parameters, f64)),
    Integer(fn(&Parameters) -> i32, fn(&mut Parameters, i32)),
    Boolean(fn(&Parameters) -> bool, fn(&mut Parameters, bool)),
    /// An enumeration of the named type: its value, and its setting (refused if it names no item).
    Enumeration(&'static str, fn(&Parameters) -> i32, fn(&mut Parameters, i32) -> Result<(), ParameterError>),
    /// A file name (String).
    Text(fn(&Parameters) -> String, fn(&mut Parameters, String)),
}

/// An output or calculated parameter and how it is read.
pub struct Reading {
    pub name: &'static str,
    pub vr: u32,
    pub kind: ReadKind,
    pub unit: Option<&'static str>,
    pub display: Option<&'static str>,
    pub description: &'static str,
}

pub enum ReadKind {
    Real(fn(&Outputs) -> f64),
    Integer(fn(&Outputs) -> i32),
    Boolean(fn(&Outputs) -> bool),
    Calculated(fn(&Simulation) -> f64),
    CalculatedInteger(fn(&Simulation) -> i32),
    /// An indicator of the online synchronous average (docs/model.md §9).
    Sa(fn(&Indicators) -> f64),
    SaRevolutions,
    /// Fraction of the averaging window with the drive flank in contact (docs/model.md §9).
    SaContactFraction,
    /// A field of the sensor's latest sample (docs/model.md §9).
    Sensor(fn(&Sample) -> f64),
}

/// Parameters of the online synchronous average (docs/model.md §9): FMU-side, not physics.
pub const SA_SETTLE_TIME: (&str, u32, f64) = ("sa.settle_time", 90, 0.3);
pub const SA_POINTS: (&str, u32, i32) = ("sa.points_per_revolution", 91, 1024);
/// The sensor's sample rate (docs/model.md §9): the paper's 25 kHz.
pub const SENSOR_RATE: (&str, u32, f64) = ("sensor.sample_rate", 92, 25_000.0);

macro_rules! real {
    ($name:expr, $vr:expr, $unit:expr, $disp:expr, $desc:expr, |$p:ident| $field:expr) => {
        Param {
            name: $name,
            vr: $vr,
            kind: ParamKind::Real(|$p: &Parameters| $field, |$p: &mut Parameters, v: f64| $field = v),
            unit: $unit,
            display: $disp,
            min: range_of($name).min,
            max: range_of($name).max,
            description: $desc,
        }
    };
}

macro_rules! int {
    ($name:expr, $vr:expr, $desc:expr, |$p:ident| $field:expr, $ty:ty) => {
        Param {
            name: $name,
            vr: $vr,
            kind: ParamKind::Integer(|$p: &Parameters| $field as i32, |$p: &mut Parameters, v: i32| $field = v as $ty),
            unit: None,
            display: None,
            min: range_of($name).min,
            max: range_of($name).max,
            description: $desc,
        }
    };
}

/// An enumeration parameter of the named type, read and set through its table of items.
macro_rules! enumeration {
    ($name:expr, $vr:expr, $ty:expr, $table:expr, $items:expr, $desc:expr, |$p:ident| $field:expr) => {
        Param {
            name: $name,
            vr: $vr,
            kind: ParamKind::Enumeration(
                $ty,
                |$p: &Parameters| enum_value(&$table, $field),
                |$p: &mut Parameters, v: i32| {
                    $field = enum_from_value(&$table, $name, v)?;
                    Ok(())
                },
            ),
            unit: None,
            display: None,
            min: $items.iter().map(|r| r.1).min().unwrap_or(1) as f64,
            max: $items.iter().map(|r| r.1).max().unwrap_or(1) as f64,
            description: $desc,
        }
    };
}

const M: Option<&str> = Some("m");
const MM: Option<&str> = Some("mm");
const UM: Option<&str> = Some("um");

/// Every parameter of docs/model.md §8, in interface order.
pub fn parameters() -> Vec<Param> {
    vec![
        int!("pinion.teeth", 10, "number of pinion teeth (driving gear)", |p| p.pinion.teeth, u32),
        int!("gear.teeth", 11, "number of gear teeth (driven gear)", |p| p.gear.teeth, u32),
        real!("module", 12, M, MM, "normal module", |p| p.module),
        real!("face_width", 13, M, MM, "face width b", |p| p.face_width),
        real!("pressure_angle", 14, Some("rad"), Some("deg"), "pressure angle alpha", |p| p.pressure_angle),
        real!("addendum_coefficient", 15, None, None, "addendum h_a* (in modules)", |p| p.addendum_coefficient),
        real!("dedendum_coefficient", 16, None, None, "dedendum h_f* (in modules)", |p| p.dedendum_coefficient),
        real!("fillet_radius_coefficient", 17, None, None, "basic rack fillet radius rho_f* (in modules)", |p| p.fillet_radius_coefficient),
        real!("youngs_modulus", 18, Some("Pa"), Some("GPa"), "Young's modulus E of both gears", |p| p.youngs_modulus),
        real!("poisson_ratio", 19, None, None, "Poisson's ratio nu", |p| p.poisson_ratio),
        real!("pinion.bore_radius", 20, M, MM, "pinion bore radius (fillet foundation)", |p| p.pinion.bore_radius),
        real!("gear.bore_radius", 21, M, MM, "gear bore radius (fillet foundation)", |p| p.gear.bore_radius),
        real!("pinion.mass", 30, Some("kg"), None, "pinion mass", |p| p.pinion.mass),
        real!("gear.mass", 31, Some("kg"), None, "gear mass", |p| p.gear.mass),
        real!("pinion.polar_inertia", 32, Some("kg.m2"), None, "pinion polar moment of inertia", |p| p.pinion.polar_inertia),
        real!("gear.polar_inertia", 33, Some("kg.m2"), None, "gear polar moment of inertia", |p| p.gear.polar_inertia),
        real!("pinion.transverse_inertia", 34, Some("kg.m2"), None, "pinion transverse moment of inertia (tilt)", |p| p
            .pinion
            .transverse_inertia),
        real!("gear.transverse_inertia", 35, Some("kg.m2"), None, "gear transverse moment of inertia (tilt)", |p| p
            .gear
            .transverse_inertia),
        real!("brake.inertia", 36, Some("kg.m2"), None, "brake polar moment of inertia", |p| p.brake_inertia),
        real!("pinion.bearing_stiffness", 37, Some("N/m"), None, "pinion bearing stiffness, each of x, y, z", |p| p
            .pinion
            .bearing_stiffness),
        real!("gear.bearing_stiffness", 38, Some("N/m"), None, "gear bearing stiffness, each of x, y, z", |p| p.gear.bearing_stiffness),
        real!("pinion.tilt_stiffness", 39, Some("N.m/rad"), None, "pinion tilt stiffness, both axes", |p| p.pinion.tilt_stiffness),
        real!("gear.tilt_stiffness", 40, Some("N.m/rad"), None, "gear tilt stiffness, both axes", |p| p.gear.tilt_stiffness),
        real!("pinion.shaft_stiffness", 41, Some("N.m/rad"), None, "input shaft torsional stiffness, motor to pinion", |p| p
            .pinion
            .shaft_stiffness),
        real!("gear.shaft_stiffness", 42, Some("N.m/rad"), None, "output shaft torsional stiffness, gear to brake", |p| p
            .gear
            .shaft_stiffness),
        real!("damping_ratio", 43, None, None, "modal damping ratio of every mode", |p| p.damping_ratio),
        real!("mesh.half_backlash", 60, M, UM, "half the clearance between the flanks, b", |p| p.half_backlash),
        enumeration!(
            "mesh.contact_model",
            61,
            "ContactModel",
            CONTACT_MODELS,
            CONTACT_MODEL_ITEMS,
            "contact law of a tooth pair (docs/model.md §5)",
            |p| p.contact_model
        ),
        Param {
            name: "mesh.corner_contact",
            vr: 69,
            kind: ParamKind::Boolean(|p| p.corner_contact, |p, v| p.corner_contact = v),
            unit: None,
            display: None,
            min: 0.0,
            max: 1.0,
            description: "tip-corner contact outside the path of contact (unilateral law; docs/model.md §5.1)",
        },
        int!(
            "pinion.grade",
            62,
            "precision grade of the pinion: ISO 1328-1:2013 class as manufactured, DIN 3962 grade in the paper model",
            |p| p.pinion.grade,
            u32
        ),
        int!(
            "gear.grade",
            63,
            "precision grade of the gear: ISO 1328-1:2013 class as manufactured, DIN 3962 grade in the paper model",
            |p| p.gear.grade,
            u32
        ),
        enumeration!(
            "profile_model",
            71,
            "ProfileModel",
            PROFILE_MODELS,
            PROFILE_MODEL_ITEMS,
            "how the profile and pitch deviations are made (docs/model.md §3, §3.1)",
            |p| p.profile_model
        ),
        enumeration!(
            "deviation_level",
            72,
            "DeviationLevel",
            DEVIATION_LEVELS,
            DEVIATION_LEVEL_ITEMS,
            "as manufactured: where the gear's deviations lie in its grade's window (docs/model-choices.md §3.1)",
            |p| p.deviation_level
        ),
        Param {
            name: "pitch_deviations",
            vr: 73,
            kind: ParamKind::Boolean(|p| p.pitch_deviations, |p, v| p.pitch_deviations = v),
            unit: None,
            display: None,
            min: 0.0,
            max: 1.0,
            description: "as manufactured: single-pitch deviations and eccentricity on (false: teeth at their ideal positions)",
        },
        Param {
            name: "pinion.measured_file",
            vr: 74,
            kind: ParamKind::Text(|p| p.pinion.measured_file.clone(), |p, v| p.pinion.measured_file = v),
            unit: None,
            display: None,
            min: 0.0,
            max: 0.0,
            description: "measured-gear file of the pinion (docs/measured-gears.md; relative: in the FMU's resources); empty: drawn",
        },
        Param {
            name: "gear.measured_file",
            vr: 75,
            kind: ParamKind::Text(|p| p.gear.measured_file.clone(), |p, v| p.gear.measured_file = v),
            unit: None,
            display: None,
            min: 0.0,
            max: 0.0,
            description: "measured-gear file of the gear (docs/measured-gears.md; relative: in the FMU's resources); empty: drawn",
        },
        real!("pinion.profile_cycles", 64, None, None, "nominal sine cycles of the pinion profile form deviation", |p| p
            .pinion
            .profile_cycles),
        real!("gear.profile_cycles", 65, None, None, "nominal sine cycles of the gear profile form deviation", |p| p.gear.profile_cycles),
        real!("profile_scatter", 66, None, None, "coefficient of variation of the per-tooth f_Ha, f_f, n", |p| p.profile_scatter),
        int!("roughness_points", 67, "points of the per-tooth roughness along the flank", |p| p.roughness_points, u32),
        Param {
            name: "profile_errors",
            vr: 68,
            kind: ParamKind::Boolean(|p| p.profile_errors, |p, v| p.profile_errors = v),
            unit: None,
            display: None,
            min: 0.0,
            max: 1.0,
            description: "profile deviations on (false: ideal involutes)",
        },
        Param {
            name: "roughness_spline",
            vr: 70,
            kind: ParamKind::Boolean(|p| p.roughness_spline, |p, v| p.roughness_spline = v),
            unit: None,
            display: None,
            min: 0.0,
            max: 1.0,
            description: "roughness points joined by a natural cubic spline (false: straight lines, with slope jumps)",
        },
        real!("fault.diameter", 80, M, MM, "diameter d of the cylindrical cut in the driven gear (0: healthy)", |p| p.fault_diameter),
        int!("fault.tooth", 81, "faulty gear tooth (teeth numbered in the order they enter the mesh)", |p| p.fault_tooth, u32),
        real!(
            "fault.center_offset",
            82,
            M,
            MM,
            "cut centre moved along the flank from the pitch point (arc length, + toward the tip)",
            |p| p.fault_center_offset
        ),
        real!("fault.depth_ratio", 83, None, None, "depth of the cut as a fraction of d (0.5: centre on the flank)", |p| p
            .fault_depth_ratio),
        Param {
            name: "seed",
            vr: 84,
            kind: ParamKind::Integer(|p| p.seed as i32, |p, v| p.seed = v as u64),
            unit: None,
            display: None,
            min: 0.0,
            max: i32::MAX as f64,
            description: "seed of the gear pair's profile deviations (ChaCha8)",
        },
        real!("solver.step", 85, Some("s"), Some("us"), "internal fixed step of the integrator", |p| p.solver_step),
        int!(
            "solver.order",
            86,
            "order of the step between events: 3, or 2 (force linear over each step, the method of 0.1.0)",
            |p| p.solver_order,
            u32
        ),
        real!(
            "solver.event_tolerance",
            87,
            None,
            None,
            "the rest of a step just split at a pair's contact change is not split again at a change of the same pair closer to its start than this fraction of its length (0: every event found is split, up to four a step, the method up to 0.5.0)",
            |p| p.solver_event_tolerance
        ),
    ]
}

macro_rules! out {
    ($name:expr, $vr:expr, $unit:expr, $disp:expr, $desc:expr, |$o:ident| $e:expr) => {
        Reading { name: $name, vr: $vr, kind: ReadKind::Real(|$o: &Outputs| $e), unit: $unit, display: $disp, description: $desc }
    };
}

macro_rules! sa {
    ($name:expr, $vr:expr, $unit:expr, $desc:expr, |$i:ident| $e:expr) => {
        Reading { name: $name, vr: $vr, kind: ReadKind::Sa(|$i: &Indicators| $e), unit: $unit, display: None, description: $desc }
    };
}

macro_rules! calc {
    ($name:expr, $vr:expr, $unit:expr, $disp:expr, $desc:expr, |$s:ident| $e:expr) => {
        Reading { name: $name, vr: $vr, kind: ReadKind::Calculated(|$s: &Simulation| $e), unit: $unit, display: $disp, description: $desc }
    };
}

pub fn calculated() -> Vec<Reading> {
    vec![
        calc!("contact_ratio", 100, None, None, "contact ratio eps = L / p_b", |s| s.geometry().contact_ratio),
        calc!("mesh.mean_stiffness", 101, Some("N/m"), None, "mean mesh stiffness over a base pitch", |s| s.mesh_stiffness().mean),
        calc!("mesh.frequency", 102, Some("Hz"), None, "mesh frequency at the start motor speed", |s| {
            s.state().inputs.motor_speed * s.parameters().pinion.teeth as f64 / (2.0 * std::f64::consts::PI)
        }),
        calc!("pinion.f_Ha", 103, M, UM, "nominal profile slope deviation of the pinion grade", |s| s
            .profile_deviations()
            .pinion_nominal
            .f_ha),
        calc!("pinion.f_f", 104, M, UM, "nominal profile form deviation of the pinion grade", |s| s
            .profile_deviations()
            .pinion_nominal
            .f_f),
        calc!("pinion.Err", 105, M, UM, "nominal irregularity (standard deviation) of the pinion grade", |s| s
            .profile_deviations()
            .pinion_nominal
            .err),
        calc!("gear.f_Ha", 106, M, UM, "nominal profile slope deviation of the gear grade", |s| s.profile_deviations().gear_nominal.f_ha),
        calc!("gear.f_f", 107, M, UM, "nominal profile form deviation of the gear grade", |s| s.profile_deviations().gear_nominal.f_f),
        calc!("gear.Err", 108, M, UM, "nominal irregularity (standard deviation) of the gear grade", |s| s
            .profile_deviations()
            .gear_nominal
            .err),
        Reading {
            name: "pinion.inspected_grade",
            vr: 109,
            kind: ReadKind::CalculatedInteger(|s| s.inspected_grade(true).map_or(13, |q| q as i32)),
            unit: None,
            display: None,
            description: "ISO 1328-1:2013 class the pinion's inspection gives (13: beyond class 12; docs/model.md §3.1)",
        },
        Reading {
            name: "gear.inspected_grade",
            vr: 110,
            kind: ReadKind::CalculatedInteger(|s| s.inspected_grade(false).map_or(13, |q| q as i32)),
            unit: None,
            display: None,
            description: "ISO 1328-1:2013 class the gear's inspection gives (13: beyond class 12; docs/model.md §3.1)",
        },
        calc!(
            "mesh.kinematic_error",
            111,
            M,
            UM,
            "pair's unloaded transmission error at the mesh's scale (standard deviation over the hunting cycle; docs/model.md §3.1)",
            |s| s.kinematic_error()
        ),
        calc!("mesh.static_deflection", 112, M, UM, "static mesh deflection at the start brake torque: load / mean mesh stiffness", |s| s
            .static_deflection()),
    ]
}

const N: Option<&str> = Some("N");
const ACC: Option<&str> = Some("m/s2");

pub fn outputs() -> Vec<Reading> {
    vec![
        out!("pinion.bearing_force_x", 200, N, None, "spring force the pinion bearing takes, x", |o| o.pinion_bearing_force[0]),
        out!("pinion.bearing_force_y", 201, N, None, "spring force the pinion bearing takes, y", |o| o.pinion_bearing_force[1]),
        out!("pinion.bearing_force_z", 202, N, None, "spring force the pinion bearing takes, z", |o| o.pinion_bearing_force[2]),
        out!("gear.bearing_force_x", 203, N, None, "spring force the gear bearing takes, x", |o| o.gear_bearing_force[0]),
        out!("gear.bearing_force_y", 204, N, None, "spring force the gear bearing takes, y", |o| o.gear_bearing_force[1]),
        out!("gear.bearing_force_z", 205, N, None, "spring force the gear bearing takes, z", |o| o.gear_bearing_force[2]),
        out!("pinion.acceleration_x", 206, ACC, None, "pinion acceleration, x", |o| o.pinion_acceleration[0]),
        out!("pinion.acceleration_y", 207, ACC, None, "pinion acceleration, y", |o| o.pinion_acceleration[1]),
        out!("pinion.acceleration_z", 208, ACC, None, "pinion acceleration, z", |o| o.pinion_acceleration[2]),
        out!("gear.acceleration_x", 209, ACC, None, "gear acceleration, x", |o| o.gear_acceleration[0]),
        out!("gear.acceleration_y", 210, ACC, None, "gear acceleration, y", |o| o.gear_acceleration[1]),
        out!("gear.acceleration_z", 211, ACC, None, "gear acceleration, z", |o| o.gear_acceleration[2]),
        out!("vibration.acceleration_x", 212, ACC, None, "sum of both gears' accelerations, x (the sensor)", |o| o.vibration_acceleration
            [0]),
        out!("vibration.acceleration_y", 213, ACC, None, "sum of both gears' accelerations, y (the sensor)", |o| o.vibration_acceleration
            [1]),
        out!("vibration.acceleration_z", 214, ACC, None, "sum of both gears' accelerations, z (the sensor)", |o| o.vibration_acceleration
            [2]),
        out!("mesh.contact_angle", 215, Some("rad"), Some("deg"), "angle of the resultant mesh force to the pitch-circle tangent", |o| o
            .mesh_contact_angle),
        out!("mesh.force", 216, N, None, "sum of the pair forces (drive flank positive)", |o| o.mesh_force),
        out!("mesh.stiffness", 217, Some("N/m"), None, "stiffness of the pairs in contact now", |o| o.mesh_stiffness),
        out!("mesh.transmission_error", 218, M, UM, "dynamic transmission error r_bp phi_p - r_bg phi_g", |o| o.mesh_transmission_error),
        Reading {
            name: "mesh.pairs_in_contact",
            vr: 219,
            kind: ReadKind::Integer(|o| o.mesh_pairs_in_contact as i32),
            unit: None,
            display: None,
            description: "number of tooth pairs touching",
        },
        Reading {
            name: "mesh.in_contact",
            vr: 220,
            kind: ReadKind::Boolean(|o| o.mesh_in_contact),
            unit: None,
            display: None,
            description: "any tooth pair touching",
        },
        out!("fault.displacement_error", 221, M, UM, "displacement error of the faulty pair now (0 out of mesh)", |o| o
            .fault_displacement_error),
        out!(
            "fault.contact_angle",
            228,
            Some("rad"),
            Some("deg"),
            "geometric contact angle of the faulty pair (alpha out of mesh or healthy)",
            |o| o.fault_contact_angle
        ),
        out!("pinion.angle", 222, Some("rad"), Some("deg"), "accumulated pinion angle", |o| o.pinion_angle),
        out!("pinion.speed", 223, Some("rad/s"), Some("rpm"), "pinion speed", |o| o.pinion_speed),
        out!("gear.angle", 224, Some("rad"), Some("deg"), "accumulated gear angle", |o| o.gear_angle),
        out!("gear.speed", 225, Some("rad/s"), Some("rpm"), "gear speed", |o| o.gear_speed),
        out!("brake.speed", 226, Some("rad/s"), Some("rpm"), "brake speed", |o| o.brake_speed),
        out!("motor.torque", 227, Some("N.m"), None, "torque the motor delivers to the input shaft", |o| o.motor_torque),
        out!("damping.power", 229, Some("W"), None, "power dissipated by the modal damping", |o| o.damping_power),
        Reading {
            name: "sa.revolutions",
            vr: 230,
            kind: ReadKind::SaRevolutions,
            unit: None,
            display: None,
            description: "whole gear revolutions in the online synchronous average",
        },
        sa!("sa.rms", 231, ACC, "RMS of the synchronous average of vibration.acceleration_y (gear revolution)", |i| i.rms),
        sa!("sa.kurtosis", 232, None, "kurtosis of the synchronous average", |i| i.kurtosis),
        sa!("sa.crest_factor", 233, None, "crest factor of the synchronous average", |i| i.crest_factor),
        sa!("sa.fm0", 234, None, "FM0: peak-to-peak over the sum of mesh-harmonic amplitudes", |i| i.fm0),
        sa!("sa.fm4", 235, None, "FM4: kurtosis of the difference signal", |i| i.fm4),
        sa!("sa.m6a", 236, None, "M6A: sixth normalised moment of the difference signal", |i| i.m6a),
        sa!("sa.m8a", 237, None, "M8A: eighth normalised moment of the difference signal", |i| i.m8a),
        sa!("sa.energy_ratio", 238, None, "energy ratio: RMS of the difference over RMS of the regular signal", |i| i.energy_ratio),
        Reading {
            name: "sa.contact_fraction",
            vr: 239,
            kind: ReadKind::SaContactFraction,
            unit: None,
            display: None,
            description: "fraction of the averaging window with the drive flank in contact (1: never separates)",
        },
        Reading {
            name: "sensor.time",
            vr: 240,
            kind: ReadKind::Sensor(|s| s.time),
            unit: Some("s"),
            display: None,
            description: "end of the latest sensor sample's period (0 before the first)",
        },
        Reading {
            name: "sensor.angle",
            vr: 241,
            kind: ReadKind::Sensor(|s| s.angle),
            unit: Some("rad"),
            display: Some("deg"),
            description: "gear angle of the latest sensor sample: the middle of its period",
        },
        Reading {
            name: "sensor.acceleration",
            vr: 242,
            kind: ReadKind::Sensor(|s| s.value),
            unit: ACC,
            display: None,
            description: "latest sensor sample: vibration.acceleration_y averaged over its sample period (what the SA averages)",
        },
    ]
}

pub const UNITS: &[Unit] = &[
    Unit { name: "m", kg: 0, m: 1, s: 0, rad: 0, display: &[("mm", 1e3), ("um", 1e6)] },
    Unit { name: "rad", kg: 0, m: 0, s: 0, rad: 1, display: &[("deg", 57.29577951308232)] },
    Unit { name: "rad/s", kg: 0, m: 0, s: -1, rad: 1, display: &[("rpm", 9.549296585513721)] },
    Unit { name: "m/s2", kg: 0, m: 1, s: -2, rad: 0, display: &[("g", 0.10197162129779283)] },
    Unit { name: "N", kg: 1, m: 1, s: -2, rad: 0, display: &[] },
    Unit { name: "N.m", kg: 1, m: 2, s: -2, rad: 0, display: &[] },
    Unit { name: "N/m", kg: 1, m: 0, s: -2, rad: 0, display: &[("N/um", 1e-6)] },
    Unit { name: "N.m/rad", kg: 1, m: 2, s: -2, rad: -1, display: &[] },
    Unit { name: "kg", kg: 1, m: 0, s: 0, rad: 0, display: &[] },
    Unit { name: "kg.m2", kg: 1, m: 2, s: 0, rad: 0, display: &[] },
    Unit { name: "Pa", kg: 1, m: -1, s: -2, rad: 0, display: &[("GPa", 1e-9)] },
    Unit { name: "s", kg: 0, m: 0, s: 1, rad: 0, display: &[("ms", 1e3), ("us", 1e6)] },
    Unit { name: "Hz", kg: 0, m: 0, s: -1, rad: 0, display: &[] },
    Unit { name: "W", kg: 1, m: 2, s: -3, rad: 0, display: &[("kW", 1e-3)] },
];

pub static INFO: ModelInfo = ModelInfo {
    model_name: "GearDyn",
    model_identifier: "GearDyn",
    description: "Spur gear transmission with per-tooth profile deviations and a tooth-face fault (13 DOF)",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!("GearDyn ", env!("CARGO_PKG_VERSION"), " (Rust)"),
    default_experiment: (0.0, 2.0, 4e-5),
    log_categories: &[
        ("logStatusError", "errors: refused values and calls, failed steps"),
        ("logStatusWarning", "warnings"),
        ("logStatusDiscard", "status requests that are not provided"),
        ("logAll", "every call of note: instantiation, initialisation"),
    ],
    units: UNITS,
    enum_types: &[
        EnumType { name: "ContactModel", items: &CONTACT_MODEL_ITEMS },
        EnumType { name: "ProfileModel", items: &PROFILE_MODEL_ITEMS },
        EnumType { name: "DeviationLevel", items: &DEVIATION_LEVEL_ITEMS },
    ],
    capabilities: Capabilities::ALL,
    state_magic: *b"GDFMUST\0",
};

/// The table rows: inputs, parameters, calculated parameters, outputs.
pub fn rows() -> Vec<Variable> {
    let a = Parameters::set_a();
    let inputs = Inputs::default();
    let mut v = vec![
        Variable {
            name: "motor.speed",
            vr: 1,
            ty: VarType::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            start: Start::Real(inputs.motor_speed),
            unit: Some("rad/s"),
            display_unit: Some("rpm"),
            min: Some(-Inputs::MAX_MOTOR_SPEED),
            max: Some(Inputs::MAX_MOTOR_SPEED),
            description: "motor (input shaft) speed, prescribed",
        },
        Variable {
            name: "brake.torque",
            vr: 2,
            ty: VarType::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            start: Start::Real(inputs.brake_torque),
            unit: Some("N.m"),
            display_unit: None,
            min: Some(-Inputs::MAX_BRAKE_TORQUE),
            max: Some(Inputs::MAX_BRAKE_TORQUE),
            description: "brake load torque on the output shaft (positive opposes rotation)",
        },
    ];
    for p in parameters() {
        let (ty, start) = match &p.kind {
            ParamKind::Real(get, _) => (VarType::Real, Start::Real(get(&a))),
            ParamKind::Integer(get, _) => (VarType::Integer, Start::Integer(get(&a))),
            ParamKind::Boolean(get, _) => (VarType::Boolean, Start::Boolean(get(&a))),
            ParamKind::Enumeration(ty, get, _) => (VarType::Enumeration(ty), Start::Integer(get(&a))),
            // Every default file name is empty: a static start.
            ParamKind::Text(..) => (VarType::String, Start::String("")),
        };
        let bounded = !matches!(p.kind, ParamKind::Boolean(..) | ParamKind::Text(..));
        v.push(Variable {
            name: p.name,
            vr: p.vr,
            ty,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            start,
            unit: p.unit,
            display_unit: p.display,
            min: bounded.then_some(p.min),
            max: bounded.then_some(p.max),
            description: p.description,
        });
    }
    v.push(Variable {
        name: SA_SETTLE_TIME.0,
        vr: SA_SETTLE_TIME.1,
        ty: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        start: Start::Real(SA_SETTLE_TIME.2),
        unit: Some("s"),
        display_unit: None,
        min: Some(0.0),
        max: Some(1e4),
        description: "settling time before the online synchronous average starts",
    });
    v.push(Variable {
        name: SA_POINTS.0,
        vr: SA_POINTS.1,
        ty: VarType::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        start: Start::Integer(SA_POINTS.2),
        unit: None,
        display_unit: None,
        min: Some(16.0),
        max: Some(65536.0),
        description: "points per gear revolution of the online synchronous average",
    });
    v.push(Variable {
        name: SENSOR_RATE.0,
        vr: SENSOR_RATE.1,
        ty: VarType::Real,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        start: Start::Real(SENSOR_RATE.2),
        unit: Some("Hz"),
        display_unit: None,
        min: Some(0.0),
        max: Some(1e7),
        description: "sensor sample rate; each sample is the mean acceleration over its period (0: the point value at every solver step, as up to 0.3.0)",
    });
    for (r, causality) in
        calculated().into_iter().map(|r| (r, Causality::CalculatedParameter)).chain(outputs().into_iter().map(|r| (r, Causality::Output)))
    {
        let ty = match r.kind {
            ReadKind::Real(_) | ReadKind::Calculated(_) | ReadKind::Sa(_) | ReadKind::SaContactFraction | ReadKind::Sensor(_) => {
                VarType::Real
            }
            ReadKind::Integer(_) | ReadKind::CalculatedInteger(_) | ReadKind::SaRevolutions => VarType::Integer,
            ReadKind::Boolean(_) => VarType::Boolean,
        };
        let variability = match (causality, ty) {
            (Causality::CalculatedParameter, _) => Variability::Fixed,
            (_, VarType::Real) => Variability::Continuous,
            _ => Variability::Discrete,
        };
        v.push(Variable {
            name: r.name,
            vr: r.vr,
            ty,
            causality,
            variability,
            start: Start::None,
            unit: r.unit,
            display_unit: r.display,
            min: None,
            max: None,
            description: r.description,
        });
    }
    v
}

/// The arrays (FMI 3.0 only; GearDyn.fmu, FMI 2.0, has their scalars): the synchronous average,
/// which the model fills, and the vectors beside their x, y, z rows. Value references from 300.
pub const SA_WAVEFORM: usize = 0;
pub const ARRAYS: [ArrayVariable; 6] = [
    ArrayVariable {
        name: "sa.waveform",
        vr: 300,
        unit: Some("m/s2"),
        display_unit: None,
        description: "online synchronous average of the sensor over the gear revolution, at its last whole revolution, sa.points_per_revolution points from the gear angle 0 (zeros before the first)",
        length: ArrayLength::SizedBy(SA_POINTS.0),
    },
    ArrayVariable {
        name: "pinion.bearing_force",
        vr: 301,
        unit: None,
        display_unit: None,
        description: "spring force the pinion bearing takes (x, y, z)",
        length: ArrayLength::Of(&["pinion.bearing_force_x", "pinion.bearing_force_y", "pinion.bearing_force_z"]),
    },
    ArrayVariable {
        name: "gear.bearing_force",
        vr: 302,
        unit: None,
        display_unit: None,
        description: "spring force the gear bearing takes (x, y, z)",
        length: ArrayLength::Of(&["gear.bearing_force_x", "gear.bearing_force_y", "gear.bearing_force_z"]),
    },
    ArrayVariable {
        name: "pinion.acceleration",
        vr: 303,
        unit: None,
        display_unit: None,
        description: "pinion acceleration (x, y, z)",
        length: ArrayLength::Of(&["pinion.acceleration_x", "pinion.acceleration_y", "pinion.acceleration_z"]),
    },
    ArrayVariable {
        name: "gear.acceleration",
        vr: 304,
        unit: None,
        display_unit: None,
        description: "gear acceleration (x, y, z)",
        length: ArrayLength::Of(&["gear.acceleration_x", "gear.acceleration_y", "gear.acceleration_z"]),
    },
    ArrayVariable {
        name: "vibration.acceleration",
        vr: 305,
        unit: None,
        display_unit: None,
        description: "sum of both gears' accelerations (x, y, z): the sensor",
        length: ArrayLength::Of(&["vibration.acceleration_x", "vibration.acceleration_y", "vibration.acceleration_z"]),
    },
];
