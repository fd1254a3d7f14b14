//! Condition indicators of a synchronous average (docs/model.md §9, docs/model.md appendix F), on a plain waveform of
//! one shaft revolution whose gear has `mesh_order` teeth.
//!
//! Signals, by removing spectral orders of the SA (and their mirrors):
//! - residual r: without shaft orders 1..=7 and the mesh harmonics;
//! - difference d: also without two sidebands on each side of every mesh harmonic;
//! - regular: only shaft orders 1..=7, mesh harmonics and their first sidebands.

use serde::{Deserialize, Serialize};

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

/// The orders of one revolution, each by its own DFT sum, with the twiddles from one table of
/// maths::sin_cos. Why not an FFT library: rustfft picks its algorithm by the CPU it runs on (AVX,
/// NEON or scalar), each rounding differently, and takes its twiddles from the platform's libm;
/// the indicators are the same bits on every machine. A filter here touches only the orders it
/// keeps or removes (about 60 of 513 at 1024 points), once per revolution.
struct Orders<'a> {
    x: &'a [f64],
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl<'a> Orders<'a> {
    fn new(x: &'a [f64]) -> Self {
        let n = x.len();
        let (sin, cos) = (0..n).map(|m| maths::sin_cos(2.0 * std::f64::consts::PI * m as f64 / n as f64)).unzip();
        Orders { x, cos, sin }
    }

    /// X_k = sum_j x_j e^(-2 pi i k j / n), as (re, im).
    fn coefficient(&self, k: usize) -> (f64, f64) {
        let n = self.x.len();
        let (mut re, mut im) = (0.0, 0.0);
        for (j, &v) in self.x.iter().enumerate() {
            let m = (k * j) % n;
            re += v * self.cos[m];
            im -= v * self.sin[m];
        }
        (re, im)
    }

    /// |X_k| scaled to the amplitude of order k's sinusoid.
    fn amplitude(&self, k: usize) -> f64 {
        let (re, im) = self.coefficient(k);
        (re * re + im * im).sqrt() * self.weight(k)
    }

    /// 2/n for a pair of mirrored orders; 1/n for DC and Nyquist, which have no mirror.
    fn weight(&self, k: usize) -> f64 {
        let n = self.x.len();
        if k == 0 || 2 * k == n {
            1.0 / n as f64
        } else {
            2.0 / n as f64
        }
    }

    /// Adds `sign` times order k's sinusoid (with its mirror) to `out`.
    fn add_order(&self, k: usize, sign: f64, out: &mut [f64]) {
        let n = self.x.len();
        let (re, im) = self.coefficient(k);
        let (re, im) = (sign * re * self.weight(k), sign * im * self.weight(k));
        for (j, o) in out.iter_mut().enumerate() {
            let m = (k * j) % n;
            *o += re * self.cos[m] - im * self.sin[m];
        }
    }
}

fn is_mesh_related(k: usize, mesh_order: usize, sidebands: usize) -> bool {
    if mesh_order == 0 {
        return false;
    }
    let h = (k + mesh_order / 2) / mesh_order; // nearest harmonic
    h >= 1 && k.abs_diff(h * mesh_order) <= sidebands
}

fn filtered(x: &[f64], mesh_order: usize, keep: Keep) -> Vec<f64> {
    let orders = Orders::new(x);
    let shaft = |k: usize| (1..=SHAFT_ORDERS).contains(&k);
    match keep {
        // Few orders go: the signal less each of them.
        Keep::Without { sidebands } => {
            let mut out = x.to_vec();
            for k in (0..=x.len() / 2).filter(|&k| k == 0 || shaft(k) || is_mesh_related(k, mesh_order, sidebands)) {
                orders.add_order(k, -1.0, &mut out);
            }
            out
        }
        // Few orders stay: the sum of them.
        Keep::Regular => {
            let mut out = vec![0.0; x.len()];
            for k in (1..=x.len() / 2).filter(|&k| shaft(k) || is_mesh_related(k, mesh_order, 1)) {
                orders.add_order(k, 1.0, &mut out);
            }
            out
        }
    }
}

/// Residual signal: without shaft orders 1..=7 and the mesh harmonics.
pub fn residual(x: &[f64], mesh_order: usize) -> Vec<f64> {
    filtered(x, mesh_order, Keep::Without { sidebands: 0 })
}

/// Difference signal: also without two sidebands around every mesh harmonic.
pub fn difference(x: &[f64], mesh_order: usize) -> Vec<f64> {
    filtered(x, mesh_order, Keep::Without { sidebands: DIFFERENCE_SIDEBANDS })
}

/// Regular signal: shaft orders 1..=7, mesh harmonics and first sidebands.
pub fn regular(x: &[f64], mesh_order: usize) -> Vec<f64> {
    filtered(x, mesh_order, Keep::Regular)
}

/// FM0 = peak-to-peak / sum of the mesh harmonics' amplitudes (Stewart 1977).
pub fn fm0(x: &[f64], mesh_order: usize) -> f64 {
    let orders = Orders::new(x);
    let n = x.len();
    let amplitude: f64 = (1..).map(|h| h * mesh_order).take_while(|&k| mesh_order > 0 && k <= n / 2).map(|k| orders.amplitude(k)).sum();
    let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    (hi - lo) / amplitude
}

/// All indicators of one SA.
pub fn indicators(x: &[f64], mesh_order: usize) -> Indicators {
    let d = difference(x, mesh_order);
    Indicators {
        rms: rms(x),
        kurtosis: kurtosis(x),
        crest_factor: crest_factor(x),
        fm0: fm0(x, mesh_order),
        fm4: kurtosis(&d),
        m6a: normalised_moment(&d, 6),
        m8a: normalised_moment(&d, 8),
        energy_ratio: rms(&d) / rms(&regular(x, mesh_order)),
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
