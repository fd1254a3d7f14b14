//! The lifecycle: a new instance and its start values, freeing it, debug logging, the
//! experiment's times, initialisation, stepping, terminate and reset.

use std::ffi::c_void;
use std::path::PathBuf;

use super::{guarded, settable_values, Instance, Rules, Saved, Sink, State, Status};
use crate::model::CoSimulation;

/// Relative tolerance on communication points and the stop time.
fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

impl<M: CoSimulation> Instance<M> {
    /// A new instance in state Instantiated, logging through `sink`.
    pub fn new(sink: Box<dyn Sink>, rules: Rules, logging_on: bool) -> Self {
        let info = M::info();
        Instance {
            sink,
            rules,
            logging_on,
            categories: vec![true; info.log_categories.len()],
            state: State::Instantiated,
            values: M::table().start_values(),
            defaults: M::table().start_values(),
            model: None,
            built_from: None,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            resources: None,
            strings: Vec::new(),
            states: Vec::new(),
            built_inputs: None,
            step_size: None,
        }
    }

    /// Take the FMU's resources folder; start values shipped in it (a case of a cross-check
    /// tree) become the instance's defaults. False (logged) when that file cannot be read.
    pub fn use_resources(&mut self, func: &str, location: Option<PathBuf>) -> bool {
        self.resources = location.clone().filter(|dir| dir.is_dir());
        if let Some(file) = location.map(|dir| dir.join(crate::start_file::FILE)).filter(|f| f.is_file()) {
            let parsed = std::fs::read_to_string(&file)
                .map_err(|e| format!("cannot read {}: {e}", file.display()))
                .and_then(|text| crate::start_file::parse(M::table(), &text, &|t| crate::enum_items::<M>(t)));
            match parsed {
                Ok(overrides) => {
                    self.defaults = crate::start_file::defaults(M::table(), &overrides);
                    self.values = self.defaults.clone();
                    self.info(&format!("{func}: {} start values from {}", overrides.len(), file.display()));
                }
                Err(e) => {
                    self.error(&format!("{func}: {e}"));
                    return false;
                }
            }
        }
        self.info(&format!("{func}: {} instantiated", M::info().model_identifier));
        true
    }

    /// The instance on the heap, as the C ABI hands it out.
    pub fn into_raw(self) -> *mut c_void {
        Box::into_raw(Box::new(self)) as *mut c_void
    }
}

/// Free an instance and the FMU states it still owns, if `allowed` holds its state.
///
/// # Safety
/// `c` is NULL or an instance returned by `Instance::<M>::into_raw`, freed at most once.
pub unsafe fn free<M: CoSimulation>(c: *mut c_void, func: &str, allowed: &[State]) {
    guarded((), || {
        if c.is_null() {
            return;
        }
        // SAFETY: an instance this library returned, freed once.
        let inst = unsafe { &*(c as *mut Instance<M>) };
        if !allowed.contains(&inst.state) {
            inst.error(&format!("{func}: illegal call sequence"));
            return;
        }
        // SAFETY: an instance `into_raw` returned (Box::into_raw), freed once.
        let inst = unsafe { Box::from_raw(c as *mut Instance<M>) };
        for &p in &inst.states {
            // SAFETY: states this instance allocated and the importer did not free.
            drop(unsafe { Box::from_raw(p as *mut Saved<M::Snapshot>) });
        }
        drop(inst);
    })
}

/// Debug logging on or off, for the named categories (all when none is named). FMI 2.0 sets the
/// whole list: on for the named ones only. FMI 3.0 switches the named ones and leaves the others
/// (`Rules::errors_always_logged`).
pub fn set_debug_logging<M: CoSimulation>(inst: &mut Instance<M>, func: &str, on: bool, categories: &[&str]) -> Status {
    let infos = M::info().log_categories;
    let mut named = Vec::with_capacity(categories.len());
    for c in categories {
        match infos.iter().position(|i| i.0 == *c) {
            Some(i) => named.push(i),
            None => {
                let known: Vec<&str> = infos.iter().map(|i| i.0).collect();
                return inst.error(&format!("{func}: unknown category {c:?}; known: {known:?}"));
            }
        }
    }
    if inst.rules.errors_always_logged {
        let mut enabled = vec![categories.is_empty(); infos.len()];
        named.iter().for_each(|&i| enabled[i] = true);
        inst.logging_on = on;
        inst.categories = if on { enabled } else { vec![true; infos.len()] };
    } else {
        // Per category: logging off means every category off, so make that explicit first.
        if !inst.logging_on {
            inst.categories = vec![false; infos.len()];
            inst.logging_on = true;
        }
        if named.is_empty() {
            inst.categories = vec![on; infos.len()];
        }
        named.iter().for_each(|&i| inst.categories[i] = on);
    }
    Status::Ok
}

