//! Timelines end to end: `project_all/4` gives the same timeline, byte for
//! byte, from one thread and from two; a thousand projections over two
//! threads do not see each other's worlds; the SVG picture parses with a
//! real SVG renderer (resvg) and its task bars land where their times say.

mod common;

use common::assert_holds;
use envision_builtins::embed::{engine, query};
use envision_interpreter::Machine;
use std::path::PathBuf;

/// A scene and a plan with seeded noise, tasks, and a par/1.
const PLAN: &str = r#"
:- spawn(table, table, box(1.0, 0.8, 0.05), pose([0, 0, 0.725], [0, 0, 0, 1]), [static(true)]).
:- spawn(cup, cup, cylinder(0.04, 0.1), pose([0, 0, 0.8], [0, 0, 0, 1])).
:- spawn(plate, plate, cylinder(0.1, 0.02), pose([0.3, 0, 0.76], [0, 0, 0, 1])).

nudge(O) :-
    with_task(nudge(O),
      ( object_pose(O, pose([X0, Y, Z], Q)),
        D is random_float / 10,
        X is X0 + D,
        assert_pose(O, pose([X, Y, Z], Q)),
        '$emit_event'(moved(O, X0, X)),
        T is 0.5 + random_float,
        '$advance_clock'(T) )).

plan :- with_task(tidy, ( nudge(cup), par([nudge(cup), nudge(plate)]), nudge(plate) )).

one_move :-
    object_pose(cup, pose([X0, Y, Z], Q)),
    X is X0 + random_float,
    assert_pose(cup, pose([X, Y, Z], Q)),
    '$advance_clock'(1.0),
    '$emit_event'(moved(X0, X)).
"#;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("envision-timeline-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d.join(name)
}

fn scene() -> Machine {
    let mut m = engine().expect("engine");
    let f = tmp("plan.pl");
    std::fs::write(&f, PLAN).expect("write plan");
    assert_holds(&mut m, &format!("consult('{}')", f.display()));
    m
}

/// The JSON of each of `n` projections made with `threads` threads.
fn json_of(m: &mut Machine, n: usize, threads: usize) -> Vec<Vec<u8>> {
    let base = tmp(&format!("t{threads}"));
    let goal = format!(
        "project_all(plan, {n}, [threads({threads}), seed(11)], TLs), \
         forall(nth0(I, TLs, TL), (atom_concat('{}-', I, F), timeline_json(TL, F)))",
        base.display()
    );
    assert_holds(m, &goal);
    (0..n)
        .map(|i| std::fs::read(format!("{}-{i}", base.display())).expect("json written"))
        .collect()
}

#[test]
fn same_seed_same_timeline_bytes_from_one_and_from_two_threads() {
    let mut m = scene();
    let one = json_of(&mut m, 6, 1);
    let two = json_of(&mut m, 6, 2);
    assert_eq!(one, two);
    // The seeds differ between projections, so the timelines do too, and
    // each has its par branches' events and tasks.
    assert_ne!(one[0], one[1]);
    let text = String::from_utf8(one[0].clone()).expect("utf-8");
    assert!(text.contains("\"goal\": \"nudge(plate)\""), "{text}");
    assert!(text.contains("\"goal\": \"par\""), "{text}");
    assert_eq!(text.matches("moved(").count(), 4, "{text}");
    // A third run in the same engine gives the same bytes again.
    assert_eq!(json_of(&mut m, 6, 2), one);
}

#[test]
fn a_thousand_projections_over_two_threads_see_only_their_own_world() {
    let mut m = scene();
    // (object_pose/2 rounds to 1e-9 m.)
    // Every projection starts from the cup at x = 0 (none sees another's
    // move), its stored world after the move has the cup where its event
    // says, the 1000 draws are distinct, and the caller's cup never moved.
    let r = query(
        &mut m,
        "project_all(one_move, 1000, [threads(2)], TLs), length(TLs, N), \
         forall(member(TL, TLs), \
                ( timeline_events(TL, [0.0-start, 1.0-moved(X0, X)]), X0 =:= 0, \
                  holds(loc(cup, pose([X1|_], _)), at(1.0), TL), abs(X1 - X) < 1e-6, \
                  holds(loc(cup, pose([X2|_], _)), at(0.5), TL), X2 =:= 0 )), \
         findall(X, (member(TL, TLs), timeline_events(TL, [_, _-moved(_, X)])), Xs), \
         sort(Xs, S), length(S, Distinct), \
         object_pose(cup, pose([C|_], _))",
        &["N", "Distinct", "C"],
    )
    .expect("query runs");
    assert_eq!(r, Some(vec![Some(1000.0), Some(1000.0), Some(0.0)]));
}

