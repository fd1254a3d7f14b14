//! Per-tooth profile deviations by precision grade (docs/model.md §3, paper eq. 1–3), and the
//! tables of both gears' flanks, whatever their origin (docs/model.md §3.1), for the mesh.
//!
//! The paper's draw order (fixed; a seed names one gear pair on every machine and release): ChaCha8 seeded with
//! `seed_from_u64(seed)`; pinion teeth 0..z_p-1, then gear teeth 0..z_g-1; per tooth f_Ha, f_f, n,
//! phi, then the `roughness_points` roughness values. Each u64 maps to [0, 1) as (x >> 11) * 2^-53.

use crate::maths;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

use super::as_manufactured::{DrawSettings, ManufacturedGear};
use super::gear_flanks::{FlankFrame, GearFlanks};
use super::geometry::Geometry;
use super::inspection::{self, GearInspection};
use super::measured_gear::MeasuredGear;
use super::parameters::{GearParameters, ParameterError, Parameters, ProfileModel};
use super::table::{self, UniformTable};

/// DIN 3962 nominal values by grade 1..12 (paper Table 2), um.
const F_HA: [f64; 12] = [1.0, 1.5, 2.0, 3.0, 4.5, 6.0, 9.0, 12.0, 18.0, 28.0, 45.0, 71.0];
const F_F: [f64; 12] = [1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 11.0, 16.0, 22.0, 36.0, 56.0, 90.0];
const ERR: [f64; 12] = [0.02, 0.04, 0.06, 0.08, 0.1, 0.2, 0.3, 0.4, 0.6, 1.0, 1.5, 2.3];

/// Nominal profile deviations of a DIN grade, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GradeTolerances {
    pub f_ha: f64,
    pub f_f: f64,
    pub err: f64,
}

impl GradeTolerances {
    /// `grade` in 1..=12 (checked by `check_ranges`).
    pub fn din3962(grade: u32) -> Self {
        let i = (grade.clamp(1, 12) - 1) as usize;
        GradeTolerances { f_ha: F_HA[i] * 1e-6, f_f: F_F[i] * 1e-6, err: ERR[i] * 1e-6 }
    }
}

/// The drawn deviation of one tooth, `e(u) = f_Ha u + f_f/2 sin(2 pi n u + phi) + Err r(u)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ToothProfile {
    pub f_ha: f64,
    pub f_f: f64,
    pub cycles: f64,
    pub phase: f64,
    pub err: f64,
    /// Unit-standard-deviation roughness at equally spaced u from 0 to 1.
    pub roughness: Vec<f64>,
    /// Second derivatives of the natural cubic spline through `roughness` (in units of the node
    /// spacing); empty for straight-line joins.
    pub curvature: Vec<f64>,
}

/// Second derivatives (per node spacing squared) of the natural cubic spline through equally
/// spaced values: the tridiagonal system `m[i-1] + 4 m[i] + m[i+1] = 6 (y[i+1] - 2 y[i] + y[i-1])`
/// with m = 0 at both ends, solved by the Thomas algorithm.
pub fn natural_spline_curvature(y: &[f64]) -> Vec<f64> {
    NaturalSpline::new(y.len()).curvature(y)
}

/// The Thomas algorithm's elimination for `natural_spline_curvature` of `n` values: it depends
/// on n alone, so a gear's teeth, whose roughness has the same number of points, share it.
pub struct NaturalSpline {
    n: usize,
    /// The eliminated system's diagonal and its reciprocal, per inner point.
    diag: Vec<f64>,
    c: Vec<f64>,
}

impl NaturalSpline {
    pub fn new(n: usize) -> Self {
        let inner = n.saturating_sub(2);
        let (mut diag, mut c) = (Vec::with_capacity(inner), Vec::with_capacity(inner));
        for k in 0..inner {
            let d = if k == 0 { 4.0 } else { 4.0 - c[k - 1] };
            diag.push(d);
            c.push(1.0 / d);
        }
        NaturalSpline { n, diag, c }
    }

