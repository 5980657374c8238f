//! The GPU rasteriser and a CPU ray cast see the same pixels.
//!
//! The scene is the KB's kitchen (kb/kitchen.pl: the kitchen and the PR2 as
//! URDF models of boxes and cylinders, a cup and a plate) with a ball, a
//! tilted box and can, an STL tetrahedron and a torus trimesh added. Four
//! cameras look at it: the PR2's view of the counter, one with the cup cut
//! by the image's edge, one whose near plane cuts a box open, and an
//! overview. Each GPU render is compared with the CPU ray caster
//! (`CpuRenderer`) and with a brute-force reference: a
//! ray through every pixel centre cast by parry at every part of every body
//! (one thread, no acceleration beyond a box test; small and obviously
//! right), nearest hit at depth in `[near, far]` wins, ties to the lower id.
//!
//! The bound, per id: `|gpu - cpu| <= border / 10 + 3` pixels, where
//! `border` is the number of the id's pixels with a 4-neighbour of another
//! id (the larger of the two images' figures). Both renderers sample the
//! same pixel centres, so only a pixel whose centre lies within a hair of
//! an edge can differ: a tessellated round shape stands off the exact one
//! by at most its sagitta, 0.25 mm (under 0.2 pixel at 0.3 m, 0.05 at
//! 1 m), vertices are f32, the rasteriser snaps to 1/256 pixel, and where
//! two bodies touch (the cup on the counter, links in their joints) the
//! winner at a shared edge depends on rounding. A border pixel's centre is
//! within 0.1 pixel of its edge about a tenth of the time, hence the tenth;
//! the `+ 3` covers single pixels of ids seen as a few pixels. Measured
//! here (lavapipe and llvmpipe GL): at most 2 pixels per id, and 1 to 6
//! of the 64,000 pixels with different ids per image. Depths of pixels
//! both give the same id agree within 1 mm for 99% of them (a grazing ray
//! at a curved silhouette may differ more; measured p99 0.1 mm, max 5 mm).
//!
//! With no GPU adapter at all (no driver installed) the test says
//! "skipped" and passes.

mod common;

use envision_builtins::embed::{engine, holds};
use envision_builtins::pose::Pose;
use envision_builtins::seeing::camera::{looking_at, Camera};
use envision_builtins::seeing::gpu::GpuRenderer;
use envision_builtins::seeing::image::{IdImage, PixelRect, BACKGROUND};
use envision_builtins::seeing::raycast::CpuRenderer;
use envision_builtins::seeing::scene::{RenderItem, Scene};
use envision_builtins::seeing::IdRenderer;
use envision_builtins::world::shapes::{Geometry, Part};
use envision_builtins::world::snapshots::WorldState;
use envision_builtins::world::BodyId;
use rapier3d::glamx::{DVec3, Vec3};
use rapier3d::parry::query::Ray;
use rapier3d::parry::shape::{SharedShape, TypedShape};
use std::path::PathBuf;
use std::sync::Arc;

fn gpu() -> Option<GpuRenderer> {
    common::gpu(file!())
}

/// The brute-force reference renderer.
struct Reference;

