//! One FMU instance and the behaviour of every FMI 2.0 function on it, generic over the model.
//! The C ABI wrappers in `exports` only convert pointers; every rule lives here.
//!
//! Rules that hold throughout:
//! - a call in a state the standard does not allow is refused with "illegal call sequence";
//! - a refused call (bad value, bad state, bad argument) changes nothing, so the instance stays
//!   usable;
//! - a panic never crosses the C boundary: it is caught, logged, and returned as fmi2Error.

use std::ffi::{c_char, CStr, CString};

use fmi_sys::fmi2::*;
use serde::{Deserialize, Serialize};

use super::state_machine::{Function, State};
use super::{Causality, CoSimulation, Value, Values, VarType, Variability, Variable};

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;

type Logger = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

/// Relative tolerance on communication points and the stop time.
fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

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
    /// Strings handed out by fmi2GetString stay valid until the next call.
    strings: Vec<CString>,
    /// FMU states this instance handed out and the importer has not freed: the FMU owns them and
    /// frees them with the instance.
    states: Vec<usize>,
    /// The settable values (parameters and inputs) the model's start was built from.
    built_inputs: Option<Vec<Value>>,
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

/// Serialized FMU state: magic, format version, GUID, then the postcard encoding of `Saved`.
const MAGIC: &[u8; 8] = b"GDFMUST\0";
const FORMAT_VERSION: u32 = 1;

/// Parameters and inputs: everything the model's static start depends on.
fn settable_values<M: CoSimulation>(values: &Values) -> Vec<Value> {
    M::table()
        .vars
        .iter()
        .zip(&values.0)
        .filter(|(v, _)| matches!(v.causality, Causality::Parameter | Causality::Input))
        .map(|(_, x)| x.clone())
        .collect()
}

fn parameter_values<M: CoSimulation>(values: &Values) -> Vec<Value> {
    M::table().vars.iter().zip(&values.0).filter(|(v, _)| v.causality == Causality::Parameter).map(|(_, x)| x.clone()).collect()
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
    fn ensure_model(&mut self) -> Result<(), String> {
        let params = parameter_values::<M>(&self.values);
        if self.model.is_none() || self.built_from.as_ref() != Some(&params) {
            let model = M::build(&self.values)?;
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
    match super::panic::catch(|| f(&mut *inst)) {
        Ok(s) => s,
        Err(what) => {
            inst.state = State::Error;
            inst.error(&format!("{name}: internal error (caught panic: {what}); reset or free the instance"))
        }
    }
}

/// Catch panics of functions without an instance.
pub fn guarded<T>(fallback: T, f: impl FnOnce() -> T) -> T {
    super::panic::catch(f).unwrap_or(fallback)
}

unsafe fn cstr<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes a NUL-terminated string.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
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
        let info = M::info();
        let mut inst = Instance::<M> {
            name: CString::new(name).unwrap_or_default(),
            logger,
            env: cb.componentEnvironment,
            logging_on: logging_on != 0,
            categories: vec![true; info.log_categories.len()],
            state: State::Instantiated,
            values: M::table().start_values(),
            defaults: M::table().start_values(),
            model: None,
            built_from: None,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            strings: Vec::new(),
            states: Vec::new(),
            built_inputs: None,
        };
        if name.is_empty() {
            inst.error("fmi2Instantiate: instanceName must be a non-empty string");
            return std::ptr::null_mut();
        }
        if fmu_type != fmi2Type_fmi2CoSimulation {
            inst.error("fmi2Instantiate: this FMU supports Co-Simulation only (fmuType = fmi2CoSimulation)");
            return std::ptr::null_mut();
        }
        let expected = super::guid::<M>();
        // SAFETY: fmuGUID is NULL or a NUL-terminated string (fmi2Instantiate's contract).
        match unsafe { cstr(guid) } {
            Some(g) if g == expected => {}
            g => {
                inst.error(&format!("fmi2Instantiate: GUID {:?} does not match this FMU's {expected}", g.unwrap_or("NULL")));
                return std::ptr::null_mut();
            }
        }
        // Start values shipped with this FMU (a case of a cross-check tree) become its defaults.
        // SAFETY: fmuResourceLocation is NULL or a NUL-terminated URI (fmi2Instantiate's contract).
        let location = unsafe { cstr(resources) }.and_then(super::start_file::uri_to_path);
        if let Some(file) = location.map(|dir| dir.join(super::start_file::FILE)).filter(|f| f.is_file()) {
            let parsed = std::fs::read_to_string(&file)
                .map_err(|e| format!("cannot read {}: {e}", file.display()))
                .and_then(|text| super::start_file::parse(M::table(), &text, &|t| super::enum_items::<M>(t)));
            match parsed {
                Ok(overrides) => {
                    inst.defaults = super::start_file::defaults(M::table(), &overrides);
                    inst.values = inst.defaults.clone();
                    inst.info(&format!("fmi2Instantiate: {} start values from {}", overrides.len(), file.display()));
                }
                Err(e) => {
                    inst.error(&format!("fmi2Instantiate: {e}"));
                    return std::ptr::null_mut();
                }
            }
        }
        inst.info(&format!("fmi2Instantiate: {} instantiated", info.model_identifier));
        Box::into_raw(Box::new(inst)) as fmi2Component
    })
}

