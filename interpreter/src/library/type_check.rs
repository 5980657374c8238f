//! Type checking (ISO 8.3): `var/1`, `atom/1`, `callable/1` and the other
//! classification tests, SWI-Prolog's `is_list/1`, `ground/1`, `string/1`,
//! `cyclic_term/1`, `blob/2`, and `must_be/2` / `is_of_type/2` of SWI's
//! library(error).
//!
//! The module also holds the term walks that the term and sorting builtins
//! share (`terms.rs`): the list walk with Brent's cycle detection, the
//! groundness and acyclicity tests. All of them use explicit work lists, so
//! a 1,000,000-element list or a deeply nested term costs heap memory, not
//! Rust stack. Cyclic terms (which unification without occurs check can
//! make) never make a walk loop: past a budget of visited compounds a walk
//! remembers what it has seen, as `unify` does.

use crate::machine::copy;
use crate::machine::database::{Builtin, NativeFn::Det};
use crate::machine::error::{Culprit, PResult, PrologError};
use crate::machine::heap::Heap;
use crate::machine::Machine;
use crate::term::{atoms, Atom, Cell, Store};
use rustc_hash::{FxHashMap, FxHashSet};

/// Compounds a walk visits before it starts remembering them (so that small
/// terms never pay for a hash set, and cyclic ones still terminate).
pub const VISIT_BUDGET: usize = 1 << 20;

/// Remembers visited compounds once a walk has gone past [`VISIT_BUDGET`],
/// or sooner once it has met a compound a second time.
#[derive(Default)]
pub struct Visited {
    count: usize,
    /// Brent's mark: the compound visited at the last power-of-two count.
    mark: Option<u32>,
    seen: Option<FxHashSet<u32>>,
}

impl Visited {
    /// Should the walk expand the compound at `addr`? Always yes until the
    /// budget is spent or the walk meets its mark again (a compound
    /// visited twice: shared, or on a cycle); afterwards only the first
    /// time it is seen. The mark, renewed at every power-of-two count,
    /// finds a cycle within a few times its length (Brent), so a small
    /// cyclic term costs a few visits, not the whole budget; a tree never
    /// meets its mark.
    #[inline]
    pub fn first(&mut self, addr: u32) -> bool {
        self.count += 1;
        if self.seen.is_none() && self.count < VISIT_BUDGET {
            if self.mark != Some(addr) {
                if self.count.is_power_of_two() {
                    self.mark = Some(addr);
                }
                return true;
            }
            self.seen = Some(FxHashSet::default());
        }
        self.seen
            .get_or_insert_with(FxHashSet::default)
            .insert(addr)
    }
}

/// Queue the arguments of the (dereferenced) compound `c` on `work`, the
/// first argument on top, unless `vis` says it was expanded before.
#[inline]
pub fn push_args(h: &Heap, c: Cell, vis: &mut Visited, work: &mut Vec<Cell>) {
    let (a, first, n) = match c {
        Cell::Lst(a) => (a, a, 2),
        Cell::Cmp(a) => match h.cell(a) {
            Cell::Fun(_, n) => (a, a + 1, n),
            _ => return,
        },
        _ => return,
    };
    if vis.first(a) {
        for k in (0..n).rev() {
            work.push(h.cell(first + k));
        }
    }
}

/// What walking a term along its list tails found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ListShape {
    /// A proper list of this many elements.
    Proper(usize),
    /// A partial list: this many elements, then the unbound tail variable.
    Partial(usize, Cell),
    /// Not a list: this many elements, then this non-list tail.
    NotList(usize, Cell),
    /// The tails form a cycle.
    Cyclic,
}

