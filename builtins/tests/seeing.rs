//! Seeing with the kb PR2 in the kb kitchen, and with the real PR2 of
//! `../shared/data` where it is present ("skipped" otherwise): the robot's
//! camera never sees the inside of its own head, and queries against one
//! world state share one full render.

mod common;

use envision_builtins::embed::engine;
use envision_builtins::seeing::camera::Camera;
use envision_builtins::seeing::raycast::CpuRenderer;
use envision_builtins::seeing::scene::Scene;
use envision_builtins::seeing::visibility::SeeingCache;
use envision_builtins::seeing::IdRenderer;
use envision_builtins::world::snapshots::WorldState;
use envision_builtins::world::{BodyId, World};
use envision_interpreter::Machine;
use std::path::PathBuf;

fn data() -> Option<PathBuf> {
    common::shared_data(file!())
}

fn run(m: &mut Machine, g: &str) {
    common::assert_holds(m, g)
}

fn kitchen() -> Machine {
    let kb = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/kitchen.pl");
    let mut m = engine().expect("engine");
    run(&mut m, &format!("consult('{}')", kb.display()));
    run(&mut m, "set_physics_flag(renderer, cpu)");
    m
}

fn world(m: &mut Machine) -> World {
    m.ext::<WorldState>().current_world().clone()
}

/// The camera of model `robot` at link `link`, with near plane `near`.
fn camera(w: &World, robot: &str, link: &str, near: f64) -> Camera {
    let md = w
        .models
        .iter()
        .find(|md| md.name.name() == robot)
        .expect("robot");
    let l = md
        .def
        .links
        .iter()
        .position(|l| l.name.name() == link)
        .expect("camera link");
    Camera {
        near,
        ..Camera::cram(md.links[l])
    }
}

/// Pixels of the given links of `robot` in a full render.
fn own_pixels(w: &World, cam: &Camera, robot: &str, links: &[&str]) -> usize {
    let scene = Scene::of_world(w);
    let img = CpuRenderer.render_ids(&scene, cam, None);
    let k = w
        .models
        .iter()
        .position(|md| md.name.name() == robot)
        .expect("robot");
    links
        .iter()
        .filter_map(|n| {
            w.models[k]
                .def
                .links
                .iter()
                .position(|l| l.name.name() == *n)
        })
        .filter_map(|l| scene.id_of(BodyId::Link(k, l)))
        .map(|id| img.count(id))
        .sum()
}

const HEAD: &[&str] = &["head_tilt_link", "head_pan_link", "head_plate_frame"];

#[test]
fn the_kb_pr2_never_sees_its_own_head() {
    let mut m = kitchen();
    for tilt in [-0.4, 0.0, 0.5, 1.0, 1.35] {
        run(
            &mut m,
            &format!("set_joint_state(pr2, head_tilt_joint, {tilt})"),
        );
        let w = world(&mut m);
        let cam = camera(&w, "pr2", "wide_stereo_optical_frame", 0.1);
        assert_eq!(own_pixels(&w, &cam, "pr2", HEAD), 0, "tilt {tilt}");
        // The head's front face is behind the kb PR2's camera frames, so
        // even a near plane of 1 cm shows none of it.
        let close = Camera { near: 0.01, ..cam };
        assert_eq!(own_pixels(&w, &close, "pr2", HEAD), 0, "tilt {tilt}");
    }
    // Looking down, it sees its own body (CRAM renders the robot too).
    let w = world(&mut m);
    let cam = camera(&w, "pr2", "wide_stereo_optical_frame", 0.1);
    let scene = Scene::of_world(&w);
    let img = CpuRenderer.render_ids(&scene, &cam, None);
    let k = w
        .models
        .iter()
        .position(|md| md.name.name() == "pr2")
        .expect("pr2");
    let robot_px: usize = img
        .counts()
        .iter()
        .filter(|(id, _)| matches!(scene.body_of(**id), Some(BodyId::Link(mk, _)) if mk == k))
        .map(|(_, n)| n)
        .sum();
    assert!(robot_px > 0);
}

