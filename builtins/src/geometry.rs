//! Geometric relations over a world with parry: contact, support, rays and
//! free space.
//!
//! `contact` follows CRAM, which asks Bullet for contact points: two bodies
//! are in contact when their distance is at most `contact_tolerance` (1 mm),
//! touching and overlapping included. Candidate pairs are found by a sweep
//! over world boxes grown by the tolerance, so only neighbours reach parry's
//! exact distance query (composite shapes recurse through their BVHs).
//! Links of one model are never in contact with each other: adjacent links
//! touch by construction and a robot's self-contact is not the paper's
//! `contact`.

use crate::pose::Pose;
use crate::world::shapes::{part_box, Bbox, Geometry};
use crate::world::{BodyId, Target, World};
use rapier3d::glamx::{DVec3, Vec3};
use rapier3d::parry::query::{self, Ray};

/// Are two geometries at two poses within `tol` of each other? Stops at
/// the first pair of parts that is; a pair parry cannot measure counts as
/// apart.
pub fn within(ga: &Geometry, pa: &Pose, gb: &Geometry, pb: &Pose, tol: f64) -> bool {
    for a in &ga.parts {
        let ba = part_box(a, pa).loosened(tol);
        let wa = pa.compose(&a.local).to_f32();
        for b in &gb.parts {
            if !ba.intersects(&part_box(b, pb)) {
                continue;
            }
            let wb = pb.compose(&b.local).to_f32();
            if let Ok(d) = query::distance(&wa, &*a.shape, &wb, &*b.shape) {
                if d.distance as f64 <= tol {
                    return true;
                }
            }
        }
    }
    false
}

/// Are two bodies in contact (distance ≤ `tol`)?
pub fn bodies_touch(w: &World, a: BodyId, b: BodyId, tol: f64) -> bool {
    if a == b {
        return false;
    }
    if let (Some(ma), Some(mb)) = (w.body_model(a), w.body_model(b)) {
        if ma == mb {
            return false;
        }
    }
    let (Some(ga), Some(gb)) = (w.body_geometry(a), w.body_geometry(b)) else {
        return false;
    };
    within(ga, &w.body_pose(a), gb, &w.body_pose(b), tol)
}

/// Are two targets in contact (any of their bodies)?
pub fn targets_touch(w: &World, a: Target, b: Target, tol: f64) -> bool {
    let ba = w.target_bodies(a);
    let bb = w.target_bodies(b);
    ba.iter()
        .any(|&x| bb.iter().any(|&y| bodies_touch(w, x, y, tol)))
}

/// Every unordered pair of bodies in contact, each once, `(a, b)` with `a`
/// before `b` in [`World::bodies`] order. `among`, when given, restricts the
/// first member of each pair.
pub fn contact_pairs(w: &World, tol: f64, among: Option<&[BodyId]>) -> Vec<(BodyId, BodyId)> {
    let bodies = w.bodies();
    let mut boxes: Vec<(Bbox, usize)> = bodies
        .iter()
        .enumerate()
        .map(|(k, &b)| (w.body_box(b).loosened(tol), k))
        .filter(|(bx, _)| !bx.is_empty())
        .collect();
    // Sweep along x: sort by lower bound, test only boxes whose x ranges
    // overlap.
    boxes.sort_by(|a, b| a.0.min.x.total_cmp(&b.0.min.x));
    let mut out = Vec::new();
    for i in 0..boxes.len() {
        for j in i + 1..boxes.len() {
            if boxes[j].0.min.x > boxes[i].0.max.x {
                break;
            }
            if !boxes[i].0.intersects(&boxes[j].0) {
                continue;
            }
            let (ka, kb) = if boxes[i].1 < boxes[j].1 {
                (boxes[i].1, boxes[j].1)
            } else {
                (boxes[j].1, boxes[i].1)
            };
            let (a, b) = (bodies[ka], bodies[kb]);
            if let Some(f) = among {
                if !f.contains(&a) && !f.contains(&b) {
                    continue;
                }
            }
            if bodies_touch(w, a, b, tol) {
                out.push((ka, kb));
            }
        }
    }
    out.sort_unstable();
    out.into_iter()
        .map(|(a, b)| (bodies[a], bodies[b]))
        .collect()
}

/// CRAM's `supported-by` test beyond contact: the centre of `o`'s box is
/// higher than the centre of the support's.
pub fn above(w: &World, o: Target, s: Target) -> bool {
    let bo = w.target_box(o);
    let bs = w.target_box(s);
    !bo.is_empty() && !bs.is_empty() && bo.center().z > bs.center().z
}

/// Cast a ray straight down at `(x, y)` from `z0` onto a body: the height of
/// the first surface hit.
pub fn surface_below(w: &World, b: BodyId, x: f64, y: f64, z0: f64) -> Option<f64> {
    let g = w.body_geometry(b)?;
    surface_below_geometry(g, &w.body_pose(b), x, y, z0)
}

