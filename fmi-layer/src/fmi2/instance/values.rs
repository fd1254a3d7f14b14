//! fmi2Get* and fmi2Set*: value references checked against the table, types, causality and
//! variability, ranges and enumeration items; a refused call changes nothing.

use std::ffi::CString;

use fmi_sys::fmi2::*;

use super::{cstr, Instance, OK};
use crate::fmi2::state_machine::State;
use crate::model::CoSimulation;
use crate::table::{Causality, Value, Values, VarType, Variability, Variable};

/// Look a value reference up, checking it names a variable of the type the function handles.
fn lookup<M: CoSimulation>(inst: &Instance<M>, func: &str, vr: u32, want: &[VarType]) -> Result<usize, fmi2Status> {
    let table = M::table();
    let Some(i) = table.index_of_vr(vr) else {
        return Err(inst.error(&format!("{func}: unknown value reference {vr}")));
    };
    let v = &table.vars()[i];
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
        && idx.iter().any(|&i| matches!(M::table().vars()[i].causality, Causality::Output | Causality::CalculatedParameter))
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
        let v = &M::table().vars()[i];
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
