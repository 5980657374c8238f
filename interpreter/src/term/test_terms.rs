//! Terms for unit tests, written as Rust values and built into flat terms:
//! the writer's tests and `format/2`'s describe their terms this way, so
//! that one builder (iterative, as every walk over a term is) serves both.

use super::{atoms, Atom, Cell, FlatTerm};
use num_bigint::BigInt;
use std::sync::Arc;

/// A term description.
#[derive(Clone)]
pub(crate) enum T {
    /// An atom.
    A(&'static str),
    /// A small integer.
    I(i64),
    /// A float.
    F(f64),
    /// A string.
    S(&'static str),
    /// A big integer, in decimal.
    B(&'static str),
    /// Variable number n (`_n` when written).
    V(u32),
    /// A compound: name and arguments.
    C(&'static str, Vec<T>),
    /// A list: items and tail.
    L(Vec<T>, Box<T>),
}

/// `[Items]`, a proper list.
pub(crate) fn l(items: Vec<T>) -> T {
    T::L(items, Box::new(T::A("[]")))
}

/// `[Items|Tail]`.
pub(crate) fn lt(items: Vec<T>, tail: T) -> T {
    T::L(items, Box::new(tail))
}

/// What is left to do while building: a description to build (its cell is
/// pushed on the value stack), or a compound or list cell to lay out from
/// the cells its parts left there.
enum Job<'a> {
    Build(&'a T),
    Compound(&'static str, usize),
    Cons,
}

/// Build `t` into `ft` and return its cell; the parts of a compound or
/// list are built first, so that their cells are on the value stack when
/// its block is laid out.
pub(crate) fn build(ft: &mut FlatTerm, t: &T) -> Cell {
    let mut jobs = vec![Job::Build(t)];
    let mut vals: Vec<Cell> = Vec::new();
    while let Some(job) = jobs.pop() {
        match job {
            Job::Build(t) => match t {
                T::A(s) => vals.push(Cell::Atom(Atom::new(s))),
                T::I(i) => vals.push(Cell::Int(*i)),
                T::F(f) => vals.push(Cell::Flt(*f)),
                T::S(s) => {
                    ft.strs.push(Arc::from(*s));
                    vals.push(Cell::Str(ft.strs.len() as u32 - 1));
                }
                T::B(s) => {
                    let n = s.parse::<BigInt>().expect("a big integer literal");
                    ft.bigs.push(Arc::new(n));
                    vals.push(Cell::Big(ft.bigs.len() as u32 - 1));
                }
                T::V(n) => {
                    ft.nvars = ft.nvars.max(n + 1);
                    vals.push(Cell::Ref(*n));
                }
                T::C(f, args) => {
                    jobs.push(Job::Compound(f, args.len()));
                    jobs.extend(args.iter().rev().map(Job::Build));
                }
                // [I0, I1|Tail] is '[|]'(I0, '[|]'(I1, Tail)): the items and
                // the tail are built in order, then the pairs from the
                // innermost out.
                T::L(items, tail) => {
                    jobs.extend(items.iter().map(|_| Job::Cons));
                    jobs.push(Job::Build(tail));
                    jobs.extend(items.iter().rev().map(Job::Build));
                }
            },
            Job::Compound(f, n) => {
                let at = ft.cells.len() as u32;
                ft.cells.push(Cell::Fun(Atom::new(f), n as u32));
                ft.cells.extend(vals.drain(vals.len() - n..));
                vals.push(Cell::Cmp(at));
            }
            Job::Cons => {
                let tail = vals.pop().expect("a tail");
                let head = vals.pop().expect("a head");
                let at = ft.cells.len() as u32;
                ft.cells.push(head);
                ft.cells.push(tail);
                vals.push(Cell::Lst(at));
            }
        }
    }
    vals.pop().expect("the term's cell")
}

/// `t` as a flat term of its own (its root in cell 0).
pub(crate) fn flat(t: &T) -> FlatTerm {
    let mut ft = FlatTerm {
        cells: vec![Cell::Atom(atoms::NIL)],
        ..Default::default()
    };
    let root = build(&mut ft, t);
    ft.cells[0] = root;
    ft
}

/// A term `n` levels deep, for the tests that show a walk does not
/// recurse: level k (built from `n - 1` down to 0, so level 0 is the
/// outermost) is the block `block(k, inner)` gives, a compound when its
/// first cell is a functor and a list cell otherwise; the innermost term
/// is `leaf`.
pub(crate) fn nested(n: u32, leaf: Cell, block: impl Fn(u32, Cell) -> Vec<Cell>) -> FlatTerm {
    let mut ft = FlatTerm::default();
    ft.cells.push(Cell::Atom(atoms::NIL));
    let mut acc = leaf;
    for k in (0..n).rev() {
        let at = ft.cells.len() as u32;
        let cells = block(k, acc);
        acc = match cells.first() {
            Some(Cell::Fun(..)) => Cell::Cmp(at),
            _ => Cell::Lst(at),
        };
        ft.cells.extend(cells);
    }
    ft.cells[0] = acc;
    ft
}
