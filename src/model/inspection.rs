//! Inspection of a gear (docs/model.md §3.1): what a gear measuring machine, a runout tester and a
//! single-flank tester against a master gear report, and the ISO 1328-1:2013 class it gives.
//!
//! Definitions (ISO 1328-1:2013, ISO 21771): over the evaluation range L_alpha of each flank,
//! - total profile deviation F_alpha: the distance between two design profiles enclosing the trace;
//! - profile form deviation f_f_alpha: the distance between two copies of the mean profile line
//!   (the least-squares line) enclosing the trace;
//! - profile slope deviation f_H_alpha: the rise of the mean profile line over L_alpha (positive:
//!   more material toward the tip);
//! - cumulative pitch deviation F_p,k: the flank's tangential position at the reference circle;
//!   single pitch deviation f_p,k = F_p,k - F_p,k-1; total cumulative pitch deviation F_p: the range;
//! - radial runout F_r: the range of a ball probe's radial readings in the gaps;
//! - single-flank composite: the transmission error against a perfect master, tangential at the
//!   reference circle; F_is its range over a revolution, f_is its largest range within one pitch.
//!
//! The gear's value of a profile element is the largest over its teeth (every tooth is measured),
//! of the slope by magnitude. The class of an element is the smallest whose tolerance it meets; the
//! gear's class is its worst element's. The composite values are reported but do not classify: the
//! standard gives them in an informative annex.

use crate::maths;
use std::f64::consts::PI;

use serde::Serialize;

use super::gear_flanks::{FlankFrame, EVALUATION_RANGE};
use super::tolerances::FlankTolerances;

/// Points per profile trace over the evaluation range.
pub const TRACE_POINTS: usize = 501;
/// Samples per pitch of the single-flank test.
const COMPOSITE_POINTS: usize = 64;
/// Classes GearDyn names (ISO 1328-1:2013 defines 1 to 11; 12 extends its formulas one step).
pub const CLASSES: std::ops::RangeInclusive<u32> = 1..=12;

/// One tooth's measured values, m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ToothInspection {
    pub profile_total: f64,
    pub profile_form: f64,
    /// Signed (positive: more material toward the tip).
    pub profile_slope: f64,
    pub cumulative_pitch: f64,
    pub single_pitch: f64,
}

/// One gear's report, m.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct GearInspection {
    pub teeth: Vec<ToothInspection>,
    pub profile_total: f64,
    pub profile_form: f64,
    /// Largest |f_H_alpha| over the teeth, and the mean slope f_H_alpha,m (signed).
    pub profile_slope: f64,
    pub profile_slope_mean: f64,
    /// Largest |f_p,k|.
    pub single_pitch: f64,
    pub cumulative_pitch: f64,
    /// None where no runout was measured (a measured-gear file without runout readings).
    pub runout: Option<f64>,
    pub composite_total: f64,
    pub composite_tooth: f64,
    /// The single-flank test's transmission error over one revolution, tangential, m.
    pub composite_trace: Vec<f64>,
}

/// The elements that classify a gear.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Element {
    ProfileTotal,
    ProfileForm,
    ProfileSlope,
    SinglePitch,
    CumulativePitch,
    Runout,
}

impl Element {
    pub const ALL: [Element; 6] = [
        Element::ProfileTotal,
        Element::ProfileForm,
        Element::ProfileSlope,
        Element::SinglePitch,
        Element::CumulativePitch,
        Element::Runout,
    ];

    /// The standard's symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            Element::ProfileTotal => "F_alpha",
            Element::ProfileForm => "f_f_alpha",
            Element::ProfileSlope => "f_H_alpha",
            Element::SinglePitch => "f_p",
            Element::CumulativePitch => "F_p",
            Element::Runout => "F_r",
        }
    }

    pub fn tolerance(self, t: &FlankTolerances) -> f64 {
        match self {
            Element::ProfileTotal => t.profile_total,
            Element::ProfileForm => t.profile_form,
            Element::ProfileSlope => t.profile_slope,
            Element::SinglePitch => t.single_pitch,
            Element::CumulativePitch => t.cumulative_pitch,
            Element::Runout => t.runout,
        }
    }
}

impl GearInspection {
    /// The gear's value of an element (None: not measured).
    pub fn value(&self, e: Element) -> Option<f64> {
        match e {
            Element::ProfileTotal => Some(self.profile_total),
            Element::ProfileForm => Some(self.profile_form),
            Element::ProfileSlope => Some(self.profile_slope),
            Element::SinglePitch => Some(self.single_pitch),
            Element::CumulativePitch => Some(self.cumulative_pitch),
            Element::Runout => self.runout,
        }
    }

