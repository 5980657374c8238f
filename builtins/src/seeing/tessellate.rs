//! Triangles for the rasteriser: every parry shape a [`Geometry`] can hold,
//! turned into an indexed triangle mesh in the shape's own frame.
//!
//! The GPU renderer draws these; the CPU ray caster intersects the exact
//! shapes. For their pixel counts to agree, curved shapes are cut finely
//! enough that a polygon stands off its circle by at most [`TOLERANCE`]
//! ([`round_subdiv`]: 16 to 64 segments around a cylinder or a ball, half
//! as many from pole to pole), and their vertices are pushed out so that
//! each polygon has the area of its circle: an inscribed polygon would lose
//! `r (1 - cos(pi / n))` at its flats and nothing at its corners, this one
//! is as much outside at the corners as inside at the flats. A 4 cm cup
//! gets 32 segments, its sagitta 0.19 mm (0.04 pixel at 1 m in CRAM's
//! 320x200 camera, 0.14 at 0.3 m). Finer is slower: Mesa's software
//! rasteriser pays about 0.35 us per triangle on 2 cores, and a 64x32 ball
//! is 4,000 of them (a 32x16 one, 1,000). At twice this tolerance (24
//! segments for the cup) the counts of a can seen from 0.3 m differed by
//! 16 pixels instead of 3.
//!
//! Meshes are made once per shape: the renderer keys them on the address
//! of the `SharedShape`'s `Arc` (see [`shape_key`]).
//!
//! [`Geometry`]: crate::world::shapes::Geometry

use rapier3d::glamx::Vec3;
use rapier3d::parry::shape::{Shape, SharedShape, TypedShape};

/// How far a round shape's polygon may stand off the circle (before the
/// area correction halves it), metres.
pub const TOLERANCE: f64 = 2.5e-4;

/// Segments around a round shape of radius `r` (cylinder, ball, cone,
/// capsule): the fewest multiple of 8 in 16..=64 with a sagitta
/// `r (1 - cos(pi / n))` within [`TOLERANCE`].
pub fn round_subdiv(r: f32) -> u32 {
    let r = r as f64;
    let mut n = 16;
    while n < 64 && r * (1.0 - (std::f64::consts::PI / n as f64).cos()) > TOLERANCE {
        n += 8;
    }
    n
}

/// An indexed triangle mesh in a shape's frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions, metres.
    pub vertices: Vec<[f32; 3]>,
    /// Three vertex indices per triangle.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Number of triangles.
    pub fn triangles(&self) -> usize {
        self.indices.len() / 3
    }

    /// The corners of triangle `t`.
    pub fn triangle(&self, t: usize) -> [Vec3; 3] {
        let v = |k: usize| Vec3::from(self.vertices[self.indices[3 * t + k] as usize]);
        [v(0), v(1), v(2)]
    }

    /// Append `vertices` and `indices` (local to them), each vertex mapped
    /// by `f`.
    fn append(&mut self, vertices: &[Vec3], indices: &[[u32; 3]], f: impl Fn(Vec3) -> Vec3) {
        let base = self.vertices.len() as u32;
        self.vertices
            .extend(vertices.iter().map(|&v| f(v).to_array()));
        self.indices
            .extend(indices.iter().flat_map(|t| t.iter().map(|&i| base + i)));
    }
}

/// The key a mesh cache files a shape under: the address of its `Arc`.
/// Equal for clones of one `SharedShape` (worlds share them), different
/// for distinct shapes while both are alive; a cache that keys on it must
/// hold a clone of the shape so that the address is not reused.
pub fn shape_key(s: &SharedShape) -> usize {
    std::sync::Arc::as_ptr(&s.0) as *const () as usize
}

/// The factor that gives a regular `n`-gon inscribed at radius `r * k` the
/// area of the circle of radius `r`.
fn area_factor(n: u32) -> f32 {
    let a = std::f64::consts::TAU / n as f64;
    (a / a.sin()).sqrt() as f32
}

