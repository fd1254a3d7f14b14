//! The generic FMI layer with a model that misbehaves: a panic inside the model never crosses
//! the C boundary, the instance reports it and can be reset. Logs through fmi-sys's variadic C
//! logger into tests/common's capture.
use std::sync::OnceLock;

use fmi_layer::fmi2::instance::{self as imp, ERROR, OK};
use fmi_layer::fmi2::state_machine::{Function as F, State};
use fmi_layer::fmi2::sys::*;
use fmi_layer::*;
use serde::{Deserialize, Serialize};

mod common;
use common::serial;

static BUILDS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

fn logged() -> String {
    common::log_text()
}

/// A model that panics when its input exceeds 1.
struct Panicky {
    y: f64,
}

#[derive(Clone, Serialize, Deserialize)]
struct Snap(f64);

static INFO: ModelInfo = ModelInfo {
    model_name: "Panicky",
    model_identifier: "Panicky",
    description: "test model",
    version: "0",
    generation_tool: "test",
    default_experiment: (0.0, 1.0, 0.1),
    log_categories: &[("logStatusError", "errors"), ("logAll", "all")],
    units: &[],
    enum_types: &[],
    capabilities: Capabilities::ALL,
    state_magic: *b"PANICKY\0",
};

static VARS: [Variable; 3] = [
    Variable::real("u", 1, Causality::Input, 0.0, "", ""),
    Variable::real("k", 3, Causality::Parameter, 1.0, "", ""),
    Variable::real("y", 2, Causality::Output, 0.0, "", ""),
];

impl CoSimulation for Panicky {
    type Snapshot = Snap;
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn table() -> &'static VariableTable {
        static T: OnceLock<VariableTable> = OnceLock::new();
        T.get_or_init(|| VariableTable::new(&VARS))
    }
    fn build(_: &Values) -> Result<Self, ModelError> {
        BUILDS.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        Ok(Panicky { y: 0.0 })
    }
    fn publish(&self, v: &mut Values) {
        v.set(2, Value::Real(self.y));
    }
    fn do_step(&mut self, h: f64, v: &Values) -> Result<(), ModelError> {
        let u = v.real(0);
        if u > 1.0 {
            let empty: Vec<f64> = Vec::new();
            self.y = empty[7]; // an index out of bounds: a panic deep in the model
        }
        self.y += u * h;
        Ok(())
    }
    fn snapshot(&self) -> Snap {
        Snap(self.y)
    }
    fn restore(&mut self, s: &Snap) -> Result<(), ModelError> {
        self.y = s.0;
        Ok(())
    }
}

fn instantiate() -> fmi2Component {
    common::instantiate::<Panicky>()
}

fn call(c: fmi2Component, f: F, g: impl FnOnce(&mut imp::Instance<Panicky>) -> fmi2Status) -> fmi2Status {
    common::call::<Panicky>(c, f, g)
}

fn initialise(c: fmi2Component) {
    assert_eq!(call(c, F::SetupExperiment, |i| imp::setup_experiment(i, 0.0, None)), OK);
    assert_eq!(call(c, F::EnterInitializationMode, imp::enter_initialization_mode), OK);
    assert_eq!(call(c, F::ExitInitializationMode, imp::exit_initialization_mode), OK);
}

#[test]
fn a_panic_in_the_model_is_caught_logged_and_the_instance_can_be_reset() {
    let _serial = serial();
    let c = instantiate();
    initialise(c);
    assert_eq!(call(c, F::DoStep, |i| imp::do_step(i, 0.0, 0.1)), OK);
    assert_eq!(call(c, F::Set, |i| imp::set_real(i, &[1], &[5.0])), OK);
    // The model panics: fmi2Error, a log line, and the instance in the error state.
    assert_eq!(call(c, F::DoStep, |i| imp::do_step(i, 0.1, 0.1)), ERROR);
    assert!(logged().contains("caught panic"), "{}", logged());
    assert!(logged().contains("index out of bounds"), "{}", logged());
    // SAFETY: `c` is a live instance of this model, read only here.
    assert_eq!(unsafe { &*(c as *mut imp::Instance<Panicky>) }.state, State::Error);
    // Further steps are refused as an illegal call sequence, not attempted.
    assert_eq!(call(c, F::DoStep, |i| imp::do_step(i, 0.1, 0.1)), ERROR);
    assert!(logged().contains("illegal call sequence"));
    // fmi2Reset brings it back with its start values; it runs again.
    assert_eq!(call(c, F::Reset, imp::reset), OK);
    initialise(c);
    assert_eq!(call(c, F::DoStep, |i| imp::do_step(i, 0.0, 0.1)), OK);
    let mut y = [f64::NAN];
    assert_eq!(call(c, F::Get, |i| imp::get_real(i, &[2], &mut y)), OK);
    assert_eq!(y[0], 0.0, "u is back at its start value 0");
    // SAFETY: `c` came from `instantiate` and is freed once.
    unsafe { imp::free_instance::<Panicky>(c) };
}

