//! A Co-Simulation FMU layer for models written in Rust. It knows a model only through the
//! `CoSimulation` trait and its variable table; it holds the C ABI, the state machine, logging,
//! get/set with range checks, the FMU state and its serialisation, and the model description.
//!
//! Version-neutral parts sit at the top (`model`, `table`, `instance`, `state`, `start_file`,
//! `doc`, `global`, `panic`): the instance holds every rule of get/set, the lifecycle and the FMU
//! states. What is particular to a version sits in `fmi2` and `fmi3`: its XML, its state
//! machine, its C types and its exports macro, which only convert and hand over.
//!
//! A model crate implements `CoSimulation` and, in the build that makes its shared library,
//! invokes `export_fmu!(MyModel)` (behind a cargo feature, so the model's rlib can be linked
//! beside other models' rlibs without their C symbols clashing): one library exports both
//! `fmi2*` and `fmi3*`.

pub mod doc;
mod export;
pub mod fmi2;
pub mod fmi3;
pub mod global;
pub mod instance;
pub mod model;
pub mod panic;
pub mod start_file;
pub mod state;
pub mod table;
mod unload;
mod xml_parts;

pub use model::{enum_items, guid, Capabilities, CoSimulation, ModelError, ModelInfo};
pub use table::{
    ArrayLength, ArrayVariable, Causality, EnumType, Start, Unit, Value, Values, VarType, Variability, Variable, VariableTable,
};

/// The documentation page of a model (documentation/index.html), with an introduction in HTML.
pub fn documentation<M: CoSimulation>(intro_html: &str) -> String {
    doc::documentation_html(M::info(), M::table(), intro_html)
}

/// The variable list of a model as Markdown, for a repository's docs.
pub fn variables_markdown<M: CoSimulation>(generated_by: &str) -> String {
    doc::documentation_markdown(M::info(), M::table(), generated_by)
}