/// Walk the list `l` to its end. Brent's algorithm (a mark that moves to
/// the current pair at every power of two) finds cycles without memory.
pub fn list_shape<S: Store>(s: &S, l: Cell) -> ListShape {
    let mut n = 0usize;
    let mut c = s.deref(l);
    let mut mark = u32::MAX;
    let mut limit = 2usize;
    loop {
        match c {
            Cell::Lst(a) => {
                if a == mark {
                    return ListShape::Cyclic;
                }
                n += 1;
                if n == limit {
                    mark = a;
                    limit = limit.saturating_mul(2);
                }
                c = s.deref(s.cell(a + 1));
            }
            Cell::Atom(atoms::NIL) => return ListShape::Proper(n),
            Cell::Ref(_) => return ListShape::Partial(n, c),
            _ => return ListShape::NotList(n, c),
        }
    }
}

/// A culprit for an error term that is safe to copy: the term itself, or
/// the atom `'<cyclic term>'` for a cyclic one (the engine's error balls are
/// flat copies and cannot hold a cycle; SWI-Prolog prints the cyclic term).
pub fn safe_culprit(h: &Heap, c: Cell) -> Culprit {
    if is_acyclic(h, c) {
        Culprit::Cell(c)
    } else {
        Culprit::Atom(Atom::new("<cyclic term>"))
    }
}

/// `type_error(list, L)` for a term known not to be a list.
pub fn not_a_list(h: &Heap, l: Cell) -> PrologError {
    PrologError::Type(Atom::new("list"), safe_culprit(h, l))
}

/// The elements of the proper list `l`; instantiation error for a partial
/// list, `type_error(list, L)` for anything else (ISO 7.12.2).
pub fn list_items(h: &Heap, l: Cell) -> PResult<Vec<Cell>> {
    match list_shape(h, l) {
        ListShape::Proper(n) => {
            let mut v = Vec::with_capacity(n);
            let mut c = h.deref(l);
            while let Cell::Lst(a) = c {
                v.push(h.cell(a));
                c = h.deref(h.cell(a + 1));
            }
            Ok(v)
        }
        ListShape::Partial(..) => Err(PrologError::Instantiation),
        _ => Err(not_a_list(h, l)),
    }
}

/// Is `t` ground (no unbound variables)?
pub fn is_ground(h: &Heap, t: Cell) -> bool {
    let mut work = vec![t];
    let mut vis = Visited::default();
    while let Some(c) = work.pop() {
        match h.deref(c) {
            Cell::Ref(_) => return false,
            c => push_args(h, c, &mut vis, &mut work),
        }
    }
    true
}

/// Is `t` a finite (rational-tree-free) term?
pub fn is_acyclic(h: &Heap, t: Cell) -> bool {
    // The writer's cycle finder: a plain walk within a budget, then the
    // exact depth-first search for back edges (`term/cycles.rs`).
    crate::term::cycles::cycle_points(h, t).is_empty()
}

/// Is `c` (dereferenced) callable: an atom or a compound?
pub fn is_callable(c: Cell) -> bool {
    matches!(c, Cell::Atom(_) | Cell::Cmp(_) | Cell::Lst(_))
}

// ----------------------------------------------------------------- tests

/// The type tests that look at one cell (ISO 8.3, and SWI-Prolog's
/// `string/1`): each native is whether its argument, dereferenced, is of
/// one kind.
macro_rules! cell_tests {
    ($($name:ident => $test:expr;)+) => {
        $(
            fn $name(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
                let test: fn(Cell) -> bool = $test;
                Ok(test(m.deref(args[0])))
            }
        )+
    };
}

cell_tests! {
    var1 => |c| matches!(c, Cell::Ref(_));
    nonvar1 => |c| !matches!(c, Cell::Ref(_));
    atom1 => |c| matches!(c, Cell::Atom(_));
    number1 => |c| c.is_number();
    integer1 => |c| c.is_integer();
    float1 => |c| matches!(c, Cell::Flt(_));
    atomic1 => |c| c.is_atomic();
    compound1 => |c| c.is_compound();
    callable1 => is_callable;
    string1 => |c| matches!(c, Cell::Str(_));
}

fn is_list1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(matches!(list_shape(&m.heap, args[0]), ListShape::Proper(_)))
}

fn ground1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(is_ground(&m.heap, args[0]))
}

