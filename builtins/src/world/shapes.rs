//! Shapes: the contract's shape terms turned into parry shapes.
//!
//! A [`Geometry`] is what an object or a link is made of: one or more parry
//! shapes, each in its own local frame, kept behind `Arc`s (`SharedShape`)
//! so that copying a world copies pointers, never triangles. The world is
//! z-up while parry's cylinders are y-aligned, so a `cylinder(R, H)` gets a
//! quarter turn about x at this boundary and nowhere else.

use crate::pose::Pose;
use crate::world::meshes::MeshData;
use rapier3d::glamx::{DQuat, DVec3};
use rapier3d::parry::shape::SharedShape;
use std::sync::Arc;

/// An axis-aligned box in double precision: `box([MinX,MinY,MinZ],
/// [MaxX,MaxY,MaxZ])` at the Prolog boundary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bbox {
    /// Lower corner.
    pub min: DVec3,
    /// Upper corner.
    pub max: DVec3,
}

impl Bbox {
    /// The empty box (merging anything into it gives that thing).
    pub const EMPTY: Bbox = Bbox {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    /// Does it contain nothing?
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }

    /// The smallest box holding both.
    pub fn merged(&self, o: &Bbox) -> Bbox {
        Bbox {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// Grown by `d` on every side.
    pub fn loosened(&self, d: f64) -> Bbox {
        Bbox {
            min: self.min - DVec3::splat(d),
            max: self.max + DVec3::splat(d),
        }
    }

    /// Do the boxes overlap (touching counts)?
    pub fn intersects(&self, o: &Bbox) -> bool {
        self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
            && self.min.z <= o.max.z
            && o.min.z <= self.max.z
    }

    /// The centre.
    pub fn center(&self) -> DVec3 {
        (self.min + self.max) * 0.5
    }
}

/// A shape as the contract writes it (`box/3`, `cylinder/2`, `sphere/1`,
/// `mesh/1,2`), validated.
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeSpec {
    /// Full extents along x, y, z.
    Box(f64, f64, f64),
    /// Radius and height; the axis is z.
    Cylinder(f64, f64),
    /// Radius.
    Sphere(f64),
    /// A mesh file with a scale per axis.
    Mesh(String, [f64; 3]),
}

/// One shape of a geometry, in the geometry's frame.
#[derive(Clone)]
pub struct Part {
    /// Where the shape sits in the body's frame.
    pub local: Pose,
    /// The parry shape used for geometric queries (contact, rays).
    pub shape: SharedShape,
    /// The shape a dynamic body simulates with: the convex hull of a mesh
    /// (rapier handles convex shapes robustly; a triangle soup is a thin
    /// shell with no inside), the primitive itself otherwise.
    pub solid: SharedShape,
}

/// What a body is made of, shared between worlds.
pub struct Geometry {
    /// The shapes.
    pub parts: Vec<Part>,
    /// The box around every part, in the body's frame.
    pub local_box: Bbox,
}

impl Geometry {
    /// A geometry of the given parts.
    pub fn new(parts: Vec<Part>) -> Geometry {
        let mut b = Bbox::EMPTY;
        for p in &parts {
            b = b.merged(&part_box(p, &Pose::IDENTITY));
        }
        Geometry {
            parts,
            local_box: b,
        }
    }

    /// The world box of the geometry at `pose` (tight per part).
    pub fn world_box(&self, pose: &Pose) -> Bbox {
        let mut b = Bbox::EMPTY;
        for p in &self.parts {
            b = b.merged(&part_box(p, pose));
        }
        b
    }
}

/// The box of one part at body pose `body`.
pub fn part_box(p: &Part, body: &Pose) -> Bbox {
    let a = p.shape.compute_aabb(&body.compose(&p.local).to_f32());
    Bbox {
        min: DVec3::new(a.mins.x as f64, a.mins.y as f64, a.mins.z as f64),
        max: DVec3::new(a.maxs.x as f64, a.maxs.y as f64, a.maxs.z as f64),
    }
}

/// A primitive's parry shape and the frame that makes it z-up.
pub fn primitive(spec: &ShapeSpec) -> Option<(Pose, SharedShape)> {
    match *spec {
        ShapeSpec::Box(x, y, z) => Some((
            Pose::IDENTITY,
            SharedShape::cuboid((x / 2.0) as f32, (y / 2.0) as f32, (z / 2.0) as f32),
        )),
        // parry's cylinder axis is y; a quarter turn about x puts it on z.
        ShapeSpec::Cylinder(r, h) => Some((
            Pose::new(
                DVec3::ZERO,
                DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2),
            ),
            SharedShape::cylinder((h / 2.0) as f32, r as f32),
        )),
        ShapeSpec::Sphere(r) => Some((Pose::IDENTITY, SharedShape::ball(r as f32))),
        ShapeSpec::Mesh(..) => None,
    }
}

/// A part for a primitive at `origin` in the body frame.
pub fn primitive_part(spec: &ShapeSpec, origin: &Pose) -> Option<Part> {
    let (fix, s) = primitive(spec)?;
    Some(Part {
        local: origin.compose(&fix),
        shape: s.clone(),
        solid: s,
    })
}

/// A part for a loaded mesh at `origin` in the body frame. Only a body that
/// may move needs the convex hull (it is computed once per mesh file).
pub fn mesh_part(mesh: &Arc<MeshData>, origin: &Pose, movable: bool) -> Part {
    Part {
        local: *origin,
        shape: mesh.trimesh.clone(),
        solid: if movable {
            mesh.hull()
        } else {
            mesh.trimesh.clone()
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_is_z_up() {
        let p = primitive_part(&ShapeSpec::Cylinder(0.1, 1.0), &Pose::IDENTITY).unwrap();
        let g = Geometry::new(vec![p]);
        assert!((g.local_box.max.z - 0.5).abs() < 1e-6);
        assert!((g.local_box.max.x - 0.1).abs() < 1e-6);
    }

    #[test]
    fn box_world_box_moves() {
        let p = primitive_part(&ShapeSpec::Box(1.0, 2.0, 3.0), &Pose::IDENTITY).unwrap();
        let g = Geometry::new(vec![p]);
        let b = g.world_box(&Pose::from_xyz(1.0, 0.0, 0.0));
        assert!((b.min.x - 0.5).abs() < 1e-6 && (b.max.z - 1.5).abs() < 1e-6);
    }
}
