//! CRAM's three renders: visibility and occlusion of a target.
//!
//! For a target O (an object, a link, or a whole model, whose pixels are
//! the union of its bodies' ids):
//! - the **full render** of the world from the real camera gives O's
//!   visible pixels;
//! - the **solo render** of O alone, from the same position but turned to
//!   look straight at the centre of O's box, gives O's full pixel count;
//! - the visibility fraction is visible / full (0 when the full count is 0,
//!   e.g. when O lies beyond `far`), clamped to 1 (an object near the image
//!   border covers more pixels than on the axis);
//! - the **occluders** are the other bodies whose ids the full render
//!   shows where O's solo render from the real camera shows O, nearer than
//!   O by more than [`depth_tolerance`].
//!
//! Only the pixels of O's projected box matter, so every render is
//! restricted to that window. The full render is kept in a [`SeeingCache`]
//! keyed on every body's pose and geometry, the camera and the renderer: it
//! remembers which pixels it has rendered and renders only the missing
//! ones, so asking about ten objects of one world state costs at most one
//! full render, spread over the ten windows.

use super::camera::{looking_at, Camera};
use super::image::{IdImage, PixelRect, BACKGROUND};
use super::scene::Scene;
use super::IdRenderer;
use crate::world::{BodyId, Target, World};
use rapier3d::glamx::DVec3;
use std::sync::Arc;

/// How many (world state, camera) full renders an engine keeps.
pub const CACHE_ENTRIES: usize = 4;

/// What identifies a full render: the renderer, the camera's pose and
/// intrinsics, and each body with its pose and its geometry (by address;
/// the entry keeps the geometry alive, so an address is never reused while
/// it is cached).
#[derive(Clone, PartialEq, Debug)]
struct Key {
    renderer: &'static str,
    cam: [u64; 12],
    bodies: Vec<(BodyId, [u64; 7], usize)>,
}

fn bits(v: &[f64]) -> impl Iterator<Item = u64> + '_ {
    v.iter().map(|x| x.to_bits())
}

impl Key {
    fn of(scene: &Scene, cam: &Camera, renderer: &'static str) -> Key {
        let p = cam.pose;
        let mut c = [0u64; 12];
        let vals = [
            p.t.x,
            p.t.y,
            p.t.z,
            p.q.x,
            p.q.y,
            p.q.z,
            p.q.w,
            cam.width as f64,
            cam.height as f64,
            cam.vfov,
            cam.near,
            cam.far,
        ];
        for (slot, b) in c.iter_mut().zip(bits(&vals)) {
            *slot = b;
        }
        let bodies = scene
            .items
            .iter()
            .map(|it| {
                let q = it.pose;
                let mut b = [0u64; 7];
                let v = [q.t.x, q.t.y, q.t.z, q.q.x, q.q.y, q.q.z, q.q.w];
                for (slot, x) in b.iter_mut().zip(bits(&v)) {
                    *slot = x;
                }
                (it.body, b, Arc::as_ptr(&it.geometry) as usize)
            })
            .collect();
        Key {
            renderer,
            cam: c,
            bodies,
        }
    }
}

struct Entry {
    key: Key,
    /// Keeps the geometry of the key alive.
    _scene: Scene,
    image: IdImage,
    done: Vec<bool>,
}

/// Full renders per (world state, camera), most recently used last; one
/// per engine (`m.ext`).
#[derive(Default)]
pub struct SeeingCache {
    entries: Vec<Entry>,
    /// An image for solo renders, reused between calls.
    scratch: Option<IdImage>,
    /// Calls made to a renderer for full-scene pixels (for tests and
    /// benchmarks: a warm cache makes none).
    pub full_renders: usize,
    /// Questions answered by [`IdRenderer::target_pixels`] instead of a
    /// full render.
    pub target_casts: usize,
    /// The last target-first answers, most recently used last: asking
    /// about one object of one world state again costs no rays.
    asked: Vec<Asked>,
    /// The last settled questions of [`occludes`], most recent last.
    decided: Vec<Decided>,
}

/// One settled question "does item `cover` cover the target?".
struct Decided {
    key: Key,
    mask: Vec<bool>,
    win: PixelRect,
    cover: u32,
    answer: bool,
}

/// How many target-first answers an engine remembers.
pub const ASKED_ENTRIES: usize = 16;

/// One remembered target-first answer.
struct Asked {
    key: Key,
    mask: Vec<bool>,
    win: PixelRect,
    answer: TargetPixels,
}

/// What CRAM's full render says about one target inside its window.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetPixels {
    /// Pixels that show the target.
    pub seen: usize,
    /// Indexed by id: the items that show, at some pixel where the target
    /// alone would show, nearer than it by more than [`depth_tolerance`].
    pub covering: Vec<bool>,
}

