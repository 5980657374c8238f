//! Copying terms between the heap and flat terms, iteratively.
//!
//! `flat_of` takes a term off any store (the ball of `throw/1`, a `findall/3`
//! answer, an asserted clause); `Machine::materialize` puts a flat term back
//! on the heap with fresh variables. Both walk the term with an explicit work
//! list so that a 1,000,000-element list copies without recursion.

use super::heap::Heap;
use crate::term::{atoms, Cell, FlatTerm, Store};
use num_bigint::BigInt;
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// Compounds copied before cycle detection switches on.
const MEMO_BUDGET: usize = 1 << 20;

/// Copy the term `t` of `store` into a new flat term. Unbound variables
/// become `Ref(0)`, `Ref(1)`, ... in order of first occurrence; the original
/// variable cells are returned in that order by [`flat_of_with_vars`].
pub fn flat_of<S: Store>(store: &S, t: Cell) -> FlatTerm {
    flat_of_with_vars(store, t).0
}

/// As [`flat_of`], also returning the store's variable cells in number order.
pub fn flat_of_with_vars<S: Store>(store: &S, t: Cell) -> (FlatTerm, Vec<Cell>) {
    let mut out = FlatTerm::default();
    // Variables are numbered after the walk (`number_vars`): the walk
    // leaves each one's store address in place and notes where.
    let mut var_at: Vec<u32> = Vec::new();
    out.cells.push(Cell::Atom(atoms::NIL));
    let mut work: Vec<(u32, Cell)> = vec![(0, t)];
    // Past a budget of compounds, remember where each source compound was
    // copied, so that a cyclic term (possible without the occurs check)
    // copies into a cyclic flat term instead of looping, and shared
    // subterms stay shared.
    // A small cyclic term switches the memory on at once: as in Brent's
    // cycle finder, the compound met at the last power-of-two step is a
    // mark, and a walk that meets its mark again is going round a cycle (or
    // through a shared subterm, where remembering costs only a little).
    let mut seen: Option<FxHashMap<u32, u32>> = None;
    let mut compounds = 0usize;
    let mut mark = u32::MAX;
    while let Some((d, c)) = work.pop() {
        let c = store.deref(c);
        if let Cell::Lst(a) | Cell::Cmp(a) = c {
            compounds += 1;
            if seen.is_none() {
                if a == mark {
                    seen = Some(FxHashMap::default());
                } else if compounds.is_power_of_two() {
                    mark = a;
                }
            }
            if seen.is_some() || compounds > MEMO_BUDGET {
                let m = seen.get_or_insert_with(FxHashMap::default);
                if let Some(&b) = m.get(&a) {
                    out.cells[d as usize] = match c {
                        Cell::Lst(_) => Cell::Lst(b),
                        _ => Cell::Cmp(b),
                    };
                    continue;
                }
                m.insert(a, out.cells.len() as u32);
            }
        }
        let v = match c {
            Cell::Ref(_) => {
                var_at.push(d);
                c
            }
            Cell::Lst(_) | Cell::Cmp(_) => push_block(store, c, &mut out.cells, &mut work),
            other => copy_atomic(store, other, &mut out.bigs, &mut out.strs),
        };
        out.cells[d as usize] = v;
    }
    let var_cells = number_vars(&mut out.cells, &var_at);
    out.nvars = var_cells.len() as u32;
    (out, var_cells)
}

/// Number the variables a copy left at `var_at` (each a store address,
/// `Ref(a)`) `Ref(0)`, `Ref(1)`, ... in that order of first occurrence;
/// return the store's variable cells in number order. Where the addresses
/// lie close together (a list of a million fresh variables) the numbers
/// are kept in a vector indexed by address; a hash map per variable made
/// copying such a ball two and a half times slower than SWI-Prolog's
/// (found by the `run_program` fuzz target).
fn number_vars(cells: &mut [Cell], var_at: &[u32]) -> Vec<Cell> {
    let addr = |c: Cell| match c {
        Cell::Ref(a) => a,
        _ => unreachable!("a noted variable's cell holds its address"),
    };
    let mut var_cells = Vec::new();
    let (mut lo, mut hi) = (u32::MAX, 0);
    for &d in var_at {
        let a = addr(cells[d as usize]);
        lo = lo.min(a);
        hi = hi.max(a);
    }
    let dense = !var_at.is_empty() && ((hi - lo) as usize) < 4 * var_at.len() + 64;
    if dense {
        let mut number = vec![u32::MAX; (hi - lo) as usize + 1];
        for &d in var_at {
            let a = addr(cells[d as usize]);
            let slot = &mut number[(a - lo) as usize];
            if *slot == u32::MAX {
                *slot = var_cells.len() as u32;
                var_cells.push(Cell::Ref(a));
            }
            cells[d as usize] = Cell::Ref(*slot);
        }
    } else {
        let mut number: FxHashMap<u32, u32> = FxHashMap::default();
        for &d in var_at {
            let a = addr(cells[d as usize]);
            let n = *number.entry(a).or_insert_with(|| {
                var_cells.push(Cell::Ref(a));
                var_cells.len() as u32 - 1
            });
            cells[d as usize] = Cell::Ref(n);
        }
    }
    var_cells
}

