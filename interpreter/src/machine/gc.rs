//! The garbage collector: sliding mark-compact of the heap.
//!
//! Marking starts from every root the machine has (frame variables, saved
//! choicepoint arguments, argument registers, trailed variables, global
//! variables) and walks live terms with an explicit stack. Compaction slides
//! live cells down **in order** (LISP2 with a rank table instead of
//! forwarding pointers: a cell's new address is the number of live cells
//! below it, read off a per-word popcount prefix). Keeping the order is what
//! makes it safe with choicepoints: a choicepoint's saved heap top maps to the
//! number of live cells below it, and "older than the choicepoint" stays
//! "below the saved top", so backtracking and conditional trailing keep
//! working unchanged. Big integers and strings in the side tables are
//! compacted too.

use super::{Machine, TrailEntry};
use crate::term::Cell;

struct Marks {
    bits: Vec<u64>,
    ranks: Vec<u32>,
}

impl Marks {
    fn new(n: usize) -> Marks {
        Marks {
            bits: vec![0; n.div_ceil(64) + 1],
            ranks: Vec::new(),
        }
    }
    #[inline]
    fn test_set(&mut self, a: u32) -> bool {
        let (w, b) = ((a >> 6) as usize, a & 63);
        let was = self.bits[w] & (1 << b) != 0;
        self.bits[w] |= 1 << b;
        was
    }
    fn compute_ranks(&mut self) {
        let mut acc = 0u32;
        self.ranks = Vec::with_capacity(self.bits.len());
        for w in &self.bits {
            self.ranks.push(acc);
            acc += w.count_ones();
        }
    }
    /// The marked addresses in increasing order, a word of the bitmap at a
    /// time: a run of 64 dead cells costs one test, so the passes over the
    /// heap cost its live cells and a 64th of its length, not its length
    /// (most of a heap is garbage when the collector runs).
    fn marked(&self) -> impl Iterator<Item = u32> + '_ {
        self.bits.iter().enumerate().flat_map(|(w, &word)| {
            let mut bits = word;
            std::iter::from_fn(move || {
                if bits == 0 {
                    return None;
                }
                let b = bits.trailing_zeros();
                bits &= bits - 1;
                Some(((w as u32) << 6) + b)
            })
        })
    }
    /// New address of old address `a` (also valid for `a == len`).
    #[inline]
    fn rank(&self, a: u32) -> u32 {
        let (w, b) = ((a >> 6) as usize, a & 63);
        let mask = if b == 0 { 0 } else { u64::MAX >> (64 - b) };
        self.ranks[w] + (self.bits[w] & mask).count_ones()
    }
}

impl Machine {
    /// Which frames a continuation can still reach: those of the current
    /// and the next continuation, of every choicepoint and of every saved
    /// query, and their parents. The others are dead (a frame stays in the
    /// vector until the next frame is allocated over it), and their
    /// variables are no roots: a body run without a frame (an inline
    /// prefix, a chain rule) allocates none, and so left the frame of a
    /// call that had returned holding a 100,000-element list it built.
    fn live_frames(&self) -> Vec<bool> {
        let mut live = vec![false; self.frames.len()];
        let mut work: Vec<u32> = vec![self.cont.frame, self.next.frame];
        for cp in &self.cps {
            work.push(cp.cont.frame);
            if let super::CpKind::Alt { frame, .. } = cp.kind {
                work.push(frame);
            }
        }
        for s in &self.saved {
            work.push(s.cont.frame);
            work.push(s.next.frame);
        }
        while let Some(f) = work.pop() {
            match live.get_mut(f as usize) {
                Some(l) if !*l => {
                    *l = true;
                    work.push(self.frames[f as usize].cont.frame);
                }
                _ => {}
            }
        }
        live
    }

