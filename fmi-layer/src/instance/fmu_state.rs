//! FMU states: get, set and free (owned by the instance until freed), and their serialisation
//! with the model's magic and the interface GUID (`crate::state`). Every state is checked against
//! the table before anything is restored: bytes may be corrupt or crafted.

use std::ffi::c_void;

use super::{parameter_values, settable_values, Instance, Saved, Status};
use crate::model::CoSimulation;
use crate::table::{Causality, Value, VarType};

/// # Safety
/// `out` is NULL or points to an FMU state slot holding NULL or a state of this instance.
pub unsafe fn get_fmu_state<M: CoSimulation>(inst: &mut Instance<M>, func: &str, out: *mut *mut c_void) -> Status {
    if let Err(s) = inst.require(func, M::info().capabilities.get_set_state, "canGetAndSetFMUstate") {
        return s;
    }
    if out.is_null() {
        return inst.error(&format!("{func}: FMUstate pointer is NULL"));
    }
    let saved = Saved {
        state: inst.state,
        values: inst.values.clone(),
        time: inst.time,
        start_time: inst.start_time,
        stop_time: inst.stop_time,
        model: inst.model.as_ref().map(|m| m.snapshot()),
    };
    // SAFETY: `out` points to the importer's FMU state slot.
    unsafe {
        if (*out).is_null() {
            *out = inst.own_state(saved);
        } else {
            // A state handed back for reuse is overwritten in place.
            *((*out) as *mut Saved<M::Snapshot>) = saved;
        }
    }
    Status::Ok
}

