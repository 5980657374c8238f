//! Tabling: the tables of one engine and the completion algorithm that fills
//! them (the solver side of `:- table`; the predicates are in
//! `library/tabling.rs`, the control in `prelude/tabling.pl`).
//!
//! The scheme is **linear tabling with local scheduling and incremental
//! consumption** (B-Prolog's and DRA's family, not SLG with suspension): a
//! call whose variant has no table becomes the *leader* of its evaluation and
//! runs its clauses to a fixpoint in rounds, as a failure-driven loop on the
//! ordinary solver stacks; a recursive call of a variant being evaluated is a
//! *consumer* that reads the answers found so far by index, so that it also
//! sees the answers added while it runs (the semi-naive effect: a
//! left-recursive closure finds every answer in one round). A round is
//! repeated only when some consumer ran out of answers of a table that
//! later grew in the same round (the *records* of a frame); then the
//! variants evaluated under the leader that depend on it (its strongly
//! connected component, found with Tarjan-style low links) are completed
//! together. Only then does the caller see the answers: a completed table
//! answers later calls without running a clause. This keeps continuations
//! on the machine's own stacks (no copying or freezing of frames, which the
//! WAM-style frame reuse of `mod.rs` would make hard) and needs no Rust
//! recursion: an evaluation inside an evaluation is just deeper Prolog.
//!
//! Answers and call variants live in a [`TermSet`]: one arena of cells per
//! set, entries hashed over an owned canonical form (variables numbered by
//! first occurrence), so that the variant check of a new answer is one hash
//! probe, never a scan, and an answer costs its cells plus three words.
//!
//! Tables belong to one engine (`Machine::ext`), so engines in threads
//! (`project_all`, `par/1`) never share a table; the declarations (which
//! predicates are tabled, which dynamic predicates are incremental) belong
//! to the shared program ([`Decls`] in the `Database`).

use super::database::Predicate;
use super::error::{PResult, PrologError};
use super::heap::Heap;
use crate::term::{Atom, Cell, FlatTerm, Store};
use num_bigint::BigInt;
use rustc_hash::{FxHashMap, FxHashSet, FxHasher};
use std::hash::Hasher;
use std::sync::Arc;

/// No entry (end of a hash chain, a removed variant).
const NONE: u32 = u32::MAX;

/// Cells one canonical form may have before the flattening gives up: a
/// cyclic term (possible without the occurs check) would grow forever.
const MAX_CELLS: usize = 1 << 26;

/// A set of tuples of terms in canonical form, stored in one arena.
///
/// Entry `i` occupies `cells[starts[i]..starts[i + 1]]` (the last one up to
/// the end): first its `width` roots, then the blocks of its compounds, with
/// compound addresses relative to the entry's start and variables numbered
/// `Ref(0)`, `Ref(1)`, ... in order of first occurrence. Big integers and
/// strings are interned per set, so equal values have equal cells and the
/// variant check is a comparison of cells.
#[derive(Default)]
pub struct TermSet {
    cells: Vec<Cell>,
    starts: Vec<u32>,
    /// Number of variables of each entry.
    nvars: Vec<u32>,
    /// Hash of the canonical form to the newest entry with that hash.
    index: FxHashMap<u64, u32>,
    /// The next older entry with the same hash.
    chain: Vec<u32>,
    bigs: Vec<Arc<BigInt>>,
    big_ids: FxHashMap<Arc<BigInt>, u32>,
    strs: Vec<Arc<str>>,
    str_ids: FxHashMap<Arc<str>, u32>,
    /// The canonical form being built (see [`TermSet::flatten`]).
    scratch: Vec<Cell>,
    scratch_vars: u32,
    /// Heap cells of the variables met by the last flattening, in number
    /// order.
    pub vars: Vec<Cell>,
    work: Vec<(u32, Cell)>,
}