    /// Collect garbage now.
    // Marking tests-and-sets a bit inside each arm; folding that into a
    // match guard (as clippy suggests) would hide the side effect.
    #[allow(clippy::collapsible_match)]
    pub fn gc(&mut self) {
        let len = self.heap.cells.len();
        if len == 0 {
            return;
        }
        let started = std::time::Instant::now();
        let mut marks = Marks::new(len);
        let mut stack: Vec<u32> = Vec::new();

        // Roots: cells outside the heap whose contents point into it, and
        // heap cells that must stay (frame variables, trailed variables).
        let mut root_cells: Vec<Cell> = Vec::new();
        let live = self.live_frames();
        for (fr, _) in self.frames.iter().zip(&live).filter(|(_, l)| **l) {
            // SAFETY: a frame's clause is kept alive (see `Keep`).
            let nvars = unsafe { (*fr.clause).nvars };
            for k in 0..nvars {
                let a = fr.vars + k;
                if (a as usize) < len && !marks.test_set(a) {
                    stack.push(a);
                }
            }
        }
        root_cells.extend_from_slice(&self.argstack);
        root_cells.extend_from_slice(&self.roots);
        root_cells.extend_from_slice(&self.areg);
        for s in &self.saved {
            root_cells.extend_from_slice(&s.areg);
        }
        root_cells.extend(self.bglobals.values().copied());
        for t in &self.trail {
            match t {
                TrailEntry::Bind(a) => {
                    if (*a as usize) < len && !marks.test_set(*a) {
                        stack.push(*a);
                    }
                }
                TrailEntry::Global(_, Some(c)) => root_cells.push(*c),
                TrailEntry::Assign(a, old) => {
                    if (*a as usize) < len && !marks.test_set(*a) {
                        stack.push(*a);
                    }
                    root_cells.push(*old);
                }
                _ => {}
            }
        }
        let heap = &self.heap.cells;
        // A cell is marked when first reached; only cells that point
        // somewhere (variables, lists, compounds) go on the stack, so an
        // atomic argument costs one bit and no push.
        let visit = |a: u32, marks: &mut Marks, stack: &mut Vec<u32>| {
            if !marks.test_set(a)
                && matches!(heap[a as usize], Cell::Ref(_) | Cell::Lst(_) | Cell::Cmp(_))
            {
                stack.push(a);
            }
        };
        let mark_content = |c: Cell, marks: &mut Marks, stack: &mut Vec<u32>| match c {
            Cell::Ref(b) => visit(b, marks, stack),
            Cell::Lst(b) => {
                visit(b, marks, stack);
                visit(b + 1, marks, stack);
            }
            Cell::Cmp(b) => {
                let n = match heap[b as usize] {
                    Cell::Fun(_, n) => n,
                    _ => 0,
                };
                // The header is atomic: mark it without a push.
                marks.test_set(b);
                for a in b + 1..=b + n {
                    visit(a, marks, stack);
                }
            }
            _ => {}
        };
        for &c in &root_cells {
            mark_content(c, &mut marks, &mut stack);
        }
        while let Some(a) = stack.pop() {
            let c = heap[a as usize];
            mark_content(c, &mut marks, &mut stack);
        }
        marks.compute_ranks();

        // Side tables: which big integers and strings are live.
        let (nb, ns) = self.heap.side_len();
        let mut big_live = vec![false; nb];
        let mut str_live = vec![false; ns];
        let note = |c: Cell, bl: &mut Vec<bool>, sl: &mut Vec<bool>| match c {
            Cell::Big(i) => bl[i as usize] = true,
            Cell::Str(i) => sl[i as usize] = true,
            _ => {}
        };
        if !big_live.is_empty() || !str_live.is_empty() {
            for a in marks.marked() {
                note(self.heap.cells[a as usize], &mut big_live, &mut str_live);
            }
        }
        for &c in &root_cells {
            note(c, &mut big_live, &mut str_live);
        }
        let remap = |live: &[bool]| -> Vec<u32> {
            let mut m = Vec::with_capacity(live.len());
            let mut n = 0u32;
            for &l in live {
                m.push(n);
                if l {
                    n += 1;
                }
            }
            m
        };
        let big_map = remap(&big_live);
        let str_map = remap(&str_live);
        let fwd = |c: Cell| -> Cell {
            match c {
                Cell::Ref(b) => Cell::Ref(marks.rank(b)),
                Cell::Cmp(b) => Cell::Cmp(marks.rank(b)),
                Cell::Lst(b) => Cell::Lst(marks.rank(b)),
                Cell::Big(i) => Cell::Big(big_map[i as usize]),
                Cell::Str(i) => Cell::Str(str_map[i as usize]),
                other => other,
            }
        };

        // Slide and update in one pass: new addresses depend on the marks
        // only, never on heap contents.
        let mut live = 0usize;
        for a in marks.marked() {
            let c = fwd(self.heap.cells[a as usize]);
            self.heap.cells[live] = c;
            live += 1;
        }
        self.heap.cells.truncate(live);
        self.heap.retain_side(&big_live, &str_live);

        for fr in self.frames.iter_mut() {
            fr.vars = marks.rank(fr.vars.min(len as u32));
        }
        for c in self.argstack.iter_mut() {
            *c = fwd(*c);
        }
        for c in self.roots.iter_mut() {
            *c = fwd(*c);
        }
        for c in self.areg.iter_mut() {
            *c = fwd(*c);
        }
        for s in self.saved.iter_mut() {
            for c in s.areg.iter_mut() {
                *c = fwd(*c);
            }
        }
        for v in self.bglobals.values_mut() {
            *v = fwd(*v);
        }
        for t in self.trail.iter_mut() {
            match t {
                TrailEntry::Bind(a) => *a = marks.rank(*a),
                TrailEntry::Global(_, Some(c)) => *c = fwd(*c),
                TrailEntry::Assign(a, old) => {
                    *a = marks.rank(*a);
                    *old = fwd(*old);
                }
                _ => {}
            }
        }
        for cp in self.cps.iter_mut() {
            cp.heap_top = marks.rank(cp.heap_top.min(len as u32));
        }
        self.update_hb();
        self.gc_count += 1;
        self.gc_reclaimed += (len - live) as u64;
        self.gc_left = live as u64;
        self.gc_time += started.elapsed();
    }
}
