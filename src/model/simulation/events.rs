//! Event location inside a step: the first pair-zone change (the mesh's) or contact change (the
//! contact solve's), and the mesh position just after it.

use super::mesh::MeshPosition;
use super::{Simulation, State};

/// A pair, by the one number of it that does not change as the mesh moves on: its slot less the
/// mesh index (slots shift with the index exactly as the pairs do).
pub(super) type PairId = i64;

/// The first event of a step, at a fraction `theta` of it.
#[derive(Clone, Copy)]
pub(super) enum Event {
    /// A pair changes zone; the exact mesh position just after it.
    Zone { theta: f64, index: i64, travel: f64 },
    /// A pair changes its piece of the contact law.
    Contact { theta: f64, pair: PairId },
}

impl Event {
    pub(super) fn theta(&self) -> f64 {
        match *self {
            Event::Zone { theta, .. } | Event::Contact { theta, .. } => theta,
        }
    }
}

impl Simulation {
    /// The first event inside a step, if one lies inside it. `again`, (pair, fraction): that
    /// pair's contact changes count only from the fraction of the step on.
    pub(super) fn first_event(
        &self,
        s0: &State,
        p0: &MeshPosition,
        s1: &State,
        p1: &MeshPosition,
        again: Option<(PairId, f64)>,
    ) -> Option<Event> {
        let pb = self.mesh.geo.base_pitch;
        let shift = s1.mesh_index - s0.mesh_index;
        let delta = shift as f64 * pb + (s1.mesh_travel - s0.mesh_travel);
        let zone = self.mesh.next_zone_change(s0.mesh_travel, delta);
        let first = zone.as_ref().map_or(f64::INFINITY, |z| z.theta);
        // The pair's slot at the start of the step, if it holds one.
        let again = again.and_then(|(pair, after)| usize::try_from(pair + s0.mesh_index).ok().map(|slot| (slot, after)));
        // A contact change before the zone change comes first.
        if let Some((theta, slot)) = self.contact.first_contact_change(shift, p0, &s0.solution, p1, &s1.solution, again, first) {
            return Some(Event::Contact { theta, pair: slot as i64 - s0.mesh_index });
        }
        zone.map(|z| {
            let (index, travel) = self.mesh.after_zone_change(s0.mesh_index, &z, delta);
            Event::Zone { theta: z.theta, index, travel }
        })
    }
}
