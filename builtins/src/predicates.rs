//! The world predicates of predicates.md sections 1, 2, 3 and 7, as one
//! table of natives (`WORLD_PREDICATES`).
//!
//! Nondeterministic relations (`contact/3`, `stable/2`, `object/1`,
//! `joint_state/3`, `physics_flag/2`, ...) are written in
//! `prelude/world.pl` over deterministic `'$name'` natives that return
//! lists, as scryer and trealla do; a native then names the public
//! predicate in its errors (it sets `cur_pred`), so a user sees
//! `contact/3`, not `'$contacts'/4`. `poses_on/3` is a resumable native,
//! since its candidates are sampled lazily.

use crate::geometry;
use crate::physics;
use crate::pose::Pose;
use crate::terms::{self, atom, num, text};
use crate::world::meshes::{self, MeshError};
use crate::world::objects::{Attachment, Model, Object};
use crate::world::shapes::{mesh_part, primitive_part, Geometry, ShapeSpec};
use crate::world::snapshots::{self, WorldState};
use crate::world::urdf::{self, UrdfError};
use crate::world::{BodyId, Target, World};
use envision_interpreter::library::args;
use envision_interpreter::library::load::{self, LoadState};
use envision_interpreter::library::system::Rng;
use envision_interpreter::machine::copy;
use envision_interpreter::machine::database::NativeFn::{Det, NonDet};
use envision_interpreter::{atoms, Atom, Builtin, Cell, Machine, PResult, PrologError, Store};
use rapier3d::glamx::{DQuat, DVec3};
use std::any::Any;
use std::path::PathBuf;
use std::sync::Arc;

/// Name the public predicate in errors raised by a helper native.
pub(crate) fn ctx(m: &mut Machine, name: &str, arity: u32) {
    m.cur_pred = (Atom::new(name), arity);
}

pub(crate) fn ws(m: &mut Machine) -> &mut WorldState {
    m.ext::<WorldState>()
}

/// Resolve a file a KB names: as given (relative to the working directory),
/// else relative to the folder of the file being consulted.
pub(crate) fn resolve_file(m: &mut Machine, f: &str) -> Option<PathBuf> {
    let p = PathBuf::from(f);
    if p.is_file() {
        return Some(p);
    }
    if p.is_relative() {
        for d in m.ext::<LoadState>().dirs.iter().rev() {
            let q = d.join(&p);
            if q.is_file() {
                return Some(q);
            }
        }
    }
    None
}

pub(crate) fn warn(m: &mut Machine, msg: &str) {
    load::report(m, "Warning", None, msg);
}

// ------------------------------------------------------------ building

/// Package roots: `urdf_package_path/1` facts, then `ENVISION_PACKAGE_PATH`.
fn package_roots(m: &mut Machine) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for f in crate::kb::facts(m, "urdf_package_path", 1) {
        if let Some(x) = f.text(0) {
            out.push(PathBuf::from(x));
        }
    }
    if let Ok(v) = std::env::var("ENVISION_PACKAGE_PATH") {
        out.extend(v.split(':').filter(|s| !s.is_empty()).map(PathBuf::from));
    }
    out
}

/// A name for a new object or model of world `cur` (given as `arg`):
/// `permission_error(create, object, Name)` when something has it.
fn new_name(m: &mut Machine, cur: usize, name: Atom, arg: Cell) -> PResult<()> {
    if ws(m).worlds[cur].name_taken(name) {
        return Err(PrologError::permission_err(
            "create",
            "object",
            m.deref(arg),
        ));
    }
    Ok(())
}

/// `load_urdf(+File, +Name, +Pose)`.
fn load_urdf(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let f = text(m, args[0])?;
    let name = atom(m, args[1])?;
    let base = terms::pose(m, args[2])?;
    let cur = ws(m).current;
    new_name(m, cur, name, args[1])?;
    let Some(path) = resolve_file(m, &f) else {
        return Err(PrologError::existence_err("file", m.deref(args[0])));
    };
    let roots = package_roots(m);
    let mut warnings = Vec::new();
    let def = match urdf::load(&path, &roots, &mut warnings) {
        Ok(d) => d,
        Err(e) => {
            for w in &warnings {
                warn(m, w);
            }
            return Err(urdf_error(m, args[0], e));
        }
    };
    for w in &warnings {
        warn(m, w);
    }
    let model = Model::new(name, Arc::new(def), base);
    let cur = ws(m).current;
    ws(m).worlds[cur].push_model(model);
    Ok(true)
}

fn urdf_error(m: &mut Machine, file: Cell, e: UrdfError) -> PrologError {
    match e {
        UrdfError::Missing(_) => PrologError::existence_err("file", m.deref(file)),
        UrdfError::Syntax(line, msg) => {
            let msg = Cell::Atom(Atom::new(&msg));
            let u = m
                .heap
                .compound(Atom::new("urdf"), &[Cell::Int(line as i64), msg]);
            let f = m.heap.compound(Atom::new("syntax_error"), &[u]);
            terms::custom_error(m, f)
        }
        UrdfError::MissingMesh(uri, urdf) => {
            // Names both the mesh and the URDF, so that a KB author knows
            // which file to fix.
            let u = Cell::Atom(Atom::new(&uri));
            let f = Cell::Atom(Atom::new(&urdf.display().to_string()));
            let c = m.heap.compound(Atom::new("mesh"), &[u, f]);
            terms::existence("mesh", c, m)
        }
        UrdfError::BadMesh(uri, msg) => {
            let u = Cell::Atom(Atom::new(&uri));
            let msg = Cell::Atom(Atom::new(&msg));
            let c = m.heap.compound(Atom::new("mesh"), &[u, msg]);
            let f = m.heap.compound(Atom::new("syntax_error"), &[c]);
            terms::custom_error(m, f)
        }
    }
}

