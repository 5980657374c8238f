//! Term unification, comparison, construction and sorting (ISO 8.2, 8.4,
//! 8.5 and SWI-Prolog extras): `=/2`, `\=/2`, `==/2` and the other standard
//! order tests, `compare/3`, `unify_with_occurs_check/2`, `?=/2`,
//! `subsumes_term/2`, `functor/3`, `arg/3`, `=../2`, `copy_term/2`,
//! `setarg/3`, `nb_setarg/3`, `term_variables/2,3`, `numbervars/3`,
//! `msort/2`, `sort/2,4`, `keysort/2`, `length/2` (`predsort/3` is in
//! `prelude/terms.pl`).
//!
//! Every walk is iterative (explicit work lists), so that a 1,000,000-element
//! list sorts, copies and measures without touching the Rust stack, and
//! cyclic terms never make a walk loop (see `type_check::Visited`). Sorting
//! collects the elements and uses Rust's stable merge sort with the standard
//! order of terms: O(n log n), and stable where SWI-Prolog promises it.
//!
//! Error choices follow SWI-Prolog 9 where it differs from the letter of
//! ISO; each such place says so. In particular the output argument of the
//! sorting predicates is not type-checked (SWI fails where ISO 8.4.3.3 e
//! asks for `type_error(list, Sorted)`).

use super::type_check::{
    list_items, list_shape, not_a_list, push_args, safe_culprit, ListShape, Visited, VISIT_BUDGET,
};
use crate::machine::copy;
use crate::machine::database::{
    Builtin,
    NativeFn::{Det, NonDet},
};
use crate::machine::error::{PResult, PrologError};
use crate::machine::heap::Heap;
use crate::machine::unify::compare;
use crate::machine::Machine;
use crate::term::{atoms, Atom, Cell, Store};
use num_traits::Signed;
use rustc_hash::{FxHashMap, FxHashSet};
use std::any::Any;
use std::cmp::Ordering;

// ------------------------------------------------------------ unification

/// Are two dereferenced atomic cells the same constant (as unification
/// decides: `1` and `1.0` differ, `0.0` and `-0.0` unify)?
fn same_atomic(h: &Heap, a: Cell, b: Cell) -> bool {
    match (a, b) {
        (Cell::Big(x), Cell::Big(y)) => h.big(x) == h.big(y),
        (Cell::Str(x), Cell::Str(y)) => h.string(x) == h.string(y),
        (Cell::Flt(x), Cell::Flt(y)) => x.to_bits() == y.to_bits() || x == y,
        _ => a == b,
    }
}

/// Does the unbound variable at `v` occur in `t`?
fn occurs(h: &Heap, v: u32, t: Cell) -> bool {
    let mut work = vec![t];
    let mut vis = Visited::default();
    while let Some(c) = work.pop() {
        match h.deref(c) {
            Cell::Ref(a) if a == v => return true,
            c => push_args(h, c, &mut vis, &mut work),
        }
    }
    false
}

/// Unify the pairs, binding through the machine (trailed as usual). With
/// `occurs_check` a variable is never bound to a term containing it (ISO
/// 8.2.2). With `rec` every bound variable is recorded so that the caller
/// can take the bindings back with [`unbind`] (tentative unification for
/// `\=/2`, `subsumes_term/2` and `arg/3` enumeration, which must not leave
/// half a unification behind). Cyclic terms are unified co-inductively, as
/// the engine's `unify` does.
fn unify_with(
    m: &mut Machine,
    pairs: &[(Cell, Cell)],
    occurs_check: bool,
    mut rec: Option<&mut Vec<u32>>,
) -> bool {
    let mut stack: Vec<(Cell, Cell)> = pairs.iter().rev().copied().collect();
    let mut seen: Option<FxHashSet<(u32, u32)>> = None;
    let mut visited = 0usize;
    // Brent's mark (see `Visited`): a pair met again starts the set at once.
    let mut mark: Option<(u32, u32)> = None;
    while let Some((a, b)) = stack.pop() {
        let a = m.deref(a);
        let b = m.deref(b);
        let (var, val) = match (a, b) {
            (Cell::Ref(x), Cell::Ref(y)) => {
                if x == y {
                    continue;
                }
                // Younger to older, as the engine binds (so that truncating
                // the heap on backtracking leaves no dangling reference).
                if x < y {
                    (y, a)
                } else {
                    (x, b)
                }
            }
            (Cell::Ref(x), _) => (x, b),
            (_, Cell::Ref(y)) => (y, a),
            (Cell::Lst(x), Cell::Lst(y)) | (Cell::Cmp(x), Cell::Cmp(y)) => {
                if x == y {
                    continue;
                }
                let (Some((f1, n1, a1)), Some((f2, n2, a2))) =
                    (m.heap.functor_of(a), m.heap.functor_of(b))
                else {
                    return false;
                };
                if f1 != f2 || n1 != n2 {
                    return false;
                }
                visited += 1;
                if seen.is_none() && mark == Some((x, y)) {
                    seen = Some(FxHashSet::default());
                }
                if visited.is_power_of_two() {
                    mark = Some((x, y));
                }
                if (visited >= VISIT_BUDGET || seen.is_some())
                    && !seen.get_or_insert_with(FxHashSet::default).insert((x, y))
                {
                    continue;
                }
                for k in (0..n1).rev() {
                    stack.push((m.heap.cell(a1 + k), m.heap.cell(a2 + k)));
                }
                continue;
            }
            _ => {
                if same_atomic(&m.heap, a, b) {
                    continue;
                }
                return false;
            }
        };
        if occurs_check && val.is_compound() && occurs(&m.heap, var, val) {
            return false;
        }
        m.bind(var, val);
        if let Some(r) = rec.as_deref_mut() {
            r.push(var);
        }
    }
    true
}

/// Take back bindings recorded by [`unify_with`]. Their trail entries (if
/// any) stay; resetting an unbound variable again on backtracking is
/// harmless.
fn unbind(m: &mut Machine, rec: &[u32]) {
    for &a in rec.iter().rev() {
        m.heap.cells[a as usize] = Cell::Ref(a);
    }
}

