//! The paper's scenario (issue 10, item 9; kb/scenario.pl): of N = 20
//! projections of carrying the cup to the table and the plate to the
//! counter, the best by plan_cost/2 (kb/flaws.pl) has no object_occluded and
//! no object_blocking flaw (nor a failed task), and drives less than the
//! mean of the 20; the real run, resolving the cup's destination after
//! best_projection/3, gets the best timeline's solution first. A put-down
//! location for the cup in front of the plate gives one of the two flaws.

mod common;

use common::assert_holds;
use envision_builtins::embed::{engine, query};
use envision_interpreter::Machine;
use std::path::PathBuf;

fn scene() -> Machine {
    let mut m = engine().expect("engine");
    let kb = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/scenario.pl");
    assert_holds(&mut m, &format!("consult('{}')", kb.display()));
    assert_holds(&mut m, "set_physics_flag(renderer, cpu)");
    m
}

/// The driving distance of a timeline held in global `tls` at index I
/// (0 when it did not drive).
const METRES: &str = "(with_timeline(TL, flaw(driving_distance, _, [metres(D)])) -> true ; D = 0)";

#[test]
fn best_of_twenty_has_no_occlusion_or_blocking_and_drives_less_than_the_mean() {
    let mut m = scene();
    // The same seeds for project_all/3 and for best_projection/3.
    let g = format!(
        "set_random(seed(11)), project_all(scenario_plan, 20, TLs), \
         findall(D, (member(TL, TLs), {METRES}), Ds), sum_list(Ds, S), length(Ds, N), \
         Mean is S / N, \
         findall(TL, (member(TL, TLs), flaws(TL, Fs), \
                      member(flaw(F, _, _), Fs), memberchk(F, [object_occluded, object_blocking])), Bad0), \
         sort(Bad0, Bad), length(Bad, NBad), \
         set_random(seed(11)), best_projection(scenario_plan, 20, TL), {METRES}, Best = D, \
         flaws(TL, BFs), \
         ((member(flaw(F2, _, _), BFs), memberchk(F2, [object_occluded, object_blocking, task_failed])) \
           -> Clean = 0 ; Clean = 1), \
         cup_destination(Dg), timeline_designators(TL, Ps), memberchk(Dg-Sol, Ps), \
         once(resolve(Dg, P)), (P == Sol -> Same = 1 ; Same = 0)"
    );
    let got = query(&mut m, &g, &["N", "Mean", "Best", "Clean", "Same", "NBad"])
        .expect("no error")
        .expect("the query succeeds");
    let v: Vec<f64> = got.into_iter().map(|x| x.expect("a number")).collect();
    eprintln!(
        "20 projections: mean drive {:.3} m, best {:.3} m, {} with an occlusion or a blocking",
        v[1], v[2], v[5]
    );
    assert_eq!(v[0], 20.0);
    assert_eq!(v[3], 1.0, "the best projection has no critical flaw");
    assert!(v[2] < v[1], "best drives {} m, mean {} m", v[2], v[1]);
    assert_eq!(
        v[4], 1.0,
        "resolve/2 gives the best timeline's solution first"
    );
}

#[test]
fn cup_in_front_of_the_plate_is_a_flaw() {
    let mut m = scene();
    let g = "cup_in_front_of_plate(L), project(scenario_plan(L), [seed(1)], TL), flaws(TL, Fs), \
             findall(F, (member(flaw(F, _, _), Fs), memberchk(F, [object_occluded, object_blocking])), Xs), \
             length(Xs, N)";
    let got = query(&mut m, g, &["N"])
        .expect("no error")
        .expect("succeeds");
    assert!(got[0].expect("number") >= 1.0);
}
