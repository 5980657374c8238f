//! The clause database at run time (ISO 13211-1 8.8 clause retrieval and
//! information, 8.9 clause creation and destruction): `asserta/1`,
//! `assertz/1`, `assert/1`, `retract/1`, `retractall/1`, `abolish/1`,
//! `clause/2`; predicate inspection (`current_predicate/1,2`,
//! `predicate_property/2`); and SWI-Prolog's `listing/0,1` and
//! `portray_clause/1`.
//!
//! Every inspection works on a snapshot of the predicate's clause list taken
//! when the call starts, which is ISO's logical update view (7.5.4): clauses
//! asserted or retracted while `retract/1` or `clause/2` is backtracking are
//! not seen by it. A clause keeps its source term, which is put on the heap
//! to be unified; candidates are first filtered by their first-argument key,
//! and the native leaves no choicepoint when no later clause can match, so
//! that `retract(counter(N))` is deterministic as in SWI-Prolog.
//!
//! Predicates of the engine (natives and the prelude) are built in: they may
//! not be changed (`permission_error(modify, static_procedure, PI)`) nor
//! inspected with `clause/2` (`permission_error(access, private_procedure,
//! PI)`). A consulted predicate is static unless declared `dynamic`, and, as
//! in SWI-Prolog, asserting to it or retracting from it is a permission
//! error; asserting to a predicate without clauses makes it dynamic.

use crate::library::args::bound2;
use crate::machine::compile::{compile_clause, Clause, Key};
use crate::machine::copy;
use crate::machine::database::{
    Builtin, ClauseList,
    NativeFn::{Det, NonDet},
    Predicate,
};
use crate::machine::error::{Culprit, PResult, PrologError};
use crate::machine::handles::Escape;
use crate::machine::Machine;
use crate::reader::{OpTable, OpType};
use crate::term::chars::is_symbol_char;
use crate::term::write::{write_term, WriteOptions};
use crate::term::{atoms, Atom, Cell, FlatTerm, Store};
use std::any::Any;
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// The resumption state of a nondeterministic native.
/// The saved state of a nondeterministic native.
pub type State = Option<Box<dyn Any + Send>>;

// ------------------------------------------------------------------ helpers

/// Strip `Module:` qualifications: envision has a single module, so
/// `user:foo(X)` and `lists:append(A, B, C)` mean the plain goal.
pub fn strip_module(m: &Machine, c: Cell) -> Cell {
    let mut c = m.deref(c);
    while let Some((f, 2, a)) = m.heap.functor_of(c) {
        if f != atoms::COLON {
            break;
        }
        c = m.deref(m.heap.cell(a + 1));
    }
    c
}

/// Name and arity of a callable term (ISO 7.12.2: a variable is an
/// instantiation error, any other non-callable a `type_error(callable, T)`).
fn callable_key(m: &Machine, c: Cell) -> PResult<(Atom, u32)> {
    match c {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(a) => Ok((a, 0)),
        Cell::Cmp(_) | Cell::Lst(_) => m
            .heap
            .functor_of(c)
            .map(|(f, n, _)| (f, n))
            .ok_or_else(|| PrologError::type_err("callable", c)),
        _ => Err(PrologError::type_err("callable", c)),
    }
}

fn is_callable(c: Cell) -> bool {
    matches!(c, Cell::Atom(_) | Cell::Cmp(_) | Cell::Lst(_))
}

/// `permission_error(modify, static_procedure, Name/Arity)`.
fn modify_denied(name: Atom, arity: u32) -> PrologError {
    PrologError::Permission(
        Atom::new("modify"),
        Atom::new("static_procedure"),
        Culprit::Indicator(name, arity),
    )
}

/// `permission_error(access, private_procedure, Name/Arity)`.
fn access_denied(name: Atom, arity: u32) -> PrologError {
    PrologError::Permission(
        Atom::new("access"),
        Atom::new("private_procedure"),
        Culprit::Indicator(name, arity),
    )
}

/// Split a clause term into its head (module stripped) and body (`true` for
/// a fact).
fn split_clause(m: &Machine, t: Cell) -> (Cell, Cell) {
    let t = strip_module(m, t);
    if let Some((f, 2, a)) = m.heap.functor_of(t) {
        if f == atoms::NECK {
            return (strip_module(m, m.heap.cell(a)), m.heap.cell(a + 1));
        }
    }
    (t, Cell::Atom(atoms::TRUE))
}

/// Is the name/arity a control construct whose arguments are goals?
fn control_args(f: Atom, n: u32) -> bool {
    matches!(
        (f.name(), n),
        (",", 2) | (";", 2) | ("->", 2) | ("*->", 2) | ("|", 2) | ("\\+", 1)
    )
}

/// ISO 8.9.1.3 (and SWI): a body with a non-callable goal (a number, a
/// string) cannot become a clause; the culprit is the whole body, as
/// SWI-Prolog reports it.
fn check_body(m: &Machine, body: Cell) -> PResult<()> {
    let mut work = vec![body];
    while let Some(g) = work.pop() {
        let g = m.deref(g);
        match g {
            Cell::Ref(_) | Cell::Atom(_) => {}
            Cell::Cmp(_) | Cell::Lst(_) => {
                if let Some((f, n, a)) = m.heap.functor_of(g) {
                    if control_args(f, n) {
                        for k in 0..n {
                            work.push(m.heap.cell(a + k));
                        }
                    }
                }
            }
            _ => {
                return Err(PrologError::Type(
                    atoms::CALLABLE,
                    Culprit::Flat(copy::flat_of(&m.heap, body)),
                ))
            }
        }
    }
    Ok(())
}

/// ISO 7.6.2: a variable at a goal position of a stored body stands for
/// `call(V)`, and that is how `clause/2` and `listing/1` show it. The body
/// is rebuilt (iteratively) only when it has such a variable.
fn wrap_body_vars(m: &mut Machine, body: Cell) -> Cell {
    // Is there anything to wrap?
    let mut work = vec![body];
    let mut found = false;
    while let Some(g) = work.pop() {
        let g = m.deref(g);
        match g {
            Cell::Ref(_) => {
                found = true;
                break;
            }
            _ => {
                if let Some((f, n, a)) = m.heap.functor_of(g) {
                    if control_args(f, n) {
                        for k in 0..n {
                            work.push(m.heap.cell(a + k));
                        }
                    }
                }
            }
        }
    }
    if !found {
        return body;
    }
    enum Step {
        Visit(Cell),
        Build(Atom, u32),
    }
    let mut steps = vec![Step::Visit(body)];
    let mut out: Vec<Cell> = Vec::new();
    while let Some(s) = steps.pop() {
        match s {
            Step::Visit(g) => {
                let g = m.deref(g);
                if let Cell::Ref(_) = g {
                    let c = m.heap.compound(atoms::CALL, &[g]);
                    out.push(c);
                    continue;
                }
                match m.heap.functor_of(g) {
                    Some((f, n, a)) if control_args(f, n) => {
                        steps.push(Step::Build(f, n));
                        for k in (0..n).rev() {
                            steps.push(Step::Visit(m.heap.cell(a + k)));
                        }
                    }
                    _ => out.push(g),
                }
            }
            Step::Build(f, n) => {
                let args = out.split_off(out.len() - n as usize);
                let c = m.heap.compound(f, &args);
                out.push(c);
            }
        }
    }
    out.pop().unwrap_or(body)
}

/// The stored clause on the heap as (head, body), body `true` for a fact and
/// with goal variables shown as `call(V)`.
fn clause_parts(m: &mut Machine, c: &Clause) -> Option<(Cell, Cell)> {
    if c.term.cells.is_empty() {
        return None;
    }
    let mut vars = Vec::new();
    let t = copy::materialize(&mut m.heap, &c.term, &mut vars);
    if let Some((f, 2, a)) = m.heap.functor_of(t) {
        if f == atoms::NECK {
            let (h, b) = (m.heap.cell(a), m.heap.cell(a + 1));
            let b = wrap_body_vars(m, b);
            return Some((h, b));
        }
    }
    Some((t, Cell::Atom(atoms::TRUE)))
}

