//! Reading and writing the contract's terms (section 1 of predicates.md):
//! numbers, poses, shapes, object references and world handles, with the
//! ISO errors a malformed argument raises.

use crate::pose::Pose;
use crate::world::shapes::{Bbox, ShapeSpec};
use crate::world::snapshots::WorldState;
use crate::world::{Target, World};
use envision_interpreter::machine::copy;
use envision_interpreter::{atoms, Atom, Cell, Culprit, Machine, PResult, PrologError, Store};
use num_traits::ToPrimitive;
use rapier3d::glamx::{DQuat, DVec3};

/// A number argument as `f64`.
pub fn num(m: &Machine, c: Cell) -> PResult<f64> {
    match m.deref(c) {
        Cell::Int(i) => Ok(i as f64),
        Cell::Flt(f) => Ok(f),
        Cell::Big(i) => Ok(m.heap.big(i).to_f64().unwrap_or(f64::NAN)),
        Cell::Ref(_) => Err(PrologError::Instantiation),
        other => Err(PrologError::type_err("number", other)),
    }
}

/// A number that must be positive (`domain_error(positive_number, X)`).
pub fn positive(m: &Machine, c: Cell) -> PResult<f64> {
    let v = num(m, c)?;
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(PrologError::domain_err("positive_number", m.deref(c)))
    }
}

/// A number that must not be negative.
pub fn non_negative(m: &Machine, c: Cell) -> PResult<f64> {
    let v = num(m, c)?;
    if v >= 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(PrologError::domain_err("not_less_than_zero", m.deref(c)))
    }
}

/// An atom argument.
pub fn atom(m: &Machine, c: Cell) -> PResult<Atom> {
    match m.deref(c) {
        Cell::Atom(a) => Ok(a),
        Cell::Ref(_) => Err(PrologError::Instantiation),
        other => Err(PrologError::type_err("atom", other)),
    }
}

/// A file name: an atom or a string.
pub fn text(m: &Machine, c: Cell) -> PResult<String> {
    match m.deref(c) {
        Cell::Atom(a) => Ok(a.name().to_string()),
        Cell::Str(s) => Ok(m.heap.string(s).to_string()),
        Cell::Ref(_) => Err(PrologError::Instantiation),
        other => Err(PrologError::type_err("atom", other)),
    }
}

/// The elements of a proper list of exactly `n` numbers; `None` when the
/// term is not such a list (the caller names the right type error).
fn numbers(m: &Machine, c: Cell, n: usize) -> PResult<Option<Vec<f64>>> {
    let mut out = Vec::with_capacity(n);
    let mut c = m.deref(c);
    loop {
        match c {
            Cell::Atom(atoms::NIL) => break,
            Cell::Lst(a) => {
                match m.deref(m.heap.cell(a)) {
                    Cell::Ref(_) => return Err(PrologError::Instantiation),
                    Cell::Int(i) => out.push(i as f64),
                    Cell::Flt(f) => out.push(f),
                    Cell::Big(i) => out.push(m.heap.big(i).to_f64().unwrap_or(f64::NAN)),
                    _ => return Ok(None),
                }
                if out.len() > n {
                    return Ok(None);
                }
                c = m.deref(m.heap.cell(a + 1));
            }
            Cell::Ref(_) => return Err(PrologError::Instantiation),
            _ => return Ok(None),
        }
    }
    Ok(if out.len() == n && out.iter().all(|v| v.is_finite()) {
        Some(out)
    } else {
        None
    })
}

/// `pose([X,Y,Z], [QX,QY,QZ,QW])`; anything else is `type_error(pose, T)`
/// (an unbound part is an instantiation error). The quaternion is
/// normalised; a zero quaternion is no rotation, hence not a pose.
pub fn pose(m: &Machine, c: Cell) -> PResult<Pose> {
    let t = m.deref(c);
    if let Cell::Ref(_) = t {
        return Err(PrologError::Instantiation);
    }
    let bad = || PrologError::type_err("pose", t);
    let Some((f, 2, a)) = m.heap.functor_of(t) else {
        return Err(bad());
    };
    if f.name() != "pose" {
        return Err(bad());
    }
    let xyz = numbers(m, m.heap.cell(a), 3)?.ok_or_else(bad)?;
    let q = numbers(m, m.heap.cell(a + 1), 4)?.ok_or_else(bad)?;
    let q = DQuat::from_xyzw(q[0], q[1], q[2], q[3]);
    if q.length() < 1e-9 {
        return Err(bad());
    }
    Ok(Pose::new(DVec3::new(xyz[0], xyz[1], xyz[2]), q))
}

