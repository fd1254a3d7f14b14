//! Gears as manufactured (docs/model.md §3.1, docs/model-choices.md §3.1): deviations that pass
//! their grade's inspection.
//!
//! A gear's flanks come from one tool and one set-up, so the slope and a low-order form are common
//! to its teeth, with a per-tooth scatter; the roughness is §3's. Its teeth sit at their pitch
//! positions with a single-pitch scatter and a once-per-revolution eccentricity. Every amplitude
//! is drawn as a uniform fraction of its ISO 1328-1:2013 tolerance; then the whole gear is scaled
//! by one level lambda so that its inspection classifies it as exactly its grade: each element
//! within grade Q's tolerance, at least one beyond grade Q-1's. Inspection values are homogeneous
//! of degree one in the deviations, so the window of lambda is known exactly from one inspection.
//!
//! Draw order per gear (pinion, then gear; after the seed's stream is created): slope sign, slope
//! amplitude, form amplitude, the two form weights, eccentricity, its phase, the pitch scatter
//! amplitude, the level; then per tooth its slope scatter, form scatter, position scatter and its
//! `roughness_points` roughness values.

use crate::maths;
use std::f64::consts::PI;

use super::gear_flanks::{FlankFrame, EVALUATION_RANGE};
use super::inspection::{self, GearInspection, Sampler};
use super::profile_deviation::{spline_at, spline_interval, NaturalSpline, SplinePiece, UniformStream};
use super::tolerances::FlankTolerances;

/// Where inside its grade's window a gear's deviations lie (docs/model-choices.md §3.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeviationLevel {
    /// The level uniform between the limits of grades Q-1 and Q (the default).
    Uniform,
    /// At grade Q's limit: the worst gear that still passes, the sensitivity case.
    Top,
}

/// The one table of deviation levels: (level, (name, value, description)), as the FMU's
/// enumeration lists them.
pub const DEVIATION_LEVELS: [(DeviationLevel, (&str, i32, &str)); 2] = [
    (DeviationLevel::Uniform, ("uniform", 1, "the gear's level uniform between the limits of grades Q-1 and Q (the default)")),
    (DeviationLevel::Top, ("top", 2, "the gear at the limit of its grade: its worst element at its tolerance")),
];