/// Heap marks to throw away the copy of a clause that did not match.
struct HeapMark(usize, usize, usize);

fn heap_mark(m: &Machine) -> HeapMark {
    let (b, s) = m.heap.side_len();
    HeapMark(m.heap.cells.len(), b, s)
}

/// Forget everything built above the mark. Only valid when nothing older
/// points there: the bindings into it were undone by `Machine::tentative`.
fn heap_release(m: &mut Machine, k: HeapMark) {
    m.heap.cells.truncate(k.0);
    m.heap.truncate_side(k.1, k.2);
}

/// The first-argument key of a call.
fn call_key(m: &Machine, head: Cell) -> Key {
    match m.heap.functor_of(head) {
        Some((_, n, a)) if n > 0 => Key::of(&m.heap, m.deref(m.heap.cell(a))),
        _ => Key::Any,
    }
}

/// Can a clause still be found by a call with `key`?
fn candidate(c: &Clause, key: Key) -> bool {
    !c.erased.load(Ordering::Relaxed) && c.key.matches(key)
}

/// Is `p` a user predicate that exists (`current_predicate/1`): not built
/// in, and with clauses or declared dynamic.
fn is_user_pred(p: &Predicate) -> bool {
    // A name that starts with `$` is the system's (the libraries' own
    // dynamic tables, such as plunit's), as SWI-Prolog's listing/0 hides it.
    !p.is_builtin()
        && !p.name.name().starts_with('$')
        && (p.is_dynamic() || !p.clauses.load().is_empty())
}

/// A flat term `name(args...)` of atomic arguments (no big integers or
/// strings).
fn flat_compound(name: Atom, args: &[Cell]) -> FlatTerm {
    let mut cells = vec![Cell::Cmp(1), Cell::Fun(name, args.len() as u32)];
    cells.extend_from_slice(args);
    FlatTerm {
        cells,
        ..Default::default()
    }
}

/// A flat `Name/Arity`.
fn flat_indicator(name: Atom, arity: u32) -> FlatTerm {
    flat_compound(atoms::SLASH, &[Cell::Atom(name), Cell::Int(arity as i64)])
}

/// Would `target` unify with a copy of `t`? Nothing stays bound or built.
fn unifiable(m: &mut Machine, target: Cell, t: &FlatTerm) -> bool {
    let k = heap_mark(m);
    let mut vars = Vec::new();
    let c = copy::materialize(&mut m.heap, t, &mut vars);
    let ok = m.tentative(|m| (false, m.unify(target, c)));
    heap_release(m, k);
    ok
}

/// Answers of a nondeterministic native, computed at its first call.
struct Answers(Vec<FlatTerm>);

/// Unify `target` with the answers one after another on backtracking. The
/// answers are filtered at the first call, so the native is deterministic on
/// its last matching answer (as `current_op(P, T, -)` is in SWI).
pub(crate) fn answers(
    m: &mut Machine,
    target: Cell,
    st: &mut State,
    items: impl FnOnce(&mut Machine) -> PResult<Vec<FlatTerm>>,
) -> PResult<bool> {
    let mut pending = match st.take() {
        Some(b) => match b.downcast::<Answers>() {
            Ok(a) => a.0,
            Err(_) => return Ok(false),
        },
        None => {
            let all = items(m)?;
            let mut keep = Vec::new();
            for it in all {
                if unifiable(m, target, &it) {
                    keep.push(it);
                }
            }
            keep.reverse();
            keep
        }
    };
    let Some(first) = pending.pop() else {
        return Ok(false);
    };
    let mut vars = Vec::new();
    let t = copy::materialize(&mut m.heap, &first, &mut vars);
    let ok = m.unify(target, t);
    if ok && !pending.is_empty() {
        *st = Some(Box::new(Answers(pending)));
    }
    Ok(ok)
}

/// Text of an integer cell as u32 arity, with ISO's errors for a predicate
/// indicator's arity.
fn arity_of(m: &Machine, c: Cell) -> PResult<u32> {
    match m.deref(c) {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Int(n) if n < 0 => Err(PrologError::Domain(
            Atom::new("not_less_than_zero"),
            Culprit::Cell(Cell::Int(n)),
        )),
        Cell::Int(n) => u32::try_from(n).map_err(|_| PrologError::representation_err("max_arity")),
        c @ Cell::Big(i) => {
            if num_traits::Signed::is_negative(m.heap.big(i)) {
                Err(PrologError::domain_err("not_less_than_zero", c))
            } else {
                Err(PrologError::representation_err("max_arity"))
            }
        }
        c => Err(PrologError::type_err("integer", c)),
    }
}

// ------------------------------------------------------------------ assert

/// `asserta/1`, `assertz/1`: ISO 8.9.1, 8.9.2.
fn assert_clause(m: &mut Machine, t: Cell, front: bool) -> PResult<bool> {
    // A cyclic clause has no finite compiled form: its compilation (and
    // the walk of its body) would not end. SWI-Prolog: "Cannot represent
    // due to `cyclic_term`". Found by the `run_program` fuzz target
    // (`term_variables(X, X), assertz(d(X))` took all memory).
    if !crate::library::type_check::is_acyclic(&m.heap, t) {
        return Err(PrologError::representation_err("cyclic_term"));
    }
    let (head, body) = split_clause(m, t);
    let (name, arity) = callable_key(m, head)?;
    check_body(m, body)?;
    let pred = m.db.pred(name, arity);
    if pred.is_builtin() {
        return Err(modify_denied(name, arity));
    }
    if !pred.is_dynamic() {
        // SWI-Prolog: a consulted (static) predicate cannot be changed; one
        // without clauses becomes dynamic.
        if !pred.clauses.load().is_empty() {
            return Err(modify_denied(name, arity));
        }
        pred.dynamic.store(true, Ordering::Relaxed);
    }
    let term = if m.deref(body) == Cell::Atom(atoms::TRUE) {
        head
    } else {
        m.heap.compound(atoms::NECK, &[head, body])
    };
    let (_, _, mut clause) = compile_clause(&m.heap, &m.db, term)?;
    if !clause.charge_within(m.stack_limit()) {
        return Err(PrologError::Resource(Atom::new("memory")));
    }
    m.handles_escape(&clause.term, Escape::Kept);
    pred.add_clause(clause, front);
    Ok(true)
}

fn asserta1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    assert_clause(m, args[0], true)
}

fn assertz1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    assert_clause(m, args[0], false)
}

// ----------------------------------------------------------------- retract

/// Where a `retract/1` or `clause/2` goes on after backtracking.
struct ClauseIter {
    pred: Arc<Predicate>,
    snap: Arc<ClauseList>,
    next: usize,
}

/// The predicate and snapshot that `retract/1` (`erase`) or `clause/2`
/// walks: the state its previous answer left, or a fresh start at the first
/// clause of `name/arity`; `None` when there is nothing to walk (no such
/// predicate; for `retract/1`, a static one without clauses). A builtin is
/// `permission_error(modify, static_procedure, _)` to `retract/1` and
/// `permission_error(access, private_procedure, _)` to `clause/2`; a static
/// user predicate may be read by `clause/2` but not retracted from.
fn clause_iter(
    m: &Machine,
    st: &mut State,
    name: Atom,
    arity: u32,
    erase: bool,
) -> PResult<Option<ClauseIter>> {
    if let Some(b) = st.take() {
        return Ok(b.downcast::<ClauseIter>().ok().map(|b| *b));
    }
    let Some(pred) = m.db.lookup(name, arity) else {
        return Ok(None);
    };
    if pred.is_builtin() {
        return Err(if erase {
            modify_denied(name, arity)
        } else {
            access_denied(name, arity)
        });
    }
    let snap = pred.clauses.load_full();
    if erase && !pred.is_dynamic() {
        if snap.is_empty() {
            return Ok(None);
        }
        return Err(modify_denied(name, arity));
    }
    Ok(Some(ClauseIter {
        pred,
        snap,
        next: 0,
    }))
}