#[test]
fn the_svg_parses_and_task_bars_land_at_their_times() {
    let mut m = scene();
    let f = tmp("timeline.svg");
    let goal = format!(
        "project(plan, [seed(4)], TL), nb_setval(tl, TL), \
         timeline_svg(TL, '{}', [flaws([flaw(slow, 0.5, [task-'$task'(1)])])])",
        f.display()
    );
    assert_holds(&mut m, &goal);
    let text = std::fs::read_to_string(&f).expect("svg written");
    let tree = resvg::usvg::Tree::from_str(&text, &resvg::usvg::Options::default())
        .expect("the SVG parses");
    let end = query(&mut m, "nb_getval(tl, TL), timeline_end(TL, E)", &["E"])
        .expect("end")
        .and_then(|v| v[0])
        .expect("a number");
    assert!(end > 1.0, "{end}");
    let scale = 900.0 / end;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(
        tree.size().width().ceil() as u32,
        tree.size().height().ceil() as u32,
    )
    .expect("pixmap");
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    let mut tasks = 0;
    for k in 0.. {
        let q = format!(
            "nb_getval(tl, TL), task_start('$task'({k}), S, TL), task_end('$task'({k}), E, TL)"
        );
        let Some(v) = query(&mut m, &q, &["S", "E"]).expect("task query") else {
            break;
        };
        let (s, e) = (v[0].expect("start"), v[1].expect("end"));
        let node = tree
            .node_by_id(&format!("task-{k}"))
            .unwrap_or_else(|| panic!("task-{k} in the SVG"));
        let b = node.abs_bounding_box();
        assert!(
            (b.x() as f64 - (60.0 + s * scale)).abs() < 0.01,
            "task {k} starts at {s} s: x {}",
            b.x()
        );
        assert!(
            (b.right() as f64 - (60.0 + e * scale)).abs() < 0.01,
            "task {k} ends at {e} s: right {}",
            b.right()
        );
        // The bar is drawn in the succeeded colour (#4c9a5a at 0.8 on
        // white) in its middle.
        if b.width() > 4.0 {
            let (px, py) = ((b.x() + b.width() / 2.0) as u32, (b.y() + 4.0) as u32);
            let c = pixmap.pixel(px, py).expect("inside the picture");
            assert!(
                c.green() > c.red() + 40 && c.green() > c.blue() + 40,
                "task {k} bar colour at ({px}, {py}): {c:?}"
            );
        }
        tasks += 1;
    }
    assert_eq!(tasks, 7, "top level, tidy, par and four nudges");
    // The flaw is marked in red at the end of the task it names.
    assert!(text.contains("flaw slow (severity 0.5)"), "{text}");
    let red = (0..pixmap.width())
        .flat_map(|x| (0..pixmap.height()).map(move |y| (x, y)))
        .filter(|&(x, y)| {
            pixmap
                .pixel(x, y)
                .is_some_and(|c| c.red() > 200 && c.green() < 80 && c.blue() < 80)
        })
        .count();
    assert!(red > 20, "red flaw marks drawn: {red} pixels");
}

#[test]
fn the_papers_scenario_projects_the_same_from_one_and_from_two_threads() {
    // kb/scenario.pl: the PR2 carries the cup to the table and the plate
    // to the counter (process modules, designators, plans, par-free).
    let mut m = engine().expect("engine");
    let kb = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/scenario.pl");
    assert_holds(&mut m, &format!("consult('{}')", kb.display()));
    let base = tmp("scenario");
    let mut runs = Vec::new();
    for threads in [1, 2] {
        let goal = format!(
            "project_all(scenario_plan, 4, [threads({threads}), seed(3)], TLs), \
             forall(nth0(I, TLs, TL), (atomic_list_concat(['{}', {threads}, '-', I], F), \
                                       timeline_json(TL, F)))",
            base.display()
        );
        assert_holds(&mut m, &goal);
        runs.push(
            (0..4)
                .map(|i| std::fs::read(format!("{}{threads}-{i}", base.display())).expect("json"))
                .collect::<Vec<_>>(),
        );
    }
    assert_eq!(runs[0], runs[1]);
    let text = String::from_utf8(runs[0][0].clone()).expect("utf-8");
    assert!(text.contains("object_attached(cup"), "{text}");
    assert!(text.contains("action_finished(navigation"), "{text}");
}

/// Not a check: draws the SVG named by `TIMELINE_SVG` to a PNG beside it,
/// to look at the layout (resvg is built here without text).
#[test]
#[ignore]
fn draw_an_svg_to_png() {
    let Ok(f) = std::env::var("TIMELINE_SVG") else {
        return;
    };
    let text = std::fs::read_to_string(&f).expect("svg");
    let tree =
        resvg::usvg::Tree::from_str(&text, &resvg::usvg::Options::default()).expect("parses");
    let mut pixmap = resvg::tiny_skia::Pixmap::new(
        tree.size().width().ceil() as u32,
        tree.size().height().ceil() as u32,
    )
    .expect("pixmap");
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    pixmap.save_png(format!("{f}.png")).expect("png written");
}
