//! The transcendental functions of the model and its diagnostics: one pure-Rust implementation,
//! the `libm` crate (a port of musl's libm), never the platform's. glibc, msvcrt and Apple's libm
//! round some arguments differently in the last bit, and a last bit grows into a different impact
//! in a chaotic run; GearDyn's outputs are the same bits on every platform (docs/model.md §0).
//! clippy.toml forbids the `f64` methods, so a new formula cannot reach the platform's by mistake.
//!
//! What stays an `f64` method: `sqrt`, `abs`, `floor`, `round`, `min`, `max`, `rem_euclid` and
//! `mul_add`, which IEEE 754 defines exactly; and `powi`, which every target computes by the same
//! repeated squaring (LLVM expands a constant exponent, compiler-builtins' `__powidf2` the rest).
//! Rust never contracts `a * b + c` into a fused multiply-add on its own.

/// The natural logarithm, named as `f64::ln`.
pub use libm::log as ln;
pub use libm::{acos, asin, atan, atan2, cos, exp, hypot, log2, pow, sin, tan};

/// (sin x, cos x), as `f64::sin_cos` gives them.
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}