struct SpawnOptions {
    mass: f64,
    is_static: bool,
    color: [f64; 3],
    friction: f64,
}

fn spawn_options(m: &Machine, c: Cell) -> PResult<SpawnOptions> {
    let mut o = SpawnOptions {
        mass: 0.2,
        is_static: false,
        color: [0.7, 0.7, 0.7],
        friction: 0.6,
    };
    for it in args::list_items(m, c)? {
        let it = m.deref(it);
        let bad = || PrologError::domain_err("spawn_option", it);
        if let Cell::Ref(_) = it {
            return Err(PrologError::Instantiation);
        }
        let (f, n, b) = m.heap.functor_of(it).ok_or_else(bad)?;
        match (f.name(), n) {
            ("mass", 1) => o.mass = terms::positive(m, m.heap.cell(b))?,
            ("friction", 1) => o.friction = terms::non_negative(m, m.heap.cell(b))?,
            ("static", 1) => {
                o.is_static = match atom(m, m.heap.cell(b))?.name() {
                    "true" => true,
                    "false" => false,
                    _ => return Err(PrologError::type_err("boolean", m.deref(m.heap.cell(b)))),
                }
            }
            ("color", 3) => {
                for k in 0..3 {
                    let v = num(m, m.heap.cell(b + k))?;
                    if !(0.0..=1.0).contains(&v) {
                        return Err(PrologError::domain_err(
                            "color_component",
                            m.deref(m.heap.cell(b + k)),
                        ));
                    }
                    o.color[k as usize] = v;
                }
            }
            _ => return Err(bad()),
        }
    }
    Ok(o)
}

fn spawn(m: &mut Machine, args: &[Cell], opts: Cell) -> PResult<bool> {
    let name = atom(m, args[0])?;
    let otype = atom(m, args[1])?;
    let spec = terms::shape(m, args[2])?;
    let pose = terms::pose(m, args[3])?;
    let o = spawn_options(m, opts)?;
    let cur = ws(m).current;
    new_name(m, cur, name, args[0])?;
    let part = match &spec {
        ShapeSpec::Mesh(f, scale) => {
            let Some(path) = resolve_file(m, f) else {
                let t = m.deref(args[2]);
                let file = m
                    .heap
                    .functor_of(t)
                    .map(|(_, _, a)| m.deref(m.heap.cell(a)));
                return Err(PrologError::existence_err("file", file.unwrap_or(t)));
            };
            match meshes::load(&path, *scale) {
                Ok((mesh, missing)) => {
                    for f in missing {
                        warn(m, &format!("material or texture {f} not found"));
                    }
                    mesh_part(&mesh, &Pose::IDENTITY, !o.is_static)
                }
                Err(MeshError::Missing(_)) => {
                    return Err(PrologError::existence_err("file", m.deref(args[2])))
                }
                Err(MeshError::Invalid(_, msg)) => {
                    let msg = Cell::Atom(Atom::new(&msg));
                    let f = m.heap.compound(Atom::new("mesh"), &[m.deref(args[2]), msg]);
                    let f = m.heap.compound(Atom::new("syntax_error"), &[f]);
                    return Err(terms::custom_error(m, f));
                }
            }
        }
        other => match primitive_part(other, &Pose::IDENTITY) {
            Some(p) => p,
            None => return Err(PrologError::type_err("shape", m.deref(args[2]))),
        },
    };
    let shape = Arc::new(copy::flat_of(&m.heap, args[2]));
    let obj = Object {
        shape,
        is_static: o.is_static,
        mass: o.mass,
        friction: o.friction,
        color: o.color,
        ..Object::new(name, otype, Arc::new(Geometry::new(vec![part])), pose)
    };
    ws(m).worlds[cur].push_object(obj);
    Ok(true)
}

/// `spawn(+Name, +Type, +Shape, +Pose)`.
fn spawn4(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    spawn(m, args, Cell::Atom(atoms::NIL))
}

/// `spawn(+Name, +Type, +Shape, +Pose, +Options)`.
fn spawn5(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    spawn(m, args, args[4])
}

/// The current world and a target in it.
pub(crate) fn cur_target(m: &mut Machine, c: Cell) -> PResult<(usize, Target)> {
    let cur = ws(m).current;
    // A copy is two reference counts: the world stays in its table while
    // the heap is used.
    let w = ws(m).worlds[cur].clone();
    let r = terms::target(m, &w, c);
    Ok((cur, r?))
}

/// Run `f` with (a copy-on-write copy of) world `w`, so that the heap can
/// be used while reading the world.
pub(crate) fn with_world_ref<R>(
    m: &mut Machine,
    w: usize,
    f: impl FnOnce(&mut Machine, &World) -> R,
) -> R {
    let world = ws(m).worlds[w].clone();
    f(m, &world)
}

/// `remove(+Obj)`.
fn remove(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (cur, t) = cur_target(m, args[0])?;
    let w = &mut ws(m).worlds[cur];
    match t {
        Target::Object(i) => {
            w.remove_object(i);
        }
        Target::Model(k) => w.remove_model(k),
        Target::Link(..) => return Err(link_denied(m, "remove", args[0])),
    }
    Ok(true)
}

/// A link is part of its model: it cannot be removed or moved alone.
fn link_denied(m: &Machine, action: &str, culprit: Cell) -> PrologError {
    PrologError::permission_err(action, "link", m.deref(culprit))
}

