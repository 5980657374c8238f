//! Worlds as managed values (issue 10, item 1): copies are copy-on-write
//! and never change their original, and the table of worlds reclaims what
//! backtracking makes unreachable while handles that escaped (findall
//! answers, thrown balls, asserted clauses, global variables) stay valid.

mod common;

use common::assert_holds;
use envision_builtins::embed::{engine, holds, query};
use envision_builtins::world::snapshots::WorldState;
use envision_interpreter::{Atom, Machine};
use std::path::PathBuf;

fn pr2_urdf() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../kb/models/pr2.urdf")
        .display()
        .to_string()
}

/// A table, a cup on it, and envision's own PR2 (kb/models).
fn scene() -> Machine {
    let mut m = engine().expect("engine");
    assert_holds(
        &mut m,
        "spawn(table, table, box(1.2, 1.0, 0.05), pose([0,0,0.725],[0,0,0,1]), [static(true)])",
    );
    assert_holds(
        &mut m,
        "spawn(cup, cup, cylinder(0.04, 0.1), pose([0.1,0.1,0.8005],[0,0,0,1]))",
    );
    assert_holds(
        &mut m,
        &format!("load_urdf('{}', pr2, pose([-1,0,0],[0,0,0,1]))", pr2_urdf()),
    );
    m
}

/// `world_statistics/1`'s counts: live, created, reclaimed, kept.
fn stats(m: &mut Machine) -> [i64; 4] {
    let v = query(
        m,
        "world_statistics([live(L), created(C), reclaimed(R), kept(K)])",
        &["L", "C", "R", "K"],
    )
    .expect("world_statistics/1 runs")
    .expect("world_statistics/1 succeeds");
    let n: Vec<i64> = v.iter().map(|x| x.expect("a number") as i64).collect();
    [n[0], n[1], n[2], n[3]]
}

fn live(m: &mut Machine) -> i64 {
    stats(m)[0]
}

/// Peak resident set of this process, kB (Linux).
fn peak_rss_kb() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let l = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    l.split_whitespace().nth(1)?.parse().ok()
}

#[test]
fn a_copy_shares_everything_until_written_and_a_write_copies_one_object() {
    let mut m = scene();
    let w0 = m.ext::<WorldState>().current_world().clone();
    let c = envision_builtins::world::snapshots::copy(&mut m, 0);
    let mut w1 = m.ext::<WorldState>().worlds[c].clone();
    // The copy is the same lists, not copies of them.
    assert!(std::sync::Arc::ptr_eq(&w0.objects, &w1.objects));
    assert!(std::sync::Arc::ptr_eq(&w0.models, &w1.models));
    let cup = w0.find_object(Atom::new("cup")).expect("cup");
    let table = w0.find_object(Atom::new("table")).expect("table");
    let pr2 = w0.find_model(Atom::new("pr2")).expect("pr2");
    w1.object_mut(cup).pose.t.z = 2.0;
    assert!(!w1.shares_object(&w0, cup), "the written object is copied");
    assert!(w1.shares_object(&w0, table), "the others stay shared");
    assert!(w1.shares_model(&w0, pr2), "the models stay shared");
    assert!((w0.objects[cup].pose.t.z - 0.8005).abs() < 1e-9);
    w1.model_mut(pr2).joints[0] = 0.3;
    assert!(!w1.shares_model(&w0, pr2));
    // The link tree and the shapes are never copied.
    assert!(std::sync::Arc::ptr_eq(
        &w0.models[pr2].def,
        &w1.models[pr2].def
    ));
    assert!(std::sync::Arc::ptr_eq(
        &w0.objects[cup].geometry,
        &w1.objects[cup].geometry
    ));
    assert_eq!(w0.models[pr2].joints[0], 0.0);
}

#[test]
fn a_copy_costs_the_same_however_many_copies_exist() {
    // Structural, not timed (the bench times it): the 1,000th copy still
    // shares the object and model lists with the original, so it copied
    // two pointers, whatever the number of copies before it.
    let mut m = scene();
    let ids: Vec<usize> = (0..1000)
        .map(|_| envision_builtins::world::snapshots::copy(&mut m, 0))
        .collect();
    let s = m.ext::<WorldState>();
    let w0 = s.worlds[0].clone();
    for &i in &ids {
        assert!(std::sync::Arc::ptr_eq(&w0.objects, &s.worlds[i].objects));
        assert!(std::sync::Arc::ptr_eq(&w0.models, &s.worlds[i].models));
    }
    // Plus the two clones held here and in the table.
    assert_eq!(std::sync::Arc::strong_count(&w0.objects), 1000 + 2);
}