/// One step of an iterative copy out of `store`: reserve the block of the
/// compound or list cell `c` at the end of `cells`, push the copying of its
/// arguments onto `work` as (destination, source cell), the first argument
/// on top so that they are laid out in order, and return the cell that
/// points at the new block. [`flat_of`] and the clause compiler's
/// templates both lay compounds out this way; any other cell is returned
/// as it is.
pub(crate) fn push_block<S: Store>(
    store: &S,
    c: Cell,
    cells: &mut Vec<Cell>,
    work: &mut Vec<(u32, Cell)>,
) -> Cell {
    match c {
        Cell::Lst(a) => {
            let b = cells.len() as u32;
            cells.push(Cell::Atom(atoms::NIL));
            cells.push(Cell::Atom(atoms::NIL));
            work.push((b + 1, store.cell(a + 1)));
            work.push((b, store.cell(a)));
            Cell::Lst(b)
        }
        Cell::Cmp(a) => {
            let (f, n) = match store.cell(a) {
                Cell::Fun(f, n) => (f, n),
                _ => (atoms::EMPTY, 0),
            };
            let b = cells.len() as u32;
            cells.push(Cell::Fun(f, n));
            cells.extend(std::iter::repeat_n(Cell::Atom(atoms::NIL), n as usize));
            for k in (0..n).rev() {
                work.push((b + 1 + k, store.cell(a + 1 + k)));
            }
            Cell::Cmp(b)
        }
        other => other,
    }
}

/// The cell of an atomic term `c` of `store` in a flat term whose side
/// tables are `bigs` and `strs`: a big integer or a string is copied into
/// them (their indices are the store's own otherwise); every other cell
/// stands for itself.
pub(crate) fn copy_atomic<S: Store>(
    store: &S,
    c: Cell,
    bigs: &mut Vec<Arc<BigInt>>,
    strs: &mut Vec<Arc<str>>,
) -> Cell {
    match c {
        Cell::Big(i) => {
            bigs.push(Arc::new(store.big(i).clone()));
            Cell::Big(bigs.len() as u32 - 1)
        }
        Cell::Str(i) => {
            strs.push(Arc::from(store.string(i)));
            Cell::Str(strs.len() as u32 - 1)
        }
        other => other,
    }
}

/// Put a flat term on the heap. `vars[n]` gives the heap cell for flat
/// variable `n`; missing entries get fresh variables (and are filled in).
pub fn materialize(heap: &mut Heap, t: &FlatTerm, vars: &mut Vec<Cell>) -> Cell {
    while vars.len() < t.nvars as usize {
        vars.push(Cell::Atom(atoms::NIL));
        let v = heap.new_var();
        let last = vars.len() - 1;
        vars[last] = v;
    }
    // Cells of the flat term are laid out contiguously, so the heap copy is
    // the same block shifted by `base`; only pointers and side-table indices
    // need rewriting. This is one pass, no recursion.
    let root = t.cells[0];
    let base = heap.cells.len() as u32;
    let (bbase, sbase) = heap.extend_side(&t.bigs, &t.strs);
    let shift = |c: Cell| -> Cell {
        match c {
            Cell::Ref(n) => vars[n as usize],
            Cell::Cmp(a) => Cell::Cmp(a + base),
            Cell::Lst(a) => Cell::Lst(a + base),
            Cell::Big(i) => Cell::Big(i + bbase),
            Cell::Str(i) => Cell::Str(i + sbase),
            other => other,
        }
    };
    heap.cells.reserve(t.cells.len());
    for &c in &t.cells {
        heap.cells.push(shift(c));
    }
    shift(root)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::term::Atom;

    /// Variables are numbered in order of first occurrence, shared ones
    /// once, whether their addresses lie close together (the vector of
    /// `number_vars`) or a million cells apart (its hash map).
    #[test]
    fn variables_are_numbered_in_order_close_together_or_far_apart() {
        for gap in [0usize, 1_000_000] {
            let mut h = Heap::default();
            let a = h.new_var();
            for _ in 0..gap {
                h.new_var();
            }
            let b = h.new_var();
            let inner = h.compound(Atom::new("g"), &[a, b]);
            let t = h.compound(Atom::new("f"), &[b, a, inner, b]);
            let (ft, vars) = flat_of_with_vars(&h, t);
            assert_eq!(vars, vec![b, a], "gap {gap}");
            assert_eq!(ft.nvars, 2);
            let refs: Vec<u32> = ft
                .cells
                .iter()
                .filter_map(|c| match c {
                    Cell::Ref(n) => Some(*n),
                    _ => None,
                })
                .collect();
            // f(B, A, g(A, B), B): the block of f, then that of g.
            assert_eq!(refs, vec![0, 1, 0, 1, 0], "gap {gap}");
        }
    }
}
