//! Criterion benchmarks of the GPU id renderer (issue 4): a 320x200 id
//! render of 50 objects on a table, of the KB's kitchen with its PR2, of
//! the real IAI kitchen + PR2 + 20 objects (needs `../shared/data` or
//! `ENVISION_DATA`), of one object alone in a window (the solo render
//! of `visible`), and `visible/3` itself (the cup from the KB PR2's camera,
//! cold and warm full-render cache, as benches/seeing.rs does on the CPU). Device, pipeline and meshes stay alive across
//! iterations, as they do in an engine. With no GPU adapter every
//! benchmark says "skipped". Each scene is also rendered by the CPU ray
//! caster, for comparison on the same machine.

mod common;

#[path = "../tests/common/mod.rs"]
mod support;
use criterion::{criterion_group, criterion_main, Criterion};
use envision_builtins::embed::engine;
use envision_builtins::seeing::camera::{looking_at, Camera};
use envision_builtins::seeing::gpu::GpuRenderer;
use envision_builtins::seeing::image::PixelRect;
use envision_builtins::seeing::raycast::CpuRenderer;
use envision_builtins::seeing::scene::Scene;
use envision_builtins::seeing::tessellate;
use envision_builtins::seeing::visibility::{self, SeeingCache};
use envision_builtins::seeing::IdRenderer;
use envision_builtins::world::snapshots::WorldState;
use envision_builtins::world::{Target, World};
use envision_interpreter::Machine;
use rapier3d::glamx::DVec3;
use std::hint::black_box;
use std::path::PathBuf;

fn data() -> Option<PathBuf> {
    support::find_shared_data()
}

fn run(m: &mut Machine, g: &str) {
    support::assert_holds(m, g)
}

fn scene(m: &mut Machine) -> Scene {
    Scene::of_world(m.ext::<WorldState>().current_world())
}

fn camera(eye: [f64; 3], target: [f64; 3]) -> Camera {
    Camera::cram(looking_at(DVec3::from(eye), DVec3::from(target)))
}

/// A table and 49 objects on it (boxes, cylinders, balls) in a 7x7 grid:
/// 50 objects.
fn table_scene() -> Machine {
    let mut m = engine().expect("engine");
    run(
        &mut m,
        "spawn(table, table, box(1.6, 1.2, 0.05), pose([0,0,0.725],[0,0,0,1]), [static(true)])",
    );
    for k in 0..49 {
        let (x, y) = (-0.6 + 0.2 * (k % 7) as f64, -0.5 + 0.16 * (k / 7) as f64);
        let g = match k % 3 {
            0 => format!("spawn(o{k}, box, box(0.06, 0.06, 0.1), pose([{x},{y},0.8],[0,0,0,1]))"),
            1 => format!("spawn(o{k}, cup, cylinder(0.04, 0.1), pose([{x},{y},0.8],[0,0,0,1]))"),
            _ => format!("spawn(o{k}, ball, sphere(0.04), pose([{x},{y},0.79],[0,0,0,1]))"),
        };
        run(&mut m, &g);
    }
    m
}

/// The KB's kitchen (kb/kitchen.pl): kitchen and PR2 of primitives.
fn kb_kitchen() -> Machine {
    let mut m = engine().expect("engine");
    let kb = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/kitchen.pl");
    run(&mut m, &format!("consult('{}')", kb.display()));
    m
}

/// The KB PR2's wide stereo camera.
fn pr2_camera(w: &World) -> Camera {
    let md = w
        .models
        .iter()
        .find(|md| md.name.name() == "pr2")
        .expect("pr2");
    let l = md
        .def
        .links
        .iter()
        .position(|l| l.name.name() == "wide_stereo_optical_frame")
        .expect("camera link");
    Camera {
        pose: md.links[l],
        ..camera([0.0; 3], [1.0, 0.0, 0.0])
    }
}

/// Bodies, parts and triangles of a scene, and how many of them a render
/// from `cam` draws, for the record.
fn describe(name: &str, s: &Scene, r: &mut GpuRenderer, cam: &Camera) {
    let tris = |p: &envision_builtins::world::shapes::Part| {
        tessellate::shape_mesh(&*p.shape.0).map_or(0, |m| m.triangles())
    };
    let parts: usize = s.items.iter().map(|i| i.geometry.parts.len()).sum();
    let all: usize = s
        .items
        .iter()
        .flat_map(|i| &i.geometry.parts)
        .map(tris)
        .sum();
    let img = r.render_ids(s, cam, None);
    // The parts a render draws are those not outside the view: find them
    // by rendering each body alone.
    let mut drawn = (0, 0);
    for item in &s.items {
        let one = Scene {
            items: vec![item.clone()],
        };
        r.render_ids(&one, cam, None);
        if r.last_draws() > 0 {
            drawn.0 += r.last_draws();
            drawn.1 += item.geometry.parts.iter().map(tris).sum::<usize>();
        }
    }
    eprintln!(
        "{name}: {} bodies, {parts} parts, {all} triangles; drawn: {} parts, {} triangles; {} ids in view",
        s.items.len(),
        drawn.0,
        drawn.1,
        img.counts().len()
    );
}

