//! A two-variable model for the layer's own tests: y' = k u, with an input u, a fixed parameter k
//! in [0, 10], a tunable gain g and an output y. `Counter` declares every capability, `Bare` none.
#![allow(dead_code)]

use std::ffi::c_void;
use std::sync::{Mutex, MutexGuard};

use fmi_layer::fmi2::instance::{self as imp, with_instance};
use fmi_layer::fmi2::state_machine::Function;
use fmi_layer::fmi2::sys::*;
use fmi_layer::global::Global;
use fmi_layer::*;
use serde::{Deserialize, Serialize};

static LOG: Mutex<Vec<String>> = Mutex::new(Vec::new());
static SERIAL: Mutex<()> = Mutex::new(());

/// The tests of one binary share the logger: they run one at a time.
pub fn serial() -> MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

struct Capture;
impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        LOG.lock().unwrap().push(format!("{}", r.args()));
    }
    fn flush(&self) {}
}

/// Everything logged so far (in this test binary).
pub fn log_text() -> String {
    LOG.lock().unwrap().join("\n")
}

/// What was logged since the last call.
pub fn take_log() -> String {
    std::mem::take(&mut *LOG.lock().unwrap()).join("\n")
}

pub const VARS: [Variable; 4] = [
    Variable::real("u", 1, Causality::Input, 0.0, "", "input").range(-100.0, 100.0),
    Variable::real("k", 2, Causality::Parameter, 1.0, "", "rate, fixed").range(0.0, 10.0),
    Variable { variability: Variability::Tunable, ..Variable::real("g", 3, Causality::Parameter, 1.0, "", "output gain, tunable") },
    Variable::real("y", 4, Causality::Output, 0.0, "", "integral of k u, times g"),
];

#[derive(Clone, Serialize, Deserialize)]
pub struct Snap(pub f64);

macro_rules! counter_model {
    ($name:ident, $caps:expr, $magic:expr) => {
        pub struct $name {
            x: f64,
            k: f64,
        }
        impl $name {
            pub fn info_static() -> &'static ModelInfo {
                static INFO: ModelInfo = ModelInfo {
                    model_name: stringify!($name),
                    model_identifier: stringify!($name),
                    description: "y' = k u",
                    version: "0",
                    generation_tool: "fmi-layer tests",
                    default_experiment: (0.0, 1.0, 0.1),
                    log_categories: &[("logStatusError", "errors"), ("logStatusDiscard", "discards"), ("logAll", "all")],
                    units: &[],
                    enum_types: &[],
                    capabilities: $caps,
                    state_magic: *$magic,
                };
                &INFO
            }
        }
        impl CoSimulation for $name {
            type Snapshot = Snap;
            fn info() -> &'static ModelInfo {
                Self::info_static()
            }
            fn table() -> &'static VariableTable {
                static T: Global<VariableTable> = Global::new();
                T.get_or_init(|| VariableTable::new(&VARS))
            }
            fn build(v: &Values) -> Result<Self, ModelError> {
                Ok($name { x: 0.0, k: v.real(1) })
            }
            fn publish(&self, v: &mut Values) {
                let g = v.real(2);
                v.set(3, Value::Real(g * self.x));
            }
            fn do_step(&mut self, h: f64, v: &Values) -> Result<(), ModelError> {
                self.x += self.k * v.real(0) * h;
                Ok(())
            }
            fn snapshot(&self) -> Snap {
                Snap(self.x)
            }
            fn restore(&mut self, s: &Snap) -> Result<(), ModelError> {
                if !s.0.is_finite() {
                    return Err(ModelError::BadState(format!("x = {} is not finite", s.0)));
                }
                self.x = s.0;
                Ok(())
            }
        }
    };
}

counter_model!(Counter, Capabilities::ALL, b"COUNTER\0");
counter_model!(Bare, Capabilities { variable_step: false, get_set_state: false, serialize_state: false }, b"BARECNT\0");

pub fn instantiate<M: CoSimulation>() -> fmi2Component {
    let _ = log::set_logger(&Capture).map(|_| log::set_max_level(log::LevelFilter::Trace));
    let callbacks = Box::leak(Box::new(fmi2CallbackFunctions {
        logger: Some(fmi_layer::fmi2::sys::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut::<c_void>(),
    }));
    let guid = std::ffi::CString::new(guid::<M>()).unwrap();
    // SAFETY: valid NUL-terminated strings and a callback struct that lives for the test.
    let c = unsafe { imp::instantiate::<M>(c"t".as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), callbacks, 0) };
    assert!(!c.is_null());
    c
}

pub fn call<M: CoSimulation>(c: fmi2Component, f: Function, g: impl FnOnce(&mut imp::Instance<M>) -> fmi2Status) -> fmi2Status {
    // SAFETY: `c` came from `instantiate` and is not freed.
    unsafe { with_instance::<M>(c, "test", f, g) }
}

pub fn free<M: CoSimulation>(c: fmi2Component) {
    // SAFETY: `c` came from `instantiate`, freed once.
    unsafe { imp::free_instance::<M>(c) }
}
