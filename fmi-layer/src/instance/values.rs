//! Get and set: value references checked against the table, types, causality and variability,
//! ranges and enumeration items; a refused call changes nothing. Arrays (FMI 3.0) read their
//! elements from scalar rows or from the model.

use std::ffi::{c_char, CString};

use super::{cstr, Instance, State, Status};
use crate::model::CoSimulation;
use crate::table::{ArrayLength, Causality, Value, Values, VarType, Variability, Variable};

/// Which integer rows an integer getter or setter serves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ints {
    /// Integer and Enumeration rows alike (FMI 2.0's fmi2GetInteger).
    All,
    /// Integer rows that size no array (FMI 3.0's Int32).
    Int32,
    /// Enumeration rows (FMI 3.0's Int64).
    Enumerations,
    /// Integer rows that size an array, the structural parameters (FMI 3.0's UInt64).
    Structural,
}

/// What a value reference names: a scalar row, or an array (its index among the table's arrays).
#[derive(Clone, Copy)]
enum Target {
    Scalar(usize),
    Array(usize),
    Time,
}

/// Does row `i` serve a function that wants `want` (and, for integers, `ints`)?
fn type_fits<M: CoSimulation>(i: usize, want: &[VarType], ints: Ints) -> bool {
    let table = M::table();
    let v = &table.vars()[i];
    let structural = table.is_structural(i);
    want.iter().any(|w| match (w, v.ty) {
        (VarType::Enumeration(_), VarType::Enumeration(_)) => matches!(ints, Ints::All | Ints::Enumerations),
        (VarType::Integer, VarType::Integer) => match ints {
            Ints::All => true,
            Ints::Int32 => !structural,
            Ints::Structural => structural,
            Ints::Enumerations => false,
        },
        (a, b) => *a == b,
    })
}

/// Look a value reference up, checking it names a variable of the type the function handles.
fn lookup<M: CoSimulation>(inst: &Instance<M>, func: &str, vr: u32, want: &[VarType], ints: Ints) -> Result<Target, Status> {
    let table = M::table();
    if Some(vr) == inst.rules.time {
        return if want.contains(&VarType::Real) {
            Ok(Target::Time)
        } else {
            Err(inst.error(&format!(
                "{func}: value reference {vr} is time, the independent variable, of type {}",
                (inst.rules.type_name)(VarType::Real, false)
            )))
        };
    }
    if let Some(i) = table.index_of_vr(vr) {
        if type_fits::<M>(i, want, ints) {
            return Ok(Target::Scalar(i));
        }
        let v = &table.vars()[i];
        return Err(inst.error(&format!("{func}: value reference {vr} is {} of type {}", v.name, inst.type_name(i))));
    }
    match table.index_of_array_vr(vr) {
        Some(k) if inst.rules.arrays && want.contains(&VarType::Real) => Ok(Target::Array(k)),
        Some(k) if inst.rules.arrays => Err(inst.error(&format!(
            "{func}: value reference {vr} is {}, an array of type {}",
            table.arrays()[k].name,
            (inst.rules.type_name)(VarType::Real, false)
        ))),
        _ => Err(inst.error(&format!("{func}: unknown value reference {vr}"))),
    }
}

/// The number of values an array holds now.
fn array_len<M: CoSimulation>(values: &Values, k: usize) -> usize {
    let table = M::table();
    match table.arrays()[k].length {
        ArrayLength::Of(names) => names.len(),
        ArrayLength::SizedBy(name) => values.integer(table.index(name)).max(0) as usize,
    }
}

fn targets<M: CoSimulation>(inst: &mut Instance<M>, func: &str, vrs: &[u32], want: &[VarType], ints: Ints) -> Result<Vec<Target>, Status> {
    let idx = vrs.iter().map(|&vr| lookup(inst, func, vr, want, ints)).collect::<Result<Vec<_>, _>>()?;
    // Before the end of initialisation, outputs and calculated parameters come from a model built
    // on the current parameters.
    let computed = |t: &Target| match t {
        Target::Scalar(i) => matches!(M::table().vars()[*i].causality, Causality::Output | Causality::CalculatedParameter),
        Target::Array(_) => true,
        Target::Time => false,
    };
    if inst.state == State::InitializationMode && idx.iter().any(computed) {
        if let Err(e) = inst.ensure_model() {
            return Err(inst.error(&format!("{func}: {e}")));
        }
    }
    Ok(idx)
}

