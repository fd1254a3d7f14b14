//! What the layer needs of a model: its fixed facts (`ModelInfo`), its variable table, and the
//! `CoSimulation` trait. Version-neutral: nothing here is particular to FMI 2.0.

use std::fmt;

use serde::{de::DeserializeOwned, Serialize};

use crate::table::{EnumType, Unit, Values, VariableTable};

/// What the model can do, as the model description declares it and the layer enforces it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// The communication step may change from step to step.
    pub variable_step: bool,
    /// Get, set and free FMU states (fmi2GetFMUstate, fmi3GetFMUState and their relatives).
    pub get_set_state: bool,
    /// Serialise FMU states (fmi2SerializeFMUstate, fmi3SerializeFMUState; needs `get_set_state`).
    pub serialize_state: bool,
}

impl Capabilities {
    /// Everything the layer can provide.
    pub const ALL: Capabilities = Capabilities { variable_step: true, get_set_state: true, serialize_state: true };
}

/// The model's fixed facts.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub generation_tool: &'static str,
    /// (start, stop, step) in seconds.
    pub default_experiment: (f64, f64, f64),
    /// (name, description). The layer logs errors under `logStatusError`, discards under
    /// `logStatusDiscard` and information under `logAll`: declare those the model wants shown.
    pub log_categories: &'static [(&'static str, &'static str)],
    pub units: &'static [Unit],
    pub enum_types: &'static [EnumType],
    pub capabilities: Capabilities,
    /// First bytes of a serialized state of this model: bytes of another model are refused
    /// before anything is decoded.
    pub state_magic: [u8; 8],
}

/// Why a model refused a value, a step or a state. The layer reports it through the importer's
/// logger, prefixed with the FMI function.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// A value outside what the model accepts: its variable, the value and what is allowed, and
    /// why where the range alone does not say it.
    OutOfRange { name: String, value: String, allowed: String, reason: String },
    /// The model cannot go on from here (its integrator failed, a state went non-physical).
    StepFailed(String),
    /// A state this model could not have produced (non-finite, non-physical, wrong sizes).
    BadState(String),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::OutOfRange { name, value, allowed, reason } => {
                write!(f, "{name} = {value} is out of range: allowed {allowed}")?;
                if !reason.is_empty() {
                    write!(f, " ({reason})")?;
                }
                Ok(())
            }
            ModelError::StepFailed(s) | ModelError::BadState(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for ModelError {}

/// A co-simulation model the layer can serve.
pub trait CoSimulation: Sized + 'static {
    /// The model's evolving state, by value (FMU state, serialisation).
    type Snapshot: Clone + Serialize + DeserializeOwned;
    fn info() -> &'static ModelInfo;
    fn table() -> &'static VariableTable;
    /// Build from all current values (parameters and inputs), at the model's start.
    fn build(values: &Values) -> Result<Self, ModelError>;
    /// Build, knowing the FMU's resources folder (None: not given, or not a local folder), for
    /// a model whose parameters name files there. By default `build`.
    fn build_in(values: &Values, resources: Option<&std::path::Path>) -> Result<Self, ModelError> {
        let _ = resources;
        Self::build(values)
    }
    /// Write outputs and calculated parameters into `values`.
    fn publish(&self, values: &mut Values);
    /// Write what a step changes into `values`, after every step (fmi2DoStep, fmi3DoStep). By default all of
    /// `publish`; a model whose calculated parameters are fixed once it is built may skip them
    /// (they were published when it was built or restored).
    fn publish_outputs(&self, values: &mut Values) {
        self.publish(values)
    }
    /// Advance by h > 0 with the inputs in `values`.
    fn do_step(&mut self, h: f64, values: &Values) -> Result<(), ModelError>;
    /// The values of the table's array `k` (`VariableTable::arrays`) when the model fills it
    /// (`ArrayLength::SizedBy`): `out` has the current size. By default nothing is written.
    fn read_array(&self, k: usize, out: &mut [f64]) {
        let _ = (k, out);
    }
    fn snapshot(&self) -> Self::Snapshot;
    /// Restore a snapshot; refuse (changing nothing) one this model could not have produced:
    /// non-finite or non-physical dynamic state, inconsistent sizes. A snapshot may come from
    /// bytes an importer hands back, corrupt or crafted.
    fn restore(&mut self, s: &Self::Snapshot) -> Result<(), ModelError>;
    /// Free the model's lazily built globals: called once, when the library is unloaded.
    ///
    /// # Safety
    /// Nothing may use the model's tables afterwards.
    unsafe fn unload() {}
}

/// The values of an enumeration type's items, for checks.
pub fn enum_items<M: CoSimulation>(type_name: &str) -> Option<Vec<i32>> {
    M::info().enum_types.iter().find(|e| e.name == type_name).map(|e| e.items.iter().map(|i| i.1).collect())
}

/// The interface GUID (see `table::interface_guid`).
pub fn guid<M: CoSimulation>() -> String {
    crate::table::interface_guid(M::info(), M::table().vars())
}