#[test]
fn copies_never_change_the_original_poses_joints_attachments() {
    let mut m = scene();
    assert_holds(
        &mut m,
        "world_copy(_, W), with_world(W, (assert_pose(cup, pose([0.3,0.2,0.8005],[0,0,0,1])), \
         assert_joint_state(pr2, torso_lift_joint, 0.2), \
         attach(cup, pr2, r_gripper_tool_frame), \
         assert_pose(pr2, pose([-0.5,0,0],[0,0,0,1])))), \
         object_pose(cup, pose([X,Y,_],_)), abs(X - 0.1) < 1e-9, abs(Y - 0.1) < 1e-9, \
         joint_state(pr2, torso_lift_joint, J), J =:= 0.0, \
         object_pose(pr2, pose([BX,_,_],_)), BX =:= -1.0, \
         assert_pose(pr2, pose([-2,0,0],[0,0,0,1])), \
         object_pose(cup, pose([X2,_,_],_)), abs(X2 - 0.1) < 1e-9, \
         with_world(W, (object_pose(cup, pose([X1,_,_],_)), abs(X1 - 0.8) < 1e-6, \
                        joint_state(pr2, torso_lift_joint, J1), abs(J1 - 0.2) < 1e-9))",
    );
    // And the other way: writing the original after a copy leaves the copy.
    assert_holds(
        &mut m,
        "world_copy(_, W), assert_pose(cup, pose([0.4,0.1,0.8005],[0,0,0,1])), \
         set_joint_state(pr2, torso_lift_joint, 0.1), \
         with_world(W, (object_pose(cup, pose([X,_,_],_)), abs(X - 0.1) < 1e-9, \
                        joint_state(pr2, torso_lift_joint, J), J =:= 0.0))",
    );
}

#[test]
fn undo_of_assert_pose_after_a_copy_restores_the_copy_only() {
    let mut m = scene();
    assert_holds(
        &mut m,
        "world_copy(_, W), \
         ( with_world(W, assert_pose(cup, pose([0.5,0.5,0.8005],[0,0,0,1]))), fail ; true ), \
         with_world(W, (object_pose(cup, pose([X,_,_],_)), abs(X - 0.1) < 1e-9)), \
         with_world(W, assert_pose(cup, pose([0.2,0.1,0.8005],[0,0,0,1]))), \
         ( assert_pose(cup, pose([0.7,0.1,0.8005],[0,0,0,1])), fail ; true ), \
         object_pose(cup, pose([X0,_,_],_)), abs(X0 - 0.1) < 1e-9, \
         with_world(W, (object_pose(cup, pose([X1,_,_],_)), abs(X1 - 0.2) < 1e-9))",
    );
}

#[test]
fn a_failure_driven_loop_of_copies_keeps_the_table_bounded() {
    let mut m = scene();
    assert_eq!(live(&mut m), 1);
    assert_holds(
        &mut m,
        "( between(1, 100000, I), world_copy(_, W), \
           X is I / 1000000, with_world(W, assert_pose(cup, pose([X,0.1,0.8005],[0,0,0,1]))), \
           world_statistics([live(L)|_]), L > 2 -> fail ; true )",
    );
    let s = stats(&mut m);
    assert_eq!(s[0], 1, "only the initial world is alive: {s:?}");
    assert!(s[1] >= 100_001 && s[2] >= 100_000, "{s:?}");
    // Peak memory: a second loop ten times longer than a first one does
    // not raise the peak by more than a small constant (no growth per
    // copy: 100,000 leaked worlds of this scene would be tens of MB).
    let g = "( between(1, N, I), world_copy(_, W), X is I / 1000000, \
               with_world(W, (assert_pose(cup, pose([X,0.1,0.8005],[0,0,0,1])), \
                              assert_joint_state(pr2, torso_lift_joint, 0.1))), fail ; true )";
    assert_holds(&mut m, &g.replace('N', "10000"));
    let after_short = peak_rss_kb();
    assert_holds(&mut m, &g.replace('N', "100000"));
    let after_long = peak_rss_kb();
    if let (Some(a), Some(b)) = (after_short, after_long) {
        assert!(b <= a + 4096, "peak RSS grew from {a} kB to {b} kB");
    }
    assert_eq!(live(&mut m), 1);
}

