//! One FMU instance and the behaviour of every FMI 2.0 function on it, generic over the model.
//! The C ABI wrappers in `exports` only convert pointers; every rule lives here: the guards and
//! logging in this file, the lifecycle in `lifecycle`, get/set in `values`, FMU states in
//! `fmu_state`.
//!
//! Rules that hold throughout:
//! - a call in a state the standard does not allow is refused with "illegal call sequence";
//! - a refused call (bad value, bad state, bad argument) changes nothing, so the instance stays
//!   usable;
//! - a panic never crosses the C boundary: it is caught, logged, and returned as fmi2Error.

use std::ffi::{c_char, CStr, CString};

use fmi_sys::fmi2::*;
use serde::{Deserialize, Serialize};

mod fmu_state;
mod lifecycle;
mod values;

pub use fmu_state::*;
pub use lifecycle::*;
pub use values::*;

use super::state_machine::{Function, State};
use crate::model::CoSimulation;
use crate::table::{Causality, Value, Values};

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;

type Logger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

pub struct Instance<M: CoSimulation> {
    name: CString,
    logger: Logger,
    env: fmi2ComponentEnvironment,
    logging_on: bool,
    /// Enabled flag per category of `ModelInfo::log_categories`.
    categories: Vec<bool>,
    pub state: State,
    values: Values,
    /// Start values: the table's, with those of the FMU's resources/start_values.txt applied.
    defaults: Values,
    model: Option<M>,
    /// Parameter values the model was built from: it is rebuilt when they change.
    built_from: Option<Vec<Value>>,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// The FMU's resources folder, as fmi2Instantiate gave it.
    resources: Option<std::path::PathBuf>,
    /// Strings handed out by fmi2GetString stay valid until the next call.
    strings: Vec<CString>,
    /// FMU states this instance handed out and the importer has not freed: the FMU owns them and
    /// frees them with the instance.
    states: Vec<usize>,
    /// The settable values (parameters and inputs) the model's start was built from.
    built_inputs: Option<Vec<Value>>,
    /// The communication step so far, for a model that cannot change it.
    step_size: Option<f64>,
}

/// The FMU state by value: the FMI state, every variable, the time and the model's snapshot.
#[derive(Clone, Serialize, Deserialize)]
pub struct Saved<S> {
    state: State,
    values: Values,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    model: Option<S>,
}

/// Parameters and inputs: everything the model's static start depends on.
fn settable_values<M: CoSimulation>(values: &Values) -> Vec<Value> {
    M::table()
        .vars()
        .iter()
        .zip(&values.0)
        .filter(|(v, _)| matches!(v.causality, Causality::Parameter | Causality::Input))
        .map(|(_, x)| x.clone())
        .collect()
}

fn parameter_values<M: CoSimulation>(values: &Values) -> Vec<Value> {
    M::table().vars().iter().zip(&values.0).filter(|(v, _)| v.causality == Causality::Parameter).map(|(_, x)| x.clone()).collect()
}

impl<M: CoSimulation> Instance<M> {
    /// Log through the importer's logger: the category is never NULL, the environment is handed
    /// back as given, and the text goes through "%s". Errors and warnings are always delivered;
    /// other categories only while debug logging is on for them.
    pub fn log(&self, status: fmi2Status, category: &str, message: &str) {
        let infos = M::info().log_categories;
        let idx = infos.iter().position(|c| c.0 == category);
        let always = status == ERROR || status == WARNING;
        let enabled = self.logging_on && idx.is_some_and(|i| self.categories[i]);
        if !(always || enabled) {
            return;
        }
        let cat = CString::new(category).unwrap_or_else(|_| c"logAll".to_owned());
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the importer's logger, with NUL-terminated strings that outlive the call.
        unsafe { (self.logger)(self.env, self.name.as_ptr(), status, cat.as_ptr(), c"%s".as_ptr(), msg.as_ptr()) };
    }

    fn error(&self, message: &str) -> fmi2Status {
        self.log(ERROR, "logStatusError", message);
        ERROR
    }

    fn info(&self, message: &str) {
        self.log(OK, "logAll", message);
    }

    /// Build or refresh the model from the current parameters when they changed.
    fn ensure_model(&mut self) -> Result<(), crate::ModelError> {
        let params = parameter_values::<M>(&self.values);
        if self.model.is_none() || self.built_from.as_ref() != Some(&params) {
            let model = M::build_in(&self.values, self.resources.as_deref())?;
            self.model = Some(model);
            self.built_from = Some(params);
            self.built_inputs = Some(settable_values::<M>(&self.values));
        }
        if let Some(m) = &self.model {
            m.publish(&mut self.values);
        }
        Ok(())
    }
}

/// Run `f` on the instance if `function` is allowed in its state; catch any panic.
///
/// # Safety
/// `c` is NULL or a component returned by `instantiate::<M>` and not yet freed.
pub unsafe fn with_instance<M: CoSimulation>(
    c: fmi2Component,
    name: &str,
    function: Function,
    f: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-null component is one this library returned from fmi2Instantiate.
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    if !function.is_allowed_in(inst.state) {
        return inst.error(&format!("{name}: illegal call sequence: not allowed in state {:?}", inst.state));
    }
    match crate::panic::catch(|| f(&mut *inst)) {
        Ok(s) => s,
        Err(what) => {
            inst.state = State::Error;
            inst.error(&format!("{name}: internal error (caught panic: {what}); reset or free the instance"))
        }
    }
}

/// Catch panics of functions without an instance.
pub fn guarded<T>(fallback: T, f: impl FnOnce() -> T) -> T {
    crate::panic::catch(f).unwrap_or(fallback)
}

unsafe fn cstr<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes a NUL-terminated string.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

/// Slices from C arrays; NULL with n = 0 is an empty slice.
///
/// # Safety
/// `p` is NULL or points to `n` valid elements that outlive the slice.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller's array of n elements.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// # Safety
/// As `slice`, and nothing else aliases the elements.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller's array of n elements.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

impl<M: CoSimulation> Instance<M> {
    pub fn null_argument(&self, func: &str) -> fmi2Status {
        self.error(&format!("{func}: NULL array with a non-zero count"))
    }
    /// A new state of this instance: it owns it, and frees it with itself at the latest.
    pub fn own_state(&mut self, saved: Saved<M::Snapshot>) -> fmi2FMUstate {
        let p = Box::into_raw(Box::new(saved));
        self.states.push(p as usize);
        p as fmi2FMUstate
    }
    pub fn report(&self, func: &str, e: &str) -> fmi2Status {
        self.error(&format!("{func}: {e}"))
    }
    /// Refuse a call that the model's declared capabilities exclude (`capable` false).
    pub fn require(&self, func: &str, capable: bool, flag: &str) -> Result<(), fmi2Status> {
        if capable {
            Ok(())
        } else {
            Err(self.error(&format!("{func}: not supported: {flag} is false for {}", M::info().model_identifier)))
        }
    }
}
