//! The reaching predicates' natives (predicates.md sections 3 and 4):
//! `'$reach_objects'`, `'$reachable'`, `'$blockers'`, `'$look_at'` and the
//! resumable samplers `'$poses_for_reaching'`, `'$poses_for_seeing'`.
//!
//! The public predicates are Prolog (`prelude/reaching.pl`) over these;
//! the natives read the KB's grasps (`grasp/4`, else grasps derived from
//! the object's shape), arms (`robot_arm/4`) and camera (`robot_camera/3`
//! or `camera_link/2`, the one seeing uses) through [`crate::kb`], as
//! every KB fact is read. Each native takes the public predicate's
//! indicator as its last argument and names it in its errors.

use crate::kb;
use crate::kinematics::chain::{Chain, ChainError};
use crate::kinematics::head;
use crate::pose::Pose;
use crate::predicates::{ctx, with_world_ref, ws};
use crate::reaching::grasps::{self, Grasp};
use crate::reaching::reach::{self, Arm};
use crate::reaching::stand;
use crate::seeing::backend;
use crate::seeing::camera::Camera;
use crate::seeing::predicates::robot_camera;
use crate::seeing::visibility::{self, SeeingCache};
use crate::terms::{self, atom, num};
use crate::world::snapshots::{PhysicsFlags, WorldState};
use crate::world::{Target, World};
use envision_interpreter::library::system::Rng;
use envision_interpreter::library::type_check::list_items;
use envision_interpreter::machine::database::NativeFn::{Det, NonDet};
use envision_interpreter::term::write::{atom_needs_quotes, quote_atom};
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

/// The public predicate `Name/Arity` of the running native, for messages.
fn pred_name(m: &Machine) -> String {
    format!("{}/{}", m.cur_pred.0.name(), m.cur_pred.1)
}

/// The robot argument: a model of world `w`.
pub(crate) fn robot(m: &Machine, w: &World, c: Cell) -> PResult<usize> {
    match terms::target(m, w, c)? {
        Target::Model(k) => Ok(k),
        _ => Err(PrologError::type_err("model", m.deref(c))),
    }
}

/// The PR2's arms, for a model without `robot_arm/4` facts.
const DEFAULT_ARMS: &[(&str, &str, &str)] = &[
    ("left", "torso_lift_link", "l_gripper_tool_frame"),
    ("right", "torso_lift_link", "r_gripper_tool_frame"),
];

/// The arm specifications of the model called `robot`: `(Arm, BaseLink,
/// ToolFrame, Culprit)` from the KB's `robot_arm(Robot, Arm, BaseLink,
/// ToolFrame)` facts ([`crate::kb`]), else [`DEFAULT_ARMS`]; the culprit
/// is the term an error names.
fn arm_specs(m: &mut Machine, robot: Atom) -> PResult<Vec<(Atom, Atom, Atom, Cell)>> {
    let facts = kb::facts_about(m, "robot_arm", 4, robot);
    let mut specs = Vec::new();
    for f in &facts {
        let c = f.to_heap(m);
        let arg = |m: &Machine, i| kb::Fact::heap_arg(m, c, i);
        specs.push((
            atom(m, arg(m, 1))?,
            atom(m, arg(m, 2))?,
            atom(m, arg(m, 3))?,
            c,
        ));
    }
    if facts.is_empty() {
        for (a, b, t) in DEFAULT_ARMS {
            let spec = Cell::Atom(Atom::new(a));
            specs.push((Atom::new(a), Atom::new(b), Atom::new(t), spec));
        }
    }
    Ok(specs)
}