#[test]
fn a_reclaimed_world_is_an_existence_error_not_another_world() {
    let mut m = scene();
    // Made and reclaimed within one query.
    assert_holds(
        &mut m,
        "( world_copy(_, '$world'(N)), nb_setval(probe, N), fail ; true ), \
         nb_getval(probe, N), world_copy(_, _), \
         catch(with_world('$world'(N), true), error(existence_error(world, '$world'(K)), _), true), \
         K == N",
    );
    // Made in one query, used in the next: the end of a query reclaims it.
    let n = query(&mut m, "world_copy(_, '$world'(N))", &["N"])
        .unwrap()
        .unwrap()[0]
        .unwrap() as i64;
    assert!(holds(
        &mut m,
        &format!(
            "catch(object_pose(cup, _) , _, fail), \
             catch(world_copy('$world'({n}), _), error(existence_error(world, '$world'({n})), world_copy/2), true)"
        )
    )
    .unwrap());
    // A later copy gets a new number, never the old one.
    let n2 = query(&mut m, "world_copy(_, '$world'(N))", &["N"])
        .unwrap()
        .unwrap()[0]
        .unwrap() as i64;
    assert!(n2 > n);
}

#[test]
fn a_handle_in_a_findall_answer_stays_valid_until_the_findall_is_undone() {
    let mut m = scene();
    assert_holds(
        &mut m,
        "findall(W, (between(1, 3, I), world_copy(_, W), X is I / 10, \
                     with_world(W, set_pose(cup, pose([X,0.1,0.8005],[0,0,0,1])))), [A, B, C]), \
         with_world(A, (object_pose(cup, pose([XA,_,_],_)), abs(XA - 0.1) < 1e-9)), \
         with_world(B, (object_pose(cup, pose([XB,_,_],_)), abs(XB - 0.2) < 1e-9)), \
         with_world(C, (object_pose(cup, pose([XC,_,_],_)), abs(XC - 0.3) < 1e-9)), \
         world_statistics([live(4)|_])",
    );
    // bagof/setof/aggregate_all are findall underneath.
    assert_holds(
        &mut m,
        "setof(W, I^(between(1, 2, I), world_copy(_, W)), [A, B]), \
         with_world(A, object_pose(cup, _)), with_world(B, object_pose(cup, _))",
    );
    // Backtracking over the findall reclaims them.
    assert_holds(
        &mut m,
        "( findall(W, (between(1, 50, _), world_copy(_, W)), Ws), length(Ws, 50), \
           world_statistics([live(51)|_]), fail ; true ), world_statistics([live(1)|_])",
    );
    // An exception inside the findall abandons its bag: the next findall
    // (or the end of the query) drops it, and the copies it carried go.
    assert_holds(
        &mut m,
        "catch(findall(W, (between(1, 5, I), world_copy(_, W), (I >= 5 -> throw(stop) ; true)), _), \
               stop, true), \
         world_statistics([live(5)|_]), findall(_, true, _), world_statistics([live(1)|_])",
    );
    assert_holds(
        &mut m,
        "( between(1, 1000, _), \
           catch(findall(W, (between(1, 3, I), world_copy(_, W), (I >= 3 -> throw(stop) ; true)), _), \
                 stop, true), fail ; true ), \
         findall(_, true, _), world_statistics([live(1)|_])",
    );
    assert_holds(
        &mut m,
        "catch(findall(W, (between(1, 3, I), world_copy(_, W), (I >= 3 -> throw(stop) ; true)), _), \
               stop, true)",
    );
    assert_eq!(
        live(&mut m),
        1,
        "the end of the query drops an abandoned bag"
    );
}

#[test]
fn a_handle_in_a_caught_ball_stays_valid() {
    let mut m = scene();
    assert_holds(
        &mut m,
        "catch((world_copy(_, W), with_world(W, set_pose(cup, pose([0.3,0.1,0.8005],[0,0,0,1]))), \
                throw(made(W))), made(V), true), \
         with_world(V, (object_pose(cup, pose([X,_,_],_)), abs(X - 0.3) < 1e-9)), \
         world_statistics([live(2)|_])",
    );
    assert_holds(
        &mut m,
        "( catch((world_copy(_, W), throw(made(W))), made(_), true), fail ; true ), \
         world_statistics([live(1)|_])",
    );
    // A ball that no catcher takes is dropped with its query.
    assert!(holds(&mut m, "world_copy(_, W), throw(made(W))").is_err());
    // (`embed::query` leaves the engine as the error left it; the toplevel
    // resets it, as here.)
    m.reset();
    assert_eq!(live(&mut m), 1);
}