    /// (value, tolerance in `tol`, tolerance in `below`) of every measured element.
    pub fn elements(&self, tol: &FlankTolerances, below: &FlankTolerances) -> Vec<(f64, f64, f64)> {
        Element::ALL.iter().filter_map(|&e| self.value(e).map(|v| (v, e.tolerance(tol), e.tolerance(below)))).collect()
    }

    /// The class an element meets (None: beyond the last class).
    pub fn element_class(&self, e: Element, frame: &FlankFrame) -> Option<u32> {
        let v = self.value(e)?;
        CLASSES.into_iter().find(|&q| v <= e.tolerance(&FlankTolerances::iso1328(q, frame.module, frame.reference_diameter)))
    }

    /// The report of the same gear with every deviation scaled by k > 0: each value is
    /// homogeneous of degree one in the deviations (ranges, maxima, a least-squares slope, a mean),
    /// so this is the inspection of the scaled gear up to rounding.
    pub fn scaled(&self, k: f64) -> GearInspection {
        // A negative k would turn ranges negative: not a scaled gear's report.
        debug_assert!(k > 0.0, "scaled by {k}");
        let tooth = |t: &ToothInspection| ToothInspection {
            profile_total: k * t.profile_total,
            profile_form: k * t.profile_form,
            profile_slope: k * t.profile_slope,
            cumulative_pitch: k * t.cumulative_pitch,
            single_pitch: k * t.single_pitch,
        };
        GearInspection {
            teeth: self.teeth.iter().map(tooth).collect(),
            profile_total: k * self.profile_total,
            profile_form: k * self.profile_form,
            profile_slope: k * self.profile_slope,
            profile_slope_mean: k * self.profile_slope_mean,
            single_pitch: k * self.single_pitch,
            cumulative_pitch: k * self.cumulative_pitch,
            runout: self.runout.map(|r| k * r),
            composite_total: k * self.composite_total,
            composite_tooth: k * self.composite_tooth,
            composite_trace: self.composite_trace.iter().map(|v| k * v).collect(),
        }
    }

    /// The gear's class: its worst measured element's (None: beyond class 12).
    pub fn class(&self, frame: &FlankFrame) -> Option<u32> {
        let mut worst = *CLASSES.start();
        for e in Element::ALL {
            if self.value(e).is_some() {
                worst = worst.max(self.element_class(e, frame)?);
            }
        }
        Some(worst)
    }
}

/// u of the i-th trace point.
fn trace_u(i: usize) -> f64 {
    EVALUATION_RANGE * i as f64 / (TRACE_POINTS - 1) as f64
}

/// A gear's deviations as the inspection reads them: tooth k's deviation along the line of
/// action at u, position included, m.
pub trait Sampler {
    fn teeth(&self) -> usize;
    fn deviation(&self, tooth: usize, u: f64) -> f64;
    /// Every tooth's `deviation` at each of `u`, the same values, handed to `each` tooth by
    /// tooth in one buffer: a model whose deviation has parts common to its teeth computes them
    /// once per u here (the profile traces).
    fn sample_each(&self, u: &[f64], each: &mut dyn FnMut(usize, &[f64])) {
        let mut row = vec![0.0; u.len()];
        for k in 0..self.teeth() {
            for (r, &u) in row.iter_mut().zip(u) {
                *r = self.deviation(k, u);
            }
            each(k, &row);
        }
    }

    /// `sample_each`, every tooth's row kept.
    fn sample(&self, u: &[f64]) -> Vec<Vec<f64>> {
        let mut rows = Vec::with_capacity(self.teeth());
        self.sample_each(u, &mut |_, row| rows.push(row.to_vec()));
        rows
    }
}

/// A `Sampler` of a gear of `.0` teeth, point by point from a function of (tooth, u).
pub struct ByPoint<F: Fn(usize, f64) -> f64>(pub usize, pub F);

impl<F: Fn(usize, f64) -> f64> Sampler for ByPoint<F> {
    fn teeth(&self) -> usize {
        self.0
    }
    fn deviation(&self, tooth: usize, u: f64) -> f64 {
        (self.1)(tooth, u)
    }
}

