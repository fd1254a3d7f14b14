//! An inverter-fed induction motor with a PI speed controller (README.md beside this crate).
//! Physics only: nothing here knows of FMI.
//!
//! - Torque-slip: Kloss's characteristic in the rotor (slip) angular frequency w_r,
//!   T = 2 T_b x / (1 + x^2), x = w_r / w_rb, exact at constant flux, where the torque depends on
//!   the slip frequency alone. Above the base frequency (field weakening) T_b falls as
//!   (f_base / f_s)^2.
//! - The inverter sets the slip frequency for the torque the speed controller asks (the stable
//!   branch of the characteristic, never past breakdown); the rotor follows with a first-order lag.
//! - A PI speed loop on the measured rotor speed with a torque limit and conditional integration
//!   (no wind-up), tracking a set-point ramp as a drive's acceleration ramp does, with the ramp's
//!   acceleration torque fed forward (the inertia a drive is commissioned with), so that the PI
//!   only corrects and the speed does not overshoot at the end of the ramp.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq)]
pub struct MotorParameters {
    /// rad/s, the speed the drive holds after its ramp.
    pub speed_setpoint: f64,
    /// s, the set-point ramp from 0 (0: a step).
    pub ramp_time: f64,
    /// kg m^2, rotor.
    pub inertia: f64,
    /// W and rad/s at the rated point on the 50 Hz mains (the nameplate).
    pub rated_power: f64,
    pub rated_speed: f64,
    /// Hz.
    pub rated_frequency: f64,
    pub pole_pairs: u32,
    /// Breakdown over rated torque (catalogue T_b / T_N).
    pub breakdown_ratio: f64,
    /// Hz, end of the constant-flux range of the inverter's V/f characteristic.
    pub base_frequency: f64,
    /// s, lag of the slip frequency behind the inverter's command.
    pub slip_time_constant: f64,
    /// kg m^2, inertia of the acceleration feed-forward: rotor and driven train, as commissioned.
    pub feedforward_inertia: f64,
    /// N m s/rad and N m/rad.
    pub kp: f64,
    pub ki: f64,
    /// N m, the drive's torque limit (below breakdown).
    pub torque_limit: f64,
    /// rad/s at t = 0.
    pub initial_speed: f64,
}

impl Default for MotorParameters {
    /// A 3 kW, 4-pole, 50 Hz motor of frame 100L (docs in README.md), inverter-fed to 40 rps.
    fn default() -> Self {
        let two_pi = 2.0 * std::f64::consts::PI;
        MotorParameters {
            speed_setpoint: two_pi * 40.0,
            ramp_time: 0.5,
            inertia: 0.0087,
            rated_power: 3000.0,
            rated_speed: 1430.0 * two_pi / 60.0,
            rated_frequency: 50.0,
            pole_pairs: 2,
            breakdown_ratio: 3.0,
            base_frequency: 87.0,
            slip_time_constant: 0.01,
            // Rotor plus GearDyn's set A reduced to the input shaft: J_p + (J_g + J_brake) (z_p/z_g)^2.
            feedforward_inertia: 0.0087 + 6.0e-5 + (2.6e-3 + 4.5e-3) * (17.0f64 / 49.0) * (17.0f64 / 49.0),
            kp: 0.4,
            ki: 4.0,
            torque_limit: 40.0,
            initial_speed: 0.0,
        }
    }
}

impl MotorParameters {
    pub fn rated_torque(&self) -> f64 {
        self.rated_power / self.rated_speed
    }
    pub fn breakdown_torque(&self) -> f64 {
        self.breakdown_ratio * self.rated_torque()
    }
    /// Rotor angular frequency at breakdown, rad/s, from the rated point on Kloss's curve.
    pub fn breakdown_slip_frequency(&self) -> f64 {
        let rated_slip_frequency = 2.0 * std::f64::consts::PI * self.rated_frequency - self.pole_pairs as f64 * self.rated_speed;
        rated_slip_frequency / stable_root(1.0 / self.breakdown_ratio)
    }
}

/// x of 2x/(1+x^2) = r on the stable branch |x| <= 1, written so that it is exact near 0.
fn stable_root(r: f64) -> f64 {
    r / (1.0 + (1.0 - r * r).sqrt())
}

