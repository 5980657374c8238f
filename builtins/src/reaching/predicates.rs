//! The reaching predicates' natives (predicates.md sections 3 and 4):
//! `'$reach_objects'`, `'$reachable'`, `'$blocking'`, `'$look_at'` and the
//! resumable samplers `'$poses_for_reaching'`, `'$poses_for_seeing'`.
//!
//! The public predicates are Prolog (`prelude/reaching.pl`): they gather
//! the KB's grasps (`grasp/4`), arms (`robot_arm/4`) and camera
//! (`robot_camera/3`) and pass them here as lists, so a KB changes them
//! without touching Rust. Each native takes the public predicate's
//! indicator as its last argument and names it in its errors.

use crate::kinematics::chain::{Chain, ChainError};
use crate::kinematics::head;
use crate::pose::Pose;
use crate::predicates::{ctx, with_world_ref, ws};
use crate::reaching::grasps::Grasp;
use crate::reaching::reach::{self, Arm};
use crate::reaching::stand;
use crate::seeing::backend;
use crate::seeing::camera::Camera;
use crate::seeing::visibility::{self, SeeingCache};
use crate::terms::{self, atom, num};
use crate::world::snapshots::{PhysicsFlags, WorldState};
use crate::world::{Target, World};
use envision_interpreter::library::system::Rng;
use envision_interpreter::library::type_check::list_items;
use envision_interpreter::machine::database::NativeFn::{Det, NonDet};
use envision_interpreter::{atoms, Atom, Builtin, Cell, Machine, PResult, PrologError, Store};
use rapier3d::glamx::DVec3;
use std::any::Any;

/// Name the public predicate given as `Name/Arity` in errors.
pub(crate) fn set_ctx(m: &mut Machine, c: Cell) {
    let t = m.deref(c);
    if let Some((f, 2, a)) = m.heap.functor_of(t) {
        if f == atoms::SLASH {
            if let (Cell::Atom(n), Cell::Int(k)) =
                (m.deref(m.heap.cell(a)), m.deref(m.heap.cell(a + 1)))
            {
                ctx(m, n.name(), k as u32);
            }
        }
    }
}

/// The robot argument: a model of world `w`.
pub(crate) fn robot(m: &Machine, w: &World, c: Cell) -> PResult<usize> {
    match terms::target(m, w, c)? {
        Target::Model(k) => Ok(k),
        _ => Err(PrologError::type_err("model", m.deref(c))),
    }
}

/// The arguments of a compound `name(...)` of `n` arguments, or a type
/// error naming `what`.
fn args_of(m: &Machine, c: Cell, name: &str, n: u32, what: &str) -> PResult<Vec<Cell>> {
    let t = m.deref(c);
    match m.heap.functor_of(t) {
        Some((f, k, a)) if k == n && f.name() == name => {
            Ok((0..n).map(|i| m.heap.cell(a + i)).collect())
        }
        _ => match t {
            Cell::Ref(_) => Err(PrologError::Instantiation),
            _ => Err(PrologError::type_err(what, t)),
        },
    }
}

/// `[arm(Name, BaseLink, ToolFrame), ...]` as chains of model `robot`.
pub(crate) fn arms(m: &mut Machine, w: &World, robot: usize, c: Cell) -> PResult<Vec<Arm>> {
    let def = w.models[robot].def.clone();
    let mut out = Vec::new();
    for it in list_items(&m.heap, c)? {
        let a = args_of(m, it, "arm", 3, "arm")?;
        let name = atom(m, a[0])?;
        let base = atom(m, a[1])?;
        let tip = atom(m, a[2])?;
        match Arm::new(&def, name, base.name(), tip.name()) {
            Ok(arm) => out.push(arm),
            Err(e) => return Err(chain_error(m, e, it)),
        }
    }
    Ok(out)
}

fn chain_error(m: &mut Machine, e: ChainError, spec: Cell) -> PrologError {
    match e {
        ChainError::UnknownLink(l) => {
            let l = Cell::Atom(Atom::new(&l));
            PrologError::existence_err("link", l)
        }
        ChainError::NotAnAncestor { .. } => {
            PrologError::domain_err("kinematic_chain", m.deref(spec))
        }
    }
}

/// `[g(Name, GraspPose, PreGraspOffset), ...]`.
pub(crate) fn grasps(m: &Machine, c: Cell) -> PResult<Vec<Grasp>> {
    let mut out = Vec::new();
    for it in list_items(&m.heap, c)? {
        let a = args_of(m, it, "g", 3, "grasp")?;
        out.push(Grasp {
            name: atom(m, a[0])?,
            pose: terms::pose(m, a[1])?,
            pre_offset: num(m, a[2])?,
        });
    }
    Ok(out)
}

