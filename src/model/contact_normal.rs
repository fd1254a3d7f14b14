//! A contact normal (docs/model.md §5, §6): the line a pair's force acts along, given by its angle
//! psi to the pitch-circle tangent and its arms about both centres. The one place where a
//! normal's approach, and so its gradient over the degrees of freedom, is written: the modal
//! participations, the corner pairs' compressions, the nominal mesh direction of the system
//! matrices and the reports all take it from here.

use crate::maths;
use crate::model::dofs::{Vec13, GEAR_ROT, GEAR_X, GEAR_Y, PINION_ROT, PINION_X, PINION_Y};

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Normal {
    pub sin: f64,
    pub cos: f64,
    pub pinion_arm: f64,
    pub gear_arm: f64,
}

/// The DOFs a contact normal involves, in the order `Normal::approach` reads them.
pub const IN_PLANE: [usize; 6] = [PINION_X, PINION_Y, PINION_ROT, GEAR_X, GEAR_Y, GEAR_ROT];

impl Normal {
    /// The normal at angle psi (a line tangent to the pinion's base circle has the pinion arm
    /// r_bp; one tangent to the gear's has a cos psi - r_bg).
    pub fn from_angle(psi: f64, pinion_arm: f64, gear_arm: f64) -> Self {
        let (sin, cos) = maths::sin_cos(psi);
        Normal { sin, cos, pinion_arm, gear_arm }
    }

    /// Approach of the bodies along the normal from the in-plane displacements q (in `IN_PLANE`
    /// order): delta = sin psi (x_p - x_g) + cos psi (y_p - y_g) + R_p phi_p - R_g phi_g.
    #[inline]
    pub fn approach(&self, q: &[f64; 6]) -> f64 {
        self.sin * (q[0] - q[3]) + self.cos * (q[1] - q[4]) + self.pinion_arm * q[2] - self.gear_arm * q[5]
    }

    /// The approach's gradient over the 13 DOFs (`approach` is linear: its coefficients). The
    /// mesh's generalised force on the DOFs is -F times it.
    pub fn direction(&self) -> Vec13 {
        let coefficients = [self.sin, self.cos, self.pinion_arm, -self.sin, -self.cos, -self.gear_arm];
        let mut g = Vec13::zeros();
        for (&d, c) in IN_PLANE.iter().zip(coefficients) {
            g[d] = c;
        }
        g
    }
}