impl IdRenderer for Reference {
    fn render_ids(&mut self, scene: &Scene, cam: &Camera, window: Option<PixelRect>) -> IdImage {
        let mut img = IdImage::new(cam.width, cam.height);
        // Every part at its world pose, with its world box.
        let parts: Vec<(u32, &SharedShape, Pose, [DVec3; 2])> = scene
            .items
            .iter()
            .enumerate()
            .flat_map(|(k, item)| {
                item.geometry.parts.iter().map(move |p| {
                    let pose = item.pose.compose(&p.local);
                    let b = envision_builtins::world::shapes::part_box(p, &item.pose);
                    (k as u32 + 1, &p.shape, pose, [b.min, b.max])
                })
            })
            .collect();
        for v in 0..cam.height {
            for u in 0..cam.width {
                if window.is_some_and(|w| !w.contains(u, v)) {
                    continue;
                }
                // A step of 1 along `d` is 1 m of depth: start at the near
                // plane and go to the far one.
                let (o, d) = cam.pixel_ray(u, v);
                let start = o + d * cam.near;
                let span = cam.far - cam.near;
                let mut best = (f64::INFINITY, BACKGROUND);
                for (id, shape, pose, bx) in &parts {
                    if !ray_meets_box(start, d, span, bx) {
                        continue;
                    }
                    // In the part's frame, in f64 up to the last step.
                    let inv = pose.inverse();
                    let lo = inv.apply(start);
                    let ld = inv.q * d;
                    if let Some(t) = cast(shape, lo, ld, span) {
                        let depth = cam.near + t;
                        if depth < best.0 {
                            best = (depth, *id);
                        }
                    }
                }
                if best.1 != BACKGROUND {
                    let i = v as usize * cam.width as usize + u as usize;
                    img.ids[i] = best.1;
                    img.depth[i] = best.0 as f32;
                }
            }
        }
        img
    }

    fn name(&self) -> &'static str {
        "reference"
    }
}

/// The first boundary point of `shape` on the segment `o + t d`,
/// `0 <= t <= span`, in the shape's frame: a point inside a shape sees its
/// inside (nothing is solid). Cylinders are solved exactly in f64: parry
/// casts rays at them by GJK, which in parry 0.31 misses and invents hits
/// near their rims (a 3 cm can seen from 0.3 m lost dozens of pixels and
/// gained others); the other shapes use parry's own (exact) casts.
fn cast(shape: &SharedShape, o: DVec3, d: DVec3, span: f64) -> Option<f64> {
    let TypedShape::Cylinder(c) = shape.0.as_typed_shape() else {
        let ray = Ray::new(o.as_vec3(), d.as_vec3());
        return shape
            .cast_local_ray(&ray, span as f32, false)
            .map(|t| t as f64);
    };
    // parry's cylinder: axis y, |y| <= h, x^2 + z^2 <= r^2.
    let (r, h) = (c.radius as f64, c.half_height as f64);
    let mut best: Option<f64> = None;
    let mut take = |t: f64| {
        if (0.0..=span).contains(&t) && best.is_none_or(|b| t < b) {
            best = Some(t);
        }
    };
    let a = d.x * d.x + d.z * d.z;
    let b = 2.0 * (o.x * d.x + o.z * d.z);
    let k = o.x * o.x + o.z * o.z - r * r;
    let disc = b * b - 4.0 * a * k;
    if a > 0.0 && disc >= 0.0 {
        for t in [
            (-b - disc.sqrt()) / (2.0 * a),
            (-b + disc.sqrt()) / (2.0 * a),
        ] {
            if (o.y + t * d.y).abs() <= h {
                take(t);
            }
        }
    }
    if d.y != 0.0 {
        for cap in [-h, h] {
            let t = (cap - o.y) / d.y;
            let (x, z) = (o.x + t * d.x, o.z + t * d.z);
            if x * x + z * z <= r * r {
                take(t);
            }
        }
    }
    best
}

/// Does the segment `o + t d`, `0 <= t <= span`, meet the box (loosened a
/// millimetre)?
fn ray_meets_box(o: DVec3, d: DVec3, span: f64, b: &[DVec3; 2]) -> bool {
    let (mut t0, mut t1) = (0.0f64, span);
    for a in 0..3 {
        let (lo, hi) = (b[0][a] - 1e-3, b[1][a] + 1e-3);
        if d[a].abs() < 1e-12 {
            if o[a] < lo || o[a] > hi {
                return false;
            }
            continue;
        }
        let (mut ta, mut tb) = ((lo - o[a]) / d[a], (hi - o[a]) / d[a]);
        if ta > tb {
            std::mem::swap(&mut ta, &mut tb);
        }
        t0 = t0.max(ta);
        t1 = t1.min(tb);
        if t0 > t1 {
            return false;
        }
    }
    true
}