/// Copy the values of scalar rows `vrs` of a non-Real type into `out`, each converted by `read`
/// (only Real has arrays and time: `lookup` gives other types scalars alone).
fn get_into<M: CoSimulation, T>(
    inst: &mut Instance<M>,
    func: &str,
    vrs: &[u32],
    want: &[VarType],
    ints: Ints,
    out: &mut [T],
    read: impl Fn(&Values, usize) -> T,
) -> Status {
    if out.len() != vrs.len() {
        return inst.error(&format!("{func}: {} values asked for, but the value references hold {}", out.len(), vrs.len()));
    }
    match targets(inst, func, vrs, want, ints) {
        Ok(idx) => {
            for (o, t) in out.iter_mut().zip(idx) {
                if let Target::Scalar(i) = t {
                    *o = read(&inst.values, i);
                }
            }
            Status::Ok
        }
        Err(s) => s,
    }
}

/// Real values: `out` holds one value per scalar (and time) and every element of each array, in
/// the order of `vrs`.
pub fn get_real<M: CoSimulation>(inst: &mut Instance<M>, func: &str, vrs: &[u32], out: &mut [f64]) -> Status {
    let idx = match targets(inst, func, vrs, &[VarType::Real], Ints::All) {
        Ok(idx) => idx,
        Err(s) => return s,
    };
    let len = |t: &Target| match t {
        Target::Scalar(_) | Target::Time => 1,
        Target::Array(k) => array_len::<M>(&inst.values, *k),
    };
    let total: usize = idx.iter().map(len).sum();
    if total != out.len() {
        return inst.error(&format!("{func}: {} values asked for, but the value references hold {total}", out.len()));
    }
    let mut at = 0;
    for t in idx {
        let n = len(&t);
        let o = &mut out[at..at + n];
        match t {
            Target::Scalar(i) => o[0] = inst.values.real(i),
            Target::Time => o[0] = inst.time,
            Target::Array(k) => match M::table().arrays()[k].length {
                ArrayLength::Of(_) => {
                    for (o, &i) in o.iter_mut().zip(M::table().array_elements(k)) {
                        *o = inst.values.real(i);
                    }
                }
                // Before the model exists (Instantiated, Configuration Mode, or a restored state
                // taken then) the array is zeros, like the scalar outputs' start.
                ArrayLength::SizedBy(_) => match &inst.model {
                    Some(m) => m.read_array(k, o),
                    None => o.fill(0.0),
                },
            },
        }
        at += n;
    }
    Status::Ok
}

pub fn get_integer<M: CoSimulation>(inst: &mut Instance<M>, func: &str, ints: Ints, vrs: &[u32], out: &mut [i32]) -> Status {
    get_into(inst, func, vrs, &[VarType::Integer, VarType::Enumeration("")], ints, out, Values::integer)
}

pub fn get_boolean<M: CoSimulation>(inst: &mut Instance<M>, func: &str, vrs: &[u32], out: &mut [bool]) -> Status {
    get_into(inst, func, vrs, &[VarType::Boolean], Ints::All, out, Values::boolean)
}

/// The strings of `vrs`, valid until the instance's next call.
pub fn get_string<M: CoSimulation>(inst: &mut Instance<M>, func: &str, vrs: &[u32], out: &mut [*const c_char]) -> Status {
    let mut strings = vec![CString::default(); out.len()];
    let s = get_into(inst, func, vrs, &[VarType::String], Ints::All, &mut strings, |v, i| CString::new(v.string(i)).unwrap_or_default());
    if s == Status::Ok {
        inst.strings = strings;
        for (o, s) in out.iter_mut().zip(&inst.strings) {
            *o = s.as_ptr();
        }
    }
    s
}

/// May this variable be set now? (FMI 2.0 §3.2.3, FMI 3.0 §2.4.7.4: fixed parameters only before
/// the end of initialisation; inputs in every settable state; outputs and calculated parameters
/// never. Structural parameters in Configuration Mode, and in Instantiated too: FMI 3.0 allows
/// them in Configuration Mode only, but fmpy's simulate_fmu, like most masters, sets start values
/// in Instantiated and never enters it (docs/model-choices.md). Under FMI 2.0, where they are
/// plain parameters, in Initialization Mode too. In Configuration Mode only they.)
fn check_settable<M: CoSimulation>(inst: &Instance<M>, func: &str, i: usize) -> Result<(), Status> {
    let v = &M::table().vars()[i];
    let structural = M::table().is_structural(i);
    if inst.state == State::ConfigurationMode && !structural {
        return Err(inst.error(&format!("{func}: {} is not a structural parameter: it cannot be set in Configuration Mode", v.name)));
    }
    let ok = match (v.causality, v.variability, inst.state) {
        (Causality::Parameter, _, _)
            if structural
                && !inst.rules.structural_in_initialization
                && !matches!(inst.state, State::Instantiated | State::ConfigurationMode) =>
        {
            return Err(inst.error(&format!(
                "{func}: {} is a structural parameter: it can be set only in Configuration Mode (or Instantiated)",
                v.name
            )))
        }
        (Causality::Input, _, _) => true,
        (Causality::Parameter, Variability::Tunable, _) => true,
        (Causality::Parameter, _, State::Instantiated | State::InitializationMode | State::ConfigurationMode) => true,
        (Causality::Parameter, _, _) => {
            let fmi = inst.rules.prefix;
            return Err(inst.error(&format!(
                "{func}: {} is a fixed parameter: it can be set only before {fmi}ExitInitializationMode (use {fmi}Reset to change it)",
                v.name
            )));
        }
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        Err(inst.error(&format!("{func}: {} is {:?}: it cannot be set", v.name, v.causality)))
    }
}

