//! The 13 degrees of freedom of docs/model.md §6, their order, and the vector and matrix types
//! over them: what the system matrices, the contact normals, the modes and the outputs index by.
//! A module of its own, so that those can share the order without importing one another.

use nalgebra::{SMatrix, SVector};

pub const NDOF: usize = 13;
pub type Mat = SMatrix<f64, NDOF, NDOF>;
pub type Vec13 = SVector<f64, NDOF>;

// DOF order. Gear rotation is positive in its driven sense (clockwise in the docs/model.md §0 frame).
pub const PINION_X: usize = 0;
pub const PINION_Y: usize = 1;
pub const PINION_Z: usize = 2;
pub const PINION_TILT_X: usize = 3;
pub const PINION_TILT_Y: usize = 4;
pub const PINION_ROT: usize = 5;
pub const GEAR_X: usize = 6;
pub const GEAR_Y: usize = 7;
pub const GEAR_Z: usize = 8;
pub const GEAR_TILT_X: usize = 9;
pub const GEAR_TILT_Y: usize = 10;
pub const GEAR_ROT: usize = 11;
pub const BRAKE_ROT: usize = 12;
