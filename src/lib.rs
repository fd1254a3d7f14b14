//! GearDyn: dynamic model of a spur gear transmission (MODEL.md).
pub mod model;
pub mod diagnostics;
