//! FMI 3.0's face of the version-neutral instance (`crate::instance`): its status type, its
//! log callback, fmi3InstantiateCoSimulation's checks, FMI 3.0's types onto the table's (Float64,
//! Int32, Int64 for enumerations, UInt64 for structural parameters, Boolean, String, and Float64
//! arrays), and each function under its FMI 3.0 name. The exports (`exports.rs`) only convert
//! pointers and call these.

use std::ffi::{c_char, CStr};

use fmi_sys::fmi3::*;

use super::state_machine::Function;
use crate::instance::{self as core, Ints, Rules, Sink, Status};
use crate::model::CoSimulation;

use crate::instance::{cstr, guarded};
pub use crate::instance::{slice, slice_mut, Instance, Saved, State};

pub const OK: fmi3Status = fmi3Status_fmi3OK;
pub const ERROR: fmi3Status = fmi3Status_fmi3Error;

/// The status as FMI 3.0 numbers it (the same numbers: see `Status`).
pub fn status(s: Status) -> fmi3Status {
    s as i32 as fmi3Status
}

/// Arrays are variables; structural parameters only before initialisation (FMI 3.0 §2.4.7.4);
/// time is a variable.
fn rules<M: CoSimulation>() -> Rules {
    use State::*;
    Rules {
        prefix: "fmi3",
        arrays: true,
        structural_in_initialization: false,
        time: Some(time_vr(M::table())),
        states: &[Instantiated, ConfigurationMode, InitializationMode, StepComplete, Terminated, Error],
        errors_always_logged: false,
        type_name,
    }
}

/// FMI 3.0's name of a row's type.
fn type_name(t: crate::VarType, structural: bool) -> String {
    use crate::VarType::*;
    match t {
        Real => "Float64".into(),
        Integer if structural => "UInt64".into(),
        Integer => "Int32".into(),
        Boolean => "Boolean".into(),
        String => "String".into(),
        Enumeration(e) => format!("Enumeration {e} (Int64)"),
    }
}

/// The value reference of the independent variable `time`: 0 when no row has it, else one past
/// the largest in use.
pub fn time_vr(table: &crate::VariableTable) -> u32 {
    let used = table.vars().iter().map(|v| v.vr).chain(table.arrays().iter().map(|a| a.vr));
    if table.index_of_vr(0).is_none() && table.index_of_array_vr(0).is_none() {
        0
    } else {
        used.max().unwrap_or(0) + 1
    }
}

/// The importer's fmi3LogMessageCallback and its environment; NULL logs nowhere.
struct Logger3 {
    callback: fmi3LogMessageCallback,
    env: fmi3InstanceEnvironment,
}

impl Sink for Logger3 {
    fn emit(&self, s: Status, category: &CStr, message: &CStr) {
        if let Some(f) = self.callback {
            // SAFETY: the importer's callback, with NUL-terminated strings that outlive the call.
            unsafe { f(self.env, status(s), category.as_ptr(), message.as_ptr()) };
        }
    }
}

/// The interface token of the FMI 3.0 model description: the interface GUID of its scalars and
/// arrays.
pub fn instantiation_token<M: CoSimulation>() -> String {
    crate::table::interface_guid_with_arrays(M::info(), M::table().vars(), M::table().arrays())
}