/// The trace points' u, and what the least-squares line needs of them alone: the same for every
/// trace, so computed once per inspection.
struct TracePoints {
    u: Vec<f64>,
    /// u less the points' mean u, and the sum of its squares.
    du: Vec<f64>,
    sxx: f64,
}

impl TracePoints {
    fn new() -> Self {
        let u: Vec<f64> = (0..TRACE_POINTS).map(trace_u).collect();
        let mean_u = u.iter().sum::<f64>() / TRACE_POINTS as f64;
        let du: Vec<f64> = u.iter().map(|u| u - mean_u).collect();
        let sxx = du.iter().fold(0.0, |s, d| s + d * d);
        TracePoints { u, du, sxx }
    }

    /// (F_alpha, f_f_alpha, f_H_alpha) of one trace over the evaluation range, its values at
    /// these points.
    fn profile_elements(&self, y: &[f64]) -> (f64, f64, f64) {
        debug_assert_eq!(y.len(), TRACE_POINTS);
        let mean_y = lanes(y, &self.du, |y, _| y, Sum).0 / TRACE_POINTS as f64;
        let sxy = lanes(y, &self.du, |y, du| du * (y - mean_y), Sum).0;
        let b = sxy / self.sxx;
        let total = lanes(y, &self.u, |y, _| y, Range);
        let form = lanes(y, &self.u, |y, u| y - b * u, Range);
        (total.1 - total.0, form.1 - form.0, b * EVALUATION_RANGE)
    }
}

/// What `lanes` folds: a sum, or the extremes.
#[derive(Clone, Copy)]
enum Fold {
    Sum,
    Range,
}
use Fold::{Range, Sum};

/// `g(a[i], b[i])` folded over i in four interleaved lanes, for four operations in flight rather
/// than one: (the sum, 0) or (the smallest, the largest). The lanes' sums are added pairwise at
/// the end (since 0.7.0; before, one running sum, which differs in the last bits); f64::max
/// and min are exact, commutative and associative (a NaN is passed over) up to the sign of a
/// zero, so the extremes are a single pass's, bit for bit but for a zero's sign.
#[inline(always)]
fn lanes(a: &[f64], b: &[f64], g: impl Fn(f64, f64) -> f64, fold: Fold) -> (f64, f64) {
    let (mut lo, mut hi) = match fold {
        Sum => ([0.0; 4], [0.0; 4]),
        Range => ([f64::INFINITY; 4], [f64::NEG_INFINITY; 4]),
    };
    let mut step = |l: usize, x: f64| match fold {
        Sum => lo[l] += x,
        Range => (lo[l], hi[l]) = (lo[l].min(x), hi[l].max(x)),
    };
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            step(l, g(x[l], y[l]));
        }
    }
    for (l, (&x, &y)) in ra.iter().zip(rb).enumerate() {
        step(l, g(x, y));
    }
    match fold {
        Sum => ((lo[0] + lo[1]) + (lo[2] + lo[3]), 0.0),
        Range => (lo.into_iter().fold(f64::INFINITY, f64::min), hi.into_iter().fold(f64::NEG_INFINITY, f64::max)),
    }
}

/// Profile form deviation of one trace (for scaling a shape).
pub fn profile_form(f: impl Fn(f64) -> f64) -> f64 {
    let points = TracePoints::new();
    let y: Vec<f64> = points.u.iter().map(|&u| f(u)).collect();
    points.profile_elements(&y).1
}

/// The inspection of a gear of `teeth` teeth whose tooth k deviates by `deviation(k, u)` along the
/// line of action (position included), with optional ball-probe readings per gap.
pub fn inspect(frame: &FlankFrame, teeth: usize, deviation: impl Fn(usize, f64) -> f64, runout: Option<&[f64]>) -> GearInspection {
    inspect_sampled(frame, &ByPoint(teeth, deviation), runout)
}