/// Try the candidate clauses of `name/arity` from where the last answer
/// left off (see [`clause_iter`]): unify `Head-Body` with each and, for
/// `retract/1`, erase it. Leaves a state only when a later clause may
/// still match.
fn walk_clauses(
    m: &mut Machine,
    (head, body): (Cell, Cell),
    (name, arity): (Atom, u32),
    erase: bool,
    st: &mut State,
) -> PResult<bool> {
    let Some(mut it) = clause_iter(m, st, name, arity, erase)? else {
        return Ok(false);
    };
    let key = call_key(m, head);
    let target = m.heap.compound(atoms::MINUS, &[head, body]);
    // Retracted clauses may stay in a long list until it is compacted;
    // neither clause/2 nor retract/1 shows them. A long list answers from
    // its first-argument index.
    let live = |c: &Arc<Clause>| !c.erased.load(Ordering::Relaxed);
    while let Some(at) = it.snap.find(key, it.next, live) {
        it.next = at + 1;
        let c = it.snap[at].clone();
        let k = heap_mark(m);
        let Some((ch, cb)) = clause_parts(m, &c) else {
            continue;
        };
        let found = m.heap.compound(atoms::MINUS, &[ch, cb]);
        let pred = it.pred.clone();
        let ok = m.tentative(|m| {
            let ok = m.unify(target, found)
                && (!erase || pred.remove_clause_found(&c, Some((&it.snap, at))));
            (ok, ok)
        });
        if ok {
            if it.snap.find(key, it.next, live).is_some() {
                *st = Some(Box::new(it));
            }
            return Ok(true);
        }
        heap_release(m, k);
    }
    Ok(false)
}

/// `retract(Clause)`: ISO 8.9.3.
fn retract1(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    let (head, body) = split_clause(m, args[0]);
    let key = callable_key(m, head)?;
    walk_clauses(m, (head, body), key, true, st)
}

/// `clause(Head, Body)`: ISO 8.8.1.
fn clause2(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    let head = strip_module(m, args[0]);
    let key = callable_key(m, head)?;
    let body = m.deref(args[1]);
    if !matches!(body, Cell::Ref(_)) && !is_callable(body) {
        return Err(PrologError::type_err("callable", body));
    }
    walk_clauses(m, (head, body), key, false, st)
}

/// Are the arguments of `head` distinct unbound variables (so that every
/// clause matches)?
fn most_general(m: &Machine, head: Cell) -> bool {
    let Some((_, n, a)) = m.heap.functor_of(head) else {
        return true;
    };
    let mut seen = rustc_hash::FxHashSet::default();
    (0..n).all(|k| match m.deref(m.heap.cell(a + k)) {
        Cell::Ref(v) => seen.insert(v),
        _ => false,
    })
}

/// `retractall(Head)`: ISO 8.9.5 (Cor.2). Creates the predicate as dynamic
/// when it does not exist.
fn retractall1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let head = strip_module(m, args[0]);
    let (name, arity) = callable_key(m, head)?;
    let pred = m.db.pred(name, arity);
    if pred.is_builtin() {
        return Err(modify_denied(name, arity));
    }
    let snap = pred.clauses.load_full();
    if !pred.is_dynamic() {
        if !snap.is_empty() {
            return Err(modify_denied(name, arity));
        }
        pred.dynamic.store(true, Ordering::Relaxed);
        pred.defined.store(true, Ordering::Relaxed);
        return Ok(true);
    }
    if most_general(m, head) {
        pred.clear();
        return Ok(true);
    }
    let key = call_key(m, head);
    let mut doomed = Vec::new();
    let mut from = 0;
    while let Some(at) = snap.find(key, from, |c| candidate(c, key)) {
        from = at + 1;
        let c = &snap[at];
        let k = heap_mark(m);
        if let Some((ch, _)) = clause_parts(m, c) {
            if m.tentative(|m| (false, m.unify(head, ch))) {
                doomed.push(c.clone());
            }
        }
        heap_release(m, k);
    }
    // One pass over the clause list, however many clauses go.
    pred.remove_clauses(&doomed);
    Ok(true)
}

/// `abolish(Name/Arity)`: ISO 8.9.4. As SWI-Prolog (flag `iso` false), a
/// static user predicate may be abolished too; built-in ones may not.
fn abolish1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let pi = strip_module(m, args[0]);
    let (name, arity) = indicator(m, pi)?;
    let Some(pred) = m.db.lookup(name, arity) else {
        return Ok(true);
    };
    if pred.is_builtin() {
        return Err(modify_denied(name, arity));
    }
    pred.clear();
    pred.dynamic.store(false, Ordering::Relaxed);
    pred.discontiguous.store(false, Ordering::Relaxed);
    pred.defined.store(false, Ordering::Relaxed);
    Ok(true)
}

/// A ground predicate indicator `Name/Arity`, with ISO 8.9.4.3's errors.
fn indicator(m: &Machine, pi: Cell) -> PResult<(Atom, u32)> {
    let pi = m.deref(pi);
    if let Cell::Ref(_) = pi {
        return Err(PrologError::Instantiation);
    }
    let Some((atoms::SLASH, 2, a)) = m.heap.functor_of(pi) else {
        return Err(PrologError::type_err("predicate_indicator", pi));
    };
    let (n, ar) = bound2(m, m.heap.cell(a), m.heap.cell(a + 1))?;
    let Cell::Atom(n) = n else {
        return Err(PrologError::type_err("atom", n));
    };
    Ok((n, arity_of(m, ar)?))
}

// ------------------------------------------------------ current_predicate

/// `current_predicate(Name/Arity)`: ISO 8.8.2, over user predicates only
/// (not the engine's, as the brief of envision asks).
fn current_predicate1(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    let pi = strip_module(m, args[0]);
    let (want_n, want_a) = match pi {
        Cell::Ref(_) => (None, None),
        _ => {
            let bad = || PrologError::type_err("predicate_indicator", pi);
            let Some((atoms::SLASH, 2, a)) = m.heap.functor_of(pi) else {
                return Err(bad());
            };
            let n = match m.deref(m.heap.cell(a)) {
                Cell::Ref(_) => None,
                Cell::Atom(x) => Some(x),
                _ => return Err(bad()),
            };
            let ar = match m.deref(m.heap.cell(a + 1)) {
                Cell::Ref(_) => None,
                Cell::Int(x) => Some(x),
                Cell::Big(_) => return Ok(false),
                _ => return Err(bad()),
            };
            (n, ar)
        }
    };
    if let (Some(n), Some(a)) = (want_n, want_a) {
        let Ok(a) = u32::try_from(a) else {
            return Ok(false);
        };
        return Ok(m.db.lookup(n, a).is_some_and(|p| is_user_pred(&p)));
    }
    answers(m, pi, st, |m| {
        Ok(m.db
            .all_preds()
            .iter()
            .filter(|p| is_user_pred(p))
            .filter(|p| want_n.is_none_or(|n| n == p.name))
            .filter(|p| want_a.is_none_or(|a| a == p.arity as i64))
            .map(|p| flat_indicator(p.name, p.arity))
            .collect())
    })
}

