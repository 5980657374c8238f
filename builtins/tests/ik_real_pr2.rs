//! Kinematics against the real PR2 (`../shared/data/robots/pr2.urdf`, or
//! `$ENVISION_DATA/robots/pr2.urdf`): its arm and head chains, forward
//! kinematics of the real and the project's own model (`kb/models/pr2.urdf`)
//! for the same joint values, and inverse kinematics solved on one model
//! and checked on the other. When the data folder is absent every test
//! here says "skipped" and passes without checking.

mod common;

use envision_builtins::kinematics::chain::Chain;
use envision_builtins::kinematics::head::{point_at, pointing_error, POINT_TOL};
use envision_builtins::kinematics::ik::{solve, IkMode, IkOptions};
use envision_builtins::pose::Pose;
use envision_builtins::world::objects::Model;
use envision_builtins::world::urdf::{self, ModelDef};
use envision_interpreter::library::system::Rng;
use envision_interpreter::Atom;
use rapier3d::glamx::{DQuat, DVec3};
use std::path::PathBuf;
use std::sync::{Arc, OnceLock};

fn data() -> Option<PathBuf> {
    common::shared_data(file!())
}

/// The real PR2, loaded once for all tests (its meshes take a while).
fn real() -> Option<Arc<ModelDef>> {
    static REAL: OnceLock<Option<Arc<ModelDef>>> = OnceLock::new();
    REAL.get_or_init(|| {
        let d = data()?;
        let mut w = Vec::new();
        let def = urdf::load(&d.join("robots/pr2.urdf"), &[d.join("packages")], &mut w)
            .expect("the real PR2 loads");
        Some(Arc::new(def))
    })
    .clone()
}

fn kb() -> Arc<ModelDef> {
    let f = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/models/pr2.urdf");
    Arc::new(urdf::load(&f, &[], &mut Vec::new()).expect("kb pr2 loads"))
}

macro_rules! need_real {
    () => {
        match real() {
            Some(d) => d,
            None => {
                return;
            }
        }
    };
}

const ARM: (&str, &str) = ("torso_lift_link", "r_gripper_tool_frame");

fn names(def: &ModelDef, c: &Chain) -> Vec<String> {
    c.joints
        .iter()
        .map(|&j| def.joints[j].name.name().to_string())
        .collect()
}

fn random_q(c: &Chain, rng: &mut Rng) -> Vec<f64> {
    envision_builtins::kinematics::ik::random_configuration(c, rng)
}

/// The PR2 of kb/kitchen.pl: at (-1, 0, 0) facing +y, torso lifted.
fn placed(def: &Arc<ModelDef>) -> Model {
    let mut m = Model::new(
        Atom::new("pr2"),
        def.clone(),
        Pose::new(
            DVec3::new(-1.0, 0.0, 0.0),
            DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2),
        ),
    );
    let torso = Chain::new(def, "base_footprint", "torso_lift_link").expect("torso");
    torso.write(&mut m, &[0.15]);
    m
}