/// `inspect` of a gear's deviations as a `Sampler` gives them.
pub fn inspect_sampled(frame: &FlankFrame, gear: &impl Sampler, runout: Option<&[f64]>) -> GearInspection {
    let teeth = gear.teeth();
    let cos = maths::cos(frame.pressure_angle);
    let pitch: Vec<f64> = (0..teeth).map(|k| gear.deviation(k, frame.reference_u) / cos).collect();
    let points = TracePoints::new();
    let mut tooth: Vec<ToothInspection> = Vec::with_capacity(teeth);
    gear.sample_each(&points.u, &mut |k, trace| {
        let (total, form, slope) = points.profile_elements(trace);
        let prev = pitch[(k + teeth - 1) % teeth];
        tooth.push(ToothInspection {
            profile_total: total,
            profile_form: form,
            profile_slope: slope,
            cumulative_pitch: pitch[k],
            single_pitch: pitch[k] - prev,
        });
    });
    let max = |f: &dyn Fn(&ToothInspection) -> f64| tooth.iter().map(f).fold(0.0, f64::max);
    let range = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max) - v.iter().copied().fold(f64::INFINITY, f64::min);
    let trace = composite_trace(frame, teeth, gear);
    let composite_tooth = window_ranges(&trace, COMPOSITE_POINTS + 1).into_iter().fold(0.0, f64::max);
    GearInspection {
        profile_total: max(&|t| t.profile_total),
        profile_form: max(&|t| t.profile_form),
        profile_slope: max(&|t| t.profile_slope.abs()),
        profile_slope_mean: tooth.iter().map(|t| t.profile_slope).sum::<f64>() / teeth as f64,
        single_pitch: max(&|t| t.single_pitch.abs()),
        cumulative_pitch: range(&pitch),
        runout: runout.map(range),
        composite_total: range(&trace),
        composite_tooth,
        composite_trace: trace,
        teeth: tooth,
    }
}

/// The range (largest less smallest) of each window of `w` consecutive values from every index
/// of a cyclic `trace`, wrapping round its end. The van Herk-Gil-Werman scheme: blocks of w,
/// running maxima and minima from each block's start and from its end, so that each window's
/// extremes are one comparison each instead of w. f64::max and min are exact, commutative and
/// associative (a NaN is passed over) up to the sign of a zero, so these are the extremes a pass
/// over each window gives, bit for bit but for a zero's sign (Rust leaves max(0.0, -0.0) open).
fn window_ranges(trace: &[f64], w: usize) -> Vec<f64> {
    let n = trace.len();
    if n == 0 || w == 0 {
        return vec![];
    }
    // The trace continued cyclically by w - 1 values: window i is ext[i..i + w].
    let ext: Vec<f64> = (0..n + w - 1).map(|j| trace[j % n]).collect();
    let len = ext.len();
    let (mut up_hi, mut up_lo) = (vec![0.0; len], vec![0.0; len]);
    let (mut down_hi, mut down_lo) = (vec![0.0; len], vec![0.0; len]);
    for start in (0..len).step_by(w) {
        let end = (start + w).min(len);
        let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
        for j in start..end {
            (hi, lo) = (hi.max(ext[j]), lo.min(ext[j]));
            (up_hi[j], up_lo[j]) = (hi, lo);
        }
        let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
        for j in (start..end).rev() {
            (hi, lo) = (hi.max(ext[j]), lo.min(ext[j]));
            (down_hi[j], down_lo[j]) = (hi, lo);
        }
    }
    // Window i spans the end of i's block (from i) and the start of the next (to i + w - 1),
    // or lies in one block where i starts it.
    (0..n).map(|i| down_hi[i].max(up_hi[i + w - 1]) - down_lo[i].min(up_lo[i + w - 1])).collect()
}

/// The travels at which a mesh sampled `per` times a base pitch meets a tooth inside a path of
/// `length`, as fractions of the path: j pitch / per / length for j = 0, 1, ... up to 1
/// inclusive (a tooth at either end of the path is in it).
pub fn path_samples(pitch: f64, length: f64, per: usize) -> Vec<f64> {
    debug_assert!(pitch > 0.0 && length.is_finite() && per > 0, "pitch {pitch}, length {length}, per {per}");
    (0..).map(|j| pitch * j as f64 / per as f64 / length).take_while(|&a| a <= 1.0).collect()
}

