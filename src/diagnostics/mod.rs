//! Diagnostics on plain signals (MODEL §9): synchronous average in the angle domain and the
//! statistical moments of a waveform. Knows nothing of the gear model.

use std::f64::consts::PI;

/// Synchronous average of `values` sampled with a monotonically increasing shaft `angle` (rad):
/// each whole revolution from the first one starting at or after `start_angle` is resampled at
/// `points` equally spaced angles by linear interpolation, and the revolutions are averaged.
/// Returns the average and the number of revolutions in it (None if not one whole revolution).
pub fn synchronous_average(angle: &[f64], values: &[f64], points: usize, start_angle: f64) -> Option<(Vec<f64>, usize)> {
    assert_eq!(angle.len(), values.len());
    if angle.len() < 2 || points == 0 {
        return None;
    }
    let first = (start_angle.max(angle[0]) / (2.0 * PI)).ceil() as i64;
    let last = (angle[angle.len() - 1] / (2.0 * PI)).floor() as i64; // revolutions end at or before
    let revolutions = (last - first).max(0) as usize;
    if revolutions == 0 {
        return None;
    }
    let mut sum = vec![0.0; points];
    let mut j = 0usize;
    for r in 0..revolutions {
        for (p, s) in sum.iter_mut().enumerate() {
            let target = 2.0 * PI * ((first + r as i64) as f64 + p as f64 / points as f64);
            while j + 2 < angle.len() && angle[j + 1] < target {
                j += 1;
            }
            let (a0, a1) = (angle[j], angle[j + 1]);
            let f = if a1 > a0 { (target - a0) / (a1 - a0) } else { 0.0 };
            *s += values[j] + (values[j + 1] - values[j]) * f;
        }
    }
    Some((sum.into_iter().map(|s| s / revolutions as f64).collect(), revolutions))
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
    let m2: f64 = x.iter().map(|v| (v - mean).powi(2)).sum();
    let mk: f64 = x.iter().map(|v| (v - mean).powi(k)).sum();
    n.powi(k / 2 - 1) * mk / m2.powi(k / 2)
}

pub fn kurtosis(x: &[f64]) -> f64 {
    normalised_moment(x, 4)
}

/// Crest factor `max |x| / RMS`.
pub fn crest_factor(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs())) / rms(x)
}
