//! The CPU id renderer: one ray through the centre of each pixel, cast
//! against the scene's parts over a BVH of their boxes.
//!
//! Every part of every item gets a leaf in a parry [`Bvh`] (its world
//! AABB, padded by micrometres), so a ray visits only the parts whose boxes
//! it crosses, nearest first; a scene of one or two parts skips the walk
//! and tries each. Boxes, balls and cylinders are cast in closed form in
//! the part's frame (parry's GJK cast of a cylinder lands millimetres off
//! near the rim; the closed forms are also several times cheaper), meshes
//! by parry. A render of a window (an object's projected box, what every
//! visibility question asks for) first leaves out the parts whose boxes lie
//! outside the window's pyramid of rays ([`Prepared::within`]), which no
//! ray of it could meet. Counting a target's pixels casts, in each row,
//! only the stretch where the image of the target's box lies
//! ([`RowSpans`]): the rest of the row's rays would miss that box. A ray
//! starts on the near plane (geometry nearer than `near` is
//! clipped away, as a rasteriser clips it) and ends on the far plane; it is
//! cast with `solid = false`, so a ray that starts inside a body sees that
//! body's inside faces (no culling, as the GPU back end draws both faces).
//! Rows are shared out between threads with rayon; each pixel depends only
//! on the scene and the camera, so any number of threads gives the same
//! image.

use super::camera::Camera;
use super::image::{IdImage, PixelRect, BACKGROUND};
use super::scene::Scene;
use super::visibility::{depth_tolerance, TargetPixels};
use super::IdRenderer;
use rapier3d::glamx::{DVec3, Pose3, Vec3, Vec3A};
use rapier3d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier3d::parry::partitioning::{Bvh, BvhBuildStrategy};
use rapier3d::parry::query::Ray;
use rapier3d::parry::shape::SharedShape;
use rayon::prelude::*;
use std::cell::Cell as StdCell;

/// The CPU ray caster (stateless: every call builds its BVH, which costs
/// microseconds for a kitchen's few hundred parts).
#[derive(Clone, Copy, Debug, Default)]
pub struct CpuRenderer;

/// One part of one item, placed in the world.
struct Placed {
    id: u32,
    pose: Pose3,
    shape: SharedShape,
    /// How the part is cast.
    form: Form,
    /// The world-to-part rotation as rows (a ray is turned into the part's
    /// frame by one matrix product, cheaper than a quaternion's) ...
    rows: [Vec3A; 3],
    /// ... about the part's origin.
    origin: Vec3A,
}

/// How a part is cast: the primitives in closed form in the part's frame,
/// anything else (meshes) by parry.
#[derive(Clone, Copy, Debug)]
enum Form {
    /// A cylinder about the part's y axis, `(half height, radius)`. parry
    /// casts cylinders by GJK, whose hits near the rim land millimetres
    /// outside the shape (a cup's side seen through the counter it stands
    /// on).
    Cylinder(f32, f32),
    /// A box of these half extents.
    Cuboid(Vec3),
    /// A ball of this radius about the part's origin.
    Ball(f32),
    /// parry's own ray cast.
    Parry,
}

impl Placed {
    fn new(id: u32, pose: Pose3, shape: SharedShape) -> Placed {
        let form = if let Some(c) = shape.as_cylinder() {
            Form::Cylinder(c.half_height, c.radius)
        } else if let Some(c) = shape.as_cuboid() {
            Form::Cuboid(c.half_extents)
        } else if let Some(b) = shape.as_ball() {
            Form::Ball(b.radius)
        } else {
            Form::Parry
        };
        let m = rapier3d::glamx::Mat3::from_quat(pose.rotation);
        Placed {
            id,
            pose,
            shape,
            form,
            rows: [m.x_axis.into(), m.y_axis.into(), m.z_axis.into()],
            origin: pose.translation.into(),
        }
    }

    /// A point or direction in the part's frame.
    #[inline]
    fn local(&self, v: Vec3A) -> Vec3 {
        Vec3::new(
            self.rows[0].dot(v),
            self.rows[1].dot(v),
            self.rows[2].dot(v),
        )
    }
}

/// The box the BVH and the culls test a ray against first: the part's
/// box widened by a few micrometres (1e-5 of its distance from the world's
/// origin, plus 1e-5 m), far above the rounding of the closed forms, so a
/// ray that meets the part always meets its box and every path (BVH or
/// not) finds the same hits.
fn padded_box(shape: &SharedShape, pose: &Pose3) -> Aabb {
    let b = shape.compute_aabb(pose);
    let size = b.mins.abs().max(b.maxs.abs()).max_element();
    let pad = Vec3::splat(1e-5 * (1.0 + size));
    Aabb::new(b.mins - pad, b.maxs + pad)
}

/// A scene made ready for ray casting.
pub struct Prepared {
    bvh: Bvh,
    parts: Vec<Placed>,
    /// The parts' world boxes (the BVH's leaves).
    boxes: Vec<Aabb>,
}

/// The nearest hit found so far along one ray: `(distance, id, part)`,
/// an exact tie going to the lower id.
#[derive(Clone, Copy, Default)]
struct Best(Option<(f32, u32, usize)>);

impl Best {
    /// Take the hit at `t` of part `part` (item `id`) if it is nearer, or
    /// as near with a lower id.
    fn offer(&mut self, t: f32, id: u32, part: usize) {
        if self
            .0
            .is_none_or(|(bt, bid, _)| t < bt || (t == bt && id < bid))
        {
            self.0 = Some((t, id, part));
        }
    }

    /// How far a later part's hit may lie to count (ties included).
    fn limit(&self, max: f32) -> f32 {
        self.0.map_or(max, |b| b.0)
    }

    /// The hit, its depth from the distance (`near` and `per_m`).
    fn hit(self, near: f64, per_m: f64) -> Option<Hit> {
        self.0.map(|(toi, id, part)| Hit {
            id,
            depth: (near + toi as f64 * per_m) as f32,
            part,
            toi,
        })
    }
}

/// What a ray hits.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// The item's id (index + 1).
    pub id: u32,
    /// Depth along the optical axis, metres.
    pub depth: f32,
    /// Index of the part (into the prepared scene).
    part: usize,
    /// Distance along the unit ray from its start, metres.
    toi: f32,
}

impl Hit {
    /// Does this hit lie in front of `t` along the same ray (nearer, or as
    /// near with the lower id: the full render's tie rule)?
    fn before(&self, t: &Hit) -> bool {
        self.toi < t.toi || (self.toi == t.toi && self.id < t.id)
    }
}

/// The target-first casts of one question about a target in a window:
/// the target's parts alone, and how far the rest of the scene matters.
struct TargetCast {
    r: PixelRect,
    target: Prepared,
    /// Nothing beyond the target's farthest corner can cover it.
    reach: f64,
    rays: Rays,
    spans: Option<RowSpans>,
}

impl TargetCast {
    fn of(scene: &Scene, mask: &[bool], cam: &Camera, r: PixelRect) -> TargetCast {
        let target = Prepared::within_where(scene, cam, r, |id| marked(mask, id), f64::INFINITY);
        let reach = target.farthest_from(cam.pose.t) * (1.0 + 1e-4) + 1e-6;
        let spans = RowSpans::of(&target, cam);
        TargetCast {
            r,
            target,
            reach,
            rays: Rays::of(cam),
            spans,
        }
    }

    /// The items `keep` accepts, prepared for the rays that stop at the
    /// target.
    fn within(&self, scene: &Scene, cam: &Camera, keep: impl Fn(u32) -> bool) -> Prepared {
        Prepared::within_where(scene, cam, self.r, keep, self.reach)
    }

