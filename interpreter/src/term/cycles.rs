//! Writing cyclic terms: `L = [a|L], write(L)` prints `@(S_1,[S_1=[a|S_1]])`
//! as SWI-Prolog does, instead of writing forever.
//!
//! Unification without the occurs check makes cyclic terms, and a writer
//! that walks one never ends (the text grows until memory runs out). Before
//! an unbounded write, [`cycle_points`] walks the term once, depth first and
//! without recursion, and marks the target of every back edge (a compound
//! reached again while it is still being walked): every cycle of a directed
//! graph holds a back edge of any depth-first walk, so cutting the term at
//! those compounds leaves it finite. [`Factored`] is a [`Store`] view in
//! which each marked compound, met as an argument or a tail, reads as a
//! variable named `S_k`; the writer then writes the template and one
//! `S_k=Definition` a cycle point, each finite, through that view. A term
//! without cycles costs one walk and is written as before.

use super::{Cell, Store};
use num_bigint::BigInt;
use rustc_hash::FxHashMap;

/// Addresses above this are the view's own: the variables `S_k`.
const FAKE_VAR: u32 = 0xF000_0000;
/// The copy of one compound (a definition's root, which must not read as
/// its own variable) lives at these addresses.
const VIRTUAL: u32 = 0xC000_0000;

/// A compound cell as a map key (`Cmp` and `Lst` addresses never collide:
/// a `Cmp` points at a functor cell, a `Lst` at an element).
fn key(c: Cell) -> Option<u64> {
    match c {
        Cell::Cmp(a) => Some(a as u64),
        Cell::Lst(a) => Some(a as u64 | 1 << 32),
        _ => None,
    }
}

/// The compounds of `t` that cut every cycle, in the order a left-to-right
/// walk first reaches them again (empty for an acyclic term).
pub fn cycle_points<S: Store>(s: &S, t: Cell) -> Vec<Cell> {
    let t = s.deref(t);
    if key(t).is_none() {
        return Vec::new();
    }
    // A plain walk that ends within a budget of compounds proves the term
    // finite without the map of the exact walk (most terms written are
    // small; a 1,000,000-element list is within it).
    if finite_within(s, t, PLAIN_WALK) {
        return Vec::new();
    }
    back_edge_targets(s, t)
}

/// [`cycle_points`] without the plain walk first.
fn back_edge_targets<S: Store>(s: &S, t: Cell) -> Vec<Cell> {
    // 1: on the walk's path; 2: walked.
    let mut state: FxHashMap<u64, u8> = FxHashMap::default();
    let mut points = Vec::new();
    // (cell, exit): exit entries mark the end of a compound's walk.
    let mut stack = vec![(t, false)];
    while let Some((c, exit)) = stack.pop() {
        let Some(k) = key(c) else { continue };
        if exit {
            state.insert(k, 2);
            continue;
        }
        match state.get(&k) {
            Some(1) => {
                if !points.contains(&c) {
                    points.push(c);
                }
                continue;
            }
            Some(_) => continue,
            None => {}
        }
        state.insert(k, 1);
        stack.push((c, true));
        if let Some((_, n, first)) = s.functor_of(c) {
            for i in (0..n).rev() {
                let a = s.deref(s.cell(first + i));
                if key(a).is_some() {
                    stack.push((a, false));
                }
            }
        }
    }
    points
}

/// How many compounds the plain walk of [`finite_within`] may visit
/// before the exact walk decides (a heavily shared DAG, or a cycle).
pub const PLAIN_WALK: usize = 1 << 20;

/// Does a walk of `t` (shared subterms walked again) end within `budget`
/// compounds without meeting a compound twice in the way Brent's cycle
/// finder looks (the compound of the last power-of-two step met again)? A
/// cyclic term never ends, and meets its mark within a few times the
/// cycle's length: a small cyclic term is handed to the exact search at
/// once rather than after the whole budget. A tree never meets its mark;
/// a term with shared subterms may, and then the exact search decides.
fn finite_within<S: Store>(s: &S, t: Cell, mut budget: usize) -> bool {
    let mut stack = vec![t];
    let mut steps = 0usize;
    let mut mark: Option<Cell> = None;
    while let Some(c) = stack.pop() {
        let Some((_, n, first)) = s.functor_of(c) else {
            continue;
        };
        if budget == 0 || mark == Some(c) {
            return false;
        }
        budget -= 1;
        steps += 1;
        if steps.is_power_of_two() {
            mark = Some(c);
        }
        for i in 0..n {
            let a = s.deref(s.cell(first + i));
            if key(a).is_some() {
                stack.push(a);
            }
        }
    }
    true
}

/// The variable that stands for the `i`th cycle point in a [`Factored`]
/// view.
pub fn cycle_var(i: usize) -> Cell {
    Cell::Ref(FAKE_VAR + i as u32)
}

/// The term seen with its cycle points as variables `S_1`, `S_2`, ...
pub struct Factored<'s, S: Store> {
    base: &'s S,
    cuts: FxHashMap<u64, u32>,
    /// The compound whose copy sits at [`VIRTUAL`], if any.
    root: Option<Cell>,
}

impl<'s, S: Store> Factored<'s, S> {
    /// The view of `base` cut at `points` (as [`cycle_points`] gives them).
    pub fn new(base: &'s S, points: &[Cell]) -> Self {
        let cuts = points
            .iter()
            .enumerate()
            .filter_map(|(i, &c)| key(c).map(|k| (k, i as u32)))
            .collect();
        Factored {
            base,
            cuts,
            root: None,
        }
    }

