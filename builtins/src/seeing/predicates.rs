//! The seeing predicates of predicates.md sections 2 and 3: `visible/2,3`,
//! `visibility/3,4`, `occluding/3,4` (written in `prelude/seeing.pl` over
//! the list-returning natives here), `render_png/3` and `render_ids_png/3`.
//!
//! A camera argument is a pose (the optical frame: z forward, x right, y
//! down), a robot (its camera, [`robot_camera`]: the KB's `robot_camera/3`
//! or `camera_link/2` fact, else the first of the PR2's usual optical
//! frames it has, else any link whose name ends in `_optical_frame`), or
//! `link(Model, Link)` (that link's frame as the optical frame). The intrinsics come from the `camera` flag, the
//! back end from the `renderer` flag.

use super::backend;
use super::camera::Camera;
use super::image::{IdImage, BACKGROUND};
use super::raycast::{CpuRenderer, Prepared};
use super::scene::Scene;
use super::visibility::{self, SeeingCache};
use super::{IdRenderer, PixelRect};
use crate::physics::Interrupted;
use crate::pose::Pose;
use crate::predicates::{aborted, body_target, ctx, with_world_ref, ws};
use crate::terms::{self, text};
use crate::world::{BodyId, Target, World};
use envision_interpreter::machine::database::NativeFn::Det;
use envision_interpreter::{atoms, Atom, Builtin, Cell, Machine, PResult, PrologError, Store};
use std::sync::atomic::Ordering;

/// The optical frames a robot's camera is looked for in, in this order
/// (after the KB's facts), before any `*_optical_frame`.
pub const CAMERA_LINKS: &[&str] = &[
    "wide_stereo_optical_frame",
    "head_mount_kinect_rgb_optical_frame",
    "narrow_stereo_optical_frame",
];

/// The head chain's base when no `robot_camera/3` fact names one.
pub const DEFAULT_HEAD_BASE: &str = "torso_lift_link";

/// A robot's camera: the base link of its head chain (pan and tilt from
/// there) and the index of its optical frame. One camera per robot: seeing
/// (`visible/2`, `render_png/3`) and pointing (`look_at/2`,
/// `poses_for_seeing/3`) both ask here, so they use the same frame. The
/// frame is the KB's `camera_link(Robot, OpticalFrame)` fact, else the
/// optical frame of its `robot_camera(Robot, BaseLink, OpticalFrame)`
/// fact, else the first of [`CAMERA_LINKS`] the model has, else its first
/// link named `*_optical_frame`; the base is `robot_camera/3`'s, else
/// [`DEFAULT_HEAD_BASE`]. A fact naming a missing link is
/// `existence_error(link, L)`; no camera at all `existence_error(camera,
/// culprit)`.
pub fn robot_camera(m: &Machine, w: &World, k: usize, culprit: Cell) -> PResult<(Atom, usize)> {
    let md = &w.models[k];
    let head = crate::kb::facts_about(m, "robot_camera", 3, md.name)
        .iter()
        .find_map(|f| Some((f.atom(1)?, f.atom(2)?)));
    let base = head.map_or_else(|| Atom::new(DEFAULT_HEAD_BASE), |(b, _)| b);
    let named = crate::kb::facts_about(m, "camera_link", 2, md.name)
        .iter()
        .find_map(|f| f.atom(1))
        .or(head.map(|(_, c)| c));
    if let Some(l) = named {
        return match md.def.link_index.get(&l) {
            Some(&i) => Ok((base, i)),
            None => Err(PrologError::existence_err("link", Cell::Atom(l))),
        };
    }
    for name in CAMERA_LINKS {
        if let Some(&i) = md.def.link_index.get(&Atom::new(name)) {
            return Ok((base, i));
        }
    }
    md.def
        .links
        .iter()
        .position(|l| l.name.name().ends_with("_optical_frame"))
        .map(|i| (base, i))
        .ok_or_else(|| PrologError::existence_err("camera", culprit))
}