#[test]
fn the_real_pr2_camera_clears_its_head_with_the_near_plane() {
    let Some(d) = data() else {
        return;
    };
    std::env::set_var("ENVISION_PACKAGE_PATH", d.join("packages"));
    let mut m = engine().expect("engine");
    run(
        &mut m,
        &format!(
            "load_urdf('{}', pr2, pose([0,0,0],[0,0,0,1]))",
            d.join("robots/pr2.urdf").display()
        ),
    );
    let w = world(&mut m);
    for link in ["wide_stereo_optical_frame", "narrow_stereo_optical_frame"] {
        let cam = camera(&w, "pr2", link, 0.1);
        let near = own_pixels(&w, &cam, "pr2", HEAD);
        let close = own_pixels(&w, &Camera { near: 0.01, ..cam }, "pr2", HEAD);
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "real PR2 {link}: head pixels {near} (near 0.1), {close} (near 0.01)"
        );
        assert_eq!(near, 0, "{link}");
    }
}

#[test]
fn ten_objects_share_one_full_render() {
    let mut m = kitchen();
    for k in 0..10 {
        let x = -1.45 + 0.05 * k as f64;
        run(
            &mut m,
            &format!("spawn(b{k}, box, box(0.03, 0.03, 0.06), pose([{x}, 1.5, 0.91], [0,0,0,1]))"),
        );
    }
    // Renders of either kind: full windows, or target-first casts (the
    // CPU's way for one object).
    let renders = |m: &mut Machine| {
        let c = m.ext::<SeeingCache>();
        c.full_renders + c.target_casts
    };
    let before = renders(&mut m);
    for k in 0..10 {
        run(&mut m, &format!("visibility(pr2, b{k}, F), F > 0.5"));
    }
    let used = renders(&mut m) - before;
    // One window per object at most, and no more once they are rendered.
    assert!((1..=10).contains(&used), "{used}");
    for k in 0..10 {
        run(&mut m, &format!("visibility(pr2, b{k}, F), F > 0.5"));
    }
    assert_eq!(renders(&mut m) - before, used);
    // A move is a new world state: a new render.
    run(&mut m, "set_pose(b0, pose([-1.45, 1.5, 0.95], [0,0,0,1]))");
    run(&mut m, "visibility(pr2, b0, F), F > 0.5");
    assert_eq!(renders(&mut m) - before, used + 1);
}

/// Pixels of `id` that touch a pixel of another id (4-neighbours).
fn border(img: &envision_builtins::seeing::image::IdImage, id: u32) -> usize {
    let (w, h) = (img.width as i64, img.height as i64);
    let mut n = 0;
    for v in 0..h {
        for u in 0..w {
            if img.id(u as u32, v as u32) != id {
                continue;
            }
            let edge = [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().any(|(du, dv)| {
                let (x, y) = (u + du, v + dv);
                x < 0 || y < 0 || x >= w || y >= h || img.id(x as u32, y as u32) != id
            });
            n += edge as usize;
        }
    }
    n
}

#[test]
fn gpu_and_cpu_agree_within_border_pixels() {
    let Some(mut gpu) = common::gpu("gpu_and_cpu_agree_within_border_pixels") else {
        return;
    };
    let mut m = kitchen();
    run(&mut m, "set_joint_state(pr2, head_tilt_joint, 0.45)");
    run(&mut m, "set_joint_state(pr2, head_pan_joint, 0.35)");
    let w = world(&mut m);
    let cam = camera(&w, "pr2", "wide_stereo_optical_frame", 0.1);
    let scene = Scene::of_world(&w);
    let c = CpuRenderer.render_ids(&scene, &cam, None);
    let g = gpu.render_ids(&scene, &cam, None);
    let (cc, gc) = (c.counts(), g.counts());
    let mut ids: Vec<u32> = cc.keys().chain(gc.keys()).copied().collect();
    ids.sort();
    ids.dedup();
    for id in ids {
        let (a, b) = (*cc.get(&id).unwrap_or(&0), *gc.get(&id).unwrap_or(&0));
        let allow = border(&c, id).max(border(&g, id)).max(4);
        assert!(
            a.abs_diff(b) <= allow,
            "id {id} ({:?}): cpu {a}, gpu {b}, border {allow}",
            scene.body_of(id)
        );
    }
}