/// The arms of model `robot` as kinematic chains ([`arm_specs`]).
fn robot_arms(m: &mut Machine, w: &World, robot: usize) -> PResult<Vec<Arm>> {
    let def = w.models[robot].def.clone();
    let mut out = Vec::new();
    for (name, base, tip, spec) in arm_specs(m, w.models[robot].name)? {
        match Arm::new(&def, name, base.name(), tip.name()) {
            Ok(arm) => out.push(arm),
            Err(e) => return Err(chain_error(m, e, spec)),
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

/// An atom as `writeq/1` writes it.
fn quoted(a: Atom) -> String {
    let mut s = String::new();
    if atom_needs_quotes(a.name()) {
        quote_atom(a.name(), &mut s);
    } else {
        s.push_str(a.name());
    }
    s
}

/// The types whose grasps this engine has derived and said so.
#[derive(Default)]
struct DerivedNoted(Vec<Atom>);

/// The grasps of object `o`: the KB's `grasp(Type, Name, GraspPose,
/// PreGraspOffset)` facts for its type ([`crate::kb`]); where there are
/// none, grasps derived from its shape ([`grasps::derived`]), said once
/// per type in an engine, naming the public predicate `pred`.
fn grasps_of(m: &mut Machine, w: &World, o: usize, pred: &str) -> PResult<Vec<Grasp>> {
    let ty = w.objects[o].otype;
    let facts = kb::facts_about(m, "grasp", 4, ty);
    let mut out = Vec::new();
    for f in &facts {
        let c = f.to_heap(m);
        let arg = |m: &Machine, i| kb::Fact::heap_arg(m, c, i);
        out.push(Grasp {
            name: atom(m, arg(m, 1))?,
            pose: terms::pose(m, arg(m, 2))?,
            pre_offset: num(m, arg(m, 3))?,
        });
    }
    if facts.is_empty() {
        out = grasps::derived(&w.objects[o].geometry);
        if !m.ext::<DerivedNoted>().0.contains(&ty) {
            m.ext::<DerivedNoted>().0.push(ty);
            let names: Vec<&str> = out.iter().map(|g| g.name.name()).collect();
            crate::predicates::warn(
                m,
                &format!(
                    "{pred}: no grasp/4 for objects of type {}, so grasps are derived from the shape of {}: {} (kb/grasps.pl declares grasps by type)",
                    quoted(ty),
                    quoted(w.objects[o].name),
                    names.join(", ")
                ),
            );
        }
    }
    Ok(out)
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

/// `[arm(Name, BaseLink, ToolFrame), ...]` (as `'$reach_arms'/2` gives
/// them) as chains of model `robot`, for the process modules' natives.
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

/// `[g(Name, GraspPose, PreGraspOffset), ...]` (as `'$reach_grasps'/3`
/// gives them), for the process modules' natives.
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

/// `'$reach_arms'(+Robot, -Arms)`: `[arm(Arm, BaseLink, ToolFrame), ...]`
/// for the model called Robot ([`arm_specs`]), for the process modules.
fn reach_arms(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let r = atom(m, args[0])?;
    let specs = arm_specs(m, r)?;
    let cells: Vec<Cell> = specs
        .iter()
        .map(|&(a, b, t, _)| {
            let f = Atom::new("arm");
            m.heap
                .compound(f, &[Cell::Atom(a), Cell::Atom(b), Cell::Atom(t)])
        })
        .collect();
    let l = m.heap.list(&cells);
    Ok(m.unify(args[1], l))
}

/// `'$reach_grasps'(+Obj, -Grasps, +Pred)`: `[g(Name, GraspPose,
/// PreGraspOffset), ...]` for the object Obj of the current world
/// ([`grasps_of`], derived ones included), for the process modules.
fn reach_grasps(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_ctx(m, args[2]);
    let pred = pred_name(m);
    let cur = ws(m).current;
    let gs = with_world_ref(m, cur, |m, w| -> PResult<Vec<Grasp>> {
        match object(m, w, args[0])? {
            Some(o) => grasps_of(m, w, o, &pred),
            None => Ok(Vec::new()),
        }
    })?;
    let mut cells = Vec::with_capacity(gs.len());
    for g in &gs {
        let p = terms::pose_term(m, &g.pose);
        let c = m.heap.compound(
            Atom::new("g"),
            &[Cell::Atom(g.name), p, Cell::Flt(g.pre_offset)],
        );
        cells.push(c);
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[1], l))
}

/// `'$reach_camera'(+Robot, -Camera)`: `camera(BaseLink, OpticalFrame)`,
/// the robot's camera in the current world
/// ([`crate::seeing::predicates::robot_camera`]), for the process modules.
fn reach_camera(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let cur = ws(m).current;
    let (base, tip) = with_world_ref(m, cur, |m, w| -> PResult<(Atom, Atom)> {
        let r = robot(m, w, args[0])?;
        let (base, l) = robot_camera(m, w, r, args[0])?;
        Ok((base, w.models[r].def.links[l].name))
    })?;
    let c = m
        .heap
        .compound(Atom::new("camera"), &[Cell::Atom(base), Cell::Atom(tip)]);
    Ok(m.unify(args[1], c))
}

/// The head of model `robot` as a chain from its base link to its camera
/// ([`crate::seeing::predicates::robot_camera`]: the frame seeing uses).
fn camera(m: &mut Machine, w: &World, robot: usize, culprit: Cell) -> PResult<Chain> {
    let def = &w.models[robot].def;
    let (base, l) = robot_camera(m, w, robot, culprit)?;
    let tip = def.links[l].name;
    Chain::shared(def, base.name(), tip.name()).map_err(|e| {
        let spec = m
            .heap
            .compound(Atom::new("camera"), &[Cell::Atom(base), Cell::Atom(tip)]);
        chain_error(m, e, spec)
    })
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

/// `'$reachable'(?W, +Robot, +O, ?Arm, +First, -Reaching, +Pred)`: the
/// names of the arms (only Arm, when it is bound) that reach O with some
/// grasp (with `First` = `true`, at most the first one found).
fn reachable(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_ctx(m, args[6]);
    let pred = pred_name(m);
    let wi = terms::world(m, args[0])?;
    let only = match m.deref(args[3]) {
        Cell::Ref(_) => None,
        _ => Some(atom(m, args[3])?),
    };
    let first = atom(m, args[4])?.name() == "true";
    let names = with_world_ref(m, wi, |m, w| -> PResult<Vec<Atom>> {
        let r = robot(m, w, args[1])?;
        let Some(o) = object(m, w, args[2])? else {
            return Ok(Vec::new());
        };
        let mut arms = robot_arms(m, w, r)?;
        if let Some(a) = only {
            arms.retain(|x| x.name == a);
            if arms.is_empty() {
                return Ok(Vec::new());
            }
        }
        let gs = grasps_of(m, w, o, &pred)?;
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
    Ok(m.unify(args[5], l))
}

/// `'$blockers'(?W, +Robot, +O, -Blockers, +Pred)`: what the robot
/// collides with in the reaching configurations (unsorted); fails when
/// there is no reaching configuration.
fn blocking(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_ctx(m, args[4]);
    let pred = pred_name(m);
    let wi = terms::world(m, args[0])?;
    let tol = ws(m).flags.contact_tolerance;
    let found = with_world_ref(m, wi, |m, w| -> PResult<Option<Vec<Cell>>> {
        let r = robot(m, w, args[1])?;
        let Some(o) = object(m, w, args[2])? else {
            return Ok(None);
        };
        let arms = robot_arms(m, w, r)?;
        let gs = grasps_of(m, w, o, &pred)?;
        // A function of the world: the search draws from a generator
        // seeded by the question, and an answer is remembered.
        let q = reach::Blocking {
            w,
            robot: r,
            obj: o,
            arms: &arms,
            grasps: &gs,
            tol,
        };
        let key = q.key();
        let known = m.ext::<BlockingAnswers>().get(&key.bits);
        let found = match known {
            Some(a) => a,
            None => {
                let mut rng = Rng::seeded(key.seed);
                let a = q.blockers(&mut rng);
                m.ext::<BlockingAnswers>()
                    .put(key.bits, key.held, a.clone());
                a
            }
        };
        let Some(bodies) = found else {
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
    Ok(m.unify(args[3], l))
}

/// The last answers of `blocking/4` per engine, most recently used last
/// (exact: equal keys have equal answers, [`reach::Blocking::key`]);
/// projection asks it in event after event where the robot's arms, the
/// object and everything around them are where they were.
#[derive(Default)]
struct BlockingAnswers(Vec<BlockingAnswer>);

/// One remembered answer: the key, the geometries its addresses name
/// (kept alive), and the blockers (`None`: no reaching configuration).
struct BlockingAnswer {
    key: Vec<u64>,
    _held: Vec<std::sync::Arc<crate::world::shapes::Geometry>>,
    answer: Option<Vec<crate::world::BodyId>>,
}

/// How many answers [`BlockingAnswers`] keeps.
const BLOCKING_ANSWERS: usize = 32;

impl BlockingAnswers {
    fn get(&mut self, key: &[u64]) -> Option<Option<Vec<crate::world::BodyId>>> {
        let i = self.0.iter().position(|e| e.key == key)?;
        let e = self.0.remove(i);
        let a = e.answer.clone();
        self.0.push(e);
        Some(a)
    }

    fn put(
        &mut self,
        key: Vec<u64>,
        held: Vec<std::sync::Arc<crate::world::shapes::Geometry>>,
        answer: Option<Vec<crate::world::BodyId>>,
    ) {
        if self.0.len() >= BLOCKING_ANSWERS {
            self.0.remove(0);
        }
        self.0.push(BlockingAnswer {
            key,
            _held: held,
            answer,
        });
    }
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

/// `'$look_at'(+Robot, +Target, +Pred)`: pan and tilt so that the optical
/// axis of the robot's camera passes through Target; undone on
/// backtracking.
fn look_at(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_ctx(m, args[2]);
    let cur = ws(m).current;
    let (r, cam, q) = with_world_ref(m, cur, |m, w| -> PResult<_> {
        let r = robot(m, w, args[0])?;
        let p = look_point(m, w, args[1])?;
        let cam = camera(m, w, r, args[0])?;
        let q = head_for(w, r, &cam, p);
        Ok((r, cam, q))
    })?;
    let Some(q) = q else {
        return Ok(false);
    };
    let md = ws(m).worlds[cur].model_mut(r);
    let name = md.name;
    let old: Vec<(usize, f64)> = cam.joints.iter().map(|&j| (j, md.joints[j])).collect();
    let before = md.state();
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
                md.restore_links(before);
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
    let camera = Camera::from_flag(pose, flags.camera);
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
    check: impl FnOnce(&mut Machine, &World, usize, usize) -> PResult<Check>,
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
    let check = check(m, &world, r, o)?;
    let front = stand::base_box(&world, r).max.x.max(0.0);
    let at = world.object_pose(o).t;
    let z = world.models[r].base.t.z;
    // Ground is required only in a world that models it under the robot
    // where it stands now: the IAI kitchen, like many scenes made for
    // PyBullet, has no floor, and there every pose is on the floor.
    let footing = stand::Footing::of(&world, r);
    let grounded = footing.supported(&world.models[r].base);
    while tries < max && misses < MAX_MISSES {
        tries += 1;
        // The engine's one generator: `set_random(seed(N))` makes the
        // sampled order reproducible.
        let u: [f64; 3] = {
            let g = m.ext::<Rng>();
            [g.float(), g.float(), g.float()]
        };
        let base = stand::candidate(at, front, z, band, u);
        let ok = (!grounded || footing.supported(&base)) && footing.free(&base) && {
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

/// `'$poses_for_reaching'(+Robot, +O, -BasePose)`.
fn poses_for_reaching(
    m: &mut Machine,
    args: &[Cell],
    state: &mut Option<Box<dyn Any + Send>>,
) -> PResult<bool> {
    ctx(m, "poses_for_reaching", 3);
    sample_bases(
        m,
        args,
        state,
        stand::REACH_BAND,
        |m, w, r, o| {
            Ok(Check::Reach(
                robot_arms(m, w, r)?,
                grasps_of(m, w, o, "poses_for_reaching/3")?,
            ))
        },
        args[2],
    )
}

/// `'$poses_for_seeing'(+Robot, +O, -BasePose)`: validated by pointing the
/// head at O and `visible/3`'s test.
fn poses_for_seeing(
    m: &mut Machine,
    args: &[Cell],
    state: &mut Option<Box<dyn Any + Send>>,
) -> PResult<bool> {
    ctx(m, "poses_for_seeing", 3);
    let c = args[0];
    sample_bases(
        m,
        args,
        state,
        stand::SEE_BAND,
        |m, w, r, _| Ok(Check::See(Box::new(camera(m, w, r, c)?))),
        args[2],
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
        "$reach_arms",
        2,
        reach_arms,
        "+model, -list",
        "The robot's arms as arm(Arm, BaseLink, ToolFrame) terms."
    ),
    det!(
        "$reach_grasps",
        3,
        reach_grasps,
        "+object, -list, +indicator",
        "An object's grasps as g(Name, GraspPose, PreGraspOffset) terms."
    ),
    det!(
        "$reach_camera",
        2,
        reach_camera,
        "+model, -term",
        "The robot's camera as camera(BaseLink, OpticalFrame)."
    ),
    det!(
        "$reachable",
        7,
        reachable,
        "?world, +model, +object, ?atom, +boolean, -list, +indicator",
        "The arms that reach an object with one of its grasps."
    ),
    det!(
        "$blockers",
        5,
        blocking,
        "?world, +model, +object, -list, +indicator",
        "What the robot collides with in the reaching configurations."
    ),
    det!(
        "$look_at",
        3,
        look_at,
        "+model, +term, +indicator",
        "Pan and tilt the head to a target; undone on backtracking."
    ),
    Builtin {
        name: "$poses_for_reaching",
        arity: 3,
        func: NonDet(poses_for_reaching),
        modes: "+model, +object, -pose",
        doc: "Sampled base poses from which the robot reaches an object.",
        iso: false,
    },
    Builtin {
        name: "$poses_for_seeing",
        arity: 3,
        func: NonDet(poses_for_seeing),
        modes: "+model, +object, -pose",
        doc: "Sampled base poses from which the robot's head points at an object.",
        iso: false,
    },
];