/// Unify the pairs all or nothing: on failure no binding is left.
fn unify_or_undo(m: &mut Machine, pairs: &[(Cell, Cell)]) -> bool {
    let mut rec = Vec::new();
    if unify_with(m, pairs, false, Some(&mut rec)) {
        true
    } else {
        unbind(m, &rec);
        false
    }
}

/// Would the two terms unify? Nothing is bound afterwards.
fn unifiable(m: &mut Machine, a: Cell, b: Cell) -> bool {
    let mut rec = Vec::new();
    let ok = unify_with(m, &[(a, b)], false, Some(&mut rec));
    unbind(m, &rec);
    ok
}

fn unify2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(m.unify(args[0], args[1]))
}

fn not_unify2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(!unifiable(m, args[0], args[1]))
}

fn unify_oc2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(unify_with(m, &[(args[0], args[1])], true, None))
}

/// `?=(A, B)`: the unifiability of A and B is decided now: they are
/// identical, or they do not unify.
fn can_compare2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    if compare(&m.heap, args[0], args[1]) == Ordering::Equal {
        return Ok(true);
    }
    Ok(!unifiable(m, args[0], args[1]))
}

/// `subsumes_term(General, Specific)` (ISO 8.2.4): General can be made
/// equal to Specific by binding only variables that are not in Specific.
/// ISO's reference definition: after unifying, the variables of Specific
/// are still distinct unbound variables; the bindings are taken back.
fn subsumes_term2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let svars = collect_vars(&mut m.heap, args[1]);
    let mut rec = Vec::new();
    let mut ok = unify_with(m, &[(args[0], args[1])], false, Some(&mut rec));
    if ok {
        let mut distinct = FxHashSet::default();
        for &v in &svars {
            match m.deref(Cell::Ref(v)) {
                Cell::Ref(a) if distinct.insert(a) => {}
                _ => {
                    ok = false;
                    break;
                }
            }
        }
    }
    unbind(m, &rec);
    Ok(ok)
}

// ------------------------------------------------------------- comparison

fn cmp_args(m: &Machine, args: &[Cell]) -> Ordering {
    compare(&m.heap, args[0], args[1])
}

fn eq2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(cmp_args(m, args) == Ordering::Equal)
}

fn neq2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(cmp_args(m, args) != Ordering::Equal)
}

fn lt2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(cmp_args(m, args) == Ordering::Less)
}

fn gt2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(cmp_args(m, args) == Ordering::Greater)
}

fn le2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(cmp_args(m, args) != Ordering::Greater)
}

fn ge2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(cmp_args(m, args) != Ordering::Less)
}

fn order_atom(o: Ordering) -> Atom {
    Atom::new(match o {
        Ordering::Less => "<",
        Ordering::Equal => "=",
        Ordering::Greater => ">",
    })
}

/// `compare(?Order, @A, @B)` (ISO 8.4.2): Order must be unbound or one of
/// `<`, `=`, `>` (`type_error(atom, O)`, `domain_error(order, O)`).
fn compare3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let o = m.deref(args[0]);
    match o {
        Cell::Ref(_) => {}
        Cell::Atom(a) => {
            if !matches!(a.name(), "<" | "=" | ">") {
                return Err(PrologError::domain_err("order", o));
            }
        }
        _ => return Err(PrologError::type_err("atom", o)),
    }
    let r = compare(&m.heap, args[1], args[2]);
    Ok(m.unify(o, Cell::Atom(order_atom(r))))
}

// ----------------------------------------------------------- construction

/// The most cells a single construction (`functor/3`, `length/2`) may ask
/// for: what is left of the stack limit.
fn check_room(m: &Machine, cells: u64) -> PResult<()> {
    let cell = std::mem::size_of::<Cell>() as u64;
    if cells.saturating_mul(cell) > m.stack_limit().saturating_sub(m.stack_used()) {
        return Err(PrologError::Resource(Atom::new("memory")));
    }
    Ok(())
}

/// An integer argument that must be present: `Some(i)` for a small one,
/// `None` for a big one (with its sign).
enum IntArg {
    Small(i64),
    BigPos,
    BigNeg,
}

fn int_arg(m: &Machine, c: Cell) -> PResult<IntArg> {
    match c {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Int(i) => Ok(IntArg::Small(i)),
        Cell::Big(i) => Ok(if m.heap.big(i).is_negative() {
            IntArg::BigNeg
        } else {
            IntArg::BigPos
        }),
        _ => Err(PrologError::type_err("integer", c)),
    }
}

/// `functor(?Term, ?Name, ?Arity)` (ISO 8.5.1). Lists are `'.'/2`.
fn functor3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let t = m.deref(args[0]);
    if !matches!(t, Cell::Ref(_)) {
        let (name, arity) = match m.heap.functor_of(t) {
            Some((f, n, _)) => (Cell::Atom(f), n as i64),
            None => (t, 0),
        };
        return Ok(m.unify(args[1], name) && m.unify(args[2], Cell::Int(arity)));
    }
    let name = m.deref(args[1]);
    let arity = m.deref(args[2]);
    if let Cell::Ref(_) = name {
        return Err(PrologError::Instantiation);
    }
    let n = match int_arg(m, arity) {
        Err(PrologError::Type(..)) if name.is_compound() => {
            // SWI checks the name first: functor(F, f(a), a) is about f(a).
            return Err(PrologError::type_err("atomic", name));
        }
        Err(e) => return Err(e),
        Ok(IntArg::Small(n)) => n,
        Ok(IntArg::BigPos) => return Err(PrologError::representation_err("max_arity")),
        Ok(IntArg::BigNeg) => {
            return Err(PrologError::domain_err("not_less_than_zero", arity));
        }
    };
    if name.is_compound() {
        return Err(PrologError::type_err("atomic", name));
    }
    if n < 0 {
        return Err(PrologError::domain_err("not_less_than_zero", arity));
    }
    if n == 0 {
        return Ok(m.unify(t, name));
    }
    let Cell::Atom(f) = name else {
        return Err(PrologError::type_err("atom", name));
    };
    if n > u32::MAX as i64 {
        return Err(PrologError::representation_err("max_arity"));
    }
    check_room(m, n as u64 + 1)?;
    let built = if f == atoms::DOT && n == 2 {
        let a = m.heap.len() as u32;
        m.heap.cells.push(Cell::Ref(a));
        m.heap.cells.push(Cell::Ref(a + 1));
        Cell::Lst(a)
    } else {
        let h = m.heap.push(Cell::Fun(f, n as u32));
        for k in 1..=n as u32 {
            m.heap.cells.push(Cell::Ref(h + k));
        }
        Cell::Cmp(h)
    };
    Ok(m.unify(t, built))
}

