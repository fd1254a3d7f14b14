//! The FMI 2.0 Co-Simulation layer. It knows a model only through the `CoSimulation` trait and
//! its variable table: the C ABI, the state machine, logging, get/set with range checks and FMU
//! state live here; what a variable means lives with the model.

pub mod exports;
/// The FMI 2.0 C types (fmi-sys bindings of the official headers).
pub use fmi_sys::fmi2 as sys;
pub mod global;
pub mod instance;
pub mod panic;
pub mod start_file;
pub mod state_machine;
pub mod variables;

use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::collections::HashMap;

pub use variables::{Causality, EnumType, ModelInfo, Start, Unit, VarType, Variability, Variable};

/// A variable's current value, in the table's order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// The table with its lookups.
pub struct VariableTable {
    pub vars: &'static [Variable],
    by_vr: HashMap<u32, usize>,
    by_name: HashMap<&'static str, usize>,
    /// Rows this table owns (built at run time): freed when the table is dropped at unload.
    owned: Option<*mut [Variable]>,
}

// SAFETY: `owned` only records the allocation behind `vars` for Drop; the rows are never
// mutated through it, so sharing the table across threads is as safe as sharing `vars`.
unsafe impl Send for VariableTable {}
unsafe impl Sync for VariableTable {}

impl VariableTable {
    pub fn new(vars: &'static [Variable]) -> Self {
        let by_vr = vars.iter().enumerate().map(|(i, v)| (v.vr, i)).collect();
        let by_name = vars.iter().enumerate().map(|(i, v)| (v.name, i)).collect();
        VariableTable { vars, by_vr, by_name, owned: None }
    }

    /// A table of rows built at run time; they live as long as the table (a `Global`, freed at
    /// unload).
    pub fn owning(rows: Vec<Variable>) -> Self {
        let raw = Box::into_raw(rows.into_boxed_slice());
        // SAFETY: the rows stay allocated until Drop, and the table lives in a Global that is
        // freed only when the library unloads, after which nothing uses `vars`.
        // SAFETY: `raw` came from Box::into_raw just above and is freed only by Drop.
        let mut t = Self::new(unsafe { &*raw });
        t.owned = Some(raw);
        t
    }
    pub fn index_of_vr(&self, vr: u32) -> Option<usize> {
        // (lookups by value reference)
        self.by_vr.get(&vr).copied()
    }
    /// Index by name, None when no variable has it.
    pub fn lookup(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }
    /// Index by name; panics on a name not in the table (a programming error, caught in tests).
    pub fn index(&self, name: &str) -> usize {
        *self.by_name.get(name).unwrap_or_else(|| panic!("no variable named {name}"))
    }
    pub fn start_values(&self) -> Values {
        Values(
            self.vars
                .iter()
                .map(|v| match (v.ty, v.start) {
                    (_, Start::Real(x)) => Value::Real(x),
                    (_, Start::Integer(x)) => Value::Integer(x),
                    (_, Start::Boolean(x)) => Value::Boolean(x),
                    (_, Start::String(x)) => Value::String(x.to_string()),
                    (VarType::Real, Start::None) => Value::Real(0.0),
                    (VarType::Integer | VarType::Enumeration(_), Start::None) => Value::Integer(0),
                    (VarType::Boolean, Start::None) => Value::Boolean(false),
                    (VarType::String, Start::None) => Value::String(String::new()),
                })
                .collect(),
        )
    }
}

impl Drop for VariableTable {
    fn drop(&mut self) {
        if let Some(raw) = self.owned.take() {
            // SAFETY: the allocation from `owning`, freed once; the table and so `vars` go with it.
            drop(unsafe { Box::from_raw(raw) });
        }
    }
}

/// All current values, indexed like the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values(pub Vec<Value>);

impl Values {
    pub fn real(&self, i: usize) -> f64 {
        match &self.0[i] {
            Value::Real(x) => *x,
            v => panic!("variable {i} is not Real: {v:?}"),
        }
    }
    pub fn integer(&self, i: usize) -> i32 {
        match &self.0[i] {
            Value::Integer(x) => *x,
            v => panic!("variable {i} is not Integer: {v:?}"),
        }
    }
    pub fn boolean(&self, i: usize) -> bool {
        match &self.0[i] {
            Value::Boolean(x) => *x,
            v => panic!("variable {i} is not Boolean: {v:?}"),
        }
    }
    pub fn set(&mut self, i: usize, v: Value) {
        self.0[i] = v;
    }
}

/// What the FMI layer needs of a model.
pub trait CoSimulation: Sized + 'static {
    /// The model's evolving state, by value (FMU state, serialisation).
    type Snapshot: Clone + Serialize + DeserializeOwned;
    fn info() -> &'static ModelInfo;
    fn table() -> &'static VariableTable;
    /// Build from all current values. The error text names the variable, its value and the
    /// allowed range.
    fn build(values: &Values) -> Result<Self, String>;
    /// Write outputs and calculated parameters into `values`.
    fn publish(&self, values: &mut Values);
    /// Advance by h > 0 with the inputs in `values`.
    fn do_step(&mut self, h: f64, values: &Values) -> Result<(), String>;
    fn snapshot(&self) -> Self::Snapshot;
    /// Restore a snapshot; refuse (changing nothing) one this model could not have produced:
    /// non-finite or non-physical dynamic state, inconsistent sizes. A snapshot may come from
    /// bytes an importer hands back, corrupt or crafted.
    fn restore(&mut self, s: &Self::Snapshot) -> Result<(), String>;
    /// Free the model's lazily built globals: called once, when the library is unloaded.
    ///
    /// # Safety
    /// Nothing may use the model's tables afterwards.
    unsafe fn unload() {}
}

/// modelDescription.xml of a model.
pub fn model_description<M: CoSimulation>() -> String {
    variables::model_description(M::info(), M::table().vars)
}

/// modelDescription.xml with other start values for some parameters and inputs (a case FMU of a
/// cross-check tree); `start_file::render` of the same pairs is the file the binary reads.
pub fn model_description_with<M: CoSimulation>(overrides: &[(&str, Value)]) -> Result<String, String> {
    let table = M::table();
    let text = start_file::render(overrides);
    let parsed = start_file::parse(table, &text, &|t| enum_items::<M>(t))?;
    let mut vars: Vec<Variable> = table.vars.to_vec();
    for (i, v) in parsed {
        vars[i].start = match v {
            Value::Real(x) => Start::Real(x),
            Value::Integer(x) => Start::Integer(x),
            Value::Boolean(x) => Start::Boolean(x),
            Value::String(_) => return Err(format!("{}: string start values cannot be overridden", vars[i].name)),
        };
    }
    Ok(variables::model_description(M::info(), &vars))
}

/// The values of an enumeration type's items, for checks.
pub fn enum_items<M: CoSimulation>(type_name: &str) -> Option<Vec<i32>> {
    M::info().enum_types.iter().find(|e| e.name == type_name).map(|e| e.items.iter().map(|i| i.1).collect())
}

pub fn guid<M: CoSimulation>() -> String {
    variables::interface_guid(M::info(), M::table().vars)
}