/// What the draw of one gear needs besides its frame.
#[derive(Clone, Copy, Debug)]
pub struct DrawSettings {
    pub grade: u32,
    /// Standard deviation of the roughness (docs/model.md §3's Err of the grade), m.
    pub roughness: f64,
    /// Per-tooth scatter of slope and form as a coefficient of variation of their tolerances.
    pub scatter: f64,
    pub roughness_points: usize,
    pub spline: bool,
    /// Pitch deviations and eccentricity on (false: the teeth at their ideal positions).
    pub pitch: bool,
    pub level: DeviationLevel,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ManufacturedTooth {
    /// Slope over the evaluation range and form amplitude of this tooth, before the level, m.
    pub slope: f64,
    pub form: f64,
    /// Tangential position deviation at the reference circle from the pitch scatter, before the level, m.
    pub position: f64,
    /// Unit-standard-deviation roughness at equally spaced u, and its spline's curvature.
    pub roughness: Vec<f64>,
    pub curvature: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ManufacturedGear {
    pub frame: FlankFrame,
    pub grade: u32,
    /// The level lambda every deviation is scaled by.
    pub level: f64,
    /// Legendre weights of the common form (P2, P3 over the evaluation range) and the factor that
    /// gives that shape a form deviation of 1.
    pub form_weights: [f64; 2],
    pub form_norm: f64,
    /// Eccentricity of the teeth against the axis, before the level, m, and its phase, rad.
    pub eccentricity: f64,
    pub eccentricity_phase: f64,
    pub roughness: f64,
    pub teeth: Vec<ManufacturedTooth>,
    /// The draw's inspection of the gear at level 1, which set the level's window: of the gear as
    /// `draw` made it (private, so that nothing but `draw` sets it).
    unit_inspection: GearInspection,
}

/// P2 and P3 of x in [-1, 1] over the evaluation range.
fn legendre(u: f64) -> (f64, f64) {
    let x = 2.0 * u / EVALUATION_RANGE - 1.0;
    (0.5 * (3.0 * x * x - 1.0), 0.5 * (5.0 * x * x * x - 3.0 * x))
}

impl ManufacturedGear {
    pub fn draw(frame: FlankFrame, s: &DrawSettings, rng: &mut UniformStream) -> Self {
        let tol = FlankTolerances::iso1328(s.grade, frame.module, frame.reference_diameter);
        let below = FlankTolerances::iso1328(s.grade - 1, frame.module, frame.reference_diameter);
        let sign = if rng.uniform() < 0.5 { 1.0 } else { -1.0 };
        let slope = sign * rng.uniform() * tol.profile_slope;
        let form = rng.uniform() * tol.profile_form;
        let form_weights = [2.0 * rng.uniform() - 1.0, 2.0 * rng.uniform() - 1.0];
        let mut eccentricity = rng.uniform() * tol.runout / 2.0;
        let eccentricity_phase = 2.0 * PI * rng.uniform();
        let mut scatter = rng.uniform() * tol.single_pitch / 2.0;
        let level_draw = rng.uniform();
        if !s.pitch {
            eccentricity = 0.0;
            scatter = 0.0;
        }
        let spread = 3f64.sqrt() * s.scatter;
        let spline = NaturalSpline::new(s.roughness_points);
        let teeth = (0..frame.teeth)
            .map(|_| {
                let slope = slope + spread * tol.profile_slope * (2.0 * rng.uniform() - 1.0);
                let form = form + spread * tol.profile_form * (2.0 * rng.uniform() - 1.0);
                let position = scatter * (2.0 * rng.uniform() - 1.0);
                let roughness: Vec<f64> = (0..s.roughness_points).map(|_| 3f64.sqrt() * (2.0 * rng.uniform() - 1.0)).collect();
                let curvature = if s.spline { spline.curvature(&roughness) } else { vec![] };
                ManufacturedTooth { slope, form, position, roughness, curvature }
            })
            .collect();
        let mut gear = ManufacturedGear {
            frame,
            grade: s.grade,
            level: 1.0,
            form_weights,
            form_norm: 1.0,
            eccentricity,
            eccentricity_phase,
            roughness: s.roughness,
            teeth,
            // Set below, from this gear's own deviations.
            unit_inspection: GearInspection::default(),
        };
        // The common form's shape scaled to a form deviation of 1 (the weights are never both 0
        // but with probability 0; then the form is absent).
        let shape = inspection::profile_form(|u| gear.shape(u));
        gear.form_norm = if shape > 0.0 { 1.0 / shape } else { 0.0 };
        // Inspection at level 1 gives the window of the level exactly (homogeneous of degree one).
        let unit = gear.inspection();
        let (lo, hi) = level_window(&unit, &tol, &below);
        gear.level = match s.level {
            DeviationLevel::Uniform => lo + (hi - lo) * (1.0 - level_draw),
            DeviationLevel::Top => hi,
        };
        gear.unit_inspection = unit;
        gear
    }

    /// The draw's inspection of the gear at level 1.
    pub fn unit_inspection(&self) -> &GearInspection {
        &self.unit_inspection
    }

    /// The class `inspection().class(..)` gives, from the draw's inspection scaled by the level
    /// instead of a second inspection at every build (docs/model.md §3.1 says why the two agree:
    /// `level_window`'s margin is far wider than the rounding). After a change to the gear's
    /// public fields, use `inspection()`.
    pub fn inspected_class(&self) -> Option<u32> {
        self.unit_inspection.scaled(self.level).class(&self.frame)
    }

    /// Eccentricity's displacement of tooth k's flank at u along the line of action, before the level.
    fn eccentric(&self, tooth: usize, u: f64) -> f64 {
        eccentric_at(self.eccentric_weights(tooth), maths::sin_cos(self.frame.turn(u)))
    }

    /// The eccentricity times (sin, cos) of tooth k's seat: its angle on the gear plus the
    /// eccentricity's phase.
    fn eccentric_weights(&self, tooth: usize) -> (f64, f64) {
        let (sin, cos) = maths::sin_cos(self.frame.tooth_angle(tooth) + self.eccentricity_phase);
        (self.eccentricity * sin, self.eccentricity * cos)
    }

    /// The number of roughness points of the gear's first tooth: the abscissae's spline
    /// intervals are found among them.
    fn roughness_points(&self) -> usize {
        self.teeth.first().map_or(2, |t| t.roughness.len())
    }

    /// The common form's shape at u.
    fn shape(&self, u: f64) -> f64 {
        let (p2, p3) = legendre(u);
        self.form_weights[0] * p2 + self.form_weights[1] * p3
    }

    /// What the deviation at u needs that is the same for every tooth: u less the reference
    /// circle's u, the common form's shape there less at the reference circle (`shape0`, the
    /// shape there), the spline interval among `roughness_points` and the fraction of it, and
    /// (sin, cos) of the turn from a tooth's first contact.
    #[inline]
    fn at_u(&self, u: f64, shape0: f64) -> (f64, f64, (usize, f64), (f64, f64)) {
        let u0 = self.frame.reference_u;
        (u - u0, self.shape(u) - shape0, spline_interval(self.roughness_points(), u), maths::sin_cos(self.frame.turn(u)))
    }

    /// `at_u` of every u, in columns.
    fn abscissae(&self, u: &[f64]) -> Abscissae {
        let mut a = Abscissae { points: self.roughness_points(), ..Abscissae::default() };
        let shape0 = self.shape(self.frame.reference_u);
        for (n, &u) in u.iter().enumerate() {
            let (arm, shape, (i, f), (sin, cos)) = self.at_u(u, shape0);
            match a.runs.last_mut() {
                Some(run) if run.0 == i => run.2 = n + 1,
                _ => a.runs.push((i, n, n + 1)),
            }
            a.u.push(u);
            a.arm.push(arm);
            a.shape.push(shape);
            a.f.push(f);
            a.sin.push(sin);
            a.cos.push(cos);
        }
        a
    }

    /// Tooth k's terms that do not depend on u; with its position for the deviation, without
    /// for the profile trace.
    fn terms(&self, tooth: usize, position: bool) -> ToothTerms {
        let t = &self.teeth[tooth];
        let u0 = self.frame.reference_u;
        ToothTerms {
            tooth,
            slope: t.slope / EVALUATION_RANGE,
            form: t.form * self.form_norm,
            eccentric: self.eccentric_weights(tooth),
            rough0: spline_at(&t.roughness, &t.curvature, u0),
            ecc0: self.eccentric(tooth, u0),
            // The profile trace's position is -0.0, which leaves every sum as it is (+0.0 would
            // turn a -0.0 profile into +0.0).
            position: if position { maths::cos(self.frame.pressure_angle) * self.cumulative_pitch(tooth) } else { -0.0 },
        }
    }

    /// The one formula of a tooth's deviation (docs/model.md §3.1): slope, common form, roughness
    /// and eccentricity, each relative to the reference circle (so exactly zero there: the
    /// same operations on the same numbers at u0), times the level; then the position. The
    /// tooth's spline piece at u and `at_u`'s parts given.
    #[inline(always)]
    fn value(&self, k: &ToothTerms, piece: &SplinePiece, arm: f64, shape: f64, f: f64, turn: (f64, f64)) -> f64 {
        let slope = k.slope * arm;
        let form = k.form * shape;
        let rough = self.roughness * (piece.at(f) - k.rough0);
        let ecc = eccentric_at(k.eccentric, turn) - k.ecc0;
        let profile = self.level * (slope + form + rough + ecc);
        profile + k.position
    }

    /// `value` at one u.
    fn value_at(&self, k: &ToothTerms, u: f64) -> f64 {
        let t = &self.teeth[k.tooth];
        let (arm, shape, (i, f), turn) = self.at_u(u, self.shape(self.frame.reference_u));
        // A tooth whose roughness was given other points than the first tooth's (the fields are
        // public) finds u among its own.
        let (i, f) = if t.roughness.len() == self.roughness_points() { (i, f) } else { spline_interval(t.roughness.len(), u) };
        self.value(k, &SplinePiece::of(&t.roughness, &t.curvature, i), arm, shape, f, turn)
    }

    /// `value` of tooth k at every abscissa, into `out`: one spline piece per interval, and a
    /// loop over the columns the compiler can put in vector lanes (each lane's operations are
    /// the scalar ones: the same bits as `value_at`).
    fn values_into(&self, k: &ToothTerms, a: &Abscissae, out: &mut [f64]) {
        let t = &self.teeth[k.tooth];
        if t.roughness.len() != a.points {
            for (o, &u) in out.iter_mut().zip(&a.u) {
                *o = self.value_at(k, u);
            }
            return;
        }
        for &(i, start, end) in &a.runs {
            let piece = SplinePiece::of(&t.roughness, &t.curvature, i);
            let r = start..end;
            let columns =
                a.arm[r.clone()].iter().zip(&a.shape[r.clone()]).zip(&a.f[r.clone()]).zip(a.sin[r.clone()].iter().zip(&a.cos[r.clone()]));
            for (o, (((&arm, &shape), &f), (&sin, &cos))) in out[r].iter_mut().zip(columns) {
                *o = self.value(k, &piece, arm, shape, f, (sin, cos));
            }
        }
    }

    /// The profile trace of tooth k at u: its deviation relative to its position at the reference
    /// circle (zero there), m. What a profile measurement records.
    pub fn profile(&self, tooth: usize, u: f64) -> f64 {
        self.profile_of(tooth)(u)
    }

    /// `profile` of tooth k as a function of u, with its terms at the reference circle computed
    /// once.
    pub fn profile_of(&self, tooth: usize) -> impl Fn(f64) -> f64 + '_ {
        let k = self.terms(tooth, false);
        move |u| self.value_at(&k, u)
    }

    /// Cumulative pitch deviation of tooth k: its flank's position at the reference circle,
    /// tangential, m.
    pub fn cumulative_pitch(&self, tooth: usize) -> f64 {
        let ecc = self.eccentric(tooth, self.frame.reference_u) / maths::cos(self.frame.pressure_angle);
        self.level * (self.teeth[tooth].position + ecc)
    }

    /// Deviation along the line of action: the profile trace plus the position, m.
    pub fn deviation(&self, tooth: usize, u: f64) -> f64 {
        self.deviation_of(tooth)(u)
    }

    /// `deviation` of tooth k as a function of u, its terms computed once (`sample` gives many
    /// teeth at the same u faster, the same values).
    pub fn deviation_of(&self, tooth: usize) -> impl Fn(f64) -> f64 + '_ {
        let k = self.terms(tooth, true);
        move |u| self.value_at(&k, u)
    }