/// `arg(?N, +Term, ?Arg)` (ISO 8.5.2, and SWI's enumeration of N when it
/// is unbound). The deterministic modes run here without a choicepoint; an
/// unbound N hands over to the nondeterministic `'$arg_enum'/3`.
fn arg3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let n = m.deref(args[0]);
    let t = m.deref(args[1]);
    if let Cell::Ref(_) = t {
        return Err(PrologError::Instantiation);
    }
    let Some((_, arity, first)) = m.heap.functor_of(t) else {
        return Err(PrologError::type_err("compound", t));
    };
    match n {
        Cell::Int(i) => {
            if i < 0 {
                return Err(PrologError::domain_err("not_less_than_zero", n));
            }
            if i == 0 || i > arity as i64 {
                return Ok(false);
            }
            let a = m.heap.cell(first + i as u32 - 1);
            Ok(m.unify(a, args[2]))
        }
        Cell::Big(b) => {
            if m.heap.big(b).is_negative() {
                return Err(PrologError::domain_err("not_less_than_zero", n));
            }
            Ok(false)
        }
        // ISO 8.5.2.3 a): N must be bound; SWI-Prolog enumerates.
        Cell::Ref(_) if super::atoms::iso(m) => Err(PrologError::Instantiation),
        Cell::Ref(_) => {
            let g = m
                .heap
                .compound(Atom::new("$arg_enum"), &[args[0], args[1], args[2]]);
            m.meta_call(g)?;
            Ok(true)
        }
        _ => Err(PrologError::type_err("integer", n)),
    }
}

/// `'$arg_enum'(-N, +Compound, ?Arg)`: the arguments that unify with Arg,
/// in order. The state is the next argument index. Each try is all or
/// nothing, so that a failed one leaves no binding for the next.
fn arg_enum3(
    m: &mut Machine,
    args: &[Cell],
    state: &mut Option<Box<dyn Any + Send>>,
) -> PResult<bool> {
    let n = m.deref(args[0]);
    let t = m.deref(args[1]);
    let Some((_, arity, first)) = m.heap.functor_of(t) else {
        return Ok(false);
    };
    let mut i = match state.take() {
        Some(s) => s.downcast::<u32>().map(|b| *b).unwrap_or(u32::MAX),
        None => 1,
    };
    while i <= arity {
        let a = m.heap.cell(first + i - 1);
        if unify_or_undo(m, &[(a, args[2]), (n, Cell::Int(i as i64))]) {
            if i < arity {
                *state = Some(Box::new(i + 1));
            }
            return Ok(true);
        }
        i += 1;
    }
    Ok(false)
}

/// `?Term =.. ?List` (ISO 8.5.3).
fn univ2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let t = m.deref(args[0]);
    let l = m.deref(args[1]);
    if !matches!(t, Cell::Ref(_)) {
        match list_shape(&m.heap, l) {
            ListShape::NotList(_, tail) => {
                // SWI: the name is matched first, then the tail that is not
                // a list is the culprit.
                if let Cell::Lst(a) = l {
                    let name = match m.heap.functor_of(t) {
                        Some((f, _, _)) => Cell::Atom(f),
                        None => t,
                    };
                    let head = m.heap.cell(a);
                    if !unifiable(m, head, name) {
                        return Ok(false);
                    }
                }
                return Err(PrologError::type_err("list", tail));
            }
            ListShape::Cyclic => return Err(not_a_list(&m.heap, l)),
            _ => {}
        }
        let list = match m.heap.functor_of(t) {
            Some((f, n, a)) => {
                let mut items = Vec::with_capacity(n as usize + 1);
                items.push(Cell::Atom(f));
                for k in 0..n {
                    items.push(m.heap.cell(a + k));
                }
                m.heap.list(&items)
            }
            None => m.heap.list(&[t]),
        };
        return Ok(m.unify(l, list));
    }
    let items = list_items(&m.heap, l)?;
    let Some(&h) = items.first() else {
        return Err(PrologError::domain_err("non_empty_list", l));
    };
    let h = m.deref(h);
    if let Cell::Ref(_) = h {
        return Err(PrologError::Instantiation);
    }
    if items.len() == 1 {
        if h.is_compound() {
            return Err(PrologError::type_err("atomic", h));
        }
        return Ok(m.unify(t, h));
    }
    let Cell::Atom(f) = h else {
        // SWI says atom where ISO 8.5.3.3 says atomic for a compound head.
        return Err(PrologError::type_err("atom", h));
    };
    if items.len() - 1 > u32::MAX as usize {
        return Err(PrologError::representation_err("max_arity"));
    }
    let built = m.heap.compound(f, &items[1..]);
    Ok(m.unify(t, built))
}