/// Build `[A, B, C]` of floats.
pub fn float_list(m: &mut Machine, v: &[f64]) -> Cell {
    let cells: Vec<Cell> = v.iter().map(|&x| Cell::Flt(clean(x))).collect();
    m.heap.list(&cells)
}

/// Round away float noise below a nanometre so printed poses read as the
/// numbers a KB wrote (1.0, not 0.9999999999999998).
pub fn clean(x: f64) -> f64 {
    snap(x, 1e9)
}

/// `x` rounded to a multiple of `1 / per`, without a negative zero.
fn snap(x: f64, per: f64) -> f64 {
    let r = (x * per).round() / per;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// `permission_error(open, source_sink, File)`: a file that could not be
/// written.
pub fn cannot_open(m: &Machine, file: Cell) -> PrologError {
    PrologError::permission_err("open", "source_sink", m.deref(file))
}

/// The pose term of `p`.
pub fn pose_term(m: &mut Machine, p: &Pose) -> Cell {
    // One sign for a rotation (w >= 0) so that equal rotations print alike.
    let q = if p.q.w < 0.0 { -p.q } else { p.q };
    let t = float_list(m, &[p.t.x, p.t.y, p.t.z]);
    let r = float_list(m, &[q.x, q.y, q.z, q.w]);
    m.heap.compound(Atom::new("pose"), &[t, r])
}

/// Round to a micrometre: boxes come from parry's single precision, whose
/// last digits are noise (0.040000003 for a 4 cm radius).
pub fn micro(x: f64) -> f64 {
    snap(x, 1e6)
}

/// `box([MinX,MinY,MinZ], [MaxX,MaxY,MaxZ])`, to the micrometre.
pub fn bbox_term(m: &mut Machine, b: &Bbox) -> Cell {
    let lo = float_list(m, &[micro(b.min.x), micro(b.min.y), micro(b.min.z)]);
    let hi = float_list(m, &[micro(b.max.x), micro(b.max.y), micro(b.max.z)]);
    m.heap.compound(Atom::new("box"), &[lo, hi])
}

/// A shape term (section 1): sizes must be positive numbers.
pub fn shape(m: &Machine, c: Cell) -> PResult<ShapeSpec> {
    let t = m.deref(c);
    if let Cell::Ref(_) = t {
        return Err(PrologError::Instantiation);
    }
    let (name, arity, a) = match t {
        Cell::Atom(n) => (n, 0, 0),
        _ => m
            .heap
            .functor_of(t)
            .ok_or_else(|| PrologError::type_err("shape", t))?,
    };
    let arg = |k: u32| m.heap.cell(a + k);
    Ok(match (name.name(), arity) {
        ("box", 3) => ShapeSpec::Box(
            positive(m, arg(0))?,
            positive(m, arg(1))?,
            positive(m, arg(2))?,
        ),
        ("cylinder", 2) => ShapeSpec::Cylinder(positive(m, arg(0))?, positive(m, arg(1))?),
        ("sphere", 1) => ShapeSpec::Sphere(positive(m, arg(0))?),
        ("mesh", 1) => ShapeSpec::Mesh(text(m, arg(0))?, [1.0; 3]),
        ("mesh", 2) => {
            let s = m.deref(arg(1));
            let scale = match s {
                Cell::Int(_) | Cell::Flt(_) | Cell::Big(_) => [positive(m, s)?; 3],
                _ => match numbers(m, s, 3)? {
                    Some(v) if v.iter().all(|x| *x > 0.0) => [v[0], v[1], v[2]],
                    Some(_) => return Err(PrologError::domain_err("positive_number", s)),
                    None => return Err(PrologError::type_err("number", s)),
                },
            };
            ShapeSpec::Mesh(text(m, arg(0))?, scale)
        }
        _ => return Err(PrologError::type_err("shape", t)),
    })
}

/// The handle term of world `w`.
pub fn world_term(m: &mut Machine, w: usize) -> Cell {
    m.heap.compound(Atom::new("$world"), &[Cell::Int(w as i64)])
}

/// A world argument: unbound means the current world; otherwise a
/// `'$world'(N)` handle of this engine.
pub fn world(m: &mut Machine, c: Cell) -> PResult<usize> {
    let t = m.deref(c);
    match t {
        Cell::Ref(_) => Ok(m.ext::<WorldState>().current),
        _ => {
            if let Some((f, 1, a)) = m.heap.functor_of(t) {
                if f.name() == "$world" {
                    if let Cell::Int(n) = m.deref(m.heap.cell(a)) {
                        if n >= 0 && m.ext::<WorldState>().worlds.contains(n as usize) {
                            return Ok(n as usize);
                        }
                    }
                    return Err(PrologError::existence_err("world", t));
                }
            }
            Err(PrologError::type_err("world", t))
        }
    }
}

/// An object or model by name, else through the KB's `alias(Short, Ref)`
/// facts (predicates.md section 1: `alias(counter, link(kitchen,
/// kitchen_island_surface))`), read as a call would see them now
/// ([`crate::kb`]). An alias may name another alias, up to a few steps (a
/// cycle is then just unknown).
fn named(m: &Machine, w: &World, a: Atom) -> Option<Target> {
    let mut a = a;
    for _ in 0..8 {
        if let Some(i) = w.find_object(a) {
            return Some(Target::Object(i));
        }
        if let Some(k) = w.find_model(a) {
            return Some(Target::Model(k));
        }
        let mut next = None;
        for f in crate::kb::facts_about(m, "alias", 2, a) {
            if let Some(x) = f.atom(1) {
                next = Some(x);
                break;
            }
            if let Some((mn, ln)) = f.link(1) {
                let k = w.find_model(mn)?;
                let l = *w.models[k].def.link_index.get(&ln)?;
                return Some(Target::Link(k, l));
            }
        }
        a = next?;
    }
    None
}

/// An object reference: an object or model name (or an alias of one), or
/// `link(Model, Link)`.
pub fn target(m: &Machine, w: &World, c: Cell) -> PResult<Target> {
    let t = m.deref(c);
    match t {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(a) => named(m, w, a).ok_or_else(|| PrologError::existence_err("object", t)),
        _ => {
            if let Some((f, 2, a)) = m.heap.functor_of(t) {
                if f.name() == "link" {
                    let mn = atom(m, m.heap.cell(a))?;
                    let ln = atom(m, m.heap.cell(a + 1))?;
                    let Some(k) = w.find_model(mn) else {
                        return Err(PrologError::existence_err("object", t));
                    };
                    return match w.models[k].def.link_index.get(&ln) {
                        Some(&l) => Ok(Target::Link(k, l)),
                        None => Err(PrologError::existence_err("object", t)),
                    };
                }
            }
            Err(PrologError::type_err("object", t))
        }
    }
}

/// The reference term of a target.
pub fn target_term(m: &mut Machine, w: &World, t: Target) -> Cell {
    match t {
        Target::Object(i) => Cell::Atom(w.objects[i].name),
        Target::Model(k) => Cell::Atom(w.models[k].name),
        Target::Link(k, l) => {
            let mn = Cell::Atom(w.models[k].name);
            let ln = Cell::Atom(w.models[k].def.links[l].name);
            m.heap.compound(Atom::new("link"), &[mn, ln])
        }
    }
}

/// An error whose formal term is built on the heap (for formal terms the
/// engine's error enum has no variant for, like `syntax_error(urdf(L, M))`).
pub fn custom_error(m: &mut Machine, formal: Cell) -> PrologError {
    let (n, a) = m.cur_pred;
    let ctx = m
        .heap
        .compound(atoms::SLASH, &[Cell::Atom(n), Cell::Int(a as i64)]);
    let e = m.heap.compound(atoms::ERROR, &[formal, ctx]);
    PrologError::Thrown(copy::flat_of(&m.heap, e))
}

/// An existence error over an owned term (the culprit is built now).
pub fn existence(kind: &str, culprit: Cell, m: &Machine) -> PrologError {
    PrologError::Existence(
        Atom::new(kind),
        Culprit::Flat(copy::flat_of(&m.heap, culprit)),
    )
}