    /// A cell that reads as the cycle point `c` itself (its definition),
    /// not as its variable: a copy of its functor at [`VIRTUAL`].
    pub fn definition(&mut self, c: Cell) -> Cell {
        self.root = Some(c);
        match c {
            Cell::Lst(_) => Cell::Lst(VIRTUAL),
            _ => Cell::Cmp(VIRTUAL),
        }
    }
}

impl<S: Store> Store for Factored<'_, S> {
    fn cell(&self, addr: u32) -> Cell {
        if addr >= FAKE_VAR {
            return Cell::Ref(addr);
        }
        if addr >= VIRTUAL {
            if let Some(Cell::Cmp(a) | Cell::Lst(a)) = self.root {
                return self.base.cell(a + (addr - VIRTUAL));
            }
        }
        self.base.cell(addr)
    }

    fn deref(&self, c: Cell) -> Cell {
        if let Cell::Ref(a) = c {
            if a >= FAKE_VAR {
                return c;
            }
        }
        let d = self.base.deref(c);
        match key(d).and_then(|k| self.cuts.get(&k)) {
            Some(&i) => cycle_var(i as usize),
            None => d,
        }
    }

    fn big(&self, i: u32) -> &BigInt {
        self.base.big(i)
    }

    fn string(&self, i: u32) -> &str {
        self.base.string(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::heap::Heap;
    use crate::term::Atom;

    /// Bind the unbound variable `v` to `t`.
    fn bind(h: &mut Heap, v: Cell, t: Cell) {
        if let Cell::Ref(a) = v {
            h.cells[a as usize] = t;
        }
    }

    #[test]
    fn acyclic_terms_have_no_cycle_points() {
        let mut h = Heap::default();
        // A shared subterm reached twice is not a cycle.
        let s = h.compound(Atom::new("s"), &[Cell::Int(1)]);
        let t = h.compound(Atom::new("f"), &[s, s, s]);
        assert!(cycle_points(&h, t).is_empty());
        let l = h.list(&[s, t, Cell::Int(2)]);
        assert!(cycle_points(&h, l).is_empty());
        assert!(cycle_points(&h, Cell::Int(3)).is_empty());
    }

    #[test]
    fn every_cycle_is_cut_and_the_view_is_finite() {
        let mut h = Heap::default();
        // X = f(Y, X), Y = g(Y): two cycles.
        let x = h.new_var();
        let y = h.new_var();
        let fx = h.compound(Atom::new("f"), &[y, x]);
        let gy = h.compound(Atom::new("g"), &[y]);
        bind(&mut h, x, fx);
        bind(&mut h, y, gy);
        let points = cycle_points(&h, x);
        assert_eq!(points.len(), 2);
        // Walking the view ends: count its compounds (at most one visit
        // each, since the cuts leave a tree over finitely many cells).
        let view = Factored::new(&h, &points);
        let mut stack = vec![view.deref(x)];
        let mut seen = 0;
        while let Some(c) = stack.pop() {
            seen += 1;
            assert!(seen < 100, "the view has a cycle");
            if let Some((_, n, first)) = view.functor_of(view.deref(c)) {
                for i in 0..n {
                    stack.push(view.deref(view.cell(first + i)));
                }
            }
        }
        // Left to right: g(Y) is met again first (inside f's first
        // argument), then the root, which reads as the second variable.
        assert_eq!(points, vec![gy, fx]);
        assert_eq!(view.deref(x), cycle_var(1));
    }

    #[test]
    fn the_plain_walk_hands_a_small_cycle_on_at_once() {
        let mut h = Heap::default();
        // X = f(X): the walk meets its mark on its second step (it went
        // round 2^20 times before the exact search, about 30 ms).
        let x = h.new_var();
        let fx = h.compound(Atom::new("f"), &[x]);
        bind(&mut h, x, fx);
        assert!(!finite_within(&h, fx, 4));
        assert_eq!(cycle_points(&h, fx), vec![fx]);
        // A tree of 1,000 compounds is walked to its end: no false alarm.
        let mut t = Cell::Int(0);
        for i in 0..1000 {
            t = h.compound(Atom::new("g"), &[Cell::Int(i), t]);
        }
        assert!(finite_within(&h, t, 1000));
        assert!(!finite_within(&h, t, 999));
        // A shared subterm may meet the mark; the exact search decides.
        let s = h.compound(Atom::new("s"), &[Cell::Int(1)]);
        let shared = h.compound(Atom::new("f"), &[s, s, s, s]);
        assert!(cycle_points(&h, shared).is_empty());
    }

    #[test]
    fn a_long_cyclic_list_needs_one_cut() {
        let mut h = Heap::default();
        let items: Vec<Cell> = (0..100_000).map(Cell::Int).collect();
        let tail = h.new_var();
        let mut l = tail;
        for &i in items.iter().rev() {
            let a = h.push(i);
            h.push(l);
            l = Cell::Lst(a);
        }
        bind(&mut h, tail, l);
        assert_eq!(cycle_points(&h, l), vec![l]);
        // The exact walk alone finds no cycle in an acyclic long list.
        let acyclic = h.list(&items);
        assert!(back_edge_targets(&h, acyclic).is_empty());
    }
}
