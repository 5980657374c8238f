//! Benchmarks of the kinematics library (issue 5): inverse kinematics of
//! the project's PR2 right arm (`torso_lift_link` to `r_gripper_tool_frame`,
//! 7 joints) for targets from forward kinematics of random joint
//! configurations within the limits (seeded), full pose and position only;
//! a target 3 m away; a reachable position with an unreachable
//! orientation (the full restart budget); forward kinematics; head
//! pointing.
//!
//! Before criterion runs, a pass over `IK_TARGETS` targets (default 10000)
//! prints the success rate and the distribution of single solve times
//! (each timed with `Instant`), which is what BENCHMARKS.md quotes.

use criterion::{criterion_group, criterion_main, Criterion};
use envision_builtins::kinematics::chain::Chain;
use envision_builtins::kinematics::head::point_at;
use envision_builtins::kinematics::ik::{solve, solve_with_stats, IkMode, IkOptions, IkStats};
use envision_builtins::pose::Pose;
use envision_builtins::world::objects::Model;
use envision_builtins::world::urdf;
use envision_interpreter::library::system::Rng;
use envision_interpreter::Atom;
use rapier3d::glamx::{DQuat, DVec3};
use std::hint::black_box;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

struct Setup {
    arm: Chain,
    head: Chain,
    base: Pose,
    head_base: Pose,
}

/// The kb PR2 as in kb/kitchen.pl: at (-1, 0, 0) facing +y, torso at 0.1.
fn setup() -> Setup {
    let f = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/models/pr2.urdf");
    let def = Arc::new(urdf::load(&f, &[], &mut Vec::new()).expect("kb pr2"));
    let arm = Chain::new(&def, "torso_lift_link", "r_gripper_tool_frame").expect("arm");
    let head = Chain::new(&def, "torso_lift_link", "wide_stereo_optical_frame").expect("head");
    let torso = Chain::new(&def, "base_footprint", "torso_lift_link").expect("torso");
    let mut model = Model::new(
        Atom::new("pr2"),
        def.clone(),
        Pose::new(
            DVec3::new(-1.0, 0.0, 0.0),
            DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2),
        ),
    );
    torso.write(&mut model, &[0.1]);
    Setup {
        base: arm.base_pose(&model),
        head_base: head.base_pose(&model),
        arm,
        head,
    }
}

fn random_q(c: &Chain, rng: &mut Rng) -> Vec<f64> {
    envision_builtins::kinematics::ik::random_configuration(c, rng)
}

fn targets(s: &Setup, n: usize, seed: u64) -> Vec<Pose> {
    let mut g = Rng::seeded(seed);
    (0..n)
        .map(|_| s.arm.tip_pose(&s.base, &random_q(&s.arm, &mut g)))
        .collect()
}

/// This thread's CPU time so far, seconds (Linux; `None` elsewhere): a
/// mean over a pass that the scheduler's preemptions on a busy machine do
/// not inflate, unlike wall-clock times.
fn thread_cpu() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn percentile(v: &[f64], p: f64) -> f64 {
    v[((v.len() - 1) as f64 * p).round() as usize]
}

/// The printed pass: success rate and single-solve time distribution.
fn report(s: &Setup, mode: IkMode, restarts: usize, n: usize) {
    let opts = IkOptions {
        mode,
        restarts,
        remember: false,
        ..IkOptions::default()
    };
    let zero = vec![0.0; s.arm.dof()];
    let mut rng = Rng::seeded(1);
    let mut st = IkStats::default();
    let mut times = Vec::with_capacity(n);
    let mut ok_times = Vec::with_capacity(n);
    let mut ok = 0;
    let targets = targets(s, n, 42);
    let cpu0 = thread_cpu();
    for t in targets {
        let t0 = Instant::now();
        let r = solve_with_stats(&s.arm, &s.base, &t, &zero, &opts, &mut rng, &mut st);
        let dt = t0.elapsed().as_secs_f64() * 1e6;
        times.push(dt);
        if r.is_some() {
            ok += 1;
            ok_times.push(dt);
        }
    }
    let cpu = match (cpu0, thread_cpu()) {
        (Some(a), Some(b)) => format!("{:.1}", (b - a) * 1e6 / n as f64),
        _ => "n/a".to_string(),
    };
    times.sort_by(f64::total_cmp);
    ok_times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / n as f64;
    println!(
        "IK {mode:?}, {restarts} restarts: {ok}/{n} solved ({:.2} %); solve time µs: median {:.1}, mean {:.1} (CPU {cpu}), p90 {:.1}, p99 {:.1}, max {:.1}; solved ones median {:.1}; per solve {:.2} attempts, {:.1} iterations",
        100.0 * ok as f64 / n as f64,
        percentile(&times, 0.5),
        mean,
        percentile(&times, 0.9),
        percentile(&times, 0.99),
        times[n - 1],
        percentile(&ok_times, 0.5),
        st.attempts as f64 / n as f64,
        st.iters as f64 / n as f64,
    );
}