/// The optical frame a camera argument names in world `w`.
pub fn camera_pose(m: &Machine, w: &World, c: Cell) -> PResult<Pose> {
    let t = m.deref(c);
    match t {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(_) => {}
        _ => match m.heap.functor_of(t) {
            Some((f, 2, _)) if f.name() == "pose" => return terms::pose(m, t),
            Some((f, 2, _)) if f.name() == "link" => {}
            _ => return Err(PrologError::type_err("camera", t)),
        },
    }
    match terms::target(m, w, t) {
        Ok(Target::Model(k)) => {
            let (_, l) = robot_camera(m, w, k, t)?;
            Ok(w.models[k].links[l])
        }
        Ok(Target::Link(k, l)) => Ok(w.models[k].links[l]),
        Ok(Target::Object(_)) => Err(PrologError::type_err("camera", t)),
        Err(PrologError::Existence(..)) => Err(PrologError::existence_err("camera", t)),
        Err(e) => Err(e),
    }
}

/// The camera of the `camera` flag at `pose`.
fn flag_camera(m: &mut Machine, pose: Pose) -> Camera {
    Camera::from_flag(pose, ws(m).flags.camera)
}

/// Run `f` with the flag's renderer and this engine's cache; no GPU when
/// the flag says `gpu` is `existence_error(gpu_adapter, Reason)`.
fn rendering<R>(
    m: &mut Machine,
    mut f: impl FnMut(&mut dyn IdRenderer, &mut SeeingCache) -> R,
) -> PResult<R> {
    let choice = ws(m).flags.renderer;
    let mut cache = std::mem::take(m.ext::<SeeingCache>());
    let mut calls = 0;
    let r = backend::with_renderer(choice, |r| {
        // A second call is the CPU redoing a failed GPU render: nothing
        // the GPU left in the cache can be trusted.
        calls += 1;
        if calls > 1 {
            cache = SeeingCache::default();
        }
        f(r, &mut cache)
    });
    *m.ext::<SeeingCache>() = cache;
    r.map_err(|e| PrologError::existence_err("gpu_adapter", Cell::Atom(Atom::new(&e))))
}

/// The public predicate's arity, passed by the prelude.
fn arity(m: &Machine, c: Cell) -> u32 {
    match m.deref(c) {
        Cell::Int(n) => n as u32,
        _ => 0,
    }
}

/// Reference terms of bodies.
fn body_terms(m: &mut Machine, w: &World, bodies: &[BodyId]) -> Vec<Cell> {
    bodies
        .iter()
        .map(|&b| terms::target_term(m, w, body_target(b)))
        .collect()
}

/// Order bodies as their reference terms sort (standard order: object
/// atoms alphabetically, then `link(Model, Link)` terms).
fn sort_as_terms(w: &World, v: &mut [BodyId]) {
    v.sort_by_key(|&b| match b {
        BodyId::Object(i) => (0, w.objects[i].name.name().to_string(), String::new()),
        BodyId::Link(k, l) => (
            1,
            w.models[k].name.name().to_string(),
            w.models[k].def.links[l].name.name().to_string(),
        ),
    });
}

/// What the three relation natives compute.
#[derive(Clone, Copy)]
enum Ask {
    Visible,
    Fraction,
    Occluders,
}

