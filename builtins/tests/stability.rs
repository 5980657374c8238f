//! `stable/1,2` where things rest (issue 9, items 0 and 0b).
//!
//! A grid of shapes (cylinders, boxes, a sphere; flat and tall), places on
//! a support's top face (the middle, symmetric spots, corners, edges,
//! overhanging with the centre of mass inside) and turns about z, on
//! static boxes (one of them turned) and on URDF links (a board and a
//! disc), with the negative cases beside them: over the edge, tilted onto
//! an edge, in the air. Every case is decided twice, by simulation alone
//! and by `stable` (which proves the clear cases without simulating), and
//! both must give the expected answer. Scenes are written the way KBs
//! write them: round coordinates, objects set exactly on the face.

use envision_builtins::embed::{assert_holds, engine, holds};
use envision_builtins::physics;
use envision_builtins::pose::Pose;
use envision_builtins::world::snapshots::WorldState;
use envision_builtins::world::World;
use envision_interpreter::Machine;
use rapier3d::glamx::{DQuat, DVec3};

/// A shape of the grid: its term, its half height standing upright, the
/// radius of a circle around its footprint (for a sphere: how far inside
/// an edge its contact point stays at the edge places), and whether it is
/// a sphere.
struct Shape {
    name: &'static str,
    term: &'static str,
    half_height: f64,
    reach: f64,
    /// Half extents across, for the height of a tilt about x.
    half_y: f64,
    sphere: bool,
}

const SHAPES: &[Shape] = &[
    Shape {
        name: "cup",
        term: "cylinder(0.04, 0.1)",
        half_height: 0.05,
        reach: 0.04,
        half_y: 0.04,
        sphere: false,
    },
    Shape {
        name: "plate",
        term: "cylinder(0.1, 0.02)",
        half_height: 0.01,
        reach: 0.1,
        half_y: 0.1,
        sphere: false,
    },
    Shape {
        name: "bottle",
        term: "cylinder(0.03, 0.25)",
        half_height: 0.125,
        reach: 0.03,
        half_y: 0.03,
        sphere: false,
    },
    Shape {
        name: "carton",
        term: "box(0.06, 0.06, 0.08)",
        half_height: 0.04,
        reach: 0.0425,
        half_y: 0.03,
        sphere: false,
    },
    Shape {
        name: "tray",
        term: "box(0.2, 0.15, 0.02)",
        half_height: 0.01,
        reach: 0.125,
        half_y: 0.075,
        sphere: false,
    },
    Shape {
        name: "tower",
        term: "box(0.05, 0.05, 0.3)",
        half_height: 0.15,
        reach: 0.0354,
        half_y: 0.025,
        sphere: false,
    },
    Shape {
        name: "ball",
        term: "sphere(0.05)",
        half_height: 0.05,
        reach: 0.02,
        half_y: 0.05,
        sphere: true,
    },
];

/// A horizontal top face: its centre frame (z up), its half sizes (a disc
/// when `radius` is set).
struct Face {
    name: &'static str,
    frame: Pose,
    half: (f64, f64),
    radius: Option<f64>,
}

const URDF: &str = r#"<?xml version="1.0"?>
<robot name="shelf">
  <link name="base"/>
  <link name="board">
    <collision><origin xyz="0 0 0.5"/><geometry><box size="0.6 0.4 0.04"/></geometry></collision>
  </link>
  <link name="disc">
    <collision><geometry><cylinder radius="0.2" length="0.04"/></geometry></collision>
  </link>
  <joint name="board_joint" type="fixed">
    <parent link="base"/><child link="board"/><origin xyz="0 0 0"/>
  </joint>
  <joint name="disc_joint" type="fixed">
    <parent link="base"/><child link="disc"/><origin xyz="1 0 0.3"/>
  </joint>
</robot>
"#;

fn yaw(a: f64) -> DQuat {
    DQuat::from_rotation_z(a)
}

fn pose_term(p: &Pose) -> String {
    format!(
        "pose([{},{},{}],[{},{},{},{}])",
        p.t.x, p.t.y, p.t.z, p.q.x, p.q.y, p.q.z, p.q.w
    )
}