/// The hashing key of a cell: its kind and payload.
#[inline]
fn cell_key(c: Cell) -> (u8, u64) {
    match c {
        Cell::Ref(n) => (0, n as u64),
        Cell::Atom(a) => (1, a.0 as u64),
        Cell::Int(i) => (2, i as u64),
        Cell::Flt(f) => (3, f.to_bits()),
        Cell::Big(i) => (4, i as u64),
        Cell::Str(i) => (5, i as u64),
        Cell::Cmp(a) => (6, a as u64),
        Cell::Fun(f, n) => (7, ((f.0 as u64) << 32) | n as u64),
        Cell::Lst(a) => (8, a as u64),
    }
}

fn hash_cells(cs: &[Cell]) -> u64 {
    let mut h = FxHasher::default();
    for &c in cs {
        let (k, v) = cell_key(c);
        h.write_u8(k);
        h.write_u64(v);
    }
    h.finish()
}

fn same_cells(a: &[Cell], b: &[Cell]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(&x, &y)| cell_key(x) == cell_key(y))
}

impl TermSet {
    /// Number of entries (removed variants included).
    pub fn len(&self) -> usize {
        self.starts.len()
    }

    /// Is the set empty?
    pub fn is_empty(&self) -> bool {
        self.starts.is_empty()
    }

