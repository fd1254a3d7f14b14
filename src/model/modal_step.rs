//! Exact step of one damped modal oscillator under a force linear over the step (docs/model.md §7,
//! docs/model.md appendix E): `q'' + 2 zeta w q' + w^2 q = f0 + (f1 - f0) tau / h`, and its response
//! to the parabola's term s (s - 1). The coefficients depend only on h, so they are computed once
//! per step length.

use crate::maths;

/// `q(h) = a[0][0] q + a[0][1] v + b0[0] f0 + b1[0] f1`, and the same with row 1 for v(h).
#[derive(Clone, Copy, Debug, Default)]
pub struct StepCoefficients {
    pub a: [[f64; 2]; 2],
    pub b0: [f64; 2],
    pub b1: [f64; 2],
}

type M4 = [[f64; 4]; 4];

fn mul(x: &M4, y: &M4) -> M4 {
    let mut r = [[0.0; 4]; 4];
    for i in 0..4 {
        for k in 0..4 {
            for j in 0..4 {
                r[i][j] += x[i][k] * y[k][j];
            }
        }
    }
    r
}

/// exp(A) by scaling and squaring with a Taylor series. The scaled modal matrix has entries
/// O(omega h) but for one nilpotent 1, which does not slow the series: so the scaling is chosen
/// from the norm without it, and for small omega h no squaring is needed.
fn expm(a: &M4) -> M4 {
    let norm = a.iter().take(2).map(|r| r.iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max);
    let s = if norm > 0.25 { maths::log2(norm / 0.25).ceil() as i32 } else { 0 };
    let scale = maths::powi(0.5f64, s);
    let mut x = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            x[i][j] = a[i][j] * scale;
        }
    }
    let mut result = [[0.0; 4]; 4];
    let mut term = [[0.0; 4]; 4];
    for i in 0..4 {
        result[i][i] = 1.0;
        term[i][i] = 1.0;
    }
    let terms = if s == 0 && norm < 0.05 { 10 } else { 20 };
    for k in 1..=terms {
        term = mul(&term, &x);
        for i in 0..4 {
            for j in 0..4 {
                term[i][j] /= k as f64;
                result[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..s {
        result = mul(&result, &result);
    }
    result
}

/// `p A` for the oscillator matrix A = [[0, 1], [a10, a11]], given its second row: the products
/// with A's 0 and 1 left out. The same bits as the full product (x 0 + y is y and x 1 is x, but
/// for the sign of a zero that only ever meets a non-zero sum), at half its multiplications: the
/// power series run twelve and sixteen times for every mode of every split step.
#[inline]
fn times_oscillator(p: &[[f64; 2]; 2], [a10, a11]: [f64; 2]) -> [[f64; 2]; 2] {
    [[p[0][1] * a10, p[0][0] + p[0][1] * a11], [p[1][1] * a10, p[1][0] + p[1][1] * a11]]
}

/// Terms of the power series of the step (`StepCoefficients::series`) and of the parabola's
/// response (`StepCoefficients::quadratic`): twelve reach rounding for omega h < 0.01, sixteen for
/// omega h < 0.1.
const SERIES_TERMS: usize = 12;
const QUADRATIC_TERMS: usize = 16;

/// What a mode's step coefficients need of it that does not depend on the step, so a mode
/// computes it once: the powers A^k of its oscillator matrix A = [[0, 1], [-omega^2,
/// -2 zeta omega]], k < 16, for the power series, and the closed forms' constants. Each by the
/// expression the step would evaluate, so the same bits.
#[derive(Clone, Copy, Debug)]
pub struct ModeConstants {
    powers: [[[f64; 2]; 2]; QUADRATIC_TERMS],
    closed: ClosedFormConstants,
}

impl ModeConstants {
    pub fn new(omega: f64, zeta: f64) -> Self {
        let a = [[0.0, 1.0], [-omega * omega, -2.0 * zeta * omega]];
        let mut p = [[1.0, 0.0], [0.0, 1.0]];
        let mut powers = [[[0.0; 2]; 2]; QUADRATIC_TERMS];
        for power in powers.iter_mut() {
            *power = p;
            p = times_oscillator(&p, a[1]);
        }
        ModeConstants { powers, closed: ClosedFormConstants::new(omega, zeta) }
    }
}

/// The closed forms' numbers of one mode that do not depend on the step: a split piece's
/// coefficients take a square root and five divisions fewer per mode.
#[derive(Clone, Copy, Debug)]
struct ClosedFormConstants {
    sigma: f64,
    wd: f64,
    /// sigma / wd
    sigma_wd: f64,
    w2: f64,
    /// w2 omega
    w3: f64,
    /// 1 / w2, which is also the particular solution's a below
    inv_w2: f64,
    /// The particular solution a tau^2 + b tau + c of q'' + 2 sigma q' + w^2 q = tau^2: b and c.
    qb: f64,
    qc: f64,
}

impl ClosedFormConstants {
    fn new(omega: f64, zeta: f64) -> Self {
        let sigma = zeta * omega;
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        let w2 = omega * omega;
        let qa = 1.0 / w2;
        let qb = -4.0 * sigma * qa / w2;
        let qc = -(2.0 * qa + 2.0 * sigma * qb) / w2;
        ClosedFormConstants { sigma, wd, sigma_wd: sigma / wd, w2, w3: w2 * omega, inv_w2: qa, qb, qc }
    }
}

/// A step length's weights in the power series, the same for every mode: h^k / k! (`hk`), and
/// the force responses' h^(k+1) / (k+1)! and h^(k+1) / (k+2)! (`c1`, `c2`), and the parabola's
/// h^(k+1) (2 / (k+3) - 1) / (k+2)! (`quad`).
#[derive(Clone, Copy, Debug)]
pub struct SeriesWeights {
    hk: [f64; SERIES_TERMS],
    c1: [f64; SERIES_TERMS],
    c2: [f64; SERIES_TERMS],
    quad: [f64; QUADRATIC_TERMS],
}

impl SeriesWeights {
    pub fn new(h: f64) -> Self {
        Self::of(h, true)
    }

    /// `new` without the parabola's weights (zeros), for a step that does not take the parabola:
    /// sixteen divisions fewer, whose results nothing would read. The others are `new`'s.
    pub fn linear(h: f64) -> Self {
        Self::of(h, false)
    }

    fn of(h: f64, quadratic: bool) -> Self {
        let mut w =
            SeriesWeights { hk: [0.0; SERIES_TERMS], c1: [0.0; SERIES_TERMS], c2: [0.0; SERIES_TERMS], quad: [0.0; QUADRATIC_TERMS] };
        let mut hk = 1.0; // h^k / k!
        for k in 0..SERIES_TERMS {
            (w.hk[k], w.c1[k], w.c2[k]) = (hk, hk * h / (k + 1) as f64, hk * h / ((k + 1) * (k + 2)) as f64);
            hk *= h / (k + 1) as f64;
        }
        if quadratic {
            let mut hk = h / 2.0; // h^(k+1) / (k+2)!
            for k in 0..QUADRATIC_TERMS {
                w.quad[k] = hk * (2.0 / (k + 3) as f64 - 1.0);
                hk *= h / (k + 3) as f64;
            }
        }
        w
    }
}

/// Where the closed forms are well conditioned (they cancel as omega h goes to 0).
fn closed_form_holds(omega: f64, zeta: f64, h: f64) -> bool {
    omega * h >= 0.01 && zeta < 1.0
}

fn quadratic_closed_form_holds(omega: f64, zeta: f64, h: f64) -> bool {
    omega * h >= 0.1 && zeta < 1.0
}

impl StepCoefficients {
    /// Exact coefficients for step h: closed form where it is well conditioned, else the
    /// power series (short sub-steps, where the closed form would cancel).
    pub fn new(omega: f64, zeta: f64, h: f64) -> Self {
        if closed_form_holds(omega, zeta, h) {
            Self::closed_form(omega, zeta, h)
        } else {
            Self::series(omega, zeta, h)
        }
    }

    /// `new`, with the mode's constants and the step's series weights at hand (the same bits): a
    /// step of many modes shares the weights, and a mode its constants over every step.
    pub fn with_series(omega: f64, zeta: f64, h: f64, mode: &ModeConstants, weights: &SeriesWeights) -> Self {
        if closed_form_holds(omega, zeta, h) {
            Self::closed_form_from(omega, zeta, h, &mode.closed)
        } else {
            Self::series_from(mode, weights)
        }
    }

    /// Power series of the exact flow for small omega h: with A the 2x2 oscillator matrix,
    /// Phi = sum A^k h^k/k!, and the force responses sum A^k h^(k+1)/(k+1)! (constant) and
    /// sum A^k h^(k+1)/(k+2)! (unit ramp). Twelve terms reach rounding for omega h < 0.01.
    pub fn series(omega: f64, zeta: f64, h: f64) -> Self {
        Self::series_from(&ModeConstants::new(omega, zeta), &SeriesWeights::new(h))
    }

    fn series_from(mode: &ModeConstants, w: &SeriesWeights) -> Self {
        let mut phi = [[0.0; 2]; 2];
        let (mut i1, mut i2) = ([0.0; 2], [0.0; 2]);
        for k in 0..SERIES_TERMS {
            let (p, hk, c1, c2) = (&mode.powers[k], w.hk[k], w.c1[k], w.c2[k]);
            for r in 0..2 {
                phi[r][0] += p[r][0] * hk;
                phi[r][1] += p[r][1] * hk;
                i1[r] += p[r][1] * c1;
                i2[r] += p[r][1] * c2;
            }
        }
        StepCoefficients { a: phi, b0: [i1[0] - i2[0], i1[1] - i2[1]], b1: i2 }
    }

    /// End-of-step response (displacement, velocity) from rest to the force s (s - 1),
    /// s = tau / h: the correction that turns the force linear over the step into the parabola
    /// through an earlier force too (docs/model.md §7). Closed form where it is well conditioned
    /// (it cancels as (omega h)^-4), else the power series.
    pub fn quadratic(&self, omega: f64, zeta: f64, h: f64) -> [f64; 2] {
        if quadratic_closed_form_holds(omega, zeta, h) {
            self.quadratic_closed_form(h, &ClosedFormConstants::new(omega, zeta))
        } else {
            Self::quadratic_series(&ModeConstants::new(omega, zeta), &SeriesWeights::new(h))
        }
    }

    /// `quadratic`, with the mode's constants and the step's series weights at hand (the same bits).
    pub fn quadratic_with_series(&self, omega: f64, zeta: f64, h: f64, mode: &ModeConstants, weights: &SeriesWeights) -> [f64; 2] {
        if quadratic_closed_form_holds(omega, zeta, h) {
            self.quadratic_closed_form(h, &mode.closed)
        } else {
            Self::quadratic_series(mode, weights)
        }
    }

    fn quadratic_closed_form(&self, h: f64, k: &ClosedFormConstants) -> [f64; 2] {
        // Particular solution of q'' + 2 sigma q' + w^2 q = tau^2: a tau^2 + b tau + c.
        let (qa, qb, qc) = (k.inv_w2, k.qb, k.qc);
        let q = qa * h * h + qb * h + qc - self.a[0][0] * qc - self.a[0][1] * qb;
        let v = 2.0 * qa * h + qb - self.a[1][0] * qc - self.a[1][1] * qb;
        // s (s - 1) = tau^2 / h^2 - tau / h, and b1 is the response to tau / h.
        [q / (h * h) - self.b1[0], v / (h * h) - self.b1[1]]
    }

    /// The response to s^2 is sum A^k h^(k+1) 2 / (k+3)!, to s sum A^k h^(k+1) / (k+2)!.
    fn quadratic_series(mode: &ModeConstants, w: &SeriesWeights) -> [f64; 2] {
        let mut r = [0.0; 2];
        for k in 0..QUADRATIC_TERMS {
            let c = w.quad[k];
            for (r, row) in r.iter_mut().zip(&mode.powers[k]) {
                *r += row[1] * c;
            }
        }
        r
    }

    /// Homogeneous solution plus the particular solution `A + B tau` of the ramp force.
    pub fn closed_form(omega: f64, zeta: f64, h: f64) -> Self {
        Self::closed_form_from(omega, zeta, h, &ClosedFormConstants::new(omega, zeta))
    }

    fn closed_form_from(omega: f64, zeta: f64, h: f64, k: &ClosedFormConstants) -> Self {
        let (sigma, wd, w2) = (k.sigma, k.wd, k.w2);
        let e = maths::exp(-sigma * h);
        let (s, c) = maths::sin_cos(wd * h);
        let a00 = e * (c + k.sigma_wd * s);
        let a01 = e * s / wd;
        let a10 = -e * omega * omega / wd * s;
        let a11 = e * (c - k.sigma_wd * s);
        // A = f0 (1/w^2 + g) - f1 g with g = 2 zeta / (w^3 h); B = (f1 - f0) / (w^2 h).
        let g = 2.0 * zeta / (k.w3 * h);
        let bh = 1.0 / (w2 * h);
        StepCoefficients {
            a: [[a00, a01], [a10, a11]],
            b0: [(1.0 - a00) * (k.inv_w2 + g) - (h - a01) * bh, -a10 * (k.inv_w2 + g) - (1.0 - a11) * bh],
            b1: [-(1.0 - a00) * g + (h - a01) * bh, a10 * g + (1.0 - a11) * bh],
        }
    }

    /// Augmented state, scaled so every entry is O(omega h): (omega q, v, f0 / omega, (f1 - f0) / omega),
    /// with force f0 + (f1 - f0) tau / h. Its exact flow over h by the matrix exponential.
    pub fn exponential(omega: f64, zeta: f64, h: f64) -> Self {
        let x = omega * h;
        let a: M4 = [[0.0, x, 0.0, 0.0], [-x, -2.0 * zeta * x, x, 0.0], [0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0]];
        let e = expm(&a);
        let w = omega;
        StepCoefficients {
            a: [[e[0][0], e[0][1] / w], [e[1][0] * w, e[1][1]]],
            b0: [(e[0][2] - e[0][3]) / (w * w), (e[1][2] - e[1][3]) / w],
            b1: [e[0][3] / (w * w), e[1][3] / w],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_steps_match_the_taylor_expansion() {
        // For tiny h: q(h) = q + v h + (f0 - w^2 q - 2 z w v) h^2 / 2 + O(h^3).
        let (w, z, h) = (3e4, 0.05, 1e-9);
        let c = StepCoefficients::new(w, z, h);
        let (q, v, f) = (1e-6, 1e-3, 50.0);
        let got = c.a[0][0] * q + c.a[0][1] * v + (c.b0[0] + c.b1[0]) * f;
        let want = q + v * h + (f - w * w * q - 2.0 * z * w * v) * h * h / 2.0;
        assert!((got - want).abs() < 1e-14 * want.abs(), "{got:e} {want:e}");
    }

    /// The response to s (s - 1) by an independent route: the convolution with the impulse
    /// response e^(-sigma t) sin(wd t) / wd, by composite Simpson on a fine grid.
    #[test]
    fn quadratic_response_matches_the_convolution() {
        // Both branches, either side of the switch at omega h = 0.1.
        for (w, z, h) in [
            (4e4f64, 0.05f64, 1e-5f64),
            (1.2e4, 0.05, 2.5e-6),
            (6e4, 0.3, 2e-5),
            (650.0, 0.05, 1e-5),
            (3e3, 0.05, 1e-4),
            (1e4, 0.05, 9.99e-6),
            (1e4, 0.05, 1.001e-5),
            (1e4, 0.05, 1e-8),
        ] {
            let (sigma, wd) = (z * w, w * (1.0 - z * z).sqrt());
            let n = 20_000;
            let (mut q, mut v) = (0.0, 0.0);
            for i in 0..=n {
                let tau = h * i as f64 / n as f64;
                let s = tau / h;
                let f = s * (s - 1.0);
                let t = h - tau;
                let g = maths::exp(-sigma * t) * maths::sin(wd * t) / wd;
                let gd = maths::exp(-sigma * t) * (maths::cos(wd * t) - sigma / wd * maths::sin(wd * t));
                let wt = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                q += wt * g * f;
                v += wt * gd * f;
            }
            let dt = h / n as f64 / 3.0;
            let got = StepCoefficients::new(w, z, h).quadratic(w, z, h);
            // Small steps: q -> -h^2/12, v -> -h/6.
            assert!((got[0] - q * dt).abs() < 1e-9 * h * h, "q at w h = {}: {} vs {}", w * h, got[0], q * dt);
            assert!((got[1] - v * dt).abs() < 1e-9 * h, "v at w h = {}: {} vs {}", w * h, got[1], v * dt);
        }
    }

    #[test]
    fn closed_form_matches_exponential() {
        for (w, z, h) in
            [(4e4, 0.05, 1e-5), (1.2e4, 0.05, 2.5e-6), (6e4, 0.3, 1e-5), (3e3, 0.05, 1e-4), (650.0, 0.05, 1.6e-5), (650.0, 0.05, 1e-5)]
        {
            let x = w * h;
            let a = if x >= 0.01 { StepCoefficients::closed_form(w, z, h) } else { StepCoefficients::series(w, z, h) };
            let b = StepCoefficients::exponential(w, z, h);
            let scale = [[1.0, w], [1.0 / w, 1.0]];
            // r and k index four 2x2 coefficient matrices at once: indices read clearer here.
            #[allow(clippy::needless_range_loop)]
            for r in 0..2 {
                for k in 0..2 {
                    assert!((a.a[r][k] - b.a[r][k]).abs() * scale[r][k] < 1e-12, "a {r}{k} at w h = {x}");
                }
                let fs = if r == 0 { w * w } else { w };
                assert!((a.b0[r] - b.b0[r]).abs() * fs < 1e-11, "b0 {r}: {} vs {}", a.b0[r], b.b0[r]);
                assert!((a.b1[r] - b.b1[r]).abs() * fs < 1e-11, "b1 {r}: {} vs {}", a.b1[r], b.b1[r]);
            }
        }
    }
}
