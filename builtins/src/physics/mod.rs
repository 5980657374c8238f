//! Physics with rapier: `stable/1,2` and `simulate/2`.
//!
//! Every run builds a fresh rapier world from a world value and never
//! writes back into it unless asked to (`simulate/2`): `stable` simulates a
//! copy, as CRAM does, so the original world never changes. Objects that
//! are not static and not held by a link are dynamic (simulated with the
//! convex hull of their meshes); links, static objects and held objects are
//! fixed colliders. Only fixed bodies near the dynamic ones are inserted:
//! within `stable_time` nothing can fall further than `g t^2 / 2`. Gravity
//! is -z (rapier's default is -y).
//!
//! A dynamic primitive simulates with a margin: its box or cylinder is
//! rounded by [`margin`] (same outer size, edges rounded), so that an object
//! set exactly on a face keeps its cores apart and rapier's contact comes
//! from GJK's well-posed separated case (builtins/WORLD.md, "Stability").
//! `stable` first asks [`resting`] whether the geometry alone proves the
//! object stays, and [`falling`] whether it proves it falls, and simulates
//! only when neither can. Long runs poll the
//! engine's interrupt flag (Ctrl-C) every [`POLL_STEPS`] steps.

use crate::pose::Pose;
use crate::world::shapes::Bbox;
use crate::world::{BodyId, World};
use rapier3d::glamx::Vec3;
use rapier3d::parry::shape::SharedShape;
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle};
use std::sync::atomic::{AtomicBool, Ordering};

pub mod falling;
pub mod resting;

/// CRAM's stability bounds: an object that moves less than this in
/// `stable_time` is stable.
pub const STABLE_DISTANCE: f64 = 0.005;
/// ... and turns less than this (radians).
pub const STABLE_ANGLE: f64 = 0.15;

/// Standard gravity, m/s^2.
pub(crate) const G: f64 = 9.81;

/// One simulated object: index, pose before, pose after.
pub type Moved = (usize, Pose, Pose);

/// May this object move in simulation?
pub fn is_dynamic(w: &World, i: usize) -> bool {
    let o = &w.objects[i];
    !o.is_static && o.attached.is_none()
}

/// The dynamic objects that can influence object `o` within a short run:
/// those whose boxes (grown by 2 cm) chain to its box. The others are fixed
/// for that run (a resting neighbour's weight does not change `o`'s fate).
pub fn cluster(w: &World, o: usize) -> Vec<usize> {
    let dynamic: Vec<usize> = (0..w.objects.len()).filter(|&i| is_dynamic(w, i)).collect();
    let boxes: Vec<Bbox> = dynamic
        .iter()
        .map(|&i| w.body_box(BodyId::Object(i)).loosened(0.02))
        .collect();
    let Some(start) = dynamic.iter().position(|&i| i == o) else {
        return Vec::new();
    };
    let mut inside = vec![false; dynamic.len()];
    inside[start] = true;
    let mut stack = vec![start];
    while let Some(k) = stack.pop() {
        for j in 0..dynamic.len() {
            if !inside[j] && boxes[k].intersects(&boxes[j]) {
                inside[j] = true;
                stack.push(j);
            }
        }
    }
    dynamic
        .iter()
        .zip(inside)
        .filter(|(_, a)| *a)
        .map(|(&i, _)| i)
        .collect()
}

/// The longest run `simulate/2` accepts, in simulated seconds (an hour:
/// 216,000 steps). Longer is a `domain_error`, not a run that never ends.
pub const MAX_SIMULATE_SECONDS: f64 = 3600.0;
/// The longest `stable_time` (a stability check of a minute of world time
/// is already far beyond CRAM's half second).
pub const MAX_STABLE_TIME: f64 = 60.0;
/// Steps between two looks at the interrupt flag.
pub const POLL_STEPS: usize = 64;

/// A run stopped by the interrupt flag (Ctrl-C) before its end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Interrupted;

impl From<Interrupted> for envision_interpreter::PrologError {
    /// The ball the machine throws on Ctrl-C (`'$aborted'`), so that the
    /// toplevel prints `% Execution Aborted`.
    fn from(_: Interrupted) -> Self {
        envision_interpreter::PrologError::Thrown(envision_interpreter::FlatTerm::atomic(
            envision_interpreter::Cell::Atom(envision_interpreter::Atom::new("$aborted")),
        ))
    }
}

