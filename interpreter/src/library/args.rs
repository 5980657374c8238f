//! Argument readers shared by the builtin tables: how a native turns a cell
//! into the Rust value it needs, with the ISO error for every other cell.
//!
//! Every builtin file used to carry its own copy of these (`text_of`,
//! `list_items`, `int_arg`, ...), each with slightly different errors; a
//! native that reads its arguments here raises the same error for the same
//! mistake as every other. They are public so that the world library can
//! read its arguments the same way.

use crate::machine::error::{PResult, PrologError};
use crate::machine::Machine;
use crate::term::{atoms, Cell, Store};

/// The text of an atom, string, number, code list or character list
/// (SWI-Prolog's "text"): a variable (or a partial list) is an
/// instantiation error, anything else `type_error(text, X)`.
pub fn text(m: &Machine, c: Cell) -> PResult<String> {
    let c = m.deref(c);
    match c {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(atoms::NIL) => Ok("[]".to_string()),
        Cell::Atom(a) => Ok(a.name().to_string()),
        Cell::Str(i) => Ok(m.heap.string(i).to_string()),
        Cell::Int(n) => Ok(n.to_string()),
        Cell::Big(i) => Ok(m.heap.big(i).to_string()),
        Cell::Flt(f) => {
            let mut s = String::new();
            crate::term::write::format_float(f, &mut s);
            Ok(s)
        }
        Cell::Lst(_) => {
            let mut s = String::new();
            let mut l = c;
            while let Cell::Lst(a) = l {
                match m.deref(m.heap.cell(a)) {
                    Cell::Ref(_) => return Err(PrologError::Instantiation),
                    Cell::Int(n) => match u32::try_from(n).ok().and_then(char::from_u32) {
                        Some(ch) => s.push(ch),
                        None => return Err(PrologError::type_err("text", c)),
                    },
                    Cell::Atom(x) if x.name().chars().count() == 1 => s.push_str(x.name()),
                    _ => return Err(PrologError::type_err("text", c)),
                }
                l = m.deref(m.heap.cell(a + 1));
            }
            match l {
                Cell::Atom(atoms::NIL) => Ok(s),
                Cell::Ref(_) => Err(PrologError::Instantiation),
                _ => Err(PrologError::type_err("text", c)),
            }
        }
        _ => Err(PrologError::type_err("text", c)),
    }
}

/// The elements of a proper list: a partial list is an instantiation
/// error, anything else (a cyclic list included) `type_error(list, X)`.
/// The one list reader of the builtins (`type_check::list_items`, which
/// finds cycles), so that no builtin loops on `L = [a|L]`.
pub fn list_items(m: &Machine, l: Cell) -> PResult<Vec<Cell>> {
    crate::library::type_check::list_items(&m.heap, l)
}

/// The conjuncts of `(A, B, ...)`, left to right, without recursion: an
/// option list written as a conjunction (`:- table p/1 as (incremental,
/// opaque)`). Anything else is its one conjunct.
pub fn conjuncts(m: &Machine, c: Cell) -> Vec<Cell> {
    let mut out = Vec::new();
    let mut work = vec![c];
    while let Some(o) = work.pop() {
        let o = m.deref(o);
        match m.heap.functor_of(o) {
            Some((f, 2, a)) if f == atoms::COMMA => {
                work.push(m.heap.cell(a + 1));
                work.push(m.heap.cell(a));
            }
            _ => out.push(o),
        }
    }
    out
}

/// A small integer: a variable is an instantiation error, a non-integer
/// `type_error(integer, X)`, an integer beyond 64 bits
/// `representation_error(max_integer)`.
pub fn int(m: &Machine, c: Cell) -> PResult<i64> {
    match m.deref(c) {
        Cell::Int(n) => Ok(n),
        Cell::Big(_) => Err(PrologError::representation_err("max_integer")),
        Cell::Ref(_) => Err(PrologError::Instantiation),
        c => Err(PrologError::type_err("integer", c)),
    }
}

/// Two arguments, dereferenced, when both are bound; an instantiation error
/// when either is a variable (the first check of `set_prolog_flag/2`,
/// `set_stream/2`, `open/3,4` and of a predicate indicator's two halves,
/// before each looks at the types).
pub fn bound2(m: &Machine, a: Cell, b: Cell) -> PResult<(Cell, Cell)> {
    let (a, b) = (m.deref(a), m.deref(b));
    if matches!(a, Cell::Ref(_)) || matches!(b, Cell::Ref(_)) {
        return Err(PrologError::Instantiation);
    }
    Ok((a, b))
}

/// `Some(text)` when the argument is bound (as [`text`]), `None` when it
/// is a variable: for arguments that are either given or computed.
pub fn opt_text(m: &Machine, c: Cell) -> PResult<Option<String>> {
    match m.deref(c) {
        Cell::Ref(_) => Ok(None),
        _ => text(m, c).map(Some),
    }
}

/// The character of a text of exactly one character, if `s` is one.
pub fn only_char(s: &str) -> Option<char> {
    let mut it = s.chars();
    match (it.next(), it.next()) {
        (Some(ch), None) => Some(ch),
        _ => None,
    }
}

/// The character of a one-character atom (ISO's "char", 7.1.4.1), if `c`
/// is one; `[]` is two characters.
pub fn single_char(c: Cell) -> Option<char> {
    match c {
        Cell::Atom(a) => only_char(a.name()),
        _ => None,
    }
}

/// The atom named `s`, as a cell.
pub fn atom(s: &str) -> Cell {
    Cell::Atom(crate::term::Atom::new(s))
}
