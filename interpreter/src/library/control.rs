//! Control predicates that need the solver's hands (ISO 7.8): `call/1..8`,
//! `catch/3`, `throw/1`, `halt/0,1`, `findall/3`'s primitives, and the
//! control constructs when they are called as predicates (`call((A,B))`
//! compiles them; `G = (A,B), G` also ends here).

use crate::machine::copy;
use crate::machine::database::{Builtin, NativeFn::Det};
use crate::machine::error::{PResult, PrologError};
use crate::machine::handles::Escape;
use crate::machine::{Bag, Machine};
use crate::term::{atoms, Atom, Cell, Store};

/// `call(Goal, Extra...)`: add the extra arguments and meta-call.
fn call_n(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let g = add_args(m, args[0], &args[1..])?;
    m.meta_call(g)?;
    Ok(true)
}

/// `Goal` with `extra` arguments appended (ISO 7.8.3).
pub fn add_args(m: &mut Machine, goal: Cell, extra: &[Cell]) -> PResult<Cell> {
    let g = m.deref(goal);
    if extra.is_empty() {
        return Ok(g);
    }
    match g {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(a) => Ok(m.heap.compound(a, extra)),
        Cell::Cmp(_) | Cell::Lst(_) => {
            let (f, n, a) = m
                .heap
                .functor_of(g)
                .ok_or_else(|| PrologError::type_err("callable", g))?;
            let mut v: Vec<Cell> = (0..n).map(|k| m.heap.cell(a + k)).collect();
            v.extend_from_slice(extra);
            Ok(m.heap.compound(f, &v))
        }
        _ => Err(PrologError::type_err("callable", g)),
    }
}

fn control_construct(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (name, _) = m.cur_pred;
    let g = m.heap.compound(name, args);
    m.meta_call(g)?;
    Ok(true)
}

fn cut0(_m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    // `call(!)` and a bare `!` reached through a meta-call are local to
    // that call: nothing to cut.
    Ok(true)
}

fn catch3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    m.catch_call(args[0], args[1], args[2])?;
    Ok(true)
}

fn catch_exit(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    if let Cell::Int(i) = m.deref(args[0]) {
        m.catch_exit(i as usize);
    }
    Ok(true)
}

fn throw1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let b = m.deref(args[0]);
    if let Cell::Ref(_) = b {
        return Err(PrologError::Instantiation);
    }
    Err(PrologError::Thrown(copy::flat_of(&m.heap, b)))
}

fn halt0(_m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    Err(PrologError::Halt(0))
}

fn halt1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    match m.deref(args[0]) {
        Cell::Int(n) => Err(PrologError::Halt(n as i32)),
        Cell::Ref(_) => Err(PrologError::Instantiation),
        c => Err(PrologError::type_err("integer", c)),
    }
}

/// Drop the bags above `keep` (abandoned by exceptions), telling the
/// owners of the handles they carried.
fn drop_bags(m: &mut Machine, keep: usize) {
    if keep >= m.bags.len() {
        return;
    }
    let dropped: Vec<Bag> = m.bags.drain(keep..).collect();
    for t in dropped.iter().flat_map(|b| b.answers.iter()) {
        m.handles_escape(t, Escape::Dropped);
    }
}

fn findall_start(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    // A bag whose findall's choicepoint is gone without a collect was
    // abandoned by an exception: the live bags are below it.
    let h = m.cp_height();
    let keep = m
        .bags
        .iter()
        .position(|b| b.cp_height >= h)
        .unwrap_or(m.bags.len());
    drop_bags(m, keep);
    m.bags.push(Bag {
        answers: Vec::new(),
        cp_height: h,
        cells: 0,
    });
    let id = Cell::Int(m.bags.len() as i64 - 1);
    Ok(m.unify(args[0], id))
}

fn findall_add(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let Cell::Int(id) = m.deref(args[0]) else {
        return Err(PrologError::Instantiation);
    };
    let t = copy::flat_of(&m.heap, args[1]);
    // The bag is off the heap but counts against the stack limit, so that
    // `findall(X, repeat, L)` is a resource error, not the process killed
    // for memory.
    let cell = std::mem::size_of::<Cell>() as u64;
    // Its strings and big integers, in cells' worth.
    let size = t.cells.len() + t.side_bytes().div_ceil(cell) as usize;
    if m.stack_used() + size as u64 * cell > m.stack_limit() {
        return Err(PrologError::Resource(Atom::new("memory")));
    }
    m.handles_escape(&t, Escape::Carried);
    match m.bags.get_mut(id as usize) {
        Some(b) => {
            b.cells += size;
            b.answers.push(t);
        }
        None => return Err(PrologError::existence_err("findall_bag", args[0])),
    }
    Ok(false)
}