/// A most general head `name(_, ..., _)`.
fn general_head(name: Atom, arity: u32) -> FlatTerm {
    if arity == 0 {
        return FlatTerm::atomic(Cell::Atom(name));
    }
    let mut cells = vec![Cell::Cmp(1), Cell::Fun(name, arity)];
    cells.extend((0..arity).map(Cell::Ref));
    FlatTerm {
        cells,
        nvars: arity,
        ..Default::default()
    }
}

/// `f(A, B)` of two flat terms.
pub fn flat_pair(f: Atom, a: &FlatTerm, b: &FlatTerm) -> FlatTerm {
    let mut out = FlatTerm {
        cells: vec![
            Cell::Cmp(1),
            Cell::Fun(f, 2),
            Cell::Atom(atoms::NIL),
            Cell::Atom(atoms::NIL),
        ],
        nvars: a.nvars + b.nvars,
        ..Default::default()
    };
    for (slot, t, vbase) in [(2usize, a, 0), (3, b, a.nvars)] {
        let base = out.cells.len() as u32;
        let bbase = out.bigs.len() as u32;
        let sbase = out.strs.len() as u32;
        out.bigs.extend(t.bigs.iter().cloned());
        out.strs.extend(t.strs.iter().cloned());
        let shift = |c: Cell| match c {
            Cell::Ref(n) => Cell::Ref(n + vbase),
            Cell::Cmp(x) => Cell::Cmp(x + base),
            Cell::Lst(x) => Cell::Lst(x + base),
            Cell::Big(i) => Cell::Big(i + bbase),
            Cell::Str(i) => Cell::Str(i + sbase),
            o => o,
        };
        out.cells.extend(t.cells.iter().map(|&c| shift(c)));
        out.cells[slot] = shift(t.cells[0]);
    }
    out
}

/// `current_predicate(Name, Head)` (SWI-Prolog): Head is the most general
/// goal of a user predicate named Name. Fails, as SWI does, when the
/// arguments cannot name a predicate.
fn current_predicate2(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    let name = m.deref(args[0]);
    let head = strip_module(m, args[1]);
    if !matches!(name, Cell::Ref(_) | Cell::Atom(_)) {
        return Ok(false);
    }
    if !matches!(head, Cell::Ref(_)) && !is_callable(head) {
        return Ok(false);
    }
    let target = m.heap.compound(atoms::MINUS, &[name, head]);
    let only = match head {
        Cell::Ref(_) => None,
        _ => callable_key(m, head).ok(),
    };
    answers(m, target, st, |m| {
        let preds: Vec<Arc<Predicate>> = match only {
            Some((n, a)) => m.db.lookup(n, a).into_iter().collect(),
            None => m.db.all_preds(),
        };
        Ok(preds
            .iter()
            .filter(|p| is_user_pred(p))
            .map(|p| {
                flat_pair(
                    atoms::MINUS,
                    &FlatTerm::atomic(Cell::Atom(p.name)),
                    &general_head(p.name, p.arity),
                )
            })
            .collect())
    })
}

// ------------------------------------------------------ predicate_property

/// The properties of a predicate, in SWI-Prolog's order (those envision
/// has). An undefined predicate has none.
fn properties(p: &Predicate) -> Vec<FlatTerm> {
    let a = |s: &str| FlatTerm::atomic(Cell::Atom(Atom::new(s)));
    let mut v = Vec::new();
    if let Some(nat) = p.native.get() {
        v.extend([
            a("visible"),
            a("built_in"),
            a("foreign"),
            a("static"),
            a("system"),
        ]);
        if nat.iso {
            v.push(a("iso"));
        }
        v.push(a("defined"));
        return v;
    }
    let clauses = p.clauses.load();
    let dynamic = p.is_dynamic();
    if clauses.is_empty() && !dynamic && !p.defined.load(Ordering::Relaxed) {
        return v;
    }
    let rules = clauses.iter().filter(|c| is_rule(c)).count();
    v.extend([a("interpreted"), a("visible")]);
    let library = p.library.load(Ordering::Relaxed);
    if library {
        v.push(a("built_in"));
    }
    v.push(a(if dynamic { "dynamic" } else { "static" }));
    if library {
        v.push(a("system"));
    }
    v.push(flat_compound(
        Atom::new("number_of_clauses"),
        &[Cell::Int(
            clauses
                .iter()
                .filter(|c| !c.erased.load(Ordering::Relaxed))
                .count() as i64,
        )],
    ));
    v.push(flat_compound(
        Atom::new("number_of_rules"),
        &[Cell::Int(rules as i64)],
    ));
    if p.discontiguous.load(Ordering::Relaxed) {
        v.push(a("discontiguous"));
    }
    v.push(a("defined"));
    v
}

/// Is the clause a rule (its body is not `true`)?
fn is_rule(c: &Clause) -> bool {
    match c.term.cells.first() {
        Some(&Cell::Cmp(x)) => {
            c.term.cells.get(x as usize) == Some(&Cell::Fun(atoms::NECK, 2))
                && c.term.cells.get(x as usize + 2) != Some(&Cell::Atom(atoms::TRUE))
        }
        _ => false,
    }
}

/// `predicate_property(Head, Property)` (SWI-Prolog). Fails on a Head that
/// is not callable, as SWI does.
fn predicate_property2(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    let head = strip_module(m, args[0]);
    if !matches!(head, Cell::Ref(_)) && !is_callable(head) {
        return Ok(false);
    }
    let only = match head {
        Cell::Ref(_) => None,
        _ => callable_key(m, head).ok(),
    };
    let target = m.heap.compound(atoms::MINUS, &[head, args[1]]);
    answers(m, target, st, |m| {
        let preds: Vec<Arc<Predicate>> = match only {
            Some((n, a)) => m.db.lookup(n, a).into_iter().collect(),
            None => m.db.all_preds(),
        };
        let mut out = Vec::new();
        for p in preds {
            let h = general_head(p.name, p.arity);
            for prop in properties(&p) {
                out.push(flat_pair(atoms::MINUS, &h, &prop));
            }
        }
        Ok(out)
    })
}

// --------------------------------------------------------- portray_clause

/// SWI-Prolog's `listing:line_width`.
const LINE_WIDTH: usize = 78;

/// The meta-predicate declarations `portray_clause/1` lays out: a digit is
/// a goal argument (printed as a body), anything else a plain argument.
/// Taken from SWI-Prolog's `predicate_property(_, meta_predicate(M))`.
const META: &[(&str, &str)] = &[
    ("call", "0"),
    ("call", "1?"),
    ("call", "2??"),
    ("call", "3???"),
    ("call", "4????"),
    ("call", "5?????"),
    ("call", "6??????"),
    ("call", "7???????"),
    ("not", "0"),
    ("findall", "?0-"),
    ("findall", "?0-?"),
    ("forall", "00"),
    ("catch", "0?0"),
    ("catch_with_backtrace", "0?0"),
    ("once", "0"),
    ("ignore", "0"),
    ("setup_call_cleanup", "000"),
    ("call_cleanup", "00"),
    ("bagof", "?^-"),
    ("setof", "?^-"),
    ("aggregate_all", "?0-"),
    ("aggregate_all", "??0-"),
    ("maplist", "1?"),
    ("maplist", "2??"),
    ("maplist", "3???"),
    ("maplist", "4????"),
    ("foldl", "3++-"),
    ("foldl", "4+++-"),
    ("foldl", "5++++-"),
    ("include", "1+-"),
    ("exclude", "1+-"),
    ("partition", "1+--"),
    ("with_output_to", "+0"),
    ("time", "0"),
    ("findnsols", "+?0-"),
    ("limit", "+0"),
    ("offset", "+0"),
    ("distinct", "0"),
    ("distinct", "?0"),
    ("dynamic", ":"),
    ("discontiguous", ":"),
    ("multifile", ":"),
    ("initialization", "0"),
    ("initialization", "0+"),
    ("table", ":"),
    ("assert", ":"),
    ("asserta", ":"),
    ("assertz", ":"),
    ("retract", ":"),
    ("retractall", ":"),
    ("clause", ":?"),
    ("phrase", "/?"),
    ("phrase", "/??"),
    ("freeze", "?0"),
    ("when", "+0"),
    ("call_cleanup", "0?0"),
    ("setup_call_catcher_cleanup", "00?0"),
    ("call_with_depth_limit", "0+-"),
    ("call_with_inference_limit", "0+-"),
    ("call_nth", "0?"),
    ("foreach", "00"),
    ("aggregate", "?^-"),
];