/// The flag a run polls: the engine's `interrupt` (set by Ctrl-C), or
/// none (benches, internal callers).
pub type Stop<'a> = Option<&'a AtomicBool>;

fn stopped(stop: Stop) -> bool {
    stop.is_some_and(|f| f.load(Ordering::Relaxed))
}

/// The rounding of a dynamic primitive's edges, metres: 1 mm, or a tenth
/// of its smallest half extent when that is smaller.
pub const MARGIN: f64 = 0.001;

/// The margin of a shape of smallest half extent `half`.
pub fn margin(half: f64) -> f64 {
    MARGIN.min(0.1 * half)
}

/// The shape a dynamic part simulates with: a box or a cylinder with its
/// edges rounded by [`margin`] inside the same outer size (parry's round
/// shapes: a core shape and a border radius), anything else as it is.
pub fn with_margin(s: &SharedShape) -> SharedShape {
    if let Some(c) = s.as_cuboid() {
        let h = c.half_extents;
        let b = margin(h.min_element() as f64) as f32;
        SharedShape::round_cuboid(h.x - b, h.y - b, h.z - b, b)
    } else if let Some(c) = s.as_cylinder() {
        let b = margin(c.half_height.min(c.radius) as f64) as f32;
        SharedShape::round_cylinder(c.half_height - b, c.radius - b, b)
    } else {
        s.clone()
    }
}

/// How far an inscribed polygon may stay inside a static cylinder's rim,
/// metres.
const RIM_SAGITTA: f64 = 0.0005;

/// The shape a fixed part simulates with: a cylinder becomes a triangle
/// mesh of an inscribed polygon's prism within [`RIM_SAGITTA`] of its rim
/// (parry gives a cylinder's cap to contacts as an inscribed square, which
/// drops the support near the rim of a round table), anything else is as
/// it is.
pub fn fixed_shape(s: &SharedShape) -> SharedShape {
    let Some(c) = s.as_cylinder() else {
        return s.clone();
    };
    let r = c.radius as f64;
    let step = (1.0 - RIM_SAGITTA / r).clamp(-1.0, 1.0).acos();
    let n = ((std::f64::consts::PI / step.max(1e-9)).ceil() as u32).clamp(16, 256);
    let h = c.half_height;
    // parry's cylinder axis is y; vertex 2k is on the bottom rim, 2k+1 on
    // the top rim, 2n and 2n+1 the caps' centres.
    let mut pts = Vec::with_capacity(2 * n as usize + 2);
    for k in 0..n {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        let (x, z) = ((r * a.cos()) as f32, (r * a.sin()) as f32);
        pts.push(Vec3::new(x, -h, z));
        pts.push(Vec3::new(x, h, z));
    }
    pts.push(Vec3::new(0.0, -h, 0.0));
    pts.push(Vec3::new(0.0, h, 0.0));
    let mut tris = Vec::with_capacity(4 * n as usize);
    for k in 0..n {
        let j = (k + 1) % n;
        let (b0, t0, b1, t1) = (2 * k, 2 * k + 1, 2 * j, 2 * j + 1);
        tris.push([b0, t1, b1]);
        tris.push([b0, t0, t1]);
        tris.push([2 * n + 1, t1, t0]);
        tris.push([2 * n, b0, b1]);
    }
    SharedShape::trimesh(pts, tris).unwrap_or_else(|_| s.clone())
}

