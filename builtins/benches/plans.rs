//! Criterion benchmarks of the process modules and the plans (issue 10,
//! items 4 and 9) on the project's kitchen and PR2 (kb/scenario.pl):
//! one action through `perform/1` (the paper's figure is 20 ms of real
//! time per projected action; goal 0.1 ms without perception), and the
//! whole scenario (the cup to the table, the plate to the counter).
//!
//! Each iteration runs one toplevel-like query, whose backtrackable world
//! changes are undone when it ends, so every iteration starts from the
//! same scene. The scenario is projected with a new seed each iteration
//! (seeds 1, 2, ...: the mean over the plan's variations).

#[path = "../tests/common/mod.rs"]
mod support;
use criterion::{criterion_group, criterion_main, Criterion};
use envision_builtins::embed::{engine, holds};
use envision_interpreter::Machine;
use std::hint::black_box;

fn run(m: &mut Machine, g: &str) {
    support::assert_holds(m, g)
}

/// The scenario, the CPU renderer, the robot's base pose for reaching the
/// cup kept in a global variable.
fn scene() -> Machine {
    let mut m = engine().expect("engine");
    let kb = concat!(env!("CARGO_MANIFEST_DIR"), "/../kb/scenario.pl");
    run(&mut m, &format!("consult('{kb}')"));
    run(&mut m, "set_physics_flag(renderer, cpu)");
    run(
        &mut m,
        "set_random(seed(1)), once(poses_for_reaching(pr2, cup, P)), nb_setval(stand, P)",
    );
    m
}

fn benches(c: &mut Criterion) {
    let mut m = scene();
    c.bench_function("true (Prolog query overhead)", |b| {
        b.iter(|| black_box(holds(&mut m, "true").unwrap()))
    });
    c.bench_function("perform navigation (current world)", |b| {
        b.iter(|| {
            black_box(
                holds(
                    &mut m,
                    "nb_getval(stand, P), perform(an(action, [type(navigation), goal(P)]))",
                )
                .unwrap(),
            )
        })
    });
    c.bench_function("perform look_at (current world)", |b| {
        b.iter(|| {
            black_box(holds(&mut m, "perform(an(action, [to(look_at), obj(plate)]))").unwrap())
        })
    });
    c.bench_function("perform grasp, navigated first (current world)", |b| {
        b.iter(|| {
            black_box(
                holds(
                    &mut m,
                    "nb_getval(stand, P), assert_pose(pr2, P), \
                     perform(an(action, [to(grasp), obj(cup)]))",
                )
                .unwrap(),
            )
        })
    });
    // Projected: ten navigations in one projection, less an empty one,
    // is ten projected actions (each emits three events with a snapshot of
    // the world and advances the clock).
    run(
        &mut m,
        "nb_getval(stand, P), object_pose(pr2, P0), \
         assertz(bench_nav10 :- forall(between(1, 5, _), \
             (perform(an(action, [type(navigation), goal(P)])), \
              perform(an(action, [type(navigation), goal(P0)])))))",
    );
    c.bench_function("project(true) (baseline)", |b| {
        b.iter(|| black_box(holds(&mut m, "project(true, [seed(1)], _)").unwrap()))
    });
    c.bench_function("project 10 navigations (10 projected actions)", |b| {
        b.iter(|| black_box(holds(&mut m, "project(bench_nav10, [seed(1)], _)").unwrap()))
    });
    let mut k = 0u64;
    c.bench_function("project(scenario_plan), seed k", |b| {
        b.iter(|| {
            k += 1;
            let g = format!("project(scenario_plan, [seed({k})], _)");
            black_box(holds(&mut m, &g).unwrap())
        })
    });
    let mut k = 0u64;
    c.bench_function("project(scenario_plan) and flaws/2, seed k", |b| {
        b.iter(|| {
            k += 1;
            let g = format!("project(scenario_plan, [seed({k})], TL), flaws(TL, _)");
            black_box(holds(&mut m, &g).unwrap())
        })
    });
    c.bench_function("assert_pose, navigated first (baseline for grasp)", |b| {
        b.iter(|| black_box(holds(&mut m, "nb_getval(stand, P), assert_pose(pr2, P)").unwrap()))
    });
}

criterion_group!(plans, benches);
criterion_main!(plans);