fn meta_spec(name: Atom, arity: u32) -> Option<&'static [u8]> {
    let n = name.name();
    META.iter()
        .find(|(m, s)| *m == n && s.len() == arity as usize)
        .map(|(_, s)| s.as_bytes())
}

/// One step of laying out a clause (SWI-Prolog's `portray_body/6` and
/// friends in `library(listing)`, turned into an explicit stack).
enum Task {
    /// Literal text.
    Text(&'static str),
    /// `nlindent/2`: a newline and that many spaces.
    Nl(usize),
    /// `portray_body(Term, Indent, DoIndent, Priority)`.
    Body(Cell, usize, bool, u32),
    /// `portray_or/5`.
    Or(Cell, usize, u32),
    /// `portray_or/4`.
    Or4(Cell, usize),
    /// `pprint(Term, Priority)`.
    Pprint(Cell, u32),
}

/// Lays out one clause of a flat term whose variables are `'$VAR'` terms.
struct Portray<'a> {
    t: &'a FlatTerm,
    ops: &'a OpTable,
    out: String,
    /// Column of the output stream where the text starts.
    col0: usize,
}

impl Portray<'_> {
    fn column(&self) -> usize {
        match self.out.rfind('\n') {
            Some(i) => self.out[i + 1..].chars().count(),
            None => self.col0 + self.out.chars().count(),
        }
    }

    fn opts(pri: u32) -> WriteOptions<'static> {
        WriteOptions {
            quoted: true,
            numbervars: true,
            spacing_next_argument: true,
            priority: pri,
            ..WriteOptions::default()
        }
    }

    fn write(&mut self, c: Cell, pri: u32) {
        write_term(self.t, c, &Self::opts(pri), self.ops, &mut self.out);
    }

    fn write_len(&self, c: Cell, pri: u32) -> usize {
        let mut s = String::new();
        write_term(self.t, c, &Self::opts(pri), self.ops, &mut s);
        s.chars().count()
    }

    fn functor(&self, c: Cell) -> Option<(Atom, u32, u32)> {
        match c {
            Cell::Atom(a) => Some((a, 0, 0)),
            _ => self.t.functor_of(c),
        }
    }

    fn arg(&self, a: u32, k: u32) -> Cell {
        self.t.cell(a + k)
    }

    fn is(&self, c: Cell, name: &str, arity: u32) -> Option<u32> {
        match self.t.functor_of(c) {
            Some((f, n, a)) if n == arity && f.name() == name => Some(a),
            _ => None,
        }
    }

    /// `or_layout/1`: control structures laid out as `(   A ; B )`.
    fn or_layout(&self, c: Cell) -> bool {
        self.is(c, ";", 2).is_some()
            || self.is(c, "->", 2).is_some()
            || self.is(c, "*->", 2).is_some()
    }

    /// `primitive/1`: not a control structure.
    fn primitive(&self, c: Cell) -> bool {
        !self.or_layout(c) && self.is(c, ",", 2).is_none()
    }

    /// `term_needs_braces/2`: a callable whose name is an operator (of any
    /// kind) above the priority.
    fn needs_braces(&self, c: Cell, pri: u32) -> bool {
        let Some((f, _, _)) = self.functor(c) else {
            return false;
        };
        if matches!(c, Cell::Lst(_)) {
            return false;
        }
        [self.ops.prefix(f), self.ops.infix(f), self.ops.postfix(f)]
            .iter()
            .flatten()
            .any(|d| d.priority > pri)
    }

    /// `infix_op/3`: the argument priorities of an infix operator.
    fn infix_pris(&self, op: &str, default: (u32, u32)) -> (u32, u32) {
        match self.ops.infix(Atom::new(op)) {
            Some(d) => {
                let p = d.priority;
                match d.typ {
                    OpType::Xfx => (p - 1, p - 1),
                    OpType::Xfy => (p - 1, p),
                    _ => (p, p - 1),
                }
            }
            None => default,
        }
    }

    /// `nowrap_term/1`: `'$VAR'` terms and operator terms are not wrapped.
    fn nowrap(&self, c: Cell) -> bool {
        if let Cell::Lst(_) = c {
            return false;
        }
        let Some((f, n, _)) = self.t.functor_of(c) else {
            return true;
        };
        if f == atoms::VAR && n == 1 {
            return true;
        }
        match n {
            2 => self.ops.infix(f).is_some(),
            1 => self.ops.prefix(f).is_some() || self.ops.postfix(f).is_some(),
            _ => false,
        }
    }

    fn quoted_name(&mut self, f: Atom) {
        write_term(
            self.t,
            Cell::Atom(f),
            &Self::opts(1200),
            self.ops,
            &mut self.out,
        );
    }

    /// `full_stop/1`: a `.` that does not glue to a symbol char, and a newline.
    fn full_stop(&mut self) {
        if self.out.chars().last().is_some_and(is_symbol_char) {
            self.out.push(' ');
        }
        self.out.push_str(".\n");
    }

    /// `do_portray_clause/3`.
    fn clause(&mut self, c: Cell) {
        let mut tasks = Vec::new();
        if let Some(a) = self.is(c, ":-", 2) {
            let (h, b) = (self.arg(a, 0), self.arg(a, 1));
            if b == Cell::Atom(atoms::TRUE) {
                self.run(vec![Task::Pprint(h, 1200)]);
                self.full_stop();
                return;
            }
        }
        for neck in [":-", "-->", "=>"] {
            if let Some(a) = self.is(c, neck, 2) {
                let (h, b) = (self.arg(a, 0), self.arg(a, 1));
                let (lp, rp) = self.infix_pris(neck, (1199, 1199));
                self.run(vec![Task::Pprint(h, lp)]);
                self.out.push(' ');
                self.out.push_str(neck);
                match self.is(b, ":", 2) {
                    Some(ma) if !self.primitive(self.arg(ma, 1)) => {
                        let (md, lb) = (self.arg(ma, 0), self.arg(ma, 1));
                        self.out.push('\n');
                        self.out.push_str("    ");
                        self.write(md, 1200);
                        self.out.push(':');
                        tasks.extend([
                            Task::Nl(4),
                            Task::Text("(   "),
                            Task::Body(lb, 8, false, 1200),
                            Task::Nl(4),
                            Task::Text(")"),
                        ]);
                    }
                    _ => tasks.push(Task::Body(b, 4, true, rp)),
                }
                self.run(tasks);
                self.full_stop();
                return;
            }
        }
        for d in [":-", "?-"] {
            if let Some(a) = self.is(c, d, 1) {
                self.out.push_str(d);
                self.out.push(' ');
                self.run(vec![Task::Body(self.arg(a, 0), 3, false, 1199)]);
                self.full_stop();
                return;
            }
        }
        self.run(vec![Task::Body(c, 0, false, 1200)]);
        self.full_stop();
    }

    /// Run tasks given in order (the stack is filled in reverse).
    fn run(&mut self, first: Vec<Task>) {
        let mut stack: Vec<Task> = first.into_iter().rev().collect();
        let push = |stack: &mut Vec<Task>, seq: Vec<Task>| stack.extend(seq.into_iter().rev());
        while let Some(t) = stack.pop() {
            match t {
                Task::Text(s) => self.out.push_str(s),
                Task::Nl(n) => {
                    self.out.push('\n');
                    self.out.extend(std::iter::repeat_n(' ', n));
                }
                Task::Body(c, ind, true, pri) => {
                    push(
                        &mut stack,
                        vec![Task::Nl(ind), Task::Body(c, ind, false, pri)],
                    );
                }
                Task::Body(c, ind, false, pri) => {
                    if self.or_layout(c) {
                        self.out.push_str("(   ");
                        push(
                            &mut stack,
                            vec![Task::Or(c, ind, 1200), Task::Nl(ind), Task::Text(")")],
                        );
                    } else if self.needs_braces(c, pri) {
                        self.out.push_str("( ");
                        push(
                            &mut stack,
                            vec![
                                Task::Body(c, ind + 2, false, 1200),
                                Task::Nl(ind),
                                Task::Text(")"),
                            ],
                        );
                    } else if self.is(c, ",", 2).is_some() {
                        // Rules 6 and 7 of portray_body/6 flatten the
                        // conjunction: one goal a line.
                        let leaves = self.conjuncts(c);
                        let (lp, rp) = self.infix_pris(",", (999, 1000));
                        let last = leaves.len() - 1;
                        let mut seq = Vec::new();
                        for (i, g) in leaves.into_iter().enumerate() {
                            if i == 0 {
                                seq.push(Task::Body(g, ind, false, lp));
                            } else {
                                seq.push(Task::Text(","));
                                seq.push(Task::Body(g, ind, true, if i == last { rp } else { lp }));
                            }
                        }
                        push(&mut stack, seq);
                    } else if let Some(a) = self.is(c, "\\+", 1) {
                        self.out.push_str("\\+ ");
                        let p = self.ops.prefix(atoms::NOT).map_or(900, |d| match d.typ {
                            OpType::Fy => d.priority,
                            _ => d.priority - 1,
                        });
                        stack.push(Task::Body(self.arg(a, 0), ind + 3, false, p));
                    } else if let Some(seq) = self.meta(c) {
                        push(&mut stack, seq);
                    } else {
                        stack.push(Task::Pprint(c, pri));
                    }
                }
                Task::Or(c, ind, pri) => {
                    if self.needs_braces(c, pri) {
                        self.out.push_str("(   ");
                        push(
                            &mut stack,
                            vec![Task::Or4(c, ind + 4), Task::Nl(ind + 4), Task::Text(")")],
                        );
                    } else if self.or_layout(c) {
                        stack.push(Task::Or4(c, ind));
                    } else {
                        stack.push(Task::Body(c, ind + 4, false, pri));
                    }
                }
                Task::Or4(c, ind) => push(&mut stack, self.or4(c, ind)),
                Task::Pprint(c, pri) => {
                    if let Some(seq) = self.pprint(c, pri) {
                        push(&mut stack, seq);
                    }
                }
            }
        }
    }

    /// The goals of a conjunction, left to right.
    fn conjuncts(&self, c: Cell) -> Vec<Cell> {
        let mut out = Vec::new();
        let mut work = vec![c];
        while let Some(g) = work.pop() {
            match self.is(g, ",", 2) {
                Some(a) => {
                    work.push(self.arg(a, 1));
                    work.push(self.arg(a, 0));
                }
                None => out.push(g),
            }
        }
        out
    }

    /// `portray_or/4`.
    fn or4(&self, c: Cell, ind: usize) -> Vec<Task> {
        let (ilp, irp) = self.infix_pris("->", (1049, 1050));
        let (_, orp) = self.infix_pris(";", (1099, 1100));
        if let Some(a) = self.is(c, ";", 2) {
            let (l, r) = (self.arg(a, 0), self.arg(a, 1));
            for (op, text) in [("->", "->  "), ("*->", "*-> ")] {
                if let Some(ia) = self.is(l, op, 2) {
                    let (lp, rp) = if op == "->" {
                        (ilp, irp)
                    } else {
                        self.infix_pris("*->", (1049, 1050))
                    };
                    return vec![
                        Task::Body(self.arg(ia, 0), ind + 4, false, lp),
                        Task::Nl(ind),
                        Task::Text(text),
                        Task::Body(self.arg(ia, 1), ind + 4, false, rp),
                        Task::Nl(ind),
                        Task::Text(";   "),
                        Task::Or(r, ind, orp),
                    ];
                }
            }
            let (lp, rp) = self.infix_pris(";", (1099, 1100));
            return vec![
                Task::Body(l, ind + 4, false, lp),
                Task::Nl(ind),
                Task::Text(";   "),
                Task::Or(r, ind, rp),
            ];
        }
        for (op, text) in [("->", "->  "), ("*->", "*-> ")] {
            if let Some(a) = self.is(c, op, 2) {
                return vec![
                    Task::Body(self.arg(a, 0), ind + 4, false, ilp),
                    Task::Nl(ind),
                    Task::Text(text),
                    Task::Or(self.arg(a, 1), ind, irp),
                ];
            }
        }
        if let Some(a) = self.is(c, "|", 2) {
            let (lp, rp) = self.infix_pris("|", (1099, 1100));
            return vec![
                Task::Body(self.arg(a, 0), ind + 4, false, lp),
                Task::Nl(ind),
                Task::Text("|   "),
                Task::Or(self.arg(a, 1), ind, rp),
            ];
        }
        vec![Task::Body(c, ind + 4, false, 1200)]
    }

    /// `portray_meta/4`: a meta-call whose goal arguments are control
    /// structures gets one argument a line; other meta-calls print at 999.
    fn meta(&mut self, c: Cell) -> Option<Vec<Task>> {
        let (f, n, a) = self.t.functor_of(c)?;
        let spec = meta_spec(f, n)?;
        let layout =
            (0..n).any(|k| spec[k as usize].is_ascii_digit() && !self.primitive(self.arg(a, k)));
        if !layout {
            return Some(vec![Task::Pprint(c, 999)]);
        }
        self.quoted_name(f);
        self.out.push('(');
        let ind = self.column();
        let mut seq = Vec::new();
        for k in 0..n {
            if k > 0 {
                seq.push(Task::Text(","));
                seq.push(Task::Nl(ind));
            }
            let x = self.arg(a, k);
            seq.push(if spec[k as usize].is_ascii_digit() {
                Task::Body(x, ind, false, 999)
            } else {
                Task::Pprint(x, 999)
            });
        }
        seq.push(Task::Text(")"));
        Some(seq)
    }

    /// `pprint/4`: `{}` bodies, wrapping of long terms, or plain writing.
    fn pprint(&mut self, c: Cell, pri: u32) -> Option<Vec<Task>> {
        if let Some(a) = self.is(c, "{}", 1) {
            let col = self.column();
            self.out.push_str("{ ");
            return Some(vec![
                Task::Body(self.arg(a, 0), col + 2, false, 1000),
                Task::Nl(col),
                Task::Text("}"),
            ]);
        }
        if c.is_compound() && !self.nowrap(c) {
            let len = self.write_len(c, pri).min(LINE_WIDTH);
            let col = self.column();
            // SWI: `Indent + Len > Width, Len > Width/4`.
            if col + len > LINE_WIDTH && len * 4 > LINE_WIDTH {
                return Some(self.wrapped(c));
            }
        }
        self.write(c, pri);
        None
    }

    /// `pprint_wrapped/4`: a list one element a line, or a compound one
    /// argument a line.
    fn wrapped(&mut self, c: Cell) -> Vec<Task> {
        let mut seq = Vec::new();
        if let Cell::Lst(_) = c {
            let ind = self.column();
            self.out.push_str("[ ");
            let mut l = c;
            let mut first = true;
            loop {
                match l {
                    Cell::Lst(a) => {
                        if !first {
                            seq.push(Task::Text(","));
                            seq.push(Task::Nl(ind + 2));
                        }
                        first = false;
                        seq.push(Task::Pprint(self.t.cell(a), 999));
                        l = self.t.cell(a + 1);
                    }
                    Cell::Atom(atoms::NIL) => break,
                    tail => {
                        seq.push(Task::Nl(ind));
                        seq.push(Task::Text("| "));
                        seq.push(Task::Pprint(tail, 999));
                        break;
                    }
                }
            }
            seq.push(Task::Nl(ind));
            seq.push(Task::Text("]"));
            return seq;
        }
        let Some((f, n, a)) = self.t.functor_of(c) else {
            return seq;
        };
        self.quoted_name(f);
        self.out.push('(');
        let ind = self.column();
        for k in 0..n {
            if k > 0 {
                seq.push(Task::Text(","));
                seq.push(Task::Nl(ind));
            }
            seq.push(Task::Pprint(self.arg(a, k), 999));
        }
        seq.push(Task::Text(")"));
        seq
    }
}

