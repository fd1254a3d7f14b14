//! GearDyn: dynamic model of a spur gear transmission (docs/model.md), and its FMI 2.0 FMU.
//!
//! - `model`: the physics, knowing nothing of FMI;
//! - `diagnostics`: signal processing on plain signals;
//! - `fmu`: GearDyn's variable table and its adapter to the generic FMI layer (the `fmi-layer`
//!   crate), which knows a model only through its trait and table.
pub mod diagnostics;
pub mod fmu;
pub mod maths;
pub mod model;

/// The generic FMI layer, re-exported for the tests and tools that drive GearDyn through it.
pub use fmi_layer;

/// The README's Rust example, compiled and run by `cargo test --doc` so that it cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

// The FMU's C symbols, only in the shared library that fmu-build packs.
#[cfg(feature = "fmi-export")]
fmi_layer::export_fmu!(crate::fmu::GearDynFmu);