/// The scene: the PyBullet anchor's table, a turned table, and a shelf
/// model (turned too) with a board link and a disc link; one object of
/// each grid shape, parked far away.
fn scene() -> (Machine, Vec<Face>) {
    let mut m = engine().expect("engine");
    assert_holds(
        &mut m,
        "spawn(table, table, box(1.0, 0.8, 0.75), pose([0,0,0.375],[0,0,0,1]), [static(true)])",
    );
    let turned = Pose::new(DVec3::new(3.0, 0.0, 0.7), yaw(0.5));
    assert_holds(
        &mut m,
        &format!(
            "spawn(side, table, box(0.6, 0.4, 0.05), {}, [static(true)])",
            pose_term(&turned)
        ),
    );
    let dir = std::env::temp_dir().join(format!("envision-stability-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let urdf = dir.join("shelf.urdf");
    std::fs::write(&urdf, URDF).expect("write urdf");
    let base = Pose::new(DVec3::new(-3.0, 1.0, 0.0), yaw(0.3));
    assert_holds(
        &mut m,
        &format!(
            "load_urdf('{}', shelf, {})",
            urdf.display(),
            pose_term(&base)
        ),
    );
    for (k, s) in SHAPES.iter().enumerate() {
        assert_holds(
            &mut m,
            &format!(
                "spawn({}, thing, {}, {}, [mass(0.2)])",
                s.name,
                s.term,
                pose_term(&parked(k))
            ),
        );
    }
    let faces = vec![
        Face {
            name: "anchor table",
            frame: Pose::from_xyz(0.0, 0.0, 0.75),
            half: (0.5, 0.4),
            radius: None,
        },
        Face {
            name: "turned table",
            frame: turned.compose(&Pose::from_xyz(0.0, 0.0, 0.025)),
            half: (0.3, 0.2),
            radius: None,
        },
        Face {
            name: "board link",
            frame: base.compose(&Pose::from_xyz(0.0, 0.0, 0.52)),
            half: (0.3, 0.2),
            radius: None,
        },
        Face {
            name: "disc link",
            frame: base.compose(&Pose::from_xyz(1.0, 0.0, 0.32)),
            half: (0.2, 0.2),
            radius: Some(0.2),
        },
    ];
    (m, faces)
}

/// One case of the grid.
struct Case {
    what: String,
    shape: usize,
    pose: Pose,
    stable: bool,
}

/// The places of a face for a shape: (label, u, v, expected stable).
fn places(f: &Face, s: &Shape) -> Vec<(&'static str, f64, f64, bool)> {
    let (hx, hy) = f.half;
    let r = s.reach;
    let mut v = vec![
        ("middle", 0.0, 0.0, true),
        ("half way along x", hx / 2.0, 0.0, true),
        ("half way along y", 0.0, hy / 2.0, true),
        ("a symmetric spot", -hx / 2.0, -hy / 2.0, true),
    ];
    match f.radius {
        None => {
            v.push(("a corner", hx - r - 0.01, hy - r - 0.01, true));
            v.push((
                "the opposite corner",
                -(hx - r - 0.01),
                -(hy - r - 0.01),
                true,
            ));
            v.push(("at the edge", hx - r, 0.0, true));
            v.push(("at the other edge", 0.0, -(hy - r), true));
        }
        Some(rad) => {
            let d = (rad - r - 0.01) / std::f64::consts::SQRT_2;
            v.push(("near the rim", d, d, true));
            v.push(("at the rim", -(rad - r), 0.0, true));
        }
    }
    let edge = f.radius.unwrap_or(hx);
    if !s.sphere {
        // The centre of mass 0.3 of the footprint inside the edge: the
        // base overhangs, the object stays.
        v.push(("overhanging the edge", edge - 0.3 * r, 0.0, true));
    }
    // The centre of mass beyond the edge: it falls.
    v.push(("over the edge", edge + 0.3 * r.max(0.03), 0.0, false));
    v
}

fn grid(faces: &[Face]) -> Vec<Case> {
    let mut out = Vec::new();
    for f in faces {
        for (k, s) in SHAPES.iter().enumerate() {
            for (place, u, v, ok) in places(f, s) {
                for turn in [
                    0.0,
                    0.3,
                    std::f64::consts::FRAC_PI_4,
                    std::f64::consts::FRAC_PI_2,
                ] {
                    // The footprint's circle keeps a turned box inside.
                    let local = Pose::new(DVec3::new(u, v, s.half_height), yaw(turn));
                    out.push(Case {
                        what: format!("{} on the {}, {place}, turned {turn:.2}", s.name, f.name),
                        shape: k,
                        pose: f.frame.compose(&local),
                        stable: ok,
                    });
                }
            }
            // In the air above the middle: it falls.
            let air = Pose::new(DVec3::new(0.0, 0.0, s.half_height + 0.05), yaw(0.3));
            out.push(Case {
                what: format!("{} above the {}, in the air", s.name, f.name),
                shape: k,
                pose: f.frame.compose(&air),
                stable: false,
            });
            // Tilted 0.3 rad about x onto an edge: it falls back flat (a
            // ball is the same ball turned: it stays).
            let t = 0.3f64;
            let h = s.half_y * t.sin() + s.half_height * t.cos();
            let h = if s.sphere { s.half_height } else { h };
            let tilt = Pose::new(DVec3::new(0.0, 0.0, h), DQuat::from_rotation_x(t));
            out.push(Case {
                what: format!("{} on the {}, tilted onto an edge", s.name, f.name),
                shape: k,
                pose: f.frame.compose(&tilt),
                stable: s.sphere,
            });
        }
    }
    out
}

/// Where shape `k` waits between cases: far from everything.
fn parked(k: usize) -> Pose {
    Pose::from_xyz(50.0 + 2.0 * k as f64, 50.0, 1.0)
}

fn current(m: &mut Machine) -> World {
    let s = m.ext::<WorldState>();
    s.worlds[s.current].clone()
}

/// Put shape `k` at `p` in the current world; its object index.
fn place(m: &mut Machine, k: usize, p: &Pose) -> usize {
    assert_holds(
        m,
        &format!("set_pose({}, {})", SHAPES[k].name, pose_term(p)),
    );
    let w = current(m);
    w.objects
        .iter()
        .position(|o| o.name.name() == SHAPES[k].name)
        .expect("object")
}

/// The issue's scene, written the way a KB writes it: the cup set exactly
/// on the middle of the table's top face is stable.
#[test]
fn a_cup_set_on_the_middle_of_a_table_is_stable() {
    let mut m = engine().expect("engine");
    assert_holds(
        &mut m,
        "spawn(table, table, box(1.0, 0.8, 0.75), pose([0,0,0.375],[0,0,0,1]), [static(true)])",
    );
    assert_holds(
        &mut m,
        "spawn(cup, cup, cylinder(0.04, 0.1), pose([0,0,0.8],[0,0,0,1]), [mass(0.2)])",
    );
    assert_holds(
        &mut m,
        "spawn(ball, ball, sphere(0.05), pose([0.3,0,1.5],[0,0,0,1]), [mass(0.1)])",
    );
    assert!(holds(&mut m, "stable(cup)").unwrap());
    assert!(!holds(&mut m, "stable(ball)").unwrap());
    let w = current(&mut m);
    assert!(physics::clearly_stable(&w, 1, 0.5));
    assert!(physics::clearly_falls(&w, 2, 0.5));
    assert!(!physics::stable_by_simulation(&w, 2, 0.5, None).unwrap());
    // Simulated, not only proved: the cup stays within a millimetre and
    // does not turn.
    let moved = physics::run(&w, 0.5, Some(&[1]), None).expect("not interrupted");
    let (_, before, after) = &moved[0];
    assert!(before.distance(after) < 0.001, "{:?}", after);
    assert!(before.angle_to(after) < 0.01, "{:?}", after);
}

/// Every case of the grid, by simulation alone and by `stable`.
#[test]
fn the_grid_by_simulation_and_by_proof() {
    let (mut m, faces) = scene();
    let cases = grid(&faces);
    let mut wrong = Vec::new();
    let mut proved = 0;
    let mut proved_falling = 0;
    let mut proved_wrong = Vec::new();
    for c in &cases {
        let i = place(&mut m, c.shape, &c.pose);
        let w = current(&mut m);
        let simulated = physics::stable_by_simulation(&w, i, 0.5, None).expect("run");
        let decided = physics::stable(&w, i, 0.5);
        let clear = physics::clearly_stable(&w, i, 0.5);
        if clear {
            proved += 1;
            if !c.stable || !simulated {
                proved_wrong.push(&c.what);
            }
        }
        if physics::clearly_falls(&w, i, 0.5) {
            proved_falling += 1;
            if c.stable || simulated || clear {
                proved_wrong.push(&c.what);
            }
        }
        // Back to its parking place, out of the next case's way.
        assert_holds(
            &mut m,
            &format!(
                "set_pose({}, {})",
                SHAPES[c.shape].name,
                pose_term(&parked(c.shape))
            ),
        );
        if simulated != c.stable || decided != c.stable {
            wrong.push(format!(
                "{}: expected {}, simulated {simulated}, decided {decided}",
                c.what, c.stable
            ));
        }
    }
    assert!(
        proved_wrong.is_empty(),
        "proved stable but not: {proved_wrong:#?}"
    );
    assert!(
        wrong.is_empty(),
        "{} of {} wrong: {wrong:#?}",
        wrong.len(),
        cases.len()
    );
    // The fast path is taken for most of the clear cases (the positive
    // cases away from edges): not a path that never runs.
    let positives = cases.iter().filter(|c| c.stable).count();
    eprintln!(
        "{} cases, {positives} stable, {proved} of them proved; {proved_falling} proved falling",
        cases.len()
    );
    assert!(proved * 2 > positives, "proved {proved} of {positives}");
    // The cases in the air (one per shape and face) are proved to fall.
    assert!(
        proved_falling >= SHAPES.len() * faces.len(),
        "{proved_falling}"
    );
}

/// Cases the proof must leave to the simulation (something rests on it,
/// it rests on something movable, something touches it, it hovers, it is
/// slender), each stable by simulation.
#[test]
fn doubtful_cases_are_simulated() {
    let mut m = engine().expect("engine");
    for g in [
        "spawn(table, table, box(1.0, 0.8, 0.75), pose([0,0,0.375],[0,0,0,1]), [static(true)])",
        "spawn(wall, wall, box(0.05, 0.8, 0.3), pose([0.3,0,0.9],[0,0,0,1]), [static(true)])",
        // A stack: lower carries upper.
        "spawn(lower, box, box(0.1, 0.1, 0.1), pose([-0.3,0,0.8],[0,0,0,1]))",
        "spawn(upper, box, box(0.06, 0.06, 0.06), pose([-0.3,0,0.88],[0,0,0,1]))",
        // Against the wall's face.
        "spawn(leaning, cup, cylinder(0.04, 0.1), pose([0.235,0,0.8],[0,0,0,1]))",
        // Two cups side by side, touching.
        "spawn(left, cup, cylinder(0.04, 0.1), pose([0,0.3,0.8],[0,0,0,1]))",
        "spawn(right, cup, cylinder(0.04, 0.1), pose([0.08,0.3,0.8],[0,0,0,1]))",
        // Two millimetres above the face: it drops onto it.
        "spawn(hovering, cup, cylinder(0.04, 0.1), pose([0,-0.3,0.802],[0,0,0,1]))",
        // Slenderer than the proof takes.
        "spawn(pole, pole, box(0.03, 0.03, 0.4), pose([-0.3,-0.3,0.95],[0,0,0,1]))",
    ] {
        assert_holds(&mut m, g);
    }
    let w = current(&mut m);
    for name in [
        "lower", "upper", "leaning", "left", "right", "hovering", "pole",
    ] {
        let i = w
            .objects
            .iter()
            .position(|o| o.name.name() == name)
            .unwrap();
        assert!(!physics::clearly_stable(&w, i, 0.5), "{name} proved");
        assert!(!physics::clearly_falls(&w, i, 0.5), "{name} proved falling");
        assert!(
            physics::stable_by_simulation(&w, i, 0.5, None).unwrap(),
            "{name} simulated"
        );
        assert!(physics::stable(&w, i, 0.5), "{name}");
    }
    let all = physics::stable_objects(&w, 0.5);
    assert_eq!(
        all,
        physics::stable_objects_by_simulation(&w, 0.5, None).unwrap()
    );
    assert_eq!(all.len(), w.objects.len());
}

/// `stable(X)` the two ways, on the anchor scene and on 20 objects in a
/// grid on a table (the benchmark's scenes), a ball falling among them.
#[test]
fn stable_objects_the_two_ways_agree() {
    let mut m = engine().expect("engine");
    assert_holds(
        &mut m,
        "spawn(table, table, box(1.0, 0.8, 0.75), pose([0,0,0.375],[0,0,0,1]), [static(true)])",
    );
    for k in 0..20 {
        let (x, y) = (-0.24 + 0.12 * (k % 5) as f64, -0.18 + 0.12 * (k / 5) as f64);
        let g = if k % 2 == 0 {
            format!("spawn(o{k}, box, box(0.06, 0.06, 0.08), pose([{x},{y},0.79],[0,0,0,1]))")
        } else {
            format!("spawn(o{k}, cup, cylinder(0.03, 0.1), pose([{x},{y},0.8],[0,0,0,1]))")
        };
        assert_holds(&mut m, &g);
    }
    assert_holds(
        &mut m,
        "spawn(ball, ball, sphere(0.05), pose([0.3,0,1.5],[0,0,0,1]), [mass(0.1)])",
    );
    let w = current(&mut m);
    let fast = physics::stable_objects(&w, 0.5);
    let slow = physics::stable_objects_by_simulation(&w, 0.5, None).unwrap();
    assert_eq!(fast, slow);
    // Everything but the ball.
    assert_eq!(fast, (0..21).collect::<Vec<_>>());
    assert!(!holds(&mut m, "stable(ball)").unwrap());
    assert!(holds(&mut m, "stable(o7)").unwrap());
}

/// Household meshes of the shared data (their convex hulls simulate) set
/// exactly on the table's face, turned, are stable; the proof leaves
/// meshes to the simulation. Skipped without `../shared/data`.
#[test]
fn meshes_set_on_a_face_are_stable() {
    let Some(d) = envision_builtins::embed::shared_data() else {
        eprintln!("skipped: ../shared/data absent");
        return;
    };
    let mut m = engine().expect("engine");
    assert_holds(
        &mut m,
        "spawn(table, table, box(1.0, 0.8, 0.75), pose([0,0,0.375],[0,0,0,1]), [static(true)])",
    );
    for (k, f) in ["mug", "bowl", "plate", "mondamin"].iter().enumerate() {
        let file = d.join(format!("objects/cram/{f}.stl"));
        assert_holds(
            &mut m,
            &format!(
                "spawn({f}, thing, mesh('{}'), pose([0,0,2],[0,0,0,1]))",
                file.display()
            ),
        );
        let w = current(&mut m);
        let i = w.objects.len() - 1;
        let b = w.body_box(envision_builtins::world::BodyId::Object(i));
        let z = 2.0 - (b.min.z - 0.75);
        for (x, turn) in [(0.0, 0.0), (0.1, 0.3), (0.0, std::f64::consts::FRAC_PI_2)] {
            let p = Pose::new(DVec3::new(x, 0.0, z), yaw(turn));
            assert_holds(&mut m, &format!("set_pose({f}, {})", pose_term(&p)));
            let w = current(&mut m);
            assert!(!physics::clearly_stable(&w, i, 0.5), "{f} proved");
            assert!(physics::stable(&w, i, 0.5), "{f} at {x}, turned {turn}");
        }
        assert_holds(&mut m, &format!("set_pose({f}, {})", pose_term(&parked(k))));
    }
}

/// A scene that takes a while to simulate: 20 cups in a row on a table,
/// 5 mm apart, so that none is proved and each one's cluster is all 20.
fn busy_scene() -> Machine {
    let mut m = engine().expect("engine");
    assert_holds(
        &mut m,
        "spawn(table, table, box(1.0, 0.8, 0.75), pose([0,0,0.375],[0,0,0,1]), [static(true)])",
    );
    for k in 0..20 {
        let (x, y) = (
            -0.45 + 0.065 * (k % 10) as f64,
            -0.1 + 0.065 * (k / 10) as f64,
        );
        assert_holds(
            &mut m,
            &format!("spawn(o{k}, cup, cylinder(0.03, 0.1), pose([{x},{y},0.8],[0,0,0,1]))"),
        );
    }
    m
}

/// Ctrl-C (the engine's interrupt flag, raised from another thread as the
/// signal handler does) stops `simulate/2` mid-run with the machine's
/// `'$aborted'` ball, the flag is taken down and the world is unchanged;
/// `stable` passes the flag down to its runs.
#[test]
fn ctrl_c_stops_a_long_simulation() {
    let mut m = busy_scene();
    // A ball falling for ever keeps the run awake (rapier skips resting
    // bodies).
    assert_holds(
        &mut m,
        "spawn(ball, ball, sphere(0.05), pose([5,5,1],[0,0,0,1]))",
    );
    let flag = m.interrupt.clone();
    let raiser = std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_millis(20));
        flag.store(true, std::sync::atomic::Ordering::Relaxed);
    });
    let r = envision_builtins::embed::query(&mut m, "simulate(_, 3000)", &[]);
    raiser.join().unwrap();
    match r {
        Err(envision_interpreter::PrologError::Thrown(ball)) => assert!(matches!(
            ball.root(),
            envision_interpreter::Cell::Atom(a) if a.name() == "$aborted"
        )),
        other => panic!("simulate: {other:?}"),
    }
    assert!(!m.interrupt.load(std::sync::atomic::Ordering::Relaxed));
    m.reset();
    assert!(holds(
        &mut m,
        "object_pose(ball, pose([X,_,Z],_)), X =:= 5, Z =:= 1"
    )
    .unwrap());
    // The runs of stable poll the flag too.
    let w = current(&mut m);
    let up = std::sync::atomic::AtomicBool::new(true);
    assert_eq!(
        physics::stable_checked(&w, 3, 60.0, Some(&up)),
        Err(physics::Interrupted)
    );
    assert_eq!(
        physics::stable_objects_checked(&w, 60.0, Some(&up)),
        Err(physics::Interrupted)
    );
    let down = std::sync::atomic::AtomicBool::new(false);
    assert_eq!(physics::stable_checked(&w, 3, 0.5, Some(&down)), Ok(true));
}

