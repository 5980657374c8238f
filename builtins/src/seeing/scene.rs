//! What can be seen: every body of a world with geometry, each under an id.
//!
//! Ids are 1-based positions in [`Scene::items`] (0 is the background), so
//! an id buffer names bodies without a lookup table. A scene is built from
//! a world in one pass and holds `Arc`s to the shared geometry, so building
//! one costs a few pointer copies per body.

use crate::pose::Pose;
use crate::world::shapes::Geometry;
use crate::world::{BodyId, World};
use std::sync::Arc;

/// One body to draw.
#[derive(Clone)]
pub struct RenderItem {
    /// The body it is (object or link).
    pub body: BodyId,
    /// Its shapes.
    pub geometry: Arc<Geometry>,
    /// Its world pose.
    pub pose: Pose,
    /// RGB, 0..1 (for pictures for people; the id buffer ignores it).
    pub color: [f64; 3],
}

/// The bodies a render draws.
#[derive(Clone, Default)]
pub struct Scene {
    /// Id `k + 1` is `items[k]`.
    pub items: Vec<RenderItem>,
}

impl Scene {
    /// Every body of `w` with geometry (objects, then links).
    pub fn of_world(w: &World) -> Scene {
        Scene::of_bodies(w, &w.bodies())
    }

    /// Only the given bodies (e.g. one object for its solo render).
    pub fn of_bodies(w: &World, bodies: &[BodyId]) -> Scene {
        let items = bodies
            .iter()
            .filter_map(|&b| {
                let geometry = w.body_geometry(b)?.clone();
                Some(RenderItem {
                    body: b,
                    geometry,
                    pose: w.body_pose(b),
                    color: body_color(w, b),
                })
            })
            .collect();
        Scene { items }
    }

    /// The id of a body, if it is in the scene.
    pub fn id_of(&self, b: BodyId) -> Option<u32> {
        self.items
            .iter()
            .position(|i| i.body == b)
            .map(|k| k as u32 + 1)
    }

    /// The body behind an id.
    pub fn body_of(&self, id: u32) -> Option<BodyId> {
        let k = (id as usize).checked_sub(1)?;
        self.items.get(k).map(|i| i.body)
    }
}

/// An object's colour, or a link's first inline visual material colour
/// (light grey when it has none).
fn body_color(w: &World, b: BodyId) -> [f64; 3] {
    match b {
        BodyId::Object(i) => w.objects[i].color,
        BodyId::Link(m, l) => w.models[m].def.links[l]
            .visuals
            .iter()
            .find_map(|v| v.color.map(|c| [c[0], c[1], c[2]]))
            .unwrap_or([0.75, 0.75, 0.75]),
    }
}