impl SeeingCache {
    /// Forget every render.
    pub fn clear(&mut self) {
        self.entries.clear();
        self.asked.clear();
        self.decided.clear();
    }

    /// The `seen` count of a full render in the cache that holds `win`, or
    /// of a remembered answer about the same target, without rendering.
    fn remembered(
        &mut self,
        scene: &Scene,
        mask: &[bool],
        cam: &Camera,
        win: PixelRect,
        renderer: &'static str,
    ) -> Option<usize> {
        let key = Key::of(scene, cam, renderer);
        if self.complete(&key, cam, win) {
            let e = self.entries.iter().find(|e| e.key == key)?;
            return Some(count_in(&e.image, win, |i| mask[i as usize]));
        }
        let t = self
            .asked
            .iter()
            .find(|t| t.key == key && t.mask == mask && t.win == win)?;
        Some(t.answer.seen)
    }

    /// Is the cached full render of `scene` from `cam` (key `key`)
    /// complete inside `win`?
    fn complete(&self, key: &Key, cam: &Camera, win: PixelRect) -> bool {
        let Some(e) = self.entries.iter().find(|e| e.key == *key) else {
            return false;
        };
        let w = cam.width as usize;
        (win.y0..win.y1).all(|v| {
            let k = v as usize * w;
            e.done[k + win.x0 as usize..k + win.x1 as usize]
                .iter()
                .all(|&d| d)
        })
    }

    /// What the full render says about the target marked by `mask` inside
    /// `win`: from a cached full render when one holds the window, or a
    /// remembered answer about the same target, else cast target-first
    /// where the renderer can ([`IdRenderer::target_pixels`]), else from a
    /// full render of the window (then cached). `solo`, the target's
    /// bodies alone, is needed for the occluders on the full-render path
    /// (without it, `covering` is left empty there).
    fn target(
        &mut self,
        r: &mut dyn IdRenderer,
        scene: &Scene,
        mask: &[bool],
        cam: &Camera,
        win: PixelRect,
        solo: Option<&Scene>,
    ) -> TargetPixels {
        let key = Key::of(scene, cam, r.name());
        if !self.complete(&key, cam, win) {
            let asked = |t: &Asked| t.key == key && t.mask == mask && t.win == win;
            if let Some(i) = self.asked.iter().position(asked) {
                let t = self.asked.remove(i);
                let out = t.answer.clone();
                self.asked.push(t);
                return out;
            }
            if let Some(answer) = r.target_pixels(scene, mask, cam, win) {
                self.target_casts += 1;
                if self.asked.len() >= ASKED_ENTRIES {
                    self.asked.remove(0);
                }
                self.asked.push(Asked {
                    key,
                    mask: mask.to_vec(),
                    win,
                    answer: answer.clone(),
                });
                return answer;
            }
        }
        let mut img = match self.scratch.take() {
            Some(img) if img.width == cam.width && img.height == cam.height => img,
            _ => IdImage::new(cam.width, cam.height),
        };
        if let Some(solo) = solo {
            r.render_into(solo, cam, win, &mut img);
        }
        let full = self.full(r, scene, cam, win);
        let mut out = TargetPixels {
            seen: count_in(full, win, |i| mask[i as usize]),
            covering: vec![false; scene.items.len() + 1],
        };
        if solo.is_some() {
            let wd = cam.width as usize;
            for v in win.y0..win.y1 {
                for u in win.x0..win.x1 {
                    let k = v as usize * wd + u as usize;
                    let f = full.ids[k] as usize;
                    if img.ids[k] != BACKGROUND
                        && f != BACKGROUND as usize
                        && !mask[f]
                        && full.depth[k] < img.depth[k] - depth_tolerance(img.depth[k])
                    {
                        out.covering[f] = true;
                    }
                }
            }
        }
        self.scratch = Some(img);
        out
    }