/// `set_debug_logging` with the importer's array of `n` category names.
///
/// # Safety
/// `categories` is NULL or points to `n` pointers, each NULL or a NUL-terminated string.
pub unsafe fn set_debug_logging_from<M: CoSimulation>(
    inst: &mut Instance<M>,
    func: &str,
    on: bool,
    n: usize,
    categories: *const *const std::ffi::c_char,
) -> Status {
    // SAFETY: the caller's contract (n = 0 may be NULL).
    let Some(ptrs) = (unsafe { super::slice(categories, n) }) else { return inst.null_argument(func) };
    let mut names = Vec::with_capacity(n);
    for &p in ptrs {
        // SAFETY: each entry is NULL or a NUL-terminated string (the caller's contract).
        match unsafe { super::cstr(p) } {
            Some(s) => names.push(s),
            None => return inst.report(func, "a category is NULL or not UTF-8"),
        }
    }
    set_debug_logging(inst, func, on, &names)
}

/// The experiment's start and (optional) stop time.
pub fn setup_experiment<M: CoSimulation>(inst: &mut Instance<M>, func: &str, start: f64, stop: Option<f64>) -> Status {
    if !start.is_finite() {
        return inst.error(&format!("{func}: startTime = {start} must be finite"));
    }
    if let Some(s) = stop {
        if !(s.is_finite() && s >= start) {
            return inst.error(&format!("{func}: stopTime = {s} must be finite and >= startTime = {start}"));
        }
    }
    inst.start_time = start;
    inst.time = start;
    inst.stop_time = stop;
    Status::Ok
}

pub fn enter_initialization_mode<M: CoSimulation>(inst: &mut Instance<M>) -> Status {
    inst.state = State::InitializationMode;
    Status::Ok
}

pub fn exit_initialization_mode<M: CoSimulation>(inst: &mut Instance<M>, func: &str) -> Status {
    // A bad parameter combination is reported here; the instance stays in initialization mode
    // so the importer can correct the value and try again. The start is built from the values
    // current now: a model built earlier (for an output read) is rebuilt if any parameter or
    // input has changed since.
    if inst.built_inputs.as_ref() != Some(&settable_values::<M>(&inst.values)) {
        inst.model = None;
    }
    if let Err(e) = inst.ensure_model() {
        return inst.error(&format!("{func}: {e}"));
    }
    inst.state = State::StepComplete;
    inst.info(&format!("{func}: model built"));
    Status::Ok
}

/// Configuration Mode (FMI 3.0), entered from and left to Instantiated.
pub fn enter_configuration_mode<M: CoSimulation>(inst: &mut Instance<M>, func: &str) -> Status {
    if !(0..M::table().vars().len()).any(|i| M::table().is_structural(i)) {
        return inst.error(&format!("{func}: {} has no structural parameters", M::info().model_identifier));
    }
    inst.state = State::ConfigurationMode;
    Status::Ok
}

pub fn exit_configuration_mode<M: CoSimulation>(inst: &mut Instance<M>) -> Status {
    inst.state = State::Instantiated;
    Status::Ok
}

pub fn terminate<M: CoSimulation>(inst: &mut Instance<M>) -> Status {
    inst.state = State::Terminated;
    Status::Ok
}

pub fn reset<M: CoSimulation>(inst: &mut Instance<M>) -> Status {
    inst.values = inst.defaults.clone();
    inst.model = None;
    inst.built_from = None;
    inst.built_inputs = None;
    inst.time = 0.0;
    inst.start_time = 0.0;
    inst.stop_time = None;
    inst.step_size = None;
    inst.state = State::Instantiated;
    Status::Ok
}

pub fn do_step<M: CoSimulation>(inst: &mut Instance<M>, func: &str, t: f64, h: f64) -> Status {
    if !(h.is_finite() && h > 0.0) {
        return inst.error(&format!("{func}: communicationStepSize = {h} must be > 0"));
    }
    if !t.is_finite() || (t - inst.time).abs() > time_tolerance(inst.time) {
        return inst.error(&format!("{func}: currentCommunicationPoint = {t} s does not match the FMU time {} s", inst.time));
    }
    if let Some(stop) = inst.stop_time {
        if t + h > stop + time_tolerance(stop) {
            return inst.error(&format!("{func}: the step to {} s passes stopTime = {stop} s", t + h));
        }
    }
    if !M::info().capabilities.variable_step {
        match inst.step_size {
            Some(h0) if (h - h0).abs() > time_tolerance(h0) => {
                return inst.error(&format!(
                    "{func}: communicationStepSize = {h} s differs from {h0} s: canHandleVariableCommunicationStepSize is false"
                ))
            }
            _ => inst.step_size = Some(h),
        }
    }
    // Disjoint borrows of the model and the values: no copy of every variable per step.
    let Some(model) = inst.model.as_mut() else {
        return inst.error(&format!("{func}: no model (internal)"));
    };
    match model.do_step(h, &inst.values) {
        Ok(()) => {
            model.publish_outputs(&mut inst.values);
            inst.time = t + h;
            Status::Ok
        }
        Err(e) => {
            inst.state = State::Error;
            inst.error(&format!("{func}: {e}"))
        }
    }
}

/// The time of the last successful step (the start before any).
pub fn last_successful_time<M: CoSimulation>(inst: &Instance<M>) -> f64 {
    inst.time
}

pub fn unsupported<M: CoSimulation>(inst: &mut Instance<M>, func: &str, why: &str) -> Status {
    inst.error(&format!("{func}: not supported: {why}"))
}