/// `'$visible'(?W, +Camera, ?O, -Os, +Arity)`, `'$visibility'(?W, +Camera,
/// ?O, -Pairs, +Arity)` and `'$occluding'(?W, +Camera, ?O, ?Occ, -Pairs,
/// +Arity)` share this: read the world, the camera and O, render, and
/// build the answer list.
fn relation(m: &mut Machine, args: &[Cell], ask: Ask, name: &str, a: Cell) -> PResult<bool> {
    let n = arity(m, a);
    ctx(m, name, n);
    let wi = terms::world(m, args[0])?;
    let o = m.deref(args[2]);
    let threshold = ws(m).flags.visibility_threshold;
    let out = args[if let Ask::Occluders = ask { 4 } else { 3 }];
    let stop = m.interrupt.clone();
    let cells = with_world_ref(m, wi, |m, w| -> PResult<Vec<Cell>> {
        let pose = camera_pose(m, w, args[1])?;
        let only = match o {
            Cell::Ref(_) => None,
            _ => Some(terms::target(m, w, o)?),
        };
        // `occluding` of one target and one occluder that is a single
        // body needs only whether that body covers the target.
        let mut cover = None;
        if let Ask::Occluders = ask {
            let occ = m.deref(args[3]);
            if !matches!(occ, Cell::Ref(_)) {
                let x = terms::target(m, w, occ)?;
                if let [b] = w.target_bodies(x)[..] {
                    cover = Some(b);
                }
            }
        }
        let cam = flag_camera(m, pose);
        // (target, its term or None to build, fraction, occluders)
        let rows = rendering(m, |r, cache| -> Vec<(Target, f64, Vec<BodyId>)> {
            let targets: Vec<Target> = match (only, &ask) {
                (Some(t), _) => vec![t],
                (None, Ask::Occluders) => w.bodies().into_iter().map(body_target).collect(),
                (None, _) => visibility::seen_bodies(w, &cam, r, cache)
                    .into_iter()
                    .map(body_target)
                    .collect(),
            };
            // Ctrl-C is looked at between bodies: a scene of many bodies
            // seen by a big camera is long work.
            targets
                .into_iter()
                .take_while(|_| !stop.load(Ordering::Relaxed))
                .map(|t| match ask {
                    Ask::Occluders => match cover.filter(|_| only.is_some()) {
                        Some(x) => {
                            let yes = visibility::occludes(w, &cam, t, x, r, cache);
                            (t, 0.0, if yes { vec![x] } else { Vec::new() })
                        }
                        None => {
                            let mut occ = visibility::occluders(w, &cam, t, r, cache);
                            sort_as_terms(w, &mut occ);
                            (t, 0.0, occ)
                        }
                    },
                    // `visible` of one target needs only whether the
                    // fraction reaches the threshold: 1 or 0 stands for it
                    // (1 reaches every threshold `visible` can say yes to,
                    // 0 none it says no to).
                    Ask::Visible if only.is_some() => {
                        let yes = visibility::visible(w, &cam, t, r, cache, threshold);
                        (t, if yes { 1.0 } else { 0.0 }, Vec::new())
                    }
                    _ => (t, visibility::visibility(w, &cam, t, r, cache), Vec::new()),
                })
                .collect()
        })?;
        if stop.load(Ordering::Relaxed) {
            return Err(aborted(m, Interrupted));
        }
        let mut cells = Vec::new();
        for (t, f, occ) in rows {
            let ot = if only.is_some() {
                o
            } else {
                terms::target_term(m, w, t)
            };
            match ask {
                Ask::Visible => {
                    if f >= threshold {
                        cells.push(ot);
                    }
                }
                Ask::Fraction => {
                    let fc = Cell::Flt(f);
                    cells.push(m.heap.compound(atoms::MINUS, &[ot, fc]));
                }
                Ask::Occluders => {
                    for c in body_terms(m, w, &occ) {
                        cells.push(m.heap.compound(atoms::MINUS, &[ot, c]));
                    }
                }
            }
        }
        Ok(cells)
    })?;
    let l = m.heap.list(&cells);
    Ok(m.unify(out, l))
}

fn visible_list(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    relation(m, args, Ask::Visible, "visible", args[4])
}

fn visibility_list(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    relation(m, args, Ask::Fraction, "visibility", args[4])
}

fn occluding_list(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    relation(m, args, Ask::Occluders, "occluding", args[5])
}

/// A flat colour per id: hues spread by the golden ratio; black background.
pub fn id_color(id: u32) -> [u8; 3] {
    if id == BACKGROUND {
        return [0, 0, 0];
    }
    let h = (id as f64 * 0.618_033_988_75).fract() * 6.0;
    let (s, v) = (0.7, 0.95);
    let c = v * s;
    let x = c * (1.0 - ((h % 2.0) - 1.0).abs());
    let (r, g, b) = match h as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let mm = v - c;
    let q = |t: f64| ((t + mm) * 255.0).round() as u8;
    [q(r), q(g), q(b)]
}

/// The id image as RGB bytes.
pub fn id_pixels(img: &IdImage) -> Vec<[u8; 3]> {
    img.ids.iter().map(|&i| id_color(i)).collect()
}

/// Write RGB pixels as a PNG file.
pub fn write_png(path: &str, width: u32, height: u32, px: &[[u8; 3]]) -> Result<(), String> {
    let f = std::fs::File::create(path).map_err(|e| e.to_string())?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(f), width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut wr = enc.write_header().map_err(|e| e.to_string())?;
    let data: Vec<u8> = px.iter().flatten().copied().collect();
    wr.write_image_data(&data).map_err(|e| e.to_string())?;
    wr.finish().map_err(|e| e.to_string())
}

/// Rows of a picture rendered between two looks at the interrupt flag.
const BAND_ROWS: u32 = 32;