/// Bind the variables of a flat term to `'$VAR'` terms as `numbervars/4`
/// with `singletons(true)` does: `A`, `B`, ... in order of first
/// occurrence, `_` for variables that occur once.
fn name_vars(t: &mut FlatTerm) {
    let n = t.nvars as usize;
    if n == 0 {
        return;
    }
    let mut count = vec![0usize; n];
    for c in &t.cells {
        if let Cell::Ref(v) = c {
            count[*v as usize] += 1;
        }
    }
    let mut blocks = Vec::with_capacity(n);
    let mut k = 0;
    for &cnt in &count {
        let addr = t.cells.len() as u32;
        t.cells.push(Cell::Fun(atoms::VAR, 1));
        if cnt > 1 {
            t.cells.push(Cell::Int(k));
            k += 1;
        } else {
            t.cells.push(Cell::Atom(Atom::new("_")));
        }
        blocks.push(addr);
    }
    let len = t.cells.len() - 2 * n;
    for c in t.cells[..len].iter_mut() {
        if let Cell::Ref(v) = *c {
            *c = Cell::Cmp(blocks[v as usize]);
        }
    }
    t.nvars = 0;
}

/// The text `portray_clause/1` prints for the heap term `c`, starting at
/// column `col0`.
pub fn portray_clause_text(m: &Machine, c: Cell, col0: usize) -> String {
    let mut t = copy::flat_of(&m.heap, c);
    name_vars(&mut t);
    let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner());
    let mut p = Portray {
        t: &t,
        ops: &ops,
        out: String::new(),
        col0,
    };
    let root = t.root();
    p.clause(root);
    p.out
}