/// `camera(BaseLink, OpticalFrame)` as a chain of model `robot`.
fn camera(m: &mut Machine, w: &World, robot: usize, c: Cell) -> PResult<Chain> {
    let a = args_of(m, c, "camera", 2, "camera")?;
    let base = atom(m, a[0])?;
    let tip = atom(m, a[1])?;
    Chain::new(&w.models[robot].def, base.name(), tip.name()).map_err(|e| chain_error(m, e, c))
}

/// `'$reach_objects'(?W, +Robot, ?O, -Pairs, +Pred)`: the `O-Type` pairs
/// to try: the spawned object O (none when O names a model or a link,
/// which have no grasps), or every spawned object when O is unbound.
fn reach_objects(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_ctx(m, args[4]);
    let wi = terms::world(m, args[0])?;
    let o = m.deref(args[2]);
    let pairs = with_world_ref(m, wi, |m, w| -> PResult<Vec<(Atom, Atom)>> {
        robot(m, w, args[1])?;
        Ok(match o {
            Cell::Ref(_) => w.objects.iter().map(|x| (x.name, x.otype)).collect(),
            _ => match terms::target(m, w, o)? {
                Target::Object(i) => vec![(w.objects[i].name, w.objects[i].otype)],
                _ => Vec::new(),
            },
        })
    })?;
    let mut cells = Vec::with_capacity(pairs.len());
    for (n, t) in pairs {
        // A bound O is given back as written (an alias stays an alias).
        let n = if matches!(o, Cell::Ref(_)) {
            Cell::Atom(n)
        } else {
            o
        };
        cells.push(m.heap.compound(atoms::MINUS, &[n, Cell::Atom(t)]));
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[3], l))
}

/// The object index of a bound object argument.
pub(crate) fn object(m: &Machine, w: &World, c: Cell) -> PResult<Option<usize>> {
    Ok(match terms::target(m, w, c)? {
        Target::Object(i) => Some(i),
        _ => None,
    })
}

/// `'$reachable'(?W, +Robot, +O, +Arms, +Grasps, +First, -Reaching, +Pred)`:
/// the names of the arms that reach O with some grasp (with `First` =
/// `true`, at most the first one found).
fn reachable(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_ctx(m, args[7]);
    let wi = terms::world(m, args[0])?;
    let first = atom(m, args[5])?.name() == "true";
    let names = with_world_ref(m, wi, |m, w| -> PResult<Vec<Atom>> {
        let r = robot(m, w, args[1])?;
        let Some(o) = object(m, w, args[2])? else {
            return Ok(Vec::new());
        };
        let arms = arms(m, w, r, args[3])?;
        let gs = grasps(m, args[4])?;
        let rng = m.ext::<Rng>();
        let mut out = Vec::new();
        for (k, a) in arms.iter().enumerate() {
            if !reach::arm_reaches(w, r, o, k, a, &gs, false, true, rng).is_empty() {
                out.push(a.name);
                if first {
                    break;
                }
            }
        }
        Ok(out)
    })?;
    let cells: Vec<Cell> = names.into_iter().map(Cell::Atom).collect();
    let l = m.heap.list(&cells);
    Ok(m.unify(args[6], l))
}

/// `'$blocking'(?W, +Robot, +O, +Arms, +Grasps, -Blockers, +Pred)`: what
/// the robot collides with in the reaching configurations (unsorted);
/// fails when there is no reaching configuration.
fn blocking(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_ctx(m, args[6]);
    let wi = terms::world(m, args[0])?;
    let tol = ws(m).flags.contact_tolerance;
    let found = with_world_ref(m, wi, |m, w| -> PResult<Option<Vec<Cell>>> {
        let r = robot(m, w, args[1])?;
        let Some(o) = object(m, w, args[2])? else {
            return Ok(None);
        };
        let arms = arms(m, w, r, args[3])?;
        let gs = grasps(m, args[4])?;
        let rng = m.ext::<Rng>();
        let Some(bodies) = reach::blockers(w, r, o, &arms, &gs, tol, rng) else {
            return Ok(None);
        };
        Ok(Some(
            bodies
                .into_iter()
                .map(|b| terms::target_term(m, w, crate::predicates::body_target(b)))
                .collect(),
        ))
    })?;
    let Some(cells) = found else {
        return Ok(false);
    };
    let l = m.heap.list(&cells);
    Ok(m.unify(args[5], l))
}

