//! Motor.fmu: the rig's drive (an inverter-fed induction motor with a PI speed loop) as an FMI 2.0
//! Co-Simulation FMU on the generic layer. Input: the shaft torque the rotor feels; output: its
//! speed. The physics is in `induction_motor`; this file is the variable table and the adapter.

pub mod induction_motor;

use fmi_layer::global::Global;
use fmi_layer::{
    Capabilities, Causality, CoSimulation, ModelError, ModelInfo, Start, Unit, Value, Values, VarType, Variability, Variable, VariableTable,
};
use induction_motor::{Motor, MotorParameters, MotorState};

use Causality::{CalculatedParameter as Calc, Input, Output, Parameter as Par};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

pub static INFO: ModelInfo = ModelInfo {
    model_name: "Motor",
    model_identifier: "Motor",
    description: "Inverter-fed induction motor (3 kW, 4 poles, 50 Hz) with a PI speed controller and a torque limit",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!("GearDyn rig ", env!("CARGO_PKG_VERSION"), " (Rust, fmi-layer)"),
    default_experiment: (0.0, 2.0, 1e-4),
    log_categories: &[
        ("logStatusError", "errors: refused values and calls"),
        ("logStatusDiscard", "status requests that are not provided"),
        ("logAll", "instantiation, initialisation"),
    ],
    units: &[
        Unit { name: "rad/s", kg: 0, m: 0, s: -1, rad: 1, display: &[("rpm", 60.0 / TWO_PI)] },
        Unit { name: "rad", kg: 0, m: 0, s: 0, rad: 1, display: &[("deg", 180.0 / std::f64::consts::PI)] },
        Unit { name: "N.m", kg: 1, m: 2, s: -2, rad: 0, display: &[] },
        Unit { name: "N.m.s/rad", kg: 1, m: 2, s: -1, rad: -1, display: &[] },
        Unit { name: "N.m/rad", kg: 1, m: 2, s: -2, rad: -1, display: &[] },
        Unit { name: "kg.m2", kg: 1, m: 2, s: 0, rad: 0, display: &[] },
        Unit { name: "W", kg: 1, m: 2, s: -3, rad: 0, display: &[("kW", 1e-3)] },
        Unit { name: "Hz", kg: 0, m: 0, s: -1, rad: 0, display: &[] },
        Unit { name: "s", kg: 0, m: 0, s: 1, rad: 0, display: &[("ms", 1e3)] },
    ],
    enum_types: &[],
    capabilities: Capabilities::ALL,
    state_magic: *b"RIGMOTR\0",
};

/// Real parameters: (name, where it goes in the parameter struct).
type Setter = fn(&mut MotorParameters, f64);

const PARAMS: &[(&str, Setter)] = &[
    ("speed_setpoint", |p, x| p.speed_setpoint = x),
    ("ramp_time", |p, x| p.ramp_time = x),
    ("inertia", |p, x| p.inertia = x),
    ("rated_power", |p, x| p.rated_power = x),
    ("rated_speed", |p, x| p.rated_speed = x),
    ("rated_frequency", |p, x| p.rated_frequency = x),
    ("breakdown_ratio", |p, x| p.breakdown_ratio = x),
    ("base_frequency", |p, x| p.base_frequency = x),
    ("slip_time_constant", |p, x| p.slip_time_constant = x),
    ("feedforward_inertia", |p, x| p.feedforward_inertia = x),
    ("kp", |p, x| p.kp = x),
    ("ki", |p, x| p.ki = x),
    ("torque_limit", |p, x| p.torque_limit = x),
    ("initial_speed", |p, x| p.initial_speed = x),
];