/// Copy a heap term onto the heap with fresh variables, keeping the sharing
/// of variables (ISO 8.5.4). Iterative; past [`VISIT_BUDGET`] compounds it
/// also remembers copied compounds, which keeps shared subterms shared and
/// makes cyclic terms copy into cyclic terms.
pub fn copy_term_cell(h: &mut Heap, t: Cell) -> Cell {
    let mut vars: FxHashMap<u32, Cell> = FxHashMap::default();
    let mut memo: Option<FxHashMap<u32, Cell>> = None;
    let mut count = 0usize;
    // Brent's mark (see `Visited`): a compound met again at the mark starts
    // the memo at once, so a small cyclic term is not unrolled 2^20 times.
    let mut mark: Option<u32> = None;
    let mut work: Vec<(u32, Cell)> = Vec::new();
    // The root goes into a scratch cell that is dropped afterwards when the
    // term is atomic or a variable (no garbage for the common small case).
    let root_slot = h.push(Cell::Atom(atoms::NIL));
    work.push((root_slot, t));
    while let Some((dst, src)) = work.pop() {
        let src = h.deref(src);
        let v = match src {
            Cell::Ref(a) => match vars.get(&a) {
                Some(&c) => c,
                None => {
                    // The first occurrence lives in the argument cell itself.
                    let c = Cell::Ref(dst);
                    vars.insert(a, c);
                    c
                }
            },
            Cell::Lst(a) | Cell::Cmp(a) => {
                if memo.is_none() && mark == Some(a) {
                    memo = Some(FxHashMap::default());
                }
                if let Some(&c) = memo.as_ref().and_then(|mm| mm.get(&a)) {
                    c
                } else {
                    let (n, first, out) = match src {
                        Cell::Lst(_) => {
                            let d = h.len() as u32;
                            h.cells.push(Cell::Atom(atoms::NIL));
                            h.cells.push(Cell::Atom(atoms::NIL));
                            (2, a, Cell::Lst(d))
                        }
                        _ => {
                            let fun = h.cell(a);
                            let n = match fun {
                                Cell::Fun(_, n) => n,
                                _ => 0,
                            };
                            let d = h.push(fun);
                            h.cells
                                .extend(std::iter::repeat_n(Cell::Atom(atoms::NIL), n as usize));
                            (n, a + 1, Cell::Cmp(d))
                        }
                    };
                    let base = match out {
                        Cell::Lst(d) => d,
                        Cell::Cmp(d) => d + 1,
                        _ => 0,
                    };
                    for k in (0..n).rev() {
                        work.push((base + k, h.cell(first + k)));
                    }
                    count += 1;
                    if count.is_power_of_two() {
                        mark = Some(a);
                    }
                    if count >= VISIT_BUDGET || memo.is_some() {
                        memo.get_or_insert_with(FxHashMap::default).insert(a, out);
                    }
                    out
                }
            }
            other => other,
        };
        h.cells[dst as usize] = v;
    }
    let root = h.cells[root_slot as usize];
    let lone_var = root == Cell::Ref(root_slot);
    if !lone_var && root_slot as usize + 1 == h.len() {
        h.cells.pop();
    }
    root
}

/// `copy_term(?Term, ?Copy)`.
fn copy_term2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let c = copy_term_cell(&mut m.heap, args[0]);
    Ok(m.unify(args[1], c))
}

/// The argument cell that `setarg/3` and `nb_setarg/3` overwrite, after
/// SWI's checks: `N` must be an integer (not negative), `Term` bound; a
/// non-compound Term or an index out of range fails.
fn setarg_target(m: &Machine, args: &[Cell]) -> PResult<Option<(u32, u32)>> {
    let n = m.deref(args[0]);
    let t = m.deref(args[1]);
    let i = match int_arg(m, n)? {
        IntArg::Small(i) => i,
        IntArg::BigNeg => return Err(PrologError::domain_err("not_less_than_zero", n)),
        IntArg::BigPos => i64::MAX,
    };
    if let Cell::Ref(_) = t {
        return Err(PrologError::Instantiation);
    }
    if i < 0 {
        return Err(PrologError::domain_err("not_less_than_zero", n));
    }
    let Some((_, arity, first)) = m.heap.functor_of(t) else {
        return Ok(None);
    };
    if i == 0 || i > arity as i64 {
        return Ok(None);
    }
    let block = match t {
        Cell::Lst(a) | Cell::Cmp(a) => a,
        _ => first,
    };
    Ok(Some((first + i as u32 - 1, block)))
}

/// `setarg(+N, +Term, +Value)`: destructive, backtrackable assignment.
///
/// The old argument is recorded on the trail as data (`TrailEntry::Assign`,
/// address and old cell), not as an undo closure: the garbage collector
/// moves heap cells and updates trail entries it knows, but cannot look
/// inside a closure. Value is stored as is (not copied), as SWI does.
fn setarg3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let Some((addr, _)) = setarg_target(m, args)? else {
        return Ok(false);
    };
    let v = m.deref(args[2]);
    m.assign(addr, v);
    Ok(true)
}

/// `nb_setarg(+N, +Term, +Value)`: destructive assignment that survives
/// backtracking. Value is copied (SWI `duplicate_term/2`); the copy lies
/// above choicepoints that Term is older than, so those choicepoints are
/// told to keep the heap up to here (`Machine::keep_heap_from`).
fn nb_setarg3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let Some((addr, block)) = setarg_target(m, args)? else {
        return Ok(false);
    };
    let before = m.heap.len();
    let v = copy_term_cell(&mut m.heap, args[2]);
    if m.heap.len() > before {
        m.keep_heap_from(block);
    }
    m.heap.cells[addr as usize] = v;
    Ok(true)
}

/// `duplicate_term(?Term, ?Copy)`: as `copy_term/2` (no attributes here).
fn duplicate_term2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    copy_term2(m, args)
}

/// Marks a variable already collected by [`collect_vars`]: a cell that no
/// term contains (a header with an impossible arity).
const SEEN_VAR: Cell = Cell::Fun(atoms::EMPTY, u32::MAX);

/// Addresses of the unbound variables of `t`, in depth-first left-to-right
/// order of first occurrence (ISO 8.5.5). A variable found is marked in
/// place (its cell set to [`SEEN_VAR`], so that dereferencing any other
/// reference to it meets the mark) and every mark is taken off before
/// returning: no set of seen variables is needed.
fn collect_vars(h: &mut Heap, t: Cell) -> Vec<u32> {
    let mut out = Vec::new();
    let mut work = vec![t];
    let mut vis = Visited::default();
    while let Some(c) = work.pop() {
        match h.deref(c) {
            Cell::Ref(a) => {
                h.cells[a as usize] = SEEN_VAR;
                out.push(a);
            }
            c => push_args(h, c, &mut vis, &mut work),
        }
    }
    for &a in &out {
        h.cells[a as usize] = Cell::Ref(a);
    }
    out
}