fn out_column(m: &mut Machine) -> usize {
    m.ext::<crate::library::streams::Streams>().out().column
}

/// `portray_clause(Clause)` (SWI-Prolog).
fn portray_clause1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let col = out_column(m);
    let s = portray_clause_text(m, args[0], col);
    crate::library::write_out(m, &s);
    Ok(true)
}

// ---------------------------------------------------------------- listing

/// What a `listing/1` specification selects.
struct Selection {
    preds: Vec<Arc<Predicate>>,
    /// A head the clauses must unify with (`listing(foo(1))`).
    head: Option<FlatTerm>,
}

/// Predicates a listing specification names: `Name`, `Name/Arity`,
/// `Name//Arity` or a head. Natives are included (they print as foreign);
/// undefined ones are not.
fn select(m: &Machine, spec: Cell) -> PResult<Selection> {
    let exists = |p: &Arc<Predicate>| {
        p.is_native()
            || p.is_dynamic()
            || !p.clauses.load().is_empty()
            || p.defined.load(Ordering::Relaxed)
    };
    match spec {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(a) => Ok(Selection {
            preds: m
                .db
                .all_preds()
                .into_iter()
                .filter(|p| p.name == a && exists(p))
                .collect(),
            head: None,
        }),
        Cell::Cmp(_) | Cell::Lst(_) => {
            let Some((f, n, a)) = m.heap.functor_of(spec) else {
                return Err(PrologError::type_err("predicate_indicator", spec));
            };
            let is_pi = (f == atoms::SLASH || f.name() == "//") && n == 2;
            if is_pi {
                let name = m.deref(m.heap.cell(a));
                let ar = m.deref(m.heap.cell(a + 1));
                let Cell::Atom(name) = name else {
                    if let Cell::Ref(_) = name {
                        return Err(PrologError::Instantiation);
                    }
                    return Err(PrologError::type_err("predicate_indicator", spec));
                };
                let extra = if f == atoms::SLASH { 0 } else { 2 };
                let preds = match ar {
                    Cell::Ref(_) => {
                        m.db.all_preds()
                            .into_iter()
                            .filter(|p| p.name == name && p.arity >= extra && exists(p))
                            .collect()
                    }
                    Cell::Int(k) if k >= 0 => {
                        m.db.lookup(name, k as u32 + extra)
                            .filter(exists)
                            .into_iter()
                            .collect()
                    }
                    _ => return Err(PrologError::type_err("integer", ar)),
                };
                return Ok(Selection { preds, head: None });
            }
            Ok(Selection {
                preds: m.db.lookup(f, n).filter(exists).into_iter().collect(),
                head: Some(copy::flat_of(&m.heap, spec)),
            })
        }
        _ => Err(PrologError::type_err("predicate_indicator", spec)),
    }
}

/// The text of `:- dynamic Name/Arity.`, as SWI's `format(':- ~q.~n',
/// [dynamic(PI)])` writes it.
fn decl_text(m: &Machine, p: &Predicate) -> String {
    let d = FlatTerm {
        cells: vec![
            Cell::Cmp(1),
            Cell::Fun(atoms::DYNAMIC, 1),
            Cell::Cmp(3),
            Cell::Fun(atoms::SLASH, 2),
            Cell::Atom(p.name),
            Cell::Int(p.arity as i64),
        ],
        ..Default::default()
    };
    let mut s = String::from(":- ");
    s.push_str(&crate::library::messages::flat_text(m, &d, true));
    s.push_str(".\n");
    s
}

/// List one predicate: declarations, then its clauses (those unifying with
/// `head`, when given).
fn list_predicate(m: &mut Machine, p: &Predicate, head: Option<&FlatTerm>) -> String {
    let mut s = String::new();
    if p.is_native() {
        s.push_str("%   Foreign: system:");
        let pi = flat_indicator(p.name, p.arity);
        s.push_str(&crate::library::messages::flat_text(m, &pi, true));
        s.push('\n');
        return s;
    }
    if p.is_dynamic() {
        s.push_str(&decl_text(m, p));
        s.push('\n');
    }
    let snap = p.clauses.load_full();
    for c in snap.iter().filter(|c| !c.erased.load(Ordering::Relaxed)) {
        let k = heap_mark(m);
        let Some((h, b)) = clause_parts(m, c) else {
            continue;
        };
        let keep = match head {
            Some(ht) => {
                let mut vars = Vec::new();
                let hc = copy::materialize(&mut m.heap, ht, &mut vars);
                m.tentative(|m| (false, m.unify(hc, h)))
            }
            None => true,
        };
        if keep {
            let t = if b == Cell::Atom(atoms::TRUE) {
                h
            } else {
                m.heap.compound(atoms::NECK, &[h, b])
            };
            s.push_str(&portray_clause_text(m, t, 0));
        }
        heap_release(m, k);
    }
    s
}

/// `listing/0`: every user predicate, each preceded by an empty line.
fn listing0(m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    for p in m.db.all_preds() {
        if is_user_pred(&p) {
            let mut s = String::from("\n");
            s.push_str(&list_predicate(m, &p, None));
            crate::library::write_out(m, &s);
        }
    }
    Ok(true)
}

