//! FMI 3.0 Co-Simulation: the model description, the state machine, the instance's FMI 3.0 face
//! and the C ABI. The rules themselves are the version-neutral instance's (`crate::instance`).

pub mod exports;
pub mod instance;
pub mod state_machine;
pub mod xml;

/// The FMI 3.0 C types (fmi-sys bindings of the official headers).
pub use fmi_sys::fmi3 as sys;

use crate::model::CoSimulation;
use crate::table::Value;

/// modelDescription.xml of a model as an FMI 3.0 FMU.
pub fn model_description<M: CoSimulation>() -> String {
    xml::model_description(M::info(), M::table(), M::table().vars(), &instance::instantiation_token::<M>())
}

/// The FMI 3.0 modelDescription.xml with other start values for some parameters and inputs (a
/// case FMU of a cross-check tree); `start_file::render` of the same pairs is the file the binary reads.
pub fn model_description_with<M: CoSimulation>(overrides: &[(&str, Value)]) -> Result<String, String> {
    let vars = crate::start_file::rows_with::<M>(overrides)?;
    Ok(xml::model_description(M::info(), M::table(), &vars, &instance::instantiation_token::<M>()))
}