/// # Safety
/// `c` is NULL or a component returned by `instantiate::<M>`, freed at most once.
pub unsafe fn free_instance<M: CoSimulation>(c: fmi2Component) {
    guarded((), || {
        if c.is_null() {
            return;
        }
        // SAFETY: a component returned by fmi2Instantiate, freed once.
        let inst = unsafe { &*(c as *mut Instance<M>) };
        if !Function::FreeInstance.is_allowed_in(inst.state) {
            inst.error("fmi2FreeInstance: illegal call sequence");
            return;
        }
        // SAFETY: a component fmi2Instantiate returned (Box::into_raw), freed once.
        let inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
        for &p in &inst.states {
            // SAFETY: states this instance allocated and the importer did not free.
            drop(unsafe { Box::from_raw(p as *mut Saved<M::Snapshot>) });
        }
        drop(inst);
    })
}

pub fn set_debug_logging<M: CoSimulation>(inst: &mut Instance<M>, on: bool, categories: &[&str]) -> fmi2Status {
    let infos = M::info().log_categories;
    let mut enabled = vec![categories.is_empty(); infos.len()];
    for c in categories {
        match infos.iter().position(|i| i.0 == *c) {
            Some(i) => enabled[i] = true,
            None => {
                let known: Vec<&str> = infos.iter().map(|i| i.0).collect();
                return inst.error(&format!("fmi2SetDebugLogging: unknown category {c:?}; known: {known:?}"));
            }
        }
    }
    inst.logging_on = on;
    inst.categories = if on { enabled } else { vec![true; infos.len()] };
    OK
}

pub fn setup_experiment<M: CoSimulation>(inst: &mut Instance<M>, start: f64, stop: Option<f64>) -> fmi2Status {
    if !start.is_finite() {
        return inst.error(&format!("fmi2SetupExperiment: startTime = {start} must be finite"));
    }
    if let Some(s) = stop {
        if !(s.is_finite() && s >= start) {
            return inst.error(&format!("fmi2SetupExperiment: stopTime = {s} must be finite and >= startTime = {start}"));
        }
    }
    inst.start_time = start;
    inst.time = start;
    inst.stop_time = stop;
    OK
}

pub fn enter_initialization_mode<M: CoSimulation>(inst: &mut Instance<M>) -> fmi2Status {
    inst.state = State::InitializationMode;
    OK
}