/// `'$objects'(-Names)`: objects then models of the current world.
fn objects(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let cur = ws(m).current;
    let w = &ws(m).worlds[cur];
    let names: Vec<Cell> = w
        .objects
        .iter()
        .map(|o| Cell::Atom(o.name))
        .chain(w.models.iter().map(|o| Cell::Atom(o.name)))
        .collect();
    let l = m.heap.list(&names);
    Ok(m.unify(args[0], l))
}

/// `'$object_types'(?Obj, -Pairs)`: `Obj-Type` pairs; a bound `Obj` must exist.
fn object_types(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    ctx(m, "object_type", 2);
    let cur = ws(m).current;
    let only = match m.deref(args[0]) {
        Cell::Ref(_) => None,
        _ => Some(cur_target(m, args[0])?.1),
    };
    let w = &ws(m).worlds[cur];
    let mut pairs: Vec<(Atom, Atom)> = Vec::new();
    for (i, o) in w.objects.iter().enumerate() {
        if only.is_none() || only == Some(Target::Object(i)) {
            pairs.push((o.name, o.otype));
        }
    }
    for (k, md) in w.models.iter().enumerate() {
        if only.is_none() || only == Some(Target::Model(k)) {
            pairs.push((md.name, Atom::new("model")));
        }
    }
    if let Some(Target::Link(..)) = only {
        pairs.push((atoms::EMPTY, Atom::new("link")));
    }
    let mut cells = Vec::with_capacity(pairs.len());
    for (n, t) in pairs {
        let n = if n == atoms::EMPTY {
            m.deref(args[0])
        } else {
            Cell::Atom(n)
        };
        cells.push(m.heap.compound(atoms::MINUS, &[n, Cell::Atom(t)]));
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[1], l))
}

/// `object_pose(+Obj, -Pose)`.
fn object_pose(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (cur, t) = cur_target(m, args[0])?;
    let p = ws(m).worlds[cur].target_pose(t);
    let pt = terms::pose_term(m, &p);
    Ok(m.unify(args[1], pt))
}

/// Move an object or a model's base; with `trail` the change is undone on
/// backtracking.
fn place(m: &mut Machine, args: &[Cell], trail: bool) -> PResult<bool> {
    let (cur, t) = cur_target(m, args[0])?;
    let p = terms::pose(m, args[1])?;
    match t {
        Target::Object(i) => {
            if trail {
                undo_placement(m, cur, i);
            }
            ws(m).worlds[cur].set_object_pose(i, p);
        }
        Target::Model(k) => change_model(m, cur, k, trail, None, p, |md| Some(&mut md.base)),
        Target::Link(..) => return Err(link_denied(m, "modify", args[0])),
    }
    Ok(true)
}

/// `assert_pose(+Obj, +Pose)`: move an object or a model's base; undone on
/// backtracking (designator search moves things tentatively).
fn assert_pose(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    place(m, args, true)
}

/// `set_pose(+Obj, +Pose)`: as `assert_pose/2`, but kept on backtracking
/// (as `nb_setval/2` is to `b_setval/2`): for scene files, whose directives'
/// backtrackable changes are undone when each directive ends, as in SWI.
fn set_pose(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    place(m, args, false)
}

pub(crate) fn model_arg(m: &mut Machine, c: Cell) -> PResult<(usize, usize)> {
    match cur_target(m, c)? {
        (cur, Target::Model(k)) => Ok((cur, k)),
        _ => Err(PrologError::type_err("model", m.deref(c))),
    }
}

/// `'$joint_states'(+Model, ?Joint, -Pairs)`: movable joints and values.
fn joint_states(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    ctx(m, "joint_state", 3);
    let (cur, k) = model_arg(m, args[0])?;
    let only = match m.deref(args[1]) {
        Cell::Ref(_) => None,
        _ => Some(atom(m, args[1])?),
    };
    let md = &ws(m).worlds[cur].models[k];
    if let Some(j) = only {
        if !md.def.joint_index.contains_key(&j) {
            return Err(PrologError::existence_err("joint", m.deref(args[1])));
        }
    }
    let pairs: Vec<(Atom, f64)> = md
        .def
        .joints
        .iter()
        .enumerate()
        .filter(|(_, j)| j.kind != urdf::JointKind::Fixed)
        .filter(|(_, j)| only.is_none_or(|o| o == j.name))
        .map(|(i, j)| {
            let v = match j.mimic {
                Some((s, mu, off)) => md.joints[s] * mu + off,
                None => md.joints[i],
            };
            (j.name, v)
        })
        .collect();
    let mut cells = Vec::with_capacity(pairs.len());
    for (n, v) in pairs {
        cells.push(
            m.heap
                .compound(atoms::MINUS, &[Cell::Atom(n), Cell::Flt(terms::clean(v))]),
        );
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[2], l))
}

/// Set a joint; with `trail` the change is undone on backtracking. A value
/// outside the joint's limits is `domain_error(joint_limits(Lo, Hi), V)`.
fn move_joint(m: &mut Machine, args: &[Cell], trail: bool) -> PResult<bool> {
    let (cur, k) = model_arg(m, args[0])?;
    let j = atom(m, args[1])?;
    let v = num(m, args[2])?;
    if !v.is_finite() {
        return Err(PrologError::domain_err("finite_number", m.deref(args[2])));
    }
    let md = &ws(m).worlds[cur].models[k];
    let Some(&ji) = md.def.joint_index.get(&j) else {
        return Err(PrologError::existence_err("joint", m.deref(args[1])));
    };
    let jd = md.def.joints[ji].clone();
    if !jd.movable() {
        return Err(PrologError::permission_err(
            "modify",
            "joint",
            m.deref(args[1]),
        ));
    }
    if jd.limited() && !(jd.lower - 1e-9..=jd.upper + 1e-9).contains(&v) {
        let lim = m.heap.compound(
            Atom::new("joint_limits"),
            &[Cell::Flt(jd.lower), Cell::Flt(jd.upper)],
        );
        let f = m
            .heap
            .compound(atoms::DOMAIN_ERROR, &[lim, m.deref(args[2])]);
        return Err(terms::custom_error(m, f));
    }
    change_model(m, cur, k, trail, Some(ji), v, move |md| {
        md.joints.get_mut(ji)
    });
    Ok(true)
}