/// `listing(Spec)`: the predicates Spec names (or a list of specs), each
/// followed by an empty line.
fn listing1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let spec = strip_module(m, args[0]);
    if let Cell::Ref(_) = spec {
        return listing0(m, args);
    }
    let mut specs = Vec::new();
    if let Cell::Lst(_) = spec {
        let mut l = spec;
        while let Cell::Lst(a) = l {
            specs.push(strip_module(m, m.heap.cell(a)));
            l = m.deref(m.heap.cell(a + 1));
        }
    } else {
        specs.push(spec);
    }
    for spec in specs {
        let sel = select(m, spec)?;
        if sel.preds.is_empty() {
            return Err(PrologError::Existence(
                atoms::PROCEDURE,
                Culprit::Flat(copy::flat_of(&m.heap, spec)),
            ));
        }
        for p in &sel.preds {
            let mut s = list_predicate(m, p, sel.head.as_ref());
            s.push('\n');
            crate::library::write_out(m, &s);
        }
    }
    Ok(true)
}

// ------------------------------------------------------------------ table

/// This file's table.
pub const DATABASE: &[Builtin] = &[
    builtin!(
        "asserta",
        1,
        Det(asserta1),
        "+clause",
        "Add a clause before the other clauses of its predicate.",
        true
    ),
    builtin!(
        "assertz",
        1,
        Det(assertz1),
        "+clause",
        "Add a clause after the other clauses of its predicate.",
        true
    ),
    builtin!(
        "assert",
        1,
        Det(assertz1),
        "+clause",
        "Same as assertz/1.",
        false
    ),
    builtin!(
        "retract",
        1,
        NonDet(retract1),
        "+clause",
        "Remove a clause that unifies with Clause; more on backtracking.",
        true
    ),
    builtin!(
        "retractall",
        1,
        Det(retractall1),
        "+callable",
        "Remove every clause whose head unifies with Head (the predicate becomes dynamic).",
        true
    ),
    builtin!(
        "abolish",
        1,
        Det(abolish1),
        "+predicate_indicator",
        "Remove a user predicate: its clauses and its properties.",
        true
    ),
    builtin!(
        "clause",
        2,
        NonDet(clause2),
        "+callable, ?callable",
        "Head :- Body is a clause of a user predicate.",
        true
    ),
    builtin!(
        "current_predicate",
        1,
        NonDet(current_predicate1),
        "?predicate_indicator",
        "Name/Arity is a user predicate with clauses or declared dynamic.",
        true
    ),
    builtin!(
        "current_predicate",
        2,
        NonDet(current_predicate2),
        "?atom, ?callable",
        "Head is the most general goal of a user predicate named Name.",
        false
    ),
    builtin!(
        "predicate_property",
        2,
        NonDet(predicate_property2),
        "?callable, ?term",
        "Property (dynamic, static, built_in, defined, number_of_clauses(N), ...) holds for Head.",
        false
    ),
    builtin!(
        "listing",
        0,
        Det(listing0),
        "",
        "Print every user predicate.",
        false
    ),
    builtin!(
        "listing",
        1,
        Det(listing1),
        "+spec",
        "Print the predicates named by Name, Name/Arity, a head or a list of these.",
        false
    ),
    builtin!(
        "portray_clause",
        1,
        Det(portray_clause1),
        "+term",
        "Print a clause laid out as listing/1 does, variables named A, B, ...",
        false
    ),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::database::Database;

    fn portray(text: &str) -> String {
        let db = Arc::new(Database::new());
        let m = Machine::new(db);
        let ops = m.db.ops.read().unwrap().clone();
        let rt = crate::reader::Reader::new(text)
            .next_term(&ops, &m.db.read_flags())
            .unwrap()
            .unwrap();
        let mut t = rt.term;
        name_vars(&mut t);
        let mut p = Portray {
            t: &t,
            ops: &ops,
            out: String::new(),
            col0: 0,
        };
        p.clause(t.root());
        p.out
    }

    /// Clauses `f(0)`, `f(1)`, ... compiled for `db`.
    fn fact(db: &Database, n: i64) -> Clause {
        let mut h = crate::machine::Heap::default();
        let t = h.compound(Atom::new("f"), &[Cell::Int(n)]);
        compile_clause(&h, db, t).unwrap().2
    }

    fn ids(l: &ClauseList) -> Vec<i64> {
        l.iter()
            .map(|c| match c.term.cells[2] {
                Cell::Int(n) => n,
                _ => -1,
            })
            .collect()
    }

    #[test]
    fn clause_snapshots() {
        let db = Database::new();
        let p = db.pred(Atom::new("f"), 1);
        for n in 0..100 {
            p.add_clause(fact(&db, n), false);
        }
        let before = p.clauses.load_full();
        p.add_clause(fact(&db, -5), true);
        p.add_clause(fact(&db, 100), false);
        let first = p.clauses.load()[0].clone();
        assert!(p.remove_clause(&first));
        let last = p.clauses.load()[100].clone();
        assert!(p.remove_clause(&last));
        let mid = p.clauses.load()[50].clone();
        assert!(p.remove_clause(&mid));
        assert!(!p.remove_clause(&mid));
        // The old snapshot is untouched (logical update view).
        assert_eq!(ids(&before), (0..100).collect::<Vec<_>>());
        let now: Vec<i64> = ids(&p.clauses.load())
            .into_iter()
            .zip(p.clauses.load().iter())
            .filter(|(_, c)| !c.erased.load(Ordering::Relaxed))
            .map(|(n, _)| n)
            .collect();
        let want: Vec<i64> = (0..100).filter(|&n| n != 50).collect();
        assert_eq!(now, want);
        let doomed: Vec<Arc<Clause>> = p.clauses.load().iter().take(10).cloned().collect();
        assert_eq!(p.remove_clauses(&doomed), 10);
        assert_eq!(p.clauses.load().len(), 89);
        // A queue: add at the end, take from the front.
        for n in 0..1000 {
            p.add_clause(fact(&db, 1000 + n), false);
            let f = p.clauses.load()[0].clone();
            p.remove_clause(&f);
        }
        assert_eq!(ids(&p.clauses.load()), (1911..2000).collect::<Vec<_>>());
        p.clear();
        assert!(p.clauses.load().is_empty());
    }

    #[test]
    fn facts_and_rules() {
        assert_eq!(portray("foo(X, Y, X, _)."), "foo(A, _, A, _).\n");
        assert_eq!(portray("a :- b, c."), "a :-\n    b,\n    c.\n");
        assert_eq!(portray("a :- true."), "a.\n");
        assert_eq!(portray("(:- foo)."), ":- foo.\n");
    }

    #[test]
    fn control() {
        assert_eq!(
            portray("a :- (b -> c ; d)."),
            "a :-\n    (   b\n    ->  c\n    ;   d\n    ).\n"
        );
        assert_eq!(
            portray("a :- \\+ (b, c)."),
            "a :-\n    \\+ ( b,\n         c\n       ).\n"
        );
        assert_eq!(
            portray("a :- findall(X, (p(X) ; q(X)), L), length(L, _)."),
            "a :-\n    findall(A,\n            (   p(A)\n            ;   q(A)\n            ),\n            B),\n    length(B, _).\n"
        );
    }

    #[test]
    fn wrapping() {
        let s = portray(
            "foo :- bar(aaaaaaaaaaaaaaaaaaaaaaaaaaaaaa, bbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbb, cccccccccccccccccccccccccccccc, ddddddddd).",
        );
        assert_eq!(
            s,
            "foo :-\n    bar(aaaaaaaaaaaaaaaaaaaaaaaaaaaaaa,\n        bbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbbb,\n        cccccccccccccccccccccccccccccc,\n        ddddddddd).\n"
        );
    }
}
