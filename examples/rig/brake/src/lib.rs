//! Brake.fmu: the rig's loading machine (a torque-controlled generator behind the torque-meter
//! coupling) as an FMI 2.0 Co-Simulation FMU on the generic layer. Input: the speed of the
//! gearbox's output flange, and the torque set-point (a controller or a load profile drives it);
//! output: the torque the brake applies to it. The physics is in
//! `loading_machine`; this file is the variable table and the adapter.

pub mod loading_machine;

use fmi_layer::global::Global;
use fmi_layer::{Capabilities, Causality, CoSimulation, ModelError, ModelInfo, Unit, Value, Values, Variable, VariableTable};
use loading_machine::{Brake, BrakeParameters, BrakeState};

use Causality::{CalculatedParameter as Calc, Input, Output, Parameter as Par};

pub static INFO: ModelInfo = ModelInfo {
    model_name: "Brake",
    model_identifier: "Brake",
    description: "Loading machine: a torque-controlled generator with its own rotor inertia behind a torque-meter coupling",
    version: env!("CARGO_PKG_VERSION"),
    generation_tool: concat!("GearDyn rig ", env!("CARGO_PKG_VERSION"), " (Rust, fmi-layer)"),
    default_experiment: (0.0, 2.0, 1e-4),
    log_categories: &[
        ("logStatusError", "errors: refused values and calls"),
        ("logStatusDiscard", "status requests that are not provided"),
        ("logAll", "instantiation, initialisation"),
    ],
    units: &[
        Unit { name: "rad/s", kg: 0, m: 0, s: -1, rad: 1, display: &[("rpm", 30.0 / std::f64::consts::PI)] },
        Unit { name: "rad", kg: 0, m: 0, s: 0, rad: 1, display: &[("deg", 180.0 / std::f64::consts::PI)] },
        Unit { name: "N.m", kg: 1, m: 2, s: -2, rad: 0, display: &[] },
        Unit { name: "N.m/rad", kg: 1, m: 2, s: -2, rad: -1, display: &[] },
        Unit { name: "N.m.s/rad", kg: 1, m: 2, s: -1, rad: -1, display: &[] },
        Unit { name: "kg.m2", kg: 1, m: 2, s: 0, rad: 0, display: &[] },
        Unit { name: "W", kg: 1, m: 2, s: -3, rad: 0, display: &[("kW", 1e-3)] },
        Unit { name: "s", kg: 0, m: 0, s: 1, rad: 0, display: &[("ms", 1e3)] },
    ],
    enum_types: &[],
    capabilities: Capabilities::ALL,
    state_magic: *b"RIGBRAK\0",
};

type Setter = fn(&mut BrakeParameters, f64);
/// The set-point is an input, read at the start of every step; its start value is the first.
const PARAMS: &[(&str, Setter)] = &[
    ("torque_setpoint", |p, x| p.torque_setpoint = x),
    ("time_constant", |p, x| p.time_constant = x),
    ("inertia", |p, x| p.inertia = x),
    ("coupling_stiffness", |p, x| p.coupling_stiffness = x),
    ("coupling_damping_ratio", |p, x| p.coupling_damping_ratio = x),
    ("initial_speed", |p, x| p.initial_speed = x),
];

fn rows() -> Vec<Variable> {
    let d = BrakeParameters::default();
    vec![
        Variable::real("speed", 1, Input, 0.0, "rad/s", "speed of the gearbox's output flange (GearDyn brake.speed)")
            .display("rpm")
            .range(-1e4, 1e4),
        Variable::real("torque_setpoint", 10, Input, d.torque_setpoint, "N.m", "load torque the controller holds (held over a step)")
            .range(-1e4, 1e4),
        Variable::real("time_constant", 11, Par, d.time_constant, "s", "time constant of the first-order torque controller")
            .display("ms")
            .range(1e-5, 100.0),
        Variable::real("inertia", 12, Par, d.inertia, "kg.m2", "rotor inertia of the loading machine").range(1e-5, 10.0),
        Variable::real("coupling_stiffness", 13, Par, d.coupling_stiffness, "N.m/rad", "torque meter shaft and couplings in series")
            .range(1.0, 1e7),
        Variable::real("coupling_damping_ratio", 14, Par, d.coupling_damping_ratio, "", "damping ratio of the rotor on the coupling")
            .range(0.0, 2.0),
        Variable::real("initial_speed", 15, Par, d.initial_speed, "rad/s", "rotor speed at the start (coupling unloaded)")
            .display("rpm")
            .range(-1e4, 1e4),
        Variable::real("coupling_damping", 30, Calc, 0.0, "N.m.s/rad", "coupling damping, 2 zeta sqrt(k J)"),
        Variable::real("torque", 100, Output, 0.0, "N.m", "torque applied to the gearbox's output flange (the torque meter's reading)"),
        Variable::real("electromagnetic_torque", 101, Output, 0.0, "N.m", "air-gap torque of the loading machine"),
        Variable::real("rotor_speed", 102, Output, 0.0, "rad/s", "rotor speed of the loading machine").display("rpm"),
        Variable::real("power", 103, Output, 0.0, "W", "torque x speed: power taken from the drivetrain").display("kW"),
    ]
}