/// Put `value` into the `slot` of model `k` of world `cur` (its base, or
/// the one joint `joint` names) and update its link poses; with `trail`, the old value goes back
/// on backtracking, into the slot of the model found again by name (it may
/// have been replaced since; a slot that is gone is left alone).
fn change_model<T: Copy + Send + 'static>(
    m: &mut Machine,
    cur: usize,
    k: usize,
    trail: bool,
    joint: Option<usize>,
    value: T,
    slot: impl Fn(&mut Model) -> Option<&mut T> + Send + 'static,
) {
    let md = ws(m).worlds[cur].model_mut(k);
    let name = md.name;
    let before = trail.then(|| md.state());
    let Some(s) = slot(md) else {
        return;
    };
    let old = std::mem::replace(s, value);
    match joint {
        Some(j) => md.update_joints(&[j]),
        None => md.update(),
    }
    let Some(before) = before else {
        return;
    };
    m.push_undo(Box::new(move |m: &mut Machine| {
        if let Some(w) = m.ext::<WorldState>().worlds.get_mut(cur) {
            if let Some(k) = w.find_model(name) {
                let md = w.model_mut(k);
                if let Some(s) = slot(md) {
                    *s = old;
                    md.restore_links(before);
                }
            }
        }
    }));
}

/// `assert_joint_state(+Model, +Joint, +Value)`: backtrackable; a value
/// outside the joint's limits is `domain_error(joint_limits(Lo, Hi), V)`.
fn assert_joint_state(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    move_joint(m, args, true)
}

/// `set_joint_state(+Model, +Joint, +Value)`: as `assert_joint_state/3`,
/// kept on backtracking (for scene files: an open door, a lifted torso).
fn set_joint_state(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    move_joint(m, args, false)
}

/// `link_pose(+Model, +Link, -Pose)`: forward kinematics.
fn link_pose(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (cur, k) = model_arg(m, args[0])?;
    let l = atom(m, args[1])?;
    let md = &ws(m).worlds[cur].models[k];
    let Some(&li) = md.def.link_index.get(&l) else {
        return Err(PrologError::existence_err("link", m.deref(args[1])));
    };
    let p = md.links[li];
    let pt = terms::pose_term(m, &p);
    Ok(m.unify(args[2], pt))
}

/// Record an undo entry that restores object `i`'s placement (its pose and
/// attachment) in world `w`: `assert_pose/2`, `attach/3` and `detach/1`
/// all change where an object is, and are all undone on backtracking.
fn undo_placement(m: &mut Machine, w: usize, i: usize) {
    let o = &ws(m).worlds[w].objects[i];
    let (name, pose, att) = (o.name, o.pose, o.attached);
    m.push_undo(Box::new(move |m: &mut Machine| {
        if let Some(world) = m.ext::<WorldState>().worlds.get_mut(w) {
            if let Some(i) = world.find_object(name) {
                let o = world.object_mut(i);
                o.pose = pose;
                o.attached = att;
            }
        }
    }));
}

/// `attach(+Obj, +Model, +Link)`: the object keeps its pose relative to
/// the link from now on; undone on backtracking.
fn attach(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (cur, t) = cur_target(m, args[0])?;
    let Target::Object(i) = t else {
        return Err(PrologError::type_err("object", m.deref(args[0])));
    };
    let (_, k) = model_arg(m, args[1])?;
    let l = atom(m, args[2])?;
    let Some(&li) = ws(m).worlds[cur].models[k].def.link_index.get(&l) else {
        return Err(PrologError::existence_err("link", m.deref(args[2])));
    };
    undo_placement(m, cur, i);
    let w = &mut ws(m).worlds[cur];
    let p = w.object_pose(i);
    let lp = w.models[k].links[li];
    let model = w.models[k].name;
    w.object_mut(i).attached = Some(Attachment {
        model,
        link: li,
        offset: lp.inverse().compose(&p),
    });
    Ok(true)
}

/// `detach(+Obj)`: it stays where the link left it; undone on backtracking.
fn detach(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (cur, t) = cur_target(m, args[0])?;
    let Target::Object(i) = t else {
        return Err(PrologError::type_err("object", m.deref(args[0])));
    };
    undo_placement(m, cur, i);
    let w = &mut ws(m).worlds[cur];
    let p = w.object_pose(i);
    let o = w.object_mut(i);
    o.attached = None;
    o.pose = p;
    Ok(true)
}

/// `bounding_box(+Obj, -box(Min, Max))`.
fn bounding_box(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (cur, t) = cur_target(m, args[0])?;
    let b = ws(m).worlds[cur].target_box(t);
    if b.is_empty() {
        return Ok(false);
    }
    let bt = terms::bbox_term(m, &b);
    Ok(m.unify(args[1], bt))
}

// ------------------------------------------------------------- worlds

/// `current_world(-W)`.
fn current_world(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let cur = ws(m).current;
    let t = terms::world_term(m, cur);
    Ok(m.unify(args[0], t))
}

/// `'$set_current_world'(+W)`: backtrackable.
fn set_current_world(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    ctx(m, "with_world", 2);
    if let Cell::Ref(_) = m.deref(args[0]) {
        return Err(PrologError::Instantiation);
    }
    let w = terms::world(m, args[0])?;
    let old = ws(m).current;
    ws(m).current = w;
    m.push_undo(Box::new(move |m: &mut Machine| {
        m.ext::<WorldState>().current = old;
    }));
    Ok(true)
}