/// `term_variables(@Term, -Vars)`.
fn term_variables2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let vs: Vec<Cell> = collect_vars(&mut m.heap, args[0])
        .into_iter()
        .map(Cell::Ref)
        .collect();
    let l = m.heap.list(&vs);
    Ok(m.unify(args[1], l))
}

/// `term_variables(@Term, -Vars, ?Tail)`: difference-list version.
fn term_variables3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let vs: Vec<Cell> = collect_vars(&mut m.heap, args[0])
        .into_iter()
        .map(Cell::Ref)
        .collect();
    let l = m.heap.list_with_tail(&vs, args[2]);
    Ok(m.unify(args[1], l))
}

/// `numbervars(?Term, +Start, ?End)`: bind the variables of Term to
/// `'$VAR'(Start)`, `'$VAR'(Start+1)`, ... in order of first occurrence.
fn numbervars3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let s = m.deref(args[1]);
    let start = match s {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Int(i) => i,
        Cell::Big(_) => return Err(PrologError::representation_err("int64_t")),
        _ => return Err(PrologError::type_err("integer", s)),
    };
    let vars = collect_vars(&mut m.heap, args[0]);
    let mut n = start;
    for v in vars {
        let c = m.heap.compound(atoms::VAR, &[Cell::Int(n)]);
        m.bind(v, c);
        n = n
            .checked_add(1)
            .ok_or(PrologError::representation_err("int64_t"))?;
    }
    Ok(m.unify(args[2], Cell::Int(n)))
}

// ---------------------------------------------------------------- sorting

/// A sort key with the common cases resolved once, so that comparing two
/// integers or two atoms does not walk through the generic comparison (an
/// atom's text is behind the atom table's lock).
#[derive(Clone, Copy)]
enum Fast {
    Int(i64),
    Atom(&'static str),
    Other,
}

fn fast_of(c: Cell) -> Fast {
    match c {
        Cell::Int(i) => Fast::Int(i),
        Cell::Atom(a) => Fast::Atom(a.name()),
        _ => Fast::Other,
    }
}

/// One element being sorted: its fast key, its key term, the element.
type Entry = (Fast, Cell, Cell);

fn cmp_entry(h: &Heap, a: &Entry, b: &Entry) -> Ordering {
    match (a.0, b.0) {
        (Fast::Int(x), Fast::Int(y)) => x.cmp(&y),
        (Fast::Atom(x), Fast::Atom(y)) => x.cmp(y),
        _ => compare(h, a.1, b.1),
    }
}

/// Sort the entries (stable); `desc` reverses the order; `dedup` keeps the
/// first of each run of equal keys.
fn sort_entries(h: &Heap, v: &mut Vec<Entry>, desc: bool, dedup: bool) {
    if desc {
        v.sort_by(|a, b| cmp_entry(h, b, a));
    } else {
        v.sort_by(|a, b| cmp_entry(h, a, b));
    }
    if dedup {
        v.dedup_by(|b, a| cmp_entry(h, a, b) == Ordering::Equal);
    }
}

fn entries(m: &Machine, items: &[Cell]) -> Vec<Entry> {
    items
        .iter()
        .map(|&c| {
            let c = m.deref(c);
            (fast_of(c), c, c)
        })
        .collect()
}

fn finish_sort(m: &mut Machine, v: &[Entry], out: Cell) -> bool {
    let cells: Vec<Cell> = v.iter().map(|e| e.2).collect();
    let l = m.heap.list(&cells);
    m.unify(out, l)
}

/// `msort(+List, -Sorted)`: standard order, duplicates kept.
fn msort2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let items = list_items(&m.heap, args[0])?;
    let mut v = entries(m, &items);
    sort_entries(&m.heap, &mut v, false, false);
    Ok(finish_sort(m, &v, args[1]))
}

/// `sort(+List, -Sorted)` (ISO 8.4.3): standard order, duplicates removed.
fn sort2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let items = list_items(&m.heap, args[0])?;
    let mut v = entries(m, &items);
    sort_entries(&m.heap, &mut v, false, true);
    Ok(finish_sort(m, &v, args[1]))
}

/// `keysort(+Pairs, -Sorted)` (ISO 8.4.4): stable sort on the keys of
/// `Key-Value` pairs.
fn keysort2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let items = list_items(&m.heap, args[0])?;
    let mut v = Vec::with_capacity(items.len());
    for &it in &items {
        let it = m.deref(it);
        if let Cell::Ref(_) = it {
            return Err(PrologError::Instantiation);
        }
        match m.heap.functor_of(it) {
            Some((f, 2, a)) if f == atoms::MINUS => {
                let k = m.deref(m.heap.cell(a));
                v.push((fast_of(k), k, it));
            }
            _ => {
                return Err(PrologError::Type(
                    Atom::new("pair"),
                    safe_culprit(&m.heap, it),
                ))
            }
        }
    }
    sort_entries(&m.heap, &mut v, false, false);
    Ok(finish_sort(m, &v, args[1]))
}

/// `existence_error(argument, N, Term)` with the context `sort/4` (SWI's
/// three-argument existence error, built by hand).
fn no_such_argument(m: &mut Machine, n: i64, t: Cell) -> PrologError {
    let formal = m.heap.compound(
        atoms::EXISTENCE_ERROR,
        &[Cell::Atom(Atom::new("argument")), Cell::Int(n), t],
    );
    let ctx = m
        .heap
        .compound(atoms::SLASH, &[Cell::Atom(Atom::new("sort")), Cell::Int(4)]);
    let e = m.heap.compound(atoms::ERROR, &[formal, ctx]);
    PrologError::Thrown(copy::flat_of(&m.heap, e))
}