/// There are no dicts in envision: `is_dict/1` is always false.
fn is_dict1(_m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    Ok(false)
}

/// `blob(X, Type)`: atoms are blobs of type `text`; `[]` is SWI-Prolog's
/// `reserved_symbol`. Nothing else is a blob (no stream or clause handles
/// are blobs here).
fn blob2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    match m.deref(args[0]) {
        Cell::Atom(a) => {
            let ty = if a == atoms::NIL {
                Atom::new("reserved_symbol")
            } else {
                Atom::new("text")
            };
            Ok(m.unify(args[1], Cell::Atom(ty)))
        }
        _ => Ok(false),
    }
}

fn cyclic_term1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(!is_acyclic(&m.heap, args[0]))
}

fn acyclic_term1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(is_acyclic(&m.heap, args[0]))
}

// ------------------------------------------------------------- must_be/2

/// Types whose check needs the term to be ground before a type error is
/// given (SWI library(error) `ground_type/1`).
fn ground_type(name: &str, arity: u32) -> bool {
    matches!(
        (name, arity),
        ("ground", 0)
            | ("oneof", 1)
            | ("stream", 0)
            | ("text", 0)
            | ("string", 0)
            | ("rational", 0)
    )
}

/// The types SWI-Prolog's `has_type/2` knows (name, arity).
fn known_type(name: &str, arity: u32) -> bool {
    matches!(
        (name, arity),
        ("any", 0)
            | ("atom", 0)
            | ("atomic", 0)
            | ("between", 2)
            | ("boolean", 0)
            | ("callable", 0)
            | ("char", 0)
            | ("code", 0)
            | ("chars", 0)
            | ("codes", 0)
            | ("text", 0)
            | ("compound", 0)
            | ("constant", 0)
            | ("float", 0)
            | ("ground", 0)
            | ("cyclic", 0)
            | ("acyclic", 0)
            | ("integer", 0)
            | ("nonneg", 0)
            | ("positive_integer", 0)
            | ("negative_integer", 0)
            | ("nonvar", 0)
            | ("number", 0)
            | ("oneof", 1)
            | ("pair", 0)
            | ("proper_list", 0)
            | ("list", 0)
            | ("list_or_partial_list", 0)
            | ("symbol", 0)
            | ("var", 0)
            | ("rational", 0)
            | ("string", 0)
            | ("stream", 0)
            | ("encoding", 0)
            | ("dict", 0)
            | ("list", 1)
            | ("type", 0)
    )
}

/// Encodings SWI-Prolog's `current_encoding/1` lists.
const ENCODINGS: &[&str] = &[
    "octet",
    "ascii",
    "iso_latin_1",
    "text",
    "utf8",
    "unicode_be",
    "unicode_le",
    "utf16be",
    "utf16le",
    "wchar_t",
];

/// Name and arity of a (dereferenced) type term; `None` for a non-callable.
fn type_key(h: &Heap, ty: Cell) -> Option<(&'static str, u32, u32)> {
    match ty {
        Cell::Atom(a) => Some((a.name(), 0, 0)),
        Cell::Cmp(_) => h.functor_of(ty).map(|(f, n, a)| (f.name(), n, a)),
        _ => None,
    }
}

fn is_char(c: Cell) -> bool {
    match c {
        Cell::Atom(a) => {
            let mut it = a.name().chars();
            it.next().is_some() && it.next().is_none()
        }
        _ => false,
    }
}

fn is_code(c: Cell) -> bool {
    matches!(c, Cell::Int(i) if (0..=0x10FFFF).contains(&i))
}

/// Every element of the proper list `l` satisfies `ok`.
fn all_items(h: &Heap, l: Cell, ok: fn(Cell) -> bool) -> bool {
    match list_items(h, l) {
        Ok(v) => v.iter().all(|&c| ok(h.deref(c))),
        Err(_) => false,
    }
}

