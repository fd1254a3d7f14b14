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
/// rather than building them again. An entry's lock is never taken with the list's held.
pub struct BuildCache {
    entries: Mutex<Vec<(Parameters, Slot)>>,
}

/// An entry's tables, None until built.
type Slot = Arc<Mutex<Option<Shared>>>;

/// Entries kept when a new one is built (builds under way may pass it for a while).
const ENTRIES: usize = 8;

/// Takes a slot out of the list when dropped armed: a build that failed, by an error or a
/// panic, leaves no entry behind.
struct Unlist<'a> {
    entries: &'a Mutex<Vec<(Parameters, Slot)>>,
    slot: &'a Slot,
    armed: bool,
}

impl Drop for Unlist<'_> {
    fn drop(&mut self) {
        if self.armed {
            self.entries.lock().unwrap_or_else(|e| e.into_inner()).retain(|(_, other)| !Arc::ptr_eq(other, self.slot));
        }
    }
}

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
        // A panic while the list's lock was held leaves the list whole: go on with it.
        let lock = || self.entries.lock().unwrap_or_else(|e| e.into_inner());
        let slot = {
            let mut cache = lock();
            match cache.iter().find(|(k, _)| *k == key) {
                Some((_, slot)) => slot.clone(),
                None => {
                    let slot = Slot::default();
                    cache.push((key.clone(), slot.clone()));
                    slot
                }
            }
        };
        let mut unlist = Unlist { entries: &self.entries, slot: &slot, armed: true };
        // Declared after `unlist`, so released before it takes the list's lock. A build that
        // panicked left None here: the next caller builds again.
        let mut tables = slot.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(s) = tables.as_ref() {
            unlist.armed = false;
            return Ok(s.clone());
        }
        let s = build(params)?;
        *tables = Some(s.clone());
        drop(tables);
        unlist.armed = false;
        let mut cache = lock();
        // A failed build before this one may have taken the slot out while this caller waited.
        if !cache.iter().any(|(_, other)| Arc::ptr_eq(other, &slot)) {
            cache.push((key, slot.clone()));
        }
        // The oldest other entries go now that this one holds its tables: a refused or failed
        // build never evicts one.
        while cache.len() > ENTRIES {
            let oldest = cache.iter().position(|(_, other)| !Arc::ptr_eq(other, &slot)).expect("another entry");
            cache.remove(oldest);
        }
        Ok(s)
    }

    /// Empty the cache and free its tables and its own buffer (`clear` alone keeps the buffer,
    /// which an FMU unloaded by dlclose would leak).
    pub fn clear(&self) {
        drop(std::mem::take(&mut *self.entries.lock().unwrap_or_else(|e| e.into_inner())));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A full cache keeps its entries when a gear set is refused: the oldest is still a hit
    /// after it, and the refused set left no entry.
    #[test]
    fn a_refused_build_evicts_nothing_and_leaves_no_entry() {
        let cache = BuildCache::new();
        let gears = |k: usize| Parameters::set_a().with_fault(1e-3 + 1e-4 * k as f64);
        let first = cache.shared(&gears(0)).unwrap();
        for k in 1..ENTRIES {
            cache.shared(&gears(k)).unwrap();
        }
        assert_eq!(cache.entries.lock().unwrap().len(), ENTRIES);
        assert!(cache.shared(&Parameters::set_a().with_fault(9e-3)).is_err(), "a cut through the tooth");
        assert_eq!(cache.entries.lock().unwrap().len(), ENTRIES);
        assert!(Arc::ptr_eq(&cache.shared(&gears(0)).unwrap().geo, &first.geo), "the oldest entry was evicted");
        // A ninth set that builds evicts the oldest: it is built again when asked for.
        cache.shared(&gears(ENTRIES)).unwrap();
        assert_eq!(cache.entries.lock().unwrap().len(), ENTRIES);
        assert!(!Arc::ptr_eq(&cache.shared(&gears(0)).unwrap().geo, &first.geo), "the oldest entry stayed");
    }
}