/// `world_copy(+W0, -W1)`: a copy-on-write copy, owned by the trail
/// (reclaimed on backtracking over this call unless its handle escaped;
/// `crate::handles` has the rule).
fn world_copy(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let w = terms::world(m, args[0])?;
    let c = snapshots::copy(m, w);
    let t = terms::world_term(m, c);
    Ok(m.unify(args[1], t))
}

/// `world_free(+W)`: reclaim a world now, whoever holds its handle (for
/// worlds kept by `assert/1`, `nb_setval/2` or a flag).
fn world_free(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    if let Cell::Ref(_) = m.deref(args[0]) {
        return Err(PrologError::Instantiation);
    }
    let w = terms::world(m, args[0])?;
    if w == 0 || w == ws(m).current {
        return Err(PrologError::permission_err(
            "free",
            "world",
            m.deref(args[0]),
        ));
    }
    ws(m).worlds.free(w);
    Ok(true)
}

/// `world_statistics(-Stats)`: `[live(N), created(C), reclaimed(R),
/// kept(K)]` for this engine's worlds.
fn world_statistics(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let s = ws(m).worlds.stats();
    let mut cells = Vec::with_capacity(4);
    for (k, v) in [
        ("live", s.live as i64),
        ("created", s.created as i64),
        ("reclaimed", s.reclaimed as i64),
        ("kept", s.kept as i64),
    ] {
        cells.push(m.heap.compound(Atom::new(k), &[Cell::Int(v)]));
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[0], l))
}

/// `simulate(+W, +Seconds)`: runs physics on W itself; backtrackable like
/// `assert_pose/2` (the poses it wrote are restored).
fn simulate(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let w = terms::world(m, args[0])?;
    simulate_in(m, w, args[1])
}

/// `simulate(+Seconds)`: in the current world.
fn simulate1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let w = ws(m).current;
    simulate_in(m, w, args[0])
}

fn simulate_in(m: &mut Machine, w: usize, secs_arg: Cell) -> PResult<bool> {
    let secs = terms::non_negative(m, secs_arg)?;
    if secs > physics::MAX_SIMULATE_SECONDS {
        return Err(PrologError::domain_err(
            "simulated_seconds",
            m.deref(secs_arg),
        ));
    }
    let stop = m.interrupt.clone();
    let moved =
        physics::run(&ws(m).worlds[w], secs, None, Some(&stop)).map_err(|e| aborted(m, e))?;
    let world = &mut ws(m).worlds[w];
    let mut undo = Vec::with_capacity(moved.len());
    for (i, before, after) in moved {
        undo.push((world.objects[i].name, before));
        world.object_mut(i).pose = after;
    }
    m.push_undo(Box::new(move |m: &mut Machine| {
        if let Some(world) = m.ext::<WorldState>().worlds.get_mut(w) {
            for (n, p) in undo {
                if let Some(i) = world.find_object(n) {
                    world.object_mut(i).pose = p;
                }
            }
        }
    }));
    Ok(true)
}

// ------------------------------------------------- geometric relations

/// Targets of the bodies a relation enumerates: each object, each link.
pub(crate) fn body_target(b: BodyId) -> Target {
    match b {
        BodyId::Object(i) => Target::Object(i),
        BodyId::Link(k, l) => Target::Link(k, l),
    }
}

/// `'$contacts'(?W, ?A, ?B, -Pairs)`: the `A-B` pairs in contact, both
/// orders when both are unbound (contact is symmetric).
fn contacts(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    ctx(m, "contact", 3);
    let wi = terms::world(m, args[0])?;
    let tol = ws(m).flags.contact_tolerance;
    let (a, b) = (m.deref(args[1]), m.deref(args[2]));
    let pairs = with_world_ref(m, wi, |m, w| -> PResult<Vec<(Cell, Cell)>> {
        let ta = match a {
            Cell::Ref(_) => None,
            _ => Some(terms::target(m, w, a)?),
        };
        let tb = match b {
            Cell::Ref(_) => None,
            _ => Some(terms::target(m, w, b)?),
        };
        let mut out: Vec<(Target, Target)> = Vec::new();
        match (ta, tb) {
            (Some(x), Some(y)) => {
                if geometry::targets_touch(w, x, y, tol) {
                    out.push((x, y));
                }
            }
            (Some(x), None) | (None, Some(x)) => {
                let mine = w.target_bodies(x);
                let mut seen = Vec::new();
                for (p, q) in geometry::contact_pairs(w, tol, Some(&mine)) {
                    let other = if mine.contains(&p) { q } else { p };
                    if mine.contains(&other) || seen.contains(&other) {
                        continue;
                    }
                    seen.push(other);
                }
                seen.sort();
                for o in seen {
                    if ta.is_some() {
                        out.push((x, body_target(o)));
                    } else {
                        out.push((body_target(o), x));
                    }
                }
            }
            (None, None) => {
                for (p, q) in geometry::contact_pairs(w, tol, None) {
                    out.push((body_target(p), body_target(q)));
                    out.push((body_target(q), body_target(p)));
                }
            }
        }
        let mut cells = Vec::with_capacity(out.len());
        for (x, y) in out {
            let cx = if ta.is_some() {
                a
            } else {
                terms::target_term(m, w, x)
            };
            let cy = if tb.is_some() {
                b
            } else {
                terms::target_term(m, w, y)
            };
            cells.push((cx, cy));
        }
        Ok(cells)
    })?;
    let mut cells = Vec::with_capacity(pairs.len());
    for (x, y) in pairs {
        cells.push(m.heap.compound(atoms::MINUS, &[x, y]));
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[3], l))
}