/// The point a camera looks at for a target term: a pose's position, or
/// the centre of an object's box (its pose where it has no geometry).
fn look_point(m: &Machine, w: &World, c: Cell) -> PResult<DVec3> {
    let t = m.deref(c);
    if let Some((f, 2, _)) = m.heap.functor_of(t) {
        if f.name() == "pose" {
            return Ok(terms::pose(m, t)?.t);
        }
    }
    let tg = terms::target(m, w, t)?;
    let b = w.target_box(tg);
    Ok(if b.is_empty() {
        w.target_pose(tg).t
    } else {
        b.center()
    })
}

/// Head joint values that point the camera of `robot` at `p`, seeded from
/// the head's current joints.
fn head_for(w: &World, robot: usize, cam: &Chain, p: DVec3) -> Option<Vec<f64>> {
    let md = &w.models[robot];
    head::point_at(cam, &cam.base_pose(md), p, &cam.read(md))
}

/// `'$look_at'(+Robot, +Target, +Camera, +Pred)`: pan and tilt so that the
/// camera's optical axis passes through Target; undone on backtracking.
fn look_at(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_ctx(m, args[3]);
    let cur = ws(m).current;
    let (r, cam, q) = with_world_ref(m, cur, |m, w| -> PResult<_> {
        let r = robot(m, w, args[0])?;
        let p = look_point(m, w, args[1])?;
        let cam = camera(m, w, r, args[2])?;
        let q = head_for(w, r, &cam, p);
        Ok((r, cam, q))
    })?;
    let Some(q) = q else {
        return Ok(false);
    };
    let md = ws(m).worlds[cur].model_mut(r);
    let name = md.name;
    let old: Vec<(usize, f64)> = cam.joints.iter().map(|&j| (j, md.joints[j])).collect();
    cam.write(md, &q);
    m.push_undo(Box::new(move |m: &mut Machine| {
        if let Some(w) = m.ext::<WorldState>().worlds.get_mut(cur) {
            // By name and checked: the model may have been replaced since.
            if let Some(k) = w.find_model(name) {
                let md = w.model_mut(k);
                for &(j, v) in &old {
                    if let Some(x) = md.joints.get_mut(j) {
                        *x = v;
                    }
                }
                md.update();
            }
        }
    }));
    Ok(true)
}

/// Does the robot, its head pointed at object `o` (the centre of its
/// box), see it: `visible/3`'s test (CRAM's visibility fraction at least
/// `visibility_threshold`) from the camera at the head chain's tip, with
/// the `camera` and `renderer` flags? No GPU when the flag says `gpu` is
/// `existence_error(gpu_adapter, Reason)`, as for `visible/3`.
fn sees(w: &World, r: usize, o: usize, cam: &Chain, flags: &PhysicsFlags) -> PResult<bool> {
    let at = w.target_box(Target::Object(o)).center();
    let Some(q) = head_for(w, r, cam, at) else {
        return Ok(false);
    };
    let mut w2 = w.clone();
    cam.write(w2.model_mut(r), &q);
    let pose = cam.tip_pose(&cam.base_pose(&w2.models[r]), &q);
    let (width, height, vfov, near, far) = flags.camera;
    let camera = Camera {
        pose,
        width: width.clamp(1, u32::MAX as i64) as u32,
        height: height.clamp(1, u32::MAX as i64) as u32,
        vfov,
        near,
        far,
    };
    // A cache of its own: every candidate is a world state of its own,
    // seen once.
    let mut cache = SeeingCache::default();
    let f = backend::with_renderer(flags.renderer, |rd| {
        visibility::visibility(&w2, &camera, Target::Object(o), rd, &mut cache)
    })
    .map_err(|e| PrologError::existence_err("gpu_adapter", Cell::Atom(Atom::new(&e))))?;
    Ok(f >= flags.visibility_threshold)
}

/// The sampler's state between answers.
struct Sampling {
    tries: i64,
    misses: i64,
}

/// Rejections in a row after which a sampler gives up (predicates.md
/// section 4, as `resolve/2`).
const MAX_MISSES: i64 = 30;

/// What a sampled base pose must pass.
enum Check {
    Reach(Vec<Arm>, Vec<Grasp>),
    See(Box<Chain>),
}