    /// The full render of `scene` from `cam`, complete at least inside
    /// `win` (pixels outside the windows asked for so far hold nothing
    /// meaningful).
    pub fn full(
        &mut self,
        r: &mut dyn IdRenderer,
        scene: &Scene,
        cam: &Camera,
        win: PixelRect,
    ) -> &IdImage {
        let key = Key::of(scene, cam, r.name());
        match self.entries.iter().position(|e| e.key == key) {
            Some(i) => {
                let e = self.entries.remove(i);
                self.entries.push(e);
            }
            None => {
                let n = cam.width as usize * cam.height as usize;
                // The oldest entry's buffers are reused when the cache is
                // full (a fresh allocation of a whole image costs more in
                // page faults than a small window costs to cast).
                let e = if self.entries.len() >= CACHE_ENTRIES {
                    let mut e = self.entries.remove(0);
                    e.key = key;
                    e._scene = scene.clone();
                    if e.image.width == cam.width && e.image.height == cam.height {
                        e.done.fill(false);
                    } else {
                        e.image = IdImage::new(cam.width, cam.height);
                        e.done = vec![false; n];
                    }
                    e
                } else {
                    Entry {
                        key,
                        _scene: scene.clone(),
                        image: IdImage::new(cam.width, cam.height),
                        done: vec![false; n],
                    }
                };
                self.entries.push(e);
            }
        }
        let last = self.entries.len() - 1;
        let e = &mut self.entries[last];
        let w = cam.width as usize;
        // The box of the pixels of `win` not rendered yet.
        let mut miss: Option<PixelRect> = None;
        for v in win.y0..win.y1 {
            for u in win.x0..win.x1 {
                if !e.done[v as usize * w + u as usize] {
                    let m = miss.get_or_insert(PixelRect {
                        x0: u,
                        y0: v,
                        x1: u + 1,
                        y1: v + 1,
                    });
                    m.x0 = m.x0.min(u);
                    m.x1 = m.x1.max(u + 1);
                    m.y1 = v + 1;
                }
            }
        }
        if let Some(m) = miss {
            self.full_renders += 1;
            // Pixels of `m` already held are rendered again, to the same
            // values (same renderer, same scene, same camera).
            r.render_into(scene, cam, m, &mut e.image);
            for v in m.y0..m.y1 {
                let k = v as usize * w;
                e.done[k + m.x0 as usize..k + m.x1 as usize].fill(true);
            }
        }
        &e.image
    }
}

/// The whole image of `cam`.
pub fn whole(cam: &Camera) -> PixelRect {
    PixelRect {
        x0: 0,
        y0: 0,
        x1: cam.width,
        y1: cam.height,
    }
}

