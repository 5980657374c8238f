//! The world library against the real models of `../shared/data` (the PR2,
//! the IAI kitchen, CRAM's objects). The folder is found through
//! `ENVISION_DATA` or at `../shared/data` from the repository root; when it
//! is absent every test here says "skipped" and passes without checking.

mod common;

use envision_builtins::embed::{engine, holds, query};
use envision_interpreter::Machine;
use std::path::PathBuf;

fn data() -> Option<PathBuf> {
    common::shared_data(file!())
}

macro_rules! need_data {
    () => {
        match data() {
            Some(d) => d,
            None => {
                return;
            }
        }
    };
}

fn kitchen_engine(d: &std::path::Path) -> Machine {
    std::env::set_var("ENVISION_PACKAGE_PATH", d.join("packages"));
    let mut m = engine().expect("engine");
    let g = format!(
        "load_urdf('{}', kitchen, pose([0,0,0],[0,0,0,1]))",
        d.join("worlds/kitchen.urdf").display()
    );
    assert!(holds(&mut m, &g).expect("kitchen loads"));
    m
}

/// The top of the kitchen island's surface (from its box).
fn island_top(m: &mut Machine) -> f64 {
    let r = query(
        m,
        "bounding_box(link(kitchen, kitchen_island_surface), box(_, [_, _, Z]))",
        &["Z"],
    )
    .expect("box")
    .expect("island has a box");
    r[0].expect("number")
}

fn spawn_mesh(m: &mut Machine, d: &std::path::Path, name: &str, file: &str, pose: &str) {
    let g = format!(
        "spawn({name}, {name}, mesh('{}'), {pose})",
        d.join(file).display()
    );
    assert!(holds(m, &g).expect("spawn"), "{g}");
}

/// Lowest z of an object's box.
/// The z at which the centre of a mesh object from `file` puts its bottom
/// `gap` above `top`: a probe copy is spawned at the origin, measured and
/// removed again.
fn resting_z(m: &mut Machine, d: &std::path::Path, file: &str, top: f64, gap: f64) -> f64 {
    spawn_mesh(m, d, "probe", file, "pose([0,0,0],[0,0,0,1])");
    let b = bottom(m, "probe");
    assert!(holds(m, "remove(probe)").unwrap());
    top - b + gap
}

fn bottom(m: &mut Machine, name: &str) -> f64 {
    let r = query(
        m,
        &format!("bounding_box({name}, box([_, _, Z], _))"),
        &["Z"],
    )
    .expect("box")
    .expect("has a box");
    r[0].expect("number")
}

#[test]
fn pr2_loads_with_every_collision_mesh() {
    let d = need_data!();
    std::env::set_var("ENVISION_PACKAGE_PATH", d.join("packages"));
    let mut m = engine().expect("engine");
    let t = std::time::Instant::now();
    let g = format!(
        "load_urdf('{}', pr2, pose([0,0,0],[0,0,0,1]))",
        d.join("robots/pr2.urdf").display()
    );
    assert!(holds(&mut m, &g).expect("pr2 loads"));
    println!(
        "PR2 loaded in {:?} (first load, meshes parsed)",
        t.elapsed()
    );
    // FK: lifting the torso lifts the head by the same amount.
    let z0 = query(
        &mut m,
        "link_pose(pr2, head_plate_frame, pose([_,_,Z],_))",
        &["Z"],
    )
    .unwrap()
    .unwrap()[0]
        .unwrap();
    let z1 = query(
        &mut m,
        "assert_joint_state(pr2, torso_lift_joint, 0.2), link_pose(pr2, head_plate_frame, pose([_,_,Z],_))",
        &["Z"],
    )
    .unwrap()
    .unwrap()[0]
    .unwrap();
    assert!((z1 - z0 - 0.2).abs() < 1e-6, "{z0} {z1}");
    // Outside its limits (0 .. 0.33 m) is a domain error.
    assert!(holds(
        &mut m,
        "catch(assert_joint_state(pr2, torso_lift_joint, 1.0), error(domain_error(joint_limits(_,_), 1.0), _), true)"
    )
    .unwrap());
}

#[test]
fn kitchen_loads_with_every_collision_mesh() {
    let d = need_data!();
    let mut m = kitchen_engine(&d);
    assert!(holds(
        &mut m,
        "joint_state(kitchen, oven_area_oven_door_joint, 0.0)"
    )
    .unwrap());
    let top = island_top(&mut m);
    assert!((top - 0.861).abs() < 1e-3, "{top}");
}

