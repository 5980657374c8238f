//! Resting: `stable` decided from the geometry alone, where it proves the
//! answer, so that only the doubtful cases pay for a simulation.
//!
//! A rigid body on a rigid horizontal face, under gravity alone, whose
//! centre of mass projects strictly inside the region where it touches the
//! face, is in static equilibrium: the face's normal forces can carry it
//! with no friction at all, so it never starts to move, for any
//! `stable_time`. [`clearly_stable`] says yes only when it can show exactly
//! that, with margins for rapier's own approximations:
//!
//! * the object is dynamic and one primitive (box, cylinder, sphere), and
//!   upright: a box face or a cylinder's cap is horizontal (within
//!   [`TILT`]); a sphere is upright at any turn;
//! * its lowest point lies within [`GAP`] of the top face of one fixed
//!   support part: a box with a horizontal face up, or a cylinder standing
//!   on its cap (static objects and links alike);
//! * its centre of mass projects inside that face by [`inset`] and inside
//!   its own base (always so for an upright primitive); the base and the
//!   face are convex, so a disc of that radius around the projection lies
//!   in the contact region. A cylinder's base counts as the square that
//!   parry inscribes in its cap, so the proof holds for what rapier
//!   simulates, not only for the ideal shape;
//! * it is not too tall for its base ([`MAX_SLENDERNESS`]);
//! * nothing else is near: no other dynamic object within the 2 cm that
//!   [`super::cluster`] chains over (nothing resting on it, nothing leaning
//!   on it, nothing it could be pushed by), and no other fixed part within
//!   [`CLEAR`].
//!
//! Anything else is doubtful and goes to the simulation. The grid test
//! (`builtins/tests/stability.rs`) checks that the two ways agree.

use super::is_dynamic;
use crate::pose::Pose;
use crate::world::shapes::{part_box, Part};
use crate::world::{BodyId, World};
use rapier3d::glamx::DVec3;
use rapier3d::parry::query;

/// How far from vertical an upright object's axis, or a support face's
/// normal, may be (radians): far below anything that could tip.
pub const TILT: f64 = 1e-4;
/// How far the object's lowest point may be above or below the support
/// face, metres: a drop of half a millimetre cannot move it 5 mm or turn
/// it 0.15 rad, and rapier leaves penetrations below its allowed error
/// (1 mm) alone.
pub const GAP: f64 = 0.0005;
/// How far every other fixed part must be, metres.
pub const CLEAR: f64 = 0.001;
/// How much higher than the inradius of its base the centre of mass may
/// be: slenderer objects are left to the simulation.
pub const MAX_SLENDERNESS: f64 = 8.0;
/// The cluster's reach (as [`super::cluster`]): dynamic objects closer than
/// this may interact within a run.
const NEAR: f64 = 0.02;

/// How far inside the support face the centre of mass must project, for a
/// base of inradius `r`: 5 mm and a tenth of the base.
pub fn inset(r: f64) -> f64 {
    0.005 + 0.1 * r
}

/// The base an upright primitive stands on.
struct Base {
    /// The centre of mass (the primitive's centre).
    com: DVec3,
    /// Its lowest point's height.
    bottom: f64,
    /// The inradius of what touches the face (0 for a sphere).
    inradius: f64,
}

/// The local axis of a frame that is within [`TILT`] of world `z` (either
/// way): its index and the sign of its `z`.
fn vertical_axis(p: &Pose) -> Option<(usize, f64)> {
    let cos = TILT.cos();
    let axes = [p.q * DVec3::X, p.q * DVec3::Y, p.q * DVec3::Z];
    axes.iter()
        .enumerate()
        .find(|(_, a)| a.z.abs() >= cos)
        .map(|(k, a)| (k, a.z.signum()))
}

/// The base of part `part` of a body at `body`, when it is an upright
/// primitive.
fn upright_base(part: &Part, body: &Pose) -> Option<Base> {
    let p = body.compose(&part.local);
    let com = p.t;
    let s = &part.shape;
    if let Some(b) = s.as_ball() {
        let r = b.radius as f64;
        return Some(Base {
            com,
            bottom: com.z - r,
            inradius: 0.0,
        });
    }
    if let Some(c) = s.as_cuboid() {
        let h = c.half_extents.as_dvec3();
        let (k, _) = vertical_axis(&p)?;
        let across = [h.x, h.y, h.z];
        let inradius = (0..3)
            .filter(|&i| i != k)
            .map(|i| across[i])
            .fold(f64::INFINITY, f64::min);
        return Some(Base {
            com,
            bottom: com.z - across[k],
            inradius,
        });
    }
    if let Some(c) = s.as_cylinder() {
        // parry's cylinder axis is y.
        let (k, _) = vertical_axis(&p)?;
        if k != 1 {
            return None;
        }
        return Some(Base {
            com,
            bottom: com.z - c.half_height as f64,
            // The square parry inscribes in the cap.
            inradius: c.radius as f64 / std::f64::consts::SQRT_2,
        });
    }
    None
}

