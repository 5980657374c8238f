//! Where to stand: base poses sampled around an object for
//! `poses_for_reaching/3` and `poses_for_seeing/3`.
//!
//! A candidate is drawn from three uniform numbers (the engine's seeded
//! generator): a distance in the band, an azimuth all around the object,
//! and a small turn of the yaw. The distance is measured horizontally from
//! the object to the front of the robot's base (the base links' box in the
//! base frame, 0.334 m ahead of the PR2's base centre), since what lets an
//! arm reach is how far the object is beyond the body that cannot go
//! closer; the robot faces the object (its +x towards it, then turned by
//! at most [`YAW_JITTER`]). The base links (those reached from the root
//! through fixed and continuous joints only: the PR2's base, casters and
//! wheels, not the torso, arms or head, which move anyway) must then be
//! free of the world, and stand on it: ground under the footprint's centre
//! and corners at the base's height (no pose past the floor's edge), in
//! a world that has ground under the robot where it stands now (a world
//! without a floor, as the IAI kitchen, is taken to be all floor).

use crate::geometry;
use crate::pose::Pose;
use crate::world::shapes::{Bbox, Geometry};
use crate::world::urdf::{JointKind, ModelDef};
use crate::world::{BodyId, World};
use rapier3d::glamx::{DQuat, DVec3};

/// The reach band (predicates.md section 4), metres beyond the base front.
pub const REACH_BAND: (f64, f64) = (0.2, 0.7);
/// The band for seeing: far enough to get the object into the camera's
/// view, near enough to see it large.
pub const SEE_BAND: (f64, f64) = (0.3, 1.5);
/// The most the yaw is turned away from facing the object, radians.
pub const YAW_JITTER: f64 = 0.15;

/// The links of a model's base: reached from the root through fixed and
/// continuous joints only.
pub fn base_links(def: &ModelDef) -> Vec<usize> {
    let mut on = vec![false; def.links.len()];
    on[def.root] = true;
    for &j in &def.order {
        let jd = &def.joints[j];
        if on[jd.parent] && matches!(jd.kind, JointKind::Fixed | JointKind::Continuous) {
            on[jd.child] = true;
        }
    }
    (0..def.links.len()).filter(|&l| on[l]).collect()
}

/// The box of the base links in the base frame.
pub fn base_box(w: &World, robot: usize) -> Bbox {
    let md = &w.models[robot];
    let inv = md.base.inverse();
    let mut b = Bbox::EMPTY;
    for l in base_links(&md.def) {
        if let Some(g) = &md.def.links[l].geometry {
            b = b.merged(&g.world_box(&inv.compose(&md.links[l])));
        }
    }
    b
}