fn rows() -> Vec<Variable> {
    let d = MotorParameters::default();
    vec![
        Variable::real(
            "shaft_torque",
            1,
            Input,
            0.0,
            "N.m",
            "torque the shaft takes from the rotor (the drivetrain's reaction at the motor flange)",
        )
        .range(-1e4, 1e4),
        Variable::real("speed_setpoint", 10, Par, d.speed_setpoint, "rad/s", "speed the drive holds after its ramp")
            .display("rpm")
            .range(-1000.0, 1000.0),
        Variable::real("ramp_time", 11, Par, d.ramp_time, "s", "set-point ramp from 0 to the set-point (0: a step)").range(0.0, 100.0),
        Variable::real("inertia", 12, Par, d.inertia, "kg.m2", "rotor inertia (catalogue)").range(1e-5, 10.0),
        Variable::real("rated_power", 13, Par, d.rated_power, "W", "rated output power (nameplate)").display("kW").range(1.0, 1e6),
        Variable::real("rated_speed", 14, Par, d.rated_speed, "rad/s", "rated speed on the mains (nameplate)")
            .display("rpm")
            .range(1.0, 1000.0),
        Variable::real("rated_frequency", 15, Par, d.rated_frequency, "Hz", "mains frequency of the rated point").range(1.0, 400.0),
        Variable {
            name: "pole_pairs",
            vr: 16,
            ty: VarType::Integer,
            causality: Par,
            variability: Variability::Fixed,
            start: Start::Integer(d.pole_pairs as i32),
            unit: None,
            display_unit: None,
            min: Some(1.0),
            max: Some(12.0),
            description: "pole pairs (2: a 4-pole motor)",
        },
        Variable::real("breakdown_ratio", 17, Par, d.breakdown_ratio, "", "breakdown over rated torque, T_b / T_N (catalogue)")
            .range(1.1, 10.0),
        Variable::real(
            "base_frequency",
            18,
            Par,
            d.base_frequency,
            "Hz",
            "end of the inverter's constant-flux range (87 Hz: a 230 V delta winding on a 400 V inverter)",
        )
        .range(1.0, 1000.0),
        Variable::real("slip_time_constant", 19, Par, d.slip_time_constant, "s", "lag of the slip frequency behind the inverter's command")
            .display("ms")
            .range(1e-5, 10.0),
        Variable::real("kp", 20, Par, d.kp, "N.m.s/rad", "speed controller: proportional gain").range(0.0, 1e4),
        Variable::real("ki", 21, Par, d.ki, "N.m/rad", "speed controller: integral gain").range(0.0, 1e6),
        Variable::real("torque_limit", 22, Par, d.torque_limit, "N.m", "drive torque limit (kept below breakdown)").range(0.0, 1e5),
        Variable::real(
            "feedforward_inertia",
            24,
            Par,
            d.feedforward_inertia,
            "kg.m2",
            "inertia of the ramp's acceleration feed-forward (rotor and driven train, as commissioned)",
        )
        .range(0.0, 100.0),
        Variable::real("initial_speed", 23, Par, d.initial_speed, "rad/s", "rotor speed at the start")
            .display("rpm")
            .range(-1000.0, 1000.0),
        Variable::real("rated_torque", 30, Calc, 0.0, "N.m", "rated torque, rated_power / rated_speed"),
        Variable::real("breakdown_torque", 31, Calc, 0.0, "N.m", "breakdown (pull-out) torque at constant flux"),
        Variable::real(
            "breakdown_slip_frequency",
            32,
            Calc,
            0.0,
            "rad/s",
            "rotor angular frequency at breakdown, from the rated point on Kloss's curve",
        ),
        Variable::real("speed", 100, Output, 0.0, "rad/s", "rotor (shaft) speed").display("rpm"),
        Variable::real("angle", 101, Output, 0.0, "rad", "rotor angle, accumulated"),
        Variable::real("electromagnetic_torque", 102, Output, 0.0, "N.m", "air-gap torque"),
        Variable::real("torque_command", 103, Output, 0.0, "N.m", "speed controller's torque command, limited"),
        Variable::real("speed_reference", 104, Output, 0.0, "rad/s", "ramped set-point").display("rpm"),
        Variable::real("stator_frequency", 105, Output, 0.0, "Hz", "inverter output frequency"),
        Variable::real("shaft_power", 106, Output, 0.0, "W", "shaft_torque x speed: power delivered to the drivetrain").display("kW"),
    ]
}

static TABLE: Global<VariableTable> = Global::new();

pub struct MotorFmu {
    motor: Motor,
    shaft_torque: f64,
}