#[test]
fn the_logger_sees_the_text_through_percent_s() {
    let _serial = serial();
    // A value with printf directives in the message must come out verbatim (no formatting of
    // user text): fmi-sys's C logger formats the message with vsnprintf.
    let c = instantiate();
    let bad = [c"%n%s%d"];
    let cats: Vec<&str> = bad.iter().map(|s| s.to_str().unwrap()).collect();
    assert_eq!(call(c, F::SetDebugLogging, |i| imp::set_debug_logging(i, true, &cats)), ERROR);
    assert!(logged().contains("\"%n%s%d\""), "{}", logged());
    // SAFETY: `c` came from `instantiate` and is freed once.
    unsafe { imp::free_instance::<Panicky>(c) };
}

#[test]
fn restoring_a_state_rebuilds_the_model_only_when_its_parameters_differ() {
    use std::sync::atomic::Ordering::SeqCst;
    let _serial = serial();
    let c = instantiate();
    initialise(c);
    assert_eq!(call(c, F::Set, |i| imp::set_real(i, &[1], &[0.5])), OK);
    assert_eq!(call(c, F::DoStep, |i| imp::do_step(i, 0.0, 0.1)), OK);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: `state` is a valid slot.
    assert_eq!(call(c, F::FmuState, |i| unsafe { imp::get_fmu_state(i, &mut state) }), OK);
    assert_eq!(call(c, F::DoStep, |i| imp::do_step(i, 0.1, 0.1)), OK);
    let builds = BUILDS.load(SeqCst);
    // SAFETY: `state` is a live state of this FMU, not freed.
    assert_eq!(call(c, F::FmuState, |i| unsafe { imp::set_fmu_state(i, state) }), OK);
    assert_eq!(BUILDS.load(SeqCst), builds, "same parameters: the model is reused, not rebuilt");
    let mut y = [0.0];
    assert_eq!(call(c, F::Get, |i| imp::get_real(i, &[2], &mut y)), OK);
    assert_eq!(y[0], 0.05, "restored to the state after one step");
    // Another instance with another parameter value: the state's parameters force a rebuild.
    let d = instantiate();
    assert_eq!(call(d, F::Set, |i| imp::set_real(i, &[3], &[2.0])), OK);
    initialise(d);
    let before = BUILDS.load(SeqCst);
    // SAFETY: `state` is a live state of this FMU, not freed.
    assert_eq!(call(d, F::FmuState, |i| unsafe { imp::set_fmu_state(i, state) }), OK);
    assert_eq!(BUILDS.load(SeqCst), before + 1);
    let mut v = [0.0; 2];
    assert_eq!(call(d, F::Get, |i| imp::get_real(i, &[2, 3], &mut v)), OK);
    assert_eq!(v, [0.05, 1.0], "the state's output and its parameter k = 1, not d's k = 2");
    // SAFETY: `state` is a state of this instance, freed once.
    assert_eq!(call(c, F::FmuState, |i| unsafe { imp::free_fmu_state(i, &mut state) }), OK);
    // SAFETY: the instances came from `instantiate` and are freed once each.
    unsafe {
        imp::free_instance::<Panicky>(c);
        imp::free_instance::<Panicky>(d);
    }
}

#[test]
fn a_caught_panic_is_logged_with_its_place_and_printed_nowhere() {
    // Run in a child process (this test binary again), so that its stderr can be read: with
    // RUST_BACKTRACE set, an unsilenced panic would print a message and a backtrace there.
    if std::env::var("FMI_LAYER_PANIC_CHILD").is_ok() {
        let c = instantiate();
        initialise(c);
        assert_eq!(call(c, F::Set, |i| imp::set_real(i, &[1], &[5.0])), OK);
        assert_eq!(call(c, F::DoStep, |i| imp::do_step(i, 0.0, 0.1)), ERROR);
        let log = logged();
        assert!(log.contains("caught panic: panicked at") && log.contains("panicky.rs") && log.contains("index out of bounds"), "{log}");
        println!("CHILD-OK");
        return;
    }
    let exe = std::env::current_exe().unwrap();
    let out = std::process::Command::new(exe)
        .args(["--exact", "a_caught_panic_is_logged_with_its_place_and_printed_nowhere", "--nocapture", "--test-threads=1"])
        .env("FMI_LAYER_PANIC_CHILD", "1")
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success() && stdout.contains("CHILD-OK"), "child failed:\n{stdout}\n{stderr}");
    assert!(!stderr.contains("panicked at") && !stderr.contains("stack backtrace"), "the panic reached stderr:\n{stderr}");
}