/// # Safety
/// `s` is NULL or a state returned by `get_fmu_state` or `deserialize` for this model, not freed.
pub unsafe fn set_fmu_state<M: CoSimulation>(inst: &mut Instance<M>, func: &str, s: *mut c_void) -> Status {
    if let Err(s) = inst.require(func, M::info().capabilities.get_set_state, "canGetAndSetFMUstate") {
        return s;
    }
    if s.is_null() {
        return inst.error(&format!("{func}: FMUstate is NULL"));
    }
    // SAFETY: `s` is non-NULL (checked above) and a state this library allocated for this or
    // another live instance of this FMU and not freed (masters may hand one instance's state to
    // another).
    let saved = unsafe { &*(s as *const Saved<M::Snapshot>) }.clone();
    if let Err(e) = check_saved::<M>(&saved, &inst.rules) {
        return inst.error(&format!("{func}: {e}; nothing was restored"));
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
                    return inst.error(&format!("{func}: {e}; nothing was restored"));
                }
            } else {
                let mut model = match M::build_in(&saved.values, inst.resources.as_deref()) {
                    Ok(m) => m,
                    Err(e) => return inst.error(&format!("{func}: {e}; nothing was restored")),
                };
                if let Err(e) = model.restore(snap) {
                    return inst.error(&format!("{func}: {e}; nothing was restored"));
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
    Status::Ok
}

/// # Safety
/// `s` is NULL or points to a slot holding NULL or a state of this model.
pub unsafe fn free_fmu_state<M: CoSimulation>(inst: &mut Instance<M>, func: &str, s: *mut *mut c_void) -> Status {
    if let Err(s) = inst.require(func, M::info().capabilities.get_set_state, "canGetAndSetFMUstate") {
        return s;
    }
    if s.is_null() {
        return Status::Ok;
    }
    // SAFETY: the importer's slot; a non-NULL entry is a state of this instance, freed once.
    unsafe {
        if !(*s).is_null() {
            let p = *s as usize;
            let Some(k) = inst.states.iter().position(|&q| q == p) else {
                return inst.error(&format!("{func}: not a state of this instance (or freed already)"));
            };
            inst.states.swap_remove(k);
            drop(Box::from_raw(p as *mut Saved<M::Snapshot>));
            *s = std::ptr::null_mut();
        }
    }
    Status::Ok
}

/// # Safety
/// `s` is NULL or a state of this model, not freed.
pub unsafe fn serialize<M: CoSimulation>(s: *mut c_void) -> Result<Vec<u8>, String> {
    if s.is_null() {
        return Err("FMUstate is NULL".into());
    }
    // SAFETY: a state this library allocated.
    let saved = unsafe { &*(s as *const Saved<M::Snapshot>) };
    let info = M::info();
    crate::state::encode(&info.state_magic, &crate::guid::<M>(), saved)
}

/// Every value of a state against its variable's type and declared range, and the FMI facts
/// against themselves, before anything is restored.
fn check_saved<M: CoSimulation>(saved: &Saved<M::Snapshot>, rules: &super::Rules) -> Result<(), String> {
    let table = M::table();
    // Only a state this version can be in: bytes of the other version's, or crafted ones, could
    // otherwise leave the instance where no function is allowed.
    if !rules.states.contains(&saved.state) {
        return Err(format!("the state's FMI state {:?} is not one of this FMU's {} states", saved.state, rules.prefix));
    }
    if saved.values.0.len() != table.vars().len() {
        return Err(format!("the state holds {} values, the FMU has {} variables", saved.values.0.len(), table.vars().len()));
    }
    for (v, x) in table.vars().iter().zip(&saved.values.0) {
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

pub fn deserialize<M: CoSimulation>(bytes: &[u8], rules: &super::Rules) -> Result<Saved<M::Snapshot>, String> {
    let info = M::info();
    let saved: Saved<M::Snapshot> = crate::state::decode(&info.state_magic, &crate::guid::<M>(), info.model_identifier, bytes)?;
    check_saved::<M>(&saved, rules)?;
    Ok(saved)
}

/// The serialised size of state `s` into `*size`.
///
/// # Safety
/// `s` is NULL or a state of this model, not freed; `size` is NULL or points to a size_t.
pub unsafe fn serialized_size<M: CoSimulation>(inst: &mut Instance<M>, func: &str, s: *mut c_void, size: *mut usize) -> Status {
    if let Err(st) = require_serialize(inst, func) {
        return st;
    }
    if size.is_null() {
        return inst.null_argument(func);
    }
    // SAFETY: the caller's contract on `s`.
    match unsafe { serialize::<M>(s) } {
        Ok(b) => {
            // SAFETY: `size` is non-NULL (checked above) and points to the importer's size_t.
            unsafe { *size = b.len() };
            Status::Ok
        }
        Err(e) => inst.report(func, &e),
    }
}

/// State `s` serialised into the importer's buffer of `size` bytes.
///
/// # Safety
/// `s` is NULL or a state of this model, not freed; `buf` is NULL or has room for `size` bytes.
pub unsafe fn serialize_into<M: CoSimulation>(inst: &mut Instance<M>, func: &str, s: *mut c_void, buf: *mut u8, size: usize) -> Status {
    if let Err(st) = require_serialize(inst, func) {
        return st;
    }
    // SAFETY: the caller's contract on `s`.
    match unsafe { serialize::<M>(s) } {
        Ok(b) if b.len() <= size && !buf.is_null() => {
            // SAFETY: `buf` is non-NULL with room for `size` >= b.len() bytes (the match guard),
            // and the importer's buffer cannot overlap our freshly allocated one.
            unsafe { std::ptr::copy_nonoverlapping(b.as_ptr(), buf, b.len()) };
            Status::Ok
        }
        Ok(b) => inst.report(func, &format!("buffer of {size} bytes is too small: {} needed", b.len())),
        Err(e) => inst.report(func, &e),
    }
}

/// A new state of this instance from `size` serialised bytes, into `*out`.
///
/// # Safety
/// `buf` is NULL or holds `size` bytes; `out` is NULL or points to an FMU state slot.
pub unsafe fn deserialize_into<M: CoSimulation>(
    inst: &mut Instance<M>,
    func: &str,
    buf: *const u8,
    size: usize,
    out: *mut *mut c_void,
) -> Status {
    if let Err(st) = require_serialize(inst, func) {
        return st;
    }
    // SAFETY: the caller's contract on `buf` (size = 0 may be NULL).
    let Some(bytes) = (unsafe { super::slice(buf, size) }) else { return inst.null_argument(func) };
    if out.is_null() {
        return inst.null_argument(func);
    }
    match deserialize::<M>(bytes, &inst.rules) {
        Ok(saved) => {
            // SAFETY: `out` is non-NULL (checked above) and points to the importer's FMU state slot.
            unsafe { *out = inst.own_state(saved) };
            Status::Ok
        }
        Err(e) => inst.report(func, &e),
    }
}

/// Refuse the serialisation calls of a model that does not declare canSerializeFMUstate.
pub fn require_serialize<M: CoSimulation>(inst: &Instance<M>, func: &str) -> Result<(), Status> {
    let caps = M::info().capabilities;
    inst.require(func, caps.get_set_state && caps.serialize_state, "canSerializeFMUstate")
}