    /// The columns of row `v` whose rays can meet the target.
    fn span(&self, v: u32) -> (u32, u32) {
        let r = self.r;
        self.spans
            .as_ref()
            .map_or((r.x0, r.x1), |s| s.span(v, r.x0, r.x1))
    }

    /// `f(ray, per_m, hit)` for each pixel where the target shows, row by
    /// row, until `f` says stop (`Some`).
    fn each_hit<T>(&self, mut f: impl FnMut(&Ray, f64, &Hit) -> Option<T>) -> Option<T> {
        for v in self.r.y0..self.r.y1 {
            let (u0, u1) = self.span(v);
            for u in u0..u1 {
                let (ray, max, per_m) = self.rays.pixel(u, v);
                if let Some(t) = self.target.nearest(&ray, max, self.rays.near, per_m) {
                    if let Some(out) = f(&ray, per_m, &t) {
                        return Some(out);
                    }
                }
            }
        }
        None
    }
}

/// Is id `id` marked in `mask` (indexed by id)?
fn marked(mask: &[bool], id: u32) -> bool {
    mask.get(id as usize).copied().unwrap_or(false)
}

impl Prepared {
    /// Place every part of `scene` and build the BVH over their boxes.
    pub fn new(scene: &Scene) -> Prepared {
        let mut parts = Vec::new();
        for (k, it) in scene.items.iter().enumerate() {
            for p in &it.geometry.parts {
                let pose = it.pose.compose(&p.local).to_f32();
                parts.push(Placed::new(k as u32 + 1, pose, p.shape.clone()));
            }
        }
        let boxes: Vec<_> = parts
            .iter()
            .map(|p| padded_box(&p.shape, &p.pose))
            .collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
        Prepared { bvh, parts, boxes }
    }

    /// [`Prepared::new`] for the rays of `window` only: a part whose box
    /// lies wholly outside the pyramid of those rays (the camera's centre
    /// and the window's four edges) is left out, so that a small window of
    /// a kitchen casts its rays through a BVH of the dozen parts around
    /// the target instead of all of them. The test is conservative (a
    /// margin far above f32 rounding), so every ray of the window meets
    /// exactly the parts it would meet in the whole scene: the image is
    /// the same.
    pub fn within(scene: &Scene, cam: &Camera, window: PixelRect) -> Prepared {
        Prepared::within_where(scene, cam, window, |_| true, f64::INFINITY)
    }

    /// [`Prepared::within`] for the items whose id `keep` accepts (the
    /// target alone, or everything but the target), and only the parts
    /// whose boxes come within `reach` metres of the camera's centre (no
    /// ray stopped at that distance can meet the others).
    pub fn within_where(
        scene: &Scene,
        cam: &Camera,
        window: PixelRect,
        keep: impl Fn(u32) -> bool,
        reach: f64,
    ) -> Prepared {
        let eye = cam.pose.t;
        let planes = window_planes(cam, window);
        let mut parts = Vec::new();
        let mut boxes = Vec::new();
        for (k, it) in scene.items.iter().enumerate() {
            if !keep(k as u32 + 1) {
                continue;
            }
            for p in &it.geometry.parts {
                let pose = it.pose.compose(&p.local).to_f32();
                let b = padded_box(&p.shape, &pose);
                if !box_meets(&planes, eye, b.mins, b.maxs) || nearest(eye, b.mins, b.maxs) > reach
                {
                    continue;
                }
                boxes.push(b);
                parts.push(Placed::new(k as u32 + 1, pose, p.shape.clone()));
            }
        }
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
        Prepared { bvh, parts, boxes }
    }

    /// How far from `o` the farthest corner of any part's box lies (0 with
    /// no parts): no surface of the prepared scene is farther.
    fn farthest_from(&self, o: DVec3) -> f64 {
        self.boxes
            .iter()
            .map(|b| {
                let d = |lo: f32, hi: f32, c: f64| (lo as f64 - c).abs().max((hi as f64 - c).abs());
                DVec3::new(
                    d(b.mins.x, b.maxs.x, o.x),
                    d(b.mins.y, b.maxs.y, o.y),
                    d(b.mins.z, b.maxs.z, o.z),
                )
                .length()
            })
            .fold(0.0, f64::max)
    }

    /// The nearest hit of pixel `(u, v)` with depth in `[near, far]`; an
    /// exact tie between two parts goes to the lower id wherever the
    /// traversal meets both.
    pub fn cast(&self, rays: &Rays, u: u32, v: u32) -> Option<Hit> {
        let (ray, max, per_m) = rays.pixel(u, v);
        self.nearest(&ray, max, rays.near, per_m)
    }

    /// The nearest hit along `ray` within `max` (metres along it); `near`
    /// and `per_m` turn its distance into depth.
    fn nearest(&self, ray: &Ray, max: f32, near: f64, per_m: f64) -> Option<Hit> {
        if self.parts.len() <= DIRECT_PARTS {
            self.nearest_each(ray, max, near, per_m)
        } else {
            self.nearest_bvh(ray, max, near, per_m)
        }
    }

    /// [`Prepared::nearest`] trying every part in turn: the closed forms
    /// cost what a box test does, and every hit lies inside its padded
    /// box, so this finds what the BVH walk finds.
    fn nearest_each(&self, ray: &Ray, max: f32, near: f64, per_m: f64) -> Option<Hit> {
        let mut best = Best::default();
        for (k, p) in self.parts.iter().enumerate() {
            if let Some(t) = p.cast(ray, best.limit(max)) {
                best.offer(t, p.id, k);
            }
        }
        best.hit(near, per_m)
    }

    /// [`Prepared::nearest`] over the BVH, nearest boxes first.
    fn nearest_bvh(&self, ray: &Ray, max: f32, near: f64, per_m: f64) -> Option<Hit> {
        if self.parts.is_empty() {
            return None;
        }
        let best = StdCell::new(Best::default());
        self.bvh.cast_ray(ray, max, |leaf, so_far| {
            let p = self.parts.get(leaf as usize)?;
            let t = p.cast(ray, so_far)?;
            let mut b = best.get();
            b.offer(t, p.id, leaf as usize);
            best.set(b);
            Some(t)
        });
        best.get().hit(near, per_m)
    }

    /// The world normal at a hit, turned to face the camera.
    pub fn normal(&self, rays: &Rays, u: u32, v: u32, h: &Hit) -> Vec3 {
        let (ray, _, _) = rays.pixel(u, v);
        let p = &self.parts[h.part];
        let n = match p.form {
            Form::Cylinder(hh, r) => {
                let q = p.pose.inverse_transform_point(ray.point_at(h.toi));
                let local = if q.y.abs() >= hh * (1.0 - 1e-4) && q.x * q.x + q.z * q.z < r * r {
                    Vec3::new(0.0, q.y.signum(), 0.0)
                } else {
                    Vec3::new(q.x, 0.0, q.z).normalize_or_zero()
                };
                p.pose.transform_vector(local)
            }
            _ => p
                .shape
                .cast_ray_and_get_normal(&p.pose, &ray, h.toi + 1e-3, false)
                .map(|i| i.normal)
                .unwrap_or(-ray.dir),
        };
        if n.dot(ray.dir) > 0.0 {
            -n
        } else {
            n
        }
    }
}

/// The rays of one camera's pixels, with what every pixel shares worked
/// out once: the camera's axes turned into the world and scaled by the
/// focal length, so a pixel's direction is three multiply-adds (the
/// direction [`Camera::dir_cam`] gives, turned by the pose, up to
/// rounding) instead of a quaternion rotation and divisions per pixel.
pub struct Rays {
    /// World direction of one pixel step along the image's x ...
    ex: DVec3,
    /// ... and its y ...
    ey: DVec3,
    /// ... and of the optical axis (depth 1).
    ez: DVec3,
    cx: f64,
    cy: f64,
    eye: DVec3,
    near: f64,
    far: f64,
}