    /// Every tooth's `deviation` at each of `u`: the parts common to the teeth once per u, each
    /// tooth's own once per tooth (the tables' nodes and the inspection's traces).
    pub fn sample(&self, u: &[f64]) -> Vec<Vec<f64>> {
        Deviations::of(self).sample(u)
    }

    /// Radial position of a ball probe in each gap (gap k between teeth k and k+1), m: the
    /// eccentricity's radial part, and the gap's width change from the position scatter (each
    /// tooth moved as a whole; a wider gap lets the ball sink by the change over 2 tan(alpha)).
    /// The signs of both terms are a convention, the same for pinion and gear: with the phase
    /// uniform and the scatter symmetric, flipping either leaves the distribution of F_r as it is.
    pub fn runout_readings(&self) -> Vec<f64> {
        let f = &self.frame;
        let z = self.teeth.len();
        let alpha = f.pressure_angle;
        (0..z)
            .map(|k| {
                let next = &self.teeth[(k + 1) % z];
                let theta = f.rotation(k, f.reference_u) + PI / z as f64;
                let radial = self.eccentricity * maths::cos(theta + self.eccentricity_phase - alpha);
                self.level * (radial - (next.position - self.teeth[k].position) / (2.0 * maths::tan(alpha)))
            })
            .collect()
    }

