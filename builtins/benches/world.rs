//! Criterion benchmarks of the world library (issue 3): `world_copy/2` of a
//! kitchen + PR2 + 20 objects, `stable/2` in a 20-object scene, contact over
//! all pairs of the kitchen with 20 objects, and loading the real PR2.
//! Scenes with real models need `../shared/data` (or `ENVISION_DATA`);
//! without it those benchmarks say "skipped" and only the primitive scene
//! runs.

mod common;

#[path = "../tests/common/mod.rs"]
mod support;
use criterion::{criterion_group, criterion_main, Criterion};
use envision_builtins::embed::{engine, holds};
use envision_builtins::world::snapshots::WorldState;
use envision_builtins::world::World;
use envision_builtins::{geometry, physics, world::meshes};
use envision_interpreter::Machine;
use std::hint::black_box;
use std::path::PathBuf;

fn data() -> Option<PathBuf> {
    support::find_shared_data()
}

fn run(m: &mut Machine, g: &str) {
    support::assert_holds(m, g)
}

/// A static table and 20 objects resting on it in a grid (boxes and
/// cylinders), 12 cm apart.
fn table_scene() -> Machine {
    let mut m = engine().expect("engine");
    run(
        &mut m,
        "spawn(table, table, box(1.2, 1.0, 0.05), pose([0,0,0.725],[0,0,0,1]), [static(true)])",
    );
    for k in 0..20 {
        let (x, y) = (-0.45 + 0.2 * (k % 5) as f64, -0.3 + 0.2 * (k / 5) as f64);
        let g = if k % 2 == 0 {
            format!("spawn(o{k}, box, box(0.06, 0.06, 0.1), pose([{x},{y},0.8],[0,0,0,1]))")
        } else {
            format!("spawn(o{k}, cup, cylinder(0.04, 0.1), pose([{x},{y},0.8],[0,0,0,1]))")
        };
        run(&mut m, &g);
    }
    m
}

fn current(m: &mut Machine) -> World {
    let s = m.ext::<WorldState>();
    s.worlds[s.current].clone()
}

fn benches(c: &mut Criterion) {
    let mut m = table_scene();
    let w = current(&mut m);
    c.bench_function("stable/2 one object, 20-object table scene", |b| {
        b.iter(|| black_box(physics::stable(&w, 5, 0.5)))
    });
    c.bench_function("stable/2 all objects, 20-object table scene", |b| {
        b.iter(|| black_box(physics::stable_objects(&w, 0.5)))
    });
    c.bench_function("stable(o5) through Prolog, 20-object table scene", |b| {
        b.iter(|| black_box(holds(&mut m, "stable(o5)").unwrap_or(false)))
    });
    c.bench_function("contact/3 all pairs, 20-object table scene", |b| {
        b.iter(|| black_box(geometry::contact_pairs(&w, 0.001, None).len()))
    });
    let Some(d) = data() else {
        eprintln!("skipped: ../shared/data absent (kitchen, PR2 benchmarks)");
        return;
    };
    let mut k = common::kitchen_scene(&d);
    let kw = current(&mut k);
    c.bench_function("world_copy/2 kitchen + PR2 + 20 objects (clone)", |b| {
        b.iter(|| black_box(kw.clone()))
    });
    c.bench_function(
        "world_copy/2 kitchen + PR2 + 20 objects (native, handle)",
        |b| {
            b.iter(|| {
                let s = k.ext::<WorldState>();
                let n = s.copy(0);
                // Keep the benchmark's memory flat: drop the copy again.
                s.worlds.truncate(n);
            })
        },
    );
    c.bench_function("contact/3 all pairs, kitchen + PR2 + 20 objects", |b| {
        b.iter(|| black_box(geometry::contact_pairs(&kw, 0.001, None).len()))
    });
    c.bench_function("stable/2 one mug, kitchen + PR2 + 20 objects", |b| {
        b.iter(|| black_box(physics::stable(&kw, 0, 0.5)))
    });
    let pr2 = d.join("robots/pr2.urdf");
    let roots = vec![d.join("packages")];
    c.bench_function("load_urdf PR2 (meshes cached)", |b| {
        b.iter(|| {
            let mut w = Vec::new();
            black_box(envision_builtins::world::urdf::load(&pr2, &roots, &mut w).is_ok())
        })
    });
    let mut g = c.benchmark_group("cold");
    g.sample_size(10);
    g.bench_function("load_urdf PR2 (cold: every mesh parsed)", |b| {
        b.iter(|| {
            meshes::clear_cache();
            let mut w = Vec::new();
            black_box(envision_builtins::world::urdf::load(&pr2, &roots, &mut w).is_ok())
        })
    });
    g.finish();
}

criterion_group!(world, benches);
criterion_main!(world);