static TABLE: Global<VariableTable> = Global::new();

pub struct BrakeFmu {
    brake: Brake,
    speed: f64,
}

impl CoSimulation for BrakeFmu {
    /// The machine's state and the flange speed of the last step (the coupling's damper).
    type Snapshot = (BrakeState, f64);
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn table() -> &'static VariableTable {
        TABLE.get_or_init(|| VariableTable::owning(rows()))
    }
    fn build(values: &Values) -> Result<Self, ModelError> {
        let t = Self::table();
        let mut p = BrakeParameters::default();
        for (name, set) in PARAMS {
            set(&mut p, values.real(t.index(name)));
        }
        Ok(BrakeFmu { brake: Brake::new(p), speed: values.real(t.index("speed")) })
    }
    fn publish(&self, values: &mut Values) {
        let t = Self::table();
        let s = &self.brake.state;
        let torque = self.brake.coupling_torque(s, self.speed);
        for (name, x) in [
            ("coupling_damping", self.brake.p.coupling_damping()),
            ("torque", torque),
            ("electromagnetic_torque", s.torque),
            ("rotor_speed", s.rotor_speed),
            ("power", torque * self.speed),
        ] {
            values.set(t.index(name), Value::Real(x));
        }
    }
    fn do_step(&mut self, h: f64, values: &Values) -> Result<(), ModelError> {
        let t = Self::table();
        self.speed = values.real(t.index("speed"));
        self.brake.p.torque_setpoint = values.real(t.index("torque_setpoint"));
        self.brake.step(h, self.speed);
        let s = &self.brake.state;
        if ![s.twist, s.rotor_speed, s.torque].iter().all(|x| x.is_finite()) {
            return Err(ModelError::StepFailed(format!("the brake state went non-finite at t = {} s", s.time)));
        }
        Ok(())
    }
    fn snapshot(&self) -> (BrakeState, f64) {
        (self.brake.state, self.speed)
    }
    fn restore(&mut self, (s, speed): &(BrakeState, f64)) -> Result<(), ModelError> {
        if ![s.time, s.twist, s.rotor_speed, s.rotor_angle, s.torque, *speed].iter().all(|x| x.is_finite()) || s.time < 0.0 {
            return Err(ModelError::BadState(format!("brake state {s:?} (speed {speed}) is not finite")));
        }
        self.brake.state = *s;
        self.speed = *speed;
        Ok(())
    }
    unsafe fn unload() {
        // SAFETY: called once at unload (the caller's contract); nothing uses the table after.
        unsafe { TABLE.free() };
    }
}

/// modelDescription.xml of Brake.fmu.
pub fn model_description() -> String {
    fmi_layer::fmi2::model_description::<BrakeFmu>()
}

/// modelDescription.xml of the FMI 3.0 FMU (the same binary).
pub fn model_description_fmi3() -> String {
    fmi_layer::fmi3::model_description::<BrakeFmu>()
}

/// documentation/index.html of Brake.fmu.
pub fn documentation() -> String {
    fmi_layer::documentation::<BrakeFmu>(
        "<p>The loading machine of GearDyn's test rig, run as a generator: its air-gap torque follows the set-point \
         through a first-order controller; its rotor hangs on the torque-meter coupling. Connect GearDyn's \
         <code>brake.speed</code> to <code>speed</code> and <code>torque</code> to GearDyn's <code>brake.torque</code>; \
         drive <code>torque_setpoint</code> with the load profile.</p>",
    )
}

#[cfg(feature = "fmi-export")]
fmi_layer::export_fmu!(crate::BrakeFmu);