fn parameters(values: &Values) -> Result<MotorParameters, ModelError> {
    let t = MotorFmu::table();
    let mut p = MotorParameters::default();
    for (name, set) in PARAMS {
        set(&mut p, values.real(t.index(name)));
    }
    p.pole_pairs = values.integer(t.index("pole_pairs")) as u32;
    // The rated point must lie below synchronous speed: a positive rated slip.
    let sync = TWO_PI * p.rated_frequency / p.pole_pairs as f64;
    if p.rated_speed >= sync {
        return Err(ModelError::OutOfRange {
            name: "rated_speed".into(),
            value: p.rated_speed.to_string(),
            allowed: format!("< {sync} rad/s (synchronous speed of {} Hz, {} pole pairs)", p.rated_frequency, p.pole_pairs),
            reason: "an induction motor's rated point has positive slip".into(),
        });
    }
    if p.torque_limit >= 0.95 * p.breakdown_torque() {
        return Err(ModelError::OutOfRange {
            name: "torque_limit".into(),
            value: p.torque_limit.to_string(),
            allowed: format!("< {} N m (95 % of the breakdown torque)", 0.95 * p.breakdown_torque()),
            reason: String::new(),
        });
    }
    Ok(p)
}

impl CoSimulation for MotorFmu {
    /// The motor's state and the shaft torque of the last step (for shaft_power).
    type Snapshot = (MotorState, f64);
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn table() -> &'static VariableTable {
        TABLE.get_or_init(|| VariableTable::owning(rows()))
    }
    fn build(values: &Values) -> Result<Self, ModelError> {
        let t = Self::table();
        Ok(MotorFmu { motor: Motor::new(parameters(values)?), shaft_torque: values.real(t.index("shaft_torque")) })
    }
    fn publish(&self, values: &mut Values) {
        let t = Self::table();
        let (p, s, r) = (&self.motor.p, &self.motor.state, self.motor.readings());
        for (name, x) in [
            ("rated_torque", p.rated_torque()),
            ("breakdown_torque", p.breakdown_torque()),
            ("breakdown_slip_frequency", p.breakdown_slip_frequency()),
            ("speed", s.speed),
            ("angle", s.angle),
            ("electromagnetic_torque", r.electromagnetic_torque),
            ("torque_command", r.torque_command),
            ("speed_reference", r.speed_reference),
            ("stator_frequency", r.stator_frequency),
            ("shaft_power", self.shaft_torque * s.speed),
        ] {
            values.set(t.index(name), Value::Real(x));
        }
    }
    fn do_step(&mut self, h: f64, values: &Values) -> Result<(), ModelError> {
        self.shaft_torque = values.real(Self::table().index("shaft_torque"));
        self.motor.step(h, self.shaft_torque);
        let s = &self.motor.state;
        if !(s.speed.is_finite() && s.slip_frequency.is_finite() && s.integral.is_finite()) {
            return Err(ModelError::StepFailed(format!("the motor state went non-finite at t = {} s", s.time)));
        }
        Ok(())
    }
    fn snapshot(&self) -> (MotorState, f64) {
        (self.motor.state, self.shaft_torque)
    }
    fn restore(&mut self, (s, torque): &(MotorState, f64)) -> Result<(), ModelError> {
        let all = [s.time, s.speed, s.angle, s.slip_frequency, s.integral, *torque];
        if all.iter().any(|x| !x.is_finite()) || s.time < 0.0 {
            return Err(ModelError::BadState(format!("motor state {s:?} (shaft torque {torque}) is not finite")));
        }
        self.motor.state = *s;
        self.shaft_torque = *torque;
        Ok(())
    }
    unsafe fn unload() {
        // SAFETY: called once at unload (the caller's contract); nothing uses the table after.
        unsafe { TABLE.free() };
    }
}

/// modelDescription.xml of Motor.fmu.
pub fn model_description() -> String {
    fmi_layer::fmi2::model_description::<MotorFmu>()
}

/// modelDescription.xml of the FMI 3.0 FMU (the same binary).
pub fn model_description_fmi3() -> String {
    fmi_layer::fmi3::model_description::<MotorFmu>()
}

/// documentation/index.html of Motor.fmu.
pub fn documentation() -> String {
    fmi_layer::documentation::<MotorFmu>(
        "<p>The drive of GearDyn's test rig: a 3 kW, 4-pole, 50 Hz induction motor of frame 100L, inverter-fed \
         to 40 rps, with a PI speed controller and a torque limit. Kloss's torque-slip characteristic, a first-order \
         slip lag, field weakening above the base frequency. Connect <code>speed</code> to GearDyn's \
         <code>motor.speed</code> and GearDyn's <code>motor.torque</code> to <code>shaft_torque</code>.</p>",
    )
}

#[cfg(feature = "fmi-export")]
fmi_layer::export_fmu!(crate::MotorFmu);
