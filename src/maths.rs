//! The transcendental functions of the model and its diagnostics: one pure-Rust implementation,
//! the `libm` crate (a port of musl's libm), never the platform's. glibc, msvcrt and Apple's libm
//! round some arguments differently in the last bit, and a last bit grows into a different impact
//! in a chaotic run; GearDyn's outputs are the same bits on every platform (docs/model.md §0).
//! clippy.toml forbids the `f64` methods, so a new formula cannot reach the platform's by mistake.
//!
//! What stays an `f64` method: `sqrt`, `abs`, `floor`, `round`, `min`, `max` and `rem_euclid`,
//! which IEEE 754 defines exactly. Not `powi`: for an exponent known only at run time LLVM calls
//! the platform's `pow` on mingw (win64), which rounds otherwise. Not `mul_add` either: without
//! an FMA instruction it is the platform's `fma`. Rust never contracts `a * b + c` into a fused
//! multiply-add on its own.

/// The natural logarithm, named as `f64::ln`.
pub use libm::log as ln;
pub use libm::{acos, asin, atan, atan2, cos, exp, hypot, log2, pow, sin, tan};

/// x^n by repeated squaring: the algorithm of compiler-builtins' `__powidf2` and of LLVM's
/// expansion of a constant exponent, so the bits `f64::powi` gives at run time on linux64, on
/// every target. (With both arguments constant LLVM folds `f64::powi` with the host's `pow`.)
pub fn powi(x: f64, n: i32) -> f64 {
    let (mut a, mut b, mut r) = (x, n.unsigned_abs(), 1.0);
    loop {
        if b & 1 != 0 {
            r *= a;
        }
        b >>= 1;
        if b == 0 {
            break;
        }
        a *= a;
    }
    if n < 0 {
        1.0 / r
    } else {
        r
    }
}

/// (sin x, cos x), as `f64::sin_cos` gives them.
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}
