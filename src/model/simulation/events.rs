//! Event location inside a step: the first pair-zone change (the mesh's) or contact change (the
//! contact solve's), and the mesh position just after it.

use super::mesh::MeshPosition;
use super::{Simulation, State};

/// The first event of a step: the fraction of the step at which it happens and, for a zone
/// change, the exact mesh position just after it.
pub(super) type Event = (f64, Option<(i64, f64)>);

impl Simulation {
    /// The first event inside a step, if one lies inside it, counting contact changes only from
    /// the fraction `after` of the step on (zone changes anywhere).
    pub(super) fn first_event(&self, s0: &State, p0: &MeshPosition, s1: &State, p1: &MeshPosition, after: f64) -> Option<Event> {
        let pb = self.mesh.geo.base_pitch;
        let shift = s1.mesh_index - s0.mesh_index;
        let delta = shift as f64 * pb + (s1.mesh_travel - s0.mesh_travel);
        let zone = self.mesh.next_zone_change(s0.mesh_travel, delta);
        let first = zone.as_ref().map_or(f64::INFINITY, |z| z.theta);
        // A contact change before the zone change comes first.
        if let Some(theta) = self.contact.first_contact_change(shift, p0, &s0.solution, p1, &s1.solution, after, first) {
            return Some((theta, None));
        }
        zone.map(|z| (z.theta, Some(self.mesh.after_zone_change(s0.mesh_index, &z, delta))))
    }
}