    /// Cells held, for statistics.
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }

    fn range(&self, i: u32) -> (usize, usize) {
        let s = self.starts[i as usize] as usize;
        let e = self
            .starts
            .get(i as usize + 1)
            .map_or(self.cells.len(), |&e| e as usize);
        (s, e)
    }

    /// The cells of entry `i`.
    pub fn entry(&self, i: u32) -> &[Cell] {
        let (s, e) = self.range(i);
        &self.cells[s..e]
    }

    fn intern_big(&mut self, b: &BigInt) -> u32 {
        if let Some(&i) = self.big_ids.get(b) {
            return i;
        }
        let a = Arc::new(b.clone());
        let i = self.bigs.len() as u32;
        self.bigs.push(a.clone());
        self.big_ids.insert(a, i);
        i
    }

    fn intern_str(&mut self, s: &str) -> u32 {
        if let Some(&i) = self.str_ids.get(s) {
            return i;
        }
        let a: Arc<str> = Arc::from(s);
        let i = self.strs.len() as u32;
        self.strs.push(a.clone());
        self.str_ids.insert(a, i);
        i
    }

    /// Put the canonical form of the tuple `roots` (terms of `heap`) in the
    /// scratch buffer, iteratively; the variables met are left in
    /// [`TermSet::vars`]. `roots` are read before anything is written.
    pub fn flatten(&mut self, heap: &Heap, roots: &[Cell]) -> PResult<()> {
        self.scratch.clear();
        self.vars.clear();
        self.work.clear();
        self.scratch.extend(std::iter::repeat_n(
            Cell::Atom(crate::term::atoms::NIL),
            roots.len(),
        ));
        for (k, &r) in roots.iter().enumerate().rev() {
            self.work.push((k as u32, r));
        }
        while let Some((d, c)) = self.work.pop() {
            let c = heap.deref(c);
            let v = match c {
                Cell::Ref(a) => {
                    let pos = self.vars.iter().position(|&v| v == Cell::Ref(a));
                    let k = match pos {
                        Some(k) => k,
                        None => {
                            self.vars.push(Cell::Ref(a));
                            self.vars.len() - 1
                        }
                    };
                    Cell::Ref(k as u32)
                }
                Cell::Big(i) => Cell::Big(self.intern_big(heap.big(i))),
                Cell::Str(i) => Cell::Str(self.intern_str(heap.string(i))),
                Cell::Lst(a) => {
                    let b = self.scratch.len() as u32;
                    self.scratch.push(Cell::Atom(crate::term::atoms::NIL));
                    self.scratch.push(Cell::Atom(crate::term::atoms::NIL));
                    self.work.push((b + 1, heap.cells[a as usize + 1]));
                    self.work.push((b, heap.cells[a as usize]));
                    Cell::Lst(b)
                }
                Cell::Cmp(a) => {
                    let (f, ar) = match heap.cells[a as usize] {
                        Cell::Fun(f, ar) => (f, ar),
                        _ => (crate::term::atoms::EMPTY, 0),
                    };
                    let b = self.scratch.len() as u32;
                    self.scratch.push(Cell::Fun(f, ar));
                    self.scratch.extend(std::iter::repeat_n(
                        Cell::Atom(crate::term::atoms::NIL),
                        ar as usize,
                    ));
                    for k in (0..ar).rev() {
                        self.work
                            .push((b + 1 + k, heap.cells[(a + 1 + k) as usize]));
                    }
                    Cell::Cmp(b)
                }
                other => other,
            };
            self.scratch[d as usize] = v;
            if self.scratch.len() > MAX_CELLS {
                return Err(PrologError::Resource(Atom::new("table_space")));
            }
        }
        self.scratch_vars = self.vars.len() as u32;
        Ok(())
    }

    /// The entry equal to the scratch buffer, if any.
    pub fn find(&self) -> Option<u32> {
        let h = hash_cells(&self.scratch);
        let mut i = *self.index.get(&h)?;
        while i != NONE {
            if same_cells(self.entry(i), &self.scratch) {
                return Some(i);
            }
            i = self.chain[i as usize];
        }
        None
    }

    /// The entry equal to the scratch buffer, added if new: `(entry, new)`.
    pub fn insert(&mut self) -> (u32, bool) {
        let h = hash_cells(&self.scratch);
        let head = self.index.get(&h).copied().unwrap_or(NONE);
        let mut i = head;
        while i != NONE {
            if same_cells(self.entry(i), &self.scratch) {
                return (i, false);
            }
            i = self.chain[i as usize];
        }
        let id = self.push_scratch();
        self.chain.push(head);
        self.index.insert(h, id);
        (id, true)
    }

    /// Add the scratch buffer as a new entry that no lookup finds (a value
    /// of a moded answer, replaced rather than looked up).
    pub fn push_unindexed(&mut self) -> u32 {
        let id = self.push_scratch();
        self.chain.push(NONE);
        id
    }

    fn push_scratch(&mut self) -> u32 {
        let id = self.starts.len() as u32;
        self.starts.push(self.cells.len() as u32);
        self.nvars.push(self.scratch_vars);
        self.cells.extend_from_slice(&self.scratch);
        id
    }

    /// Unlink entry `i` from the index (its cells stay in the arena).
    pub fn remove(&mut self, i: u32) {
        let h = hash_cells(self.entry(i));
        let Some(&head) = self.index.get(&h) else {
            return;
        };
        if head == i {
            let next = self.chain[i as usize];
            if next == NONE {
                self.index.remove(&h);
            } else {
                self.index.insert(h, next);
            }
            return;
        }
        let mut p = head;
        while p != NONE {
            let nx = self.chain[p as usize];
            if nx == i {
                self.chain[p as usize] = self.chain[i as usize];
                return;
            }
            p = nx;
        }
    }

    /// Put the `width` roots of entry `i` on the heap, into `out`. Flat
    /// variables become the cells of `vars` (fresh ones are made for the
    /// missing numbers). An entry of atomic roots writes nothing.
    pub fn materialize(
        &self,
        i: u32,
        width: usize,
        heap: &mut Heap,
        vars: &mut Vec<Cell>,
        out: &mut Vec<Cell>,
    ) {
        let (s, e) = self.range(i);
        out.clear();
        let nv = self.nvars[i as usize] as usize;
        while vars.len() < nv {
            let v = heap.new_var();
            vars.push(v);
        }
        // Relative address `width` (the first block) lands at the top.
        let base = (heap.cells.len() as u32).wrapping_sub(width as u32);
        let mut bmap: FxHashMap<u32, Cell> = FxHashMap::default();
        let mut smap: FxHashMap<u32, Cell> = FxHashMap::default();
        let mut shift = |heap: &mut Heap, c: Cell| -> Cell {
            match c {
                Cell::Ref(n) => vars[n as usize],
                Cell::Cmp(a) => Cell::Cmp(a.wrapping_add(base)),
                Cell::Lst(a) => Cell::Lst(a.wrapping_add(base)),
                Cell::Big(b) => *bmap
                    .entry(b)
                    .or_insert_with(|| heap.push_big(self.bigs[b as usize].clone())),
                Cell::Str(b) => *smap
                    .entry(b)
                    .or_insert_with(|| heap.push_str(self.strs[b as usize].clone())),
                other => other,
            }
        };
        heap.cells.reserve(e - s - width);
        for k in s + width..e {
            let c = shift(heap, self.cells[k]);
            heap.cells.push(c);
        }
        for k in s..s + width {
            let c = shift(heap, self.cells[k]);
            out.push(c);
        }
    }

    /// The number of variables of entry `i`.
    pub fn entry_vars(&self, i: u32) -> u32 {
        self.nvars[i as usize]
    }
}

