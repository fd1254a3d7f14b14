//! The discrete Fourier transform of one revolution, of any length, in O(n log n): one fixed
//! algorithm with its twiddles from `maths::sin_cos`. Radix 2 for a power of two; Bluestein's
//! chirp-z for any other length, through a power-of-two transform.
//!
//! Why not an FFT library: rustfft picks its algorithm by the CPU it runs on (AVX, NEON or
//! scalar), each rounding differently, and takes its twiddles from the platform's libm. The
//! indicators are the same bits on every machine (docs/model.md §0).

use crate::maths;
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Complex {
    pub re: f64,
    pub im: f64,
}

impl Complex {
    pub const ZERO: Complex = Complex { re: 0.0, im: 0.0 };

    fn mul(self, o: Complex) -> Complex {
        Complex { re: self.re * o.re - self.im * o.im, im: self.re * o.im + self.im * o.re }
    }

    fn conj(self) -> Complex {
        Complex { re: self.re, im: -self.im }
    }

    /// |z|, without the platform's hypot.
    pub fn norm(self) -> f64 {
        (self.re * self.re + self.im * self.im).sqrt()
    }
}

/// X_k = sum_j x_j e^(-2 pi i j k / n), k = 0..n.
pub fn forward(x: &[f64]) -> Vec<Complex> {
    transform(x.iter().map(|&re| Complex { re, im: 0.0 }).collect())
}

/// The real part of (1/n) sum_k X_k e^(2 pi i j k / n), j = 0..n: the signal of a spectrum whose
/// orders come in mirrored pairs (a real signal's, filtered symmetrically).
pub fn inverse_real(spectrum: &[Complex]) -> Vec<f64> {
    // The inverse transform is the forward one of the conjugate, conjugated.
    let n = spectrum.len() as f64;
    transform(spectrum.iter().map(|c| c.conj()).collect()).iter().map(|c| c.re / n).collect()
}

fn transform(x: Vec<Complex>) -> Vec<Complex> {
    if x.len() <= 1 {
        x
    } else if x.len().is_power_of_two() {
        let mut a = x;
        radix2(&mut a);
        a
    } else {
        bluestein(&x)
    }
}

/// e^(-2 pi i k / n) for k = 0..n/2.
fn twiddles(n: usize) -> Vec<Complex> {
    (0..n / 2)
        .map(|k| {
            let (s, c) = maths::sin_cos(-2.0 * PI * k as f64 / n as f64);
            Complex { re: c, im: s }
        })
        .collect()
}

/// In-place iterative radix-2 transform (decimation in time) of a power-of-two length.
fn radix2(a: &mut [Complex]) {
    let n = a.len();
    let bits = n.trailing_zeros();
    for i in 0..n {
        let j = i.reverse_bits() >> (usize::BITS - bits);
        if i < j {
            a.swap(i, j);
        }
    }
    let w = twiddles(n);
    let mut len = 2;
    while len <= n {
        let stride = n / len;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let t = a[start + k + len / 2].mul(w[k * stride]);
                let u = a[start + k];
                a[start + k] = Complex { re: u.re + t.re, im: u.im + t.im };
                a[start + k + len / 2] = Complex { re: u.re - t.re, im: u.im - t.im };
            }
        }
        len *= 2;
    }
}

/// Bluestein: X_k = c_k sum_j (x_j c_j) conj(c_(k-j)) with the chirp c_k = e^(-i pi k^2 / n), a
/// convolution done by power-of-two transforms of length m >= 2n - 1.
fn bluestein(x: &[Complex]) -> Vec<Complex> {
    let n = x.len();
    let m = (2 * n - 1).next_power_of_two();
    // k^2 mod 2n keeps the chirp's angle small, and so exact to the last bits of sin and cos.
    let chirp: Vec<Complex> = (0..n as u64)
        .map(|k| {
            let (s, c) = maths::sin_cos(-PI * ((k * k) % (2 * n as u64)) as f64 / n as f64);
            Complex { re: c, im: s }
        })
        .collect();
    let mut a = vec![Complex::ZERO; m];
    for (j, (&v, &c)) in x.iter().zip(&chirp).enumerate() {
        a[j] = v.mul(c);
    }
    let mut b = vec![Complex::ZERO; m];
    b[0] = chirp[0].conj();
    for k in 1..n {
        b[k] = chirp[k].conj();
        b[m - k] = chirp[k].conj();
    }
    radix2(&mut a);
    radix2(&mut b);
    // The inverse of the product, as the conjugate of the forward transform of its conjugate.
    let mut p: Vec<Complex> = a.iter().zip(&b).map(|(u, v)| u.mul(*v).conj()).collect();
    radix2(&mut p);
    (0..n).map(|k| Complex { re: p[k].re / m as f64, im: -p[k].im / m as f64 }.mul(chirp[k])).collect()
}