/// What `sort/4` sorts on.
#[derive(Clone, Copy)]
enum SortKey {
    /// Key 0: the element itself.
    Whole,
    /// The N-th argument.
    Arg(i64),
    /// A key too big for any term: SWI fails.
    Beyond,
    /// An atom: a dict key in SWI; envision has no dicts.
    Dict,
}

/// `sort(+Key, +Order, +List, -Sorted)` (SWI-Prolog): sort on the Key-th
/// argument of each element (0: the whole element) with Order one of `@<`
/// (ascending, duplicate keys removed, the first kept), `@=<` (ascending,
/// stable), `@>` and `@>=` (descending). Checked in SWI's order: Order,
/// then Key, then the list, then each element.
fn sort4(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let o = m.deref(args[1]);
    let (desc, dedup) = match o {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(a) => match a.name() {
            "@<" => (false, true),
            "@=<" => (false, false),
            "@>" => (true, true),
            "@>=" => (true, false),
            _ => return Err(PrologError::domain_err("order", o)),
        },
        _ => return Err(PrologError::type_err("atom", o)),
    };
    let k = m.deref(args[0]);
    let key = match k {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Int(i) if i < 0 => return Err(PrologError::domain_err("not_less_than_one", k)),
        Cell::Int(0) => SortKey::Whole,
        Cell::Int(i) => SortKey::Arg(i),
        Cell::Big(_) => SortKey::Beyond,
        Cell::Atom(_) => SortKey::Dict,
        _ => return Err(PrologError::type_err("sort_key", k)),
    };
    let items = list_items(&m.heap, args[2])?;
    let mut v = Vec::with_capacity(items.len());
    for &it in &items {
        let it = m.deref(it);
        let kc = match key {
            SortKey::Whole => it,
            _ if matches!(it, Cell::Ref(_)) => return Err(PrologError::Instantiation),
            SortKey::Dict => {
                return Err(PrologError::Type(
                    Atom::new("dict"),
                    safe_culprit(&m.heap, it),
                ));
            }
            SortKey::Arg(i) => {
                let Some((_, n, a)) = m.heap.functor_of(it) else {
                    return Err(PrologError::Type(
                        Atom::new("compound"),
                        safe_culprit(&m.heap, it),
                    ));
                };
                if i > n as i64 {
                    return Err(no_such_argument(m, i, it));
                }
                m.deref(m.heap.cell(a + i as u32 - 1))
            }
            SortKey::Beyond => {
                if !it.is_compound() {
                    return Err(PrologError::Type(
                        Atom::new("compound"),
                        safe_culprit(&m.heap, it),
                    ));
                }
                return Ok(false);
            }
        };
        v.push((fast_of(kc), kc, it));
    }
    sort_entries(&m.heap, &mut v, desc, dedup);
    Ok(finish_sort(m, &v, args[3]))
}

/// `'$predsort_length'(+List, -N)`: the length of the proper list that
/// `predsort/3` sorts, with `sort/2`'s errors.
fn predsort_length2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    // Errors are reported as predsort/3's, not this helper's.
    m.cur_pred = (Atom::new("predsort"), 3);
    match list_shape(&m.heap, args[0]) {
        ListShape::Proper(n) => Ok(m.unify(args[1], Cell::Int(n as i64))),
        ListShape::Partial(..) => Err(PrologError::Instantiation),
        _ => Err(not_a_list(&m.heap, args[0])),
    }
}

/// `'$predsort_halve'(+N, -N1, -N2)`: N1 is N // 2 and N2 is N - N1
/// (predsort/3 without depending on arithmetic).
fn predsort_halve3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let Cell::Int(n) = m.deref(args[0]) else {
        return Err(PrologError::Instantiation);
    };
    let n1 = n / 2;
    Ok(m.unify(args[1], Cell::Int(n1)) && m.unify(args[2], Cell::Int(n - n1)))
}

// ----------------------------------------------------------------- length

/// `length(?List, ?N)`, as SWI-Prolog: measures a list or makes a list of
/// N fresh variables here, deterministically; with both open it hands over
/// to the nondeterministic `'$length_enum'/2`, which makes longer and
/// longer lists.
fn length2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let n = m.deref(args[1]);
    let want: Option<u64> = match n {
        Cell::Ref(_) => None,
        Cell::Int(i) if i < 0 => return Err(PrologError::domain_err("not_less_than_zero", n)),
        Cell::Int(i) => Some(i as u64),
        Cell::Big(b) => {
            if m.heap.big(b).is_negative() {
                return Err(PrologError::domain_err("not_less_than_zero", n));
            }
            Some(u64::MAX)
        }
        _ => return Err(PrologError::type_err("integer", n)),
    };
    let (k, tail) = match list_shape(&m.heap, args[0]) {
        ListShape::Proper(k) => {
            return Ok(match want {
                Some(w) => w == k as u64,
                None => m.unify(n, Cell::Int(k as i64)),
            });
        }
        ListShape::Partial(k, tail) => (k as u64, tail),
        ListShape::NotList(..) | ListShape::Cyclic => return Err(not_a_list(&m.heap, args[0])),
    };
    match want {
        Some(w) => {
            if w < k {
                return Ok(false);
            }
            extend_list(m, tail, w - k)
        }
        None => {
            // length(L, L) and length([a|T], T): SWI fails (the length
            // would have to be the list itself).
            if tail == n {
                return Ok(false);
            }
            let g = m
                .heap
                .compound(Atom::new("$length_enum"), &[args[0], args[1]]);
            m.meta_call(g)?;
            Ok(true)
        }
    }
}

/// Bind the tail variable of a partial list to `extra` fresh variables.
fn extend_list(m: &mut Machine, tail: Cell, extra: u64) -> PResult<bool> {
    check_room(m, extra.saturating_mul(2))?;
    let vars: Vec<Cell> = (0..extra).map(|_| m.heap.new_var()).collect();
    let l = m.heap.list(&vars);
    Ok(m.unify(tail, l))
}

