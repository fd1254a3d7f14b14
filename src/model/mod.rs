//! The physics of docs/model.md §1–7. Knows nothing of FMI.
pub mod geometry;
pub mod involute;
pub mod mesh_stiffness;
pub mod parameters;
pub mod table;
pub mod tolerances;

pub use geometry::Geometry;
pub use mesh_stiffness::MeshStiffness;
pub use parameters::{ContactModel, GearParameters, ParameterError, Parameters, ProfileModel};
pub mod as_manufactured;
pub mod contact_normal;
pub mod corner_contact;
pub mod dofs;
pub mod gear_flanks;
pub mod inspection;
pub mod measured_gear;
pub mod profile_deviation;
pub mod tooth_fault;
pub use profile_deviation::ProfileDeviations;
pub use tooth_fault::ToothFault;
pub mod mesh_force;
pub mod modal_step;
pub mod simulation;
pub mod system;
pub use simulation::{internal_steps, Inputs, Outputs, SimError, Simulation, State};