/// The triangles of `shape` in its own frame, or `None` for a shape with
/// no area (half-space, segment, polyline) or of a kind not drawn. Rounded
/// shapes are drawn as their inner shape (the world library makes none).
pub fn shape_mesh(shape: &dyn Shape) -> Option<Mesh> {
    let mut out = Mesh::default();
    // Compounds hold other shapes at poses: walk them with a stack, not
    // recursion.
    let mut stack: Vec<(&dyn Shape, rapier3d::parry::math::Pose)> =
        vec![(shape, rapier3d::parry::math::Pose::IDENTITY)];
    while let Some((s, pose)) = stack.pop() {
        let at = |v: Vec3| pose.transform_point(v);
        match s.as_typed_shape() {
            TypedShape::Cuboid(c) => {
                let (v, i) = c.to_trimesh();
                out.append(&v, &i, at);
            }
            TypedShape::Ball(b) => {
                let n = round_subdiv(b.radius);
                let k = area_factor(n);
                let (v, i) = b.to_trimesh(n, n / 2);
                out.append(&v, &i, |p| at(p * k));
            }
            TypedShape::Cylinder(c) => {
                // parry's cylinder axis is y: widen x and z only.
                let n = round_subdiv(c.radius);
                let k = area_factor(n);
                let (v, i) = c.to_trimesh(n);
                out.append(&v, &i, |p| at(Vec3::new(p.x * k, p.y, p.z * k)));
            }
            TypedShape::Cone(c) => {
                let n = round_subdiv(c.radius);
                let k = area_factor(n);
                let (v, i) = c.to_trimesh(n);
                out.append(&v, &i, |p| at(Vec3::new(p.x * k, p.y, p.z * k)));
            }
            TypedShape::Capsule(c) => {
                let n = round_subdiv(c.radius);
                let (v, i) = c.to_trimesh(n, n / 4);
                out.append(&v, &i, at);
            }
            TypedShape::Triangle(t) => {
                out.append(&[t.a, t.b, t.c], &[[0, 1, 2]], at);
            }
            TypedShape::TriMesh(m) => out.append(m.vertices(), m.indices(), at),
            TypedShape::ConvexPolyhedron(p) => {
                let (v, i) = p.to_trimesh();
                out.append(&v, &i, at);
            }
            TypedShape::HeightField(h) => {
                let (v, i) = h.to_trimesh();
                out.append(&v, &i, at);
            }
            TypedShape::Voxels(v) => {
                let (vs, i) = v.to_trimesh();
                out.append(&vs, &i, at);
            }
            TypedShape::Compound(c) => {
                for (p, sub) in c.shapes() {
                    stack.push((&*sub.0, pose * *p));
                }
            }
            TypedShape::RoundCuboid(r) => stack.push((&r.inner_shape, pose)),
            TypedShape::RoundCylinder(r) => stack.push((&r.inner_shape, pose)),
            TypedShape::RoundCone(r) => stack.push((&r.inner_shape, pose)),
            TypedShape::RoundTriangle(r) => stack.push((&r.inner_shape, pose)),
            TypedShape::RoundConvexPolyhedron(r) => stack.push((&r.inner_shape, pose)),
            _ => {}
        }
    }
    (!out.indices.is_empty()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mesh's volume (divergence theorem); a closed, consistently
    /// oriented mesh gives the solid's volume.
    fn volume(m: &Mesh) -> f64 {
        (0..m.triangles())
            .map(|t| {
                let [a, b, c] = m.triangle(t);
                a.as_dvec3().dot(b.as_dvec3().cross(c.as_dvec3())) / 6.0
            })
            .sum::<f64>()
            .abs()
    }

    #[test]
    fn a_cuboid_is_twelve_triangles_of_its_volume() {
        let m = shape_mesh(&*SharedShape::cuboid(0.5, 1.0, 1.5).0).unwrap();
        assert_eq!(m.triangles(), 12);
        assert!((volume(&m) - 6.0).abs() < 1e-5);
        for v in &m.vertices {
            assert_eq!(v.map(f32::abs), [0.5, 1.0, 1.5]);
        }
    }

    #[test]
    fn a_cylinder_keeps_its_cross_section_area_and_axis() {
        let (r, h) = (0.2f32, 1.0f32);
        let m = shape_mesh(&*SharedShape::cylinder(h / 2.0, r).0).unwrap();
        // The polygon's area equals the circle's: the volume is pi r^2 h.
        let exact = std::f64::consts::PI * (r as f64).powi(2) * h as f64;
        assert!(
            (volume(&m) - exact).abs() < 1e-4 * exact,
            "{} vs {exact}",
            volume(&m)
        );
        let n = round_subdiv(r);
        assert_eq!(n, 64);
        for v in &m.vertices {
            assert!((v[1].abs() - h / 2.0).abs() < 1e-6);
            let rad = (v[0] * v[0] + v[2] * v[2]).sqrt();
            assert!((rad - r * area_factor(n)).abs() < 1e-6, "{rad}");
        }
        // 2n side triangles and n - 2 per cap.
        assert_eq!(m.triangles() as u32, 2 * n + 2 * (n - 2));
    }

    #[test]
    fn a_ball_is_close_to_its_sphere() {
        let m = shape_mesh(&*SharedShape::ball(0.3).0).unwrap();
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 0.027;
        assert!((volume(&m) - exact).abs() < 5e-3 * exact, "{}", volume(&m));
        let k = area_factor(round_subdiv(0.3));
        for v in &m.vertices {
            let rad = Vec3::from(*v).length();
            assert!((rad - 0.3 * k).abs() < 1e-6, "{rad}");
        }
    }

    #[test]
    fn small_round_shapes_get_fewer_segments_within_the_tolerance() {
        assert_eq!(round_subdiv(0.01), 16);
        assert_eq!(round_subdiv(0.04), 32);
        assert_eq!(round_subdiv(10.0), 64);
        for r in [0.01f32, 0.04, 0.1, 0.3, 0.5] {
            let n = round_subdiv(r) as f64;
            let sag = r as f64 * (1.0 - (std::f64::consts::PI / n).cos());
            assert!(n == 64.0 || sag <= TOLERANCE, "{r}: {n} {sag}");
        }
    }

    #[test]
    fn a_compound_places_its_parts() {
        use rapier3d::parry::math::Pose;
        let c = SharedShape::compound(vec![
            (
                Pose::translation(1.0, 0.0, 0.0),
                SharedShape::cuboid(0.1, 0.1, 0.1),
            ),
            (
                Pose::translation(-1.0, 0.0, 0.0),
                SharedShape::cuboid(0.1, 0.1, 0.1),
            ),
        ]);
        let m = shape_mesh(&*c.0).unwrap();
        assert_eq!(m.triangles(), 24);
        let xs: Vec<f32> = m.vertices.iter().map(|v| v[0]).collect();
        assert!(xs.iter().any(|&x| (x - 1.1).abs() < 1e-6));
        assert!(xs.iter().any(|&x| (x + 1.1).abs() < 1e-6));
    }

    #[test]
    fn a_trimesh_is_its_own_triangles() {
        let s = SharedShape::trimesh(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            vec![[0, 1, 2], [0, 1, 3]],
        )
        .unwrap();
        let m = shape_mesh(&*s.0).unwrap();
        assert_eq!(m.triangles(), 2);
        assert_eq!(m.triangle(1), [Vec3::ZERO, Vec3::X, Vec3::Z]);
    }

    #[test]
    fn a_half_space_has_no_triangles() {
        assert!(shape_mesh(&*SharedShape::halfspace(Vec3::Z).0).is_none());
    }

    #[test]
    fn clones_share_a_key() {
        let a = SharedShape::ball(1.0);
        let b = a.clone();
        let c = SharedShape::ball(1.0);
        assert_eq!(shape_key(&a), shape_key(&b));
        assert_ne!(shape_key(&a), shape_key(&c));
    }
}
