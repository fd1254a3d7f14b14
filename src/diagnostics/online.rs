//! The synchronous average computed online, sample by sample, in the angle domain (docs/model.md §9).
//! It resamples exactly as `synchronous_average` does: the same grid angles, the same linear
//! interpolation between the samples around each, the same summation order; so an online result
//! equals the batch result of the same samples.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

use super::grid_angle;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OnlineSynchronousAverage {
    points: usize,
    settle_time: f64,
    /// First revolution (index of the whole revolution of the angle) averaged; None before settling.
    first: Option<i64>,
    /// Next grid point: revolution (counted from `first`) and point within it.
    rev: usize,
    point: usize,
    current: Vec<f64>,
    sums: Vec<f64>,
    revolutions: usize,
    prev: Option<(f64, f64)>,
    /// Samples inside the averaging window, those of them flagged, and the flagged fraction at
    /// the last whole revolution.
    counted: u64,
    flagged: u64,
    fraction: f64,
}

impl OnlineSynchronousAverage {
    pub fn new(points: usize, settle_time: f64) -> Self {
        OnlineSynchronousAverage {
            points,
            settle_time,
            first: None,
            rev: 0,
            point: 0,
            current: vec![0.0; points],
            sums: vec![0.0; points],
            revolutions: 0,
            prev: None,
            counted: 0,
            flagged: 0,
            fraction: 0.0,
        }
    }

    /// `push`, with a flag per sample (e.g. the drive flank in contact) whose share of the
    /// samples inside the averaging window `flag_fraction` reports.
    pub fn push_flagged(&mut self, time: f64, angle: f64, value: f64, flag: bool) {
        let before = self.revolutions;
        self.push(time, angle, value);
        self.count_flag(angle, flag, before);
    }

    /// Count one flagged or unflagged instant at `angle` towards `flag_fraction`, where the
    /// flags are read at other instants than the samples (the sensor's clock against the
    /// solver's steps). `revolutions_before` is `revolutions()` before this instant's samples
    /// were pushed: the fraction is taken when a whole revolution completes.
    pub fn count_flag(&mut self, angle: f64, flag: bool, revolutions_before: usize) {
        if let Some(first) = self.first {
            if angle >= 2.0 * PI * first as f64 {
                self.counted += 1;
                self.flagged += flag as u64;
            }
        }
        if self.revolutions != revolutions_before && self.counted > 0 {
            self.fraction = self.flagged as f64 / self.counted as f64;
        }
    }

    /// Share of flagged samples in the averaging window at its last whole revolution (0 before,
    /// as the indicators are).
    pub fn flag_fraction(&self) -> f64 {
        self.fraction
    }

    /// Take one sample of the signal at a time and shaft angle (angles increasing).
    pub fn push(&mut self, time: f64, angle: f64, value: f64) {
        if self.first.is_none() {
            // The first sample at or after the settling time fixes the first whole revolution.
            if time + 1e-12 * time.abs().max(1.0) >= self.settle_time {
                self.first = Some((angle / (2.0 * PI)).ceil() as i64);
            } else {
                self.prev = Some((angle, value));
                return;
            }
        }
        let first = self.first.unwrap();
        if let Some((a0, v0)) = self.prev {
            // One sample can pass at most the grid points between a0 and angle: a bound on the
            // loop, so no state, however corrupt, makes it run longer than that.
            let span = (angle - a0) / (2.0 * PI) * self.points as f64;
            if angle > a0 && span.is_finite() && span < 1e9 {
                for _ in 0..span as u64 + 2 {
                    let target = grid_angle(first, self.rev, self.point, self.points);
                    if target > angle {
                        break;
                    }
                    if target > a0 {
                        let f = (target - a0) / (angle - a0);
                        self.current[self.point] = v0 + (value - v0) * f;
                    } else {
                        // Before the first sample after settling: only reachable for the very
                        // first grid point when the settling sample lies on it.
                        self.current[self.point] = v0;
                    }
                    self.point += 1;
                    if self.point == self.points {
                        for (s, c) in self.sums.iter_mut().zip(&self.current) {
                            *s += *c;
                        }
                        self.revolutions += 1;
                        self.point = 0;
                        self.rev += 1;
                    }
                }
            }
        }
        self.prev = Some((angle, value));
    }

    pub fn revolutions(&self) -> usize {
        self.revolutions
    }

    pub fn points(&self) -> usize {
        self.points
    }

    /// Whether a restored average is one this code could have built with `points` points.
    pub fn check(&self, points: usize) -> Result<(), String> {
        let finite = |x: &f64| x.is_finite();
        if self.points != points || self.current.len() != points || self.sums.len() != points || self.point >= points {
            return Err(format!("synchronous average of {} points in the state, {points} expected", self.points));
        }
        if !(self.current.iter().all(finite) && self.sums.iter().all(finite) && self.settle_time.is_finite()) {
            return Err("synchronous average in the state is not finite".into());
        }
        if self.prev.is_some_and(|(a, v)| !(a.is_finite() && v.is_finite()))
            || self.revolutions > self.rev
            || self.flagged > self.counted
            || !(0.0..=1.0).contains(&self.fraction)
        {
            return Err("synchronous average in the state is inconsistent".into());
        }
        Ok(())
    }

    /// The average over the whole revolutions so far (None before the first).
    pub fn average(&self) -> Option<Vec<f64>> {
        (self.revolutions > 0).then(|| self.sums.iter().map(|s| s / self.revolutions as f64).collect())
    }
}