    /// `natural_spline_curvature` of `y`, which has this spline's n values.
    pub fn curvature(&self, y: &[f64]) -> Vec<f64> {
        assert_eq!(y.len(), self.n, "a spline of {} points", self.n);
        let n = self.n;
        let mut m = vec![0.0; n];
        if n < 3 {
            return m;
        }
        let inner = n - 2;
        let mut d = vec![0.0; inner];
        for k in 0..inner {
            let i = k + 1;
            let rhs = 6.0 * (y[i + 1] - 2.0 * y[i] + y[i - 1]);
            let sub = if k == 0 { 0.0 } else { 1.0 };
            d[k] = (rhs - sub * if k == 0 { 0.0 } else { d[k - 1] }) / self.diag[k];
        }
        for k in (0..inner).rev() {
            let next = if k + 1 < inner { m[k + 2] } else { 0.0 };
            m[k + 1] = d[k] - self.c[k] * next;
        }
        m
    }
}

/// A natural cubic spline through equally spaced `values` over u in [0, 1] (second derivatives
/// `curvature`, per node spacing squared), or straight lines between them with `curvature` empty.
pub fn spline_at(values: &[f64], curvature: &[f64], u: f64) -> f64 {
    let (i, f) = spline_interval(values.len(), u);
    SplinePiece::of(values, curvature, i).at(f)
}

/// The interval among `points` equally spaced spline points over u in [0, 1] that u falls in,
/// and u's fraction of it (u clamped to [0, 1]).
#[inline]
pub fn spline_interval(points: usize, u: f64) -> (usize, f64) {
    let x = u.clamp(0.0, 1.0) * (points - 1) as f64;
    // Through i64: the same whole number as through usize (x lies in [0, n - 1], a NaN gives 0),
    // for fewer instructions each way.
    let i = (x as i64).min(points as i64 - 2);
    (i as usize, x - i as f64)
}

/// One interval of the spline as a cubic in the fraction f of the interval:
/// y0 + (y1 - y0) f - f (1 - f) ((2 - f) m0 + (1 + f) m1) / 6 multiplied out. Found once per
/// interval where a tooth is sampled at many u (since 0.7.0; before, that product at each u).
#[derive(Clone, Copy, Debug)]
pub struct SplinePiece([f64; 4]);

impl SplinePiece {
    pub fn of(values: &[f64], curvature: &[f64], i: usize) -> Self {
        let (y0, y1) = (values[i], values[i + 1]);
        if curvature.is_empty() {
            return SplinePiece([y0, y1 - y0, 0.0, 0.0]);
        }
        let (m0, m1) = (curvature[i], curvature[i + 1]);
        SplinePiece([y0, y1 - y0 - (2.0 * m0 + m1) / 6.0, m0 / 2.0, (m1 - m0) / 6.0])
    }

    /// The piece at f, by Estrin's scheme: two products deep rather than Horner's three.
    #[inline(always)]
    pub fn at(&self, f: f64) -> f64 {
        let c = &self.0;
        (c[0] + c[1] * f) + (f * f) * (c[2] + c[3] * f)
    }
}

impl ToothProfile {
    /// Roughness r(u): the natural cubic spline through the points, or straight lines between them.
    pub fn roughness_at(&self, u: f64) -> f64 {
        spline_at(&self.roughness, &self.curvature, u)
    }

    /// Deviation at normalised roll distance u in [0, 1], m (exact, not tabulated).
    pub fn deviation(&self, u: f64) -> f64 {
        self.f_ha * u + 0.5 * self.f_f * maths::sin(2.0 * PI * self.cycles * u + self.phase) + self.err * self.roughness_at(u)
    }
}

/// The seeded stream of uniform numbers in [0, 1), independent of any library distribution.
pub struct UniformStream(ChaCha8Rng);

impl UniformStream {
    pub fn new(seed: u64) -> Self {
        UniformStream(ChaCha8Rng::seed_from_u64(seed))
    }
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    /// Uniform with mean `nominal` and coefficient of variation `cv`.
    fn around(&mut self, nominal: f64, cv: f64) -> f64 {
        nominal * (1.0 + 3f64.sqrt() * cv * (2.0 * self.uniform() - 1.0))
    }
}