/// A rigid, unloaded mesh follows the tooth (or pair) in the path with the most material: at
/// each of `pitches` base pitches sampled `per` times, the largest `value(teeth, j)` over the
/// teeth in the path. At sample i = p per + r the tooth that entered p pitches after the first
/// has travelled r samples, the one before it r + per, ..., while the travel is below `reach`
/// (the count of `path_samples`); `teeth[g]` is that tooth's index on gear g of `counts[g]`
/// teeth. Since 0.7.0 the travels are these shared samples, every tooth's the same; before,
/// each sample's travel less each tooth's entry, rounded, which at a travel of a whole number of
/// pitches could leave out the tooth entering the path.
pub fn leading<const G: usize>(
    pitches: usize,
    per: usize,
    reach: usize,
    counts: [usize; G],
    value: impl Fn([usize; G], usize) -> f64,
) -> Vec<f64> {
    // The teeth in the path at pitch p entered at p - back + 1 to p: a tooth's index of every
    // entry from -back on, by one remainder each, once.
    let back = reach / per.max(1) + 1;
    let teeth = counts.map(|z| (0..pitches + back).map(|i| (i as i64 - back as i64).rem_euclid(z as i64) as usize).collect::<Vec<_>>());
    let mut out = Vec::with_capacity(pitches * per);
    for p in 0..pitches {
        for r in 0..per {
            let (mut lead, mut entry, mut j) = (f64::NEG_INFINITY, p + back, r);
            while j < reach {
                lead = lead.max(value(std::array::from_fn(|g| teeth[g][entry]), j));
                (entry, j) = (entry - 1, j + per);
            }
            out.push(lead);
        }
    }
    out
}

/// Transmission error of the gear against a perfect master of the same path of contact, over
/// one revolution, tangential at the reference circle (`leading` over every tooth, each sampled
/// once at every travel).
fn composite_trace(frame: &FlankFrame, teeth: usize, gear: &impl Sampler) -> Vec<f64> {
    let per = COMPOSITE_POINTS;
    let pb = 2.0 * PI * frame.base_radius / teeth as f64;
    let cos = maths::cos(frame.pressure_angle);
    let along = path_samples(pb, frame.length, per);
    let u: Vec<f64> = along.iter().map(|&a| if frame.sense > 0.0 { a } else { 1.0 - a }).collect();
    let at = gear.sample(&u);
    leading(teeth, per, along.len(), [teeth], |[k], j| at[k][j]).into_iter().map(|lead| lead / cos).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `leading` against every tooth tried at every sample, in whole samples (exact): tooth m
    /// entered at sample m per and is in the path at travel 0 to reach - 1, for paths shorter
    /// than a pitch, of one, and of one and a half and two pitches, gears of one to seven teeth,
    /// and a pair of gears whose teeth are told apart.
    #[test]
    fn leading_takes_every_tooth_in_the_path_and_no_other() {
        let value = |teeth: [usize; 2], j: usize| ((teeth[0] * 31 + teeth[1] * 7 + j * 13) % 97) as f64 - 40.0;
        for per in [1, 4, 8] {
            for reach in [per / 2, per, per + 1, 3 * per / 2, 2 * per, 2 * per + 1] {
                for counts in [[1, 1], [2, 3], [5, 7], [7, 2]] {
                    let pitches = counts[0] * counts[1] * 2;
                    let got = leading(pitches, per, reach, counts, value);
                    for (i, &lead) in got.iter().enumerate() {
                        // Teeth entered up to sample i, back as far as the path reaches (and
                        // from before the first pitch: the mesh was running).
                        let want = (-(reach as i64)..=i as i64 / per as i64)
                            .filter_map(|m| {
                                let j = i as i64 - m * per as i64;
                                (0..reach as i64).contains(&j).then(|| value(counts.map(|z| m.rem_euclid(z as i64) as usize), j as usize))
                            })
                            .fold(f64::NEG_INFINITY, f64::max);
                        assert_eq!(lead, want, "per {per}, reach {reach}, teeth {counts:?}, sample {i}");
                    }
                }
            }
        }
    }

    /// The block scheme gives each window's range as a pass over the window does, bit for bit,
    /// wrapping round the end, for windows shorter than, as long as and longer than the trace.
    #[test]
    fn window_ranges_are_each_windows_range() {
        // A rough, unsorted trace with repeated values and signed zeros.
        let trace: Vec<f64> = (0..203).map(|i| ((i * 7919 % 211) as f64 - 105.0) * 1e-7 * if i % 13 == 0 { 0.0 } else { 1.0 }).collect();
        for n in [1, 2, 64, 65, 203] {
            let t = &trace[..n];
            for w in [1, 2, 5, 64, 65, 66, 130] {
                let by_window: Vec<f64> = (0..n)
                    .map(|i| {
                        let v = (i..i + w).map(|j| t[j % n]);
                        v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
                    })
                    .collect();
                let got = window_ranges(t, w);
                assert_eq!(got.len(), n);
                for (i, (a, b)) in got.iter().zip(&by_window).enumerate() {
                    assert_eq!(a.to_bits(), b.to_bits(), "n {n}, w {w}, window {i}");
                }
            }
        }
    }
}