impl Rays {
    /// The rays of `cam`.
    pub fn of(cam: &Camera) -> Rays {
        let f = cam.focal();
        Rays {
            ex: cam.pose.q * DVec3::new(1.0 / f, 0.0, 0.0),
            ey: cam.pose.q * DVec3::new(0.0, 1.0 / f, 0.0),
            ez: cam.pose.q * DVec3::Z,
            cx: cam.width as f64 / 2.0,
            cy: cam.height as f64 / 2.0,
            eye: cam.pose.t,
            near: cam.near,
            far: cam.far,
        }
    }

    /// The ray of pixel `(u, v)`: a unit ray starting on the near plane,
    /// its length to the far plane, and metres of depth per metre along it.
    fn pixel(&self, u: u32, v: u32) -> (Ray, f32, f64) {
        let dw =
            self.ez + self.ex * (u as f64 + 0.5 - self.cx) + self.ey * (v as f64 + 0.5 - self.cy);
        let len = dw.length();
        let per_m = 1.0 / len;
        let start = self.eye + dw * self.near;
        let dir = dw * per_m;
        let ray = Ray::new(
            Vec3::new(start.x as f32, start.y as f32, start.z as f32),
            Vec3::new(dir.x as f32, dir.y as f32, dir.z as f32),
        );
        (ray, ((self.far - self.near) * len) as f32, per_m)
    }
}

/// Where in each row the rays can meet a prepared scene's parts at all.
///
/// A ray visits a part only if it crosses the part's box (the BVH tests
/// the box first), and the image of a box wholly in front of the camera is
/// the convex hull of its eight corners' images. So the pixels of row `v`
/// whose rays can meet the box lie between the leftmost and rightmost
/// points where the segments joining the corners' images cross the row's
/// centre line; the rest of the row is background without casting. The
/// stretch is widened by [`SPAN_MARGIN`] pixels, far above the rounding of
/// the f32 rays and boxes, so the image is the one every pixel's ray gives.
/// A scene of more than [`SPAN_BOXES`] parts is bounded by one box around
/// them all.
struct RowSpans {
    /// Image points `(x, y)` of the boxes' corners, eight per box.
    corners: Vec<[f64; 2]>,
}

/// How many pixels [`RowSpans`] widens each row's stretch by.
const SPAN_MARGIN: f64 = 0.25;

/// Up to how many parts [`RowSpans`] bounds each part's box on its own.
const SPAN_BOXES: usize = 2;

impl RowSpans {
    /// The spans of `prep` seen by `cam`, or `None` where a box corner lies
    /// on or behind the camera's plane (its image is not a bound then).
    fn of(prep: &Prepared, cam: &Camera) -> Option<RowSpans> {
        let merged;
        let boxes: &[Aabb] = if prep.boxes.len() <= SPAN_BOXES {
            &prep.boxes
        } else {
            let mut b = Aabb::new_invalid();
            for x in &prep.boxes {
                b.merge(x);
            }
            merged = [b];
            &merged
        };
        let to_cam = cam.pose.inverse();
        let f = cam.focal();
        let (cx, cy) = (cam.width as f64 / 2.0, cam.height as f64 / 2.0);
        let mut corners = Vec::with_capacity(8 * boxes.len());
        for b in boxes {
            for k in 0..8 {
                let c = DVec3::new(
                    if k & 1 == 0 { b.mins.x } else { b.maxs.x } as f64,
                    if k & 2 == 0 { b.mins.y } else { b.maxs.y } as f64,
                    if k & 4 == 0 { b.mins.z } else { b.maxs.z } as f64,
                );
                let p = to_cam.apply(c);
                if !p.is_finite() || p.z <= 1e-6 {
                    return None;
                }
                corners.push([f * p.x / p.z + cx, f * p.y / p.z + cy]);
            }
        }
        Some(RowSpans { corners })
    }

    /// The pixels `u0..u1` of row `v`, within `x0..x1`, whose rays can
    /// meet a box (empty when none can).
    fn span(&self, v: u32, x0: u32, x1: u32) -> (u32, u32) {
        self.span_with(v, x0, x1, SPAN_MARGIN)
    }

    /// [`RowSpans::span`] widened by `margin` pixels (tests narrow it to
    /// show that a too-tight stretch loses pixels).
    fn span_with(&self, v: u32, x0: u32, x1: u32, margin: f64) -> (u32, u32) {
        let y = v as f64 + 0.5;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for g in self.corners.chunks(8) {
            for i in 0..g.len() {
                let [xi, yi] = g[i];
                for &[xj, yj] in &g[i + 1..] {
                    if (yi - y) * (yj - y) > 0.0 {
                        continue;
                    }
                    let (a, b) = if yi == yj {
                        (xi.min(xj), xi.max(xj))
                    } else {
                        let x = xi + (y - yi) * (xj - xi) / (yj - yi);
                        (x, x)
                    };
                    lo = lo.min(a);
                    hi = hi.max(b);
                }
            }
        }
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return (x0, x0);
        }
        // Pixel u's ray goes through the image point u + 0.5.
        let u0 = (lo - margin - 0.5).ceil().max(x0 as f64).min(x1 as f64) as u32;
        let u1 = ((hi + margin - 0.5).floor() + 1.0)
            .max(u0 as f64)
            .min(x1 as f64) as u32;
        (u0, u1)
    }
}

/// Up to how many parts [`Prepared::nearest`] casts each in turn instead
/// of walking the BVH (whose set-up per ray costs more than a few closed
/// forms).
const DIRECT_PARTS: usize = 2;