/// Every tooth of both gears, and their tables over u for the step loop.
pub struct ProfileDeviations {
    pub pinion: GearFlanks,
    pub gear: GearFlanks,
    pub pinion_frame: FlankFrame,
    pub gear_frame: FlankFrame,
    /// The paper's nominal values of each gear's grade (docs/model.md §3).
    pub pinion_nominal: GradeTolerances,
    pub gear_nominal: GradeTolerances,
    pinion_tables: Vec<UniformTable>,
    gear_tables: Vec<UniformTable>,
    enabled: bool,
}

/// Table resolution per roughness interval: nodes fall on the roughness points (where straight
/// joins have their kinks), and at 1024 or more intervals the linear lookup of the spline and the
/// sine term is off by under 1 nm.
pub fn table_points(roughness_points: usize) -> usize {
    let intervals = roughness_points - 1;
    intervals * 1024usize.div_ceil(intervals) + 1
}

/// The paper's draw of one gear (docs/model.md §3), from the pair's stream.
fn draw_paper(p: &Parameters, g: &GearParameters, nom: GradeTolerances, rng: &mut UniformStream) -> Vec<ToothProfile> {
    let spline = NaturalSpline::new(p.roughness_points as usize);
    (0..g.teeth)
        .map(|_| {
            let f_ha = rng.around(nom.f_ha, p.profile_scatter);
            let f_f = rng.around(nom.f_f, p.profile_scatter);
            let cycles = rng.around(g.profile_cycles, p.profile_scatter);
            let phase = -PI + 2.0 * PI * rng.uniform();
            let roughness: Vec<f64> = (0..p.roughness_points).map(|_| 3f64.sqrt() * (2.0 * rng.uniform() - 1.0)).collect();
            let curvature = if p.roughness_spline { spline.curvature(&roughness) } else { vec![] };
            ToothProfile { f_ha, f_f, cycles, phase, err: nom.err, roughness, curvature }
        })
        .collect()
}

impl ProfileDeviations {
    /// Both gears' flanks for a parameter set: a gear with a measured-gear file takes it; the
    /// others are drawn from the seed by `profile_model`, the pinion first.
    pub fn new(p: &Parameters) -> Result<Self, ParameterError> {
        Self::with_geometry(p, &Geometry::new(p)?)
    }

    /// As `new`, for the pair's geometry already built.
    pub fn with_geometry(p: &Parameters, geo: &Geometry) -> Result<Self, ParameterError> {
        let frames = [FlankFrame::pinion(geo, p.module), FlankFrame::gear(geo, p.module)];
        let mut rng = UniformStream::new(p.seed);
        let pn = GradeTolerances::din3962(p.pinion.grade);
        let gn = GradeTolerances::din3962(p.gear.grade);
        let mut flanks = vec![];
        for ((name, g), (frame, nom)) in [("pinion", &p.pinion), ("gear", &p.gear)].into_iter().zip([(frames[0], pn), (frames[1], gn)]) {
            // Every gear is drawn, a measured one too: the stream then gives the other gear the
            // same draw whether or not this one is replaced.
            let drawn = match p.profile_model {
                ProfileModel::Paper => GearFlanks::Paper(draw_paper(p, g, nom, &mut rng)),
                ProfileModel::AsManufactured => {
                    let settings = DrawSettings {
                        grade: g.grade,
                        roughness: nom.err,
                        scatter: p.profile_scatter,
                        roughness_points: p.roughness_points as usize,
                        spline: p.roughness_spline,
                        pitch: p.pitch_deviations,
                        level: p.deviation_level,
                    };
                    GearFlanks::AsManufactured(ManufacturedGear::draw(frame, &settings, &mut rng))
                }
            };
            let f = if g.measured_file.is_empty() {
                drawn
            } else {
                let file = std::path::Path::new(&g.measured_file);
                GearFlanks::Measured(MeasuredGear::read(file, frame).map_err(|e| {
                    let name = format!("{name}.measured_file");
                    ParameterError::text(&name, &g.measured_file, "a readable gear file (docs/measured-gears.md)", e.to_string())
                })?)
            };
            flanks.push(f);
        }
        let gear = flanks.pop().expect("two gears");
        let pinion = flanks.pop().expect("two gears");
        let n = table_points(p.roughness_points as usize);
        Ok(ProfileDeviations {
            pinion_tables: tables(&pinion, n),
            gear_tables: tables(&gear, n),
            pinion,
            gear,
            pinion_frame: frames[0],
            gear_frame: frames[1],
            pinion_nominal: pn,
            gear_nominal: gn,
            enabled: p.profile_errors,
        })
    }

