//! Condition indicators of a synchronous average (docs/model.md §9, docs/model.md appendix F), on a plain waveform of
//! one shaft revolution whose gear has `mesh_order` teeth.
//!
//! Signals, by removing spectral orders of the SA (and their mirrors):
//! - residual r: without shaft orders 1..=7 and the mesh harmonics;
//! - difference d: also without two sidebands on each side of every mesh harmonic;
//! - regular: only shaft orders 1..=7, mesh harmonics and their first sidebands.

use serde::{Deserialize, Serialize};

use super::spectrum::{self, Complex};
use super::{crest_factor, kurtosis, normalised_moment, rms};
use crate::maths;

pub const SHAFT_ORDERS: usize = 7;
pub const DIFFERENCE_SIDEBANDS: usize = 2;

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Indicators {
    pub rms: f64,
    pub kurtosis: f64,
    pub crest_factor: f64,
    pub fm0: f64,
    pub fm4: f64,
    pub m6a: f64,
    pub m8a: f64,
    pub energy_ratio: f64,
}

/// Which orders a filtered signal keeps.
#[derive(Clone, Copy)]
enum Keep {
    /// Everything but DC, shaft orders, mesh harmonics and `sidebands` around each harmonic.
    Without { sidebands: usize },
    /// Only shaft orders, mesh harmonics and their first sidebands.
    Regular,
}

fn is_mesh_related(k: usize, mesh_order: usize, sidebands: usize) -> bool {
    if mesh_order == 0 {
        return false;
    }
    let h = (k + mesh_order / 2) / mesh_order; // nearest harmonic
    h >= 1 && k.abs_diff(h * mesh_order) <= sidebands
}

fn filtered(spec: &[Complex], mesh_order: usize, keep: Keep) -> Vec<f64> {
    let n = spec.len();
    if n == 0 {
        return Vec::new();
    }
    let mut s = spec.to_vec();
    for k in 0..=n / 2 {
        let shaft = (1..=SHAFT_ORDERS).contains(&k);
        let kept = match keep {
            Keep::Without { sidebands } => k != 0 && !shaft && !is_mesh_related(k, mesh_order, sidebands),
            Keep::Regular => shaft || is_mesh_related(k, mesh_order, 1),
        };
        if !kept {
            s[k] = Complex::ZERO;
            if k != 0 && k != n - k {
                s[n - k] = Complex::ZERO;
            }
        }
    }
    spectrum::inverse_real(&s)
}

/// Residual signal: without shaft orders 1..=7 and the mesh harmonics.
pub fn residual(x: &[f64], mesh_order: usize) -> Vec<f64> {
    filtered(&spectrum::forward(x), mesh_order, Keep::Without { sidebands: 0 })
}

/// Difference signal: also without two sidebands around every mesh harmonic.
pub fn difference(x: &[f64], mesh_order: usize) -> Vec<f64> {
    filtered(&spectrum::forward(x), mesh_order, Keep::Without { sidebands: DIFFERENCE_SIDEBANDS })
}

/// Regular signal: shaft orders 1..=7, mesh harmonics and first sidebands.
pub fn regular(x: &[f64], mesh_order: usize) -> Vec<f64> {
    filtered(&spectrum::forward(x), mesh_order, Keep::Regular)
}

/// FM0 = peak-to-peak / sum of the mesh harmonics' amplitudes (Stewart 1977).
pub fn fm0(x: &[f64], mesh_order: usize) -> f64 {
    fm0_of(x, &spectrum::forward(x), mesh_order)
}

fn fm0_of(x: &[f64], spec: &[Complex], mesh_order: usize) -> f64 {
    let n = x.len();
    let amplitude: f64 = (1..)
        .map(|h| h * mesh_order)
        .take_while(|&k| mesh_order > 0 && k <= n / 2)
        .map(|k| spec[k].norm() * if 2 * k == n { 1.0 } else { 2.0 } / n as f64)
        .sum();
    let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    (hi - lo) / amplitude
}

/// All indicators of one SA.
pub fn indicators(x: &[f64], mesh_order: usize) -> Indicators {
    // One transform serves the difference signal, FM0 and the regular signal.
    let spec = spectrum::forward(x);
    let d = filtered(&spec, mesh_order, Keep::Without { sidebands: DIFFERENCE_SIDEBANDS });
    Indicators {
        rms: rms(x),
        kurtosis: kurtosis(x),
        crest_factor: crest_factor(x),
        fm0: fm0_of(x, &spec, mesh_order),
        fm4: kurtosis(&d),
        m6a: normalised_moment(&d, 6),
        m8a: normalised_moment(&d, 8),
        energy_ratio: rms(&d) / rms(&filtered(&spec, mesh_order, Keep::Regular)),
    }
}

/// NA4 of the latest run against a run ensemble (Zakrajsek, Townsend & Decker 1993): the fourth
/// moment of the current residual over the square of the residual variance averaged over the
/// ensemble so far (the current run included).
pub fn na4(residuals: &[Vec<f64>]) -> f64 {
    let last = residuals.last().expect("at least one residual");
    let central = |r: &[f64], k: i32| {
        let m = r.iter().sum::<f64>() / r.len() as f64;
        r.iter().map(|v| maths::powi(v - m, k)).sum::<f64>() / r.len() as f64
    };
    let mean_var = residuals.iter().map(|r| central(r, 2)).sum::<f64>() / residuals.len() as f64;
    central(last, 4) / (mean_var * mean_var)
}
