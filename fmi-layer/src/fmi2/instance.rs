//! FMI 2.0's face of the version-neutral instance (`crate::instance`): its status type, its
//! logger, fmi2Instantiate's checks, and each function under its FMI 2.0 name. The exports
//! (`exports.rs`) only convert pointers and call these.

use std::ffi::CString;

use fmi_sys::fmi2::*;

use super::state_machine::Function;
use crate::instance::{self as core, Ints, Rules, Sink, Status};
use crate::model::CoSimulation;

pub use crate::instance::{cstr, guarded, require_serialize, serialize, slice, slice_mut, Instance, Saved, State};

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// The status as FMI 2.0 numbers it (the same numbers: see `Status`).
pub fn status(s: Status) -> fmi2Status {
    s as i32 as fmi2Status
}

/// FMI 2.0's rules: no arrays, no structural parameters, no time variable, errors always logged.
const RULES: Rules = Rules {
    prefix: "fmi2",
    arrays: false,
    structural_in_initialization: true,
    time: None,
    states: &[State::Instantiated, State::InitializationMode, State::StepComplete, State::StepFailed, State::Terminated, State::Error],
    errors_always_logged: true,
    type_name: |t, _| format!("{t:?}"),
};

type Logger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

/// The importer's fmi2CallbackLogger: its environment, the instance name, and "%s" for the text.
struct Logger2 {
    logger: Logger,
    env: fmi2ComponentEnvironment,
    name: CString,
}

impl Sink for Logger2 {
    fn emit(&self, s: Status, category: &std::ffi::CStr, message: &std::ffi::CStr) {
        // SAFETY: the importer's logger, with NUL-terminated strings that outlive the call.
        unsafe { (self.logger)(self.env, self.name.as_ptr(), status(s), category.as_ptr(), c"%s".as_ptr(), message.as_ptr()) };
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
    // SAFETY: the caller's contract.
    unsafe { core::with(c, name, function.allowed(), ERROR, f) }
}

/// fmi2Instantiate. NULL on any refusal (after logging it where a logger exists).
///
/// # Safety
/// The pointers are NULL or valid as the FMI 2.0 standard defines them for fmi2Instantiate.
pub unsafe fn instantiate<M: CoSimulation>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resources: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    guarded(std::ptr::null_mut(), || {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null pointer to the importer's callback struct.
        let cb = unsafe { &*functions };
        let Some(logger) = cb.logger else {
            return std::ptr::null_mut(); // a NULL logger is refused: errors could not be reported
        };
        // SAFETY: instanceName is NULL or a NUL-terminated string (fmi2Instantiate's contract).
        let name = unsafe { cstr(instance_name) }.unwrap_or("");
        let sink = Logger2 { logger, env: cb.componentEnvironment, name: CString::new(name).unwrap_or_default() };
        let mut inst = Instance::<M>::new(Box::new(sink), RULES, logging_on != 0);
        if name.is_empty() {
            inst.error("fmi2Instantiate: instanceName must be a non-empty string");
            return std::ptr::null_mut();
        }
        if fmu_type != fmi2Type_fmi2CoSimulation {
            inst.error("fmi2Instantiate: this FMU supports Co-Simulation only (fmuType = fmi2CoSimulation)");
            return std::ptr::null_mut();
        }
        let expected = crate::guid::<M>();
        // SAFETY: fmuGUID is NULL or a NUL-terminated string (fmi2Instantiate's contract).
        match unsafe { cstr(guid) } {
            Some(g) if g == expected => {}
            g => {
                inst.error(&format!("fmi2Instantiate: GUID {:?} does not match this FMU's {expected}", g.unwrap_or("NULL")));
                return std::ptr::null_mut();
            }
        }
        // SAFETY: fmuResourceLocation is NULL or a NUL-terminated URI (fmi2Instantiate's contract).
        let location = unsafe { cstr(resources) }.and_then(crate::start_file::uri_to_path);
        if inst.use_resources("fmi2Instantiate", location) {
            inst.into_raw()
        } else {
            std::ptr::null_mut()
        }
    })
}

/// # Safety
/// `c` is NULL or a component returned by `instantiate::<M>`, freed at most once.
pub unsafe fn free_instance<M: CoSimulation>(c: fmi2Component) {
    // SAFETY: the caller's contract.
    unsafe { core::free::<M>(c, "fmi2FreeInstance", Function::FreeInstance.allowed()) }
}

pub fn set_debug_logging<M: CoSimulation>(inst: &mut Instance<M>, on: bool, categories: &[&str]) -> fmi2Status {
    status(core::set_debug_logging(inst, "fmi2SetDebugLogging", on, categories))
}

pub fn setup_experiment<M: CoSimulation>(inst: &mut Instance<M>, start: f64, stop: Option<f64>) -> fmi2Status {
    status(core::setup_experiment(inst, "fmi2SetupExperiment", start, stop))
}

pub fn enter_initialization_mode<M: CoSimulation>(inst: &mut Instance<M>) -> fmi2Status {
    status(core::enter_initialization_mode(inst))
}

