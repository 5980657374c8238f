//! The knowledge base's own models and scene (`kb/models/pr2.urdf`,
//! `kb/models/kitchen.urdf`, `kb/kitchen.pl`), checked through the world
//! library itself. These were Python scripts beside the models
//! (`check_urdf.py`, `check_fk.py`'s hand checks, `check_scene.py`); the
//! comparison with the real PR2 is `ik_real_pr2.rs`.

mod common;

use envision_builtins::embed::{engine, holds, query};
use envision_builtins::world::urdf::{self, JointKind};
use envision_interpreter::Machine;
use std::path::PathBuf;

fn kb_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb")
}

/// Both models load without a warning, as trees with one root whose
/// limited joints have sensible limits and unit axes.
#[test]
fn kb_models_load_cleanly_with_sensible_joints() {
    for f in ["models/pr2.urdf", "models/kitchen.urdf"] {
        let mut warnings = Vec::new();
        let def = urdf::load(&kb_dir().join(f), &[], &mut warnings).expect(f);
        assert!(warnings.is_empty(), "{f}: {warnings:?}");
        // One root: every other link is the child of exactly one joint.
        let mut parents = vec![0; def.links.len()];
        for j in &def.joints {
            parents[j.child] += 1;
        }
        assert_eq!(parents[def.root], 0, "{f}");
        for (l, n) in parents.iter().enumerate() {
            if l != def.root {
                assert_eq!(*n, 1, "{f}: link {}", def.links[l].name.name());
            }
        }
        assert_eq!(
            def.order.len(),
            def.joints.len(),
            "{f}: a joint off the tree"
        );
        for j in &def.joints {
            let name = j.name.name();
            if matches!(j.kind, JointKind::Revolute | JointKind::Prismatic) {
                assert!(j.lower.is_finite() && j.upper.is_finite(), "{f}: {name}");
                assert!(j.lower <= j.upper, "{f}: {name}: {} > {}", j.lower, j.upper);
            }
            if !matches!(j.kind, JointKind::Fixed) {
                assert!((j.axis.length() - 1.0).abs() < 1e-9, "{f}: {name}");
            }
        }
    }
}

fn pr2_alone() -> Machine {
    let mut m = engine().expect("engine");
    let f = kb_dir().join("models/pr2.urdf");
    common::assert_holds(
        &mut m,
        &format!("load_urdf('{}', pr2, pose([0,0,0],[0,0,0,1]))", f.display()),
    );
    m
}

/// Joint values to set, a link, and where forward kinematics must put it.
type Case = (&'static [(&'static str, f64)], &'static str, [f64; 3]);

/// Forward kinematics of the kb PR2 against poses worked out by hand from
/// the PR2's published dimensions (shoulders 0.188 m off the centre line,
/// upper arm 0.4 m, forearm 0.321 m, tool frame 0.18 m beyond the wrist).
#[test]
fn kb_pr2_fk_matches_its_published_dimensions() {
    use std::f64::consts::FRAC_PI_2;
    let z0 = 0.051 + 0.739675; // base_footprint -> base_link -> torso_lift_link
    let reach = 0.1 + 0.4 + 0.321 + 0.18;
    let cases: &[Case] = &[
        (&[], "r_gripper_tool_frame", [-0.05 + reach, -0.188, z0]),
        (&[], "l_gripper_tool_frame", [-0.05 + reach, 0.188, z0]),
        (
            &[("torso_lift_joint", 0.33)],
            "l_gripper_tool_frame",
            [-0.05 + reach, 0.188, z0 + 0.33],
        ),
        (
            &[("r_elbow_flex_joint", -FRAC_PI_2)],
            "r_gripper_tool_frame",
            [-0.05 + 0.1 + 0.4, -0.188, z0 + 0.321 + 0.18],
        ),
        (
            &[("l_shoulder_pan_joint", FRAC_PI_2)],
            "l_gripper_tool_frame",
            [-0.05, 0.188 + reach, z0],
        ),
        (
            &[],
            "wide_stereo_optical_frame",
            [
                -0.05 - 0.01707 + 0.068 + 0.0232 + 0.045,
                0.03,
                z0 + 0.38145 + 0.0645 + 0.0501,
            ],
        ),
        (
            &[],
            "high_def_optical_frame",
            [
                -0.05 - 0.01707 + 0.068 + 0.0232 + 0.046457,
                -0.110,
                z0 + 0.38145 + 0.0645 + 0.0546,
            ],
        ),
    ];
    let mut m = pr2_alone();
    for (q, link, want) in cases {
        let set: String = q
            .iter()
            .map(|(j, v)| format!("assert_joint_state(pr2, {j}, {v}), "))
            .collect();
        let goal = format!("{set}link_pose(pr2, {link}, pose([X, Y, Z], _))");
        let got = query(&mut m, &goal, &["X", "Y", "Z"])
            .expect(&goal)
            .expect(&goal);
        for (k, w) in want.iter().enumerate() {
            let g = got[k].expect("a number");
            assert!((g - w).abs() < 1e-6, "{goal}: axis {k}: {g} vs {w}");
        }
    }
}

/// `kb/kitchen.pl`'s scene: each `scene_object/2` stands on its support
/// (`scene_check/0`) and touches nothing else; the robot, loaded clear of
/// the furniture, touches nothing of the kitchen.
#[test]
fn kitchen_scene_objects_stand_on_their_supports_and_the_robot_is_clear() {
    let mut m = engine().expect("engine");
    let kb = kb_dir().join("kitchen.pl");
    common::assert_holds(&mut m, &format!("consult('{}')", kb.display()));
    common::assert_holds(&mut m, "scene_check");
    common::assert_holds(
        &mut m,
        "forall(scene_object(O, S), (alias(S, R), \
           findall(X, contact(O, X), Xs), Xs == [R]))",
    );
    assert!(
        !holds(
            &mut m,
            "contact(A, B), A = link(pr2, _), B = link(kitchen, _)"
        )
        .expect("contact"),
        "the PR2 touches the kitchen"
    );
    // And the check can fail: a cup lifted off the counter.
    common::assert_holds(&mut m, "object_pose(cup, pose([X, Y, Z], Q)), Z1 is Z + 0.01, assert_pose(cup, pose([X, Y, Z1], Q)), \\+ scene_check");
}