/// Limits that make no sense are a `domain_error` naming the predicate.
#[test]
fn absurd_times_are_domain_errors() {
    let mut m = busy_scene();
    for (goal, want) in [
        (
            "simulate(_, 1.0e6)",
            "error(domain_error(simulated_seconds,1.0e6),simulate/2)",
        ),
        (
            "simulate(_, -1)",
            "error(domain_error(not_less_than_zero,-1),simulate/2)",
        ),
        (
            "X is nan, simulate(_, X)",
            "error(domain_error(not_less_than_zero,_),simulate/2)",
        ),
        (
            "X is inf, simulate(_, X)",
            "error(domain_error(not_less_than_zero,_),simulate/2)",
        ),
        (
            "set_physics_flag(stable_time, 1.0e6)",
            "error(domain_error(stable_time,1.0e6),set_physics_flag/2)",
        ),
        (
            "set_physics_flag(stable_time, 0)",
            "error(domain_error(positive_number,0),set_physics_flag/2)",
        ),
        (
            "X is nan, set_physics_flag(stable_time, X)",
            "error(domain_error(positive_number,_),set_physics_flag/2)",
        ),
    ] {
        let q = format!("catch(({goal}), E, true), subsumes_term({want}, E)");
        assert!(holds(&mut m, &q).unwrap_or(false), "{goal}");
    }
    // The limits themselves are accepted.
    assert!(holds(
        &mut m,
        "set_physics_flag(stable_time, 60), physics_flag(stable_time, T), T =:= 60"
    )
    .unwrap());
}

