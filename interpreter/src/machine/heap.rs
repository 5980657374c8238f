//! The heap: where the terms of a running query live.
//!
//! A growable vector of cells, cut back on backtracking to the height a
//! choicepoint saved and compacted by the garbage collector (`gc.rs`) when it
//! grows. Big integers and strings live in side tables named by index; the
//! heap keeps a running count of their bytes, so that the `stack_limit` flag
//! bounds them as it bounds the cells (a loop that doubles a string holds few
//! cells but gigabytes of text).

use crate::term::flat::{big_cost, str_cost};
use crate::term::{Atom, Cell, Store};
use num_bigint::BigInt;
use std::sync::Arc;

/// The term store of one engine.
#[derive(Default)]
pub struct Heap {
    /// The cells.
    pub cells: Vec<Cell>,
    /// Big integers named by `Cell::Big`.
    bigs: Vec<Arc<BigInt>>,
    /// Strings named by `Cell::Str`.
    strs: Vec<Arc<str>>,
    /// The bytes of `bigs` and `strs` (`str_cost`, `big_cost`).
    side_bytes: u64,
}

impl Heap {
    /// Number of cells in use.
    #[inline]
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Is the heap empty?
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// A fresh unbound variable.
    #[inline]
    pub fn new_var(&mut self) -> Cell {
        let a = self.cells.len() as u32;
        self.cells.push(Cell::Ref(a));
        Cell::Ref(a)
    }

    /// Push a cell and return its address.
    #[inline]
    pub fn push(&mut self, c: Cell) -> u32 {
        let a = self.cells.len() as u32;
        self.cells.push(c);
        a
    }

    /// Build `name(args...)` and return the compound cell (an atom when there
    /// are no arguments). `'.'/2` becomes a list pair.
    pub fn compound(&mut self, name: Atom, args: &[Cell]) -> Cell {
        if args.is_empty() {
            return Cell::Atom(name);
        }
        if name == crate::term::atoms::DOT && args.len() == 2 {
            return self.list_cell(args[0], args[1]);
        }
        let a = self.push(Cell::Fun(name, args.len() as u32));
        self.cells.extend_from_slice(args);
        Cell::Cmp(a)
    }

    /// Build `[H|T]`.
    #[inline]
    pub fn list_cell(&mut self, h: Cell, t: Cell) -> Cell {
        let a = self.push(h);
        self.cells.push(t);
        Cell::Lst(a)
    }

    /// Build a proper list of the cells.
    pub fn list(&mut self, items: &[Cell]) -> Cell {
        self.list_with_tail(items, Cell::Atom(crate::term::atoms::NIL))
    }

    /// Build a list of the cells ending in `tail`.
    pub fn list_with_tail(&mut self, items: &[Cell], tail: Cell) -> Cell {
        if items.is_empty() {
            return tail;
        }
        let base = self.cells.len() as u32;
        for (i, &it) in items.iter().enumerate() {
            self.cells.push(it);
            if i + 1 < items.len() {
                self.cells.push(Cell::Lst(base + 2 * (i as u32 + 1)));
            } else {
                self.cells.push(tail);
            }
        }
        Cell::Lst(base)
    }

    /// An integer cell, big when it does not fit `i64`.
    pub fn int(&mut self, n: BigInt) -> Cell {
        use num_traits::ToPrimitive;
        match n.to_i64() {
            Some(i) => Cell::Int(i),
            None => self.push_big(Arc::new(n)),
        }
    }

    /// A string cell.
    pub fn string(&mut self, s: &str) -> Cell {
        self.push_str(Arc::from(s))
    }

    /// A big-integer cell for a shared big integer.
    #[inline]
    pub fn push_big(&mut self, b: Arc<BigInt>) -> Cell {
        self.side_bytes += big_cost(&b);
        self.bigs.push(b);
        Cell::Big(self.bigs.len() as u32 - 1)
    }

    /// A string cell for a shared text.
    #[inline]
    pub fn push_str(&mut self, s: Arc<str>) -> Cell {
        self.side_bytes += str_cost(&s);
        self.strs.push(s);
        Cell::Str(self.strs.len() as u32 - 1)
    }

