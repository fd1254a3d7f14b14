//! One FMU instance and the behaviour of every FMI function on it, generic over the model and
//! version-neutral: FMI 2.0 (`crate::fmi2`) and FMI 3.0 (`crate::fmi3`) wrap the same rules.
//! Their C ABI wrappers only convert pointers and types and pass the function's name; every rule
//! lives here: the guards and logging in this file, the lifecycle in `lifecycle`, get/set in
//! `values`, FMU states in `fmu_state`.
//!
//! Rules that hold throughout:
//! - a call in a state the standard does not allow is refused with "illegal call sequence";
//! - a refused call (bad value, bad state, bad argument) changes nothing, so the instance stays
//!   usable;
//! - a panic never crosses the C boundary: it is caught, logged, and returned as an error.

use std::ffi::{c_char, c_void, CStr, CString};

use serde::{Deserialize, Serialize};

mod fmu_state;
mod lifecycle;
mod values;

pub use fmu_state::*;
pub use lifecycle::*;
pub use values::*;

use crate::model::CoSimulation;
use crate::table::{Causality, Value, Values, VarType};

/// A function's outcome. The numbers are those of fmi2Status and fmi3Status alike (OK 0,
/// Warning 1, Discard 2, Error 3), so each version converts with `as`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(i32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
}

/// The states of both standards' Co-Simulation state machines that this layer reaches. Each
/// version's `state_machine` says which functions each allows. The variants' order is that of
/// serialised states: add new ones at the end.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// FMI 2.0's "slaveInitialized" / step complete, FMI 3.0's Step Mode: ready for a step.
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    /// FMI 3.0's Configuration Mode: structural parameters may change.
    ConfigurationMode,
}

/// Where log lines go: the importer's logger, behind each version's callback type.
pub trait Sink {
    fn emit(&self, status: Status, category: &CStr, message: &CStr);
}

/// What the versions' standards differ on, for the rules that live here.
#[derive(Clone, Copy, Debug)]
pub struct Rules {
    /// The version's prefix of function names ("fmi2", "fmi3"), for messages that name another
    /// function.
    pub prefix: &'static str,
    /// The table's arrays (`VariableTable::arrays`) are variables: FMI 3.0. FMI 2.0 has none,
    /// and refuses their value references as unknown.
    pub arrays: bool,
    /// Parameters that size an array (structural parameters) may be set in Initialization Mode
    /// too. FMI 2.0 knows no structural parameters, so there they are parameters like any other;
    /// FMI 3.0 allows them only in Instantiated and Configuration Mode.
    pub structural_in_initialization: bool,
    /// The value reference of the independent variable, time, which FMI 3.0 declares and lets
    /// importers read (never set). FMI 2.0 has none.
    pub time: Option<u32>,
    /// The states an instance of this version can be in: a serialised state in another is
    /// refused (it would leave the instance where no function, not even free, is allowed).
    pub states: &'static [State],
    /// FMI 2.0: errors and warnings reach the logger whatever debug logging says, and
    /// fmi2SetDebugLogging sets the whole list. FMI 3.0: with loggingOn = false nothing is logged,
    /// and fmi3SetDebugLogging switches only the categories it names (all when it names none).
    pub errors_always_logged: bool,
    /// The version's name of a row's type in messages (`structural`: it sizes an array).
    pub type_name: fn(VarType, bool) -> String,
}

pub struct Instance<M: CoSimulation> {
    sink: Box<dyn Sink>,
    rules: Rules,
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
    /// The FMU's resources folder, as the instantiate function gave it.
    resources: Option<std::path::PathBuf>,
    /// Strings handed out by the string getter stay valid until the next call.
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
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let infos = M::info().log_categories;
        let idx = infos.iter().position(|c| c.0 == category);
        let always = self.rules.errors_always_logged && (status == Status::Error || status == Status::Warning);
        let enabled = self.logging_on && idx.is_some_and(|i| self.categories[i]);
        if !(always || enabled) {
            return;
        }
        let cat = CString::new(category).unwrap_or_else(|_| c"logAll".to_owned());
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        self.sink.emit(status, &cat, &msg);
    }

    pub fn error(&self, message: &str) -> Status {
        self.log(Status::Error, "logStatusError", message);
        Status::Error
    }

    pub fn discard(&self, message: &str) -> Status {
        self.log(Status::Discard, "logStatusDiscard", message);
        Status::Discard
    }

    fn info(&self, message: &str) {
        self.log(Status::Ok, "logAll", message);
    }

    /// The name of row `i`'s type in this version's messages.
    pub(crate) fn type_name(&self, i: usize) -> String {
        let table = M::table();
        (self.rules.type_name)(table.vars()[i].ty, table.is_structural(i))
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

/// Run `f` on the instance if `allowed` is among its state's functions; catch any panic. A
/// refusal or a panic is logged and gives `error`, each version's error status.
///
/// # Safety
/// `c` is NULL or an instance returned by `into_raw::<M>` and not yet freed.
pub unsafe fn with<M: CoSimulation, T>(
    c: *mut c_void,
    name: &str,
    allowed: &[State],
    error: T,
    f: impl FnOnce(&mut Instance<M>) -> T,
) -> T {
    if c.is_null() {
        return error;
    }
    // SAFETY: a non-null instance pointer is one this library returned from its instantiate function.
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    if !allowed.contains(&inst.state) {
        inst.error(&format!("{name}: illegal call sequence: not allowed in state {:?}", inst.state));
        return error;
    }
    match crate::panic::catch(|| f(&mut *inst)) {
        Ok(s) => s,
        Err(what) => {
            inst.state = State::Error;
            inst.error(&format!("{name}: internal error (caught panic: {what}); reset or free the instance"));
            error
        }
    }
}

/// Catch panics of functions without an instance.
pub fn guarded<T>(fallback: T, f: impl FnOnce() -> T) -> T {
    crate::panic::catch(f).unwrap_or(fallback)
}

/// A C string as UTF-8; None for NULL or invalid UTF-8.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
pub unsafe fn cstr<'a>(p: *const c_char) -> Option<&'a str> {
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
    pub fn null_argument(&self, func: &str) -> Status {
        self.error(&format!("{func}: NULL array with a non-zero count"))
    }
    /// A new state of this instance: it owns it, and frees it with itself at the latest.
    pub fn own_state(&mut self, saved: Saved<M::Snapshot>) -> *mut c_void {
        let p = Box::into_raw(Box::new(saved));
        self.states.push(p as usize);
        p as *mut c_void
    }
    pub fn report(&self, func: &str, e: &str) -> Status {
        self.error(&format!("{func}: {e}"))
    }
    /// Refuse a call that the model's declared capabilities exclude (`capable` false).
    pub fn require(&self, func: &str, capable: bool, flag: &str) -> Result<(), Status> {
        if capable {
            Ok(())
        } else {
            Err(self.error(&format!("{func}: not supported: {flag} is false for {}", M::info().model_identifier)))
        }
    }
}