pub fn exit_initialization_mode<M: CoSimulation>(inst: &mut Instance<M>) -> fmi2Status {
    // A bad parameter combination is reported here; the instance stays in initialization mode
    // so the importer can correct the value and try again. The start is built from the values
    // current now: a model built earlier (for an output read) is rebuilt if any parameter or
    // input has changed since.
    if inst.built_inputs.as_ref() != Some(&settable_values::<M>(&inst.values)) {
        inst.model = None;
    }
    if let Err(e) = inst.ensure_model() {
        return inst.error(&format!("fmi2ExitInitializationMode: {e}"));
    }
    inst.state = State::StepComplete;
    inst.info("fmi2ExitInitializationMode: model built, at static equilibrium");
    OK
}

pub fn terminate<M: CoSimulation>(inst: &mut Instance<M>) -> fmi2Status {
    inst.state = State::Terminated;
    OK
}

pub fn reset<M: CoSimulation>(inst: &mut Instance<M>) -> fmi2Status {
    inst.values = inst.defaults.clone();
    inst.model = None;
    inst.built_from = None;
    inst.built_inputs = None;
    inst.time = 0.0;
    inst.start_time = 0.0;
    inst.stop_time = None;
    inst.state = State::Instantiated;
    OK
}

/// Look a value reference up, checking it names a variable of the type the function handles.
fn lookup<M: CoSimulation>(inst: &Instance<M>, func: &str, vr: u32, want: &[VarType]) -> Result<usize, fmi2Status> {
    let table = M::table();
    let Some(i) = table.index_of_vr(vr) else {
        return Err(inst.error(&format!("{func}: unknown value reference {vr}")));
    };
    let v = &table.vars[i];
    let ok = want.iter().any(|w| match (w, v.ty) {
        (VarType::Enumeration(_), VarType::Enumeration(_)) => true,
        (a, b) => *a == b,
    });
    if !ok {
        return Err(inst.error(&format!("{func}: value reference {vr} is {} of type {:?}", v.name, v.ty)));
    }
    Ok(i)
}

fn get_values<M: CoSimulation>(inst: &mut Instance<M>, func: &str, vrs: &[u32], want: &[VarType]) -> Result<Vec<usize>, fmi2Status> {
    let idx = vrs.iter().map(|&vr| lookup(inst, func, vr, want)).collect::<Result<Vec<_>, _>>()?;
    // Before the end of initialisation, outputs and calculated parameters come from a model built
    // on the current parameters.
    if inst.state == State::InitializationMode
        && idx.iter().any(|&i| matches!(M::table().vars[i].causality, Causality::Output | Causality::CalculatedParameter))
    {
        if let Err(e) = inst.ensure_model() {
            return Err(inst.error(&format!("{func}: {e}")));
        }
    }
    Ok(idx)
}

/// Copy the values of `vrs` into `out`, each converted by `read`.
fn get_into<M: CoSimulation, T>(
    inst: &mut Instance<M>,
    func: &str,
    vrs: &[u32],
    want: &[VarType],
    out: &mut [T],
    read: impl Fn(&Values, usize) -> T,
) -> fmi2Status {
    match get_values(inst, func, vrs, want) {
        Ok(idx) => {
            for (o, i) in out.iter_mut().zip(idx) {
                *o = read(&inst.values, i);
            }
            OK
        }
        Err(s) => s,
    }
}

pub fn get_real<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
    get_into(inst, "fmi2GetReal", vrs, &[VarType::Real], out, Values::real)
}

pub fn get_integer<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [i32]) -> fmi2Status {
    get_into(inst, "fmi2GetInteger", vrs, &[VarType::Integer, VarType::Enumeration("")], out, Values::integer)
}

pub fn get_boolean<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [fmi2Boolean]) -> fmi2Status {
    get_into(inst, "fmi2GetBoolean", vrs, &[VarType::Boolean], out, |v, i| v.boolean(i) as fmi2Boolean)
}