fn benches(c: &mut Criterion) {
    envision_builtins::seeing::gpu::quiet_mesa_loaders();
    let t = std::time::Instant::now();
    let mut r = match GpuRenderer::new() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("skipped: {e}");
            return;
        }
    };
    eprintln!(
        "adapter: {} (software: {}), opened in {:?}",
        r.adapter(),
        r.is_software(),
        t.elapsed()
    );

    // The floor: clearing, copying back and mapping 320x200 pixels.
    let cam = camera([-1.2, 0.0, 1.5], [0.0, 0.0, 0.75]);
    let empty = Scene::default();
    c.bench_function("gpu render_ids 320x200, empty scene", |b| {
        b.iter(|| black_box(r.render_ids(&empty, &cam, None)))
    });

    let mut m = table_scene();
    let s = scene(&mut m);
    describe("table", &s, &mut r, &cam);
    c.bench_function("gpu render_ids 320x200, 50 objects on a table", |b| {
        b.iter(|| black_box(r.render_ids(&s, &cam, None)))
    });
    c.bench_function("cpu render_ids 320x200, 50 objects on a table", |b| {
        b.iter(|| black_box(CpuRenderer.render_ids(&s, &cam, None)))
    });
    // The solo render of `visible`: one object alone (a cup), only the
    // 40x40 window around its image.
    let solo = Scene {
        items: vec![s.items[5].clone()],
    };
    let (u, v, _) = cam.project(solo.items[0].pose.t).expect("in front");
    let (u, v) = (u as u32, v as u32);
    let win = PixelRect {
        x0: u - 20,
        y0: v - 20,
        x1: u + 20,
        y1: v + 20,
    };
    let img = r.render_ids(&solo, &cam, Some(win));
    eprintln!(
        "solo: {} parts drawn, {} pixels in the window",
        r.last_draws(),
        img.count(1)
    );
    c.bench_function("gpu render_ids 320x200, one object, 40x40 window", |b| {
        b.iter(|| black_box(r.render_ids(&solo, &cam, Some(win))))
    });
    c.bench_function("cpu render_ids 320x200, one object, 40x40 window", |b| {
        b.iter(|| black_box(CpuRenderer.render_ids(&solo, &cam, Some(win))))
    });

    let mut k = kb_kitchen();
    let s = scene(&mut k);
    let cam = camera([-1.0, 0.1, 1.35], [-1.1, 1.62, 0.93]);
    describe("kb kitchen", &s, &mut r, &cam);
    c.bench_function("gpu render_ids 320x200, kb kitchen + PR2", |b| {
        b.iter(|| black_box(r.render_ids(&s, &cam, None)))
    });
    c.bench_function("cpu render_ids 320x200, kb kitchen + PR2", |b| {
        b.iter(|| black_box(CpuRenderer.render_ids(&s, &cam, None)))
    });

    // visible/3: the cup from the PR2's camera.
    let w = k.ext::<WorldState>().current_world().clone();
    let pc = pr2_camera(&w);
    let cup = Target::Object(
        w.find_object(envision_interpreter::Atom::new("cup"))
            .expect("cup"),
    );
    for (name, renderer) in [
        ("gpu", &mut r as &mut dyn IdRenderer),
        ("cpu", &mut CpuRenderer),
    ] {
        c.bench_function(
            &format!("visible/3 cup from the PR2, 320x200 {name}, cold cache"),
            |b| {
                b.iter(|| {
                    let mut cache = SeeingCache::default();
                    black_box(visibility::visibility(&w, &pc, cup, renderer, &mut cache))
                })
            },
        );
        let mut cache = SeeingCache::default();
        let f = visibility::visibility(&w, &pc, cup, renderer, &mut cache);
        eprintln!("visibility of the cup from the PR2 ({name}): {f:.3}");
        c.bench_function(
            &format!("visible/3 cup from the PR2, 320x200 {name}, warm cache"),
            |b| b.iter(|| black_box(visibility::visibility(&w, &pc, cup, renderer, &mut cache))),
        );
    }

    let Some(d) = data() else {
        eprintln!("skipped: ../shared/data absent (real kitchen + PR2)");
        return;
    };
    let mut k = common::kitchen_scene(&d);
    let s = scene(&mut k);
    let cam = camera([0.2, 1.5, 1.4], [-1.0, 1.2, 0.9]);
    describe("real kitchen", &s, &mut r, &cam);
    c.bench_function(
        "gpu render_ids 320x200, IAI kitchen + PR2 + 20 objects",
        |b| b.iter(|| black_box(r.render_ids(&s, &cam, None))),
    );
    c.bench_function(
        "cpu render_ids 320x200, IAI kitchen + PR2 + 20 objects",
        |b| b.iter(|| black_box(CpuRenderer.render_ids(&s, &cam, None))),
    );
}

criterion_group!(gpu, benches);
criterion_main!(gpu);