/// Is part `part` of a body at `body` a support for `base`: a horizontal
/// face up at the base's height, with the centre of mass inside it by
/// `inset`? `None` when it is no support at all (then it must be clear of
/// the object), `Some(false)` when it is at that height but the proof
/// fails.
fn supports(part: &Part, body: &Pose, base: &Base, inset: f64) -> Option<bool> {
    let p = body.compose(&part.local);
    let s = &part.shape;
    let (k, half, round): (usize, DVec3, Option<f64>) = if let Some(c) = s.as_cuboid() {
        let (k, _) = vertical_axis(&p)?;
        (k, c.half_extents.as_dvec3(), None)
    } else if let Some(c) = s.as_cylinder() {
        let (k, _) = vertical_axis(&p)?;
        if k != 1 {
            return None;
        }
        let h = c.half_height as f64;
        // The inscribed polygon the simulation uses (`fixed_shape`).
        let r = c.radius as f64 - super::RIM_SAGITTA;
        (k, DVec3::new(r, h, r), Some(r))
    } else {
        return None;
    };
    // The face whose normal points up, whichever sign the axis has.
    let up = [half.x, half.y, half.z][k];
    let top = p.t.z + up * (p.q * axis(k)).z.abs();
    if (base.bottom - top).abs() > GAP {
        return None;
    }
    // The centre of mass in the part's frame.
    let d = p.q.inverse() * (base.com - p.t);
    let inside = match round {
        Some(r) => {
            let (u, v) = (d.x, d.z);
            (u * u + v * v).sqrt() <= r - inset
        }
        None => (0..3)
            .filter(|&i| i != k)
            .all(|i| [d.x, d.y, d.z][i].abs() <= [half.x, half.y, half.z][i] - inset),
    };
    Some(inside)
}

fn axis(k: usize) -> DVec3 {
    [DVec3::X, DVec3::Y, DVec3::Z][k]
}

/// Does the geometry alone prove that object `o` stays where it is (see
/// the module's conditions)? `false` means "not proved", not "unstable".
pub fn clearly_stable(w: &World, o: usize, _seconds: f64) -> bool {
    if !is_dynamic(w, o) {
        return false;
    }
    let obj = &w.objects[o];
    let [part] = obj.geometry.parts.as_slice() else {
        return false;
    };
    let pose = w.object_pose(o);
    let Some(base) = upright_base(part, &pose) else {
        return false;
    };
    if base.com.z - base.bottom > MAX_SLENDERNESS * base.inradius.max(1e-9) && base.inradius > 0.0 {
        return false;
    }
    let own = part_box(part, &pose);
    let near = own.loosened(NEAR);
    // No other dynamic object within the cluster's reach.
    for i in 0..w.objects.len() {
        if i != o
            && is_dynamic(w, i)
            && w.body_box(BodyId::Object(i))
                .loosened(NEAR)
                .intersects(&near)
        {
            return false;
        }
    }
    let inset = inset(base.inradius);
    let clear = own.loosened(CLEAR);
    let mut support = 0;
    let wo = pose.compose(&part.local).to_f32();
    for b in w.bodies() {
        if b == BodyId::Object(o) || matches!(b, BodyId::Object(i) if is_dynamic(w, i)) {
            continue;
        }
        let Some(g) = w.body_geometry(b) else {
            continue;
        };
        let bp = w.body_pose(b);
        if !g.world_box(&bp).intersects(&clear) {
            continue;
        }
        for q in &g.parts {
            if !part_box(q, &bp).intersects(&clear) {
                continue;
            }
            match supports(q, &bp, &base, inset) {
                Some(true) => support += 1,
                Some(false) => return false,
                None => {
                    let wq = bp.compose(&q.local).to_f32();
                    match query::distance(&wo, &*part.shape, &wq, &*q.shape) {
                        Ok(d) if d.distance as f64 > CLEAR => {}
                        _ => return false,
                    }
                }
            }
        }
    }
    support == 1
}
