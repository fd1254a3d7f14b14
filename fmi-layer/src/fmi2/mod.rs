//! FMI 2.0 Co-Simulation: the model description, the state machine, the instance and the C ABI.

pub mod exports;
pub mod instance;
pub mod state_machine;
pub mod xml;

/// The FMI 2.0 C types (fmi-sys bindings of the official headers).
pub use fmi_sys::fmi2 as sys;

use crate::model::CoSimulation;
use crate::table::{Start, Value, Variable};

/// modelDescription.xml of a model.
pub fn model_description<M: CoSimulation>() -> String {
    xml::model_description(M::info(), M::table().vars())
}

/// modelDescription.xml with other start values for some parameters and inputs (a case FMU of a
/// cross-check tree); `start_file::render` of the same pairs is the file the binary reads.
pub fn model_description_with<M: CoSimulation>(overrides: &[(&str, Value)]) -> Result<String, String> {
    let table = M::table();
    let text = crate::start_file::render(overrides);
    let parsed = crate::start_file::parse(table, &text, &|t| crate::enum_items::<M>(t))?;
    let mut vars: Vec<Variable> = table.vars().to_vec();
    for (i, v) in parsed {
        vars[i].start = match v {
            Value::Real(x) => Start::Real(x),
            Value::Integer(x) => Start::Integer(x),
            Value::Boolean(x) => Start::Boolean(x),
            // The table's rows hold 'static strings: an override lives as long as the process (a
            // packing tool's, which writes a few such descriptions and exits).
            Value::String(s) => Start::String(Box::leak(s.clone().into_boxed_str())),
        };
    }
    Ok(xml::model_description(M::info(), &vars))
}
