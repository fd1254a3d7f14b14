//! Diagnostics on plain signals (docs/model.md §9): synchronous average in the angle domain and the
//! statistical moments of a waveform. Knows nothing of the gear model.

use crate::maths;
use std::f64::consts::PI;

pub mod ensemble;
pub mod indicators;
pub mod online;
pub mod sensor;
pub mod spectrum;

pub use indicators::{indicators, Indicators};
pub use online::OnlineSynchronousAverage;
pub use sensor::{IntegratingSensor, Sample};

/// Grid angle of point `p` of revolution `r` after revolution index `first` (N points).
#[inline]
pub fn grid_angle(first: i64, r: usize, p: usize, points: usize) -> f64 {
    2.0 * PI * ((first + r as i64) as f64 + p as f64 / points as f64)
}

/// Synchronous average of `values` sampled with a monotonically increasing shaft `angle` (rad):
/// from the first whole revolution starting at or after `start_angle`, every revolution whose
/// `points` equally spaced grid angles all lie within the samples is resampled by linear
/// interpolation, and the revolutions are averaged. Returns the average and the number of
/// revolutions (None if not one). `OnlineSynchronousAverage` gives the same numbers sample by sample.
pub fn synchronous_average(angle: &[f64], values: &[f64], points: usize, start_angle: f64) -> Option<(Vec<f64>, usize)> {
    assert_eq!(angle.len(), values.len());
    if angle.len() < 2 || points == 0 {
        return None;
    }
    let first = (start_angle.max(angle[0]) / (2.0 * PI)).ceil() as i64;
    let last_angle = angle[angle.len() - 1];
    let mut sum = vec![0.0; points];
    let mut current = vec![0.0; points];
    let mut revolutions = 0;
    let mut j = 0usize;
    while grid_angle(first, revolutions, points - 1, points) <= last_angle {
        for (p, c) in current.iter_mut().enumerate() {
            let target = grid_angle(first, revolutions, p, points);
            while j + 2 < angle.len() && angle[j + 1] < target {
                j += 1;
            }
            let (a0, a1) = (angle[j], angle[j + 1]);
            let f = (target - a0) / (a1 - a0);
            *c = values[j] + (values[j + 1] - values[j]) * f;
        }
        for (s, c) in sum.iter_mut().zip(&current) {
            *s += *c;
        }
        revolutions += 1;
    }
    (revolutions > 0).then(|| (sum.into_iter().map(|s| s / revolutions as f64).collect(), revolutions))
}

/// Root mean square.
pub fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Normalised central moment `N^(k/2-1) sum (x - mean)^k / (sum (x - mean)^2)^(k/2)`; k = 4 is
/// the kurtosis (3 for a Gaussian, 1.5 for a sine), 6 gives M6A and 8 M8A on a difference signal.
pub fn normalised_moment(x: &[f64], k: i32) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let m2: f64 = x.iter().map(|v| maths::powi(v - mean, 2)).sum();
    let mk: f64 = x.iter().map(|v| maths::powi(v - mean, k)).sum();
    maths::powi(n, k / 2 - 1) * mk / maths::powi(m2, k / 2)
}

pub fn kurtosis(x: &[f64]) -> f64 {
    normalised_moment(x, 4)
}

/// Crest factor `max |x| / RMS`.
pub fn crest_factor(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs())) / rms(x)
}