/// Arithmetic comparison of two numbers (`=:=` semantics: `1 =:= 1.0`).
fn num_cmp(h: &Heap, a: Cell, b: Cell) -> Option<std::cmp::Ordering> {
    use crate::machine::unify::{cmp_float_int, integer_value};
    let big = |c: Cell| integer_value(h, c);
    match (a, b) {
        (Cell::Flt(x), Cell::Flt(y)) => x.partial_cmp(&y),
        (Cell::Flt(x), _) => {
            if x.is_nan() {
                return None;
            }
            Some(cmp_float_int(x, &big(b)?))
        }
        (_, Cell::Flt(y)) => {
            if y.is_nan() {
                return None;
            }
            Some(cmp_float_int(y, &big(a)?).reverse())
        }
        _ => Some(big(a)?.cmp(&big(b)?)),
    }
}

/// `has_type(Type, X)` of SWI library(error), iteratively: `list(T)` pushes
/// a check per element instead of recursing.
fn has_type(m: &mut Machine, ty: Cell, x: Cell) -> PResult<bool> {
    let mut work = vec![(ty, x)];
    while let Some((ty, x)) = work.pop() {
        let ty = m.deref(ty);
        let x = m.deref(x);
        let Some((name, arity, a)) = type_key(&m.heap, ty) else {
            return Ok(false);
        };
        let ok = match (name, arity) {
            ("any", 0) => true,
            ("atom", 0) | ("symbol", 0) => matches!(x, Cell::Atom(_)),
            ("atomic", 0) | ("constant", 0) => x.is_atomic(),
            ("between", 2) => {
                let lo = m.deref(m.heap.cell(a));
                let hi = m.deref(m.heap.cell(a + 1));
                if lo.is_integer() {
                    // between/3 semantics: X, L and H integers (H may be inf).
                    let hi_ok = match hi {
                        Cell::Atom(h) if h.name() == "inf" || h.name() == "infinite" => true,
                        Cell::Ref(_) => return Err(PrologError::Instantiation),
                        c if c.is_integer() => false,
                        c => return Err(PrologError::type_err("integer", c)),
                    };
                    x.is_integer()
                        && num_cmp(&m.heap, x, lo).is_some_and(|o| o.is_ge())
                        && (hi_ok || num_cmp(&m.heap, x, hi).is_some_and(|o| o.is_le()))
                } else {
                    x.is_number()
                        && num_cmp(&m.heap, x, lo).is_some_and(|o| o.is_ge())
                        && num_cmp(&m.heap, x, hi).is_some_and(|o| o.is_le())
                }
            }
            ("boolean", 0) => {
                matches!(x, Cell::Atom(b) if b == atoms::TRUE || b == atoms::FALSE)
            }
            ("callable", 0) => is_callable(x),
            ("char", 0) => is_char(x),
            ("code", 0) => is_code(x),
            ("chars", 0) => all_items(&m.heap, x, is_char),
            ("codes", 0) => all_items(&m.heap, x, is_code),
            ("text", 0) => {
                matches!(x, Cell::Atom(_) | Cell::Str(_))
                    || all_items(&m.heap, x, is_char)
                    || all_items(&m.heap, x, is_code)
            }
            ("compound", 0) => x.is_compound(),
            ("float", 0) => matches!(x, Cell::Flt(_)),
            ("ground", 0) => is_ground(&m.heap, x),
            ("cyclic", 0) => !is_acyclic(&m.heap, x),
            ("acyclic", 0) => is_acyclic(&m.heap, x),
            ("integer", 0) | ("rational", 0) => x.is_integer(),
            ("nonneg", 0) => {
                x.is_integer() && num_cmp(&m.heap, x, Cell::Int(0)).is_some_and(|o| o.is_ge())
            }
            ("positive_integer", 0) => {
                x.is_integer() && num_cmp(&m.heap, x, Cell::Int(0)).is_some_and(|o| o.is_gt())
            }
            ("negative_integer", 0) => {
                x.is_integer() && num_cmp(&m.heap, x, Cell::Int(0)).is_some_and(|o| o.is_lt())
            }
            ("nonvar", 0) => !matches!(x, Cell::Ref(_)),
            ("var", 0) => matches!(x, Cell::Ref(_)),
            ("number", 0) => x.is_number(),
            ("oneof", 1) => {
                // ground(X), memberchk(X, L): X is ground, so unification
                // with an element is identity or matching a variable of L.
                if !is_ground(&m.heap, x) {
                    false
                } else {
                    let l = m.heap.cell(a);
                    oneof_member(m, x, l)
                }
            }
            ("pair", 0) => matches!(m.heap.functor_of(x), Some((f, 2, _)) if f == atoms::MINUS),
            ("proper_list", 0) | ("list", 0) => {
                matches!(list_shape(&m.heap, x), ListShape::Proper(_))
            }
            ("list_or_partial_list", 0) => matches!(
                list_shape(&m.heap, x),
                ListShape::Proper(_) | ListShape::Partial(..)
            ),
            ("string", 0) => matches!(x, Cell::Str(_)),
            ("stream", 0) => is_stream(m, x)?,
            ("encoding", 0) => matches!(x, Cell::Atom(e) if ENCODINGS.contains(&e.name())),
            ("dict", 0) => false,
            ("list", 1) => {
                let et = m.heap.cell(a);
                match list_items(&m.heap, x) {
                    Ok(items) => {
                        // SWI's element_types/2 insists on a bound element
                        // type, even for the empty list.
                        if matches!(m.deref(et), Cell::Ref(_)) {
                            return Err(PrologError::Instantiation);
                        }
                        for &it in items.iter().rev() {
                            work.push((et, it));
                        }
                        true
                    }
                    Err(_) => false,
                }
            }
            ("type", 0) => {
                is_ground(&m.heap, x)
                    && type_key(&m.heap, x).is_some_and(|(n, k, _)| known_type(n, k))
            }
            _ => false,
        };
        if !ok {
            return Ok(false);
        }
    }
    Ok(true)
}