/// The common loop of the two samplers: draw candidates in `band` around
/// O, keep those whose base is free and that pass `check` (on a copy of
/// the world with the base moved), until `max_location_samples`
/// candidates or [`MAX_MISSES`] rejections in a row.
fn sample_bases(
    m: &mut Machine,
    args: &[Cell],
    state: &mut Option<Box<dyn Any + Send>>,
    band: (f64, f64),
    check: impl FnOnce(&mut Machine, &World, usize) -> PResult<Check>,
    out: Cell,
) -> PResult<bool> {
    let (mut tries, mut misses) = match state.take() {
        Some(s) => s
            .downcast::<Sampling>()
            .map(|s| (s.tries, s.misses))
            .unwrap_or((0, 0)),
        None => (0, 0),
    };
    let cur = ws(m).current;
    let flags = ws(m).flags.clone();
    let max = flags.max_location_samples;
    let world = ws(m).worlds[cur].clone();
    let r = robot(m, &world, args[0])?;
    let Some(o) = object(m, &world, args[1])? else {
        return Err(PrologError::type_err("object", m.deref(args[1])));
    };
    let check = check(m, &world, r)?;
    let front = stand::base_box(&world, r).max.x.max(0.0);
    let at = world.object_pose(o).t;
    let z = world.models[r].base.t.z;
    // Ground is required only in a world that models it under the robot
    // where it stands now: the IAI kitchen, like many scenes made for
    // PyBullet, has no floor, and there every pose is on the floor.
    let grounded = stand::base_supported(&world, r, &world.models[r].base);
    while tries < max && misses < MAX_MISSES {
        tries += 1;
        // The engine's one generator: `set_random(seed(N))` makes the
        // sampled order reproducible.
        let u: [f64; 3] = {
            let g = m.ext::<Rng>();
            [g.float(), g.float(), g.float()]
        };
        let base = stand::candidate(at, front, z, band, u);
        let ok = (!grounded || stand::base_supported(&world, r, &base))
            && stand::base_free(&world, r, &base)
            && {
                let w2 = stand::moved(&world, r, &base);
                match &check {
                    Check::Reach(arms, gs) => {
                        let rng = m.ext::<Rng>();
                        reach::reachable(&w2, r, o, arms, gs, rng)
                    }
                    Check::See(cam) => sees(&w2, r, o, cam, &flags)?,
                }
            };
        if !ok {
            misses += 1;
            continue;
        }
        misses = 0;
        let pt = terms::pose_term(m, &Pose::new(base.t, base.q));
        if m.unify(out, pt) {
            *state = Some(Box::new(Sampling { tries, misses }));
            return Ok(true);
        }
    }
    Ok(false)
}

/// `'$poses_for_reaching'(+Robot, +O, +Arms, +Grasps, -BasePose)`.
fn poses_for_reaching(
    m: &mut Machine,
    args: &[Cell],
    state: &mut Option<Box<dyn Any + Send>>,
) -> PResult<bool> {
    ctx(m, "poses_for_reaching", 3);
    let (a, g) = (args[2], args[3]);
    sample_bases(
        m,
        args,
        state,
        stand::REACH_BAND,
        |m, w, r| Ok(Check::Reach(arms(m, w, r, a)?, grasps(m, g)?)),
        args[4],
    )
}

/// `'$poses_for_seeing'(+Robot, +O, +Camera, -BasePose)`: validated by
/// pointing the head at O and `visible/3`'s test.
fn poses_for_seeing(
    m: &mut Machine,
    args: &[Cell],
    state: &mut Option<Box<dyn Any + Send>>,
) -> PResult<bool> {
    ctx(m, "poses_for_seeing", 3);
    let c = args[2];
    sample_bases(
        m,
        args,
        state,
        stand::SEE_BAND,
        |m, w, r| Ok(Check::See(Box::new(camera(m, w, r, c)?))),
        args[3],
    )
}

/// The reaching natives.
pub const REACHING_PREDICATES: &[Builtin] = &[
    det!(
        "$reach_objects",
        5,
        reach_objects,
        "?world, +model, ?object, -list, +indicator",
        "Object-Type pairs a reaching predicate tries."
    ),
    det!(
        "$reachable",
        8,
        reachable,
        "?world, +model, +object, +list, +list, +boolean, -list, +indicator",
        "The arms that reach an object with one of the grasps."
    ),
    det!(
        "$blocking",
        7,
        blocking,
        "?world, +model, +object, +list, +list, -list, +indicator",
        "What the robot collides with in the reaching configurations."
    ),
    det!(
        "$look_at",
        4,
        look_at,
        "+model, +term, +camera, +indicator",
        "Pan and tilt the head to a target; undone on backtracking."
    ),
    Builtin {
        name: "$poses_for_reaching",
        arity: 5,
        func: NonDet(poses_for_reaching),
        modes: "+model, +object, +list, +list, -pose",
        doc: "Sampled base poses from which the robot reaches an object.",
        iso: false,
    },
    Builtin {
        name: "$poses_for_seeing",
        arity: 4,
        func: NonDet(poses_for_seeing),
        modes: "+model, +object, +camera, -pose",
        doc: "Sampled base poses from which the robot's head points at an object.",
        iso: false,
    },
];