pub fn get_string<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], out: &mut [fmi2String]) -> fmi2Status {
    match get_values(inst, "fmi2GetString", vrs, &[VarType::String]) {
        Ok(idx) => {
            inst.strings = idx
                .iter()
                .map(|&i| match &inst.values.0[i] {
                    Value::String(s) => CString::new(s.as_str()).unwrap_or_default(),
                    _ => CString::default(),
                })
                .collect();
            for (o, s) in out.iter_mut().zip(&inst.strings) {
                *o = s.as_ptr();
            }
            OK
        }
        Err(s) => s,
    }
}

/// May this variable be set now? (FMI 2.0 §3.2.3: fixed parameters only before the end of
/// initialisation; inputs in every settable state; outputs and calculated parameters never.)
fn check_settable<M: CoSimulation>(inst: &Instance<M>, func: &str, v: &Variable) -> Result<(), fmi2Status> {
    let ok = match (v.causality, v.variability, inst.state) {
        (Causality::Input, _, _) => true,
        (Causality::Parameter, Variability::Tunable, _) => true,
        (Causality::Parameter, _, State::Instantiated | State::InitializationMode) => true,
        (Causality::Parameter, _, _) => {
            return Err(inst.error(&format!(
                "{func}: {} is a fixed parameter: it can be set only before fmi2ExitInitializationMode (use fmi2Reset to change it)",
                v.name
            )))
        }
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        Err(inst.error(&format!("{func}: {} is {:?}: it cannot be set", v.name, v.causality)))
    }
}

fn check_range<M: CoSimulation>(inst: &Instance<M>, func: &str, v: &Variable, x: f64) -> Result<(), fmi2Status> {
    let bad = !x.is_finite() || v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m);
    if bad {
        let unit = v.unit.map(|u| format!(" {u}")).unwrap_or_default();
        return Err(inst.error(&format!(
            "{func}: {} = {x}{unit} is out of range: allowed {}{unit}; the value was not set",
            v.name,
            v.range_text()
        )));
    }
    if let (VarType::Enumeration(t), Some(e)) =
        (v.ty, M::info().enum_types.iter().find(|e| matches!(v.ty, VarType::Enumeration(n) if n == e.name)))
    {
        if !e.items.iter().any(|i| i.1 as f64 == x) {
            let items: Vec<String> = e.items.iter().map(|i| format!("{} = {}", i.1, i.0)).collect();
            return Err(inst.error(&format!("{func}: {} = {x} is not an item of {t}: allowed {}", v.name, items.join(", "))));
        }
    }
    Ok(())
}

/// Check every value first, then set them all: a refused call changes nothing.
fn set_values<M: CoSimulation>(
    inst: &mut Instance<M>,
    func: &str,
    vrs: &[u32],
    want: &[VarType],
    values: Vec<Value>,
    as_f64: impl Fn(&Value) -> Option<f64>,
) -> fmi2Status {
    let mut idx = Vec::with_capacity(vrs.len());
    for (&vr, x) in vrs.iter().zip(&values) {
        let i = match lookup(inst, func, vr, want) {
            Ok(i) => i,
            Err(s) => return s,
        };
        let v = &M::table().vars[i];
        if let Err(s) = check_settable(inst, func, v) {
            return s;
        }
        if let Some(f) = as_f64(x) {
            if let Err(s) = check_range(inst, func, v, f) {
                return s;
            }
        }
        idx.push(i);
    }
    for (i, x) in idx.into_iter().zip(values) {
        inst.values.set(i, x);
    }
    OK
}

pub fn set_real<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[f64]) -> fmi2Status {
    let values = vals.iter().map(|&x| Value::Real(x)).collect();
    set_values(inst, "fmi2SetReal", vrs, &[VarType::Real], values, |v| match v {
        Value::Real(x) => Some(*x),
        _ => None,
    })
}

