//! The seed-independent parts of a build, which a caller that builds many simulations keeps:
//! geometry, fault tables, mesh stiffness, modes and corner tables depend on the geometry, the
//! fault and the contact law, never on the seed, and they are nearly all of a build's cost (83 ms
//! for set A with a 3 mm fault, 12 ms of it without). A Monte Carlo study builds them again for
//! every seed; from a cache a build costs its seed's profile deviations and the static start.
//! Simulations share the cached tables (Arc), which never change after they are built, so the
//! trajectory is the same bit for bit whether they came from a cache or not.
//!
//! The cache is a value its owner holds (`Simulation::with_cache`): the physics keeps no global
//! state. The FMU holds one for its process and frees it when its library is unloaded.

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

/// The seed-independent parts, built.
pub(super) fn build(params: &Parameters) -> Result<Shared, ParameterError> {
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

/// Tables keyed by the parameters with the seed left out; a few entries, the oldest dropped first.
/// Shared between threads: a lock around the list, and one per entry that is held while the
/// entry's tables are built, so that a second thread asking for the same gears waits for them
/// rather than building them again.
pub struct BuildCache {
    entries: Mutex<Vec<(Parameters, Slot)>>,
}

/// An entry's tables, None until built.
type Slot = Arc<Mutex<Option<Shared>>>;

const ENTRIES: usize = 8;

impl Default for BuildCache {
    fn default() -> Self {
        Self::new()
    }
}

impl BuildCache {
    pub const fn new() -> Self {
        BuildCache { entries: Mutex::new(Vec::new()) }
    }

    /// The seed-independent parts for `params`, from the cache or built (and cached).
    pub(super) fn shared(&self, params: &Parameters) -> Result<Shared, ParameterError> {
        let key = Parameters { seed: 0, ..params.clone() };
        // A panic while a lock was held leaves nothing half-written here: go on with the data.
        let lock = || self.entries.lock().unwrap_or_else(|e| e.into_inner());
        let slot = {
            let mut cache = lock();
            match cache.iter().find(|(k, _)| *k == key) {
                Some((_, slot)) => slot.clone(),
                None => {
                    if cache.len() >= ENTRIES {
                        cache.remove(0);
                    }
                    let slot = Slot::default();
                    cache.push((key, slot.clone()));
                    slot
                }
            }
        };
        let mut tables = slot.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(s) = tables.as_ref() {
            return Ok(s.clone());
        }
        match build(params) {
            Ok(s) => {
                *tables = Some(s.clone());
                Ok(s)
            }
            Err(e) => {
                // Parameters that do not build leave no entry behind.
                drop(tables);
                lock().retain(|(_, other)| !Arc::ptr_eq(other, &slot));
                Err(e)
            }
        }
    }

    /// Empty the cache and free its tables and its own buffer (`clear` alone keeps the buffer,
    /// which an FMU unloaded by dlclose would leak).
    pub fn clear(&self) {
        drop(std::mem::take(&mut *self.entries.lock().unwrap_or_else(|e| e.into_inner())));
    }
}