/// Simulate `seconds` with the objects `moving` dynamic (every dynamic
/// object when `None`); returns each moving object's pose before and after,
/// or [`Interrupted`] when `stop` was raised during the run.
pub fn run(
    w: &World,
    seconds: f64,
    moving: Option<&[usize]>,
    stop: Stop,
) -> Result<Vec<Moved>, Interrupted> {
    let moving: Vec<usize> = match moving {
        Some(m) => m.to_vec(),
        None => (0..w.objects.len()).filter(|&i| is_dynamic(w, i)).collect(),
    };
    if moving.is_empty() || seconds <= 0.0 {
        return Ok(moving
            .iter()
            .map(|&i| (i, w.object_pose(i), w.object_pose(i)))
            .collect());
    }
    let mut pw = PhysicsWorld {
        gravity: Vec3::new(0.0, 0.0, -(G as f32)),
        ..Default::default()
    };
    let dt = pw.integration_parameters.dt as f64;
    let steps = (seconds / dt).ceil().max(1.0) as usize;
    pw.integration_parameters.dt = (seconds / steps as f64) as f32;
    // Only fixed bodies near the moving ones matter.
    let mut region = Bbox::EMPTY;
    for &i in &moving {
        region = region.merged(&w.body_box(BodyId::Object(i)));
    }
    let fall = 0.5 * G * seconds * seconds + 0.05;
    let region = Bbox {
        min: region.min - rapier3d::glamx::DVec3::new(0.3, 0.3, fall),
        max: region.max + rapier3d::glamx::DVec3::splat(0.3),
    };
    let mut handles: Vec<(usize, RigidBodyHandle)> = Vec::with_capacity(moving.len());
    for b in w.bodies() {
        let dynamic = matches!(b, BodyId::Object(i) if moving.contains(&i));
        let Some(g) = w.body_geometry(b) else {
            continue;
        };
        let pose = w.body_pose(b);
        if !dynamic && !g.world_box(&pose).intersects(&region) {
            continue;
        }
        let rb = if dynamic {
            RigidBodyBuilder::dynamic()
        } else {
            RigidBodyBuilder::fixed()
        }
        .pose(pose.to_f32())
        .build();
        let h = pw.bodies.insert(rb);
        let (mass, friction) = match b {
            BodyId::Object(i) => (w.objects[i].mass, w.objects[i].friction),
            BodyId::Link(..) => (1.0, 0.8),
        };
        let n = g.parts.len().max(1) as f64;
        for p in &g.parts {
            let shape = if dynamic {
                with_margin(&p.solid)
            } else {
                fixed_shape(&p.shape)
            };
            let mut cb = ColliderBuilder::new(shape)
                .position(p.local.to_f32())
                .friction(friction as f32)
                .restitution(0.0);
            if dynamic {
                cb = cb.mass((mass / n) as f32);
            }
            pw.colliders
                .insert_with_parent(cb.build(), h, &mut pw.bodies);
        }
        if let BodyId::Object(i) = b {
            if dynamic {
                handles.push((i, h));
            }
        }
    }
    for k in 0..steps {
        if k % POLL_STEPS == 0 && stopped(stop) {
            return Err(Interrupted);
        }
        pw.step();
    }
    Ok(handles
        .into_iter()
        .map(|(i, h)| {
            let after = Pose::from_f32(pw.bodies[h].position());
            (i, w.object_pose(i), after)
        })
        .collect())
}

/// Did it stay put (CRAM's 5 mm and 0.15 rad)?
pub fn stayed(before: &Pose, after: &Pose) -> bool {
    before.distance(after) < STABLE_DISTANCE && before.angle_to(after) < STABLE_ANGLE
}

/// Is object `o` stable: does a copy of the world simulated for `seconds`
/// leave it where it is? Static and held objects are stable. The clear
/// cases are proved without simulating ([`resting::clearly_stable`],
/// [`falling::clearly_falls`]).
pub fn stable(w: &World, o: usize, seconds: f64) -> bool {
    stable_checked(w, o, seconds, None).unwrap_or(false)
}

/// [`stable`], polling `stop`.
pub fn stable_checked(w: &World, o: usize, seconds: f64, stop: Stop) -> Result<bool, Interrupted> {
    if !is_dynamic(w, o) || resting::clearly_stable(w, o, seconds) {
        return Ok(true);
    }
    if falling::clearly_falls(w, o, seconds) {
        return Ok(false);
    }
    stable_by_simulation(w, o, seconds, stop)
}

/// [`stable`] decided by simulation alone, never by the proof: what the
/// proof is checked against.
pub fn stable_by_simulation(
    w: &World,
    o: usize,
    seconds: f64,
    stop: Stop,
) -> Result<bool, Interrupted> {
    if !is_dynamic(w, o) {
        return Ok(true);
    }
    let c = cluster(w, o);
    Ok(run(w, seconds, Some(&c), stop)?
        .iter()
        .find(|m| m.0 == o)
        .is_none_or(|(_, b, a)| stayed(b, a)))
}

