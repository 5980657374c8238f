//! Control predicates that need the solver's hands (ISO 7.8): `call/1..8`,
//! `catch/3`, `throw/1`, `halt/0,1`, `findall/3`'s primitives, and the
//! control constructs when they are called as predicates (`call((A,B))`
//! compiles them; `G = (A,B), G` also ends here).

use crate::machine::copy;
use crate::machine::database::{Builtin, NativeFn::Det};
use crate::machine::error::{PResult, PrologError};
use crate::machine::handles::Escape;
use crate::machine::Machine;
use crate::term::{atoms, Cell, FlatTerm, Store};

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

fn findall_start(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    m.bags.push(Vec::new());
    let id = Cell::Int(m.bags.len() as i64 - 1);
    Ok(m.unify(args[0], id))
}

fn findall_add(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let Cell::Int(id) = m.deref(args[0]) else {
        return Err(PrologError::Instantiation);
    };
    let t = copy::flat_of(&m.heap, args[1]);
    m.handles_escape(&t, Escape::Carried);
    match m.bags.get_mut(id as usize) {
        Some(b) => b.push(t),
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
    let bag = if id < m.bags.len() {
        let b = std::mem::take(&mut m.bags[id]);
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
        let id = (id.max(0) as usize).min(m.bags.len());
        let dropped: Vec<Vec<FlatTerm>> = m.bags.drain(id..).collect();
        for t in dropped.iter().flatten() {
            m.handles_escape(t, Escape::Dropped);
        }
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
    Builtin {
        name: ",",
        arity: 2,
        func: Det(control_construct),
        modes: "+callable, +callable",
        doc: "Conjunction.",
        iso: true,
    },
    Builtin {
        name: ";",
        arity: 2,
        func: Det(control_construct),
        modes: "+callable, +callable",
        doc: "Disjunction (or if-then-else).",
        iso: true,
    },
    Builtin {
        name: "|",
        arity: 2,
        func: Det(control_construct),
        modes: "+callable, +callable",
        doc: "Disjunction.",
        iso: false,
    },
    Builtin {
        name: "->",
        arity: 2,
        func: Det(control_construct),
        modes: "+callable, +callable",
        doc: "If-then.",
        iso: true,
    },
    Builtin {
        name: "*->",
        arity: 2,
        func: Det(control_construct),
        modes: "+callable, +callable",
        doc: "Soft-cut.",
        iso: false,
    },
    Builtin {
        name: "\\+",
        arity: 1,
        func: Det(control_construct),
        modes: "+callable",
        doc: "Negation as failure.",
        iso: true,
    },
    Builtin {
        name: "not",
        arity: 1,
        func: Det(not1),
        modes: "+callable",
        doc: "Negation as failure (same as \\+).",
        iso: false,
    },
    Builtin {
        name: "!",
        arity: 0,
        func: Det(cut0),
        modes: "",
        doc: "Cut (local when meta-called).",
        iso: true,
    },
    Builtin {
        name: "catch",
        arity: 3,
        func: Det(catch3),
        modes: "+callable, ?term, +callable",
        doc: "Run Goal; if it throws a ball unifying with Catcher, run Recovery.",
        iso: true,
    },
    Builtin {
        name: "$catch_exit",
        arity: 1,
        func: Det(catch_exit),
        modes: "+integer",
        doc: "Internal: the goal of a catch/3 exited.",
        iso: false,
    },
    Builtin {
        name: "throw",
        arity: 1,
        func: Det(throw1),
        modes: "+term",
        doc: "Raise an exception.",
        iso: true,
    },
    Builtin {
        name: "halt",
        arity: 0,
        func: Det(halt0),
        modes: "",
        doc: "Leave envision.",
        iso: true,
    },
    Builtin {
        name: "halt",
        arity: 1,
        func: Det(halt1),
        modes: "+integer",
        doc: "Leave envision with an exit status.",
        iso: true,
    },
    Builtin {
        name: "$findall_start",
        arity: 1,
        func: Det(findall_start),
        modes: "-integer",
        doc: "Internal: open a findall bag.",
        iso: false,
    },
    Builtin {
        name: "$findall_add",
        arity: 2,
        func: Det(findall_add),
        modes: "+integer, +term",
        doc: "Internal: add a copy to a bag, then fail.",
        iso: false,
    },
    Builtin {
        name: "$findall_collect",
        arity: 3,
        func: Det(findall_collect),
        modes: "+integer, -list, ?term",
        doc: "Internal: close a bag into a list.",
        iso: false,
    },
    Builtin {
        name: "$findall_drop",
        arity: 1,
        func: Det(findall_drop),
        modes: "+integer",
        doc: "Internal: drop a bag.",
        iso: false,
    },
    Builtin {
        name: "$cp_height",
        arity: 1,
        func: Det(cp_height),
        modes: "-integer",
        doc: "Internal: the choicepoint height.",
        iso: false,
    },
    Builtin {
        name: "$cut_to",
        arity: 1,
        func: Det(cut_to),
        modes: "+integer",
        doc: "Internal: cut to a choicepoint height.",
        iso: false,
    },
];

fn not1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let g = m.heap.compound(atoms::NOT, &[args[0]]);
    m.meta_call(g)?;
    Ok(true)
}