/// What an answer's moded argument keeps (SWI-Prolog's answer subsumption).
#[derive(Clone, Debug, PartialEq)]
pub enum Mode {
    /// The least by the standard order of terms.
    Min,
    /// The greatest by the standard order of terms.
    Max,
    /// The first answer found.
    First,
    /// The last answer found.
    Last,
    /// `lattice(P/3)`: `call(P, Old, New, Joined)` combines two answers.
    Lattice(Atom),
    /// `po(P/2)`: a new answer replaces the old if `call(P, Old, New)`.
    Po(Atom),
}

/// How a predicate is tabled: `:- table Spec`.
#[derive(Clone, Debug)]
pub struct TableSpec {
    /// The moded argument (0-based) and its mode; `None` for plain
    /// variant tabling.
    pub moded: Option<(u32, Mode)>,
    /// `as incremental`: invalidated when an incremental dynamic predicate
    /// it depends on changes.
    pub incremental: bool,
}

/// The tabling declarations of a program (shared by its engines).
#[derive(Default)]
pub struct Decls {
    /// Tabled predicates.
    pub tabled: FxHashMap<(Atom, u32), TableSpec>,
    /// Dynamic predicates declared `as incremental`.
    pub incremental: FxHashSet<(Atom, u32)>,
    /// Predicates a library declared unfit for tables (the world library's:
    /// their answers depend on a world state that no call variant names),
    /// with the library's reason.
    pub refused: FxHashMap<(Atom, u32), Atom>,
}

/// The hidden predicate that holds a tabled predicate's own clauses.
pub fn worker_name(name: Atom) -> Atom {
    Atom::new(&format!("{} tabled", name.name()))
}

/// Where a table is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Being evaluated by the frame at this depth of the evaluation stack.
    Active(u32),
    /// Evaluated, but part of a component whose leader is still running.
    Incomplete,
    /// Done: answers only.
    Complete,
}

/// The table of one call variant.
pub struct Table {
    /// The call variant (for `current_table/2`, `abolish_table_subgoals/1`).
    pub goal: FlatTerm,
    /// Its entry in the variant set.
    pub variant: u32,
    /// Where it is.
    pub status: Status,
    /// The answer substitutions: the bindings of the call's variables (its
    /// non-moded ones, for a moded table).
    pub answers: TermSet,
    /// Number of key variables per answer.
    pub width: usize,
    /// The moded argument and its mode.
    pub moded: Option<(u32, Mode)>,
    /// For a moded table: the value entry of each answer, in `values`.
    pub vals: Vec<u32>,
    /// The moded values (an unindexed arena).
    pub values: TermSet,
    /// For a moded table: answers in the order they were added or improved
    /// (what a consumer of an incomplete table reads).
    pub log: Vec<u32>,
    /// The lowest evaluation-stack depth this incomplete table depends on.
    pub low: u32,
    /// The clock when its last evaluation started.
    pub eval_start: u64,
    /// Incremental: the dynamic predicates it may read and their versions
    /// when it completed.
    pub deps: Option<Vec<(Arc<Predicate>, u64)>>,
    /// The tabled predicate.
    pub pred: (Atom, u32),
}