    /// Geometric error of pinion tooth j and gear tooth k at their own normalised roll distances
    /// (paper eq. 3). Exactly zero with `profile_errors` off.
    #[inline]
    pub fn pair_error(&self, j: usize, u_pinion: f64, k: usize, u_gear: f64) -> f64 {
        if !self.enabled {
            return 0.0;
        }
        self.pair_sum(self.pinion_tables[j].eval(u_pinion), self.gear_tables[k].eval(u_gear))
    }

    /// A pair's error from its two flanks' table values: their sum, zero with the deviations off.
    #[inline(always)]
    fn pair_sum(&self, pinion: f64, gear: f64) -> f64 {
        if self.enabled {
            pinion + gear
        } else {
            0.0
        }
    }

    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// The table the mesh looks tooth k of the pinion (true) or the gear up in: its deviation
    /// along the line of action at u in [0, 1], position included.
    pub fn table(&self, pinion: bool, tooth: usize) -> &UniformTable {
        let tables = if pinion { &self.pinion_tables } else { &self.gear_tables };
        &tables[tooth]
    }

    /// The inspection of the pinion (true) or the gear (false), as a gear measuring machine, a
    /// runout tester and a single-flank tester report it (docs/model.md §3.1).
    pub fn inspection(&self, pinion: bool) -> GearInspection {
        let (flanks, frame) = if pinion { (&self.pinion, &self.pinion_frame) } else { (&self.gear, &self.gear_frame) };
        // With the deviations off the mesh sees ideal involutes, and so does the inspection.
        let on = self.enabled;
        if let (true, GearFlanks::AsManufactured(g)) = (on, flanks) {
            return g.inspection();
        }
        let runout = flanks.runout_readings().map(|r| if on { r } else { vec![0.0; r.len()] });
        let teeth: Vec<_> = (0..flanks.teeth()).map(|k| flanks.deviation_of(k)).collect();
        inspection::inspect(frame, teeth.len(), |k, u| if on { teeth[k](u) } else { 0.0 }, runout.as_deref())
    }

    /// The class the inspection of the pinion (true) or the gear gives (None: beyond class 12):
    /// `inspection(pinion).class(..)`, which a gear drawn as manufactured, with its deviations
    /// on, knows from its draw. A drawn gear changed after its draw (its fields are public)
    /// keeps its draw's class here: ask `inspection(pinion)` for the changed gear's.
    pub fn inspected_class(&self, pinion: bool) -> Option<u32> {
        let (flanks, frame) = if pinion { (&self.pinion, &self.pinion_frame) } else { (&self.gear, &self.gear_frame) };
        match flanks {
            GearFlanks::AsManufactured(g) if self.enabled => g.inspected_class(),
            _ => self.inspection(pinion).class(frame),
        }
    }

    /// The unloaded transmission error of the pair over its hunting cycle, m along the line of
    /// action, sampled `per_pitch` times a base pitch: at each mesh travel the pair in the path
    /// with the most material leads (the tables the mesh uses).
    pub fn unloaded_transmission_error(&self, geo: &Geometry, per_pitch: usize) -> Vec<f64> {
        if per_pitch == 0 {
            return vec![];
        }
        let (zp, zg) = (self.pinion_tables.len(), self.gear_tables.len());
        let hunt = zp / gcd(zp as i64, zg as i64) as usize * zg;
        // Every tooth's table at every travel, once: the pair at a travel is pinion tooth j at
        // along and gear tooth k at 1 - along (`pair_error`'s arguments).
        let along = inspection::path_samples(geo.base_pitch, geo.length, per_pitch);
        let at = |tables: &[UniformTable], u: fn(f64) -> f64| -> Vec<Vec<f64>> {
            tables.iter().map(|t| along.iter().map(|&a| t.eval(u(a))).collect()).collect()
        };
        let (p, g) = (at(&self.pinion_tables, |a| a), at(&self.gear_tables, |a| 1.0 - a));
        inspection::leading(hunt, per_pitch, along.len(), [zp, zg], |[j, k], a| self.pair_sum(p[j][a], g[k][a]))
    }