/// `\+ \+ memberchk(X, L)` for a ground X: some element of L is X or
/// matches it (variables of L are only tested, never bound).
fn oneof_member(m: &mut Machine, x: Cell, l: Cell) -> bool {
    let Ok(items) = list_items(&m.heap, l) else {
        // memberchk/2 over a partial list would bind its tail; treat the
        // known elements only.
        let mut c = m.deref(l);
        while let Cell::Lst(a) = c {
            if matches_ground(&m.heap, m.heap.cell(a), x) {
                return true;
            }
            c = m.deref(m.heap.cell(a + 1));
        }
        return false;
    };
    items.iter().any(|&it| matches_ground(&m.heap, it, x))
}

/// Does the (possibly non-ground) `pat` unify with the ground term `g`?
/// One-sided, so no binding is made: a repeated variable of `pat` must meet
/// identical subterms.
fn matches_ground(h: &Heap, pat: Cell, g: Cell) -> bool {
    use crate::machine::unify::compare;
    let mut binds: FxHashMap<u32, Cell> = FxHashMap::default();
    let mut work = vec![(pat, g)];
    // Pairs of compounds, not `Visited`'s single compounds: a subterm the
    // pattern shares may meet different parts of `g`.
    let mut visited = 0usize;
    let mut seen: Option<FxHashSet<(u32, u32)>> = None;
    while let Some((p, g)) = work.pop() {
        let p = h.deref(p);
        let g = h.deref(g);
        match p {
            Cell::Ref(v) => {
                if let Some(&old) = binds.get(&v) {
                    if compare(h, old, g) != std::cmp::Ordering::Equal {
                        return false;
                    }
                } else {
                    binds.insert(v, g);
                }
            }
            Cell::Lst(a) | Cell::Cmp(a) => {
                let (Some((f1, n1, a1)), Some((f2, n2, a2))) = (h.functor_of(p), h.functor_of(g))
                else {
                    return false;
                };
                if f1 != f2 || n1 != n2 {
                    return false;
                }
                let (Cell::Lst(b) | Cell::Cmp(b)) = g else {
                    return false;
                };
                visited += 1;
                if visited < VISIT_BUDGET
                    || seen.get_or_insert_with(FxHashSet::default).insert((a, b))
                {
                    for k in 0..n1 {
                        work.push((h.cell(a1 + k), h.cell(a2 + k)));
                    }
                }
            }
            _ => {
                if compare(h, p, g) != std::cmp::Ordering::Equal {
                    return false;
                }
            }
        }
    }
    true
}