    /// Append side tables (a copied term's), returning where they start.
    pub fn extend_side(&mut self, bigs: &[Arc<BigInt>], strs: &[Arc<str>]) -> (u32, u32) {
        let at = (self.bigs.len() as u32, self.strs.len() as u32);
        self.side_bytes += bigs.iter().map(|b| big_cost(b)).sum::<u64>();
        self.side_bytes += strs.iter().map(|s| str_cost(s)).sum::<u64>();
        self.bigs.extend_from_slice(bigs);
        self.strs.extend_from_slice(strs);
        at
    }

    /// How many big integers and strings there are (a mark for
    /// [`Heap::truncate_side`]).
    pub fn side_len(&self) -> (usize, usize) {
        (self.bigs.len(), self.strs.len())
    }

    /// Forget the big integers and strings above a mark.
    pub fn truncate_side(&mut self, bigs: usize, strs: usize) {
        if bigs < self.bigs.len() {
            self.side_bytes -= self.bigs[bigs..].iter().map(|b| big_cost(b)).sum::<u64>();
            self.bigs.truncate(bigs);
        }
        if strs < self.strs.len() {
            self.side_bytes -= self.strs[strs..].iter().map(|s| str_cost(s)).sum::<u64>();
            self.strs.truncate(strs);
        }
    }

    /// Keep the entries the collector found live (`live` per entry).
    pub fn retain_side(&mut self, big_live: &[bool], str_live: &[bool]) {
        let mut i = 0;
        self.bigs.retain(|_| {
            i += 1;
            big_live[i - 1]
        });
        let mut i = 0;
        self.strs.retain(|_| {
            i += 1;
            str_live[i - 1]
        });
        self.side_bytes = self.bigs.iter().map(|b| big_cost(b)).sum::<u64>()
            + self.strs.iter().map(|s| str_cost(s)).sum::<u64>();
    }

    /// Empty the heap: cells and side tables.
    pub fn clear(&mut self) {
        self.cells.clear();
        self.bigs.clear();
        self.strs.clear();
        self.side_bytes = 0;
    }

    /// The bytes the big integers and strings take.
    #[inline]
    pub fn side_bytes(&self) -> u64 {
        self.side_bytes
    }

    /// Big integer `i`, shared.
    pub fn big_arc(&self, i: u32) -> &Arc<BigInt> {
        &self.bigs[i as usize]
    }

    /// String `i`, shared.
    pub fn str_arc(&self, i: u32) -> &Arc<str> {
        &self.strs[i as usize]
    }
}

impl Store for Heap {
    #[inline]
    fn cell(&self, addr: u32) -> Cell {
        self.cells[addr as usize]
    }
    #[inline]
    fn deref(&self, mut c: Cell) -> Cell {
        while let Cell::Ref(a) = c {
            let v = self.cells[a as usize];
            if v == Cell::Ref(a) {
                return c;
            }
            c = v;
        }
        c
    }
    fn big(&self, i: u32) -> &BigInt {
        &self.bigs[i as usize]
    }
    fn string(&self, i: u32) -> &str {
        &self.strs[i as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The running count of side-table bytes agrees with a recount after
    /// every way the tables change: new entries, copies, truncation to a
    /// mark, the collector's retain and a clear.
    #[test]
    fn side_bytes_follow_every_change() {
        let recount = |h: &Heap| -> u64 {
            h.bigs.iter().map(|b| big_cost(b)).sum::<u64>()
                + h.strs.iter().map(|s| str_cost(s)).sum::<u64>()
        };
        let mut h = Heap::default();
        assert_eq!(h.side_bytes(), 0);
        Heap::string(&mut h, "hello");
        h.int(BigInt::from(1u8) << 200);
        let (nb, ns) = h.side_len();
        assert_eq!(h.side_bytes(), recount(&h));
        assert_eq!(h.side_bytes(), 5 + 16 + 201 / 8 + 32);
        let big: Arc<str> = Arc::from("x".repeat(1000).as_str());
        h.push_str(big.clone());
        h.extend_side(
            &[Arc::new(BigInt::from(7u8) << 100)],
            &[big, Arc::from("ab")],
        );
        assert_eq!(h.side_bytes(), recount(&h));
        h.truncate_side(nb, ns);
        assert_eq!(h.side_bytes(), recount(&h));
        h.push_str(Arc::from("a".repeat(64).as_str()));
        h.retain_side(&[false], &[true, false]);
        assert_eq!(h.side_len(), (0, 1));
        assert_eq!(h.side_bytes(), 5 + 16);
        h.clear();
        assert_eq!(h.side_bytes(), 0);
    }
}
