//! Criterion benchmarks of the world library (issue 3): `world_copy/2` of a
//! kitchen + PR2 + 20 objects (copy-on-write, issue 10: the copy, the
//! first write after it, against the deep copy it replaced), `stable/2` on
//! the PyBullet anchor's small scene (issue 9: proved and simulated) and in
//! a 20-object scene, contact over
//! all pairs of the kitchen with 20 objects, and loading the real PR2.
//! Scenes with real models need `../shared/data` (or `ENVISION_DATA`);
//! without it those benchmarks say "skipped" and only the primitive scene
//! runs.

mod common;

#[path = "../tests/common/mod.rs"]
mod support;
use criterion::{criterion_group, criterion_main, Criterion};
use envision_builtins::embed::{engine, holds};
use envision_builtins::pose::Pose;
use envision_builtins::world::objects::{Model, Object};
use envision_builtins::world::snapshots::{self, WorldState};
use envision_builtins::world::World;
use envision_builtins::{geometry, physics, world::meshes};
use envision_interpreter::{Atom, Machine};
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

/// The PyBullet anchor's small scene (`../shared/bench/pybullet`): a static
/// table box 1.0 x 0.8 x 0.75 centred at (0, 0, 0.375), a cup (cylinder
/// r 0.04, h 0.1, 0.2 kg) standing exactly on its top face at the middle,
/// a ball (r 0.05, 0.1 kg) in the air at (0.3, 0, 1.5).
fn anchor_scene() -> Machine {
    let mut m = engine().expect("engine");
    for g in [
        "spawn(table, table, box(1.0, 0.8, 0.75), pose([0,0,0.375],[0,0,0,1]), [static(true)])",
        "spawn(cup, cup, cylinder(0.04, 0.1), pose([0,0,0.8],[0,0,0,1]), [mass(0.2)])",
        "spawn(ball, ball, sphere(0.05), pose([0.3,0,1.5],[0,0,0,1]), [mass(0.1)])",
    ] {
        run(&mut m, g);
    }
    m
}

fn current(m: &mut Machine) -> World {
    let s = m.ext::<WorldState>();
    s.worlds[s.current].clone()
}

/// A copy sharing nothing but shapes and link trees: what `World::clone`
/// did before the world was copy-on-write.
fn deep_copy(w: &World) -> World {
    World::from_parts(
        w.objects.iter().map(|o| Object::clone(o)).collect(),
        w.models.iter().map(|md| Model::clone(md)).collect(),
    )
}

fn benches(c: &mut Criterion) {
    let mut a = anchor_scene();
    let aw = current(&mut a);
    c.bench_function("stable/2 cup, anchor scene (proved)", |b| {
        b.iter(|| black_box(physics::stable(&aw, 1, 0.5)))
    });
    c.bench_function("stable/2 cup, anchor scene (simulated)", |b| {
        b.iter(|| black_box(physics::stable_by_simulation(&aw, 1, 0.5, None)))
    });
    c.bench_function("stable/2 ball, anchor scene (proved to fall)", |b| {
        b.iter(|| black_box(physics::stable(&aw, 2, 0.5)))
    });
    c.bench_function("stable(cup) through Prolog, anchor scene", |b| {
        b.iter(|| black_box(holds(&mut a, "stable(cup)").unwrap_or(false)))
    });
    c.bench_function("stable(X) through Prolog, anchor scene", |b| {
        b.iter(|| black_box(holds(&mut a, "stable(X)").unwrap_or(false)))
    });
    let mut m = table_scene();
    let w = current(&mut m);
    c.bench_function("stable/2 one object, 20-object table scene", |b| {
        b.iter(|| black_box(physics::stable(&w, 5, 0.5)))
    });
    c.bench_function(
        "stable/2 one object, 20-object table scene (simulated)",
        |b| b.iter(|| black_box(physics::stable_by_simulation(&w, 5, 0.5, None))),
    );
    c.bench_function("stable/2 all objects, 20-object table scene", |b| {
        b.iter(|| black_box(physics::stable_objects(&w, 0.5)))
    });
    c.bench_function(
        "stable/2 all objects, 20-object table scene (simulated)",
        |b| b.iter(|| black_box(physics::stable_objects_by_simulation(&w, 0.5, None))),
    );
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
    // What a copy cost before copy-on-write: every object and model state
    // copied (shapes and link trees were shared then too).
    c.bench_function(
        "world_copy/2 kitchen + PR2 + 20 objects (deep copy, the pre-copy-on-write clone)",
        |b| b.iter(|| black_box(deep_copy(&kw))),
    );
    c.bench_function(
        "world_copy/2 kitchen + PR2 + 20 objects (native, handle)",
        |b| {
            b.iter(|| {
                let n = snapshots::copy(&mut k, 0);
                // Keep the benchmark's memory flat: drop the copy again.
                k.ext::<WorldState>().worlds.free(n);
            })
        },
    );
    // The same with 1,000 copies alive: a copy's cost does not depend on
    // how many exist.
    let held: Vec<usize> = (0..1000).map(|_| snapshots::copy(&mut k, 0)).collect();
    c.bench_function(
        "world_copy/2 kitchen + PR2 + 20 objects (native, handle, 1,000 copies alive)",
        |b| {
            b.iter(|| {
                let n = snapshots::copy(&mut k, 0);
                k.ext::<WorldState>().worlds.free(n);
            })
        },
    );
    for n in held {
        k.ext::<WorldState>().worlds.free(n);
    }
    let pr2 = kw
        .find_model(Atom::new("pr2"))
        .expect("the scene has a pr2");
    let mug = kw.find_object(Atom::new("o0")).expect("the scene has o0");
    c.bench_function(
        "first write after a copy: one object's pose (copy + write)",
        |b| {
            b.iter(|| {
                let mut w = kw.clone();
                w.object_mut(mug).pose = Pose::from_xyz(0.1, 0.2, 0.3);
                black_box(w)
            })
        },
    );
    c.bench_function(
        "first write after a copy: the PR2's state (copy + write, no FK)",
        |b| {
            b.iter(|| {
                let mut w = kw.clone();
                w.model_mut(pr2).joints[0] = 0.1;
                black_box(w)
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