/// `is_stream/1`, when the stream library defines it.
fn is_stream(m: &mut Machine, x: Cell) -> PResult<bool> {
    let name = Atom::new("is_stream");
    if m.db.lookup(name, 1).is_none() {
        return Ok(false);
    }
    let g = m.heap.compound(name, &[x]);
    m.solve_once(g)
}

/// `error(Formal, _)` with an unbound context, as SWI library(error) throws.
fn plain_error(m: &mut Machine, name: &str, args: &[Cell]) -> PrologError {
    for &a in args {
        if !is_acyclic(&m.heap, a) {
            // The ball must be a finite copy (see safe_culprit).
            let culprits: Vec<Cell> = args
                .iter()
                .map(|&c| {
                    if is_acyclic(&m.heap, c) {
                        c
                    } else {
                        Cell::Atom(Atom::new("<cyclic term>"))
                    }
                })
                .collect();
            return plain_error(m, name, &culprits);
        }
    }
    let formal = m.heap.compound(Atom::new(name), args);
    let ctx = m.heap.new_var();
    let e = m.heap.compound(atoms::ERROR, &[formal, ctx]);
    PrologError::Thrown(copy::flat_of(&m.heap, e))
}

/// The error `must_be(Type, X)` raises when X is known not to be of Type
/// (SWI library(error) `is_not/2`), iteratively for `list(list(...))`.
fn is_not(m: &mut Machine, ty: Cell, x: Cell) -> PResult<PrologError> {
    let (mut ty, mut x) = (ty, x);
    loop {
        ty = m.deref(ty);
        x = m.deref(x);
        let key = type_key(&m.heap, ty);
        // `list`, `list(Of)`, `chars` and `codes`: a list of the wrong
        // shape, or the first element of the wrong type.
        let elem_type = match key {
            Some(("list", 0, _)) => Some(None),
            Some(("list", 1, a)) => Some(Some(m.heap.cell(a))),
            Some(("chars", 0, _)) => Some(Some(Cell::Atom(Atom::new("char")))),
            Some(("codes", 0, _)) => Some(Some(Cell::Atom(Atom::new("code")))),
            _ => None,
        };
        if let Some(of) = elem_type {
            let list_type = match (key, of) {
                (Some(("list", _, _)), _) => ty,
                (_, Some(of)) => m.heap.compound(Atom::new("list"), &[of]),
                _ => ty,
            };
            match list_shape(&m.heap, x) {
                ListShape::Partial(..) => return Ok(PrologError::Instantiation),
                ListShape::Proper(_) => {
                    let Some(of) = of else {
                        return Ok(PrologError::Instantiation);
                    };
                    if matches!(m.deref(of), Cell::Ref(_)) {
                        return Ok(PrologError::Instantiation);
                    }
                    let items = list_items(&m.heap, x)?;
                    let mut bad = None;
                    for it in items {
                        if !has_type(m, of, it)? {
                            bad = Some(it);
                            break;
                        }
                    }
                    match bad {
                        Some(it) => {
                            ty = of;
                            x = it;
                            continue;
                        }
                        None => return Ok(PrologError::Instantiation),
                    }
                }
                _ => return Ok(plain_error(m, "type_error", &[list_type, x])),
            }
        }
        return Ok(match key {
            Some(("list_or_partial_list", 0, _)) => {
                plain_error(m, "type_error", &[Cell::Atom(Atom::new("list")), x])
            }
            Some(("var", 0, _)) => plain_error(m, "uninstantiation_error", &[x]),
            Some(("cyclic", 0, _)) => plain_error(
                m,
                "domain_error",
                &[Cell::Atom(Atom::new("cyclic_term")), x],
            ),
            Some(("acyclic", 0, _)) => plain_error(
                m,
                "domain_error",
                &[Cell::Atom(Atom::new("acyclic_term")), x],
            ),
            Some((n, k, _)) if known_type(n, k) => {
                if matches!(x, Cell::Ref(_)) || (ground_type(n, k) && !is_ground(&m.heap, x)) {
                    PrologError::Instantiation
                } else {
                    plain_error(m, "type_error", &[ty, x])
                }
            }
            _ => plain_error(m, "existence_error", &[Cell::Atom(Atom::new("type")), ty]),
        });
    }
}