    /// The gear's inspection, as a measuring machine and a runout tester report it.
    pub fn inspection(&self) -> GearInspection {
        inspection::inspect_sampled(&self.frame, &Deviations::of(self), Some(&self.runout_readings()))
    }
}

/// `at_u` of a set of u in columns, for every tooth of a gear, and the runs of consecutive u in
/// one spline interval: (interval, first, one past the last).
#[derive(Default)]
struct Abscissae {
    points: usize,
    u: Vec<f64>,
    arm: Vec<f64>,
    shape: Vec<f64>,
    f: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    runs: Vec<(usize, usize, usize)>,
}

/// What a tooth's deviation needs of the tooth alone.
#[derive(Clone, Copy, Debug)]
struct ToothTerms {
    tooth: usize,
    /// Its slope per u, and its form amplitude times the shape's norm.
    slope: f64,
    form: f64,
    /// `eccentric_weights` of the tooth.
    eccentric: (f64, f64),
    /// Its roughness and eccentricity terms at the reference circle.
    rough0: f64,
    ecc0: f64,
    /// Its position along the line of action (-0.0: the profile trace alone).
    position: f64,
}

/// A gear's deviations with every tooth's terms computed once, as the inspection samples them.
struct Deviations<'a> {
    gear: &'a ManufacturedGear,
    teeth: Vec<ToothTerms>,
}

