//! The seed-independent parts of a build, kept per process: geometry, fault tables, mesh
//! stiffness, modes and corner tables depend on the geometry, the fault and the contact law,
//! never on the seed, and they are nearly all of a build's cost (83 ms for set A with a 3 mm
//! fault, 12 ms of it without). A Monte Carlo study builds them again for every seed; from the
//! cache a build costs its seed's profile deviations and the static start. Simulations share the
//! cached tables (Arc), which never change after they are built, so the trajectory is the same
//! bit for bit whether they came from the cache or not.

use std::sync::{Arc, Mutex};

use crate::model::corner_contact::CornerContact;
use crate::model::geometry::Geometry;
use crate::model::mesh_force::ContactLaw;
use crate::model::mesh_stiffness::MeshStiffness;
use crate::model::parameters::{ParameterError, Parameters};
use crate::model::system::System;
use crate::model::tooth_fault::ToothFault;

/// What a build takes from the cache.
#[derive(Clone)]
pub(super) struct Shared {
    pub(super) geo: Arc<Geometry>,
    pub(super) fault: Option<Arc<ToothFault>>,
    pub(super) stiffness: Arc<MeshStiffness>,
    pub(super) system: Arc<System>,
    pub(super) corner: Option<Arc<CornerContact>>,
}

/// Keyed by the parameters with the seed left out; a few entries, the oldest dropped first.
static CACHE: Mutex<Vec<(Parameters, Shared)>> = Mutex::new(Vec::new());
const ENTRIES: usize = 8;

fn build(params: &Parameters) -> Result<Shared, ParameterError> {
    let geo = Geometry::new(params)?;
    let fault = ToothFault::new(params, &geo)?;
    let stiffness = MeshStiffness::new(params, &geo);
    let system = System::new(params, &geo, stiffness.mean);
    let corner = (params.corner_contact && ContactLaw::has_corner_contact(params.contact_model)).then(|| {
        let k = (stiffness.pair.eval(geo.s_start), stiffness.pair.eval(geo.s_end));
        CornerContact::new(&geo, params.module, params.dedendum_coefficient, params.fillet_radius_coefficient, k, fault.as_ref())
    });
    Ok(Shared {
        geo: Arc::new(geo),
        fault: fault.map(Arc::new),
        stiffness: Arc::new(stiffness),
        system: Arc::new(system),
        corner: corner.map(Arc::new),
    })
}

/// The seed-independent parts for `params`, from the cache or built (and cached).
pub(super) fn shared(params: &Parameters) -> Result<Shared, ParameterError> {
    let key = Parameters { seed: 0, ..params.clone() };
    let lock = || CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, s)) = lock().iter().find(|(k, _)| *k == key) {
        return Ok(s.clone());
    }
    let s = build(params)?;
    let mut cache = lock();
    if cache.len() >= ENTRIES {
        cache.remove(0);
    }
    cache.push((key, s.clone()));
    Ok(s)
}

/// Empty the cache and free its tables and its own buffer (the FMU calls it when its library is
/// unloaded: `clear` alone kept the buffer, which leaked at every dlclose).
pub fn clear_build_cache() {
    drop(std::mem::take(&mut *CACHE.lock().unwrap_or_else(|e| e.into_inner())));
}
