//! Criterion benchmarks of timelines (issue 10): `holds(Occasion, at(T),
//! TL)` on a 1,000-event timeline against the same occasion asked of the
//! current world (the difference is what holds costs: the binary search,
//! the world switch and the meta-call), and `project_all/4` of 16
//! projections on one thread and on two (the speed-up).

#[path = "../tests/common/mod.rs"]
mod support;
use criterion::{criterion_group, criterion_main, Criterion};
use envision_builtins::embed::engine;
use envision_interpreter::Machine;
use support::assert_holds;

/// A table, a cup, and a 1,000-event timeline `'$timeline'(0)` of the cup
/// sliding along the table, one event every 0.1 s.
fn thousand_events() -> Machine {
    let mut m = engine().expect("engine");
    assert_holds(
        &mut m,
        "spawn(table, table, box(1.0, 0.8, 0.05), pose([0, 0, 0.725], [0, 0, 0, 1]), [static(true)])",
    );
    assert_holds(
        &mut m,
        "spawn(cup, cup, cylinder(0.04, 0.1), pose([0, 0, 0.8], [0, 0, 0, 1]))",
    );
    assert_holds(
        &mut m,
        "project(( between(1, 1000, I), X is I / 2000, \
                   assert_pose(cup, pose([X, 0, 0.8], [0, 0, 0, 1])), \
                   '$emit_event'(moved(cup, I)), '$advance_clock'(0.1), fail ; true ), TL), \
         TL == '$timeline'(0), timeline_events(TL, Es), length(Es, 1001)",
    );
    m
}

fn benches(c: &mut Criterion) {
    let mut m = thousand_events();
    // Each sample runs 1,000 queries in a failure-driven loop; the loop
    // alone is measured too, so per query = (loop with - loop alone) / 1000.
    let mut g = c.benchmark_group("holds on a 1,000-event timeline (1,000 queries)");
    g.bench_function("loop alone", |b| {
        b.iter(|| assert_holds(&mut m, "(between(1, 1000, _), true, fail ; true)"))
    });
    g.bench_function("holds(true, at(T), TL)", |b| {
        b.iter(|| {
            assert_holds(
                &mut m,
                "(between(1, 1000, K), T is K / 10 + 0.05, holds(true, at(T), '$timeline'(0)), fail ; true)",
            )
        })
    });
    g.bench_function("T is K / 10 + 0.05 alone", |b| {
        b.iter(|| {
            assert_holds(
                &mut m,
                "(between(1, 1000, K), T is K / 10 + 0.05, fail ; true)",
            )
        })
    });
    g.bench_function("loc(cup, P) in the current world", |b| {
        b.iter(|| assert_holds(&mut m, "(between(1, 1000, _), loc(cup, _), fail ; true)"))
    });
    g.bench_function("holds(loc(cup, P), at(T), TL)", |b| {
        b.iter(|| {
            assert_holds(
                &mut m,
                "(between(1, 1000, K), T is K / 10 + 0.05, holds(loc(cup, _), at(T), '$timeline'(0)), fail ; true)",
            )
        })
    });
    g.finish();

    // project_all: 16 projections, each a seeded plan that moves the cup
    // and checks stability three times (rapier, 0.5 s of simulated time).
    let mut p = engine().expect("engine");
    for goal in [
        "spawn(table, table, box(1.0, 0.8, 0.05), pose([0, 0, 0.725], [0, 0, 0, 1]), [static(true)])",
        "spawn(cup, cup, cylinder(0.04, 0.1), pose([0, 0, 0.8005], [0, 0, 0, 1]))",
        "assertz((bench_plan :- between(1, 3, _), X is random_float / 5, \
                  assert_pose(cup, pose([X, 0, 0.8005], [0, 0, 0, 1])), \
                  with_task(check, stable(cup)), '$emit_event'(checked(X)), \
                  '$advance_clock'(1.0), fail ; true))",
    ] {
        assert_holds(&mut p, goal);
    }
    let mut g = c.benchmark_group("project_all/4, 16 projections of 3 stability checks");
    g.sample_size(10);
    for threads in [1, 2] {
        g.bench_function(format!("threads({threads})"), |b| {
            b.iter(|| {
                assert_holds(
                    &mut p,
                    &format!("project_all(bench_plan, 16, [threads({threads}), seed(1)], L), length(L, 16)"),
                )
            })
        });
    }
    g.finish();
}

criterion_group!(timeline, benches);
criterion_main!(timeline);