impl<'a> Deviations<'a> {
    fn of(gear: &'a ManufacturedGear) -> Self {
        Deviations { gear, teeth: (0..gear.teeth.len()).map(|k| gear.terms(k, true)).collect() }
    }
}

impl Sampler for Deviations<'_> {
    fn teeth(&self) -> usize {
        self.teeth.len()
    }
    fn deviation(&self, tooth: usize, u: f64) -> f64 {
        self.gear.value_at(&self.teeth[tooth], u)
    }
    fn sample_each(&self, u: &[f64], each: &mut dyn FnMut(usize, &[f64])) {
        let a = self.gear.abscissae(u);
        let mut row = vec![0.0; u.len()];
        for (tooth, k) in self.teeth.iter().enumerate() {
            self.gear.values_into(k, &a, &mut row);
            each(tooth, &row);
        }
    }
}

/// The eccentricity's displacement of a tooth turned from its first contact by the angle whose
/// (sin, cos) is `turn`: `weights` (`eccentric_weights`) are the amplitude times (sin, cos) of
/// the tooth's seat, so this is the amplitude times sin(seat + turn) by angle addition. A table
/// of every tooth then takes a sine and a cosine per node and per tooth, not a sine per node of
/// each tooth (since 0.7.0; before, the sine of the sum, which differs in the last bits).
#[inline(always)]
fn eccentric_at(weights: (f64, f64), turn: (f64, f64)) -> f64 {
    weights.0 * turn.1 + weights.1 * turn.0
}

/// The levels at which a gear inspected as `unit` at level 1 has every element within `tol` and
/// at least one beyond `below`: (lo, hi], kept a relative 1e-9 inside so that rounding in the
/// evaluation cannot move it out.
fn level_window(unit: &GearInspection, tol: &FlankTolerances, below: &FlankTolerances) -> (f64, f64) {
    let (mut hi, mut lo) = (f64::INFINITY, f64::INFINITY);
    for (value, t, b) in unit.elements(tol, below) {
        if value > 0.0 {
            hi = hi.min(t / value);
            lo = lo.min(b / value);
        }
    }
    assert!(hi.is_finite() && lo < hi, "a drawn gear has a deviation to scale");
    (lo * (1.0 + 1e-9), hi * (1.0 - 1e-9))
}
