//! Flank tolerances of ISO 1328-1:2013 by tolerance class, module and reference diameter
//! (docs/model.md §3.1). Each formula is the standard's class-5 value in µm, with m_n and d in mm,
//! times the class step sqrt(2)^(Q - 5), rounded by the standard's rule; here in metres.
//!
//! The standard defines classes 1 to 11. GearDyn's grade runs 1 to 12 (the DIN 3962 range of the
//! paper): class 12 follows the same formulas one step on, as ISO 1328-1:1995 defined it.

use crate::maths;

/// Allowable values of one gear's flank deviations, m.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FlankTolerances {
    /// Single pitch deviation f_pT (applies to every |f_p,i|).
    pub single_pitch: f64,
    /// Total cumulative pitch deviation F_pT (the range of the cumulative pitch deviations).
    pub cumulative_pitch: f64,
    /// Total profile deviation F_alphaT.
    pub profile_total: f64,
    /// Profile form deviation f_falphaT.
    pub profile_form: f64,
    /// Profile slope deviation f_HalphaT (applies to |f_Halpha|).
    pub profile_slope: f64,
    /// Radial runout F_rT.
    pub runout: f64,
    /// Total single-flank composite deviation F_isT (informative in the standard).
    pub composite_total: f64,
    /// Tooth-to-tooth single-flank composite deviation f_isT (informative in the standard).
    pub composite_tooth: f64,
}

/// The standard's rounding of a computed tolerance (µm in, µm out): above 10 µm to whole µm,
/// from 5 to 10 µm to 0.5 µm, below 5 µm to 0.1 µm.
pub fn round_um(x: f64) -> f64 {
    if x > 10.0 {
        x.round()
    } else if x >= 5.0 {
        (2.0 * x).round() / 2.0
    } else {
        (10.0 * x).round() / 10.0
    }
}

impl FlankTolerances {
    /// Tolerances of class `class` for a gear of normal module `module` and reference diameter
    /// `diameter` (both m). Class 0 (the formulas one step below class 1) is allowed, so that
    /// "beyond class Q - 1" is defined for Q = 1.
    pub fn iso1328(class: u32, module: f64, diameter: f64) -> Self {
        let (m, d) = (module * 1e3, diameter * 1e3);
        let step = maths::powi(2f64.sqrt(), class as i32 - 5);
        let t = |base: f64| round_um(base * step) * 1e-6;
        let f_p = 0.001 * d + 0.4 * m + 5.0;
        let big_f_p = 0.002 * d + 0.55 * d.sqrt() + 0.7 * m + 12.0;
        let f_h = 0.4 * m + 0.001 * d + 4.0;
        let f_f = 0.55 * m + 5.0;
        // The informative annex's tooth-to-tooth composite limit with a design value of 0:
        // (0.375 m_n + 5) k; F_isT = F_pT + f_isT (docs/model.md §3.1: recalled, not read).
        let f_is = 0.375 * m + 5.0;
        FlankTolerances {
            single_pitch: t(f_p),
            cumulative_pitch: t(big_f_p),
            profile_total: t(maths::hypot(f_h, f_f)),
            profile_form: t(f_f),
            profile_slope: t(f_h),
            // Annex E.4: F_rT = 0.9 F_pT.
            runout: t(0.9 * big_f_p),
            composite_total: t(big_f_p + f_is),
            composite_tooth: t(f_is),
        }
    }
}
