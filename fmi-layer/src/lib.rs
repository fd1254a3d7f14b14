//! A Co-Simulation FMU layer for models written in Rust. It knows a model only through the
//! `CoSimulation` trait and its variable table; it holds the C ABI, the state machine, logging,
//! get/set with range checks, the FMU state and its serialisation, and the model description.
//!
//! Version-neutral parts sit at the top (`model`, `table`, `state`, `start_file`, `doc`,
//! `global`, `panic`); what is particular to FMI 2.0 sits in `fmi2` (the XML, the state machine,
//! the instance and the exports macro), so an FMI 3.0 variant could sit beside it.
//!
//! A model crate implements `CoSimulation` and, in the build that makes its shared library,
//! invokes `export_fmi2!(MyModel)` (behind a cargo feature, so the model's rlib can be linked
//! beside other models' rlibs without their C symbols clashing).

pub mod doc;
pub mod fmi2;
pub mod global;
pub mod model;
pub mod panic;
pub mod start_file;
pub mod state;
pub mod table;
mod unload;

pub use model::{enum_items, guid, Capabilities, CoSimulation, ModelError, ModelInfo};
pub use table::{Causality, EnumType, Start, Unit, Value, Values, VarType, Variability, Variable, VariableTable};

/// The documentation page of a model (documentation/index.html), with an introduction in HTML.
pub fn documentation<M: CoSimulation>(intro_html: &str) -> String {
    doc::documentation_html(M::info(), M::table().vars(), intro_html)
}

/// The variable list of a model as Markdown, for a repository's docs.
pub fn variables_markdown<M: CoSimulation>(generated_by: &str) -> String {
    doc::documentation_markdown(M::info(), M::table().vars(), generated_by)
}
