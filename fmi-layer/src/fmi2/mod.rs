//! FMI 2.0 Co-Simulation: the model description, the state machine, the instance and the C ABI.

pub mod exports;
pub mod instance;
pub mod state_machine;
pub mod xml;

/// The FMI 2.0 C types (fmi-sys bindings of the official headers).
pub use fmi_sys::fmi2 as sys;

use crate::model::CoSimulation;
use crate::table::Value;

/// modelDescription.xml of a model.
pub fn model_description<M: CoSimulation>() -> String {
    xml::model_description(M::info(), M::table().vars())
}

/// modelDescription.xml with other start values for some parameters and inputs (a case FMU of a
/// cross-check tree); `start_file::render` of the same pairs is the file the binary reads.
pub fn model_description_with<M: CoSimulation>(overrides: &[(&str, Value)]) -> Result<String, String> {
    Ok(xml::model_description(M::info(), &crate::start_file::rows_with::<M>(overrides)?))
}