/// The inward normals (world frame) of the four side planes of the
/// pyramid of `window`'s rays, each plane through the camera's centre and
/// one edge of the window (pixel edges, so every pixel centre's ray is
/// inside).
fn window_planes(cam: &Camera, w: PixelRect) -> [DVec3; 4] {
    let (x0, y0, x1, y1) = (w.x0 as f64, w.y0 as f64, w.x1 as f64, w.y1 as f64);
    let c = [
        cam.pose.q * cam.dir_cam(x0, y0),
        cam.pose.q * cam.dir_cam(x1, y0),
        cam.pose.q * cam.dir_cam(x1, y1),
        cam.pose.q * cam.dir_cam(x0, y1),
    ];
    let mid = cam.pose.q * cam.dir_cam((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let mut n = [DVec3::ZERO; 4];
    for i in 0..4 {
        let v = c[i].cross(c[(i + 1) % 4]);
        n[i] = if v.dot(mid) < 0.0 { -v } else { v };
    }
    n
}

/// The distance from `o` to the nearest point of the box `[lo, hi]`, less
/// a margin far above the f32 rounding of boxes and rays (so a part is
/// dropped only when no ray can reach it).
fn nearest(o: DVec3, lo: Vec3, hi: Vec3) -> f64 {
    let c = |v: f64, lo: f32, hi: f32| v.clamp(lo as f64, hi as f64);
    let p = DVec3::new(c(o.x, lo.x, hi.x), c(o.y, lo.y, hi.y), c(o.z, lo.z, hi.z));
    let d = (p - o).length();
    d - (1e-4 * d + 1e-6)
}

/// Does the box `[lo, hi]` reach inside every plane (through `o`, normals
/// `planes`)? Its corner furthest along each normal decides; the margin
/// (1e-4 of the distance, plus a micrometre) is far above the rounding of
/// the f32 rays and boxes, so a box is left out only when no ray of the
/// window can touch it.
fn box_meets(planes: &[DVec3; 4], o: DVec3, lo: Vec3, hi: Vec3) -> bool {
    planes.iter().all(|n| {
        let p = DVec3::new(
            if n.x >= 0.0 { hi.x } else { lo.x } as f64,
            if n.y >= 0.0 { hi.y } else { lo.y } as f64,
            if n.z >= 0.0 { hi.z } else { lo.z } as f64,
        );
        let d = p - o;
        n.dot(d) >= -(1e-4 * n.length() * d.length() + 1e-6)
    })
}

impl Placed {
    /// The first crossing of the part's surface along `ray` within `max`
    /// (from inside, the way out: rays are cast with `solid = false`).
    #[inline]
    fn cast(&self, ray: &Ray, max: f32) -> Option<f32> {
        let (ro, rd) = (Vec3A::from(ray.origin), Vec3A::from(ray.dir));
        match self.form {
            Form::Cylinder(h, r) => {
                cylinder_toi(self.local(ro - self.origin), self.local(rd), h, r, max)
            }
            Form::Cuboid(half) => {
                cuboid_toi(self.local(ro - self.origin), self.local(rd), half, max)
            }
            Form::Ball(r) => ball_toi((ro - self.origin).into(), ray.dir, r, max),
            Form::Parry => self.shape.cast_ray(&self.pose, ray, max, false),
        }
    }
}

/// The first `t` in `[0, max]` where `o + t d` crosses the surface of the
/// box `[-half, half]` (from inside, where it leaves).
pub fn cuboid_toi(o: Vec3, d: Vec3, half: Vec3, max: f32) -> Option<f32> {
    let (mut enter, mut exit) = (f32::NEG_INFINITY, f32::INFINITY);
    for k in 0..3 {
        let (ok, dk, hk) = (o[k], d[k], half[k]);
        if dk.abs() < 1e-12 {
            // Parallel to the slab: inside it or never in the box.
            if ok.abs() > hk {
                return None;
            }
            continue;
        }
        let inv = 1.0 / dk;
        let (a, b) = ((-hk - ok) * inv, (hk - ok) * inv);
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        enter = enter.max(lo);
        exit = exit.min(hi);
    }
    if exit < enter || exit < 0.0 {
        return None;
    }
    let t = if enter >= 0.0 { enter } else { exit };
    (t <= max).then_some(t)
}

/// The first `t` in `[0, max]` where `o + t d` (d of unit length) crosses
/// the sphere of radius `r` about the origin.
pub fn ball_toi(o: Vec3, d: Vec3, r: f32, max: f32) -> Option<f32> {
    // From the point of the line nearest the centre (no cancellation of
    // two large squares when the ball is small and far).
    let dd = d.dot(d);
    let tc = -o.dot(d) / dd;
    let e = o + d * tc;
    let disc = (r * r - e.dot(e)) / dd;
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    let t = if tc - s >= 0.0 { tc - s } else { tc + s };
    (t >= 0.0 && t <= max).then_some(t)
}

/// The first `t` in `[0, max]` where `o + t d` crosses the surface of the
/// cylinder about y with half height `h` and radius `r` (side or caps).
pub fn cylinder_toi(o: Vec3, d: Vec3, h: f32, r: f32, max: f32) -> Option<f32> {
    // Where the line runs between the caps' planes ...
    let (mut enter, mut exit);
    if d.y.abs() > 1e-12 {
        let inv = 1.0 / d.y;
        let (a, b) = ((-h - o.y) * inv, (h - o.y) * inv);
        (enter, exit) = if a <= b { (a, b) } else { (b, a) };
    } else if o.y.abs() > h {
        return None;
    } else {
        (enter, exit) = (f32::NEG_INFINITY, f32::INFINITY);
    }
    // ... and inside the side's infinite cylinder:
    // (ox + t dx)^2 + (oz + t dz)^2 <= r^2.
    let a = d.x * d.x + d.z * d.z;
    let c = o.x * o.x + o.z * o.z - r * r;
    if a > 1e-12 {
        let b = o.x * d.x + o.z * d.z;
        let disc = b * b - a * c;
        if disc < 0.0 {
            return None;
        }
        let s = disc.sqrt();
        let inv = 1.0 / a;
        enter = enter.max((-b - s) * inv);
        exit = exit.min((-b + s) * inv);
    } else if c > 0.0 {
        return None;
    }
    // The first crossing: the way in, or from inside the way out.
    if exit < enter || exit < 0.0 {
        return None;
    }
    let t = if enter >= 0.0 { enter } else { exit };
    (t <= max).then_some(t)
}

/// The rows of `window` (the whole image without one), clamped.
fn rect(cam: &Camera, window: Option<PixelRect>) -> PixelRect {
    let full = PixelRect {
        x0: 0,
        y0: 0,
        x1: cam.width,
        y1: cam.height,
    };
    match window {
        None => full,
        Some(w) => PixelRect {
            x0: w.x0.min(cam.width),
            y0: w.y0.min(cam.height),
            x1: w.x1.min(cam.width),
            y1: w.y1.min(cam.height),
        },
    }
}

/// Rows per rayon task: at least [`MIN_TASK_PIXELS`] pixels of the window,
/// so that a small window (an object's few hundred pixels) is cast on one
/// thread instead of paying for waking the others.
fn min_rows(r: PixelRect) -> usize {
    let w = (r.x1 - r.x0).max(1) as usize;
    MIN_TASK_PIXELS.div_ceil(w)
}

/// Is the window big enough to share out (two tasks' worth), and is there
/// a second thread to share it with? Otherwise the calling thread casts
/// alone: handing a job to rayon's pool and waiting for it costs more than
/// a few hundred rays when the cores are busy, and gains nothing from a
/// pool of one (`RAYON_NUM_THREADS=1`).
fn parallel(r: PixelRect) -> bool {
    ((r.x1 - r.x0) as usize) * ((r.y1 - r.y0) as usize) >= 2 * MIN_TASK_PIXELS
        && rayon::current_num_threads() > 1
        && !ALONE.get()
}

thread_local! {
    /// Set on a thread that is itself one of several working side by side
    /// (a `project_all/3,4` worker, see [`casting_alone`]).
    static ALONE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Run `f` with every ray it casts cast on this thread. Threads that each
/// run a projection already keep the cores busy; handing their rows to
/// rayon's pool as well makes them wait for each other's rows and keeps
/// the pool's threads spinning on the cores they need (`project_all/4`
/// on 2 cores: 1.5 times faster than one thread with the pool, 2 times
/// without it).
pub fn casting_alone<R>(f: impl FnOnce() -> R) -> R {
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            ALONE.set(self.0);
        }
    }
    let _restore = Restore(ALONE.replace(true));
    f()
}

/// `row` of every row of `r`, in order: shared out between threads when
/// the window is big enough ([`parallel`]).
fn by_rows<T: Send>(r: PixelRect, row: impl Fn(u32) -> T + Sync + Send) -> Vec<T> {
    if parallel(r) {
        (r.y0..r.y1)
            .into_par_iter()
            .with_min_len(min_rows(r))
            .map(row)
            .collect()
    } else {
        (r.y0..r.y1).map(row).collect()
    }
}

/// The smallest piece of work worth handing to another thread, pixels.
pub const MIN_TASK_PIXELS: usize = 2048;

impl CpuRenderer {
    /// Render the ids of an already prepared scene.
    pub fn render_prepared(
        &self,
        prep: &Prepared,
        cam: &Camera,
        window: Option<PixelRect>,
    ) -> IdImage {
        let mut img = IdImage::new(cam.width, cam.height);
        self.render_prepared_into(prep, cam, rect(cam, window), &mut img);
        img
    }

    /// Set every pixel of `window` of `img` (the camera's size) from the
    /// prepared scene.
    pub fn render_prepared_into(
        &self,
        prep: &Prepared,
        cam: &Camera,
        window: PixelRect,
        img: &mut IdImage,
    ) {
        let r = rect(cam, Some(window));
        if r.is_empty() || img.width != cam.width || img.height != cam.height {
            return;
        }
        let w = cam.width as usize;
        let (y0, y1) = (r.y0 as usize, r.y1 as usize);
        let rays = Rays::of(cam);
        let row = |k: usize, ids: &mut [u32], depth: &mut [f32]| {
            let v = (y0 + k) as u32;
            for u in r.x0..r.x1 {
                let (id, d) = match prep.cast(&rays, u, v) {
                    Some(h) => (h.id, h.depth),
                    None => (BACKGROUND, f32::INFINITY),
                };
                ids[u as usize] = id;
                depth[u as usize] = d;
            }
        };
        let (ids, depth) = (&mut img.ids[y0 * w..y1 * w], &mut img.depth[y0 * w..y1 * w]);
        if parallel(r) {
            ids.par_chunks_mut(w)
                .zip(depth.par_chunks_mut(w))
                .enumerate()
                .with_min_len(min_rows(r))
                .for_each(|(k, (ids, depth))| row(k, ids, depth));
        } else {
            for (k, (ids, depth)) in ids.chunks_mut(w).zip(depth.chunks_mut(w)).enumerate() {
                row(k, ids, depth);
            }
        }
    }

    /// CRAM's full render, cast only where it matters for one target: the
    /// target's bodies (the ids `mask` marks) alone first, and then, at
    /// each pixel where they show, the rest of the scene, stopped at the
    /// target's surface. A pixel shows the target in the full render
    /// exactly when nothing else lies nearer (ties to the lower id, as
    /// there), so the counts are those of the full render, at the price of
    /// the target's few parts everywhere and short rays through the rest
    /// where it shows (nothing behind the target is visited).
    pub fn target_pixels(
        &self,
        scene: &Scene,
        mask: &[bool],
        cam: &Camera,
        window: PixelRect,
    ) -> TargetPixels {
        let r = rect(cam, Some(window));
        let mut out = TargetPixels {
            seen: 0,
            covering: vec![false; scene.items.len() + 1],
        };
        if r.is_empty() {
            return out;
        }
        let cast = TargetCast::of(scene, mask, cam, r);
        let others = cast.within(scene, cam, |id| !marked(mask, id));
        let (target, rays) = (&cast.target, &cast.rays);
        // One row: how many pixels show the target, and the ids nearer
        // than it by more than the depth tolerance.
        let row = |v: u32| {
            let mut seen = 0;
            let mut covering: Vec<u32> = Vec::new();
            let (u0, u1) = cast.span(v);
            for u in u0..u1 {
                let (ray, max, per_m) = rays.pixel(u, v);
                let Some(t) = target.nearest(&ray, max, rays.near, per_m) else {
                    continue;
                };
                match others.nearest(&ray, t.toi, rays.near, per_m) {
                    Some(h) if h.before(&t) => {
                        if h.depth < t.depth - depth_tolerance(t.depth) && !covering.contains(&h.id)
                        {
                            covering.push(h.id);
                        }
                    }
                    _ => seen += 1,
                }
            }
            (seen, covering)
        };
        for (seen, covering) in by_rows(r, row) {
            out.seen += seen;
            for id in covering {
                out.covering[id as usize] = true;
            }
        }
        out
    }

    /// A picture for people: each item's colour, shaded by how squarely
    /// its surface faces the camera (a head light) plus a light from
    /// above; RGB bytes, row-major from the top-left; background light grey.
    pub fn render_color(&self, scene: &Scene, cam: &Camera) -> Vec<[u8; 3]> {
        self.render_color_rows(&Prepared::new(scene), scene, cam, 0, cam.height)
    }

    /// Rows `y0..y1` of [`CpuRenderer::render_color`]'s picture of an
    /// already prepared scene, so that a caller can render a big picture
    /// band by band (and stop between bands).
    pub fn render_color_rows(
        &self,
        prep: &Prepared,
        scene: &Scene,
        cam: &Camera,
        y0: u32,
        y1: u32,
    ) -> Vec<[u8; 3]> {
        let (y0, y1) = (y0.min(cam.height), y1.min(cam.height));
        let w = cam.width as usize;
        let mut px = vec![[0u8; 3]; w * (y1 - y0) as usize];
        let up = Vec3::new(0.3, 0.2, 1.0).normalize();
        let rays = Rays::of(cam);
        px.par_chunks_mut(w.max(1))
            .enumerate()
            .for_each(|(k, row)| {
                let v = y0 + k as u32;
                for (u, out) in row.iter_mut().enumerate() {
                    let u = u as u32;
                    *out = match prep.cast(&rays, u, v) {
                        None => [205, 215, 225],
                        Some(hit) if hit.id == BACKGROUND => [205, 215, 225],
                        Some(hit) => {
                            let n = prep.normal(&rays, u, v, &hit);
                            let (ray, _, _) = rays.pixel(u, v);
                            let head = (-n.dot(ray.dir)).clamp(0.0, 1.0) as f64;
                            let sky = n.dot(up).max(0.0) as f64;
                            let s = 0.25 + 0.5 * head + 0.25 * sky;
                            let c = scene.items[hit.id as usize - 1].color;
                            let b = |x: f64| (x * s * 255.0).round().clamp(0.0, 255.0) as u8;
                            [b(c[0]), b(c[1]), b(c[2])]
                        }
                    };
                }
            });
        px
    }
}

impl IdRenderer for CpuRenderer {
    fn render_ids(&mut self, scene: &Scene, cam: &Camera, window: Option<PixelRect>) -> IdImage {
        let prep = match window {
            Some(w) => Prepared::within(scene, cam, rect(cam, Some(w))),
            None => Prepared::new(scene),
        };
        self.render_prepared(&prep, cam, window)
    }

    fn render_into(&mut self, scene: &Scene, cam: &Camera, window: PixelRect, img: &mut IdImage) {
        let r = rect(cam, Some(window));
        if r.is_empty() {
            return;
        }
        let prep = Prepared::within(scene, cam, r);
        self.render_prepared_into(&prep, cam, r, img);
    }

    fn count_ids(&mut self, scene: &Scene, cam: &Camera, window: PixelRect) -> usize {
        let r = rect(cam, Some(window));
        if r.is_empty() {
            return 0;
        }
        let prep = Prepared::within(scene, cam, r);
        let rays = Rays::of(cam);
        let spans = RowSpans::of(&prep, cam);
        let row = |v: u32| {
            let (u0, u1) = spans
                .as_ref()
                .map_or((r.x0, r.x1), |s| s.span(v, r.x0, r.x1));
            (u0..u1)
                .filter(|&u| prep.cast(&rays, u, v).is_some())
                .count()
        };
        by_rows(r, row).into_iter().sum()
    }

    fn target_pixels(
        &mut self,
        scene: &Scene,
        mask: &[bool],
        cam: &Camera,
        window: PixelRect,
    ) -> Option<TargetPixels> {
        Some(CpuRenderer::target_pixels(self, scene, mask, cam, window))
    }

    /// The count of [`CpuRenderer::target_pixels`], stopped as soon as it
    /// is settled: the target's own pixels are cast first, so too few of
    /// them settle it without casting the rest of the scene at all, and
    /// then each of them either shows (settled once `need` do) or is
    /// covered (settled once too few are left to reach `need`). `None`
    /// when the window is big enough to share out between threads: there
    /// the whole count, cast in parallel, is the quicker way.
    fn target_reaches(
        &mut self,
        scene: &Scene,
        mask: &[bool],
        cam: &Camera,
        window: PixelRect,
        need: usize,
    ) -> Option<bool> {
        let r = rect(cam, Some(window));
        if parallel(r) {
            return None;
        }
        if need == 0 {
            return Some(true);
        }
        if r.is_empty() {
            return Some(false);
        }
        let cast = TargetCast::of(scene, mask, cam, r);
        let mut hits: Vec<(Ray, f64, Hit)> = Vec::new();
        cast.each_hit(|ray, per_m, t| {
            hits.push((*ray, per_m, *t));
            None::<()>
        });
        if hits.len() < need {
            return Some(false);
        }
        let others = cast.within(scene, cam, |id| !marked(mask, id));
        let (mut seen, mut left) = (0, hits.len());
        for (ray, per_m, t) in &hits {
            left -= 1;
            let covered = others
                .nearest(ray, t.toi, cast.rays.near, *per_m)
                .is_some_and(|h| h.before(t));
            if !covered {
                seen += 1;
                if seen >= need {
                    return Some(true);
                }
            } else if seen + left < need {
                return Some(false);
            }
        }
        Some(seen >= need)
    }

    /// Settled at the first pixel that says so: at each of the target's
    /// pixels the cover's own parts are cast first, and the rest of the
    /// scene only where they lie in front of the target by more than the
    /// depth tolerance (the pixel's nearest hit then decides, as in
    /// [`CpuRenderer::target_pixels`]). `None` when the window is big
    /// enough to share out between threads.
    fn target_covered_by(
        &mut self,
        scene: &Scene,
        mask: &[bool],
        cover: u32,
        cam: &Camera,
        window: PixelRect,
    ) -> Option<bool> {
        let r = rect(cam, Some(window));
        if parallel(r) {
            return None;
        }
        if r.is_empty() || marked(mask, cover) {
            return Some(false);
        }
        let cast = TargetCast::of(scene, mask, cam, r);
        let mine = cast.within(scene, cam, |id| id == cover);
        if mine.parts.is_empty() {
            return Some(false);
        }
        let others = cast.within(scene, cam, |id| !marked(mask, id));
        let near = cast.rays.near;
        let found = cast.each_hit(|ray, per_m, t| {
            // The cover's nearest hit; the pixel's nearest other hit is
            // the cover's exactly when nothing else is nearer.
            let x = mine.nearest(ray, t.toi, near, per_m)?;
            if !x.before(t) || x.depth >= t.depth - depth_tolerance(t.depth) {
                return None;
            }
            others
                .nearest(ray, x.toi, near, per_m)
                .is_some_and(|h| h.id == cover)
                .then_some(())
        });
        Some(found.is_some())
    }

    fn name(&self) -> &'static str {
        "cpu"
    }
}