/// Kloss's torque at slip frequency w_r for breakdown torque t_b at w_rb.
pub fn kloss(w_r: f64, t_b: f64, w_rb: f64) -> f64 {
    let x = w_r / w_rb;
    2.0 * t_b * x / (1.0 + x * x)
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MotorState {
    pub time: f64,
    /// rad/s and rad (accumulated), rotor.
    pub speed: f64,
    pub angle: f64,
    /// rad/s, rotor (slip) angular frequency.
    pub slip_frequency: f64,
    /// N m, the speed controller's integral.
    pub integral: f64,
}

/// What the motor reports besides its state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotorReadings {
    pub speed_reference: f64,
    pub torque_command: f64,
    pub electromagnetic_torque: f64,
    pub stator_frequency: f64,
    pub breakdown_torque_now: f64,
}

pub struct Motor {
    pub p: MotorParameters,
    w_rb: f64,
    pub state: MotorState,
}

/// Longest internal step, s: a hundredth of the slip lag by default, so RK4 is exact to far below
/// the controller's own errors.
const MAX_SUBSTEP: f64 = 1e-4;

impl Motor {
    pub fn new(p: MotorParameters) -> Motor {
        let w_rb = p.breakdown_slip_frequency();
        let state = MotorState { time: 0.0, speed: p.initial_speed, angle: 0.0, slip_frequency: 0.0, integral: 0.0 };
        Motor { p, w_rb, state }
    }

    pub fn speed_reference(&self, t: f64) -> f64 {
        let p = &self.p;
        if p.ramp_time <= 0.0 {
            p.speed_setpoint
        } else {
            p.speed_setpoint * (t / p.ramp_time).clamp(0.0, 1.0)
        }
    }

    /// Slope of the speed reference (the ramp's acceleration), rad/s^2.
    fn reference_slope(&self, t: f64) -> f64 {
        let p = &self.p;
        if p.ramp_time > 0.0 && (0.0..p.ramp_time).contains(&t) {
            p.speed_setpoint / p.ramp_time
        } else {
            0.0
        }
    }

    /// Breakdown torque at the stator frequency of (speed, slip frequency): constant up to the
    /// base frequency, falling as (f_base / f_s)^2 in field weakening.
    fn breakdown_torque_at(&self, speed: f64, w_r: f64) -> f64 {
        let f_s = (self.p.pole_pairs as f64 * speed + w_r).abs() / (2.0 * std::f64::consts::PI);
        let weak = if f_s > self.p.base_frequency { (self.p.base_frequency / f_s) * (self.p.base_frequency / f_s) } else { 1.0 };
        self.p.breakdown_torque() * weak
    }

    /// The controller's torque command (limited) and whether the integral may grow, at a state.
    fn control(&self, t: f64, s: &MotorState) -> (f64, f64) {
        let e = self.speed_reference(t) - s.speed;
        let raw = self.p.kp * e + s.integral + self.p.feedforward_inertia * self.reference_slope(t);
        let lim = self.p.torque_limit;
        let cmd = raw.clamp(-lim, lim);
        // Conditional integration: hold the integral while saturated in the error's direction.
        let d_int = if (raw > lim && e > 0.0) || (raw < -lim && e < 0.0) { 0.0 } else { self.p.ki * e };
        (cmd, d_int)
    }

    fn derivative(&self, t: f64, s: &MotorState, shaft_torque: f64) -> [f64; 4] {
        let (cmd, d_int) = self.control(t, s);
        let t_b = self.breakdown_torque_at(s.speed, s.slip_frequency);
        // The inverter never commands past breakdown: 95 % of it at most.
        let r = (cmd / t_b).clamp(-0.95, 0.95);
        let w_cmd = self.w_rb * stable_root(r);
        let torque = kloss(s.slip_frequency, t_b, self.w_rb);
        [(torque - shaft_torque) / self.p.inertia, s.speed, (w_cmd - s.slip_frequency) / self.p.slip_time_constant, d_int]
    }