#[test]
fn mug_on_the_island_is_stable_and_in_contact() {
    let d = need_data!();
    let mut m = kitchen_engine(&d);
    let top = island_top(&mut m);
    let z = resting_z(&mut m, &d, "objects/cram/mug.stl", top, 0.0005);
    spawn_mesh(
        &mut m,
        &d,
        "mug",
        "objects/cram/mug.stl",
        &format!("pose([-1.0, 1.7, {z}],[0,0,0,1])"),
    );
    assert!(holds(
        &mut m,
        "contact(mug, link(kitchen, kitchen_island_surface))"
    )
    .unwrap());
    assert!(holds(&mut m, "on(mug, link(kitchen, kitchen_island_surface))").unwrap());
    let t = std::time::Instant::now();
    assert!(holds(&mut m, "stable(mug)").unwrap());
    println!("stable(mug) on the island: {:?}", t.elapsed());
    // The original world did not move.
    let r = query(
        &mut m,
        "object_pose(mug, pose([X,Y,Z],_))",
        &["X", "Y", "Z"],
    )
    .unwrap()
    .unwrap();
    assert_eq!(r[0], Some(-1.0));
    assert!((r[2].unwrap() - z).abs() < 1e-9);
}

#[test]
fn milk_ten_centimetres_above_the_island_is_not_stable() {
    let d = need_data!();
    let mut m = kitchen_engine(&d);
    let top = island_top(&mut m);
    let z = resting_z(&mut m, &d, "objects/milk.stl", top, 0.10);
    spawn_mesh(
        &mut m,
        &d,
        "milk",
        "objects/milk.stl",
        &format!("pose([-1.0, 1.2, {z}],[0,0,0,1])"),
    );
    assert!(!holds(&mut m, "contact(milk, _)").unwrap());
    assert!(!holds(&mut m, "stable(milk)").unwrap());
}

#[test]
fn plate_tilted_on_a_bowls_rim_is_not_stable() {
    let d = need_data!();
    let mut m = kitchen_engine(&d);
    let top = island_top(&mut m);
    let z = resting_z(&mut m, &d, "objects/cram/bowl.stl", top, 0.0005);
    spawn_mesh(
        &mut m,
        &d,
        "bowl",
        "objects/cram/bowl.stl",
        &format!("pose([-1.0, 2.0, {z}],[0,0,0,1])"),
    );
    assert!(holds(&mut m, "stable(bowl)").unwrap());
    let rim = query(&mut m, "bounding_box(bowl, box(_, [_, Y, Z]))", &["Y", "Z"])
        .unwrap()
        .unwrap();
    let (rim_y, rim_z) = (rim[0].unwrap(), rim[1].unwrap());
    // The plate tilted 0.4 rad about x, its centre over the rim, its lowest
    // point just above the rim's height.
    let (s, c) = (0.2f64.sin(), 0.2f64.cos());
    spawn_mesh(
        &mut m,
        &d,
        "plate",
        "objects/cram/plate.stl",
        &format!("pose([-1.0, {rim_y}, 0],[{s},0,0,{c}])"),
    );
    let pb = bottom(&mut m, "plate");
    assert!(holds(
        &mut m,
        &format!(
            "assert_pose(plate, pose([-1.0, {rim_y}, {}],[{s},0,0,{c}])), \\+ stable(plate)",
            rim_z - pb + 0.002
        )
    )
    .unwrap());
}

#[test]
fn collada_and_obj_of_one_drawer_agree() {
    let d = need_data!();
    let base = d.join("packages/iai_kitchen/meshes/drawers");
    let (dae, _) = envision_builtins::world::meshes::load(&base.join("Drawer_60_14.dae"), [1.0; 3])
        .expect("COLLADA loads");
    let (obj, _) = envision_builtins::world::meshes::load(&base.join("Drawer_60_14.obj"), [1.0; 3])
        .expect("OBJ loads");
    let a = dae.trimesh.compute_local_aabb();
    let b = obj.trimesh.compute_local_aabb();
    println!("dae {a:?}\nobj {b:?}");
    assert!(dae.triangles > 0 && obj.triangles > 0);
    let ea = a.maxs - a.mins;
    let eb = b.maxs - b.mins;
    // The same drawer modelled twice (the COLLADA one a little larger, with
    // its front): both in metres, so the extents agree to within 50%
    // (a unit mistake would be a factor of 100 or 1000).
    let mut xa = [ea.x, ea.y, ea.z];
    let mut xb = [eb.x, eb.y, eb.z];
    xa.sort_by(f32::total_cmp);
    xb.sort_by(f32::total_cmp);
    for k in 0..3 {
        let r = xa[k] / xb[k];
        assert!((0.66..1.5).contains(&r), "{xa:?} {xb:?}");
    }
}