pub use falling::clearly_falls;
pub use resting::clearly_stable;

/// The stable objects of the world, in object order: those proved stable,
/// and of the others those that one simulation of them leaves in place.
pub fn stable_objects(w: &World, seconds: f64) -> Vec<usize> {
    stable_objects_checked(w, seconds, None).unwrap_or_default()
}

/// [`stable_objects`], polling `stop`.
pub fn stable_objects_checked(
    w: &World,
    seconds: f64,
    stop: Stop,
) -> Result<Vec<usize>, Interrupted> {
    // A proved stable object has no dynamic neighbour within the
    // cluster's 2 cm, and a proved falling one no dynamic object in its way
    // for the whole run: leaving either out of the run does not change the
    // others'.
    let mut falls = Vec::new();
    let mut doubtful = Vec::new();
    for i in 0..w.objects.len() {
        if !is_dynamic(w, i) || resting::clearly_stable(w, i, seconds) {
            continue;
        }
        if falling::clearly_falls(w, i, seconds) {
            falls.push(i);
        } else {
            doubtful.push(i);
        }
    }
    let mut out = stable_among(w, seconds, &doubtful, stop)?;
    out.retain(|i| !falls.contains(i));
    Ok(out)
}

/// [`stable_objects`] decided by simulation alone (one run of every
/// dynamic object).
pub fn stable_objects_by_simulation(
    w: &World,
    seconds: f64,
    stop: Stop,
) -> Result<Vec<usize>, Interrupted> {
    let all: Vec<usize> = (0..w.objects.len()).filter(|&i| is_dynamic(w, i)).collect();
    stable_among(w, seconds, &all, stop)
}

/// Every object is stable except those of `moving` that one simulation of
/// `moving` moves.
fn stable_among(
    w: &World,
    seconds: f64,
    moving: &[usize],
    stop: Stop,
) -> Result<Vec<usize>, Interrupted> {
    let moved = if moving.is_empty() {
        Vec::new()
    } else {
        run(w, seconds, Some(moving), stop)?
    };
    Ok((0..w.objects.len())
        .filter(|&i| match moved.iter().find(|m| m.0 == i) {
            Some((_, b, a)) => stayed(b, a),
            None => true,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::objects::Object;
    use crate::world::shapes::{primitive_part, Geometry, ShapeSpec};
    use envision_interpreter::Atom;
    use std::sync::Arc;

    fn obj(name: &str, spec: ShapeSpec, z: f64, is_static: bool) -> Object {
        let part = primitive_part(&spec, &Pose::IDENTITY).unwrap();
        Object {
            is_static,
            mass: 0.2,
            friction: 0.6,
            ..Object::new(
                Atom::new(name),
                Atom::new("thing"),
                Arc::new(Geometry::new(vec![part])),
                Pose::from_xyz(0.0, 0.0, z),
            )
        }
    }

    #[test]
    fn resting_is_stable_falling_is_not_and_the_world_stays() {
        let mut w = World::default();
        w.push_object(obj("table", ShapeSpec::Box(1.0, 1.0, 0.1), 0.05, true));
        w.push_object(obj("cup", ShapeSpec::Cylinder(0.04, 0.1), 0.1505, false));
        w.push_object(obj("ball", ShapeSpec::Sphere(0.05), 1.0, false));
        assert!(stable(&w, 0, 0.5));
        assert!(stable(&w, 1, 0.5));
        assert!(!stable(&w, 2, 0.5));
        assert_eq!(stable_objects(&w, 0.5), vec![0, 1]);
        assert_eq!(w.objects[2].pose, Pose::from_xyz(0.0, 0.0, 1.0));
        // The ball falls about g t^2 / 2 in 0.3 s.
        let moved = run(&w, 0.3, Some(&[2]), None).unwrap();
        let dz = moved[0].1.t.z - moved[0].2.t.z;
        assert!((dz - 0.5 * G * 0.09).abs() < 0.03, "{dz}");
    }
}