/// For tests: the CPU ray caster with only `render_ids`, so the trait's
/// provided methods (`render_into`, `count_ids`, no `target_pixels`) are
/// what runs, as for a back end without its own.
#[cfg(test)]
pub(crate) struct RenderIdsOnly;

#[cfg(test)]
impl IdRenderer for RenderIdsOnly {
    fn render_ids(&mut self, s: &Scene, c: &Camera, w: Option<PixelRect>) -> IdImage {
        CpuRenderer.render_ids(s, c, w)
    }
    fn name(&self) -> &'static str {
        "render-ids-only"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::Pose;
    use crate::seeing::camera::looking_at;
    use crate::seeing::scene::RenderItem;
    use crate::world::shapes::{primitive_part, Geometry, ShapeSpec};
    use crate::world::BodyId;
    use std::sync::Arc;

    fn item(spec: ShapeSpec, at: DVec3, k: usize) -> RenderItem {
        let part = primitive_part(&spec, &Pose::IDENTITY).expect("a primitive");
        RenderItem {
            body: BodyId::Object(k),
            geometry: Arc::new(Geometry::new(vec![part])),
            pose: Pose::new(at, Default::default()),
            color: [0.5, 0.5, 0.5],
        }
    }

    /// A part of `spec` at `at`, turned by three random angles drawn from
    /// `f` (drawn, but not applied, when `plain`).
    fn turned_item(
        spec: ShapeSpec,
        at: DVec3,
        plain: bool,
        k: usize,
        f: &mut impl FnMut(f64, f64) -> f64,
    ) -> RenderItem {
        let part = primitive_part(&spec, &Pose::IDENTITY).expect("a primitive");
        let (a, b, c) = (f(-3.2, 3.2), f(-3.2, 3.2), f(-3.2, 3.2));
        let q = rapier3d::glamx::DQuat::from_euler(rapier3d::glamx::EulerRot::XYZ, a, b, c);
        RenderItem {
            body: BodyId::Object(k),
            geometry: Arc::new(Geometry::new(vec![part])),
            pose: Pose::new(at, if plain { Default::default() } else { q }),
            color: [0.5, 0.5, 0.5],
        }
    }