/// Run `f` on the instance if `function` is allowed in its state; catch any panic.
///
/// # Safety
/// `c` is NULL or an instance returned by `instantiate::<M>` and not yet freed.
pub unsafe fn with_instance<M: CoSimulation>(
    c: fmi3Instance,
    name: &str,
    function: Function,
    f: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi3Status {
    // SAFETY: the caller's contract.
    status(unsafe { core::with(c, name, function.allowed(), Status::Error, f) })
}

/// fmi3InstantiateCoSimulation. NULL on any refusal (after logging it where a logger exists).
///
/// # Safety
/// The strings are NULL or NUL-terminated, as fmi3InstantiateCoSimulation defines them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: CoSimulation>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: bool,
    event_mode_used: bool,
    early_return_allowed: bool,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    guarded(std::ptr::null_mut(), || {
        let mut inst = Instance::<M>::new(Box::new(Logger3 { callback: log_message, env }), rules::<M>(), logging_on);
        // SAFETY: instanceName is NULL or a NUL-terminated string (the function's contract).
        let name = unsafe { cstr(instance_name) }.unwrap_or("");
        if name.trim().is_empty() {
            inst.error(&format!("{F}: instanceName must be a non-empty string"));
            return std::ptr::null_mut();
        }
        // hasEventMode is false, so the importer may not use it. earlyReturnAllowed only says the
        // importer could take an early return: this FMU never returns early.
        let _ = early_return_allowed;
        if event_mode_used {
            inst.error(&format!("{F}: eventModeUsed = true, but this FMU has no event mode (hasEventMode = false)"));
            return std::ptr::null_mut();
        }
        let expected = instantiation_token::<M>();
        // SAFETY: instantiationToken is NULL or a NUL-terminated string (the function's contract).
        match unsafe { cstr(token) } {
            Some(g) if g == expected => {}
            g => {
                inst.error(&format!("{F}: instantiationToken {:?} does not match this FMU's {expected}", g.unwrap_or("NULL")));
                return std::ptr::null_mut();
            }
        }
        // FMI 3.0 gives the resources folder as a native path (ending in a separator); a file URI,
        // as some importers pass, is read as one.
        // SAFETY: resourcePath is NULL or a NUL-terminated string (the function's contract).
        let location = unsafe { cstr(resource_path) }.filter(|p| !p.is_empty()).and_then(|p| {
            if p.starts_with("file:") {
                crate::start_file::uri_to_path(p)
            } else {
                Some(std::path::PathBuf::from(p))
            }
        });
        if inst.use_resources(F, location) {
            inst.into_raw()
        } else {
            std::ptr::null_mut()
        }
    })
}

/// # Safety
/// `c` is NULL or an instance returned by `instantiate::<M>`, freed at most once.
pub unsafe fn free_instance<M: CoSimulation>(c: fmi3Instance) {
    // SAFETY: the caller's contract.
    unsafe { core::free::<M>(c, "fmi3FreeInstance", Function::FreeInstance.allowed()) }
}

/// fmi3EnterInitializationMode: the experiment's times (FMI 2.0's fmi2SetupExperiment), then
/// Initialization Mode. A refused time changes nothing.
pub fn enter_initialization_mode<M: CoSimulation>(inst: &mut Instance<M>, start: f64, stop: Option<f64>) -> Status {
    match core::setup_experiment(inst, "fmi3EnterInitializationMode", start, stop) {
        Status::Ok => core::enter_initialization_mode(inst),
        s => s,
    }
}

/// fmi3DoStep: never an early return, an event or a request to terminate.
pub fn do_step<M: CoSimulation>(inst: &mut Instance<M>, t: f64, h: f64, last_successful_time: &mut f64) -> Status {
    let s = core::do_step(inst, "fmi3DoStep", t, h);
    *last_successful_time = core::last_successful_time(inst);
    s
}

pub fn get_float64<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [f64]) -> Status {
    core::get_real(inst, "fmi3GetFloat64", vrs, out)
}

pub fn get_int32<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [i32]) -> Status {
    core::get_integer(inst, "fmi3GetInt32", Ints::Int32, vrs, out)
}

/// Enumerations are Int64 in FMI 3.0.
pub fn get_int64<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [i64]) -> Status {
    let mut narrow = vec![0; out.len()];
    let s = core::get_integer(inst, "fmi3GetInt64", Ints::Enumerations, vrs, &mut narrow);
    if s == Status::Ok {
        for (o, x) in out.iter_mut().zip(narrow) {
            *o = x as i64;
        }
    }
    s
}

/// Structural parameters (array sizes) are UInt64 in FMI 3.0.
pub fn get_uint64<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [u64]) -> Status {
    let mut narrow = vec![0; out.len()];
    let s = core::get_integer(inst, "fmi3GetUInt64", Ints::Structural, vrs, &mut narrow);
    if s == Status::Ok {
        // Their rows' minimum is 1: never negative.
        for (o, x) in out.iter_mut().zip(narrow) {
            *o = x.max(0) as u64;
        }
    }
    s
}