pub fn set_integer<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[i32]) -> fmi2Status {
    let values = vals.iter().map(|&x| Value::Integer(x)).collect();
    set_values(inst, "fmi2SetInteger", vrs, &[VarType::Integer, VarType::Enumeration("")], values, |v| match v {
        Value::Integer(x) => Some(*x as f64),
        _ => None,
    })
}

pub fn set_boolean<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[fmi2Boolean]) -> fmi2Status {
    let values = vals.iter().map(|&x| Value::Boolean(x != 0)).collect();
    set_values(inst, "fmi2SetBoolean", vrs, &[VarType::Boolean], values, |_| None)
}

pub fn set_string<M: CoSimulation>(inst: &mut Instance<M>, vrs: &[u32], vals: &[fmi2String]) -> fmi2Status {
    let mut values = Vec::with_capacity(vals.len());
    for &p in vals {
        // SAFETY: each pointer of the importer's string array is NULL or a NUL-terminated string.
        match unsafe { cstr(p) } {
            Some(s) => values.push(Value::String(s.to_string())),
            None => return inst.error("fmi2SetString: NULL or non-UTF-8 string"),
        }
    }
    set_values(inst, "fmi2SetString", vrs, &[VarType::String], values, |_| None)
}

pub fn do_step<M: CoSimulation>(inst: &mut Instance<M>, t: f64, h: f64) -> fmi2Status {
    if !(h.is_finite() && h > 0.0) {
        return inst.error(&format!("fmi2DoStep: communicationStepSize = {h} must be > 0"));
    }
    if !t.is_finite() || (t - inst.time).abs() > time_tolerance(inst.time) {
        return inst.error(&format!("fmi2DoStep: currentCommunicationPoint = {t} s does not match the FMU time {} s", inst.time));
    }
    if let Some(stop) = inst.stop_time {
        if t + h > stop + time_tolerance(stop) {
            return inst.error(&format!("fmi2DoStep: the step to {} s passes stopTime = {stop} s", t + h));
        }
    }
    let values = inst.values.clone();
    let Some(model) = inst.model.as_mut() else {
        return inst.error("fmi2DoStep: no model (internal)");
    };
    match model.do_step(h, &values) {
        Ok(()) => {
            model.publish(&mut inst.values);
            inst.time = t + h;
            OK
        }
        Err(e) => {
            inst.state = State::Error;
            inst.error(&format!("fmi2DoStep: {e}"))
        }
    }
}

/// # Safety
/// `out` is NULL or points to an fmi2FMUstate slot holding NULL or a state of this instance.
pub unsafe fn get_fmu_state<M: CoSimulation>(inst: &mut Instance<M>, out: *mut fmi2FMUstate) -> fmi2Status {
    if out.is_null() {
        return inst.error("fmi2GetFMUstate: FMUstate pointer is NULL");
    }
    let saved = Saved {
        state: inst.state,
        values: inst.values.clone(),
        time: inst.time,
        start_time: inst.start_time,
        stop_time: inst.stop_time,
        model: inst.model.as_ref().map(|m| m.snapshot()),
    };
    // SAFETY: `out` points to the importer's fmi2FMUstate slot.
    unsafe {
        if (*out).is_null() {
            *out = inst.own_state(saved);
        } else {
            // A state handed back for reuse is overwritten in place.
            *((*out) as *mut Saved<M::Snapshot>) = saved;
        }
    }
    OK
}

