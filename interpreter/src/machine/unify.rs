//! Unification and the standard order of terms, iteratively.
//!
//! Both walk pairs of subterms with an explicit stack, so that unifying two
//! 1,000,000-element lists uses heap memory, not the Rust stack. Unification
//! does no occurs check (ISO's `occurs_check=false`). Cyclic terms that such
//! unification can create do not make it loop: past a budget of visited
//! compound pairs it remembers the pairs it has seen and treats a pair seen
//! before as unified (co-inductive unification, as SWI-Prolog does).

use super::compile::{Clause, HeadOp, Sub};
use super::{is_unset, Machine};
use crate::term::{Cell, Store};
use num_bigint::BigInt;
use rustc_hash::FxHashSet;
use std::cmp::Ordering;

/// Compound pairs visited before cycle detection switches on.
const CYCLE_BUDGET: usize = 1 << 20;

impl Machine {
    /// Unify two heap terms, binding (and trailing) variables.
    pub fn unify(&mut self, a: Cell, b: Cell) -> bool {
        // Fast path: a variable or two atomic cells need no stack.
        let a = self.heap.deref(a);
        let b = self.heap.deref(b);
        if let Some(r) = self.unify_leaf_derefed(a, b) {
            return r;
        }
        // Two structures whose arguments are all variables or small
        // constants (`zebra`'s houses, most heads' records) need no stack
        // either: the first argument that does goes to the general walk
        // with the rest.
        if let (Cell::Cmp(x), Cell::Cmp(y)) = (a, b) {
            if x == y {
                return true;
            }
            let fx = self.heap.cells[x as usize];
            if fx != self.heap.cells[y as usize] {
                return false;
            }
            let n = match fx {
                Cell::Fun(_, n) => n,
                _ => 0,
            };
            for k in 1..=n {
                let p = self.heap.cells[(x + k) as usize];
                let q = self.heap.cells[(y + k) as usize];
                match self.unify_leaf(p, q) {
                    Some(true) => {}
                    Some(false) => return false,
                    None => return self.unify_args(x, y, k, n),
                }
            }
            return true;
        }
        self.unify_general(a, b)
    }

    /// Arguments `k..=n` of the structures at `x` and `y`, by the general
    /// walk.
    #[inline(never)]
    fn unify_args(&mut self, x: u32, y: u32, k: u32, n: u32) -> bool {
        let mut stack = std::mem::take(&mut self.ustack);
        stack.clear();
        for j in (k + 1..=n).rev() {
            stack.push((
                self.heap.cells[(x + j) as usize],
                self.heap.cells[(y + j) as usize],
            ));
        }
        let (p, q) = (
            self.heap.cells[(x + k) as usize],
            self.heap.cells[(y + k) as usize],
        );
        let r = self.unify_slow(&mut stack, p, q);
        self.ustack = stack;
        r
    }

    /// Any two terms, by the general walk.
    #[inline(never)]
    fn unify_general(&mut self, a: Cell, b: Cell) -> bool {
        let mut stack = std::mem::take(&mut self.ustack);
        stack.clear();
        let r = self.unify_slow(&mut stack, a, b);
        self.ustack = stack;
        r
    }