pub fn get_boolean<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [bool]) -> Status {
    core::get_boolean(inst, "fmi3GetBoolean", vrs, out)
}

pub fn get_string<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [*const c_char]) -> Status {
    core::get_string(inst, "fmi3GetString", vrs, out)
}

pub fn set_float64<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[f64]) -> Status {
    core::set_real(inst, "fmi3SetFloat64", vrs, vals)
}

pub fn set_int32<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[i32]) -> Status {
    let wide: Vec<i64> = vals.iter().map(|&x| x as i64).collect();
    core::set_integer(inst, "fmi3SetInt32", Ints::Int32, vrs, &wide)
}

pub fn set_int64<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[i64]) -> Status {
    core::set_integer(inst, "fmi3SetInt64", Ints::Enumerations, vrs, vals)
}

pub fn set_uint64<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[u64]) -> Status {
    // Every row's range lies within i32: a larger value is refused by name, as it was given.
    for (&vr, &x) in vrs.iter().zip(vals) {
        if i32::try_from(x).is_err() {
            let table = M::table();
            let Some(i) = table.index_of_vr(vr) else { break };
            let v = &table.vars()[i];
            return inst.error(&format!(
                "fmi3SetUInt64: {} = {x} is out of range: allowed {}; the value was not set",
                v.name,
                v.range_text()
            ));
        }
    }
    let wide: Vec<i64> = vals.iter().map(|&x| x as i64).collect();
    core::set_integer(inst, "fmi3SetUInt64", Ints::Structural, vrs, &wide)
}

pub fn set_boolean<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[bool]) -> Status {
    core::set_boolean(inst, "fmi3SetBoolean", vrs, vals)
}

/// # Safety
/// Each pointer of `vals` is NULL or a NUL-terminated string.
pub unsafe fn set_string<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[*const c_char]) -> Status {
    // SAFETY: the caller's contract.
    unsafe { core::set_string(inst, "fmi3SetString", vrs, vals) }
}

/// A getter or setter of a type no variable of this FMU has: nothing to do for no value
/// references, else the first one is refused by name.
pub fn no_variable_of_type<M: CoSimulation>(inst: &mut Instance<M>, func: &str, vrs: &[u32]) -> Status {
    match vrs.first() {
        None => Status::Ok,
        Some(&vr) => {
            let table = M::table();
            let what = if vr == time_vr(table) {
                "time, the independent variable, of type Float64".to_string()
            } else {
                table
                    .index_of_vr(vr)
                    .map(|i| format!("{} of type {}", table.vars()[i].name, inst.type_name(i)))
                    .or_else(|| table.index_of_array_vr(vr).map(|k| format!("{}, an array of type Float64", table.arrays()[k].name)))
                    .unwrap_or_else(|| "unknown".into())
            };
            inst.error(&format!("{func}: value reference {vr} is {what}; this FMU has no variable of this type"))
        }
    }
}

/// An instantiate function of an interface this FMU does not provide: logged (with loggingOn),
/// and NULL.
pub fn refuse_interface(
    env: fmi3InstanceEnvironment,
    log: fmi3LogMessageCallback,
    logging_on: bool,
    func: &str,
    interface: &str,
) -> fmi3Instance {
    guarded(std::ptr::null_mut(), || {
        if !logging_on {
            return std::ptr::null_mut();
        }
        let text =
            std::ffi::CString::new(format!("{func}: not supported: this FMU is Co-Simulation only, not {interface}")).unwrap_or_default();
        Logger3 { callback: log, env }.emit(Status::Error, c"logStatusError", &text);
        std::ptr::null_mut()
    })
}

/// A state from serialised bytes, checked against this version's states.
pub fn deserialize<M: CoSimulation>(bytes: &[u8]) -> Result<Saved<M::Snapshot>, String> {
    core::deserialize::<M>(bytes, &rules::<M>())
}
