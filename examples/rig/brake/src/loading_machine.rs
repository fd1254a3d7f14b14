//! The rig's loading machine (README.md beside this crate): a torque-controlled machine run as a
//! generator, behind the torque-meter shaft and couplings. Physics only: nothing here knows FMI.
//!
//! - The machine's air-gap torque follows its set-point through a first-order torque controller.
//! - Its rotor (own inertia) hangs on the coupling: a torsional spring-damper between the
//!   gearbox's output flange, whose speed comes in, and the rotor. The torque in the coupling is
//!   what the torque meter reads and what loads the gearbox.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq)]
pub struct BrakeParameters {
    /// N m, the load the controller holds.
    pub torque_setpoint: f64,
    /// s, the torque controller's time constant.
    pub time_constant: f64,
    /// kg m^2, the machine's rotor.
    pub inertia: f64,
    /// N m/rad, torque meter shaft and couplings in series.
    pub coupling_stiffness: f64,
    /// Damping ratio of the rotor on the coupling (c = 2 zeta sqrt(k J)).
    pub coupling_damping_ratio: f64,
    /// rad/s at t = 0 (the rotor turns with the flange, the coupling unloaded).
    pub initial_speed: f64,
}

impl Default for BrakeParameters {
    fn default() -> Self {
        BrakeParameters {
            torque_setpoint: 10.0,
            time_constant: 0.05,
            inertia: 0.0087,
            coupling_stiffness: 3000.0,
            coupling_damping_ratio: 0.1,
            initial_speed: 0.0,
        }
    }
}

impl BrakeParameters {
    pub fn coupling_damping(&self) -> f64 {
        2.0 * self.coupling_damping_ratio * (self.coupling_stiffness * self.inertia).sqrt()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BrakeState {
    pub time: f64,
    /// rad, flange angle minus rotor angle.
    pub twist: f64,
    /// rad/s and rad (accumulated), rotor.
    pub rotor_speed: f64,
    pub rotor_angle: f64,
    /// N m, air-gap torque.
    pub torque: f64,
}

pub struct Brake {
    pub p: BrakeParameters,
    c: f64,
    pub state: BrakeState,
}

/// Longest internal step, s: a fiftieth of the rotor-on-coupling period at the defaults.
const MAX_SUBSTEP: f64 = 2e-4;

impl Brake {
    pub fn new(p: BrakeParameters) -> Brake {
        let c = p.coupling_damping();
        let state = BrakeState { time: 0.0, twist: 0.0, rotor_speed: p.initial_speed, rotor_angle: 0.0, torque: 0.0 };
        Brake { p, c, state }
    }

    /// The torque in the coupling at a flange speed: what loads the gearbox.
    pub fn coupling_torque(&self, s: &BrakeState, flange_speed: f64) -> f64 {
        self.p.coupling_stiffness * s.twist + self.c * (flange_speed - s.rotor_speed)
    }

    fn derivative(&self, s: &BrakeState, flange_speed: f64) -> [f64; 4] {
        let tc = self.coupling_torque(s, flange_speed);
        [
            flange_speed - s.rotor_speed,
            (tc - s.torque) / self.p.inertia,
            s.rotor_speed,
            (self.p.torque_setpoint - s.torque) / self.p.time_constant,
        ]
    }

    /// Advance by h with the flange speed held constant: RK4 substeps, smaller for a stiffer
    /// coupling than the default.
    pub fn step(&mut self, h: f64, flange_speed: f64) {
        let period = 2.0 * std::f64::consts::PI * (self.p.inertia / self.p.coupling_stiffness).sqrt();
        let max = MAX_SUBSTEP.min(period / 50.0).min(self.p.time_constant / 10.0);
        let n = (h / max).ceil().max(1.0) as usize;
        let dt = h / n as f64;
        let t0 = self.state.time;
        for _ in 0..n {
            let s = self.state;
            let add = |k: &[f64; 4], c: f64| BrakeState {
                time: s.time,
                twist: s.twist + c * k[0],
                rotor_speed: s.rotor_speed + c * k[1],
                rotor_angle: s.rotor_angle + c * k[2],
                torque: s.torque + c * k[3],
            };
            let k1 = self.derivative(&s, flange_speed);
            let k2 = self.derivative(&add(&k1, 0.5 * dt), flange_speed);
            let k3 = self.derivative(&add(&k2, 0.5 * dt), flange_speed);
            let k4 = self.derivative(&add(&k3, dt), flange_speed);
            let k: [f64; 4] = std::array::from_fn(|j| (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]) / 6.0);
            self.state = add(&k, dt);
        }
        self.state.time = t0 + h;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_torque_reaches_its_set_point_with_its_time_constant() {
        let mut b = Brake::new(BrakeParameters { initial_speed: 87.0, ..BrakeParameters::default() });
        let (tau, set) = (b.p.time_constant, b.p.torque_setpoint);
        let dt = tau / 100.0;
        for k in 1..=500 {
            b.step(dt, 87.0);
            if k % 100 == 0 {
                let n = k / 100;
                let expected = set * (1.0 - libm::exp(-(n as f64)));
                assert!((b.state.torque - expected).abs() < 1e-6 * set, "after {n} tau: {} vs {expected}", b.state.torque);
            }
        }
        // In steady state at constant speed the coupling carries the set-point to the gearbox.
        for _ in 0..20000 {
            b.step(1e-4, 87.0);
        }
        let tc = b.coupling_torque(&b.state, 87.0);
        assert!((tc - set).abs() < 1e-3 * set, "coupling torque {tc} vs set-point {set}");
        assert!((b.state.rotor_speed - 87.0).abs() < 1e-6);
    }

    #[test]
    fn the_rotor_rings_on_the_coupling_at_its_natural_frequency_and_decays() {
        // Unloaded machine, a speed step at the flange: the coupling torque oscillates at
        // sqrt(k/J) sqrt(1 - zeta^2) and decays with zeta.
        let p = BrakeParameters { torque_setpoint: 0.0, ..BrakeParameters::default() };
        let wd = (p.coupling_stiffness / p.inertia).sqrt() * (1.0 - p.coupling_damping_ratio * p.coupling_damping_ratio).sqrt();
        let mut b = Brake::new(p);
        let dt = 1e-5;
        let (mut crossings, mut last, mut first) = (0, 0.0, None);
        let mut prev = b.coupling_torque(&b.state, 10.0);
        for k in 1..=20000 {
            b.step(dt, 10.0);
            let t = b.coupling_torque(&b.state, 10.0);
            if prev > 0.0 && t <= 0.0 {
                crossings += 1;
                last = k as f64 * dt;
                first.get_or_insert(last);
            }
            prev = t;
        }
        let period = (last - first.unwrap()) / (crossings - 1) as f64;
        let expected = 2.0 * std::f64::consts::PI / wd;
        assert!((period - expected).abs() < 2e-3 * expected, "period {period} vs {expected}");
        assert!(b.coupling_torque(&b.state, 10.0).abs() < 1e-3);
    }
}
