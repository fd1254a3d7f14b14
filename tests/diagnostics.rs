//! docs/model.md §9 diagnostics on signals whose answers are known by hand.
use geardyn::diagnostics::indicators::{difference, fm0, indicators, na4, regular, residual};
use geardyn::diagnostics::*;
use geardyn::maths;
use std::f64::consts::PI;

const N: usize = 1024;

fn wave(f: impl Fn(f64) -> f64) -> Vec<f64> {
    (0..N).map(|i| f(2.0 * PI * i as f64 / N as f64)).collect()
}

/// Gaussian noise from a fixed LCG and Box–Muller: reproducible without another dependency.
fn noise(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    let mut u = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..n).map(|_| (-2.0 * maths::ln(u())).sqrt() * maths::cos(2.0 * PI * u())).collect()
}

#[test]
fn sine_moments() {
    let x = wave(|t| 3.0 * maths::sin(5.0 * t));
    assert!((rms(&x) - 3.0 / 2f64.sqrt()).abs() < 1e-12);
    assert!((kurtosis(&x) - 1.5).abs() < 1e-12);
    assert!((crest_factor(&x) - 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn one_impulse_raises_kurtosis_and_crest_as_computed_by_hand() {
    // A zero-mean spike: +a at one point. Mean a/N; kurtosis ~ N for large N.
    let mut x = vec![0.0; N];
    x[100] = 1.0;
    let m = 1.0 / N as f64;
    let m2 = maths::powi(1.0 - m, 2) + (N as f64 - 1.0) * m * m;
    let m4 = maths::powi(1.0 - m, 4) + (N as f64 - 1.0) * maths::powi(m, 4);
    assert!((kurtosis(&x) - N as f64 * m4 / (m2 * m2)).abs() < 1e-9);
    // Sine plus one impulse: kurtosis far above the sine's 1.5, crest factor up.
    let mut y = wave(|t| maths::sin(49.0 * t));
    y[300] += 10.0;
    assert!(kurtosis(&y) > 20.0 && crest_factor(&y) > 8.0);
}

#[test]
fn gaussian_noise_has_kurtosis_three() {
    let x = noise(200_000, 1);
    assert!((kurtosis(&x) - 3.0).abs() < 0.05, "{}", kurtosis(&x));
    assert!((normalised_moment(&x, 6) - 15.0).abs() < 1.0); // E z^6 = 15
}

#[test]
fn difference_signal_removes_shaft_orders_mesh_harmonics_and_two_sidebands() {
    let m = 49;
    let regular_part = wave(|t| {
        2.0 * maths::sin(t)
            + 0.5 * maths::cos(7.0 * t)
            + maths::sin(49.0 * t)
            + 0.3 * maths::cos(98.0 * t)
            + 0.2 * maths::sin(50.0 * t)
            + 0.1 * maths::sin(47.0 * t)
    });
    let d = difference(&regular_part, m);
    assert!(rms(&d) < 1e-12, "all of it is removed: {}", rms(&d));
    // Order 20 is neither: it stays untouched.
    let x = wave(|t| maths::sin(49.0 * t) + 0.25 * maths::sin(20.0 * t));
    let d = difference(&x, m);
    let expect = wave(|t| 0.25 * maths::sin(20.0 * t));
    assert!(d.iter().zip(&expect).all(|(a, b)| (a - b).abs() < 1e-12));
    // Order 52 = 49 + 3 survives the difference signal (two sidebands) but not... it is not regular.
    let x = wave(|t| maths::sin(52.0 * t));
    assert!((rms(&difference(&x, m)) - rms(&x)).abs() < 1e-12);
    assert!(rms(&regular(&x, m)) < 1e-12);
    // The residual keeps sidebands: 50 stays, 49 goes.
    let x = wave(|t| maths::sin(49.0 * t) + maths::sin(50.0 * t));
    let r = residual(&x, m);
    assert!((rms(&r) - 1.0 / 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn fm0_of_a_pure_mesh_tone_is_two() {
    let x = wave(|t| 4.0 * maths::sin(49.0 * t));
    assert!((fm0(&x, 49) - 2.0).abs() < 1e-9); // peak-to-peak 2A over amplitude A
    let x = wave(|t| maths::sin(49.0 * t) + maths::sin(98.0 * t));
    let p2p = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - x.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!((fm0(&x, 49) - p2p / 2.0).abs() < 1e-9);
}

#[test]
fn fm4_and_energy_ratio_flag_an_impulse_on_a_mesh_tone() {
    let healthy = wave(|t| maths::sin(49.0 * t) + 0.3 * maths::sin(t));
    let mut faulty = healthy.clone();
    faulty[500] += 3.0;
    let (h, f) = (indicators(&healthy, 49), indicators(&faulty, 49));
    assert!(f.fm4 > 50.0, "the difference signal of a spike is a spike: {}", f.fm4);
    assert!(f.m6a > f.fm4 && f.m8a > f.m6a);
    assert!(f.energy_ratio > 10.0 * h.energy_ratio.max(1e-9));
    assert!(f.kurtosis > h.kurtosis);
}

#[test]
fn na4_of_a_stationary_ensemble_is_about_three_and_grows_with_a_fault() {
    let runs: Vec<Vec<f64>> = (0..5).map(|k| noise(N, 10 + k)).collect();
    assert!((na4(&runs) - 3.0).abs() < 0.6, "{}", na4(&runs));
    let mut with_fault = runs.clone();
    let mut last = noise(N, 99);
    last[10] += 25.0;
    with_fault.push(last);
    assert!(na4(&with_fault) > 2.0 * na4(&runs));
}

#[test]
fn online_average_equals_the_batch_average_of_the_same_samples() {
    // A shaft turning at a wobbling speed, sampled unevenly, with a signal locked to the angle.
    let (mut t, mut a) = (0.0, 0.0);
    let (mut times, mut angles, mut values) = (vec![], vec![], vec![]);
    for i in 0..60_000 {
        let dt = 1e-5 * (1.0 + 0.3 * maths::sin((i as f64) * 0.37));
        t += dt;
        a += dt * 80.0 * (1.0 + 0.05 * maths::sin(t * 30.0));
        times.push(t);
        angles.push(a);
        values.push(maths::sin(49.0 * a) + 0.2 * maths::cos(3.0 * a) + if (a % (2.0 * PI)) < 0.01 { 1.0 } else { 0.0 });
    }
    let settle = 0.1;
    let start = angles[times.iter().position(|&x| x >= settle).unwrap()];
    let (batch, revs) = synchronous_average(&angles, &values, 512, start).unwrap();
    let mut online = OnlineSynchronousAverage::new(512, settle);
    for i in 0..times.len() {
        online.push(times[i], angles[i], values[i]);
    }
    assert_eq!(online.revolutions(), revs);
    assert!(revs >= 5, "{revs}");
    assert_eq!(online.average().unwrap(), batch, "bit for bit");
    // And the average recovers the angle-locked signal.
    let k = 3; // point index
    let expect = maths::sin(49.0 * 2.0 * PI * k as f64 / 512.0) + 0.2 * maths::cos(3.0 * 2.0 * PI * k as f64 / 512.0);
    assert!((batch[k] - expect).abs() < 2e-3, "{} vs {expect}", batch[k]);
}

#[test]
fn ensemble_mean_std_and_parallel_map_keep_order() {
    use geardyn::diagnostics::ensemble::{map_parallel, mean_std};
    let (m, s) = mean_std(&[1.0, 2.0, 3.0, 4.0]);
    assert_eq!(m, 2.5);
    assert!((s - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
    let items: Vec<u64> = (0..50).collect();
    let out = map_parallel(&items, 4, |x| x * x);
    assert_eq!(out, items.iter().map(|x| x * x).collect::<Vec<_>>());
}

/// The DFT by its definition, O(n^2), with the angle reduced exactly (k j mod n).
fn naive_dft(x: &[f64]) -> Vec<(f64, f64)> {
    let n = x.len();
    (0..n)
        .map(|k| {
            x.iter().enumerate().fold((0.0, 0.0), |(re, im), (j, &v)| {
                let (s, c) = maths::sin_cos(-2.0 * PI * ((k * j) % n) as f64 / n as f64);
                (re + v * c, im + v * s)
            })
        })
        .collect()
}

#[test]
fn the_transform_is_the_dft_for_powers_of_two_and_other_lengths_and_inverts() {
    use geardyn::diagnostics::spectrum::{forward, inverse_real};
    // Radix 2 (16, 1024) and Bluestein (others, 1023 = 3 x 11 x 31, and a prime, 17).
    for n in [1, 2, 3, 16, 17, 100, 1000, 1023, 1024] {
        let x = noise(n, n as u64);
        // Against the L2 norm: a correct transform stays near 5e-15 of it at every length up to
        // 65536; an unreduced chirp angle (Bluestein) reaches 6.5e-13 at n = 1000.
        let l2 = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let fast = forward(&x);
        for (k, (f, (re, im))) in fast.iter().zip(naive_dft(&x)).enumerate() {
            let err = (f.re - re).abs().max((f.im - im).abs());
            assert!(err < 2e-14 * l2, "n = {n}, order {k}: {f:?} against ({re}, {im}), error {err:e}");
        }
        let back = inverse_real(&fast);
        let worst = x.iter().zip(&back).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(worst < 1e-14 * peak, "n = {n}: inverse off by {worst:e}");
    }
}

#[test]
fn long_bluestein_and_radix_2_transforms_give_a_known_spectrum() {
    use geardyn::diagnostics::spectrum::forward;
    // Too long for the definition's O(n^2): sinusoids of whole orders, whose spectrum is known.
    // 65535 and 32769 take Bluestein's path (65535 points is sa.points_per_revolution's maximum
    // less one), 65536 radix 2.
    for n in [32769usize, 65535, 65536] {
        let tones = [(3usize, 1.0, 0.3), (49, 0.5, -1.1), (1234, 0.25, 2.0)];
        let x: Vec<f64> = (0..n)
            .map(|j| tones.iter().map(|&(m, a, phase)| a * maths::cos(2.0 * PI * ((m * j) % n) as f64 / n as f64 + phase)).sum())
            .collect();
        let l2 = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let spec = forward(&x);
        for (k, c) in spec.iter().enumerate() {
            // X_m = (n / 2) a e^(i phase), X_(n-m) its conjugate, every other order zero.
            let (re, im) = tones.iter().fold((0.0, 0.0), |(re, im), &(m, a, phase)| {
                let h = 0.5 * n as f64 * a;
                if k == m {
                    (re + h * maths::cos(phase), im + h * maths::sin(phase))
                } else if k == n - m {
                    (re + h * maths::cos(phase), im - h * maths::sin(phase))
                } else {
                    (re, im)
                }
            });
            // An FFT's error grows as eps log2(n) |X|_2, and |X|_2 = sqrt(n) |x|_2 (Parseval).
            let err = (c.re - re).abs().max((c.im - im).abs());
            let bound = 1e-15 * maths::log2(n as f64) * (n as f64).sqrt() * l2;
            assert!(err < bound, "n = {n}, order {k}: {c:?} against ({re}, {im}), error {err:e} > {bound:e}");
        }
    }
}

#[test]
fn the_indicators_of_the_largest_allowed_average_are_computed_in_n_log_n() {
    // 65535 points, 5 teeth (about sa.points_per_revolution's maximum, gear.teeth's minimum): with a
    // DFT sum per order this took 22 s a revolution; as a transform, well under a second. No
    // timing is asserted (the machine is shared): the test is that it finishes and is finite.
    let n = 65535; // Bluestein's path, the slower one
    let x: Vec<f64> =
        (0..n).map(|j| maths::sin(2.0 * PI * 5.0 * j as f64 / n as f64) + 0.1 * maths::sin(2.0 * PI * 3.0 * j as f64 / n as f64)).collect();
    let ind = indicators(&x, 5);
    assert!((ind.fm0 - 2.2 / 1.0).abs() < 0.05, "{ind:?}");
    assert!(ind.rms.is_finite() && ind.kurtosis.is_finite());
}