/// `'$above'(?W, +O, +S)`: O's box centre is higher than S's.
fn above(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    ctx(m, "supported_by", 3);
    let wi = terms::world(m, args[0])?;
    with_world_ref(m, wi, |m, w| {
        let o = terms::target(m, w, args[1])?;
        let s = terms::target(m, w, args[2])?;
        Ok(geometry::above(w, o, s))
    })
}

/// Long native work (a physics run, a picture) stopped by Ctrl-C: the flag
/// is taken down and the query aborts, as the machine's own poll does
/// (`% Execution Aborted`).
pub(crate) fn aborted(m: &mut Machine, e: physics::Interrupted) -> PrologError {
    m.interrupt
        .store(false, std::sync::atomic::Ordering::Relaxed);
    e.into()
}

/// `'$stable'(?W, ?O, -List)`: the stable objects (just `[O]` or `[]` when
/// O is given).
fn stable_list(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    ctx(m, "stable", 2);
    let wi = terms::world(m, args[0])?;
    let secs = ws(m).flags.stable_time;
    let o = m.deref(args[1]);
    let stop = m.interrupt.clone();
    let cells = with_world_ref(m, wi, |m, w| -> PResult<Vec<Cell>> {
        match o {
            Cell::Ref(_) => Ok(physics::stable_objects_checked(w, secs, Some(&stop))
                .map_err(|e| aborted(m, e))?
                .into_iter()
                .map(|i| Cell::Atom(w.objects[i].name))
                .collect()),
            _ => {
                let t = terms::target(m, w, o)?;
                let ok = match t {
                    Target::Object(i) => physics::stable_checked(w, i, secs, Some(&stop))
                        .map_err(|e| aborted(m, e))?,
                    _ => true,
                };
                Ok(if ok { vec![o] } else { Vec::new() })
            }
        }
    })?;
    let l = m.heap.list(&cells);
    Ok(m.unify(args[2], l))
}

struct Sampling {
    tries: i64,
}

/// `poses_on(+Support, +Obj, -Pose)`: collision-free poses of Obj resting
/// on Support's top surface, sampled with the engine's seeded generator,
/// at most `max_location_samples` candidates.
fn poses_on(
    m: &mut Machine,
    args: &[Cell],
    state: &mut Option<Box<dyn Any + Send>>,
) -> PResult<bool> {
    let mut tries = match state.take() {
        Some(s) => s.downcast::<Sampling>().map(|s| s.tries).unwrap_or(0),
        None => 0,
    };
    let (cur, support) = cur_target(m, args[0])?;
    let (_, obj) = cur_target(m, args[1])?;
    let Target::Object(oi) = obj else {
        return Err(PrologError::type_err("object", m.deref(args[1])));
    };
    let max = ws(m).flags.max_location_samples;
    while tries < max {
        tries += 1;
        // The engine's one generator, so that `set_random(seed(N))` makes
        // the sampled order reproducible.
        let r: [f64; 3] = {
            let g = m.ext::<Rng>();
            [g.float(), g.float(), g.float()]
        };
        let found = {
            let w = &ws(m).worlds[cur];
            sample_on(w, support, oi, r)
        };
        if let Some(p) = found {
            let pt = terms::pose_term(m, &p);
            if m.unify(args[2], pt) {
                *state = Some(Box::new(Sampling { tries }));
                return Ok(true);
            }
        }
    }
    Ok(false)
}

/// One candidate of `poses_on/3` from three uniform numbers.
fn sample_on(w: &World, support: Target, oi: usize, r: [f64; 3]) -> Option<Pose> {
    let sb = w.target_box(support);
    if sb.is_empty() {
        return None;
    }
    let x = sb.min.x + r[0] * (sb.max.x - sb.min.x);
    let y = sb.min.y + r[1] * (sb.max.y - sb.min.y);
    let yaw = (r[2] * 2.0 - 1.0) * std::f64::consts::PI;
    let bodies = w.target_bodies(support);
    let top = bodies
        .iter()
        .filter_map(|&b| geometry::surface_below(w, b, x, y, sb.max.z + 0.01))
        .fold(None, |a: Option<f64>, z| Some(a.map_or(z, |a| a.max(z))))
        .map(terms::micro)?;
    let g = &w.objects[oi].geometry;
    // Half a millimetre above the surface: inside the contact tolerance,
    // clear of the intersection test.
    let mut p = geometry::rest_at(g, x, y, top + 0.0005, yaw);
    p.t.z = terms::micro(p.t.z);
    let ob = g.world_box(&p);
    if ob.min.x < sb.min.x || ob.max.x > sb.max.x || ob.min.y < sb.min.y || ob.max.y > sb.max.y {
        return None;
    }
    let mut except = bodies;
    except.push(BodyId::Object(oi));
    geometry::collision_free(w, g, &p, &except).then_some(p)
}

// --------------------------------------------------------------- poses