#[test]
fn kept_handles_live_until_world_free() {
    let mut m = scene();
    assert_holds(
        &mut m,
        "( world_copy(_, W), with_world(W, set_pose(cup, pose([0.3,0.1,0.8005],[0,0,0,1]))), \
           assertz(saved(W)), fail ; true ), \
         ( world_copy(_, V), nb_setval(kept_world, V), fail ; true )",
    );
    // Across queries, too: asserted and nb_setval'd handles are kept.
    assert_eq!(stats(&mut m)[3], 3, "two kept copies and world 0");
    assert_holds(
        &mut m,
        "saved(W), with_world(W, (object_pose(cup, pose([X,_,_],_)), abs(X - 0.3) < 1e-9)), \
         nb_getval(kept_world, V), with_world(V, object_pose(cup, _))",
    );
    assert_holds(
        &mut m,
        "saved(W), world_free(W), nb_getval(kept_world, V), world_free(V), \
         catch(with_world(W, true), error(existence_error(world, W), _), true)",
    );
    assert_eq!(live(&mut m), 1);
    // The initial world and the current world cannot be freed.
    assert_holds(
        &mut m,
        "catch(world_free('$world'(0)), error(permission_error(free, world, '$world'(0)), world_free/1), true)",
    );
    assert_holds(
        &mut m,
        "world_copy(_, W), with_world(W, catch(world_free(W), error(permission_error(free, world, W), _), true))",
    );
    assert_holds(
        &mut m,
        "catch(world_free(_), error(instantiation_error, world_free/1), true), \
         catch(world_free(foo), error(type_error(world, foo), world_free/1), true)",
    );
}

/// The plan of the timeline goldens: a cup moved in three steps, each an
/// event and 1.5 s of projection time.
const PLAN: &str = "
step(X) :-
    with_task(move(cup, X),
              ( assert_pose(cup, pose([X, 0.1, 0.8005], [0, 0, 0, 1])),
                '$emit_event'(object_moved(cup, X)),
                '$advance_clock'(1.5) )).
plan :- with_task(slide(cup), ( step(0.1), step(0.2), step(0.3) )).
";

fn with_plan() -> Machine {
    let mut m = scene();
    envision_interpreter::library::load::load_text(&mut m, PLAN, "plan.pl").expect("plan loads");
    m
}

fn timelines(m: &mut Machine) -> envision_builtins::handles::TableStats {
    m.ext::<envision_builtins::timeline::TimelineState>()
        .table
        .stats()
}

#[test]
fn failure_driven_projections_keep_timelines_and_worlds_bounded() {
    let mut m = with_plan();
    let g = "( between(1, N, _), project(plan, TL), \
               holds(loc(cup, pose([X|_], _)), at(2.0), TL), abs(X - 0.1) < 1e-9, \
               holds(loc(cup, _), during(0, 4), TL), fail ; true )";
    assert_holds(&mut m, &g.replace('N', "300"));
    let after_short = peak_rss_kb();
    assert_holds(&mut m, &g.replace('N', "3000"));
    let after_long = peak_rss_kb();
    let t = timelines(&mut m);
    assert_eq!(t.live, 0, "{t:?}");
    assert_eq!(t.created, 3300);
    assert_eq!(live(&mut m), 1);
    if let (Some(a), Some(b)) = (after_short, after_long) {
        assert!(b <= a + 4096, "peak RSS grew from {a} kB to {b} kB");
    }
    // project_all/3's timelines are owned by the trail at its call.
    assert_holds(
        &mut m,
        "( between(1, 20, _), project_all(plan, 4, [threads(2)], TLs), length(TLs, 4), fail ; true )",
    );
    assert_eq!(timelines(&mut m).live, 0);
    assert_eq!(live(&mut m), 1);
}

#[test]
fn timeline_handles_escape_like_world_handles() {
    let mut m = with_plan();
    // In a findall answer: valid after the findall, with their snapshots.
    assert_holds(
        &mut m,
        "findall(TL, (between(1, 3, _), project(plan, TL)), TLs), length(TLs, 3), \
         forall(member(TL, TLs), (timeline_events(TL, Es), length(Es, 4), \
                                  holds(loc(cup, pose([X|_], _)), at(4.5), TL), abs(X - 0.3) < 1e-9))",
    );
    assert_eq!(timelines(&mut m).live, 0, "reclaimed with the query");
    // Reclaimed: an existence error, never another timeline.
    assert_holds(
        &mut m,
        "( project(plan, '$timeline'(N)), nb_setval(tl_number, N), fail ; true ), \
         nb_getval(tl_number, N), project(plan, _), \
         catch(timeline_events('$timeline'(N), _), error(existence_error(timeline, '$timeline'(N)), _), true)",
    );
    // Asserted: kept across queries until timeline_free/1.
    assert_holds(
        &mut m,
        "( project(plan, TL), assertz(kept_tl(TL)), fail ; true )",
    );
    assert_eq!(timelines(&mut m).live, 1);
    assert_holds(
        &mut m,
        "kept_tl(TL), timeline_events(TL, Es), length(Es, 4), timeline_free(TL)",
    );
    assert_eq!(timelines(&mut m).live, 0);
}