pub fn exit_initialization_mode<M: CoSimulation>(inst: &mut Instance<M>) -> fmi2Status {
    status(core::exit_initialization_mode(inst, "fmi2ExitInitializationMode"))
}

pub fn terminate<M: CoSimulation>(inst: &mut Instance<M>) -> fmi2Status {
    status(core::terminate(inst))
}

pub fn reset<M: CoSimulation>(inst: &mut Instance<M>) -> fmi2Status {
    status(core::reset(inst))
}

pub fn do_step<M: CoSimulation>(inst: &mut Instance<M>, t: f64, h: f64) -> fmi2Status {
    status(core::do_step(inst, "fmi2DoStep", t, h))
}

pub fn get_real<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
    status(core::get_real(inst, "fmi2GetReal", vrs, out))
}

pub fn get_integer<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [i32]) -> fmi2Status {
    status(core::get_integer(inst, "fmi2GetInteger", Ints::All, vrs, out))
}

pub fn get_boolean<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [fmi2Boolean]) -> fmi2Status {
    let mut b = vec![false; out.len()];
    let s = core::get_boolean(inst, "fmi2GetBoolean", vrs, &mut b);
    if s == Status::Ok {
        for (o, b) in out.iter_mut().zip(b) {
            *o = b as fmi2Boolean;
        }
    }
    status(s)
}

pub fn get_string<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [fmi2String]) -> fmi2Status {
    status(core::get_string(inst, "fmi2GetString", vrs, out))
}

pub fn set_real<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[f64]) -> fmi2Status {
    status(core::set_real(inst, "fmi2SetReal", vrs, vals))
}

pub fn set_integer<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[i32]) -> fmi2Status {
    let wide: Vec<i64> = vals.iter().map(|&x| x as i64).collect();
    status(core::set_integer(inst, "fmi2SetInteger", Ints::All, vrs, &wide))
}

pub fn set_boolean<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[fmi2Boolean]) -> fmi2Status {
    let b: Vec<bool> = vals.iter().map(|&x| x != 0).collect();
    status(core::set_boolean(inst, "fmi2SetBoolean", vrs, &b))
}

pub fn set_string<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[fmi2String]) -> fmi2Status {
    // SAFETY: each pointer of the importer's string array is NULL or a NUL-terminated string.
    status(unsafe { core::set_string(inst, "fmi2SetString", vrs, vals) })
}

/// # Safety
/// `out` is NULL or points to an fmi2FMUstate slot holding NULL or a state of this instance.
pub unsafe fn get_fmu_state<M: CoSimulation>(inst: &mut Instance<M>, out: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller's contract.
    status(unsafe { core::get_fmu_state(inst, "fmi2GetFMUstate", out) })
}

/// # Safety
/// `s` is NULL or a state returned by `get_fmu_state` or `deserialize` for this model, not freed.
pub unsafe fn set_fmu_state<M: CoSimulation>(inst: &mut Instance<M>, s: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller's contract.
    status(unsafe { core::set_fmu_state(inst, "fmi2SetFMUstate", s) })
}

/// # Safety
/// `s` is NULL or points to a slot holding NULL or a state of this model.
pub unsafe fn free_fmu_state<M: CoSimulation>(inst: &mut Instance<M>, s: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller's contract.
    status(unsafe { core::free_fmu_state(inst, "fmi2FreeFMUstate", s) })
}

pub fn get_real_status<M: CoSimulation>(inst: &mut Instance<M>, kind: fmi2StatusKind, out: &mut f64) -> fmi2Status {
    if kind == fmi2StatusKind_fmi2LastSuccessfulTime {
        *out = core::last_successful_time(inst);
        OK
    } else {
        status(inst.discard("fmi2GetRealStatus: only fmi2LastSuccessfulTime is provided"))
    }
}

pub fn get_status_kind<M: CoSimulation>(inst: &mut Instance<M>, func: &str, kind: fmi2StatusKind) -> Result<bool, fmi2Status> {
    match kind {
        // Defined only while an asynchronous fmi2DoStep is pending; this FMU never returns fmi2Pending.
        k if k == fmi2StatusKind_fmi2DoStepStatus => {
            Err(status(inst.discard(&format!("{func}: fmi2DoStepStatus: no fmi2DoStep is pending"))))
        }
        k if k == fmi2StatusKind_fmi2Terminated => Ok(false),
        _ => Err(status(inst.discard(&format!("{func}: status kind {kind} is not provided")))),
    }
}

pub fn unsupported<M: CoSimulation>(inst: &mut Instance<M>, func: &str, why: &str) -> fmi2Status {
    status(core::unsupported(inst, func, why))
}

/// A state from serialised bytes, checked against this version's states.
pub fn deserialize<M: CoSimulation>(bytes: &[u8]) -> Result<Saved<M::Snapshot>, String> {
    core::deserialize::<M>(bytes, &RULES)
}
