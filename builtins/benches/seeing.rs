//! Criterion benchmarks of seeing (issue 4): `visible/3` at 320x200 on the
//! CPU renderer through the Rust API, with a cold cache (a fresh engine: a
//! full-render window, a solo render), a world state new to a full cache,
//! and a warm cache (the full render cached: the solo render only), the
//! same through Prolog, and full renders of the kitchen
//! and of 50 objects. The scene is the repository's kb/kitchen.pl.

#[path = "../tests/common/mod.rs"]
mod support;
use criterion::{criterion_group, criterion_main, Criterion};
use envision_builtins::embed::{engine, holds};
use envision_builtins::seeing::camera::{looking_at, Camera};
use envision_builtins::seeing::raycast::CpuRenderer;
use envision_builtins::seeing::scene::Scene;
use envision_builtins::seeing::visibility::{self, SeeingCache};
use envision_builtins::seeing::IdRenderer;
use envision_builtins::world::snapshots::WorldState;
use envision_builtins::world::{Target, World};
use envision_interpreter::Machine;
use rapier3d::glamx::DVec3;
use std::hint::black_box;
use std::path::PathBuf;

fn run(m: &mut Machine, g: &str) {
    support::assert_holds(m, g)
}

fn kitchen() -> Machine {
    let kb = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/kitchen.pl");
    let mut m = engine().expect("engine");
    run(&mut m, &format!("consult('{}')", kb.display()));
    run(&mut m, "set_physics_flag(renderer, cpu)");
    m
}

fn cam(pose: envision_builtins::pose::Pose) -> Camera {
    Camera::cram(pose)
}

/// The PR2's wide stereo camera.
fn pr2_camera(w: &World) -> Camera {
    let k = w
        .models
        .iter()
        .position(|md| md.name.name() == "pr2")
        .expect("pr2");
    let md = &w.models[k];
    let l = md
        .def
        .links
        .iter()
        .position(|l| l.name.name() == "wide_stereo_optical_frame")
        .expect("camera link");
    cam(md.links[l])
}

/// 50 boxes and balls on a 1.2 x 1.0 table, seen from 1.5 m.
fn fifty() -> (World, Camera) {
    let mut m = engine().expect("engine");
    run(
        &mut m,
        "spawn(table, table, box(1.2, 1.0, 0.05), pose([0,0,0.725],[0,0,0,1]), [static(true)])",
    );
    for k in 0..49 {
        let (x, y) = (-0.54 + 0.18 * (k % 7) as f64, -0.42 + 0.14 * (k / 7) as f64);
        let g = if k % 2 == 0 {
            format!("spawn(o{k}, box, box(0.06, 0.06, 0.1), pose([{x},{y},0.8],[0,0,0,1]))")
        } else {
            format!("spawn(o{k}, cup, cylinder(0.04, 0.1), pose([{x},{y},0.8],[0,0,0,1]))")
        };
        run(&mut m, &g);
    }
    let w = m.ext::<WorldState>().current_world().clone();
    let c = cam(looking_at(
        DVec3::new(-1.3, 0.0, 1.5),
        DVec3::new(0.0, 0.0, 0.75),
    ));
    (w, c)
}

fn benches(c: &mut Criterion) {
    let mut m = kitchen();
    let w = m.ext::<WorldState>().current_world().clone();
    let pc = pr2_camera(&w);
    let cup = Target::Object(
        w.find_object(envision_interpreter::Atom::new("cup"))
            .expect("cup"),
    );
    c.bench_function("visible/3 cup from the PR2, 320x200 cpu, cold cache", |b| {
        b.iter(|| {
            let mut cache = SeeingCache::default();
            black_box(visibility::visibility(
                &w,
                &pc,
                cup,
                &mut CpuRenderer,
                &mut cache,
            ))
        })
    });
    // A world state the cache has not seen (the cup moved by a micrometre
    // each time), in an engine whose cache is full: what a projection
    // asking at each new time point pays.
    let mut moved = w.clone();
    let Target::Object(ci) = cup else {
        unreachable!()
    };
    let mut step = 0u64;
    let mut cache = SeeingCache::default();
    c.bench_function(
        "visible/3 cup from the PR2, 320x200 cpu, new world state",
        |b| {
            b.iter(|| {
                step += 1;
                moved.object_mut(ci).pose.t.x = -1.2 + 1e-6 * (step % 1000) as f64;
                black_box(visibility::visibility(
                    &moved,
                    &pc,
                    cup,
                    &mut CpuRenderer,
                    &mut cache,
                ))
            })
        },
    );
    visibility::visibility(&w, &pc, cup, &mut CpuRenderer, &mut cache);
    c.bench_function("visible/3 cup from the PR2, 320x200 cpu, warm cache", |b| {
        b.iter(|| {
            black_box(visibility::visibility(
                &w,
                &pc,
                cup,
                &mut CpuRenderer,
                &mut cache,
            ))
        })
    });
    c.bench_function(
        "visible(pr2, cup) through Prolog, 320x200 cpu, warm cache",
        |b| b.iter(|| black_box(holds(&mut m, "visible(pr2, cup)").unwrap_or(false))),
    );
    let scene = Scene::of_world(&w);
    c.bench_function(
        "full id render, kitchen + PR2 from the PR2, 320x200 cpu",
        |b| b.iter(|| black_box(CpuRenderer.render_ids(&scene, &pc, None))),
    );
    let (w50, c50) = fifty();
    let s50 = Scene::of_world(&w50);
    c.bench_function("full id render, 50 objects, 320x200 cpu", |b| {
        b.iter(|| black_box(CpuRenderer.render_ids(&s50, &c50, None)))
    });
}

criterion_group!(seeing, benches);
criterion_main!(seeing);