impl Table {
    /// How many answers (or answer improvements) there have been: what a
    /// consumer's exhaustion record compares with.
    pub fn changes(&self) -> u64 {
        if self.moded.is_some() {
            self.log.len() as u64
        } else {
            self.answers.len() as u64
        }
    }

    /// Number of distinct answers.
    pub fn answer_count(&self) -> usize {
        self.answers.len()
    }

    /// Forget every answer.
    pub fn clear_answers(&mut self) {
        self.answers = TermSet::default();
        self.values = TermSet::default();
        self.vals.clear();
        self.log.clear();
    }
}

/// One running evaluation (the leader of a call variant's fixpoint).
pub struct EvalFrame {
    /// The table being evaluated.
    pub table: u32,
    /// Unique per push (the clock then), so that a stale undo recognises
    /// that its frame is gone.
    pub serial: u64,
    /// The clock when its current round started.
    pub r_start: u64,
    /// The lowest depth it depends on (its own when it leads).
    pub low: u32,
    /// Incomplete tables evaluated under it that complete with it.
    pub members: Vec<u32>,
    /// Consumers that ran out of answers in this round: table and the
    /// number of changes it had then.
    pub records: FxHashMap<u32, u64>,
}

/// The tables of one engine.
#[derive(Default)]
pub struct TablingState {
    /// Tables by id (ids are never reused within an engine, so a stale id
    /// finds nothing rather than another table).
    pub tables: FxHashMap<u32, Table>,
    next_id: u32,
    /// Call variants: `[Name, Arity, Args...]` canonical forms.
    pub variants: TermSet,
    /// The table of each variant entry (`NONE` once abolished).
    variant_table: Vec<u32>,
    /// The evaluation stack.
    pub stack: Vec<EvalFrame>,
    /// A logical clock: ticks at every evaluation and round start.
    pub clock: u64,
    /// Scratch for answer roots.
    pub roots: Vec<Cell>,
    /// Scratch for variables.
    pub vscratch: Vec<Cell>,
}

/// What a call of a tabled variant does next.
#[derive(Debug, PartialEq, Eq)]
pub enum Next {
    /// Read the completed table.
    Complete,
    /// Read the answers so far (a recursive call inside an evaluation).
    Consume,
    /// Run the clauses to a fixpoint (an evaluation frame was pushed).
    Eval,
}

impl TablingState {
    /// Is an evaluation running?
    pub fn evaluating(&self) -> bool {
        !self.stack.is_empty()
    }

    /// The table for the variant in `variants`' scratch buffer, made if new
    /// (`(id, new)`).
    pub fn table_for(
        &mut self,
        goal: impl FnOnce() -> FlatTerm,
        width: usize,
        moded: Option<(u32, Mode)>,
        pred: (Atom, u32),
    ) -> (u32, bool) {
        let (e, new) = self.variants.insert();
        if !new {
            let t = self.variant_table[e as usize];
            if t != NONE && self.tables.contains_key(&t) {
                return (t, false);
            }
        }
        let id = self.next_id;
        self.next_id += 1;
        if new {
            self.variant_table.push(id);
        } else {
            self.variant_table[e as usize] = id;
        }
        self.tables.insert(
            id,
            Table {
                goal: goal(),
                variant: e,
                status: Status::Incomplete,
                answers: TermSet::default(),
                width,
                moded,
                vals: Vec::new(),
                values: TermSet::default(),
                log: Vec::new(),
                low: 0,
                eval_start: 0,
                deps: None,
                pred,
            },
        );
        (id, true)
    }

    fn tick(&mut self) -> u64 {
        self.clock += 1;
        self.clock
    }