/// The grid's shapes set exactly on a link of a real URDF, the IAI kitchen
/// island's surface (a box among the kitchen's meshes), turned, at a few
/// spots; in the air beside them. Both ways agree, and the resting ones
/// are proved. Skipped without `../shared/data`.
#[test]
fn primitives_on_the_kitchen_island_are_stable() {
    let Some(d) = envision_builtins::embed::shared_data() else {
        eprintln!("skipped: ../shared/data absent");
        return;
    };
    std::env::set_var("ENVISION_PACKAGE_PATH", d.join("packages"));
    let mut m = engine().expect("engine");
    assert_holds(
        &mut m,
        &format!(
            "load_urdf('{}', kitchen, pose([0,0,0],[0,0,0,1]))",
            d.join("worlds/kitchen.urdf").display()
        ),
    );
    let top = envision_builtins::embed::query(
        &mut m,
        "bounding_box(link(kitchen, kitchen_island_surface), box(_, [_, _, Z]))",
        &["Z"],
    )
    .unwrap()
    .unwrap()[0]
        .unwrap();
    for (k, s) in SHAPES.iter().enumerate() {
        assert_holds(
            &mut m,
            &format!(
                "spawn({}, thing, {}, {}, [mass(0.2)])",
                s.name,
                s.term,
                pose_term(&parked(k))
            ),
        );
    }
    let mut wrong = Vec::new();
    for (k, s) in SHAPES.iter().enumerate() {
        for (y, turn) in [(1.2, 0.0), (1.5, 0.3), (1.8, std::f64::consts::FRAC_PI_4)] {
            for (lift, want) in [(0.0, true), (0.05, false)] {
                let p = Pose::new(DVec3::new(-1.0, y, top + s.half_height + lift), yaw(turn));
                let i = place(&mut m, k, &p);
                let w = current(&mut m);
                let sim = physics::stable_by_simulation(&w, i, 0.5, None).unwrap();
                let clear = physics::clearly_stable(&w, i, 0.5);
                if clear != want || sim != want || physics::stable(&w, i, 0.5) != want {
                    wrong.push(format!(
                        "{} at y {y} turned {turn:.2} lifted {lift}: simulated {sim}, proved {clear}",
                        s.name
                    ));
                }
                assert_holds(
                    &mut m,
                    &format!("set_pose({}, {})", s.name, pose_term(&parked(k))),
                );
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}
