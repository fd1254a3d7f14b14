//! GearDyn: dynamic model of a spur gear transmission (docs/model.md), and its FMI 2.0 FMU.
//!
//! - `model`: the physics, knowing nothing of FMI;
//! - `diagnostics`: signal processing on plain signals;
//! - `fmi2`: the generic FMI 2.0 Co-Simulation layer (a model trait and a variable table);
//! - `fmu`: GearDyn's variable table and the adapter between the two.
pub mod diagnostics;
pub mod fmi2;
pub mod fmu;
pub mod model;

export_fmi2!(crate::fmu::GearDynFmu);
