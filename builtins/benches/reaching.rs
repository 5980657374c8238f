//! Criterion benchmarks of the reaching predicates (issue 5) on the
//! project's own PR2 in kb/kitchen.pl: the robot turned to the table with
//! a cup 0.6 m in front of its base (the golden reach_reachable's scene).
//! `reachable/3` when the cup is reachable (goal: at most 0.2 ms) and when
//! the robot stands 3 m away, through Prolog and through the Rust API;
//! `blocking/3`; `look_at/2`; and `poses_for_reaching/3` to its first
//! valid pose.

#[path = "../tests/common/mod.rs"]
mod support;
use criterion::{criterion_group, criterion_main, Criterion};
use envision_builtins::embed::{engine, holds};
use envision_builtins::pose::Pose;
use envision_builtins::reaching::grasps::Grasp;
use envision_builtins::reaching::reach::{self, Arm};
use envision_builtins::world::snapshots::WorldState;
use envision_interpreter::library::system::Rng;
use envision_interpreter::{Atom, Machine};
use rapier3d::glamx::{DQuat, DVec3};
use std::hint::black_box;

fn run(m: &mut Machine, g: &str) {
    support::assert_holds(m, g)
}

/// The kitchen, the PR2 facing the table at (1.2, 0.25), a cup at
/// (1.2, -0.35) on the table.
fn scene() -> Machine {
    let mut m = engine().expect("engine");
    let kb = concat!(env!("CARGO_MANIFEST_DIR"), "/../kb/kitchen.pl");
    run(&mut m, &format!("consult('{kb}')"));
    run(
        &mut m,
        "set_pose(pr2, pose([1.2, 0.25, 0.0], [0.0, 0.0, -0.7071067811865476, 0.7071067811865476]))",
    );
    run(
        &mut m,
        "spawn_object(mug, cup, pose([1.2, -0.35, 0.8], [0.0, 0.0, 0.0, 1.0]))",
    );
    m
}

/// The cup's grasps of kb/grasps.pl, as Rust values.
fn cup_grasps() -> Vec<Grasp> {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    [
        ("front", DQuat::IDENTITY),
        ("left_side", DQuat::from_xyzw(0.0, 0.0, -s, s)),
        ("right_side", DQuat::from_xyzw(0.0, 0.0, s, s)),
    ]
    .into_iter()
    .map(|(n, q)| Grasp {
        name: Atom::new(n),
        pose: Pose::new(DVec3::ZERO, q),
        pre_offset: 0.1,
    })
    .collect()
}

fn benches(c: &mut Criterion) {
    let mut m = scene();
    c.bench_function("true (Prolog query overhead)", |b| {
        b.iter(|| black_box(holds(&mut m, "true").unwrap()))
    });
    c.bench_function("reachable(pr2, mug), reachable (Prolog query)", |b| {
        b.iter(|| black_box(holds(&mut m, "reachable(pr2, mug)").unwrap()))
    });
    c.bench_function("reachable(pr2, mug), 3 m away (Prolog query)", |b| {
        b.iter(|| {
            black_box(
                holds(
                    &mut m,
                    "assert_pose(pr2, pose([-1.8, -0.35, 0.0], [0, 0, 0, 1])), \\+ reachable(pr2, mug)",
                )
                .unwrap(),
            )
        })
    });

    let w = m.ext::<WorldState>().worlds[0].clone();
    let r = w.find_model(Atom::new("pr2")).expect("pr2");
    let o = w.find_object(Atom::new("mug")).expect("mug");
    let def = w.models[r].def.clone();
    let arms = vec![
        Arm::new(
            &def,
            Atom::new("left"),
            "torso_lift_link",
            "l_gripper_tool_frame",
        )
        .expect("left arm"),
        Arm::new(
            &def,
            Atom::new("right"),
            "torso_lift_link",
            "r_gripper_tool_frame",
        )
        .expect("right arm"),
    ];
    let gs = cup_grasps();
    let mut rng = Rng::seeded(1);
    c.bench_function("reach::reachable, reachable (Rust API)", |b| {
        b.iter(|| black_box(reach::reachable(&w, r, o, &arms, &gs, &mut rng)))
    });
    let mut far = w.clone();
    let md = far.model_mut(r);
    md.base = Pose::from_xyz(-1.8, -0.35, 0.0);
    md.update();
    c.bench_function("reach::reachable, 3 m away (Rust API)", |b| {
        b.iter(|| black_box(reach::reachable(&far, r, o, &arms, &gs, &mut rng)))
    });
    c.bench_function("blocking(pr2, mug, B) (Prolog query)", |b| {
        b.iter(|| black_box(holds(&mut m, "blocking(pr2, mug, _)").unwrap()))
    });
    c.bench_function("look_at(pr2, mug) (Prolog query)", |b| {
        b.iter(|| black_box(holds(&mut m, "look_at(pr2, mug)").unwrap()))
    });
    let mut k = 0u64;
    c.bench_function(
        "poses_for_reaching(pr2, mug, P), first valid pose (Prolog query)",
        |b| {
            b.iter(|| {
                k += 1;
                let g = format!("set_random(seed({k})), once(poses_for_reaching(pr2, mug, _))");
                black_box(holds(&mut m, &g).unwrap())
            })
        },
    );
}

criterion_group!(reaching, benches);
criterion_main!(reaching);