    /// Decide what a call of table `t` does (`fresh`: just made), updating
    /// the dependencies of the running evaluation.
    pub fn next_for(&mut self, t: u32, fresh: bool) -> Next {
        let Some(tab) = self.tables.get(&t) else {
            return Next::Complete;
        };
        let status = tab.status;
        let (low, eval_start) = (tab.low, tab.eval_start);
        match status {
            Status::Complete => Next::Complete,
            Status::Active(d) => {
                if let Some(top) = self.stack.last_mut() {
                    top.low = top.low.min(d);
                }
                Next::Consume
            }
            Status::Incomplete => {
                let reuse = !fresh
                    && self.stack.last().is_some_and(|top| {
                        eval_start >= top.r_start && (low as usize) < self.stack.len()
                    });
                if reuse {
                    if let Some(top) = self.stack.last_mut() {
                        top.low = top.low.min(low);
                    }
                    return Next::Consume;
                }
                self.push_eval(t);
                Next::Eval
            }
        }
    }

    fn push_eval(&mut self, t: u32) {
        let now = self.tick();
        let depth = self.stack.len() as u32;
        self.stack.push(EvalFrame {
            table: t,
            serial: now,
            r_start: now,
            low: depth,
            members: Vec::new(),
            records: FxHashMap::default(),
        });
        if let Some(tab) = self.tables.get_mut(&t) {
            tab.status = Status::Active(depth);
            tab.eval_start = now;
        }
    }

    /// The serial of the newest frame (for its undo entry).
    pub fn top_serial(&self) -> Option<(u32, u64)> {
        self.stack
            .last()
            .map(|f| (self.stack.len() as u32 - 1, f.serial))
    }

    /// A consumer of `t` has read every answer there was.
    pub fn exhausted(&mut self, t: u32) {
        let Some(tab) = self.tables.get(&t) else {
            return;
        };
        if tab.status == Status::Complete {
            return;
        }
        let n = tab.changes();
        if let Some(top) = self.stack.last_mut() {
            let e = top.records.entry(t).or_insert(n);
            *e = (*e).min(n);
        }
    }

    /// The end of a round of the evaluation of `t`. `Ok(false)`: another
    /// round is needed (it has begun). `Ok(true)`: the frame is popped; the
    /// tables it completed are returned (a leader's component), empty when
    /// it stays incomplete.
    pub fn round_end(&mut self, t: u32) -> PResult<(bool, Vec<u32>)> {
        let Some(top) = self.stack.last() else {
            return Err(PrologError::System("tabling: no evaluation to end".into()));
        };
        if top.table != t {
            return Err(PrologError::System(
                "tabling: evaluation stack out of order".into(),
            ));
        }
        let again = top.records.iter().any(|(tid, &n)| {
            self.tables
                .get(tid)
                .is_some_and(|tab| tab.status != Status::Complete && tab.changes() > n)
        });
        if again {
            let now = self.tick();
            if let Some(top) = self.stack.last_mut() {
                top.records.clear();
                top.r_start = now;
            }
            return Ok((false, Vec::new()));
        }
        let depth = self.stack.len() as u32 - 1;
        let Some(f) = self.stack.pop() else {
            return Ok((true, Vec::new()));
        };
        if f.low >= depth {
            // A leader: its component completes. A member not evaluated in
            // the last round may have missed answers: it is dropped and
            // evaluated again when next called.
            let mut done = Vec::with_capacity(f.members.len() + 1);
            for id in f.members.iter().copied().chain(std::iter::once(t)) {
                let keep = self
                    .tables
                    .get(&id)
                    .map(|tab| (tab.status, id == t || tab.eval_start >= f.r_start));
                match keep {
                    Some((Status::Complete, _)) | None => {}
                    Some((_, true)) => {
                        if let Some(tab) = self.tables.get_mut(&id) {
                            tab.status = Status::Complete;
                        }
                        done.push(id);
                    }
                    Some((_, false)) => self.remove_table(id),
                }
            }
            return Ok((true, done));
        }
        // A follower: it completes with a leader below.
        if let Some(tab) = self.tables.get_mut(&t) {
            tab.status = Status::Incomplete;
            tab.low = f.low;
        }
        for &id in &f.members {
            if let Some(tab) = self.tables.get_mut(&id) {
                tab.low = f.low;
            }
        }
        if let Some(p) = self.stack.last_mut() {
            p.low = p.low.min(f.low);
            p.members.extend(f.members);
            p.members.push(t);
            for (tid, n) in f.records {
                let e = p.records.entry(tid).or_insert(n);
                *e = (*e).min(n);
            }
        }
        Ok((true, Vec::new()))
    }

