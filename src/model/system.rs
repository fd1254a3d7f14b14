//! The 13-DOF system of docs/model.md §6: rigid pinion and gear (x, y, z, two tilts, rotation each) and the
//! brake's rotation; rotations are deviations from the rigid-body rotation the motor drives.
//! Mass, stiffness (with the mean mesh stiffness), eigenmodes and modal damping.

use nalgebra::{DMatrix, SymmetricEigen};

use super::contact_normal::Normal;
use super::geometry::Geometry;
use super::parameters::Parameters;

// The DOFs and their order live in `dofs.rs`; re-exported here, where the system's users find them.
pub use super::dofs::{
    Mat, Vec13, BRAKE_ROT, GEAR_ROT, GEAR_TILT_X, GEAR_TILT_Y, GEAR_X, GEAR_Y, GEAR_Z, NDOF, PINION_ROT, PINION_TILT_X, PINION_TILT_Y,
    PINION_X, PINION_Y, PINION_Z,
};

/// Matrices and mass-normalised modes of the system linearised with the mean mesh stiffness.
pub struct System {
    pub mass: Vec13,
    /// Stiffness without the mesh: bearings, tilts, shafts.
    pub k_support: Mat,
    /// `k_support + k_mean g g^T`.
    pub k_mean: Mat,
    /// Nominal mesh direction (contact angle alpha, gear arm r_bg).
    pub g_nominal: Vec13,
    /// Columns are mass-normalised modes: `Phi^T M Phi = I`, `Phi^T K Phi = diag(omega^2)`.
    pub modes: Mat,
    pub omega: Vec13,
    pub damping_ratio: f64,
    /// Modes that any force of the model can excite (in-plane motion). The others (axial and tilt
    /// for spur gears) start and stay at rest and are never stepped: they cost nothing.
    pub active: Vec<usize>,
}

impl System {
    pub fn new(p: &Parameters, geo: &Geometry, mean_mesh_stiffness: f64) -> Self {
        let mut mass = Vec13::zeros();
        let mut k = Mat::zeros();
        for (g, base) in [(&p.pinion, PINION_X), (&p.gear, GEAR_X)] {
            for d in 0..3 {
                mass[base + d] = g.mass;
                k[(base + d, base + d)] = g.bearing_stiffness;
            }
            for d in 3..5 {
                mass[base + d] = g.transverse_inertia;
                k[(base + d, base + d)] = g.tilt_stiffness;
            }
            mass[base + 5] = g.polar_inertia;
        }
        mass[BRAKE_ROT] = p.brake_inertia;
        // Input shaft: motor (prescribed) to pinion; output shaft: gear to brake.
        k[(PINION_ROT, PINION_ROT)] += p.pinion.shaft_stiffness;
        let ks = p.gear.shaft_stiffness;
        k[(GEAR_ROT, GEAR_ROT)] += ks;
        k[(BRAKE_ROT, BRAKE_ROT)] += ks;
        k[(GEAR_ROT, BRAKE_ROT)] -= ks;
        k[(BRAKE_ROT, GEAR_ROT)] -= ks;
        let g_nominal = Normal::from_angle(geo.pressure_angle, geo.pinion.base, geo.gear.base).direction();
        let k_mean = k + mean_mesh_stiffness * g_nominal * g_nominal.transpose();
        let (modes, omega) = Self::modes(&mass, &k_mean);
        let forced = [PINION_X, PINION_Y, PINION_ROT, GEAR_X, GEAR_Y, GEAR_ROT, BRAKE_ROT];
        let active = (0..NDOF).filter(|&i| forced.iter().any(|&d| modes[(d, i)] != 0.0)).collect();
        System { mass, k_support: k, k_mean, g_nominal, modes, omega, damping_ratio: p.damping_ratio, active }
    }

    /// Eigenmodes per connected block of K, so uncoupled DOFs give exactly uncoupled modes (a
    /// dense solver could mix degenerate axial, tilt and in-plane modes). Sorted by frequency.
    fn modes(mass: &Vec13, k: &Mat) -> (Mat, Vec13) {
        let mut block = [usize::MAX; NDOF];
        let mut blocks: Vec<Vec<usize>> = Vec::new();
        for i in 0..NDOF {
            if block[i] != usize::MAX {
                continue;
            }
            let id = blocks.len();
            let mut members = vec![i];
            block[i] = id;
            let mut q = 0;
            while q < members.len() {
                let a = members[q];
                for b in 0..NDOF {
                    if block[b] == usize::MAX && k[(a, b)] != 0.0 {
                        block[b] = id;
                        members.push(b);
                    }
                }
                q += 1;
            }
            members.sort();
            blocks.push(members);
        }
        let mut pairs: Vec<(f64, Vec13)> = Vec::new();
        for members in &blocks {
            let n = members.len();
            let sym = DMatrix::from_fn(n, n, |r, c| k[(members[r], members[c])] / (mass[members[r]] * mass[members[c]]).sqrt());
            let eig = SymmetricEigen::new(sym);
            for j in 0..n {
                let mut v = Vec13::zeros();
                for (r, &d) in members.iter().enumerate() {
                    v[d] = eig.eigenvectors[(r, j)] / mass[d].sqrt();
                }
                // Fix the sign so the decomposition is the same on every machine and run.
                let lead = (0..NDOF).max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs())).unwrap();
                if v[lead] < 0.0 {
                    v = -v;
                }
                pairs.push((eig.eigenvalues[j].max(0.0).sqrt(), v));
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut modes = Mat::zeros();
        let mut omega = Vec13::zeros();
        for (i, (w, v)) in pairs.into_iter().enumerate() {
            modes.set_column(i, &v);
            omega[i] = w;
        }
        (modes, omega)
    }

    pub fn mass_matrix(&self) -> Mat {
        Mat::from_diagonal(&self.mass)
    }

    /// Modal damping `C = M Phi diag(2 zeta omega) Phi^T M` (docs/model.md appendix E).
    pub fn damping_matrix(&self) -> Mat {
        let m = self.mass_matrix();
        let d = Mat::from_diagonal(&self.omega.map(|w| 2.0 * self.damping_ratio * w));
        m * self.modes * d * self.modes.transpose() * m
    }
}