/// `render_png/2,3` and `render_ids_png/2,3`: the picture is rendered in
/// bands of [`BAND_ROWS`] rows, looking at the engine's interrupt flag
/// between bands, so that Ctrl-C stops a big picture (the engine polls the
/// flag only between calls).
fn render_file(
    m: &mut Machine,
    world: Option<Cell>,
    camera: Cell,
    file: Cell,
    ids: bool,
) -> PResult<bool> {
    let wi = match world {
        Some(c) => terms::world(m, c)?,
        None => ws(m).current,
    };
    let path = text(m, file)?;
    let stop = m.interrupt.clone();
    let px = with_world_ref(m, wi, |m, w| -> PResult<Option<(Camera, Vec<[u8; 3]>)>> {
        let pose = camera_pose(m, w, camera)?;
        let cam = flag_camera(m, pose);
        let scene = Scene::of_world(w);
        let mut px = Vec::with_capacity(cam.width as usize * cam.height as usize);
        let stopped = || stop.load(Ordering::Relaxed);
        if ids {
            let mut img = IdImage::new(cam.width, cam.height);
            // A back end prepares its scene per call: at most 16 bands.
            let rows = BAND_ROWS.max(cam.height.div_ceil(16));
            let done = rendering(m, |r, _| {
                for y0 in (0..cam.height).step_by(rows as usize) {
                    if stopped() {
                        return false;
                    }
                    let band = PixelRect {
                        x0: 0,
                        y0,
                        x1: cam.width,
                        y1: (y0 + rows).min(cam.height),
                    };
                    r.render_into(&scene, &cam, band, &mut img);
                }
                true
            })?;
            if !done {
                return Ok(None);
            }
            px = id_pixels(&img);
        } else {
            let prep = Prepared::new(&scene);
            for y0 in (0..cam.height).step_by(BAND_ROWS as usize) {
                if stopped() {
                    return Ok(None);
                }
                let y1 = (y0 + BAND_ROWS).min(cam.height);
                px.extend(CpuRenderer.render_color_rows(&prep, &scene, &cam, y0, y1));
            }
        }
        Ok(Some((cam, px)))
    })?;
    let Some((cam, px)) = px else {
        return Err(aborted(m, Interrupted));
    };
    write_png(&path, cam.width, cam.height, &px).map_err(|_| terms::cannot_open(m, file))?;
    Ok(true)
}

fn render_png3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    render_file(m, Some(args[0]), args[1], args[2], false)
}

fn render_ids_png3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    render_file(m, Some(args[0]), args[1], args[2], true)
}

/// `render_png(+Camera, +File)`: in the current world.
fn render_png2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    render_file(m, None, args[0], args[1], false)
}

/// `render_ids_png(+Camera, +File)`: in the current world.
fn render_ids_png2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    render_file(m, None, args[0], args[1], true)
}

/// The seeing predicates.
pub const SEEING_PREDICATES: &[Builtin] = &[
    det!(
        "$visible",
        5,
        visible_list,
        "?world, +camera, ?object, -list, +integer",
        "The objects and links visible from a camera (fraction at or above visibility_threshold)."
    ),
    det!(
        "$visibility",
        5,
        visibility_list,
        "?world, +camera, ?object, -list, +integer",
        "Object-Fraction pairs seen from a camera."
    ),
    det!(
        "$occluding",
        6,
        occluding_list,
        "?world, +camera, ?object, ?object, -list, +integer",
        "Object-Occluder pairs seen from a camera."
    ),
    det!(
        "render_png",
        3,
        render_png3,
        "?world, +camera, +file",
        "Write a shaded colour picture of the world seen from a camera (PNG)."
    ),
    det!(
        "render_png",
        2,
        render_png2,
        "+camera, +file",
        "render_png/3 in the current world."
    ),
    det!(
        "render_ids_png",
        3,
        render_ids_png3,
        "?world, +camera, +file",
        "Write the id buffer seen from a camera, one flat colour per body (PNG)."
    ),
    det!(
        "render_ids_png",
        2,
        render_ids_png2,
        "+camera, +file",
        "render_ids_png/3 in the current world."
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn id_colours_differ_between_neighbours() {
        let cs: Vec<[u8; 3]> = (0..64).map(id_color).collect();
        assert_eq!(cs[0], [0, 0, 0]);
        for i in 1..64 {
            for j in (i + 1)..64 {
                assert_ne!(cs[i], cs[j], "{i} {j}");
            }
        }
    }
}
