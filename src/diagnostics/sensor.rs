//! The vibration sensor as a data-acquisition chain sees it (docs/model.md §9): an integrating
//! converter sampled on a fixed clock. Sample k is the mean of the acceleration over its sample
//! period, (v(t_k) - v(t_{k-1})) / (t_k - t_{k-1}), at t_k = k / rate. That mean is exact for the
//! model's trajectory (the velocity is the integral of the acceleration), so the samples do not
//! depend on the solver's step or on how often a master reads the outputs; the boxcar is the
//! anti-aliasing filter (|H(f)| = |sinc(f / rate)|, zero at every multiple of the rate).
//!
//! The sensor takes plain (time, angle, velocity) readings at the ends of the solver's steps. A
//! clock instant that falls inside a step (a communication step that is not a multiple of the
//! sample period) takes the velocity and angle interpolated linearly across that step.

use serde::{Deserialize, Serialize};

/// One sample: its clock index, the end of its period, the shaft angle at the middle of the
/// period (the mean of the angles at its ends: a boxcar's delay is half its length) and the mean
/// acceleration over the period.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub index: u64,
    pub time: f64,
    pub angle: f64,
    pub value: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IntegratingSensor {
    rate: f64,
    /// Index of the next clock instant.
    next: u64,
    /// The last reading (time, angle, velocity).
    prev: (f64, f64, f64),
    /// Start of the current sample period (time, angle, velocity).
    start: (f64, f64, f64),
}

/// A reading within this fraction of a sample period of a clock instant is on it: the time summed
/// over many communication steps drifts from k / rate by more than a few ulps (4e-12 s after
/// 40,000 steps of 40 us), and a sample taken one solver step late would share its master's
/// communication step with the next one, which would hide it from the outputs.
const ON_CLOCK: f64 = 1e-6;

impl IntegratingSensor {
    /// A sensor at `rate` samples per second (> 0), started from a reading at `time`.
    pub fn new(rate: f64, time: f64, angle: f64, velocity: f64) -> Self {
        let next = (time * rate * (1.0 + f64::EPSILON)).floor() as u64 + 1;
        IntegratingSensor { rate, next, prev: (time, angle, velocity), start: (time, angle, velocity) }
    }

    /// Time of clock instant k: the same division in every language, so Python's t_k equals it.
    pub fn instant(&self, k: u64) -> f64 {
        k as f64 / self.rate
    }

    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Take the reading at the end of a solver step; `emit` gets every sample completed by it.
    pub fn push(&mut self, time: f64, angle: f64, velocity: f64, mut emit: impl FnMut(Sample)) {
        let (t0, a0, v0) = self.prev;
        let period = 1.0 / self.rate;
        // A step can complete at most the instants within it: a bound, so a corrupt state cannot
        // make the loop run away.
        let span = (time - t0) * self.rate;
        if span.is_finite() && (0.0..1e9).contains(&span) {
            for _ in 0..span as u64 + 2 {
                let tk = self.instant(self.next);
                if tk > time + ON_CLOCK * period {
                    break;
                }
                let (ak, vk) = if tk >= time - ON_CLOCK * period || time <= t0 {
                    (angle, velocity)
                } else {
                    let f = (tk - t0) / (time - t0);
                    (a0 + (angle - a0) * f, v0 + (velocity - v0) * f)
                };
                let (ts, as_, vs) = self.start;
                let sample = Sample { index: self.next, time: tk, angle: 0.5 * (as_ + ak), value: (vk - vs) / (tk - ts) };
                emit(sample);
                self.start = (tk, ak, vk);
                self.next += 1;
            }
        }
        self.prev = (time, angle, velocity);
    }