    fn unify_slow(&mut self, stack: &mut Vec<(Cell, Cell)>, a: Cell, b: Cell) -> bool {
        let mut seen: Option<FxHashSet<(u32, u32)>> = None;
        let mut visited = (0usize, (u32::MAX, u32::MAX));
        stack.push((a, b));
        while let Some((a, b)) = stack.pop() {
            let a = self.heap.deref(a);
            let b = self.heap.deref(b);
            match (a, b) {
                (Cell::Ref(x), Cell::Ref(y)) => {
                    if x != y {
                        // Bind the younger to the older so that truncating
                        // the heap on backtracking never leaves a dangling
                        // reference.
                        if x < y {
                            self.bind(y, a)
                        } else {
                            self.bind(x, b)
                        }
                    }
                }
                (Cell::Ref(x), _) => self.bind(x, b),
                (_, Cell::Ref(y)) => self.bind(y, a),
                (Cell::Lst(x), Cell::Lst(y)) => {
                    if x != y {
                        if !self.cycle_check(&mut seen, &mut visited, x, y) {
                            continue;
                        }
                        stack.push((
                            self.heap.cells[x as usize + 1],
                            self.heap.cells[y as usize + 1],
                        ));
                        let (p, q) = (self.heap.cells[x as usize], self.heap.cells[y as usize]);
                        match self.unify_leaf(p, q) {
                            Some(true) => {}
                            Some(false) => return false,
                            None => stack.push((p, q)),
                        }
                    }
                }
                (Cell::Cmp(x), Cell::Cmp(y)) => {
                    if x != y {
                        let fx = self.heap.cells[x as usize];
                        if fx != self.heap.cells[y as usize] {
                            return false;
                        }
                        if !self.cycle_check(&mut seen, &mut visited, x, y) {
                            continue;
                        }
                        let n = match fx {
                            Cell::Fun(_, n) => n,
                            _ => 0,
                        };
                        for k in (1..=n).rev() {
                            let p = self.heap.cells[(x + k) as usize];
                            let q = self.heap.cells[(y + k) as usize];
                            // Arguments that are variables or small
                            // constants (most of `zebra`'s houses) are
                            // settled here instead of through the stack.
                            match self.unify_leaf(p, q) {
                                Some(true) => {}
                                Some(false) => return false,
                                None => stack.push((p, q)),
                            }
                        }
                    }
                }
                (Cell::Big(x), Cell::Big(y)) => {
                    if self.heap.big_arc(x) != self.heap.big_arc(y) {
                        return false;
                    }
                }
                (Cell::Str(x), Cell::Str(y)) => {
                    if self.heap.str_arc(x) != self.heap.str_arc(y) {
                        return false;
                    }
                }
                (Cell::Flt(x), Cell::Flt(y)) => {
                    if x.to_bits() != y.to_bits() && x != y {
                        return false;
                    }
                }
                (x, y) => {
                    if x != y {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Unify two cells when that needs no stack: a variable on either side,
    /// or two atoms or small integers. `None` for anything else.
    #[inline(always)]
    fn unify_leaf(&mut self, p: Cell, q: Cell) -> Option<bool> {
        let p = self.heap.deref(p);
        let q = self.heap.deref(q);
        self.unify_leaf_derefed(p, q)
    }

    /// [`Machine::unify_leaf`] of two dereferenced cells.
    #[inline(always)]
    fn unify_leaf_derefed(&mut self, p: Cell, q: Cell) -> Option<bool> {
        match (p, q) {
            (Cell::Ref(x), Cell::Ref(y)) => {
                if x < y {
                    self.bind(y, p)
                } else if y < x {
                    self.bind(x, q)
                }
                Some(true)
            }
            (Cell::Ref(x), _) => {
                self.bind(x, q);
                Some(true)
            }
            (_, Cell::Ref(y)) => {
                self.bind(y, p);
                Some(true)
            }
            (Cell::Atom(a), Cell::Atom(b)) => Some(a == b),
            (Cell::Int(a), Cell::Int(b)) => Some(a == b),
            (Cell::Atom(_) | Cell::Int(_), Cell::Atom(_) | Cell::Int(_)) => Some(false),
            _ => None,
        }
    }

    /// `false` when the pair was seen before (already being unified).
    /// Should the compound pair `(x, y)` be unified, or was it met before
    /// (co-inductively unified already)? Pairs are remembered past a budget,
    /// or at once when the pair of Brent's mark comes round again (the
    /// pair met at the last power-of-two step): two small cyclic terms
    /// (`X = X-X` against itself) go round their cycle a few times, not
    /// 2^20 times, which made each such call take 50 ms (found by the
    /// `run_program` fuzz target).
    fn cycle_check(
        &self,
        seen: &mut Option<FxHashSet<(u32, u32)>>,
        visited: &mut (usize, (u32, u32)),
        x: u32,
        y: u32,
    ) -> bool {
        let (count, mark) = visited;
        *count += 1;
        if seen.is_none() {
            if *mark == (x, y) {
                *seen = Some(FxHashSet::default());
            } else {
                if count.is_power_of_two() {
                    *mark = (x, y);
                }
                if *count < CYCLE_BUDGET {
                    return true;
                }
            }
        }
        seen.get_or_insert_with(FxHashSet::default).insert((x, y))
    }

    /// Slot `n` of the clause being entered. The compiler numbers a
    /// clause's slots below its `nvars`, and `enter_clause` makes the slots
    /// at least that long before the head runs: the bounds are checked
    /// once there, not at every access.
    #[inline(always)]
    pub(crate) fn slot(&self, n: u32) -> Cell {
        debug_assert!((n as usize) < self.slots.len());
        // SAFETY: see above.
        unsafe { *self.slots.get_unchecked(n as usize) }
    }

    /// Set slot `n` (see [`Machine::slot`]).
    #[inline(always)]
    pub(crate) fn set_slot(&mut self, n: u32, v: Cell) {
        debug_assert!((n as usize) < self.slots.len());
        // SAFETY: see `slot`.
        unsafe { *self.slots.get_unchecked_mut(n as usize) = v }
    }

    /// Argument register `a` of the clause being entered: `a` is below the
    /// head's arity, and `enter_clause` checks once that the registers hold
    /// that many.
    #[inline(always)]
    pub(crate) fn reg(&self, a: u32) -> Cell {
        debug_assert!((a as usize) < self.areg.len());
        // SAFETY: see above.
        unsafe { *self.areg.get_unchecked(a as usize) }
    }

    /// Run the compiled head of `cl` against the argument registers (see
    /// [`HeadOp`]); the slots from `cl.reset_from` on are unset. The caller
    /// has made the slots `cl.nvars` long and checked that the registers
    /// hold `cl.arity` cells.
    #[inline(always)]
    pub(crate) fn run_head(&mut self, cl: &Clause) -> bool {
        for op in cl.head_ops.iter() {
            let ok = match *op {
                HeadOp::First(a, n) => {
                    self.set_slot(n, self.reg(a));
                    true
                }
                HeadOp::Val(a, n) => {
                    let (s, h) = (self.slot(n), self.reg(a));
                    self.unify(s, h)
                }
                HeadOp::Const(a, c) => {
                    let h = self.heap.deref(self.reg(a));
                    match h {
                        Cell::Ref(x) => {
                            self.bind(x, c);
                            true
                        }
                        _ => h == c,
                    }
                }
                HeadOp::List(a, s0, s1) => {
                    let h = self.heap.deref(self.reg(a));
                    match h {
                        Cell::Lst(j) => self.sub_read(cl, s0, j) && self.sub_read(cl, s1, j + 1),
                        Cell::Ref(x) => {
                            let d = self.heap.len() as u32;
                            self.heap.cells.push(Cell::Ref(d));
                            self.heap.cells.push(Cell::Ref(d + 1));
                            self.sub_write(cl, s0, d);
                            self.sub_write(cl, s1, d + 1);
                            self.bind(x, Cell::Lst(d));
                            true
                        }
                        _ => false,
                    }
                }
                HeadOp::Struct(a, f, at) => {
                    let n = match f {
                        Cell::Fun(_, n) => n,
                        _ => 0,
                    };
                    let h = self.heap.deref(self.reg(a));
                    match h {
                        Cell::Cmp(j) => {
                            if self.heap.cells[j as usize] != f {
                                return false;
                            }
                            for k in 0..n {
                                let s = cl.subs[(at + k) as usize];
                                if !self.sub_read(cl, s, j + 1 + k) {
                                    return false;
                                }
                            }
                            true
                        }
                        Cell::Ref(x) => {
                            let d = self.heap.len() as u32;
                            self.heap.cells.push(f);
                            for k in 1..=n {
                                self.heap.cells.push(Cell::Ref(d + k));
                            }
                            for k in 0..n {
                                let s = cl.subs[(at + k) as usize];
                                self.sub_write(cl, s, d + 1 + k);
                            }
                            self.bind(x, Cell::Cmp(d));
                            true
                        }
                        _ => false,
                    }
                }
                HeadOp::Tmpl(a, t) => {
                    let h = self.reg(a);
                    self.unify_head_general(cl, t, h)
                }
            };
            if !ok {
                return false;
            }
        }
        true
    }

    /// A subterm of a compiled head against the heap cell at `addr` (read
    /// mode).
    #[inline(always)]
    fn sub_read(&mut self, cl: &Clause, s: Sub, addr: u32) -> bool {
        match s {
            Sub::First(n) => {
                self.set_slot(n, self.heap.cells[addr as usize]);
                true
            }
            Sub::Val(n) => {
                let v = self.slot(n);
                self.unify(v, Cell::Ref(addr))
            }
            Sub::Const(c) => {
                let h = self.heap.deref(self.heap.cells[addr as usize]);
                match h {
                    Cell::Ref(x) => {
                        self.bind(x, c);
                        true
                    }
                    _ => h == c,
                }
            }
            Sub::Tmpl(t) => self.unify_head_general(cl, t, Cell::Ref(addr)),
        }
    }

    /// A subterm of a compiled head built into the new cell at `addr`,
    /// which holds an unbound variable (write mode).
    #[inline(always)]
    fn sub_write(&mut self, cl: &Clause, s: Sub, addr: u32) {
        let v = match s {
            Sub::First(n) => {
                self.set_slot(n, Cell::Ref(addr));
                return;
            }
            Sub::Val(n) => self.slot(n),
            Sub::Const(c) => c,
            Sub::Tmpl(t) => self.build(cl, t),
        };
        self.heap.cells[addr as usize] = v;
    }

    /// Unify template cell `t` of clause `cl` (head position, variables in
    /// the slots) with heap cell `h`, over an explicit stack: the general
    /// case of [`Machine::run_head`].
    fn unify_head_general(&mut self, cl: &Clause, t: Cell, h: Cell) -> bool {
        let mut stack = std::mem::take(&mut self.hstack);
        stack.clear();
        stack.push((t, h));
        let r = self.unify_head_slow(cl, &mut stack);
        self.hstack = stack;
        r
    }

    fn unify_head_slow(&mut self, cl: &Clause, stack: &mut Vec<(Cell, Cell)>) -> bool {
        while let Some((t, h)) = stack.pop() {
            match t {
                Cell::Ref(n) => {
                    let s = self.slots[n as usize];
                    if is_unset(s) {
                        self.slots[n as usize] = h;
                    } else if !self.unify(s, h) {
                        return false;
                    }
                }
                _ => {
                    let h = self.heap.deref(h);
                    if let Cell::Ref(a) = h {
                        // An unbound heap cell takes the template's term:
                        // built when it needs the clause's cells or side
                        // tables, the constant itself otherwise.
                        let s = match t {
                            Cell::Cmp(_) | Cell::Lst(_) | Cell::Big(_) | Cell::Str(_) => {
                                self.build(cl, t)
                            }
                            _ => t,
                        };
                        self.bind(a, s);
                        continue;
                    }
                    match (t, h) {
                        (Cell::Cmp(i), Cell::Cmp(j)) => {
                            let f = cl.cells[i as usize];
                            if self.heap.cells[j as usize] != f {
                                return false;
                            }
                            let n = match f {
                                Cell::Fun(_, n) => n,
                                _ => 0,
                            };
                            for k in (1..=n).rev() {
                                stack.push((cl.cells[(i + k) as usize], Cell::Ref(j + k)));
                            }
                        }
                        (Cell::Lst(i), Cell::Lst(j)) => {
                            stack.push((cl.cells[i as usize + 1], Cell::Ref(j + 1)));
                            stack.push((cl.cells[i as usize], Cell::Ref(j)));
                        }
                        (Cell::Big(i), Cell::Big(j)) => {
                            if *cl.bigs[i as usize] != **self.heap.big_arc(j) {
                                return false;
                            }
                        }
                        (Cell::Str(i), Cell::Str(j)) => {
                            if *cl.strs[i as usize] != **self.heap.str_arc(j) {
                                return false;
                            }
                        }
                        (Cell::Cmp(_) | Cell::Lst(_) | Cell::Big(_) | Cell::Str(_), _) => {
                            return false
                        }
                        // Floats match by bits (a NaN itself) or by value,
                        // as `unify` compares them.
                        (Cell::Flt(y), Cell::Flt(x)) => {
                            if x.to_bits() != y.to_bits() && x != y {
                                return false;
                            }
                        }
                        _ => {
                            if h != t {
                                return false;
                            }
                        }
                    }
                }
            }
        }
        true
    }
}

/// Rank of a term's type in the standard order (ISO 7.2): variables, then
/// numbers, strings, atoms, compounds. SWI-Prolog 9 puts strings before
/// atoms (`compare(O, "b", a)` gives `<`), whatever its manual says.
fn type_rank(c: Cell) -> u8 {
    match c {
        Cell::Ref(_) => 0,
        Cell::Int(_) | Cell::Flt(_) | Cell::Big(_) => 1,
        Cell::Str(_) => 2,
        Cell::Atom(_) => 3,
        _ => 5,
    }
}

/// The value of an integer cell (small or big) of `s`, for the comparisons
/// that meet a float or a big integer; `None` for any other cell.
pub fn integer_value<S: Store>(s: &S, c: Cell) -> Option<BigInt> {
    match c {
        Cell::Int(i) => Some(BigInt::from(i)),
        Cell::Big(i) => Some(s.big(i).clone()),
        _ => None,
    }
}

/// Compare two numbers by value; equal int and float order the float first
/// (SWI-Prolog's standard order).
pub fn compare_numbers<S: Store>(s: &S, a: Cell, b: Cell) -> Ordering {
    use num_traits::ToPrimitive;
    let big = |c: Cell| integer_value(s, c);
    match (a, b) {
        (Cell::Int(x), Cell::Int(y)) => x.cmp(&y),
        (Cell::Flt(x), Cell::Flt(y)) => match x.partial_cmp(&y) {
            // -0.0 before 0.0, as SWI-Prolog orders them.
            Some(Ordering::Equal) => x.is_sign_positive().cmp(&y.is_sign_positive()),
            Some(o) => o,
            // NaN sorts before everything, consistently.
            None => x.is_nan().cmp(&y.is_nan()).reverse(),
        },
        (Cell::Flt(x), _) => {
            let y = big(b).unwrap_or_default();
            match cmp_float_int(x, &y) {
                Ordering::Equal => Ordering::Less,
                o => o,
            }
        }
        (_, Cell::Flt(y)) => {
            let x = big(a).unwrap_or_default();
            match cmp_float_int(y, &x).reverse() {
                Ordering::Equal => Ordering::Greater,
                o => o,
            }
        }
        _ => {
            let (x, y) = (big(a).unwrap_or_default(), big(b).unwrap_or_default());
            let _ = x.to_i64();
            x.cmp(&y)
        }
    }
}

/// Exact comparison of a float with an integer.
pub fn cmp_float_int(f: f64, i: &BigInt) -> Ordering {
    use num_traits::FromPrimitive;
    if f.is_nan() {
        return Ordering::Less;
    }
    if f.is_infinite() {
        return if f > 0.0 {
            Ordering::Greater
        } else {
            Ordering::Less
        };
    }
    let fl = f.floor();
    let fb = BigInt::from_f64(fl).unwrap_or_default();
    match fb.cmp(i) {
        Ordering::Equal => {
            if f > fl {
                Ordering::Greater
            } else {
                Ordering::Equal
            }
        }
        o => o,
    }
}

/// Compare two terms of a store in the standard order of terms.
pub fn compare<S: Store>(s: &S, a: Cell, b: Cell) -> Ordering {
    // The pair at hand is `next`; the stack (which allocates only when a
    // compound has more than one argument to come back to) holds the rest,
    // so that comparing two atomic terms, as sorting mostly does, costs no
    // allocation.
    let mut next = Some((a, b));
    let mut stack: Vec<(Cell, Cell)> = Vec::new();
    let mut visited = 0usize;
    let mut seen: FxHashSet<(u32, u32)> = FxHashSet::default();
    while let Some((a, b)) = next.take().or_else(|| stack.pop()) {
        let a = s.deref(a);
        let b = s.deref(b);
        let (ra, rb) = (type_rank(a), type_rank(b));
        if ra != rb {
            return ra.cmp(&rb);
        }
        let o = match (a, b) {
            (Cell::Ref(x), Cell::Ref(y)) => x.cmp(&y),
            (Cell::Atom(x), Cell::Atom(y)) => {
                if x == y {
                    Ordering::Equal
                } else {
                    x.name().cmp(y.name())
                }
            }
            (Cell::Str(x), Cell::Str(y)) => s.string(x).cmp(s.string(y)),
            (x, y) if ra == 1 => compare_numbers(s, x, y),
            _ => {
                let (fa, na, aa) = match s.functor_of(a) {
                    Some(t) => t,
                    None => return Ordering::Equal,
                };
                let (fb, nb, ab) = match s.functor_of(b) {
                    Some(t) => t,
                    None => return Ordering::Equal,
                };
                if aa == ab && na == nb && fa == fb {
                    continue;
                }
                let o = na.cmp(&nb).then_with(|| {
                    if fa == fb {
                        Ordering::Equal
                    } else {
                        fa.name().cmp(fb.name())
                    }
                });
                if o == Ordering::Equal {
                    visited += 1;
                    if visited > CYCLE_BUDGET && !seen.insert((aa, ab)) {
                        continue;
                    }
                    for k in (1..na).rev() {
                        stack.push((s.cell(aa + k), s.cell(ab + k)));
                    }
                    if na > 0 {
                        next = Some((s.cell(aa), s.cell(ab)));
                    }
                }
                o
            }
        };
        if o != Ordering::Equal {
            return o;
        }
    }
    Ordering::Equal
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::database::Database;
    use std::sync::Arc;

    /// Going round a small cycle of compound pairs, the check answers
    /// "met before" within a few rounds (Brent's mark), not after the
    /// 2^20-pair budget.
    #[test]
    fn a_small_cycle_of_pairs_is_remembered_within_a_few_rounds() {
        let m = Machine::new(Arc::new(Database::new()));
        let mut seen = None;
        let mut visited = (0usize, (u32::MAX, u32::MAX));
        let cycle = [(10, 20), (11, 21), (12, 22)];
        let mut steps = 0;
        while cycle
            .iter()
            .all(|&(x, y)| m.cycle_check(&mut seen, &mut visited, x, y))
        {
            steps += 1;
            assert!(steps < 16, "still not remembered after {steps} rounds");
        }
        // Pairs never met before are still unified.
        assert!(m.cycle_check(&mut seen, &mut visited, 30, 40));
    }
}