/// [`surface_below`] for a geometry at `pose`.
pub fn surface_below_geometry(g: &Geometry, pose: &Pose, x: f64, y: f64, z0: f64) -> Option<f64> {
    let ray = Ray::new(
        Vec3::new(x as f32, y as f32, z0 as f32),
        Vec3::new(0.0, 0.0, -1.0),
    );
    let mut best: Option<f64> = None;
    for p in &g.parts {
        let wp = pose.compose(&p.local).to_f32();
        if let Some(toi) = p.shape.cast_ray(&wp, &ray, 1.0e3, true) {
            let z = z0 - toi as f64;
            best = Some(best.map_or(z, |b: f64| b.max(z)));
        }
    }
    best
}

/// Is `g` at `pose` free of every body except those in `except`? Touching
/// is allowed: only an overlap (parry's intersection test) is a collision,
/// so an object set down on a table is free.
pub fn collision_free(w: &World, g: &Geometry, pose: &Pose, except: &[BodyId]) -> bool {
    let gb = g.world_box(pose);
    for b in w.bodies() {
        if except.contains(&b) {
            continue;
        }
        let Some(og) = w.body_geometry(b) else {
            continue;
        };
        let op = w.body_pose(b);
        if !gb.intersects(&og.world_box(&op)) {
            continue;
        }
        if intersecting(g, pose, og, &op) {
            return false;
        }
    }
    true
}

/// Do two geometries overlap (a penetration, not a mere touch)?
pub fn intersecting(ga: &Geometry, pa: &Pose, gb: &Geometry, pb: &Pose) -> bool {
    for a in &ga.parts {
        let wa = pa.compose(&a.local).to_f32();
        let ba = part_box(a, pa);
        for b in &gb.parts {
            if !ba.intersects(&part_box(b, pb)) {
                continue;
            }
            let wb = pb.compose(&b.local).to_f32();
            if query::intersection_test(&wa, &*a.shape, &wb, &*b.shape)
                .is_ok_and(|i| i.intersecting)
            {
                return true;
            }
        }
    }
    false
}

/// The vertical offset from an upright geometry's frame to its lowest point.
pub fn bottom_offset(g: &Geometry) -> f64 {
    g.local_box.min.z
}

/// Lift `p` so that the geometry's lowest point is at height `z`.
pub fn rest_at(g: &Geometry, x: f64, y: f64, z: f64, yaw: f64) -> Pose {
    Pose::new(
        DVec3::new(x, y, z - bottom_offset(g)),
        rapier3d::glamx::DQuat::from_rotation_z(yaw),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::shapes::{primitive_part, ShapeSpec};

    fn boxg(x: f64, y: f64, z: f64) -> Geometry {
        Geometry::new(vec![primitive_part(
            &ShapeSpec::Box(x, y, z),
            &Pose::IDENTITY,
        )
        .unwrap()])
    }

    fn world_of_boxes(n: usize) -> World {
        let mut w = World::default();
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for k in 0..n {
            let s = 0.05 + 0.2 * rnd();
            let p = Pose::from_xyz_rpy([rnd(), rnd(), rnd()], [0.0, 0.0, 3.0 * rnd()]);
            w.push_object(crate::world::objects::Object::new(
                envision_interpreter::Atom::new(&format!("b{k}")),
                envision_interpreter::Atom::new("box"),
                std::sync::Arc::new(boxg(s, s, s)),
                p,
            ));
        }
        w
    }

    #[test]
    fn sweep_finds_what_brute_force_finds() {
        let w = world_of_boxes(40);
        let sweep = contact_pairs(&w, 0.001, None);
        let bodies = w.bodies();
        let mut brute = Vec::new();
        for i in 0..bodies.len() {
            for j in i + 1..bodies.len() {
                if bodies_touch(&w, bodies[i], bodies[j], 0.001) {
                    brute.push((bodies[i], bodies[j]));
                }
            }
        }
        assert!(!brute.is_empty());
        assert_eq!(sweep, brute);
    }

    #[test]
    fn resting_box_is_within_tolerance() {
        let table = boxg(1.0, 1.0, 0.1);
        let cup = boxg(0.1, 0.1, 0.1);
        let tp = Pose::from_xyz(0.0, 0.0, 0.05);
        assert!(within(
            &table,
            &tp,
            &cup,
            &Pose::from_xyz(0.0, 0.0, 0.1505),
            0.001
        ));
        assert!(!within(
            &table,
            &tp,
            &cup,
            &Pose::from_xyz(0.0, 0.0, 0.16),
            0.001
        ));
        assert!(!intersecting(
            &table,
            &tp,
            &cup,
            &Pose::from_xyz(0.0, 0.0, 0.1505)
        ));
        assert!(intersecting(
            &table,
            &tp,
            &cup,
            &Pose::from_xyz(0.0, 0.0, 0.12)
        ));
    }
}