    /// Undo of an evaluation that an exception (or the end of the query)
    /// abandoned: the frames from `depth` up go, with the tables they were
    /// filling.
    pub fn abandon(&mut self, depth: u32, serial: u64) {
        if self.stack.get(depth as usize).map(|f| f.serial) != Some(serial) {
            return;
        }
        while self.stack.len() > depth as usize {
            let Some(f) = self.stack.pop() else { break };
            for id in f.members.iter().copied().chain(std::iter::once(f.table)) {
                if self
                    .tables
                    .get(&id)
                    .is_some_and(|tab| tab.status != Status::Complete)
                {
                    self.remove_table(id);
                }
            }
        }
    }

    /// Forget table `id` (its variant gets a new table when called again).
    pub fn remove_table(&mut self, id: u32) {
        if let Some(tab) = self.tables.remove(&id) {
            if self.variant_table.get(tab.variant as usize) == Some(&id) {
                self.variant_table[tab.variant as usize] = NONE;
                self.variants.remove(tab.variant);
            }
        }
    }

    /// Forget every table.
    pub fn clear(&mut self) {
        let next = self.next_id;
        let clock = self.clock;
        *self = TablingState::default();
        self.next_id = next;
        self.clock = clock;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::term::atoms;

    fn ground_pair(h: &mut Heap, a: &str, b: i64) -> Vec<Cell> {
        let x = Cell::Atom(Atom::new(a));
        let y = h.compound(Atom::new("f"), &[Cell::Int(b), x]);
        vec![x, y]
    }

    #[test]
    fn variants_are_found_by_hash_not_scan() {
        let mut h = Heap::default();
        let mut s = TermSet::default();
        for i in 0..10_000 {
            let r = ground_pair(&mut h, "a", i);
            s.flatten(&h, &r).unwrap();
            assert_eq!(s.insert(), (i as u32, true));
        }
        let r = ground_pair(&mut h, "a", 1234);
        s.flatten(&h, &r).unwrap();
        assert_eq!(s.find(), Some(1234));
        assert_eq!(s.insert(), (1234, false));
        let r = ground_pair(&mut h, "b", 1234);
        s.flatten(&h, &r).unwrap();
        assert_eq!(s.find(), None);
        assert_eq!(s.len(), 10_000);
    }

    #[test]
    fn variables_are_numbered_so_variants_match() {
        let mut h = Heap::default();
        let mut s = TermSet::default();
        let x = h.new_var();
        let y = h.new_var();
        let t1 = h.compound(Atom::new("g"), &[x, y, x]);
        s.flatten(&h, &[t1]).unwrap();
        assert_eq!(s.vars, vec![x, y]);
        assert!(s.insert().1);
        let u = h.new_var();
        let v = h.new_var();
        let t2 = h.compound(Atom::new("g"), &[u, v, u]);
        s.flatten(&h, &[t2]).unwrap();
        assert_eq!(s.insert(), (0, false));
        let t3 = h.compound(Atom::new("g"), &[u, v, v]);
        s.flatten(&h, &[t3]).unwrap();
        assert_eq!(s.insert(), (1, true));
    }

    #[test]
    fn materialize_rebuilds_the_tuple() {
        let mut h = Heap::default();
        let mut s = TermSet::default();
        let big = h.int(BigInt::from(10).pow(30));
        let x = h.new_var();
        let l = h.list(&[Cell::Int(1), big, x]);
        let st = Heap::string(&mut h, "text");
        s.flatten(&h, &[l, st, x]).unwrap();
        let (e, _) = s.insert();
        let mut h2 = Heap::default();
        h2.new_var();
        let mut vars = Vec::new();
        let mut out = Vec::new();
        s.materialize(e, 3, &mut h2, &mut vars, &mut out);
        let opts = crate::term::WriteOptions {
            quoted: true,
            ..Default::default()
        };
        let ops = crate::reader::ops::OpTable::with_defaults();
        let text: Vec<String> = out
            .iter()
            .map(|&c| {
                let mut t = String::new();
                crate::term::write_term(&h2, c, &opts, &ops, &mut t);
                t
            })
            .collect();
        assert_eq!(
            text[0],
            format!("[1,1000000000000000000000000000000,{}]", text[2])
        );
        assert_eq!(text[1], "\"text\"");
        assert_eq!(out[2], vars[0]);
    }

    #[test]
    fn removed_variants_are_not_found() {
        let h = Heap::default();
        let mut s = TermSet::default();
        for i in 0..3 {
            s.flatten(&h, &[Cell::Int(i)]).unwrap();
            s.insert();
        }
        s.remove(1);
        s.flatten(&h, &[Cell::Int(1)]).unwrap();
        assert_eq!(s.find(), None);
        s.flatten(&h, &[Cell::Int(2)]).unwrap();
        assert_eq!(s.find(), Some(2));
    }

    /// The table of the call variant `(i)` with answers `width` wide, as
    /// `'$tbl_variant'/4` finds or makes it.
    fn table_of(st: &mut TablingState, h: &Heap, i: i64, width: usize) -> u32 {
        st.variants.flatten(h, &[Cell::Int(i)]).unwrap();
        st.table_for(FlatTerm::default, width, None, (atoms::NIL, 0))
            .0
    }

    /// A tabling state evaluating one new table, of the variant `(1)`.
    fn one_evaluation(width: usize) -> (TablingState, Heap, u32) {
        let mut st = TablingState::default();
        let h = Heap::default();
        let a = table_of(&mut st, &h, 1, width);
        st.next_for(a, true);
        (st, h, a)
    }

    #[test]
    fn a_leader_completes_its_component() {
        let mut st = TablingState::default();
        let h = Heap::default();
        let a = table_of(&mut st, &h, 1, 0);
        assert_eq!(st.next_for(a, true), Next::Eval);
        let b = table_of(&mut st, &h, 2, 0);
        assert_eq!(st.next_for(b, true), Next::Eval);
        // b calls a: a consumer in a's component.
        assert_eq!(st.next_for(a, false), Next::Consume);
        let (done, completed) = st.round_end(b).unwrap();
        assert!(done && completed.is_empty());
        assert_eq!(st.tables[&b].status, Status::Incomplete);
        let (done, completed) = st.round_end(a).unwrap();
        assert!(done);
        assert_eq!(completed, vec![b, a]);
        assert!(!st.evaluating());
    }

    #[test]
    fn a_round_repeats_when_a_consumer_missed_answers() {
        let (mut st, h, a) = one_evaluation(1);
        st.exhausted(a);
        let tab = st.tables.get_mut(&a).unwrap();
        tab.answers.flatten(&h, &[Cell::Int(7)]).unwrap();
        tab.answers.insert();
        assert!(!st.round_end(a).unwrap().0);
        // The next round sees the answer: nothing was missed.
        assert!(st.round_end(a).unwrap().0);
        assert_eq!(st.tables[&a].status, Status::Complete);
    }

    #[test]
    fn abandoning_removes_what_was_being_filled() {
        let (mut st, h, _) = one_evaluation(0);
        let (d, s) = st.top_serial().unwrap();
        st.abandon(d, s);
        assert!(st.tables.is_empty() && !st.evaluating());
        st.variants.flatten(&h, &[Cell::Int(1)]).unwrap();
        assert_eq!(st.variants.find(), None);
    }
}