/// `'$length_enum'(?Partial, -N)`: Partial completed to 0, 1, 2, ... more
/// elements. The state is the next length; the list is walked again on each
/// retry because its tail variable is a heap address, which the garbage
/// collector may move.
fn length_enum2(
    m: &mut Machine,
    args: &[Cell],
    state: &mut Option<Box<dyn Any + Send>>,
) -> PResult<bool> {
    let ListShape::Partial(k, tail) = list_shape(&m.heap, args[0]) else {
        return Ok(false);
    };
    let k = k as u64;
    let next = match state.take() {
        Some(s) => s.downcast::<u64>().map(|b| *b).unwrap_or(k),
        None => k,
    };
    *state = Some(Box::new(next + 1));
    if !extend_list(m, tail, next - k)? {
        return Ok(false);
    }
    Ok(m.unify(args[1], Cell::Int(next as i64)))
}

macro_rules! cmp2 {
    ($name:expr, $f:expr, $doc:expr) => {
        Builtin {
            name: $name,
            arity: 2,
            func: Det($f),
            modes: "@term, @term",
            doc: $doc,
            iso: true,
        }
    };
}

/// This file's table.
pub const TERMS: &[Builtin] = &[
    builtin!(
        "=",
        2,
        Det(unify2),
        "?term, ?term",
        "Unify the two terms (no occurs check).",
        true
    ),
    builtin!(
        "\\=",
        2,
        Det(not_unify2),
        "@term, @term",
        "The two terms do not unify (nothing is bound).",
        true
    ),
    builtin!(
        "unify_with_occurs_check",
        2,
        Det(unify_oc2),
        "?term, ?term",
        "Unify the two terms with the occurs check.",
        true
    ),
    builtin!(
        "?=",
        2,
        Det(can_compare2),
        "@term, @term",
        "The terms are identical or cannot unify.",
        false
    ),
    builtin!(
        "subsumes_term",
        2,
        Det(subsumes_term2),
        "@term, @term",
        "General can be made equal to Specific without binding Specific.",
        true
    ),
    cmp2!("==", eq2, "The terms are identical."),
    cmp2!("\\==", neq2, "The terms are not identical."),
    cmp2!(
        "@<",
        lt2,
        "The first term is before the second in the standard order."
    ),
    cmp2!(
        "@>",
        gt2,
        "The first term is after the second in the standard order."
    ),
    cmp2!(
        "@=<",
        le2,
        "The first term is not after the second in the standard order."
    ),
    cmp2!(
        "@>=",
        ge2,
        "The first term is not before the second in the standard order."
    ),
    builtin!(
        "compare",
        3,
        Det(compare3),
        "?atom, @term, @term",
        "Order is <, = or > as A compares to B in the standard order.",
        true
    ),
    builtin!(
        "functor",
        3,
        Det(functor3),
        "?term, ?atomic, ?integer",
        "Term has the name and arity; builds Term when it is unbound.",
        true
    ),
    builtin!(
        "$arg_enum",
        3,
        NonDet(arg_enum3),
        "-integer, +compound, ?term",
        "Internal: enumerate the arguments for arg/3.",
        false
    ),
    builtin!(
        "arg",
        3,
        Det(arg3),
        "?integer, +compound, ?term",
        "Arg is the N-th argument of Term (enumerates N when unbound).",
        true
    ),
    builtin!(
        "=..",
        2,
        Det(univ2),
        "?term, ?list",
        "List is [Name|Arguments] of Term.",
        true
    ),
    builtin!(
        "copy_term",
        2,
        Det(copy_term2),
        "+term, -term",
        "Copy is Term with fresh variables (sharing kept).",
        true
    ),
    builtin!(
        "duplicate_term",
        2,
        Det(duplicate_term2),
        "+term, -term",
        "As copy_term/2.",
        false
    ),
    builtin!(
        "setarg",
        3,
        Det(setarg3),
        "+integer, +compound, +term",
        "Replace the N-th argument of Term (undone on backtracking).",
        false
    ),
    builtin!(
        "nb_setarg",
        3,
        Det(nb_setarg3),
        "+integer, +compound, +term",
        "Replace the N-th argument of Term with a copy of Value, for good.",
        false
    ),
    builtin!(
        "term_variables",
        2,
        Det(term_variables2),
        "@term, -list",
        "Vars are the variables of Term in depth-first order.",
        true
    ),
    builtin!(
        "term_variables",
        3,
        Det(term_variables3),
        "@term, -list, ?list",
        "As term_variables/2, the list ending in Tail.",
        false
    ),
    builtin!(
        "numbervars",
        3,
        Det(numbervars3),
        "?term, +integer, ?integer",
        "Bind the variables of Term to '$VAR'(N) from Start; End is the next N.",
        false
    ),
    builtin!(
        "msort",
        2,
        Det(msort2),
        "+list, -list",
        "Sort in the standard order, keeping duplicates.",
        false
    ),
    builtin!(
        "sort",
        2,
        Det(sort2),
        "+list, -list",
        "Sort in the standard order, removing duplicates.",
        true
    ),
    builtin!(
        "sort",
        4,
        Det(sort4),
        "+integer, +atom, +list, -list",
        "Sort on the Key-th argument with Order @<, @=<, @> or @>=.",
        false
    ),
    builtin!(
        "keysort",
        2,
        Det(keysort2),
        "+list, -list",
        "Stable sort of Key-Value pairs on Key.",
        true
    ),
    builtin!(
        "$length_enum",
        2,
        NonDet(length_enum2),
        "?list, -integer",
        "Internal: enumerate longer and longer lists for length/2.",
        false
    ),
    builtin!(
        "length",
        2,
        Det(length2),
        "?list, ?integer",
        "List has N elements (makes or enumerates lists when open).",
        false
    ),
    builtin!(
        "$predsort_length",
        2,
        Det(predsort_length2),
        "+list, -integer",
        "Internal: length of the list predsort/3 sorts.",
        false
    ),
    builtin!(
        "$predsort_halve",
        3,
        Det(predsort_halve3),
        "+integer, -integer, -integer",
        "Internal: split a length in two halves.",
        false
    ),
];