    /// Advance by h with the shaft torque (the load the rotor feels) held constant: RK4 substeps.
    pub fn step(&mut self, h: f64, shaft_torque: f64) {
        let n = (h / MAX_SUBSTEP).ceil().max(1.0) as usize;
        let dt = h / n as f64;
        let t0 = self.state.time;
        for i in 0..n {
            let t = t0 + i as f64 * dt;
            let s = self.state;
            let add = |k: &[f64; 4], c: f64| MotorState {
                time: s.time,
                speed: s.speed + c * k[0],
                angle: s.angle + c * k[1],
                slip_frequency: s.slip_frequency + c * k[2],
                integral: s.integral + c * k[3],
            };
            let k1 = self.derivative(t, &s, shaft_torque);
            let k2 = self.derivative(t + 0.5 * dt, &add(&k1, 0.5 * dt), shaft_torque);
            let k3 = self.derivative(t + 0.5 * dt, &add(&k2, 0.5 * dt), shaft_torque);
            let k4 = self.derivative(t + dt, &add(&k3, dt), shaft_torque);
            let k: [f64; 4] = std::array::from_fn(|j| (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]) / 6.0);
            self.state = add(&k, dt);
        }
        self.state.time = t0 + h;
    }

    pub fn readings(&self) -> MotorReadings {
        let s = &self.state;
        let (cmd, _) = self.control(s.time, s);
        let t_b = self.breakdown_torque_at(s.speed, s.slip_frequency);
        MotorReadings {
            speed_reference: self.speed_reference(s.time),
            torque_command: cmd,
            electromagnetic_torque: kloss(s.slip_frequency, t_b, self.w_rb),
            stator_frequency: (self.p.pole_pairs as f64 * s.speed + s.slip_frequency) / (2.0 * std::f64::consts::PI),
            breakdown_torque_now: t_b,
        }
    }

    /// Torque at slip frequency w_r at constant flux (the catalogue's torque-slip curve).
    pub fn torque_at_slip_frequency(&self, w_r: f64) -> f64 {
        kloss(w_r, self.p.breakdown_torque(), self.w_rb)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs the motor against a constant load for `seconds` in 1 ms steps.
    fn run(load: f64, seconds: f64) -> Motor {
        let mut m = Motor::new(MotorParameters::default());
        for _ in 0..(seconds / 1e-3).round() as usize {
            m.step(1e-3, load);
        }
        m
    }

    #[test]
    fn steady_speed_under_a_constant_load_is_the_set_point() {
        for load in [0.0, 3.47, 15.0, -5.0] {
            let m = run(load, 3.0);
            let set = m.p.speed_setpoint;
            let rel = (m.state.speed - set).abs() / set;
            assert!(rel < 1e-3, "load {load} N m: speed {} vs set-point {set} ({:.2e})", m.state.speed, rel);
            // ... and the rotor then produces the load torque.
            let t = m.readings().electromagnetic_torque;
            assert!((t - load).abs() < 1e-2 * load.abs().max(1.0), "torque {t} for load {load}");
        }
    }

    #[test]
    fn the_torque_slip_curve_peaks_at_the_breakdown_torque() {
        let m = Motor::new(MotorParameters::default());
        let w_rb = m.p.breakdown_slip_frequency();
        let (mut best, mut at) = (f64::MIN, 0.0);
        for i in 1..20000 {
            let w = i as f64 * 0.05;
            let t = m.torque_at_slip_frequency(w);
            if t > best {
                (best, at) = (t, w);
            }
        }
        let t_b = m.p.breakdown_torque();
        assert!((best - t_b).abs() < 1e-6 * t_b, "peak {best} vs breakdown {t_b}");
        assert!((at - w_rb).abs() < 0.05, "peak at {at} rad/s vs {w_rb}");
        // The rated point lies on the curve: rated torque at the rated slip frequency.
        let rated_w = 2.0 * std::f64::consts::PI * 50.0 - 2.0 * m.p.rated_speed;
        assert!((m.torque_at_slip_frequency(rated_w) - m.p.rated_torque()).abs() < 1e-9 * m.p.rated_torque());
    }

    #[test]
    fn the_torque_limit_holds_and_the_integral_does_not_wind_up() {
        // A load beyond the limit stalls the drive at the limit torque; removing it, the speed
        // recovers without the overshoot a wound-up integral would give.
        let mut m = Motor::new(MotorParameters { ramp_time: 0.0, ..MotorParameters::default() });
        for _ in 0..1000 {
            m.step(1e-3, 50.0);
        }
        assert!((m.readings().torque_command - m.p.torque_limit).abs() < 1e-9);
        assert!(m.readings().electromagnetic_torque <= m.p.torque_limit + 1e-6);
        let mut peak = f64::MIN;
        for _ in 0..3000 {
            m.step(1e-3, 0.0);
            peak = peak.max(m.state.speed);
        }
        assert!(peak < 1.1 * m.p.speed_setpoint, "overshoot to {peak}");
    }
}