/// # Safety
/// `s` is NULL or a state returned by `get_fmu_state` or `deserialize` for this model, not freed.
pub unsafe fn set_fmu_state<M: CoSimulation>(inst: &mut Instance<M>, s: fmi2FMUstate) -> fmi2Status {
    if s.is_null() {
        return inst.error("fmi2SetFMUstate: FMUstate is NULL");
    }
    // SAFETY: `s` is non-NULL (checked above) and a state this library allocated for this or
    // another live instance of this FMU and not freed (masters may hand one instance's state to
    // another).
    let saved = unsafe { &*(s as *const Saved<M::Snapshot>) }.clone();
    if let Err(e) = check_saved::<M>(&saved) {
        return inst.error(&format!("fmi2SetFMUstate: {e}; nothing was restored"));
    }
    match &saved.model {
        // A state taken before the model existed restores exactly that: no model, so the next
        // exit from initialisation builds the start from the restored values.
        None => {
            inst.model = None;
            inst.built_from = None;
            inst.built_inputs = None;
            inst.values = saved.values.clone();
        }
        Some(snap) => {
            // Reuse the model when the state's parameters are the current model's; else build one
            // aside. Either way the snapshot is checked before anything changes.
            let params = parameter_values::<M>(&saved.values);
            let reuse = inst.model.is_some() && inst.built_from.as_ref() == Some(&params);
            if reuse {
                if let Err(e) = inst.model.as_mut().map_or(Ok(()), |m| m.restore(snap)) {
                    return inst.error(&format!("fmi2SetFMUstate: {e}; nothing was restored"));
                }
            } else {
                let mut model = match M::build(&saved.values) {
                    Ok(m) => m,
                    Err(e) => return inst.error(&format!("fmi2SetFMUstate: {e}; nothing was restored")),
                };
                if let Err(e) = model.restore(snap) {
                    return inst.error(&format!("fmi2SetFMUstate: {e}; nothing was restored"));
                }
                inst.model = Some(model);
                inst.built_from = Some(params);
            }
            inst.built_inputs = Some(settable_values::<M>(&saved.values));
            inst.values = saved.values.clone();
            if let Some(m) = inst.model.as_ref() {
                m.publish(&mut inst.values);
            }
        }
    }
    inst.state = saved.state;
    inst.time = saved.time;
    inst.start_time = saved.start_time;
    inst.stop_time = saved.stop_time;
    OK
}

/// # Safety
/// `s` is NULL or points to a slot holding NULL or a state of this model.
pub unsafe fn free_fmu_state<M: CoSimulation>(inst: &mut Instance<M>, s: *mut fmi2FMUstate) -> fmi2Status {
    if s.is_null() {
        return OK;
    }
    // SAFETY: the importer's slot; a non-NULL entry is a state of this instance, freed once.
    unsafe {
        if !(*s).is_null() {
            let p = *s as usize;
            let Some(k) = inst.states.iter().position(|&q| q == p) else {
                return inst.error("fmi2FreeFMUstate: not a state of this instance (or freed already)");
            };
            inst.states.swap_remove(k);
            drop(Box::from_raw(p as *mut Saved<M::Snapshot>));
            *s = std::ptr::null_mut();
        }
    }
    OK
}

/// # Safety
/// `s` is NULL or a state of this model, not freed.
pub unsafe fn serialize<M: CoSimulation>(s: fmi2FMUstate) -> Result<Vec<u8>, String> {
    if s.is_null() {
        return Err("FMUstate is NULL".into());
    }
    // SAFETY: a state this library allocated.
    let saved = unsafe { &*(s as *const Saved<M::Snapshot>) };
    let mut bytes = MAGIC.to_vec();
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    let guid = super::guid::<M>();
    bytes.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    bytes.extend_from_slice(guid.as_bytes());
    bytes.extend(postcard::to_stdvec(saved).map_err(|e| e.to_string())?);
    Ok(bytes)
}