    fn cam(pose: Pose) -> Camera {
        Camera::cram(pose)
    }

    /// A camera at the origin looking along +x (image right is -y, down -z).
    fn along_x() -> Camera {
        cam(looking_at(DVec3::ZERO, DVec3::X))
    }

    #[test]
    fn a_box_covers_its_projected_rectangle() {
        // A 0.2 x 0.4 (y) x 0.3 (z) box whose front face is 2 m ahead.
        let s = Scene {
            items: vec![item(
                ShapeSpec::Box(0.2, 0.4, 0.3),
                DVec3::new(2.1, 0.0, 0.0),
                0,
            )],
        };
        let c = along_x();
        let img = CpuRenderer.render_ids(&s, &c, None);
        let f = c.focal();
        // The front face spans 0.4 x 0.3 m at depth 2 (the sides are not
        // seen from the axis).
        let expect = (0.4 * f / 2.0) * (0.3 * f / 2.0);
        let n = img.count(1) as f64;
        let border = 2.0 * (0.4 * f / 2.0 + 0.3 * f / 2.0) + 4.0;
        assert!((n - expect).abs() <= border, "{n} vs {expect}");
        // Its depth is the front face's.
        let d = img.depth[100 * 320 + 160];
        assert!((d - 2.0).abs() < 1e-4, "{d}");
        assert_eq!(img.id(0, 0), BACKGROUND);
    }

    #[test]
    fn a_window_equals_the_full_render_inside_it() {
        let s = Scene {
            items: vec![
                item(ShapeSpec::Box(0.2, 0.4, 0.3), DVec3::new(2.1, 0.1, 0.0), 0),
                item(ShapeSpec::Sphere(0.2), DVec3::new(1.5, -0.1, 0.1), 1),
                item(ShapeSpec::Cylinder(0.1, 0.5), DVec3::new(3.0, 0.3, -0.2), 2),
            ],
        };
        let c = along_x();
        let full = CpuRenderer.render_ids(&s, &c, None);
        let win = PixelRect {
            x0: 100,
            y0: 60,
            x1: 210,
            y1: 150,
        };
        let part = CpuRenderer.render_ids(&s, &c, Some(win));
        for v in 0..200 {
            for u in 0..320 {
                let k = v as usize * 320 + u as usize;
                if win.contains(u, v) {
                    assert_eq!(part.ids[k], full.ids[k]);
                    assert_eq!(part.depth[k], full.depth[k]);
                } else {
                    assert_eq!(part.ids[k], BACKGROUND);
                }
            }
        }
        assert!(full.count(2) > 0 && full.count(3) > 0);
    }