/// The pixels where `bodies` can appear in `cam`: their world boxes'
/// corners projected, a pixel of margin, clamped to the image; the whole
/// image when a box straddles the near plane; `None` when nothing of them
/// lies between the near and far planes or inside the image.
pub fn window_of(cam: &Camera, w: &World, bodies: &[BodyId]) -> Option<PixelRect> {
    let inv = cam.pose.inverse();
    let f = cam.focal();
    let (cx, cy) = (cam.width as f64 / 2.0, cam.height as f64 / 2.0);
    let (mut x0, mut y0, mut x1, mut y1) =
        (f64::INFINITY, f64::INFINITY, -f64::INFINITY, -f64::INFINITY);
    for &b in bodies {
        let bb = w.body_box(b);
        if bb.is_empty() {
            continue;
        }
        let corners: Vec<DVec3> = (0..8)
            .map(|i| {
                inv.apply(DVec3::new(
                    if i & 1 == 0 { bb.min.x } else { bb.max.x },
                    if i & 2 == 0 { bb.min.y } else { bb.max.y },
                    if i & 4 == 0 { bb.min.z } else { bb.max.z },
                ))
            })
            .collect();
        if corners.iter().all(|c| c.z < cam.near) || corners.iter().all(|c| c.z > cam.far) {
            continue;
        }
        if corners.iter().any(|c| c.z < cam.near) {
            return Some(whole(cam));
        }
        for c in corners {
            let (x, y) = (c.x / c.z * f + cx, c.y / c.z * f + cy);
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !(x0 <= x1 && y0 <= y1) {
        return None;
    }
    let clamp = |v: f64, hi: u32| v.max(0.0).min(hi as f64) as u32;
    let r = PixelRect {
        x0: clamp(x0.floor() - 1.0, cam.width),
        y0: clamp(y0.floor() - 1.0, cam.height),
        x1: clamp(x1.ceil() + 1.0, cam.width),
        y1: clamp(y1.ceil() + 1.0, cam.height),
    };
    (!r.is_empty()).then_some(r)
}

/// The full scene, and a mask of the ids that belong to `bodies`.
fn scene_and_mask(w: &World, bodies: &[BodyId]) -> (Scene, Vec<bool>) {
    let scene = Scene::of_world(w);
    let mut mask = vec![false; scene.items.len() + 1];
    for (k, it) in scene.items.iter().enumerate() {
        if bodies.contains(&it.body) {
            mask[k + 1] = true;
        }
    }
    (scene, mask)
}

/// How many non-background pixels `img` has inside `win`.
fn count_in(img: &IdImage, win: PixelRect, pred: impl Fn(u32) -> bool) -> usize {
    let w = img.width as usize;
    let mut n = 0;
    for v in win.y0..win.y1 {
        let row = &img.ids[v as usize * w..(v as usize + 1) * w];
        n += row[win.x0 as usize..win.x1 as usize]
            .iter()
            .filter(|&&i| pred(i))
            .count();
    }
    n
}

/// O's pixels in a render of O alone by a camera at `cam`'s position
/// turned to look at the centre of O's box.
pub fn solo_count(w: &World, cam: &Camera, t: Target, r: &mut dyn IdRenderer) -> usize {
    let bodies = w.target_bodies(t);
    let bb = w.target_box(t);
    if bb.is_empty() {
        return 0;
    }
    let turned = cam.at(looking_at(cam.pose.t, bb.center()));
    let Some(win) = window_of(&turned, w, &bodies) else {
        return 0;
    };
    let solo = Scene::of_bodies(w, &bodies);
    r.count_ids(&solo, &turned, win)
}

/// O's visible pixels in the full render from `cam`.
pub fn visible_count(
    w: &World,
    cam: &Camera,
    t: Target,
    r: &mut dyn IdRenderer,
    cache: &mut SeeingCache,
) -> usize {
    let bodies = w.target_bodies(t);
    let Some(win) = window_of(cam, w, &bodies) else {
        return 0;
    };
    let (scene, mask) = scene_and_mask(w, &bodies);
    cache.target(r, &scene, &mask, cam, win, None).seen
}

/// The visibility fraction of `t` seen by `cam`, in [0, 1].
pub fn visibility(
    w: &World,
    cam: &Camera,
    t: Target,
    r: &mut dyn IdRenderer,
    cache: &mut SeeingCache,
) -> f64 {
    let seen = visible_count(w, cam, t, r, cache);
    if seen == 0 {
        return 0.0;
    }
    let full = solo_count(w, cam, t, r);
    if full == 0 {
        return 0.0;
    }
    (seen as f64 / full as f64).min(1.0)
}

/// Is `visibility(w, cam, t) >= threshold`? The same answer, settled with
/// less work where the renderer can ([`IdRenderer::target_reaches`]): the
/// solo render first, which says how many of O's pixels the full render
/// must show, and then the full render's count only until it is settled.
/// A remembered full answer about the same target is used as it is; a
/// settled question is not remembered (it says less than a count).
pub fn visible(
    w: &World,
    cam: &Camera,
    t: Target,
    r: &mut dyn IdRenderer,
    cache: &mut SeeingCache,
    threshold: f64,
) -> bool {
    // What `visibility` gives when nothing shows: 0.
    let none = 0.0 >= threshold;
    let bodies = w.target_bodies(t);
    let Some(win) = window_of(cam, w, &bodies) else {
        return none;
    };
    let (scene, mask) = scene_and_mask(w, &bodies);
    // The fraction `visibility` gives (0 when nothing shows).
    let fraction = |seen: usize, full: usize| (seen as f64 / full as f64).min(1.0);
    let remembered = cache.remembered(&scene, &mask, cam, win, r.name());
    if remembered == Some(0) {
        return none;
    }
    let full = solo_count(w, cam, t, r);
    if full == 0 {
        // `visibility` is 0 whatever the full render shows.
        return none;
    }
    if let Some(seen) = remembered {
        return fraction(seen, full) >= threshold;
    }
    // The fewest pixels that make the fraction reach the threshold (the
    // fraction grows with the count); none reaches a threshold above 1.
    let reaches = |seen: usize| fraction(seen, full) >= threshold;
    let need = if none {
        Some(0)
    } else if !reaches(full) {
        None
    } else {
        let mut k = ((threshold * full as f64).ceil() as usize).clamp(1, full);
        while k > 1 && reaches(k - 1) {
            k -= 1;
        }
        while !reaches(k) {
            k += 1;
        }
        Some(k)
    };
    let Some(need) = need else {
        return false;
    };
    match r.target_reaches(&scene, &mask, cam, win, need) {
        Some(b) => b,
        None => fraction(cache.target(r, &scene, &mask, cam, win, None).seen, full) >= threshold,
    }
}

/// How much nearer than O's surface another body must be at a pixel to
/// cover it: 1 mm plus 0.1 % of the depth, so that a body O rests on (the
/// counter under a cup, whose faces meet O's at its rim) is not taken for
/// an occluder on single-precision ties.
pub fn depth_tolerance(d: f32) -> f32 {
    0.001 + 0.001 * d
}

/// The bodies (not of `t`) that cover pixels of `t`'s solo render from
/// `cam`, each once, in body order.
pub fn occluders(
    w: &World,
    cam: &Camera,
    t: Target,
    r: &mut dyn IdRenderer,
    cache: &mut SeeingCache,
) -> Vec<BodyId> {
    let bodies = w.target_bodies(t);
    let Some(win) = window_of(cam, w, &bodies) else {
        return Vec::new();
    };
    let (scene, mask) = scene_and_mask(w, &bodies);
    let solo = Scene::of_bodies(w, &bodies);
    let t = cache.target(r, &scene, &mask, cam, win, Some(&solo));
    bodies_hit(&scene, &t.covering)
}

/// Is `x` among [`occluders`]`(w, cam, t)`? The same answer, settled with
/// less work where the renderer can ([`IdRenderer::target_covered_by`]);
/// remembered answers (the whole list, or this question) are used first.
pub fn occludes(
    w: &World,
    cam: &Camera,
    t: Target,
    x: BodyId,
    r: &mut dyn IdRenderer,
    cache: &mut SeeingCache,
) -> bool {
    let bodies = w.target_bodies(t);
    let Some(win) = window_of(cam, w, &bodies) else {
        return false;
    };
    let (scene, mask) = scene_and_mask(w, &bodies);
    let Some(k) = scene.items.iter().position(|it| it.body == x) else {
        // No geometry: nothing it could cover.
        return false;
    };
    let cover = k as u32 + 1;
    let key = Key::of(&scene, cam, r.name());
    let same = |t: &Asked| t.key == key && t.mask == mask && t.win == win;
    if let Some(t) = cache.asked.iter().find(|t| same(t)) {
        return t
            .answer
            .covering
            .get(cover as usize)
            .copied()
            .unwrap_or(false);
    }
    let same = |d: &Decided| d.key == key && d.mask == mask && d.win == win && d.cover == cover;
    if let Some(d) = cache.decided.iter().find(|d| same(d)) {
        return d.answer;
    }
    let Some(answer) = r.target_covered_by(&scene, &mask, cover, cam, win) else {
        return occluders(w, cam, t, r, cache).contains(&x);
    };
    if cache.decided.len() >= ASKED_ENTRIES {
        cache.decided.remove(0);
    }
    cache.decided.push(Decided {
        key,
        mask,
        win,
        cover,
        answer,
    });
    answer
}

/// Every body with at least one pixel in the full render from `cam`, in
/// body order.
pub fn seen_bodies(
    w: &World,
    cam: &Camera,
    r: &mut dyn IdRenderer,
    cache: &mut SeeingCache,
) -> Vec<BodyId> {
    let scene = Scene::of_world(w);
    let img = cache.full(r, &scene, cam, whole(cam));
    let mut hit = vec![false; scene.items.len() + 1];
    for &i in &img.ids {
        hit[i as usize] = true;
    }
    bodies_hit(&scene, &hit)
}

/// The bodies whose ids are marked in `hit` (indexed by id), in body order.
fn bodies_hit(scene: &Scene, hit: &[bool]) -> Vec<BodyId> {
    let mut out: Vec<BodyId> = (1..hit.len())
        .filter(|&i| hit[i])
        .filter_map(|i| scene.body_of(i as u32))
        .collect();
    out.sort();
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::Pose;
    use crate::seeing::raycast::{CpuRenderer, RenderIdsOnly};
    use crate::world::objects::Object;
    use crate::world::shapes::{primitive_part, Geometry, ShapeSpec};
    use envision_interpreter::Atom;

    fn obj(name: &str, spec: ShapeSpec, at: [f64; 3]) -> Object {
        let part = primitive_part(&spec, &Pose::IDENTITY).expect("a primitive");
        Object::new(
            Atom::new(name),
            Atom::new("thing"),
            Arc::new(Geometry::new(vec![part])),
            Pose::from_xyz(at[0], at[1], at[2]),
        )
    }

    fn cam_at(eye: [f64; 3], at: [f64; 3]) -> Camera {
        Camera::cram(looking_at(DVec3::from_array(eye), DVec3::from_array(at)))
    }

    fn world(objs: Vec<Object>) -> World {
        World::from_parts(objs, Vec::new())
    }

    #[test]
    fn a_free_object_is_fully_visible_and_a_hidden_one_is_not() {
        let w = world(vec![
            obj("cup", ShapeSpec::Cylinder(0.04, 0.1), [2.0, 0.0, 0.0]),
            obj("wall", ShapeSpec::Box(0.05, 0.5, 0.5), [1.0, 0.0, 0.0]),
            obj("ball", ShapeSpec::Sphere(0.05), [2.0, 1.0, 0.0]),
        ]);
        let c = cam_at([0.0; 3], [1.0, 0.0, 0.0]);
        let mut cache = SeeingCache::default();
        let r = &mut CpuRenderer;
        assert_eq!(visibility(&w, &c, Target::Object(0), r, &mut cache), 0.0);
        assert_eq!(
            occluders(&w, &c, Target::Object(0), r, &mut cache),
            vec![BodyId::Object(1)]
        );
        let f = visibility(&w, &c, Target::Object(2), r, &mut cache);
        assert!(f > 0.97, "{f}");
        assert!(occluders(&w, &c, Target::Object(2), r, &mut cache).is_empty());
    }

    #[test]
    fn half_out_of_the_image_counts_only_the_half_inside() {
        // The right image border is the plane through the camera at the
        // horizontal half angle; a ball centred on it is half in view. The
        // same camera with an image twice as wide sees all of it: its
        // columns left of the narrow image's border are exactly the
        // narrow image's visible pixels.
        let c = cam_at([0.0; 3], [1.0, 0.0, 0.0]);
        let half = (160.0 / c.focal()).atan();
        let at = [3.0 * half.cos(), -3.0 * half.sin(), 0.0];
        let w = world(vec![obj("ball", ShapeSpec::Sphere(0.2), at)]);
        let mut cache = SeeingCache::default();
        let vis = visible_count(&w, &c, Target::Object(0), &mut CpuRenderer, &mut cache);
        let wide = Camera { width: 640, ..c };
        let img = CpuRenderer.render_ids(&Scene::of_world(&w), &wide, None);
        let left = (0..200u32)
            .flat_map(|v| (0..480u32).map(move |u| (u, v)))
            .filter(|&(u, v)| img.id(u, v) == 1)
            .count();
        assert_eq!(vis, left);
        let total = img.count(1);
        assert!((total as f64 - 2.0 * vis as f64).abs() < 0.1 * total as f64);
        // The fraction counts the half outside against it (the solo
        // render on the axis covers fewer pixels than the stretched
        // picture at the border, so it is more than a half).
        let f = visibility(&w, &c, Target::Object(0), &mut CpuRenderer, &mut cache);
        assert!(f > 0.4 && f < 0.99, "{f}");
    }

    #[test]
    fn behind_or_beyond_far_is_invisible() {
        let w = world(vec![
            obj("a", ShapeSpec::Sphere(0.1), [-2.0, 0.0, 0.0]),
            obj("b", ShapeSpec::Sphere(0.3), [11.0, 0.0, 0.0]),
        ]);
        let c = cam_at([0.0; 3], [1.0, 0.0, 0.0]);
        let mut cache = SeeingCache::default();
        for k in 0..2 {
            let f = visibility(&w, &c, Target::Object(k), &mut CpuRenderer, &mut cache);
            assert_eq!(f, 0.0);
        }
        assert!(window_of(&c, &w, &[BodyId::Object(0)]).is_none());
    }

    #[test]
    fn one_full_render_serves_many_queries() {
        let objs: Vec<Object> = (0..10)
            .map(|k| {
                let y = -0.9 + 0.2 * k as f64;
                obj(&format!("o{k}"), ShapeSpec::Sphere(0.05), [2.0, y, 0.0])
            })
            .collect();
        let w = world(objs);
        let c = cam_at([0.0; 3], [1.0, 0.0, 0.0]);
        let mut cache = SeeingCache::default();
        let seen = seen_bodies(&w, &c, &mut CpuRenderer, &mut cache);
        assert_eq!(seen.len(), 10);
        assert_eq!(cache.full_renders, 1);
        let fresh: Vec<f64> = (0..10)
            .map(|k| {
                let mut c2 = SeeingCache::default();
                visibility(&w, &c, Target::Object(k), &mut CpuRenderer, &mut c2)
            })
            .collect();
        for (k, f0) in fresh.iter().enumerate() {
            let f = visibility(&w, &c, Target::Object(k), &mut CpuRenderer, &mut cache);
            assert_eq!(f, *f0);
            assert!(f > 0.9, "{f}");
        }
        assert_eq!(cache.full_renders, 1);
        // Another world state is another render.
        let mut w2 = w.clone();
        w2.object_mut(0).pose = Pose::from_xyz(2.0, -0.9, 0.5);
        // (cast target-first on the CPU, so no full render).
        visibility(&w2, &c, Target::Object(3), &mut CpuRenderer, &mut cache);
        assert_eq!((cache.full_renders, cache.target_casts), (1, 1));
        // A renderer without a target-first way renders the window.
        visibility(&w2, &c, Target::Object(3), &mut RenderIdsOnly, &mut cache);
        assert_eq!(cache.full_renders, 2);
    }

    #[test]
    fn target_first_casting_gives_the_full_renders_counts() {
        let mut st = envision_interpreter::library::system::Rng::seeded(7);
        let mut compared = (0, 0);
        for case in 0..40 {
            let n = 3 + case % 6;
            let objs: Vec<Object> = (0..n)
                .map(|k| {
                    let mut r = || st.float();
                    let at = [1.0 + 2.0 * r(), -0.6 + 1.2 * r(), -0.4 + 0.8 * r()];
                    let spec = match k % 3 {
                        0 => ShapeSpec::Box(0.05 + 0.3 * r(), 0.05 + 0.3 * r(), 0.05 + 0.3 * r()),
                        1 => ShapeSpec::Sphere(0.03 + 0.15 * r()),
                        _ => ShapeSpec::Cylinder(0.03 + 0.1 * r(), 0.05 + 0.3 * r()),
                    };
                    // Round coordinates too: faces that meet exactly.
                    let at = if case % 4 == 0 {
                        at.map(|x| (x * 10.0).round() / 10.0)
                    } else {
                        at
                    };
                    obj(&format!("o{k}"), spec, at)
                })
                .collect();
            let w = world(objs);
            let c = cam_at([0.0; 3], [1.0, 0.0, 0.0]);
            for k in 0..n {
                let t = Target::Object(k);
                let mut a = SeeingCache::default();
                let mut b = SeeingCache::default();
                let fast = visible_count(&w, &c, t, &mut CpuRenderer, &mut a);
                let full = visible_count(&w, &c, t, &mut RenderIdsOnly, &mut b);
                assert_eq!(fast, full, "case {case} object {k}");
                let fast = occluders(&w, &c, t, &mut CpuRenderer, &mut a);
                let full = occluders(&w, &c, t, &mut RenderIdsOnly, &mut b);
                assert_eq!(fast, full, "case {case} object {k}");
                assert_eq!(a.full_renders, 0);
                compared.0 += 1;
                if !fast.is_empty() {
                    compared.1 += 1;
                }
            }
        }
        // The scenes do hide things: the occluder lists are not all empty.
        assert!(compared.1 > 10, "{compared:?}");
    }

    /// `n` boxes, balls and cylinders scattered 1.5 to 3.5 m ahead of the
    /// origin, close enough to hide each other in part; at coordinates
    /// rounded to 0.1 m with `round` (faces that meet exactly).
    fn scattered(
        st: &mut envision_interpreter::library::system::Rng,
        n: usize,
        round: bool,
    ) -> World {
        let objs: Vec<Object> = (0..n)
            .map(|k| {
                let mut r = || st.float();
                let at = [1.5 + 2.0 * r(), -0.4 + 0.8 * r(), -0.3 + 0.6 * r()];
                let at = if round {
                    at.map(|x| (x * 10.0).round() / 10.0)
                } else {
                    at
                };
                let spec = match k % 3 {
                    0 => ShapeSpec::Box(0.05 + 0.2 * r(), 0.05 + 0.2 * r(), 0.05 + 0.2 * r()),
                    1 => ShapeSpec::Sphere(0.05 + 0.15 * r()),
                    _ => ShapeSpec::Cylinder(0.03 + 0.1 * r(), 0.05 + 0.3 * r()),
                };
                obj(&format!("o{k}"), spec, at)
            })
            .collect();
        world(objs)
    }

    #[test]
    fn visible_settles_what_visibility_says() {
        // Random scenes in which things hide each other in part, seen from
        // several places; every threshold, the fraction itself and its
        // neighbours included, gets the answer of `visibility >= threshold`
        // on the settling path, the counting path and from the cache.
        let mut st = envision_interpreter::library::system::Rng::seeded(11);
        let (mut asked, mut yes, mut partial, mut settled) = (0, 0, 0, 0);
        for case in 0..30 {
            let n = 3 + case % 5;
            let w = scattered(&mut st, n, case % 3 == 1);
            let eye = [0.0, -0.4 + 0.8 * st.float(), -0.2 + 0.4 * st.float()];
            let c = cam_at(eye, [2.5, 0.0, 0.0]);
            for k in 0..n {
                let t = Target::Object(k);
                let f = visibility(&w, &c, t, &mut CpuRenderer, &mut SeeingCache::default());
                if f > 0.0 && f < 1.0 {
                    partial += 1;
                }
                let mut ths = vec![-0.5, 0.0, 0.3, 0.5, 0.9, 0.95, 1.0, 1.5, f64::NAN];
                ths.extend([f, f.next_up(), f.next_down()]);
                for th in ths {
                    let want = f >= th;
                    let mut fresh = SeeingCache::default();
                    let got = visible(&w, &c, t, &mut CpuRenderer, &mut fresh, th);
                    assert_eq!(got, want, "case {case} object {k} threshold {th} ({f})");
                    // (A window big enough to share out between threads is
                    // counted whole instead.)
                    settled += usize::from(fresh.target_casts + fresh.full_renders == 0);
                    let mut counting = SeeingCache::default();
                    let got = visible(&w, &c, t, &mut RenderIdsOnly, &mut counting, th);
                    assert_eq!(got, want, "counting: case {case} object {k} threshold {th}");
                    let mut warm = SeeingCache::default();
                    visibility(&w, &c, t, &mut CpuRenderer, &mut warm);
                    let casts = warm.target_casts;
                    let got = visible(&w, &c, t, &mut CpuRenderer, &mut warm, th);
                    assert_eq!(got, want, "cached: case {case} object {k} threshold {th}");
                    assert_eq!(warm.target_casts, casts, "the remembered count is used");
                    asked += 1;
                    yes += usize::from(want);
                }
            }
        }
        // Both answers, and fractions strictly between 0 and 1, occur.
        assert!(
            partial > 10 && yes > asked / 4 && yes < 3 * asked / 4,
            "{partial} {yes} {asked}"
        );
        assert!(
            settled > asked / 2,
            "{settled} of {asked} settled without the count"
        );
    }

    #[test]
    fn occludes_settles_what_occluders_says() {
        // Every pair of objects of random scenes that hide each other in
        // part: the settling path, the counting path (a renderer without
        // one) and the answers remembered (the whole list, or the pair)
        // all agree with the occluder list.
        let mut st = envision_interpreter::library::system::Rng::seeded(23);
        let (mut pairs, mut covers, mut settled) = (0, 0, 0);
        for case in 0..30 {
            let n = 3 + case % 5;
            let w = scattered(&mut st, n, case % 3 == 0);
            let c = cam_at([0.0, 0.0, 0.1], [2.5, 0.0, 0.0]);
            for k in 0..n {
                let t = Target::Object(k);
                let list = occluders(&w, &c, t, &mut CpuRenderer, &mut SeeingCache::default());
                let mut warm = SeeingCache::default();
                occluders(&w, &c, t, &mut CpuRenderer, &mut warm);
                let mut pair = SeeingCache::default();
                for j in 0..n {
                    let x = BodyId::Object(j);
                    let want = list.contains(&x);
                    let mut fresh = SeeingCache::default();
                    let got = occludes(&w, &c, t, x, &mut CpuRenderer, &mut fresh);
                    assert_eq!(got, want, "case {case}: does {j} cover {k}?");
                    settled += usize::from(fresh.target_casts + fresh.full_renders == 0);
                    let got = occludes(
                        &w,
                        &c,
                        t,
                        x,
                        &mut RenderIdsOnly,
                        &mut SeeingCache::default(),
                    );
                    assert_eq!(got, want, "counting: case {case}: does {j} cover {k}?");
                    let casts = warm.target_casts;
                    assert_eq!(occludes(&w, &c, t, x, &mut CpuRenderer, &mut warm), want);
                    assert_eq!(warm.target_casts, casts, "the remembered list is used");
                    // Asked twice: the second time from the settled answer.
                    occludes(&w, &c, t, x, &mut CpuRenderer, &mut pair);
                    assert_eq!(occludes(&w, &c, t, x, &mut CpuRenderer, &mut pair), want);
                    pairs += 1;
                    covers += usize::from(want);
                }
            }
        }
        assert!(covers > 10 && covers < pairs / 2, "{covers} of {pairs}");
        assert!(
            settled > pairs / 2,
            "{settled} of {pairs} settled without the count"
        );
    }

    #[test]
    fn the_cache_fills_windows_with_the_full_render() {
        let w = world(vec![
            obj("a", ShapeSpec::Sphere(0.3), [2.0, 0.3, 0.0]),
            obj("b", ShapeSpec::Box(0.2, 0.8, 0.4), [2.5, -0.2, 0.1]),
            obj("c", ShapeSpec::Cylinder(0.1, 0.6), [1.5, 0.0, -0.2]),
        ]);
        let c = cam_at([0.0; 3], [1.0, 0.0, 0.0]);
        let scene = Scene::of_world(&w);
        let full = CpuRenderer.render_ids(&scene, &c, None);
        let mut cache = SeeingCache::default();
        let wins = [
            PixelRect {
                x0: 10,
                y0: 20,
                x1: 150,
                y1: 90,
            },
            PixelRect {
                x0: 100,
                y0: 50,
                x1: 300,
                y1: 180,
            },
            PixelRect {
                x0: 120,
                y0: 60,
                x1: 140,
                y1: 70,
            },
        ];
        for (k, win) in wins.iter().enumerate() {
            let img = cache.full(&mut CpuRenderer, &scene, &c, *win).clone();
            for v in 0..200 {
                for u in 0..320 {
                    let i = v as usize * 320 + u as usize;
                    if wins[..=k].iter().any(|r| r.contains(u, v)) {
                        assert_eq!(img.ids[i], full.ids[i], "{u},{v}");
                        assert_eq!(img.depth[i], full.depth[i]);
                    } else {
                        assert_eq!(img.ids[i], BACKGROUND);
                    }
                }
            }
        }
        // The third window lies inside the second: no render for it.
        assert_eq!(cache.full_renders, 2);
    }
}