/// Every value of a state against its variable's type and declared range, and the FMI facts
/// against themselves, before anything is restored.
fn check_saved<M: CoSimulation>(saved: &Saved<M::Snapshot>) -> Result<(), String> {
    let table = M::table();
    if saved.values.0.len() != table.vars.len() {
        return Err(format!("the state holds {} values, the FMU has {} variables", saved.values.0.len(), table.vars.len()));
    }
    for (v, x) in table.vars.iter().zip(&saved.values.0) {
        let num = match (v.ty, x) {
            (VarType::Real, Value::Real(r)) => Some(*r),
            (VarType::Integer | VarType::Enumeration(_), Value::Integer(i)) => Some(*i as f64),
            (VarType::Boolean, Value::Boolean(_)) | (VarType::String, Value::String(_)) => None,
            _ => return Err(format!("{} has the wrong type in the state", v.name)),
        };
        if let Some(x) = num {
            if matches!(v.causality, Causality::Parameter | Causality::Input)
                && (!x.is_finite() || v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m))
            {
                return Err(format!("{} = {x:?} in the state is out of range: allowed {}", v.name, v.range_text()));
            }
            if !x.is_finite() {
                return Err(format!("{} = {x:?} in the state is not finite", v.name));
            }
        }
    }
    let finite = saved.time.is_finite() && saved.start_time.is_finite() && saved.stop_time.is_none_or(|t| t.is_finite());
    if !finite || saved.time < saved.start_time || saved.stop_time.is_some_and(|t| t < saved.start_time) {
        return Err(format!(
            "times in the state are inconsistent (start {}, time {}, stop {:?})",
            saved.start_time, saved.time, saved.stop_time
        ));
    }
    Ok(())
}

pub fn deserialize<M: CoSimulation>(bytes: &[u8]) -> Result<Saved<M::Snapshot>, String> {
    let rest = bytes.strip_prefix(MAGIC.as_slice()).ok_or("not a serialized GearDyn FMU state (bad magic)")?;
    let (ver, rest) = rest.split_at_checked(4).ok_or("truncated FMU state")?;
    let ver = u32::from_le_bytes(ver.try_into().unwrap());
    if ver != FORMAT_VERSION {
        return Err(format!("FMU state format version {ver}; this FMU reads version {FORMAT_VERSION}"));
    }
    let (len, rest) = rest.split_at_checked(4).ok_or("truncated FMU state")?;
    let len = u32::from_le_bytes(len.try_into().unwrap()) as usize;
    let (guid, rest) = rest.split_at_checked(len).ok_or("truncated FMU state")?;
    if guid != super::guid::<M>().as_bytes() {
        return Err("FMU state was saved by an FMU with another interface (GUID differs)".into());
    }
    let (saved, junk): (Saved<M::Snapshot>, &[u8]) = postcard::take_from_bytes(rest).map_err(|e| format!("corrupt FMU state: {e}"))?;
    if !junk.is_empty() {
        return Err(format!("corrupt FMU state: {} bytes after its end", junk.len()));
    }
    check_saved::<M>(&saved)?;
    Ok(saved)
}

pub fn get_real_status<M: CoSimulation>(inst: &mut Instance<M>, kind: fmi2StatusKind, out: &mut f64) -> fmi2Status {
    if kind == fmi2StatusKind_fmi2LastSuccessfulTime {
        *out = inst.time;
        OK
    } else {
        inst.log(DISCARD, "logStatusDiscard", "fmi2GetRealStatus: only fmi2LastSuccessfulTime is provided");
        DISCARD
    }
}

pub fn get_status_kind<M: CoSimulation>(inst: &mut Instance<M>, func: &str, kind: fmi2StatusKind) -> Result<bool, fmi2Status> {
    match kind {
        k if k == fmi2StatusKind_fmi2DoStepStatus => {
            // Defined only while an asynchronous fmi2DoStep is pending; this FMU never returns fmi2Pending.
            inst.log(DISCARD, "logStatusDiscard", &format!("{func}: fmi2DoStepStatus: no fmi2DoStep is pending"));
            Err(DISCARD)
        }
        k if k == fmi2StatusKind_fmi2Terminated => Ok(false),
        _ => {
            inst.log(DISCARD, "logStatusDiscard", &format!("{func}: status kind {kind} is not provided"));
            Err(DISCARD)
        }
    }
}

pub fn unsupported<M: CoSimulation>(inst: &mut Instance<M>, func: &str, why: &str) -> fmi2Status {
    inst.error(&format!("{func}: not supported: {why}"))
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
}