    /// Leaving out the parts outside a window's pyramid changes no pixel:
    /// random scenes of every primitive, seen through random windows
    /// (small ones, edge ones, the whole image), render to the same ids and
    /// the same depths, bit for bit, as from the whole scene.
    #[test]
    fn culling_to_the_window_changes_no_pixel() {
        let mut rng = envision_interpreter::library::system::Rng::seeded(11);
        let mut f = |lo: f64, hi: f64| lo + (hi - lo) * rng.float();
        for round in 0..12 {
            let items = (0..40)
                .map(|k| {
                    let spec = match k % 3 {
                        0 => ShapeSpec::Box(f(0.05, 0.6), f(0.05, 0.6), f(0.05, 0.6)),
                        1 => ShapeSpec::Sphere(f(0.03, 0.3)),
                        _ => ShapeSpec::Cylinder(f(0.02, 0.2), f(0.05, 0.6)),
                    };
                    item(spec, DVec3::new(f(0.3, 6.0), f(-2.5, 2.5), f(-1.5, 1.5)), k)
                })
                .collect();
            let s = Scene { items };
            let eye = DVec3::new(f(-0.5, 0.0), f(-0.3, 0.3), f(-0.3, 0.3));
            let c = cam(looking_at(eye, DVec3::new(3.0, f(-0.5, 0.5), f(-0.3, 0.3))));
            let whole = Prepared::new(&s);
            for _ in 0..6 {
                let x0 = f(0.0, c.width as f64 - 1.0) as u32;
                let y0 = f(0.0, c.height as f64 - 1.0) as u32;
                let win = if round == 0 {
                    PixelRect {
                        x0: 0,
                        y0: 0,
                        x1: c.width,
                        y1: c.height,
                    }
                } else {
                    PixelRect {
                        x0,
                        y0,
                        x1: (x0 + f(1.0, 80.0) as u32).min(c.width),
                        y1: (y0 + f(1.0, 60.0) as u32).min(c.height),
                    }
                };
                let mut a = IdImage::new(c.width, c.height);
                CpuRenderer.render_prepared_into(&whole, &c, win, &mut a);
                let mut b = IdImage::new(c.width, c.height);
                CpuRenderer.render_into(&s, &c, win, &mut b);
                assert_eq!(a.ids, b.ids, "round {round}, window {win:?}");
                let same = a
                    .depth
                    .iter()
                    .zip(&b.depth)
                    .all(|(x, y)| x.to_bits() == y.to_bits());
                assert!(same, "round {round}, window {win:?}");
                assert_eq!(
                    CpuRenderer.count_ids(&s, &c, win),
                    b.ids.iter().filter(|&&i| i != BACKGROUND).count()
                );
            }
        }
    }

    #[test]
    fn threads_give_identical_images() {
        let s = Scene {
            items: (0..12)
                .map(|k| {
                    let a = k as f64 * 0.5;
                    item(
                        ShapeSpec::Sphere(0.1 + 0.01 * k as f64),
                        DVec3::new(2.0 + a.cos(), a.sin(), 0.1 * a.cos()),
                        k,
                    )
                })
                .collect(),
        };
        let c = along_x();
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("a pool")
            .install(|| CpuRenderer.render_ids(&s, &c, None));
        let two = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .expect("a pool")
            .install(|| CpuRenderer.render_ids(&s, &c, None));
        assert_eq!(one, two);
        assert!(one.counts().len() >= 10);
    }

    #[test]
    fn the_near_plane_clips_and_the_inside_is_seen() {
        // A 1 m box around the camera: every ray starts inside it and sees
        // its far inside face, 0.5 m ahead on the axis.
        let s = Scene {
            items: vec![item(ShapeSpec::Box(1.0, 1.0, 1.0), DVec3::ZERO, 0)],
        };
        let c = along_x();
        let img = CpuRenderer.render_ids(&s, &c, None);
        assert_eq!(img.count(1), 320 * 200);
        assert!((img.depth[100 * 320 + 160] - 0.5).abs() < 1e-3);
        // Beyond far, or behind the camera: nothing.
        let far = Scene {
            items: vec![item(ShapeSpec::Sphere(0.5), DVec3::new(12.0, 0.0, 0.0), 0)],
        };
        assert_eq!(CpuRenderer.render_ids(&far, &c, None).count(1), 0);
        let behind = Scene {
            items: vec![item(ShapeSpec::Sphere(0.5), DVec3::new(-2.0, 0.0, 0.0), 0)],
        };
        assert_eq!(CpuRenderer.render_ids(&behind, &c, None).count(1), 0);
    }

    #[test]
    fn the_nearer_body_wins() {
        let s = Scene {
            items: vec![
                item(ShapeSpec::Box(0.1, 2.0, 2.0), DVec3::new(3.0, 0.0, 0.0), 0),
                item(ShapeSpec::Sphere(0.2), DVec3::new(2.0, 0.0, 0.0), 1),
            ],
        };
        let img = CpuRenderer.render_ids(&s, &along_x(), None);
        assert_eq!(img.id(160, 100), 2);
        assert_eq!(img.id(160, 60), 1);
    }

    #[test]
    fn colour_pictures_shade_the_item_colour() {
        let mut it = item(ShapeSpec::Sphere(0.3), DVec3::new(2.0, 0.0, 0.0), 0);
        it.color = [1.0, 0.0, 0.0];
        let s = Scene { items: vec![it] };
        let px = CpuRenderer.render_color(&s, &along_x());
        let centre = px[100 * 320 + 160];
        assert!(
            centre[0] > 150 && centre[1] == 0 && centre[2] == 0,
            "{centre:?}"
        );
        assert_eq!(px[0], [205, 215, 225]);
    }

    #[test]
    fn cylinders_are_cast_exactly() {
        // A ray passing 3 mm under the bottom misses; one 1 mm over the
        // bottom hits the side where it is.
        let (h, r) = (0.05f32, 0.04f32);
        let d = Vec3::new(1.0, -0.1469, 0.0).normalize();
        for (dy, hit) in [(-0.053f32, false), (-0.049, true)] {
            // o + t d reaches the side (x = -0.01744 at z = 0.036) at y = dy.
            let side = -(r * r - 0.036f32 * 0.036).sqrt();
            let o = Vec3::new(-0.7, dy - (side + 0.7) / d.x * d.y, 0.036);
            let t = cylinder_toi(o, d, h, r, 10.0);
            assert_eq!(t.is_some(), hit, "{dy}");
            if let Some(t) = t {
                let p = o + d * t;
                assert!((p.x * p.x + p.z * p.z).sqrt() - r < 1e-5 && p.y.abs() <= h);
            }
        }
        // From inside, the exit; from above, the top cap.
        let t = cylinder_toi(Vec3::ZERO, Vec3::X, h, r, 10.0).expect("a hit");
        assert!((t - r).abs() < 1e-6);
        let t = cylinder_toi(Vec3::new(0.0, 1.0, 0.0), -Vec3::Y, h, r, 10.0).expect("a hit");
        assert!((t - (1.0 - h)).abs() < 1e-6);
        assert!(cylinder_toi(Vec3::new(0.0, 1.0, 0.0), -Vec3::Y, h, r, 0.5).is_none());
    }

