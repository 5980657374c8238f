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

use crate::pose::Pose;
use crate::world::shapes::Bbox;
use crate::world::{BodyId, World};
use rapier3d::glamx::Vec3;
use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle};

/// CRAM's stability bounds: an object that moves less than this in
/// `stable_time` is stable.
pub const STABLE_DISTANCE: f64 = 0.005;
/// ... and turns less than this (radians).
pub const STABLE_ANGLE: f64 = 0.15;

/// Standard gravity, m/s^2.
const G: f64 = 9.81;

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

/// Simulate `seconds` with the objects `moving` dynamic (every dynamic
/// object when `None`); returns each moving object's pose before and after.
pub fn run(w: &World, seconds: f64, moving: Option<&[usize]>) -> Vec<Moved> {
    let moving: Vec<usize> = match moving {
        Some(m) => m.to_vec(),
        None => (0..w.objects.len()).filter(|&i| is_dynamic(w, i)).collect(),
    };
    if moving.is_empty() || seconds <= 0.0 {
        return moving
            .iter()
            .map(|&i| (i, w.object_pose(i), w.object_pose(i)))
            .collect();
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
                p.solid.clone()
            } else {
                p.shape.clone()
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
    for _ in 0..steps {
        pw.step();
    }
    handles
        .into_iter()
        .map(|(i, h)| {
            let after = Pose::from_f32(pw.bodies[h].position());
            (i, w.object_pose(i), after)
        })
        .collect()
}

/// Did it stay put (CRAM's 5 mm and 0.15 rad)?
pub fn stayed(before: &Pose, after: &Pose) -> bool {
    before.distance(after) < STABLE_DISTANCE && before.angle_to(after) < STABLE_ANGLE
}

/// Is object `o` stable: does a copy of the world simulated for `seconds`
/// leave it where it is? Static and held objects are stable.
pub fn stable(w: &World, o: usize, seconds: f64) -> bool {
    if !is_dynamic(w, o) {
        return true;
    }
    let c = cluster(w, o);
    run(w, seconds, Some(&c))
        .iter()
        .find(|m| m.0 == o)
        .is_none_or(|(_, b, a)| stayed(b, a))
}

/// The stable objects of the world, in object order (one simulation).
pub fn stable_objects(w: &World, seconds: f64) -> Vec<usize> {
    let moved = run(w, seconds, None);
    (0..w.objects.len())
        .filter(|&i| match moved.iter().find(|m| m.0 == i) {
            Some((_, b, a)) => stayed(b, a),
            None => true,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::objects::Object;
    use crate::world::shapes::{primitive_part, Geometry, ShapeSpec};
    use envision_interpreter::{Atom, FlatTerm};
    use std::sync::Arc;

    fn obj(name: &str, spec: ShapeSpec, z: f64, is_static: bool) -> Object {
        Object {
            name: Atom::new(name),
            otype: Atom::new("thing"),
            geometry: Arc::new(Geometry::new(vec![
                primitive_part(&spec, &Pose::IDENTITY).unwrap()
            ])),
            shape: Arc::new(FlatTerm::default()),
            pose: Pose::from_xyz(0.0, 0.0, z),
            is_static,
            mass: 0.2,
            friction: 0.6,
            color: [0.5; 3],
            attached: None,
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
        let moved = run(&w, 0.3, Some(&[2]));
        let dz = moved[0].1.t.z - moved[0].2.t.z;
        assert!((dz - 0.5 * G * 0.09).abs() < 0.03, "{dz}");
    }
}