/// `'$findall_collect'(Id, List, Tail)`: the answers as a list ending in
/// Tail (`findall/4`), and the bag dropped.
fn findall_collect(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let Cell::Int(id) = m.deref(args[0]) else {
        return Err(PrologError::Instantiation);
    };
    let id = id as usize;
    // Bags above this one were abandoned inside its goal.
    drop_bags(m, id + 1);
    let bag = if id < m.bags.len() {
        let b = std::mem::take(&mut m.bags[id].answers);
        m.bags.truncate(id);
        b
    } else {
        Vec::new()
    };
    let mut items = Vec::with_capacity(bag.len());
    for t in &bag {
        let mut v = Vec::new();
        items.push(copy::materialize(&mut m.heap, t, &mut v));
        m.handles_escape(t, Escape::Returned);
    }
    let tail = args[2];
    let l = m.heap.list_with_tail(&items, tail);
    Ok(m.unify(args[1], l))
}

/// `'$findall_drop'(Id)`: forget a bag (after an exception).
fn findall_drop(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    if let Cell::Int(id) = m.deref(args[0]) {
        drop_bags(m, id.max(0) as usize);
    }
    Ok(true)
}

/// `'$cp_height'(-H)` and `'$cut_to'(+H)`: for prelude predicates that must
/// commit (e.g. `once/1` written in Prolog would not need them, but
/// `forall/2` and `ignore/1` are faster this way).
fn cp_height(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let h = Cell::Int(m.cp_height() as i64);
    Ok(m.unify(args[0], h))
}

fn cut_to(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    if let Cell::Int(h) = m.deref(args[0]) {
        m.cut_to(h as usize);
    }
    Ok(true)
}

macro_rules! call_entries {
    ($($n:expr),*) => {
        &[$(Builtin { name: "call", arity: $n, func: Det(call_n), modes: "+callable, ?term...", doc: "Call Goal with extra arguments appended.", iso: true }),*]
    };
}

/// `call/1..8`.
pub const CALLS: &[Builtin] = call_entries!(1, 2, 3, 4, 5, 6, 7, 8);

/// The control table.
pub const CONTROL: &[Builtin] = &[
    builtin!(
        ",",
        2,
        Det(control_construct),
        "+callable, +callable",
        "Conjunction.",
        true
    ),
    builtin!(
        ";",
        2,
        Det(control_construct),
        "+callable, +callable",
        "Disjunction (or if-then-else).",
        true
    ),
    builtin!(
        "|",
        2,
        Det(control_construct),
        "+callable, +callable",
        "Disjunction.",
        false
    ),
    builtin!(
        "->",
        2,
        Det(control_construct),
        "+callable, +callable",
        "If-then.",
        true
    ),
    builtin!(
        "*->",
        2,
        Det(control_construct),
        "+callable, +callable",
        "Soft-cut.",
        false
    ),
    builtin!(
        "\\+",
        1,
        Det(control_construct),
        "+callable",
        "Negation as failure.",
        true
    ),
    builtin!(
        "not",
        1,
        Det(not1),
        "+callable",
        "Negation as failure (same as \\+).",
        false
    ),
    builtin!("!", 0, Det(cut0), "", "Cut (local when meta-called).", true),
    builtin!(
        "catch",
        3,
        Det(catch3),
        "+callable, ?term, +callable",
        "Run Goal; if it throws a ball unifying with Catcher, run Recovery.",
        true
    ),
    builtin!(
        "$catch_exit",
        1,
        Det(catch_exit),
        "+integer",
        "Internal: the goal of a catch/3 exited.",
        false
    ),
    builtin!(
        "throw",
        1,
        Det(throw1),
        "+term",
        "Raise an exception.",
        true
    ),
    builtin!("halt", 0, Det(halt0), "", "Leave envision.", true),
    builtin!(
        "halt",
        1,
        Det(halt1),
        "+integer",
        "Leave envision with an exit status.",
        true
    ),
    builtin!(
        "$findall_start",
        1,
        Det(findall_start),
        "-integer",
        "Internal: open a findall bag.",
        false
    ),
    builtin!(
        "$findall_add",
        2,
        Det(findall_add),
        "+integer, +term",
        "Internal: add a copy to a bag, then fail.",
        false
    ),
    builtin!(
        "$findall_collect",
        3,
        Det(findall_collect),
        "+integer, -list, ?term",
        "Internal: close a bag into a list.",
        false
    ),
    builtin!(
        "$findall_drop",
        1,
        Det(findall_drop),
        "+integer",
        "Internal: drop a bag.",
        false
    ),
    builtin!(
        "$cp_height",
        1,
        Det(cp_height),
        "-integer",
        "Internal: the choicepoint height.",
        false
    ),
    builtin!(
        "$cut_to",
        1,
        Det(cut_to),
        "+integer",
        "Internal: cut to a choicepoint height.",
        false
    ),
];

fn not1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let g = m.heap.compound(atoms::NOT, &[args[0]]);
    m.meta_call(g)?;
    Ok(true)
}