/// `pose_xyz_yaw(?Pose, ?X, ?Y, ?Z, ?Yaw)`: read a pose's position and yaw,
/// or build an upright pose from them.
fn pose_xyz_yaw(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    if let Cell::Ref(_) = m.deref(args[0]) {
        let x = num(m, args[1])?;
        let y = num(m, args[2])?;
        let z = num(m, args[3])?;
        let yaw = num(m, args[4])?;
        let p = Pose::new(DVec3::new(x, y, z), DQuat::from_rotation_z(yaw));
        let pt = terms::pose_term(m, &p);
        return Ok(m.unify(args[0], pt));
    }
    let p = terms::pose(m, args[0])?;
    let vals = [p.t.x, p.t.y, p.t.z, p.yaw()];
    for (k, v) in vals.iter().enumerate() {
        if !m.unify(args[k + 1], Cell::Flt(terms::clean(*v))) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// `pose_compose(+A, +B, -AB)`: B expressed in A's frame.
fn pose_compose(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let a = terms::pose(m, args[0])?;
    let b = terms::pose(m, args[1])?;
    let pt = terms::pose_term(m, &a.compose(&b));
    Ok(m.unify(args[2], pt))
}

/// `pose_inverse(+P, -Inv)`.
fn pose_inverse(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let a = terms::pose(m, args[0])?;
    let pt = terms::pose_term(m, &a.inverse());
    Ok(m.unify(args[1], pt))
}

/// `pose_distance(+A, +B, -Metres)`: between the positions.
fn pose_distance(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let a = terms::pose(m, args[0])?;
    let b = terms::pose(m, args[1])?;
    Ok(m.unify(args[2], Cell::Flt(terms::clean(a.distance(&b)))))
}

// --------------------------------------------------------------- flags

const FLAG_NAMES: &[&str] = &[
    "stable_time",
    "visibility_threshold",
    "camera",
    "renderer",
    "max_location_samples",
    "contact_tolerance",
];

/// `set_physics_flag(+Name, +Value)`.
fn set_physics_flag(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let name = atom(m, args[0])?;
    let v = m.deref(args[1]);
    if let Cell::Ref(_) = v {
        return Err(PrologError::Instantiation);
    }
    match name.name() {
        "stable_time" => {
            let t = terms::positive(m, v)?;
            if t > physics::MAX_STABLE_TIME {
                return Err(PrologError::domain_err("stable_time", v));
            }
            ws(m).flags.stable_time = t;
        }
        "contact_tolerance" => ws(m).flags.contact_tolerance = terms::non_negative(m, v)?,
        "visibility_threshold" => {
            let x = num(m, v)?;
            if !(0.0..=1.0).contains(&x) {
                return Err(PrologError::domain_err("fraction", v));
            }
            ws(m).flags.visibility_threshold = x;
        }
        "max_location_samples" => match v {
            Cell::Int(n) if n > 0 => ws(m).flags.max_location_samples = n,
            Cell::Int(_) | Cell::Big(_) => {
                return Err(PrologError::domain_err("positive_integer", v))
            }
            _ => return Err(PrologError::type_err("integer", v)),
        },
        "renderer" => {
            let r = atom(m, v)?;
            ws(m).flags.renderer = match r.name() {
                "cpu" => "cpu",
                "gpu" => "gpu",
                "auto" => "auto",
                _ => return Err(PrologError::domain_err("renderer", v)),
            };
        }
        "camera" => {
            let bad = || PrologError::domain_err("camera", v);
            let Some((f, 5, a)) = m.heap.functor_of(v) else {
                return Err(bad());
            };
            if f.name() != "camera" {
                return Err(bad());
            }
            let mut ints = [0i64; 2];
            for (k, slot) in ints.iter_mut().enumerate() {
                match m.deref(m.heap.cell(a + k as u32)) {
                    Cell::Int(n) if n > 0 => *slot = n,
                    Cell::Ref(_) => return Err(PrologError::Instantiation),
                    Cell::Int(_) => {
                        return Err(PrologError::domain_err(
                            "positive_integer",
                            m.deref(m.heap.cell(a + k as u32)),
                        ))
                    }
                    other => return Err(PrologError::type_err("integer", other)),
                }
            }
            let fov = terms::positive(m, m.heap.cell(a + 2))?;
            let near = terms::positive(m, m.heap.cell(a + 3))?;
            let far = terms::positive(m, m.heap.cell(a + 4))?;
            // An image (ids and depths, 8 bytes a pixel) is allocated per
            // render: beyond MAX_CAMERA_SIDE a side or MAX_CAMERA_PIXELS in
            // all (8K UHD) a camera is no camera a robot has.
            if fov >= std::f64::consts::PI
                || far <= near
                || ints.iter().any(|&n| n > MAX_CAMERA_SIDE)
                || ints[0] * ints[1] > MAX_CAMERA_PIXELS
            {
                return Err(bad());
            }
            ws(m).flags.camera = (ints[0], ints[1], fov, near, far);
        }
        _ => return Err(PrologError::domain_err("physics_flag", m.deref(args[0]))),
    }
    Ok(true)
}

/// The widest or tallest image the `camera` flag accepts, pixels.
pub const MAX_CAMERA_SIDE: i64 = 8192;

/// The most pixels the `camera` flag accepts (8K UHD is 7680 x 4320).
pub const MAX_CAMERA_PIXELS: i64 = 1 << 25;

/// `'$physics_flags'(?Name, -Pairs)`.
fn physics_flags(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    ctx(m, "physics_flag", 2);
    let only = match m.deref(args[0]) {
        Cell::Ref(_) => None,
        _ => Some(atom(m, args[0])?),
    };
    let f = ws(m).flags.clone();
    let mut cells = Vec::new();
    for &n in FLAG_NAMES {
        if only.is_some_and(|o| o.name() != n) {
            continue;
        }
        let v = match n {
            "stable_time" => Cell::Flt(f.stable_time),
            "visibility_threshold" => Cell::Flt(f.visibility_threshold),
            "camera" => {
                let (w, h, fov, near, far) = f.camera;
                m.heap.compound(
                    Atom::new("camera"),
                    &[
                        Cell::Int(w),
                        Cell::Int(h),
                        Cell::Flt(fov),
                        Cell::Flt(near),
                        Cell::Flt(far),
                    ],
                )
            }
            "renderer" => Cell::Atom(Atom::new(f.renderer)),
            "max_location_samples" => Cell::Int(f.max_location_samples),
            _ => Cell::Flt(f.contact_tolerance),
        };
        cells.push(
            m.heap
                .compound(atoms::MINUS, &[Cell::Atom(Atom::new(n)), v]),
        );
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[1], l))
}

/// The world predicates.
pub const WORLD_PREDICATES: &[Builtin] = &[
    det!(
        "load_urdf",
        3,
        load_urdf,
        "+file, +atom, +pose",
        "Load a robot or environment model from URDF into the current world."
    ),
    det!(
        "spawn",
        4,
        spawn4,
        "+atom, +atom, +shape, +pose",
        "Add a rigid object to the current world."
    ),
    det!(
        "spawn",
        5,
        spawn5,
        "+atom, +atom, +shape, +pose, +list",
        "Add a rigid object with options mass(Kg), static(Bool), color(R,G,B), friction(F)."
    ),
    det!(
        "remove",
        1,
        remove,
        "+object",
        "Take an object or model out of the current world."
    ),
    det!(
        "$objects",
        1,
        objects,
        "-list",
        "Names of the objects and models of the current world."
    ),
    det!(
        "$object_types",
        2,
        object_types,
        "?object, -list",
        "Object-Type pairs of the current world."
    ),
    det!(
        "object_pose",
        2,
        object_pose,
        "+object, -pose",
        "The pose of an object, model base or link."
    ),
    det!(
        "assert_pose",
        2,
        assert_pose,
        "+object, +pose",
        "Move an object or model base; undone on backtracking."
    ),
    det!(
        "$joint_states",
        3,
        joint_states,
        "+atom, ?atom, -list",
        "Joint-Value pairs of a model."
    ),
    det!(
        "set_pose",
        2,
        set_pose,
        "+object, +pose",
        "Move an object or model base for good (not undone on backtracking)."
    ),
    det!(
        "set_joint_state",
        3,
        set_joint_state,
        "+atom, +atom, +number",
        "Set a joint for good (not undone on backtracking)."
    ),
    det!(
        "assert_joint_state",
        3,
        assert_joint_state,
        "+atom, +atom, +number",
        "Set a joint; undone on backtracking."
    ),
    det!(
        "link_pose",
        3,
        link_pose,
        "+atom, +atom, -pose",
        "A link's world pose by forward kinematics."
    ),
    det!(
        "attach",
        3,
        attach,
        "+object, +atom, +atom",
        "Make an object move with a link; undone on backtracking."
    ),
    det!(
        "detach",
        1,
        detach,
        "+object",
        "Release an attached object where it is; undone on backtracking."
    ),
    det!(
        "bounding_box",
        2,
        bounding_box,
        "+object, -box",
        "Axis-aligned world box box([MinX,MinY,MinZ],[MaxX,MaxY,MaxZ])."
    ),
    det!(
        "current_world",
        1,
        current_world,
        "-world",
        "The current world's handle."
    ),
    det!(
        "$set_current_world",
        1,
        set_current_world,
        "+world",
        "Make a world current; undone on backtracking."
    ),
    det!(
        "world_copy",
        2,
        world_copy,
        "+world, -world",
        "A copy-on-write copy of a world (changing one never changes the other). It is reclaimed when backtracking undoes this call, unless its handle escaped: carried in a findall/3 answer or a caught ball it lives until backtracking over that findall/catch; asserted, nb_setval'd or in a flag it lives until world_free/1. A reclaimed world's handle is existence_error(world, W)."
    ),
    det!(
        "world_free",
        1,
        world_free,
        "+world",
        "Reclaim a world now (not the current world nor '$world'(0)); its handle is then existence_error(world, W)."
    ),
    det!(
        "world_statistics",
        1,
        world_statistics,
        "-list",
        "[live(N), created(C), reclaimed(R), kept(K)]: worlds alive, made, reclaimed, and alive until world_free/1."
    ),
    det!(
        "simulate",
        2,
        simulate,
        "+world, +number",
        "Run the physics of a world forward (at most 3600 s; Ctrl-C stops it); undone on backtracking."
    ),
    det!(
        "simulate",
        1,
        simulate1,
        "+number",
        "simulate/2 in the current world."
    ),
    det!(
        "$contacts",
        4,
        contacts,
        "?world, ?object, ?object, -list",
        "Pairs in contact."
    ),
    det!(
        "$above",
        3,
        above,
        "?world, +object, +object",
        "Box centre of the first above the second's."
    ),
    det!(
        "$stable",
        3,
        stable_list,
        "?world, ?object, -list",
        "Stable objects."
    ),
    Builtin {
        name: "poses_on",
        arity: 3,
        func: NonDet(poses_on),
        modes: "+object, +object, -pose",
        doc: "Sampled collision-free poses of an object on a support's top surface.",
        iso: false,
    },
    det!(
        "pose_xyz_yaw",
        5,
        pose_xyz_yaw,
        "?pose, ?number, ?number, ?number, ?number",
        "A pose's position and yaw, or an upright pose from them."
    ),
    det!(
        "pose_compose",
        3,
        pose_compose,
        "+pose, +pose, -pose",
        "The composition A*B."
    ),
    det!(
        "pose_inverse",
        2,
        pose_inverse,
        "+pose, -pose",
        "The inverse pose."
    ),
    det!(
        "pose_distance",
        3,
        pose_distance,
        "+pose, +pose, -number",
        "Distance between two poses' positions, metres."
    ),
    det!(
        "set_physics_flag",
        2,
        set_physics_flag,
        "+atom, +term",
        "Set a physics flag."
    ),
    det!(
        "$physics_flags",
        2,
        physics_flags,
        "?atom, -list",
        "Flag-Value pairs."
    ),
];