/// `must_be(+Type, @Term)`: succeed if Term is of Type, raise otherwise.
fn must_be2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let ty = m.deref(args[0]);
    if let Cell::Ref(_) = ty {
        return Err(plain_instantiation(m));
    }
    match has_type(m, ty, args[1]) {
        Ok(true) => return Ok(true),
        Ok(false) => {}
        Err(PrologError::Instantiation) => return Err(plain_instantiation(m)),
        Err(e) => return Err(e),
    }
    match is_not(m, ty, args[1])? {
        PrologError::Instantiation => Err(plain_instantiation(m)),
        e => Err(e),
    }
}

/// SWI library(error) raises `error(instantiation_error, _)`.
fn plain_instantiation(m: &mut Machine) -> PrologError {
    let ctx = m.heap.new_var();
    let e = m
        .heap
        .compound(atoms::ERROR, &[Cell::Atom(atoms::INSTANTIATION_ERROR), ctx]);
    PrologError::Thrown(copy::flat_of(&m.heap, e))
}

/// `is_of_type(+Type, @Term)`: Term is of Type (unknown types fail).
fn is_of_type2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let ty = m.deref(args[0]);
    if let Cell::Ref(_) = ty {
        return Err(plain_instantiation(m));
    }
    match has_type(m, ty, args[1]) {
        Err(PrologError::Instantiation) => Err(plain_instantiation(m)),
        r => r,
    }
}

macro_rules! test1 {
    ($name:expr, $f:expr, $doc:expr, $iso:expr) => {
        Builtin {
            name: $name,
            arity: 1,
            func: Det($f),
            modes: "@term",
            doc: $doc,
            iso: $iso,
        }
    };
}