    /// The pair's kinematic error at the mesh's scale, m: the standard deviation over the hunting
    /// cycle of the unloaded transmission error less its running mean over one base pitch (what
    /// is left varies within a mesh period and from tooth to tooth; the slow once-per-revolution
    /// part, which the load follows quasi-statically, is removed).
    pub fn kinematic_error(&self, geo: &Geometry) -> f64 {
        const PER_PITCH: usize = 32;
        let te = self.unloaded_transmission_error(geo, PER_PITCH);
        let n = te.len();
        let mut window: f64 = (0..PER_PITCH).map(|j| te[j]).sum();
        let mut dev = Vec::with_capacity(n);
        // i + k mod n, for k below n, without a division.
        let wrap = |i: usize| if i >= n { i - n } else { i };
        for i in 0..n {
            // Centred running mean over one base pitch, cyclic over the hunting cycle.
            let centre = te[wrap(i + PER_PITCH / 2)];
            dev.push(centre - window / PER_PITCH as f64);
            window += te[wrap(i + PER_PITCH)] - te[i];
        }
        let mean = dev.iter().sum::<f64>() / n as f64;
        (dev.iter().map(|d| maths::powi(d - mean, 2)).sum::<f64>() / n as f64).sqrt()
    }
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Each tooth's deviation on `n` nodes over u in [0, 1]; a measured trace on exactly such nodes
/// is taken as it stands.
fn tables(flanks: &GearFlanks, n: usize) -> Vec<UniformTable> {
    match flanks {
        GearFlanks::Paper(teeth) => teeth.iter().map(|t| UniformTable::from_fn(0.0, 1.0, n, |u| t.deviation(u))).collect(),
        GearFlanks::AsManufactured(g) => {
            let nodes: Vec<f64> = table::nodes(0.0, 1.0, n).collect();
            g.sample(&nodes).into_iter().map(|values| UniformTable::on_nodes(0.0, 1.0, values)).collect()
        }
        GearFlanks::Measured(g) => (0..g.teeth.len())
            .map(|k| match g.uniform_values(k) {
                // Spaced as a drawn gear's table (from_values can differ in the last bit of 1/dx).
                Some(values) => UniformTable::on_nodes(0.0, 1.0, values),
                None => UniformTable::from_fn(0.0, 1.0, n, |u| g.deviation(k, u)),
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The spline's piece multiplied out is the product form it came from, to rounding, at every
    /// fraction, with and without curvature; and it passes through both interval ends.
    #[test]
    fn a_spline_piece_is_the_product_form() {
        let values = [0.3, -1.2, 0.7, 2.1, -0.4];
        let curvature = natural_spline_curvature(&values);
        for i in 0..values.len() - 1 {
            let (y0, y1, m0, m1) = (values[i], values[i + 1], curvature[i], curvature[i + 1]);
            let (piece, line) = (SplinePiece::of(&values, &curvature, i), SplinePiece::of(&values, &[], i));
            for n in 0..=64 {
                let f = n as f64 / 64.0;
                let product = y0 + (y1 - y0) * f - f * (1.0 - f) * ((2.0 - f) * m0 + (1.0 + f) * m1) / 6.0;
                assert!((piece.at(f) - product).abs() <= 1e-15 * 4.0, "interval {i}, f = {f}: {} against {product}", piece.at(f));
                assert!((line.at(f) - (y0 + (y1 - y0) * f)).abs() <= 1e-15 * 4.0);
            }
            assert_eq!(piece.at(0.0), y0);
            assert!((piece.at(1.0) - y1).abs() <= 1e-15 * 4.0, "interval {i} ends at {} against {y1}", piece.at(1.0));
        }
    }
}