fn check_range<M: CoSimulation>(inst: &Instance<M>, func: &str, v: &Variable, x: f64) -> Result<(), Status> {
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
    ints: Ints,
    values: Vec<Value>,
    as_f64: impl Fn(&Value) -> Option<f64>,
) -> Status {
    let mut idx = Vec::with_capacity(vrs.len());
    if values.len() != vrs.len() {
        return inst.error(&format!("{func}: {} values given for {} scalar value references", values.len(), vrs.len()));
    }
    for (&vr, x) in vrs.iter().zip(&values) {
        let i = match lookup(inst, func, vr, want, ints) {
            Ok(Target::Scalar(i)) => i,
            Ok(Target::Array(k)) => {
                return inst.error(&format!("{func}: {} is an output array: it cannot be set", M::table().arrays()[k].name))
            }
            Ok(Target::Time) => return inst.error(&format!("{func}: time is the independent variable: it cannot be set")),
            Err(s) => return s,
        };
        if let Err(s) = check_settable(inst, func, i) {
            return s;
        }
        if let Some(f) = as_f64(x) {
            if let Err(s) = check_range(inst, func, &M::table().vars()[i], f) {
                return s;
            }
        }
        idx.push(i);
    }
    for (i, x) in idx.into_iter().zip(values) {
        inst.values.set(i, x);
    }
    Status::Ok
}

pub fn set_real<M: CoSimulation>(inst: &mut Instance<M>, func: &str, vrs: &[u32], vals: &[f64]) -> Status {
    let values = vals.iter().map(|&x| Value::Real(x)).collect();
    set_values(inst, func, vrs, &[VarType::Real], Ints::All, values, |v| match v {
        Value::Real(x) => Some(*x),
        _ => None,
    })
}

/// Integers as the caller's 64-bit values; one that no i32 holds is out of range by its row's
/// own bounds (every integer row has them within i32), or refused here if it has none.
pub fn set_integer<M: CoSimulation>(inst: &mut Instance<M>, func: &str, ints: Ints, vrs: &[u32], vals: &[i64]) -> Status {
    let mut values = Vec::with_capacity(vals.len());
    for (&vr, &x) in vrs.iter().zip(vals) {
        match i32::try_from(x) {
            Ok(x) => values.push(Value::Integer(x)),
            Err(_) => {
                let name = M::table().index_of_vr(vr).map_or("?", |i| M::table().vars()[i].name);
                return inst
                    .error(&format!("{func}: {name} = {x} is out of range: allowed at most 32-bit integers; the value was not set"));
            }
        }
    }
    set_values(inst, func, vrs, &[VarType::Integer, VarType::Enumeration("")], ints, values, |v| match v {
        Value::Integer(x) => Some(*x as f64),
        _ => None,
    })
}

pub fn set_boolean<M: CoSimulation>(inst: &mut Instance<M>, func: &str, vrs: &[u32], vals: &[bool]) -> Status {
    let values = vals.iter().map(|&x| Value::Boolean(x)).collect();
    set_values(inst, func, vrs, &[VarType::Boolean], Ints::All, values, |_| None)
}

/// # Safety
/// Each pointer of `vals` is NULL or a NUL-terminated string.
pub unsafe fn set_string<M: CoSimulation>(inst: &mut Instance<M>, func: &str, vrs: &[u32], vals: &[*const c_char]) -> Status {
    let mut values = Vec::with_capacity(vals.len());
    for &p in vals {
        // SAFETY: each pointer of the importer's string array is NULL or a NUL-terminated string.
        match unsafe { cstr(p) } {
            Some(s) => values.push(Value::String(s.to_string())),
            None => return inst.error(&format!("{func}: NULL or non-UTF-8 string")),
        }
    }
    set_values(inst, func, vrs, &[VarType::String], Ints::All, values, |_| None)
}