/// What the two tests of a candidate base pose need of a world, gathered
/// once for all the candidates of a sampling: the base links in the base
/// frame, and every other body with its pose and world box (a kitchen's
/// boxes computed once, not once per base link, corner and candidate).
pub struct Footing<'w> {
    /// The base links' geometry and pose in the base frame.
    links: Vec<(&'w Geometry, Pose)>,
    /// The base links' box in the base frame.
    footprint: Bbox,
    /// Bodies not of the robot: whether they are obstacles (not attached
    /// to it), their geometry, pose and world box.
    others: Vec<(bool, &'w Geometry, Pose, Bbox)>,
}

impl<'w> Footing<'w> {
    /// The footing of `robot` in `w`.
    pub fn of(w: &'w World, robot: usize) -> Footing<'w> {
        let md = &w.models[robot];
        let inv = md.base.inverse();
        let links: Vec<(&Geometry, Pose)> = base_links(&md.def)
            .into_iter()
            .filter_map(|l| {
                let g = md.def.links[l].geometry.as_ref()?;
                Some((&**g, inv.compose(&md.links[l])))
            })
            .collect();
        let footprint = links
            .iter()
            .fold(Bbox::EMPTY, |b, (g, p)| b.merged(&g.world_box(p)));
        let own = w.target_bodies(crate::world::Target::Model(robot));
        let others = w
            .bodies()
            .into_iter()
            .filter(|b| !own.contains(b))
            .filter_map(|b| {
                let g = w.body_geometry(b)?;
                let p = w.body_pose(b);
                let attached = match b {
                    BodyId::Object(i) => w.objects[i].attached.is_some_and(|a| a.model == md.name),
                    BodyId::Link(..) => false,
                };
                Some((!attached, &**g, p, g.world_box(&p)))
            })
            .collect();
        Footing {
            links,
            footprint,
            others,
        }
    }

    /// Would the robot's base links be free of the world with the base at
    /// `base` (touching allowed, as for `poses_on/3`)? Objects attached to
    /// the robot travel with it and are not obstacles.
    pub fn free(&self, base: &Pose) -> bool {
        self.links.iter().all(|(g, local)| {
            let p = base.compose(local);
            let gb = g.world_box(&p);
            self.others.iter().all(|&(obstacle, og, op, ob)| {
                !obstacle || !gb.intersects(&ob) || !geometry::intersecting(g, &p, og, &op)
            })
        })
    }

    /// Does the robot stand on something with the base at `base`? Under
    /// the centre and each corner of the base links' footprint a surface of
    /// the world (not of the robot) must lie within [`GROUND_TOLERANCE`] of
    /// the base's height: a pose past the floor's edge, or beyond a wall
    /// where no floor is, is not a place to stand.
    pub fn supported(&self, base: &Pose) -> bool {
        let bb = self.footprint;
        if bb.is_empty() {
            return true;
        }
        let z = base.t.z;
        let c = bb.center();
        let points = [
            (c.x, c.y),
            (bb.min.x, bb.min.y),
            (bb.min.x, bb.max.y),
            (bb.max.x, bb.min.y),
            (bb.max.x, bb.max.y),
        ];
        // A body whose box lies clearly beside the point cannot be under it
        // (the margin is far above the f32 rounding of the vertical ray).
        const BESIDE: f64 = 1e-4;
        points.iter().all(|&(x, y)| {
            let p = base.apply(DVec3::new(x, y, 0.0));
            self.others.iter().any(|&(_, g, pose, ob)| {
                ob.min.z <= z + GROUND_TOLERANCE
                    && p.x >= ob.min.x - BESIDE
                    && p.x <= ob.max.x + BESIDE
                    && p.y >= ob.min.y - BESIDE
                    && p.y <= ob.max.y + BESIDE
                    && geometry::surface_below_geometry(g, &pose, p.x, p.y, z + GROUND_TOLERANCE)
                        .is_some_and(|s| (s - z).abs() <= GROUND_TOLERANCE)
            })
        })
    }
}

/// How far the ground under a base may lie from the base's height, metres.
pub const GROUND_TOLERANCE: f64 = 0.02;

/// A candidate base pose for a robot whose base front is `front` metres
/// ahead of its base frame, to stand around `at` (only x and y count) at a
/// distance in `band`, from three uniform numbers in [0, 1). The height is
/// the robot's own (`z`); the base stays upright.
pub fn candidate(at: DVec3, front: f64, z: f64, band: (f64, f64), r: [f64; 3]) -> Pose {
    let d = band.0 + r[0] * (band.1 - band.0) + front;
    let az = (r[1] * 2.0 - 1.0) * std::f64::consts::PI;
    let x = at.x + d * az.cos();
    let y = at.y + d * az.sin();
    // Facing the object: the direction from the base to it is az + pi.
    let mut yaw = az + std::f64::consts::PI + (r[2] * 2.0 - 1.0) * YAW_JITTER;
    if yaw > std::f64::consts::PI {
        yaw -= 2.0 * std::f64::consts::PI;
    }
    Pose::new(DVec3::new(x, y, z), DQuat::from_rotation_z(yaw))
}

/// The world with the robot's base moved to `base` (a copy; the original
/// is unchanged).
pub fn moved(w: &World, robot: usize, base: &Pose) -> World {
    let mut c = w.clone();
    let md = c.model_mut(robot);
    md.base = *base;
    md.update();
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidates_face_the_object_within_the_band() {
        let at = DVec3::new(1.0, 2.0, 0.8);
        for k in 0..50 {
            let f = k as f64 / 50.0;
            let r = [f, (f * 7.3).fract(), (f * 3.1).fract()];
            let p = candidate(at, 0.3, 0.0, REACH_BAND, r);
            let d = ((p.t.x - at.x).powi(2) + (p.t.y - at.y).powi(2)).sqrt() - 0.3;
            assert!(
                (REACH_BAND.0 - 1e-9..=REACH_BAND.1 + 1e-9).contains(&d),
                "{d}"
            );
            // The robot's +x points at the object, give or take the jitter.
            let fwd = p.q * DVec3::X;
            let to = (at - p.t).truncate().normalize();
            let ang = fwd.truncate().angle_to(to).abs();
            assert!(ang <= YAW_JITTER + 1e-9, "{ang}");
            assert_eq!(p.t.z, 0.0);
        }
    }
}