/// The first of seeded random poses (positions in the reach sphere,
/// orientations uniform) that passes `pose_within_reach` and that 64
/// restarts do not solve.
fn hard_target(s: &Setup) -> Pose {
    let (centre, r) = s.arm.reach();
    let centre = s.base.apply(centre);
    let mut g = Rng::seeded(99);
    let opts = IkOptions {
        restarts: 64,
        remember: false,
        ..IkOptions::default()
    };
    loop {
        let mut u = || 2.0 * g.float() - 1.0;
        let p = centre + DVec3::new(u(), u(), u()) * r;
        let q = DQuat::from_xyzw(u(), u(), u(), u()).normalize();
        let t = Pose::new(p, q);
        if s.arm.pose_within_reach(&s.base, &t, 0.01, 0.1)
            && solve(&s.arm, &s.base, &t, &[0.0; 7], &opts, &mut Rng::seeded(1)).is_none()
        {
            return t;
        }
    }
}

fn benches(c: &mut Criterion) {
    let s = setup();
    let n = std::env::var("IK_TARGETS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10000);
    let r = IkOptions::default().restarts;
    report(&s, IkMode::Pose, r, n);
    report(&s, IkMode::Position, r, n);
    report(&s, IkMode::Pose, 2 * r, n);

    let zero = vec![0.0; 7];
    let pool = targets(&s, 1000, 7);
    for (name, mode) in [
        ("ik full pose, reachable (PR2 right arm)", IkMode::Pose),
        (
            "ik position only, reachable (PR2 right arm)",
            IkMode::Position,
        ),
    ] {
        let opts = IkOptions {
            mode,
            remember: false,
            ..IkOptions::default()
        };
        let mut rng = Rng::seeded(3);
        let mut i = 0;
        c.bench_function(name, |b| {
            b.iter(|| {
                i = (i + 1) % pool.len();
                black_box(solve(&s.arm, &s.base, &pool[i], &zero, &opts, &mut rng))
            })
        });
    }
    let opts = IkOptions::default();
    let mut rng = Rng::seeded(3);
    let far = Pose::new(s.base.t + DVec3::new(0.0, 3.0, 0.0), DQuat::IDENTITY);
    c.bench_function("ik unreachable, 3 m away", |b| {
        b.iter(|| black_box(solve(&s.arm, &s.base, &far, &zero, &opts, &mut rng)))
    });
    // Stretched straight out with the gripper turned back: the tip within
    // reach, the wrist not (refused by the bound, no iteration).
    let straight = s.arm.tip_pose(&s.base, &zero);
    let twisted = Pose::new(
        straight.t,
        straight.q * DQuat::from_rotation_z(std::f64::consts::PI),
    );
    c.bench_function("ik unreachable orientation, wrist out of reach", |b| {
        b.iter(|| black_box(solve(&s.arm, &s.base, &twisted, &zero, &opts, &mut rng)))
    });
    // A pose that passes both reach bounds but has no solution within the
    // limits: every attempt runs (the worst case of the default budget).
    let hard = hard_target(&s);
    c.bench_function("ik unreachable within the reach bounds", |b| {
        b.iter(|| black_box(solve(&s.arm, &s.base, &hard, &zero, &opts, &mut rng)))
    });
    let q = [-0.3, 0.2, -0.5, -1.0, 0.5, -0.6, 1.0];
    c.bench_function("fk tip pose (PR2 right arm)", |b| {
        b.iter(|| black_box(s.arm.tip_pose(&s.base, black_box(&q))))
    });
    let cup = DVec3::new(-1.2, 1.62, 0.93);
    c.bench_function("head point_at the kitchen cup", |b| {
        b.iter(|| black_box(point_at(&s.head, &s.head_base, cup, &[0.0, 0.0])))
    });
    // Straight behind the robot: outside the pan range, every start runs.
    let behind = s.head_base.apply(DVec3::new(-2.0, 0.0, 0.0));
    assert!(point_at(&s.head, &s.head_base, behind, &[0.0, 0.0]).is_none());
    c.bench_function("head point_at straight behind (None)", |b| {
        b.iter(|| black_box(point_at(&s.head, &s.head_base, behind, &[0.0, 0.0])))
    });
}

criterion_group!(kinematics, benches);
criterion_main!(kinematics);