/// A torus of radii `big` and `small` lying in the xy plane, as a trimesh.
fn torus(big: f32, small: f32, n: u32, m: u32) -> SharedShape {
    let mut vs = Vec::new();
    let mut ts = Vec::new();
    for i in 0..n {
        let a = i as f32 / n as f32 * std::f32::consts::TAU;
        for j in 0..m {
            let b = j as f32 / m as f32 * std::f32::consts::TAU;
            let r = big + small * b.cos();
            vs.push(Vec3::new(r * a.cos(), r * a.sin(), small * b.sin()));
            let k = |i: u32, j: u32| (i % n) * m + (j % m);
            ts.push([k(i, j), k(i + 1, j), k(i + 1, j + 1)]);
            ts.push([k(i, j), k(i + 1, j + 1), k(i, j + 1)]);
        }
    }
    SharedShape::trimesh(vs, ts).expect("a torus is a valid trimesh")
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Ids of bodies the cameras are aimed at.
struct Ids {
    cup: u32,
    wall: u32,
    tetra: u32,
    torus: u32,
}

/// The kitchen of kb/kitchen.pl and the extra bodies.
fn kitchen() -> (Scene, Ids) {
    let mut m = engine().expect("engine");
    let kb = repo().join("kb/kitchen.pl");
    assert!(holds(&mut m, &format!("consult('{}')", kb.display())).expect("consult"));
    let tetra = repo().join("tests/golden/world_data/packages/envision_test/meshes/tetra.stl");
    for g in [
        "spawn(ball, ball, sphere(0.05), pose([-1.35, 1.55, 0.93], [0,0,0,1]))".to_string(),
        "spawn(crate, crate, box(0.2, 0.15, 0.1), \
         pose([-0.95, 1.7, 0.95], [0, 0, 0.3826834, 0.9238795]))"
            .to_string(),
        "spawn(can, can, cylinder(0.03, 0.12), pose([-1.1, 1.5, 0.96], [0.2, 0, 0, 0.9797959]))"
            .to_string(),
        format!(
            "spawn(tetra, tetra, mesh('{}', 0.15), pose([-1.45, 1.6, 0.88], [0,0,0,1]))",
            tetra.display()
        ),
        // Right in front of the near-clip camera below.
        "spawn(wall, wall, box(0.1, 0.2, 0.1), pose([0.5, 0.0, 1.0], [0,0,0,1]))".to_string(),
    ] {
        assert!(holds(&mut m, &g).expect("spawn"), "{g}");
    }
    let w = m.ext::<WorldState>().current_world().clone();
    let mut s = Scene::of_world(&w);
    let id = |k: usize| s.id_of(BodyId::Object(k)).expect("an object's id");
    // The cup is spawned first, the tetrahedron and the wall last.
    let n = w.objects.len();
    let (cup, tetra, wall) = (id(0), id(n - 2), id(n - 1));
    s.items.push(RenderItem {
        body: BodyId::Object(usize::MAX),
        geometry: Arc::new(Geometry::new(vec![Part {
            local: Pose::IDENTITY,
            shape: torus(0.05, 0.015, 48, 24),
            solid: SharedShape::ball(0.065),
        }])),
        pose: Pose::new(
            DVec3::new(-0.85, 1.5, 0.93),
            rapier3d::glamx::DQuat::from_rotation_x(1.0),
        ),
        color: [0.2, 0.8, 0.2],
    });
    let torus = s.items.len() as u32;
    (
        s,
        Ids {
            cup,
            wall,
            tetra,
            torus,
        },
    )
}

fn camera(eye: [f64; 3], target: [f64; 3]) -> Camera {
    Camera::cram(looking_at(DVec3::from(eye), DVec3::from(target)))
}

/// Pixels of `id` with a 4-neighbour of another id.
fn border(img: &IdImage, id: u32) -> usize {
    let (w, h) = (img.width, img.height);
    let mut n = 0;
    for v in 0..h {
        for u in 0..w {
            if img.id(u, v) != id {
                continue;
            }
            let other = (u > 0 && img.id(u - 1, v) != id)
                || (u + 1 < w && img.id(u + 1, v) != id)
                || (v > 0 && img.id(u, v - 1) != id)
                || (v + 1 < h && img.id(u, v + 1) != id);
            n += other as usize;
        }
    }
    n
}

/// Compare a GPU render with a CPU one; the number of ids seen.
fn agree(name: &str, got: &IdImage, want: &IdImage) -> usize {
    let (gc, wc) = (got.counts(), want.counts());
    let mut ids: Vec<u32> = gc.keys().chain(wc.keys()).copied().collect();
    ids.sort_unstable();
    ids.dedup();
    if std::env::var_os("AGREE_DEBUG").is_some() {
        for i in 0..got.ids.len() {
            if got.ids[i] != want.ids[i] {
                eprintln!(
                    "  ({}, {}): gpu {} at {}, reference {} at {}",
                    i % got.width as usize,
                    i / got.width as usize,
                    got.ids[i],
                    got.depth[i],
                    want.ids[i],
                    want.depth[i]
                );
            }
        }
    }
    let mut worst = (0usize, 0usize, 0u32);
    for &id in &ids {
        let (g, c) = (
            gc.get(&id).copied().unwrap_or(0),
            wc.get(&id).copied().unwrap_or(0),
        );
        let b = border(want, id).max(border(got, id));
        let bound = b / 10 + 3;
        assert!(
            g.abs_diff(c) <= bound,
            "{name}: id {id}: gpu {g} px, reference {c} px, border {b}, bound {bound}"
        );
        if g.abs_diff(c) > worst.0 {
            worst = (g.abs_diff(c), b, id);
        }
    }
    let mut errs: Vec<f32> = (0..got.ids.len())
        .filter(|&i| got.ids[i] == want.ids[i] && got.ids[i] != BACKGROUND)
        .map(|i| (got.depth[i] - want.depth[i]).abs())
        .collect();
    errs.sort_by(f32::total_cmp);
    let p99 = errs.get(errs.len() * 99 / 100).copied().unwrap_or(0.0);
    let same = got
        .ids
        .iter()
        .zip(&want.ids)
        .filter(|(a, b)| a == b)
        .count();
    eprintln!(
        "{name}: {} ids, {} of {} pixels the same id, worst count difference {} px \
         (id {}, border {}), depth error p99 {:.2e} m, max {:.2e} m",
        ids.len(),
        same,
        got.ids.len(),
        worst.0,
        worst.2,
        worst.1,
        p99,
        errs.last().copied().unwrap_or(0.0)
    );
    assert!(p99 <= 1e-3, "{name}: depth p99 {p99}");
    ids.len()
}

#[test]
fn gpu_and_cpu_count_the_same_pixels_in_the_kitchen() {
    let Some(mut g) = gpu() else { return };
    let (s, ids) = kitchen();
    let Ids {
        cup,
        wall,
        tetra,
        torus,
    } = ids;
    let cams = [
        ("PR2 view", camera([-1.0, 0.1, 1.35], [-1.1, 1.62, 0.93])),
        (
            "cup at the image edge",
            camera([-1.2, 1.2, 1.05], [-0.87, 1.62, 0.93]),
        ),
        (
            "near plane cuts the wall",
            camera([0.5, -0.15, 1.0], [0.5, 1.0, 1.0]),
        ),
        ("overview", camera([1.5, -1.8, 2.3], [-0.6, 1.0, 0.7])),
    ];
    for (name, cam) in &cams {
        let want = Reference.render_ids(&s, cam, None);
        let got = g.try_render_ids(&s, cam, None).expect("GPU render");
        let seen = agree(name, &got, &want);
        let cpu = CpuRenderer.render_ids(&s, cam, None);
        agree(&format!("{name}, CpuRenderer"), &got, &cpu);
        assert!(seen >= 2, "{name}: only {seen} ids in view");
        match *name {
            "PR2 view" => {
                // The primitives and both meshes are in view.
                for (what, id) in [("cup", cup), ("tetrahedron", tetra), ("torus", torus)] {
                    assert!(want.count(id) > 50, "{what}: {} px", want.count(id));
                }
            }
            "cup at the image edge" => {
                // The camera does what its name says: the cup is cut by
                // the left or right edge of the image.
                let edge = (0..cam.height)
                    .filter(|&v| want.id(0, v) == cup || want.id(cam.width - 1, v) == cup)
                    .count();
                assert!(edge > 5 && want.count(cup) > 100, "edge rows {edge}");
            }
            "near plane cuts the wall" => {
                // The wall's near face (0.05 m away) is clipped: the
                // inside of its far face shows, and nothing nearer than
                // `near` is drawn.
                assert!(want.count(wall) > 1000);
                let nearest = got.depth.iter().copied().fold(f32::INFINITY, f32::min);
                assert!(nearest >= cam.near as f32 - 1e-6, "{nearest}");
            }
            _ => {}
        }
    }
    // A window: the same pixels inside it, none outside.
    let cam = &cams[0].1;
    let win = PixelRect {
        x0: 100,
        y0: 40,
        x1: 220,
        y1: 160,
    };
    let want = Reference.render_ids(&s, cam, Some(win));
    let got = g.try_render_ids(&s, cam, Some(win)).expect("GPU render");
    agree("PR2 view, window", &got, &want);
    let cpu = CpuRenderer.render_ids(&s, cam, Some(win));
    agree("PR2 view, window, CpuRenderer", &got, &cpu);
    assert!(got.ids.iter().enumerate().all(
        |(i, &id)| id == BACKGROUND || win.contains(i as u32 % cam.width, i as u32 / cam.width)
    ));
}

fn data() -> Option<PathBuf> {
    common::shared_data(file!())
}

/// The real models: the IAI kitchen and the PR2 with their meshes, CRAM's
/// mug and boxes on the island, seen from the PR2's height and from above.
#[test]
fn gpu_and_cpu_agree_on_the_real_kitchen_and_pr2() {
    let Some(d) = data() else {
        return;
    };
    let Some(mut g) = gpu() else { return };
    std::env::set_var("ENVISION_PACKAGE_PATH", d.join("packages"));
    let mut m = engine().expect("engine");
    for goal in [
        format!(
            "load_urdf('{}', kitchen, pose([0,0,0],[0,0,0,1]))",
            d.join("worlds/kitchen.urdf").display()
        ),
        format!(
            "load_urdf('{}', pr2, pose([0.5,1.5,0],[0,0,1,0]))",
            d.join("robots/pr2.urdf").display()
        ),
    ] {
        assert!(holds(&mut m, &goal).expect("load"), "{goal}");
    }
    let mug = d.join("objects/cram/mug.stl");
    for k in 0..8 {
        let (x, y) = (-1.35 + 0.15 * (k % 4) as f64, 0.9 + 0.25 * (k / 4) as f64);
        let goal = if k % 2 == 0 {
            format!(
                "spawn(o{k}, mug, mesh('{}'), pose([{x},{y},0.9202],[0,0,0,1]))",
                mug.display()
            )
        } else {
            format!("spawn(o{k}, box, box(0.06, 0.06, 0.1), pose([{x},{y},0.9115],[0,0,0,1]))")
        };
        assert!(holds(&mut m, &goal).expect("spawn"), "{goal}");
    }
    let s = Scene::of_world(m.ext::<WorldState>().current_world());
    for (name, cam) in [
        (
            "real kitchen, PR2 height",
            camera([0.2, 1.5, 1.4], [-1.0, 1.2, 0.9]),
        ),
        (
            "real kitchen, from above",
            camera([-0.5, 0.2, 2.5], [-1.0, 1.2, 0.9]),
        ),
        ("real PR2, close", camera([-0.6, 1.5, 1.2], [0.5, 1.5, 0.9])),
    ] {
        let got = g.try_render_ids(&s, &cam, None).expect("GPU render");
        let want = CpuRenderer.render_ids(&s, &cam, None);
        let seen = agree(name, &got, &want);
        assert!(seen >= 5, "{name}: only {seen} ids in view");
    }
}