/// This file's table.
pub const TYPE_CHECK: &[Builtin] = &[
    test1!("var", var1, "Term is an unbound variable.", true),
    test1!("nonvar", nonvar1, "Term is not an unbound variable.", true),
    test1!("atom", atom1, "Term is an atom.", true),
    test1!("number", number1, "Term is an integer or a float.", true),
    test1!("integer", integer1, "Term is an integer.", true),
    test1!("float", float1, "Term is a float.", true),
    test1!(
        "atomic",
        atomic1,
        "Term is an atom, a number or a string.",
        true
    ),
    test1!(
        "compound",
        compound1,
        "Term is a compound term (lists included).",
        true
    ),
    test1!(
        "callable",
        callable1,
        "Term is an atom or a compound term.",
        true
    ),
    test1!("is_list", is_list1, "Term is a proper list.", false),
    test1!(
        "ground",
        ground1,
        "Term contains no unbound variables.",
        true
    ),
    test1!("string", string1, "Term is a string object.", false),
    test1!(
        "is_dict",
        is_dict1,
        "Term is a dict (never: envision has no dicts).",
        false
    ),
    test1!(
        "cyclic_term",
        cyclic_term1,
        "Term is a cyclic (rational) term.",
        false
    ),
    test1!(
        "acyclic_term",
        acyclic_term1,
        "Term is a finite term.",
        true
    ),
    builtin!(
        "blob",
        2,
        Det(blob2),
        "@term, ?atom",
        "Term is a blob of Type (atoms are of type text).",
        false
    ),
    builtin!(
        "must_be",
        2,
        Det(must_be2),
        "+type, @term",
        "Term is of Type, else raise the matching error (library(error)).",
        false
    ),
    builtin!(
        "is_of_type",
        2,
        Det(is_of_type2),
        "+type, @term",
        "Term is of Type (library(error) types).",
        false
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn list_shapes() {
        let mut h = Heap::default();
        let v = h.new_var();
        let l = h.list_with_tail(&[Cell::Int(1), Cell::Int(2)], v);
        assert_eq!(list_shape(&h, l), ListShape::Partial(2, v));
        let p = h.list(&[Cell::Int(1)]);
        assert_eq!(list_shape(&h, p), ListShape::Proper(1));
        let bad = h.list_with_tail(&[Cell::Int(1)], Cell::Int(3));
        assert_eq!(list_shape(&h, bad), ListShape::NotList(1, Cell::Int(3)));
        // A cycle: [1,2,3|L] with L bound to the second pair.
        let c = h.list_with_tail(&[Cell::Int(1), Cell::Int(2), Cell::Int(3)], Cell::Ref(0));
        let Cell::Lst(a) = c else { panic!() };
        let w = h.new_var();
        let Cell::Ref(wa) = w else { panic!() };
        h.cells[a as usize + 5] = w;
        h.cells[wa as usize] = Cell::Lst(a + 2);
        assert_eq!(list_shape(&h, c), ListShape::Cyclic);
        assert!(!is_acyclic(&h, c));
        assert!(is_acyclic(&h, p));
    }

    /// `X = f(X, Y)` (or `f(X, a)` without a variable).
    fn small_cycle(h: &mut Heap, second: Option<Cell>) -> Cell {
        let x = h.new_var();
        let y = second.unwrap_or_else(|| h.new_var());
        let t = h.compound(Atom::new("f"), &[x, y]);
        let Cell::Ref(xa) = x else { unreachable!() };
        h.cells[xa as usize] = t;
        t
    }

    #[test]
    fn a_walk_meets_a_small_cycle_at_once() {
        // Found by the run_program fuzz target: each walk of a two-cell
        // cyclic term (ground/1, term_variables/2, ...) went round it 2^20
        // times, about 30 ms, before it started remembering compounds.
        let mut v = Visited::default();
        assert!(v.first(7));
        assert!(v.first(7), "met again: remembered, expanded this once");
        assert!(!v.first(7));
        assert_eq!(v.count, 3);
        // A tree never meets its mark, so never pays for the set.
        let mut t = Visited::default();
        assert!((0..10_000).all(|a| t.first(a)));
        assert!(t.seen.is_none());
        let mut h = Heap::default();
        let c = small_cycle(&mut h, None);
        assert!(!is_ground(&h, c));
        let g = small_cycle(&mut h, Some(Cell::Atom(Atom::new("a"))));
        assert!(is_ground(&h, g));
        assert!(!is_acyclic(&h, g));
    }

    #[test]
    fn a_shared_pattern_subterm_meets_each_part() {
        // matches_ground(f(P, P, P), G) with P = g(V): each P meets its
        // own part of G (a set of pattern compounds alone would skip the
        // third).
        let mut h = Heap::default();
        let v = h.new_var();
        let p = h.compound(Atom::new("g"), &[v]);
        let pat = h.compound(Atom::new("f"), &[p, p, p]);
        let g1 = h.compound(Atom::new("g"), &[Cell::Int(1)]);
        let g2 = h.compound(Atom::new("g"), &[Cell::Int(2)]);
        let same = h.compound(Atom::new("f"), &[g1, g1, g1]);
        let differ = h.compound(Atom::new("f"), &[g1, g1, g2]);
        assert!(matches_ground(&h, pat, same));
        assert!(!matches_ground(&h, pat, differ));
    }

    #[test]
    fn long_list_walks() {
        let mut h = Heap::default();
        let items: Vec<Cell> = (0..1_000_000).map(Cell::Int).collect();
        let l = h.list(&items);
        assert_eq!(list_shape(&h, l), ListShape::Proper(1_000_000));
        assert!(is_ground(&h, l));
        assert!(is_acyclic(&h, l));
    }
}
