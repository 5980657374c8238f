//! Criterion benchmarks of timelines (issue 10): `holds(Occasion, at(T),
//! TL)` on a 1,000-event timeline against the same occasion asked of the
//! current world (the difference is what holds costs: the binary search,
//! the world switch and the meta-call), and `project_all/4` of 8
//! projections of the paper's scenario on one thread and on two (the
//! speed-up).

#[path = "../tests/common/mod.rs"]
mod support;
use criterion::{criterion_group, criterion_main, Criterion};
use envision_builtins::embed::engine;
use envision_interpreter::Machine;
use support::assert_holds;

/// A table, a cup, and a 1,000-event timeline of the cup sliding along the
/// table, one event every 0.1 s, kept in the global variable `tl` (so that
/// the end of the query that made it does not reclaim it).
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
         nb_setval(tl, TL), timeline_events(TL, Es), length(Es, 1001)",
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
                "nb_getval(tl, TL), (between(1, 1000, K), T is K / 10 + 0.05, holds(true, at(T), TL), fail ; true)",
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
                "nb_getval(tl, TL), (between(1, 1000, K), T is K / 10 + 0.05, holds(loc(cup, _), at(T), TL), fail ; true)",
            )
        })
    });
    g.finish();

    // project_all: 8 projections of the paper's scenario (kb/scenario.pl:
    // the PR2 carries the cup to the table and the plate to the counter).
    let mut p = engine().expect("engine");
    let kb = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/scenario.pl");
    assert_holds(&mut p, &format!("consult('{}')", kb.display()));
    let mut g = c.benchmark_group("project_all/4, 8 projections of the scenario");
    g.sample_size(10);
    for threads in [1, 2] {
        g.bench_function(format!("threads({threads})"), |b| {
            b.iter(|| {
                assert_holds(
                    &mut p,
                    &format!(
                        "project_all(scenario_plan, 8, [threads({threads}), seed(1)], L), length(L, 8)"
                    ),
                )
            })
        });
    }
    g.finish();
}

criterion_group!(timeline, benches);
criterion_main!(timeline);
