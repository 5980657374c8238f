//! Falling: `stable` answered "no" from the geometry alone, for an object
//! with nothing under it for a while, so that a ball in the air does not
//! pay for a simulation either.
//!
//! A dynamic object whose box, grown sideways by the cluster's 2 cm, can
//! drop by `h` before it meets any other body's box falls freely through
//! that height: no contact can act on it before. If both `h` and the free
//! fall of the whole run (`g t^2 / 2`) are at least [`DROP`] (2 cm, four
//! times CRAM's 5 mm), it ends at least that far below where it started:
//! everything it can meet afterwards is lower, restitution is 0, and
//! nothing in a rigid world lifts it back by 1.5 cm. So it is not stable.
//! Anything closer to something is left to the simulation.

use super::{is_dynamic, G};
use crate::world::{BodyId, World};

/// How far it must be free to fall, metres.
pub const DROP: f64 = 0.02;
/// The sideways growth of its box (the cluster's reach).
const NEAR: f64 = 0.02;

/// Does the geometry alone prove that object `o` falls at least [`DROP`]
/// within `seconds`? `false` means "not proved".
pub fn clearly_falls(w: &World, o: usize, seconds: f64) -> bool {
    is_dynamic(w, o) && fall(seconds) >= DROP && room(w, o, false, DROP) >= DROP
}

/// How far a body falls freely in `seconds`.
pub fn fall(seconds: f64) -> f64 {
    0.5 * G * seconds * seconds
}

/// How far object `o`'s box (grown sideways by 2 cm) can drop before it
/// meets another body's box (only dynamic objects' when `only_dynamic`);
/// the search stops once it is below `enough`. 0 or less when something is
/// beside it already.
pub fn room(w: &World, o: usize, only_dynamic: bool, enough: f64) -> f64 {
    let b = w.body_box(BodyId::Object(o));
    if b.is_empty() {
        return 0.0;
    }
    let mut free = f64::INFINITY;
    for x in w.bodies() {
        if x == BodyId::Object(o)
            || (only_dynamic && !matches!(x, BodyId::Object(i) if is_dynamic(w, i)))
        {
            continue;
        }
        let c = w.body_box(x);
        if c.is_empty()
            || c.max.x < b.min.x - NEAR
            || c.min.x > b.max.x + NEAR
            || c.max.y < b.min.y - NEAR
            || c.min.y > b.max.y + NEAR
            || c.min.z > b.max.z + NEAR
        {
            continue;
        }
        // Beside it or below it: how far it can drop before the boxes meet.
        free = free.min(b.min.z - c.max.z);
        if free < enough {
            return free;
        }
    }
    free
}
