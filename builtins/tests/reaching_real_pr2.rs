//! The reaching predicates on the real PR2 (`../shared/data/robots/pr2.urdf`,
//! or `$ENVISION_DATA/robots/pr2.urdf`, meshes through its `packages`):
//! a cup that the project's own PR2 reaches (kb/models/pr2.urdf, the scene
//! of the golden reach_reachable) is reachable for the real one placed the
//! same way, 3 m away it is not, and the two models agree on which arms
//! reach cups at several distances. The IK's agreement itself is the
//! kinematics tests' (ik_real_pr2.rs). Without the data folder the test
//! says "skipped" and passes without checking.

mod common;

use envision_builtins::embed::{engine, holds};
use envision_interpreter::Machine;
use std::path::PathBuf;

fn data() -> Option<PathBuf> {
    common::shared_data(file!())
}

/// An engine with kb/grasps.pl, a robot loaded from `urdf` as `pr2` facing
/// -y at (0, 0.6), and cups on no support at (0, 0), (0.15, 0), (0, -0.1)
/// and (0, -2.4) (0.6, 0.62, 0.7 and 3 m from the base), at 0.8 m.
fn scene(urdf: &str) -> Machine {
    let mut m = engine().expect("engine");
    let kb = concat!(env!("CARGO_MANIFEST_DIR"), "/../kb/grasps.pl");
    assert!(holds(&mut m, &format!("consult('{kb}')")).unwrap());
    let g = format!(
        "load_urdf('{urdf}', pr2, pose([0.0, 0.6, 0.0], [0.0, 0.0, -0.7071067811865476, 0.7071067811865476]))"
    );
    assert!(holds(&mut m, &g).expect("the PR2 loads"), "{g}");
    for (n, x, y) in [
        ("c60", 0.0, 0.0),
        ("c62", 0.15, 0.0),
        ("c70", 0.0, -0.1),
        ("c300", 0.0, -2.4),
    ] {
        let g =
            format!("spawn({n}, cup, cylinder(0.04, 0.1), pose([{x}, {y}, 0.8], [0, 0, 0, 1]))");
        assert!(holds(&mut m, &g).unwrap(), "{g}");
    }
    m
}

/// The arms (`left` 1, `right` 2, both 3) that reach each cup.
fn arms(m: &mut Machine) -> Vec<u32> {
    ["c60", "c62", "c70", "c300"]
        .iter()
        .map(|c| {
            let mut k = 0;
            for (a, bit) in [("left", 1), ("right", 2)] {
                if holds(m, &format!("reachable_arm(pr2, {c}, {a})")).unwrap() {
                    k |= bit;
                }
            }
            k
        })
        .collect()
}

#[test]
fn real_pr2_reaches_what_the_kb_pr2_reaches() {
    let Some(d) = data() else {
        return;
    };
    std::env::set_var("ENVISION_PACKAGE_PATH", d.join("packages"));
    let own = concat!(env!("CARGO_MANIFEST_DIR"), "/../kb/models/pr2.urdf");
    let mut kb = scene(own);
    let mut real = scene(&d.join("robots/pr2.urdf").display().to_string());
    for m in [&mut kb, &mut real] {
        assert!(holds(m, "reachable(pr2, c60)").unwrap());
        assert!(!holds(m, "reachable(pr2, c300)").unwrap());
    }
    let (a, b) = (arms(&mut kb), arms(&mut real));
    println!("arms reaching (left 1, right 2): kb {a:?}, real {b:?}");
    assert_eq!(a, b);
    // Blocking runs on the real model's meshes too; what the arm can run
    // into here is only the other cups (c62 beside c60, c70 behind it).
    for m in [&mut kb, &mut real] {
        let ok = holds(
            m,
            "blocking(pr2, c60, B), forall(member(X, B), memberchk(X, [c62, c70]))",
        )
        .unwrap();
        assert!(ok);
    }
}