#[cfg(test)]
mod tests {
    //! Engine-level tests: the garbage collector runs in the middle of
    //! `setarg/3` and `nb_setarg/3` updates and between the answers of the
    //! nondeterministic natives, and everything must still be restored or
    //! kept as it should.
    use crate::library::terms::{collect_vars, copy_term_cell, unify_with};
    use crate::library::{load, register_all};
    use crate::machine::database::{Builtin, Database, NativeFn::Det};
    use crate::machine::error::PResult;
    use crate::machine::{copy, Machine};
    use crate::reader::Reader;
    use crate::term::{Cell, Store};
    use std::sync::Arc;

    fn gc0(m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
        m.gc();
        Ok(true)
    }

    const TEST_GC: &[Builtin] = &[Builtin {
        name: "$test_gc",
        arity: 0,
        func: Det(gc0),
        modes: "",
        doc: "Test only: collect garbage now.",
        iso: false,
    }];

    const PROGRAM: &str = r#"
        % junk leaves 2,000 unreachable cells behind once nop/0 has reused
        % its frame, so that the collector moves everything above them.
        junk :- length(_, 1000), nop.
        nop :- atom(a).
        member_(X, [X|_]).
        member_(X, [_|T]) :- member_(X, T).
        t_setarg(R) :-
            junk, nop, T = f(g(x), 1),
            (   setarg(1, T, new(_)), setarg(2, T, 2), junk, nop, '$test_gc',
                T = f(new(_), 2), fail
            ;   true
            ),
            junk, nop, '$test_gc', R = T.
        t_nb_setarg(R) :-
            junk, nop, T = f(0),
            (   member_(X, [1, 2, 3]), junk, nb_setarg(1, T, h(X, [X])),
                junk, nop, '$test_gc', fail
            ;   true
            ),
            junk, nop, '$test_gc', R = T.
        t_arg(L) :- findall(N-A, (arg(N, f(a, b, c), A), junk, nop, '$test_gc'), L).
        t_length(L) :-
            findall(N-X, (length(X, N), junk, nop, '$test_gc', (N == 2 -> ! ; true)), L).
    "#;

    fn machine() -> Machine {
        let db = Arc::new(Database::new());
        register_all(&db);
        db.register(TEST_GC);
        let mut m = Machine::new(db);
        load::load_prelude(&mut m).expect("prelude loads");
        load::load_text(&mut m, PROGRAM, "test.pl").expect("program loads");
        m
    }

    /// Does `goal` succeed? (The goal checks its own answer: the garbage
    /// collector moves heap cells, so a Rust-side copy of a query variable
    /// would not be valid afterwards.)
    fn succeeds(m: &mut Machine, goal: &str) -> bool {
        let ops = m.db.ops.read().expect("ops").clone();
        let flags = m.db.read_flags();
        let rt = Reader::new(goal)
            .next_term(&ops, &flags)
            .expect("goal parses")
            .expect("a goal");
        let mut vars = Vec::new();
        let g = copy::materialize(&mut m.heap, &rt.term, &mut vars);
        m.solve_once(g).expect("no error")
    }

    #[test]
    fn setarg_survives_gc_and_is_undone() {
        let mut m = machine();
        assert!(succeeds(&mut m, "t_setarg(R), R = f(g(X), 1), X == x."));
    }

    #[test]
    fn nb_setarg_survives_gc_and_backtracking() {
        let mut m = machine();
        assert!(succeeds(
            &mut m,
            "t_nb_setarg(R), R = f(h(X, [Y])), X == 3, Y == 3."
        ));
    }

    #[test]
    fn nondeterministic_natives_across_gc() {
        let mut m = machine();
        assert!(succeeds(&mut m, "t_arg(R), R == [1-a, 2-b, 3-c]."));
        assert!(succeeds(
            &mut m,
            "t_length(R), R = [0-[], 1-[_], 2-[_, _]]."
        ));
    }

    #[test]
    fn copy_keeps_variable_sharing_and_cycles() {
        let mut m = machine();
        // f(X, g(X), Y)
        let x = m.heap.new_var();
        let y = m.heap.new_var();
        let g = m.heap.compound(crate::term::Atom::new("g"), &[x]);
        let t = m.heap.compound(crate::term::Atom::new("f"), &[x, g, y]);
        let c = copy_term_cell(&mut m.heap, t);
        let (_, _, a) = m.heap.functor_of(c).expect("compound");
        let cx = m.heap.deref(m.heap.cell(a));
        let (_, _, ga) = m.heap.functor_of(m.heap.cell(a + 1)).expect("g/1");
        assert_eq!(cx, m.heap.deref(m.heap.cell(ga)));
        assert_ne!(cx, x);
        assert_ne!(cx, m.heap.deref(m.heap.cell(a + 2)));
        // A cyclic term copies into a cyclic term (and terminates).
        let v = m.heap.new_var();
        let cyc = m.heap.compound(crate::term::Atom::new("f"), &[v]);
        let Cell::Ref(va) = v else { unreachable!() };
        m.heap.cells[va as usize] = cyc;
        let before = m.heap.len();
        let cc = copy_term_cell(&mut m.heap, cyc);
        assert!(!crate::library::type_check::is_acyclic(&m.heap, cc));
        // ... of a few cells: the copy starts remembering compounds as soon
        // as it meets one again, instead of unrolling the cycle 2^20 times
        // first (found by the run_program fuzz target).
        assert!(
            m.heap.len() - before < 20,
            "{} cells",
            m.heap.len() - before
        );
        // The variables of a small cyclic term, in one short walk.
        let w = m.heap.new_var();
        let v2 = m.heap.new_var();
        let cyc2 = m.heap.compound(crate::term::Atom::new("f"), &[v2, w]);
        let Cell::Ref(v2a) = v2 else { unreachable!() };
        m.heap.cells[v2a as usize] = cyc2;
        let Cell::Ref(wa) = w else { unreachable!() };
        assert_eq!(collect_vars(&mut m.heap, cyc2), vec![wa]);
        // Unifying two small cyclic terms ends at once, and they unify.
        let cc2 = copy_term_cell(&mut m.heap, cyc);
        assert!(unify_with(&mut m, &[(cc, cc2)], false, None));
    }
}