    /// The closed forms of boxes and balls find parry's hits (cylinders
    /// have their own test above), and trying every part in turn finds
    /// exactly what the BVH walk finds (same part, same distance to the
    /// bit), for scenes of every size: the padded boxes never turn a hit
    /// away.
    #[test]
    fn closed_forms_match_parry_and_the_bvh_walk() {
        let mut rng = envision_interpreter::library::system::Rng::seeded(31);
        let mut f = |lo: f64, hi: f64| lo + (hi - lo) * rng.float();
        let (mut hits, mut walks, mut close, mut odd) = (0usize, 0usize, 0usize, 0usize);
        for round in 0..40 {
            let n = 1 + round % 7;
            let items: Vec<RenderItem> = (0..n)
                .map(|k| {
                    let spec = match (round + k) % 3 {
                        0 => ShapeSpec::Box(f(0.02, 0.5), f(0.02, 0.5), f(0.02, 0.5)),
                        1 => ShapeSpec::Sphere(f(0.02, 0.3)),
                        _ => ShapeSpec::Cylinder(f(0.02, 0.2), f(0.02, 0.5)),
                    };
                    let mut at = DVec3::new(f(-1.0, 1.0), f(-1.0, 1.0), f(-1.0, 1.0));
                    if round % 4 == 0 {
                        at = (at * 10.0).round() / 10.0;
                    }
                    turned_item(spec, at, false, k, &mut f)
                })
                .collect();
            let prep = Prepared::new(&Scene { items });
            for _ in 0..400 {
                // From outside and from inside the parts, aimed near them.
                let o = Vec3::new(
                    f(-2.5, 2.5) as f32,
                    f(-2.5, 2.5) as f32,
                    f(-2.5, 2.5) as f32,
                );
                let aim = prep.parts[(f(0.0, n as f64) as usize).min(n - 1)].origin;
                let jitter = Vec3::new(
                    f(-0.3, 0.3) as f32,
                    f(-0.3, 0.3) as f32,
                    f(-0.3, 0.3) as f32,
                );
                let dir = (Vec3::from(aim) + jitter - o).normalize();
                let ray = Ray::new(o, dir);
                for p in &prep.parts {
                    if let Form::Cuboid(_) | Form::Ball(_) = p.form {
                        let ours = p.cast(&ray, 10.0);
                        let theirs = p.shape.cast_ray(&p.pose, &ray, 10.0, false);
                        // How far a point of the ray is from the surface.
                        let off = |t: f32| {
                            let q = p.local(Vec3A::from(ray.point_at(t)) - p.origin);
                            match p.form {
                                Form::Ball(r) => (q.length() - r).abs(),
                                Form::Cuboid(h) => (q.abs() - h).max_element().abs(),
                                _ => 0.0,
                            }
                        };
                        match (ours, theirs) {
                            (Some(a), Some(b)) => {
                                // A grazing ray's distance is ill-conditioned:
                                // both points on the surface is what counts.
                                assert!(off(a) < 2e-5, "round {round}: {a} {:?}", p.form);
                                assert!((a - b).abs() < 1e-2, "round {round}: {a} {b}");
                                hits += 1;
                                close += usize::from((a - b).abs() < 1e-4);
                            }
                            (None, None) => {}
                            (Some(a), None) => {
                                assert!(off(a) < 2e-5, "round {round}: {a} {:?}", p.form);
                                odd += 1;
                            }
                            (None, Some(_)) => odd += 1,
                        }
                    }
                }
                let each = prep.nearest_each(&ray, 10.0, 0.0, 1.0);
                let walk = prep.nearest_bvh(&ray, 10.0, 0.0, 1.0);
                let key = |h: Option<Hit>| h.map(|h| (h.id, h.part, h.toi.to_bits()));
                assert_eq!(key(each), key(walk), "round {round}");
                walks += usize::from(walk.is_some());
            }
        }
        assert!(hits > 2000 && walks > 3000, "{hits} {walks}");
        // Nearly all agree to 0.1 mm; the rest graze.
        assert!(
            close * 100 > hits * 99 && odd * 200 < hits,
            "{close} {odd} {hits}"
        );
    }

    /// Every pixel whose ray meets a part lies in its row's span, for one
    /// or two parts (each box bounded alone) and for many (one box around
    /// them), turned every way and seen from near and far; the spans leave
    /// out a good share of the windows; and a span narrowed by a pixel and
    /// a half loses pixels, so the check can fail.
    #[test]
    fn row_spans_hold_every_pixel_a_ray_meets() {
        let mut rng = envision_interpreter::library::system::Rng::seeded(23);
        let mut f = |lo: f64, hi: f64| lo + (hi - lo) * rng.float();
        let (mut cast, mut skipped, mut lost) = (0usize, 0usize, 0usize);
        for round in 0..60 {
            let n = [1, 2, 5][round % 3];
            let items = (0..n)
                .map(|k| {
                    let spec = match (round + k) % 3 {
                        0 => ShapeSpec::Box(f(0.02, 0.4), f(0.02, 0.4), f(0.02, 0.4)),
                        1 => ShapeSpec::Sphere(f(0.02, 0.2)),
                        _ => ShapeSpec::Cylinder(f(0.02, 0.15), f(0.02, 0.4)),
                    };
                    // Round positions too: faces on the rows' centre lines.
                    let mut at = DVec3::new(f(0.3, 3.0), f(-0.6, 0.6), f(-0.5, 0.5));
                    if round % 4 == 0 {
                        at = (at * 10.0).round() / 10.0;
                    }
                    turned_item(spec, at, round % 5 == 0, k, &mut f)
                })
                .collect();
            let s = Scene { items };
            let c = cam(looking_at(
                DVec3::new(f(-0.4, 0.2), f(-0.3, 0.3), f(-0.3, 0.3)),
                DVec3::new(1.5, f(-0.4, 0.4), f(-0.3, 0.3)),
            ));
            let whole = rect(&c, None);
            let prep = Prepared::new(&s);
            let Some(spans) = RowSpans::of(&prep, &c) else {
                continue;
            };
            let img = CpuRenderer.render_prepared(&prep, &c, None);
            for v in 0..c.height {
                let (u0, u1) = spans.span(v, whole.x0, whole.x1);
                let (n0, n1) = spans.span_with(v, whole.x0, whole.x1, -1.5);
                skipped += (c.width - (u1 - u0)) as usize;
                for u in 0..c.width {
                    if img.id(u, v) != BACKGROUND {
                        cast += 1;
                        assert!((u0..u1).contains(&u), "round {round}: ({u}, {v})");
                        lost += usize::from(!(n0..n1).contains(&u));
                    }
                }
            }
            assert_eq!(
                CpuRenderer.count_ids(&s, &c, whole),
                img.ids.iter().filter(|&&i| i != BACKGROUND).count(),
                "round {round}"
            );
        }
        assert!(cast > 10_000 && skipped > 10 * cast, "{cast} {skipped}");
        assert!(lost > 100, "{lost}");
    }

    #[test]
    fn counting_equals_rendering_and_counting() {
        let s = Scene {
            items: vec![
                item(ShapeSpec::Box(0.2, 0.4, 0.3), DVec3::new(2.1, 0.1, 0.0), 0),
                item(ShapeSpec::Cylinder(0.1, 0.5), DVec3::new(3.0, 0.3, -0.2), 1),
            ],
        };
        let c = along_x();
        let win = PixelRect {
            x0: 90,
            y0: 40,
            x1: 200,
            y1: 130,
        };
        let img = CpuRenderer.render_ids(&s, &c, Some(win));
        let n = img.ids.iter().filter(|&&i| i != BACKGROUND).count();
        assert!(n > 100);
        assert_eq!(CpuRenderer.count_ids(&s, &c, win), n);
    }

    #[test]
    fn provided_methods_agree_with_the_cpu_ones() {
        let s = Scene {
            items: vec![
                item(ShapeSpec::Sphere(0.3), DVec3::new(2.0, 0.2, 0.0), 0),
                item(
                    ShapeSpec::Cylinder(0.1, 0.5),
                    DVec3::new(3.0, -0.3, -0.2),
                    1,
                ),
            ],
        };
        let c = along_x();
        let win = PixelRect {
            x0: 30,
            y0: 10,
            x1: 250,
            y1: 170,
        };
        // Both start from the same stale image: the window is overwritten
        // everywhere, the rest kept.
        let mut stale = IdImage::new(320, 200);
        stale.ids.fill(7);
        let (mut a, mut b) = (stale.clone(), stale);
        CpuRenderer.render_into(&s, &c, win, &mut a);
        RenderIdsOnly.render_into(&s, &c, win, &mut b);
        assert_eq!(a, b);
        assert_eq!(a.id(0, 0), 7);
        assert_eq!(a.id(31, 11), BACKGROUND);
        assert_eq!(
            CpuRenderer.count_ids(&s, &c, win),
            RenderIdsOnly.count_ids(&s, &c, win)
        );
        assert!(RenderIdsOnly.count_ids(&s, &c, win) > 1000);
    }
}