    /// Whether a restored sensor is one this code could have built at `rate`, with its last
    /// reading at the model's `time`.
    pub fn check(&self, rate: f64, time: f64) -> Result<(), String> {
        let finite = |t: &(f64, f64, f64)| t.0.is_finite() && t.1.is_finite() && t.2.is_finite();
        let (period, next) = (1.0 / rate, self.instant(self.next));
        let tol = ON_CLOCK * period;
        // The last reading is the model's time; the period starts at the last instant (or at the
        // start of the run) and at most ON_CLOCK after that reading; the next instant comes after
        // it, and no instant before the last reading was skipped.
        let last_instant = if self.next > 0 { self.instant(self.next - 1) } else { f64::NEG_INFINITY };
        if self.rate != rate
            || !finite(&self.prev)
            || !finite(&self.start)
            || (self.prev.0 - time).abs() > tol
            || self.start.0 > self.prev.0 + tol
            || self.start.0 + tol < last_instant
            || next <= self.start.0
            || next + tol < self.prev.0
        {
            return Err("sensor in the state is inconsistent".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maths;

    fn run(rate: f64, steps: &[f64], v: impl Fn(f64) -> f64) -> Vec<Sample> {
        let mut s = IntegratingSensor::new(rate, 0.0, 0.0, v(0.0));
        let mut out = vec![];
        for &t in steps {
            s.push(t, 10.0 * t, v(t), |x| out.push(x));
        }
        out
    }

    #[test]
    fn a_sample_is_the_mean_acceleration_over_its_period_whatever_the_step_grid() {
        // v = sin(w t): the mean of the acceleration over [a, b] is (sin(wb) - sin(wa)) / (b - a).
        let w = 2.0 * std::f64::consts::PI * 3000.0;
        let v = |t: f64| maths::sin(w * t);
        let fine: Vec<f64> = (1..=1000).map(|k| k as f64 * 8e-6).collect();
        let coarse: Vec<f64> = (1..=200).map(|k| k as f64 * 4e-5).collect();
        let (a, b) = (run(25_000.0, &fine, v), run(25_000.0, &coarse, v));
        assert_eq!(a.len(), 200);
        assert_eq!(b.len(), 200);
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.index, y.index);
            let exact = (v(x.time) - v(x.time - 4e-5)) / 4e-5;
            assert!((x.value - exact).abs() < 1e-9 * w, "{} {}", x.value, exact);
            assert!((x.value - y.value).abs() < 1e-9 * w);
            // The angle of the middle of the period.
            assert!((x.angle - 10.0 * (x.time - 2e-5)).abs() < 1e-12);
        }
    }

    #[test]
    fn instants_inside_a_step_are_interpolated_and_none_is_skipped_or_repeated() {
        // Steps of 7.8125e-6 s (an 8 kHz master) against a 25 kHz clock; velocity linear in t, so
        // the interpolation is exact and every sample is the constant acceleration 5.
        let steps: Vec<f64> = (1..=512).map(|k| k as f64 * 7.8125e-6).collect();
        let out = run(25_000.0, &steps, |t| 5.0 * t);
        assert_eq!(out.len(), 100);
        for (k, s) in out.iter().enumerate() {
            assert_eq!(s.index, k as u64 + 1);
            assert!((s.value - 5.0).abs() < 1e-9);
            // The angle (10 t) interpolated at the period's ends, placed at its middle.
            assert!((s.angle - 10.0 * (s.time - 2e-5)).abs() < 1e-12, "{} {}", s.angle, s.time);
        }
    }

    #[test]
    fn a_sensor_taken_mid_run_passes_its_own_check_and_a_tampered_one_does_not() {
        let mut s = IntegratingSensor::new(25_000.0, 0.0, 0.0, 0.0);
        for k in 1..=1003 {
            // Step ends a hair past the instants, as summed communication times leave them.
            let t = k as f64 * 8e-6 * (1.0 + 1e-13);
            s.push(t, t, t, |_| {});
            assert!(s.check(25_000.0, t).is_ok(), "step {k}");
        }
        let t = s.prev.0;
        assert!(s.check(50_000.0, t).is_err());
        assert!(s.check(25_000.0, t + 1e-3).is_err(), "a sensor from another time");
        let mut behind = s.clone();
        behind.next -= 3;
        assert!(behind.check(25_000.0, t).is_err(), "instants before the last reading never taken");
        let mut skipped = s.clone();
        skipped.next += 1;
        assert!(skipped.check(25_000.0, t).is_err(), "an instant skipped");
        let mut ahead = s.clone();
        ahead.next += 1;
        ahead.start.0 = ahead.instant(ahead.next);
        assert!(ahead.check(25_000.0, t).is_err());
    }

    #[test]
    fn a_corrupt_time_does_not_run_away() {
        let mut s = IntegratingSensor::new(25_000.0, 0.0, 0.0, 0.0);
        let mut n = 0;
        s.push(1e300, 0.0, 0.0, |_| n += 1);
        s.push(f64::NAN, 0.0, 0.0, |_| n += 1);
        assert_eq!(n, 0);
    }
}
