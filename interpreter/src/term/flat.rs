//! Owned terms that live outside the heap.
//!
//! A `FlatTerm` is a term in its own small store: clause templates, answers
//! collected by `findall/3`, exception balls (copied before the heap is undone,
//! ISO 7.8.9), `nb_setval/2` values and every term the reader produces. In a
//! flat term `Ref(n)` is the n-th distinct variable, numbered from 0, and
//! `Cmp`/`Lst` addresses index its own `cells`. The root is `cells[0]`.
//! Keeping owned terms flat means they drop, clone and copy without recursion.

use super::cell::Cell;
use super::store::Store;
use num_bigint::BigInt;
use rustc_hash::FxHashMap as HashMap;
use std::sync::Arc;

/// What a string costs in a side table: its text and the shared pointer to
/// it. A text two entries share is counted twice, an over-estimate only
/// where one large literal is live many times over.
pub fn str_cost(s: &str) -> u64 {
    s.len() as u64 + 16
}

/// What a big integer costs in a side table: its digits and the pointer.
pub fn big_cost(b: &BigInt) -> u64 {
    b.bits() / 8 + 32
}

/// A term that owns its cells.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FlatTerm {
    /// The cells; `cells[0]` is the root.
    pub cells: Vec<Cell>,
    /// Number of distinct variables (`Ref(0)` .. `Ref(nvars - 1)`).
    pub nvars: u32,
    /// Big integers named by `Cell::Big`.
    pub bigs: Vec<Arc<BigInt>>,
    /// Strings named by `Cell::Str`.
    pub strs: Vec<Arc<str>>,
}

impl FlatTerm {
    /// A flat term that is a single atomic cell (no big ints or strings).
    pub fn atomic(c: Cell) -> FlatTerm {
        FlatTerm {
            cells: vec![c],
            ..Default::default()
        }
    }

    /// The bytes its strings and big integers take (what the `stack_limit`
    /// flag counts for them, as for the heap's).
    pub fn side_bytes(&self) -> u64 {
        self.bigs.iter().map(|b| big_cost(b)).sum::<u64>()
            + self.strs.iter().map(|s| str_cost(s)).sum::<u64>()
    }

    /// The root cell.
    pub fn root(&self) -> Cell {
        self.cells[0]
    }

    /// Is `other` the same term up to the names of its variables (a variant,
    /// each term read from its own store)? Both are walked together with an
    /// explicit stack: variables must correspond one to one (the same
    /// sharing on both sides), a compound matches by name, arity and
    /// arguments (a list cell only a list cell), big integers and strings by
    /// value, floats by their bits, except that any NaN is the same as any
    /// NaN (written and read back, a NaN's payload is not kept). Round trips
    /// through the writer and the reader are checked with it.
    pub fn is_variant(&self, other: &FlatTerm) -> bool {
        let (a, b) = (self, other);
        let mut vab: HashMap<u32, u32> = HashMap::default();
        let mut vba: HashMap<u32, u32> = HashMap::default();
        let mut work = vec![(a.root(), b.root())];
        while let Some((x, y)) = work.pop() {
            match (x, y) {
                (Cell::Ref(i), Cell::Ref(j)) => {
                    if *vab.entry(i).or_insert(j) != j || *vba.entry(j).or_insert(i) != i {
                        return false;
                    }
                }
                (Cell::Atom(p), Cell::Atom(q)) if p == q => {}
                (Cell::Int(p), Cell::Int(q)) if p == q => {}
                (Cell::Flt(p), Cell::Flt(q)) if p.to_bits() == q.to_bits() => {}
                (Cell::Flt(p), Cell::Flt(q)) if p.is_nan() && q.is_nan() => {}
                (Cell::Big(i), Cell::Big(j)) if a.big(i) == b.big(j) => {}
                (Cell::Str(i), Cell::Str(j)) if a.string(i) == b.string(j) => {}
                (Cell::Cmp(_) | Cell::Lst(_), Cell::Cmp(_) | Cell::Lst(_)) => {
                    let (Some((f, n, p)), Some((g, k, q))) = (a.functor_of(x), b.functor_of(y))
                    else {
                        return false;
                    };
                    if f != g || n != k || matches!(x, Cell::Lst(_)) != matches!(y, Cell::Lst(_)) {
                        return false;
                    }
                    for i in 0..n {
                        work.push((a.cell(p + i), b.cell(q + i)));
                    }
                }
                _ => return false,
            }
        }
        true
    }
}

impl Store for FlatTerm {
    fn cell(&self, addr: u32) -> Cell {
        self.cells[addr as usize]
    }
    fn deref(&self, c: Cell) -> Cell {
        c
    }
    fn big(&self, i: u32) -> &BigInt {
        &self.bigs[i as usize]
    }
    fn string(&self, i: u32) -> &str {
        &self.strs[i as usize]
    }
}