#[test]
fn real_pr2_chains_match_the_kb_model_and_its_own_fk() {
    let real = need_real!();
    let kb = kb();
    for (b, t) in [
        ARM,
        ("torso_lift_link", "l_gripper_tool_frame"),
        ("torso_lift_link", "wide_stereo_optical_frame"),
    ] {
        let cr = Chain::new(&real, b, t).expect("real chain");
        let ck = Chain::new(&kb, b, t).expect("kb chain");
        assert_eq!(names(&real, &cr), names(&kb, &ck), "{b} -> {t}");
        assert_eq!(cr.continuous, ck.continuous);
        for k in 0..cr.dof() {
            if cr.lower[k].is_finite() {
                assert!((cr.lower[k] - ck.lower[k]).abs() < 1e-9);
                assert!((cr.upper[k] - ck.upper[k]).abs() < 1e-9);
            }
        }
        let mut mr = placed(&real);
        let mut mk = placed(&kb);
        let mut rng = Rng::seeded(11);
        let mut worst: (f64, f64) = (0.0, 0.0);
        for _ in 0..200 {
            let q = random_q(&cr, &mut rng);
            cr.write(&mut mr, &q);
            ck.write(&mut mk, &q);
            let pr = cr.tip_pose(&cr.base_pose(&mr), &q);
            let pk = ck.tip_pose(&ck.base_pose(&mk), &q);
            // The chain agrees with the real model's whole-tree FK ...
            let full = &mr.links[cr.tip_link];
            assert!(pr.distance(full) < 1e-9 && pr.angle_to(full) < 1e-7);
            // ... and with the kb model for the same joint values.
            worst.0 = worst.0.max(pr.distance(&pk));
            worst.1 = worst.1.max(pr.angle_to(&pk));
        }
        println!(
            "{b} -> {t}: real vs kb FK, worst {:.2e} m, {:.2e} rad",
            worst.0, worst.1
        );
        assert!(worst.0 < 1e-6 && worst.1 < 1e-6, "{worst:?}");
    }
}

/// IK solved on one model reaches the target on the other (the same
/// joint values applied to its own arm).
fn cross_check(from: &Arc<ModelDef>, to: &Arc<ModelDef>, mode: IkMode, n: usize) -> usize {
    let cf = Chain::new(from, ARM.0, ARM.1).expect("chain");
    let ct = Chain::new(to, ARM.0, ARM.1).expect("chain");
    let mut mf = placed(from);
    let mut mt = placed(to);
    let base_f = cf.base_pose(&mf);
    let opts = IkOptions {
        mode,
        ..IkOptions::default()
    };
    let mut gen = Rng::seeded(23);
    let mut rng = Rng::seeded(29);
    let seed = cf.read(&mf);
    let mut solved = 0;
    for _ in 0..n {
        let target = cf.tip_pose(&base_f, &random_q(&cf, &mut gen));
        let Some(s) = solve(&cf, &base_f, &target, &seed, &opts, &mut rng) else {
            continue;
        };
        solved += 1;
        cf.write(&mut mf, &s.q);
        ct.write(&mut mt, &s.q);
        // Applied through the model (whole-tree FK), on both.
        for (m, c) in [(&mf, &cf), (&mt, &ct)] {
            let got = m.links[c.tip_link];
            assert!(
                got.distance(&target) <= opts.pos_tol,
                "{}",
                got.distance(&target)
            );
            if mode == IkMode::Pose {
                assert!(got.angle_to(&target) <= opts.rot_tol);
            }
        }
    }
    solved
}

#[test]
fn ik_on_the_real_pr2_holds_on_the_kb_model_and_back() {
    let real = need_real!();
    let kb = kb();
    let n = 300;
    for mode in [IkMode::Pose, IkMode::Position] {
        let a = cross_check(&real, &kb, mode, n);
        let b = cross_check(&kb, &real, mode, n);
        println!("{mode:?}: real -> kb {a}/{n}, kb -> real {b}/{n}");
        assert!(a * 1000 >= n * 995 && b * 1000 >= n * 995, "{a} {b}");
    }
}

#[test]
fn real_pr2_head_points_at_the_kitchen_cup() {
    let real = need_real!();
    let head = Chain::new(&real, "torso_lift_link", "wide_stereo_optical_frame").unwrap();
    let m = placed(&real);
    let base = head.base_pose(&m);
    let cup = DVec3::new(-1.2, 1.62, 0.93);
    let q = point_at(&head, &base, cup, &head.read(&m)).expect("the cup is in front");
    assert!(pointing_error(&head, &base, cup, &q) <= POINT_TOL);
    // The same angles point the kb model's camera there too.
    let kb = kb();
    let hk = Chain::new(&kb, "torso_lift_link", "wide_stereo_optical_frame").unwrap();
    let bk = hk.base_pose(&placed(&kb));
    assert!(pointing_error(&hk, &bk, cup, &q) <= POINT_TOL);
}
