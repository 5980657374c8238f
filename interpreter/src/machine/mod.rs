//! The solver: an iterative machine over compiled clauses.
//!
//! State is a handful of stacks, never the Rust call stack:
//! - the **heap** ([`Heap`]) holds every term of the query;
//! - the **trail** records bindings (and other undoable changes) to undo on
//!   backtracking;
//! - **frames** are clause activations (WAM environments): the clause, where
//!   its variables live on the heap, its cut barrier and its continuation. A
//!   frame is reused as soon as nothing can return to it (last-call
//!   optimisation falls out of the allocation rule in [`Machine::alloc_frame`]);
//! - **choicepoints** hold what to try next: the remaining clauses of a call,
//!   the other branch of a disjunction, a resumable native, a `catch/3` frame,
//!   or the barrier of a (sub)query.
//!
//! A continuation is a (frame, instruction index) pair. Running means: fetch
//! the instruction, build a call's arguments from the clause template into
//! registers, and either run a native or pick a clause and unify its head.
//! First-argument indexing picks matching clauses and leaves no choicepoint
//! when only one can match, which with frame reuse lets a deterministic
//! tail-recursive loop run in constant space. The garbage collector (`gc.rs`)
//! compacts the heap when it grows.

pub mod compile;
pub mod copy;
pub mod database;
pub mod error;
pub mod gc;
pub mod handles;
pub mod heap;
pub mod index;
// Tabling (`:- table`): its own module; the solver has no hook for it.
pub mod tabling;
pub mod unify;

#[cfg(test)]
mod tests;

use crate::term::{atoms, Atom, Cell, FlatTerm, Store};
use compile::{Clause, HeadOp, Inline, Instr, Key, Put, Sub};
use database::{Database, NativeFn, Predicate};
use error::{Culprit, PResult, PrologError};
pub use heap::Heap;
use rustc_hash::FxHashMap;
use std::any::Any;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A snapshot of a predicate's clauses.
type ClauseList = Arc<database::ClauseList>;

/// The heap size (in cells) below which the collector does not run, and
/// the least room it leaves after a collection: 16 MB. A collection costs
/// a pass over the whole heap however little of it is live, so collecting
/// at 4 MB made `boyer` (a live heap of about 100,000 cells and a lot of
/// garbage) spend 20 % of its time in the collector.
const GC_MIN_CELLS: usize = 1 << 20;

/// Heap growth (16 MiB) that makes the next call poll whatever the count of
/// calls (see `Machine::poll_due`).
const POLL_HEAP_CELLS: usize = 1 << 20;

/// The bytes of strings and big integers below which no collection is made
/// for their sake.
const GC_MIN_SIDE_BYTES: u64 = 64 << 20;

/// The most goals a meta-called control structure may hold (see
/// `check_callable_body`).
const MAX_BODY_GOALS: usize = 10_000_000;

/// Frame index meaning "the query is proved".
pub const DONE: u32 = u32::MAX;

/// Where execution goes next: instruction `pc` of frame `frame`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Cont {
    /// Frame index, or [`DONE`].
    pub frame: u32,
    /// Instruction index in the frame's clause body.
    pub pc: u32,
}

impl Cont {
    /// The continuation that ends the query.
    pub const DONE: Cont = Cont { frame: DONE, pc: 0 };
}

/// A clause activation.
pub struct Frame {
    /// The clause, without a reference count of its own: taking and
    /// dropping one on every frame was an atomic pair per call (3 % of
    /// `browse`'s time). What keeps it alive is [`Keep`].
    clause: *const Clause,
    vars: u32,
    cut_b: u32,
    cont: Cont,
}

/// An undoable change recorded on the trail.
pub enum TrailEntry {
    /// A variable binding: reset the cell to unbound.
    Bind(u32),
    /// A `catch/3` frame left by a goal that exited with choicepoints: on
    /// backtracking into the goal the catcher is active again.
    CatchActive(u32),
    /// A backtrackable global variable (`b_setval/2`): its previous value.
    Global(Atom, Option<Cell>),
    /// Undo code registered by a native (e.g. a world change made by
    /// `assert_pose/2` in the builtins crate).
    Undo(Box<dyn FnOnce(&mut Machine) + Send>),
    /// A destructive assignment to a heap cell (`setarg/3`): the address and
    /// the cell's previous contents. Kept as data, not as an undo closure,
    /// so that the garbage collector can relocate both.
    Assign(u32, Cell),
}

enum CpKind {
    Clauses {
        /// Kept alive as a frame's clause is (see [`Keep`]).
        clauses: *const database::ClauseList,
        next: u32,
        /// The generation of the call (logical update view).
        gen: u64,
    },
    Alt {
        frame: u32,
        pc: u32,
    },
    Native {
        pred: *const Predicate,
        func: database::NonDetFn,
        state: Option<Box<dyn Any + Send>>,
    },
    Catch {
        active: bool,
    },
    Barrier,
    Disabled,
}

struct ChoicePoint {
    kind: CpKind,
    heap_top: u32,
    trail_top: u32,
    frames_top: u32,
    args_base: u32,
    nargs: u32,
    cont: Cont,
}

/// Registers saved by a nested query (a directive run while consulting, a
/// goal run by the toplevel).
struct Saved {
    cont: Cont,
    next: Cont,
    areg: Vec<Cell>,
    barrier: usize,
}

/// Undefined-slot marker used during head unification.
const UNSET: Cell = Cell::Fun(atoms::EMPTY, u32::MAX);

/// Is this slot still unset? A test of the variant alone: a slot holds an
/// argument's value once set, and a value is never a `Fun` header (that
/// only starts a block), so any `Fun` is the marker.
#[inline(always)]
pub(crate) fn is_unset(c: Cell) -> bool {
    matches!(c, Cell::Fun(..))
}

/// The owners of what frames and choicepoints point at without a
/// reference count (a frame's clause, a choicepoint's clause list).
///
/// A frame's clause comes from the engine's snapshot of its predicate's
/// clauses (`Machine::pcache`), from a compiled meta-call (`held`), or is
/// the engine's own `catch_exit`; a choicepoint's list is such a snapshot.
/// A snapshot leaves the cache only when its predicate changes, and then
/// goes to `retired` instead of being dropped, so that a retracted clause
/// still running in a frame stays alive (the logical update view). Every
/// frame in `Machine::frames`, live or not, and every choicepoint points
/// at something owned here or by the cache.
///
/// What this holds grows with changes to the program and with meta-calls;
/// `Machine::sweep_keep` gives it back: once it holds more than twice what
/// the last sweep left (and more than the stacks' length, so that the
/// sweep's pass over them is paid for), the sweep takes a counted
/// reference to each distinct clause and list that a frame or
/// choicepoint points at and drops the rest. An idle engine holds nothing.
#[derive(Default)]
struct Keep {
    /// Snapshots the cache has let go of.
    retired: Vec<ClauseList>,
    /// Clauses compiled for meta-calls, and those the last sweep kept.
    held: Vec<Arc<Clause>>,
    /// Size past which the next change sweeps.
    sweep_at: usize,
}

/// The owners' size below which no sweep is made.
const KEEP_MIN: usize = 256;

/// The answers a `findall/3` has collected so far.
pub struct Bag {
    /// Copies of the template, in order.
    pub answers: Vec<FlatTerm>,
    /// The choicepoint height when the findall started. While it runs, its
    /// own choicepoint sits above this height; once the height is back at
    /// or below it without a collect, an exception abandoned the bag.
    pub cp_height: usize,
    /// The cells of the answers, their strings and big integers in cells'
    /// worth (counted against the `stack_limit` flag).
    pub cells: usize,
}

/// One Prolog engine: the stacks of one running query over a shared program.
pub struct Machine {
    /// The terms.
    pub heap: Heap,
    /// The program.
    pub db: Arc<Database>,
    trail: Vec<TrailEntry>,
    cps: Vec<ChoicePoint>,
    frames: Vec<Frame>,
    argstack: Vec<Cell>,
    /// Argument registers of the call being made.
    pub areg: Vec<Cell>,
    cont: Cont,
    /// The continuation a native continues with on success; control natives
    /// (`call/N`, `catch/3`) replace it.
    pub next: Cont,
    pending: Option<*const Predicate>,
    slots: Vec<Cell>,
    hb: u32,
    work: Vec<(u32, Cell)>,
    ustack: Vec<(Cell, Cell)>,
    pcache: Vec<(u64, Option<ClauseList>)>,
    keep: Keep,
    polls: u32,
    hstack: Vec<(Cell, Cell)>,
    saved: Vec<Saved>,
    /// The predicate whose native is running (error context).
    pub cur_pred: (Atom, u32),
    /// Logical inferences so far (`statistics(inferences, N)`).
    pub inferences: u64,
    /// `call_with_inference_limit/3`: past this many inferences a call
    /// throws `inference_limit_exceeded` (`u64::MAX`: no limit).
    inference_limit: u64,
    /// `call_with_time_limit/2`: past this instant a call throws
    /// `time_limit_exceeded`.
    deadline: Option<std::time::Instant>,
    /// The deadline has passed (found where Ctrl-C is polled).
    deadline_passed: bool,
    /// The inference count past which a call stops: the inference limit,
    /// or 0 once the deadline has passed. One comparison per call checks
    /// both limits.
    stop_at: u64,
    /// Set from a signal handler to stop the running query (Ctrl-C).
    pub interrupt: Arc<AtomicBool>,
    /// Backtrackable global variables (`b_setval/2`).
    pub bglobals: FxHashMap<Atom, Cell>,
    /// Answer lists being collected by `findall/3`.
    pub bags: Vec<Bag>,
    /// Engine-local state of libraries (streams, the world of the builtins
    /// crate, the random generator), keyed by type.
    pub ext: FxHashMap<std::any::TypeId, Box<dyn Any>>,
    gc_threshold: usize,
    /// A collection is due once the strings and big integers take this
    /// many bytes (twice what the last collection left, or more).
    gc_side_threshold: u64,
    /// The heap height past which the next call polls.
    poll_heap_at: usize,
    catch_exit: Arc<Clause>,
    /// Cells that code outside the solver (the toplevel, the loader, tests)
    /// holds across a query: the collector keeps them alive and updates
    /// them. Push, run, read back by index, truncate.
    pub roots: Vec<Cell>,
    /// Heap cells reclaimed by the collector so far.
    pub gc_reclaimed: u64,
    /// Number of collections so far.
    pub gc_count: u64,
    /// Time spent collecting so far.
    pub gc_time: std::time::Duration,
    /// Heap cells live after the last collection.
    pub gc_left: u64,
}

impl Machine {
    /// A fresh engine over a program.
    pub fn new(db: Arc<Database>) -> Machine {
        let catch_exit = {
            let mut h = Heap::default();
            let v = h.new_var();
            let t = h.compound(atoms::DOLLAR_CATCH_EXIT, &[v]);
            let (c, _) = compile::compile_goal(&h, &db, t).expect("the catch exit goal compiles");
            Arc::new(c)
        };
        Machine {
            heap: Heap::default(),
            db,
            trail: Vec::new(),
            cps: Vec::new(),
            frames: Vec::new(),
            argstack: Vec::new(),
            areg: Vec::with_capacity(16),
            cont: Cont::DONE,
            next: Cont::DONE,
            pending: None,
            slots: Vec::new(),
            hb: 0,
            work: Vec::new(),
            ustack: Vec::new(),
            pcache: Vec::new(),
            keep: Keep {
                sweep_at: KEEP_MIN,
                ..Keep::default()
            },
            polls: 0,
            hstack: Vec::new(),
            saved: Vec::new(),
            cur_pred: (atoms::EMPTY, 0),
            inferences: 0,
            inference_limit: u64::MAX,
            deadline: None,
            deadline_passed: false,
            stop_at: u64::MAX,
            interrupt: Arc::new(AtomicBool::new(false)),
            bglobals: FxHashMap::default(),
            bags: Vec::new(),
            ext: FxHashMap::default(),
            gc_threshold: GC_MIN_CELLS,
            gc_side_threshold: GC_MIN_SIDE_BYTES,
            poll_heap_at: POLL_HEAP_CELLS,
            catch_exit,
            roots: Vec::new(),
            gc_reclaimed: 0,
            gc_count: 0,
            gc_time: std::time::Duration::ZERO,
            gc_left: 0,
        }
    }

    /// Engine-local library state of type `T`, created on first use.
    pub fn ext<T: Any + Default>(&mut self) -> &mut T {
        self.ext
            .entry(std::any::TypeId::of::<T>())
            .or_insert_with(|| Box::new(T::default()))
            .downcast_mut::<T>()
            .expect("ext entries are keyed by their type")
    }

    // ----------------------------------------------------------------- terms

    /// Dereference a cell.
    #[inline]
    pub fn deref(&self, c: Cell) -> Cell {
        self.heap.deref(c)
    }

    /// Bind the unbound variable at `addr` to `val`, trailing when needed.
    #[inline]
    pub fn bind(&mut self, addr: u32, val: Cell) {
        self.heap.cells[addr as usize] = val;
        if addr < self.hb {
            self.trail.push(TrailEntry::Bind(addr));
        }
    }

    /// Overwrite heap cell `addr` with `val`, undone on backtracking
    /// (`setarg/3`). Trailed only when the cell is older than the newest
    /// choicepoint: a younger cell disappears on backtracking anyway.
    pub fn assign(&mut self, addr: u32, val: Cell) {
        let old = self.heap.cells[addr as usize];
        if addr < self.hb {
            self.trail.push(TrailEntry::Assign(addr, old));
        }
        self.heap.cells[addr as usize] = val;
    }

    /// Make the cells above the heap top of every choicepoint that a term at
    /// `addr` survives stay on backtracking to it (SWI-Prolog's "frozen
    /// bar"): `nb_setarg/3` stores a new term into an old one, and that term
    /// must not be cut away with the heap.
    pub fn keep_heap_from(&mut self, addr: u32) {
        let top = self.heap.len() as u32;
        for cp in self.cps.iter_mut().rev() {
            if cp.heap_top <= addr {
                break;
            }
            cp.heap_top = top;
        }
        self.update_hb();
    }

    /// Drop the trail entries above `from` that only a removed choicepoint
    /// needed: bindings and assignments of cells younger than the newest
    /// remaining choicepoint (backtracking throws those cells away anyway).
    fn tidy_trail(&mut self, from: usize) {
        let hb = self.hb;
        let mut kept = from;
        for i in from..self.trail.len() {
            let drop = matches!(&self.trail[i],
                TrailEntry::Bind(a) | TrailEntry::Assign(a, _) if *a >= hb);
            if !drop {
                self.trail.swap(kept, i);
                kept += 1;
            }
        }
        self.trail.truncate(kept);
    }

    /// Record an undo action to run on backtracking past this point.
    pub fn push_undo(&mut self, f: Box<dyn FnOnce(&mut Machine) + Send>) {
        self.trail.push(TrailEntry::Undo(f));
    }

    /// Set a backtrackable global variable.
    pub fn set_bglobal(&mut self, k: Atom, v: Cell) {
        let old = self.bglobals.insert(k, v);
        self.trail.push(TrailEntry::Global(k, old));
    }

    /// Run `f` tentatively: every binding it makes is trailed, and when it
    /// returns `(false, _)` all of them are undone, so that a native can try
    /// candidates in turn (`retract/1` unifies clause after clause and keeps
    /// the first one it manages to erase). `f` must only unify and inspect:
    /// it may not push or pop choicepoints.
    pub fn tentative<R>(&mut self, f: impl FnOnce(&mut Machine) -> (bool, R)) -> R {
        let mark = self.trail.len();
        // With the boundary at the top, `bind` trails every binding.
        self.hb = u32::MAX;
        let (keep, r) = f(self);
        self.update_hb();
        if keep {
            // Drop the entries conditional trailing would not have made.
            let hb = self.hb;
            let mut w = mark;
            for i in mark..self.trail.len() {
                if !matches!(self.trail[i], TrailEntry::Bind(a) if a >= hb) {
                    self.trail.swap(w, i);
                    w += 1;
                }
            }
            self.trail.truncate(w);
        } else {
            self.undo_trail(mark);
        }
        r
    }

    fn update_hb(&mut self) {
        self.hb = self.cps.last().map_or(0, |c| c.heap_top);
    }

    fn undo_trail(&mut self, to: usize) {
        while self.trail.len() > to {
            match self.trail.pop() {
                Some(TrailEntry::Bind(a)) => self.heap.cells[a as usize] = Cell::Ref(a),
                Some(TrailEntry::CatchActive(i)) => {
                    if let Some(cp) = self.cps.get_mut(i as usize) {
                        if let CpKind::Catch { active } = &mut cp.kind {
                            *active = true;
                        }
                    }
                }
                Some(TrailEntry::Global(k, old)) => match old {
                    Some(v) => {
                        self.bglobals.insert(k, v);
                    }
                    None => {
                        self.bglobals.remove(&k);
                    }
                },
                Some(TrailEntry::Undo(f)) => f(self),
                Some(TrailEntry::Assign(a, old)) => self.heap.cells[a as usize] = old,
                None => break,
            }
        }
    }

    /// Current choicepoint height (for natives that cut, like `'$cut'/1`).
    pub fn cp_height(&self) -> usize {
        self.cps.len()
    }

    /// Remove every choicepoint above `n`.
    pub fn cut_to(&mut self, n: usize) {
        if self.cps.len() > n {
            let base = self.cps[n].args_base as usize;
            self.cps.truncate(n);
            self.argstack.truncate(base);
            self.update_hb();
        }
    }

    // ---------------------------------------------------- template building

    /// Instantiate template cell `t` of `cl` on the heap, its variables
    /// the head-unification slots.
    fn build(&mut self, cl: &Clause, t: Cell) -> Cell {
        self.build_in::<false>(cl, t, 0)
    }

    /// [`Machine::build`], its variables in the frame at `vars` (`FRAME`) or
    /// in the slots: two copies of the builder, so that the choice is not
    /// made again at every cell.
    fn build_in<const FRAME: bool>(&mut self, cl: &Clause, t: Cell, vars: u32) -> Cell {
        match t {
            Cell::Ref(n) => {
                if FRAME {
                    self.heap.deref(Cell::Ref(vars + n))
                } else {
                    self.var_of(n)
                }
            }
            Cell::Cmp(_) | Cell::Lst(_) => {
                // Nested compounds are queued on `self.work` above `mark`
                // and filled in once their parent block is allocated.
                let mark = self.work.len();
                let root = self.build_block::<FRAME>(cl, t, vars);
                while self.work.len() > mark {
                    let Some((dst, tc)) = self.work.pop() else {
                        break;
                    };
                    let v = self.build_block::<FRAME>(cl, tc, vars);
                    self.heap.cells[dst as usize] = v;
                }
                root
            }
            Cell::Big(_) | Cell::Str(_) => self.build_leaf(cl, t),
            other => other,
        }
    }

    /// A call's argument from a frame's clause: [`Machine::build`] with
    /// variables (the frame's, at `vars`) and constants inline: most call
    /// arguments are one or the other, and the general builder's set-up
    /// (its work stack) cost more than the cell itself.
    #[inline(always)]
    fn frame_arg(&mut self, cl: &Clause, t: Cell, vars: u32) -> Cell {
        match t {
            Cell::Ref(n) => self.heap.deref(Cell::Ref(vars + n)),
            Cell::Atom(_) | Cell::Int(_) | Cell::Flt(_) => t,
            _ => self.build_in::<true>(cl, t, vars),
        }
    }

    /// A big integer or string of the template, copied to the heap's tables.
    fn build_leaf(&mut self, cl: &Clause, t: Cell) -> Cell {
        match t {
            Cell::Big(i) => self.heap.push_big(cl.bigs[i as usize].clone()),
            Cell::Str(i) => self.heap.push_str(cl.strs[i as usize].clone()),
            other => other,
        }
    }

    /// Slot `n`'s value, a new variable (kept in the slot) while unset.
    #[inline]
    fn var_of(&mut self, n: u32) -> Cell {
        let s = self.slots[n as usize];
        if is_unset(s) {
            let v = self.heap.new_var();
            self.slots[n as usize] = v;
            v
        } else {
            s
        }
    }

    /// Allocate one compound block for template `t` (a `Cmp` or `Lst`
    /// cell); queue nested compounds on `self.work`. The block is
    /// contiguous; a first-seen head variable inside it becomes the
    /// argument cell itself. Its cells are written after one reservation
    /// (a block is a few cells, and a checked push for each was most of
    /// the cost of building `times10`'s products).
    #[inline(always)]
    fn build_block<const FRAME: bool>(&mut self, cl: &Clause, t: Cell, vars: u32) -> Cell {
        let at = self.heap.cells.len();
        let (start, n, out, header) = match t {
            Cell::Cmp(i) => {
                let h = cl.template_cell(i);
                let n = match h {
                    Cell::Fun(_, n) => n,
                    _ => 0,
                };
                (i + 1, n, Cell::Cmp(at as u32), Some(h))
            }
            Cell::Lst(i) => (i, 2, Cell::Lst(at as u32), None),
            other => return self.build_in::<FRAME>(cl, other, vars),
        };
        let total = n as usize + header.is_some() as usize;
        self.heap.cells.reserve(total);
        let mut d = at;
        let cells = self.heap.cells.as_mut_ptr();
        if let Some(h) = header {
            // SAFETY: `total` cells were reserved above at `at`.
            unsafe { cells.add(d).write(h) };
            d += 1;
        }
        for k in 0..n {
            let tc = cl.template_cell(start + k);
            let v = match tc {
                Cell::Ref(m) => {
                    if FRAME {
                        // A frame's variables lie below `at`.
                        self.heap.deref(Cell::Ref(vars + m))
                    } else {
                        let s = self.slot(m);
                        if is_unset(s) {
                            self.set_slot(m, Cell::Ref(d as u32));
                            Cell::Ref(d as u32)
                        } else {
                            s
                        }
                    }
                }
                Cell::Cmp(_) | Cell::Lst(_) => {
                    self.work.push((d as u32, tc));
                    Cell::Atom(atoms::NIL)
                }
                Cell::Big(_) | Cell::Str(_) => self.build_leaf(cl, tc),
                other => other,
            };
            // SAFETY: as above; nothing between the reservation and here
            // pushes heap cells (the side tables and the work stack are
            // other vectors), and `deref` reads only cells below `at`.
            unsafe { cells.add(d).write(v) };
            d += 1;
        }
        // SAFETY: the cells up to `d` were written above.
        unsafe { self.heap.cells.set_len(d) };
        out
    }

    // -------------------------------------------------------------- frames

    fn alloc_frame(&mut self, fr: Frame) -> u32 {
        let min_cont = if fr.cont.frame == DONE {
            0
        } else {
            fr.cont.frame as usize + 1
        };
        let min_cp = self.cps.last().map_or(0, |c| c.frames_top as usize);
        let idx = min_cont.max(min_cp);
        self.frames.truncate(idx);
        self.frames.push(fr);
        idx as u32
    }

    /// A continuation that runs the body of `clause` (with its variables set
    /// to `vars`) and then continues with `cont`.
    pub fn push_goal_frame(&mut self, clause: Arc<Clause>, vars: &[Cell], cont: Cont) -> Cont {
        let ptr = Arc::as_ptr(&clause);
        self.keep.held.push(clause);
        let next = self.push_frame_of(ptr, vars, cont);
        // After the frame is made: a sweep keeps what frames point at.
        self.note_kept();
        next
    }

    /// [`Machine::push_goal_frame`] for a clause already kept alive.
    fn push_frame_of(&mut self, clause: *const Clause, vars: &[Cell], cont: Cont) -> Cont {
        // SAFETY: the caller keeps the clause alive (see `Keep`).
        let nvars = unsafe { (*clause).nvars };
        let base = self.heap.len() as u32;
        self.heap.cells.extend_from_slice(vars);
        for i in vars.len()..nvars as usize {
            self.heap.cells.push(Cell::Ref(base + i as u32));
        }
        let cut_b = self.cps.len() as u32;
        let idx = self.alloc_frame(Frame {
            clause,
            vars: base,
            cut_b,
            cont,
        });
        Cont { frame: idx, pc: 0 }
    }

    /// Something was added to [`Keep`]: sweep it when it is due.
    #[inline]
    fn note_kept(&mut self) {
        let k = &self.keep;
        if k.retired.len() + k.held.len() >= k.sweep_at {
            self.sweep_keep();
        }
    }

    /// Keep only what frames and choicepoints point at (see [`Keep`]).
    #[cold]
    fn sweep_keep(&mut self) {
        let mut clauses: rustc_hash::FxHashSet<*const Clause> = Default::default();
        let mut held = Vec::new();
        for fr in &self.frames {
            if fr.clause != Arc::as_ptr(&self.catch_exit) && clauses.insert(fr.clause) {
                // SAFETY: every frame's clause is alive (owned by the cache
                // or by `keep`, see `Keep`), and was made by an `Arc`: a
                // counted reference to it may be taken from the pointer.
                held.push(unsafe {
                    Arc::increment_strong_count(fr.clause);
                    Arc::from_raw(fr.clause)
                });
            }
        }
        let mut lists: rustc_hash::FxHashSet<*const database::ClauseList> = Default::default();
        let mut retired = Vec::new();
        for cp in &self.cps {
            if let CpKind::Clauses { clauses, .. } = cp.kind {
                if lists.insert(clauses) {
                    // SAFETY: as above, for a choicepoint's list.
                    retired.push(unsafe {
                        Arc::increment_strong_count(clauses);
                        Arc::from_raw(clauses)
                    });
                }
            }
        }
        self.keep.held = held;
        self.keep.retired = retired;
        let left = self.keep.held.len() + self.keep.retired.len();
        self.keep.sweep_at = (2 * left)
            .max(self.frames.len() + self.cps.len())
            .max(KEEP_MIN);
    }

    // ------------------------------------------------------- choicepoints

    fn push_cp(&mut self, kind: CpKind, cont: Cont, nargs: usize) {
        let args_base = self.argstack.len() as u32;
        push_cells(&mut self.argstack, &self.areg[..nargs]);
        self.cps.push(ChoicePoint {
            kind,
            heap_top: self.heap.len() as u32,
            trail_top: self.trail.len() as u32,
            frames_top: self.frames.len() as u32,
            args_base,
            nargs: nargs as u32,
            cont,
        });
        self.hb = self.heap.len() as u32;
    }

    fn pop_cp(&mut self) {
        if let Some(cp) = self.cps.pop() {
            self.argstack.truncate(cp.args_base as usize);
        }
        self.update_hb();
    }

    fn restore(&mut self, i: usize) {
        let (ht, tt, ft) = {
            let cp = &self.cps[i];
            (cp.heap_top, cp.trail_top, cp.frames_top)
        };
        self.undo_trail(tt as usize);
        self.heap.cells.truncate(ht as usize);
        self.frames.truncate(ft as usize);
        // Growth is counted from the heap backtracking left: a
        // failure-driven loop whose every round builds a big term
        // (`length(X, 1114112), sort(X, _), fail`) grew back only to where
        // the last poll had been, never past its mark, and so never polled
        // the deadline again (found by the run_program fuzz target).
        self.poll_heap_at = self.poll_heap_at.min(ht as usize + POLL_HEAP_CELLS);
    }

    /// Backtrack to the newest choicepoint. `Ok(false)` when the barrier of
    /// the current query is reached.
    fn backtrack(&mut self) -> PResult<bool> {
        // A failure-driven loop (`repeat, fail`, `between(1, inf, _), fail`)
        // runs no call instruction: check for Ctrl-C here too.
        self.polls = self.polls.wrapping_add(1);
        if self.polls & 0xfff == 0 {
            self.poll()?;
        }
        // The heap's growth is read here too: a failure-driven loop whose
        // body builds a big term and fails (`between(1, 300, _),
        // length(Z, 1114112), fail`) grows the heap only between a call and
        // the backtracking that undoes it, and no call saw it (300 rounds
        // ran 2.1 s past a 0.1 s limit; found by the run_program fuzz
        // target). The next call polls, after backtracking has given the
        // heap back: polling here would weigh against `stack_limit` what
        // is about to be freed.
        if self.heap.cells.len() > self.poll_heap_at {
            self.poll_soon();
        }
        loop {
            let i = match self.cps.len() {
                0 => return Ok(false),
                n => n - 1,
            };
            self.restore(i);
            let cp = &mut self.cps[i];
            match &mut cp.kind {
                CpKind::Barrier => return Ok(false),
                CpKind::Catch { .. } | CpKind::Disabled => {
                    self.pop_cp();
                }
                CpKind::Alt { frame, pc } => {
                    self.cont = Cont {
                        frame: *frame,
                        pc: *pc,
                    };
                    self.pop_cp();
                    // Taking the other branch of a disjunction is an
                    // inference, as a retry of a clause is: a program that
                    // only backtracks through inline control constructs
                    // (forty `( true ; true )` in one body: 2^40 answers
                    // between two calls) runs out of a limit too. SWI-Prolog
                    // 9 counts no inference there and runs such a body to
                    // its end.
                    self.inferences += 1;
                    if self.inferences > self.stop_at {
                        return Err(self.limit_exceeded());
                    }
                    return Ok(true);
                }
                CpKind::Clauses { clauses, next, gen } => {
                    // SAFETY: the list is kept alive (see `Keep`) at least
                    // until the frames and choicepoints made from it are
                    // gone.
                    let clauses: &database::ClauseList = unsafe { &**clauses };
                    let start = *next as usize;
                    let gen = *gen;
                    let cont = cp.cont;
                    let (ab, na) = (cp.args_base as usize, cp.nargs as usize);
                    self.areg.clear();
                    push_cells(&mut self.areg, &self.argstack[ab..ab + na]);
                    let kw = self.call_word();
                    let later = clauses.find_word(
                        kw,
                        || self.call_key(),
                        start + 1,
                        |c| c.alive_at(gen) && self.head_may_match(c),
                    );
                    match later {
                        Some(nx) => {
                            if let CpKind::Clauses { next, .. } = &mut self.cps[i].kind {
                                *next = nx as u32;
                            }
                        }
                        None => self.pop_cp(),
                    }
                    self.inferences += 1;
                    if self.inferences > self.stop_at {
                        return Err(self.limit_exceeded());
                    }
                    if self.enter_clause(&clauses[start], cont, i as u32) {
                        return Ok(true);
                    }
                }
                CpKind::Native { pred, func, state } => {
                    let func = *func;
                    let pred = *pred;
                    let mut st = state.take();
                    let cont = cp.cont;
                    let (ab, na) = (cp.args_base as usize, cp.nargs as usize);
                    let args: Vec<Cell> = self.argstack[ab..ab + na].to_vec();
                    // SAFETY: predicates are never freed while the database
                    // lives, and the machine holds the database.
                    let p = unsafe { &*pred };
                    self.cur_pred = (p.name, p.arity);
                    self.next = cont;
                    // A retry is an inference (so that `repeat, fail` runs
                    // out of a limit too).
                    self.inferences += 1;
                    if self.inferences > self.stop_at {
                        return Err(self.limit_exceeded());
                    }
                    let ok = func(self, &args, &mut st)?;
                    if st.is_some() && ok {
                        if let Some(CpKind::Native { state, .. }) =
                            self.cps.get_mut(i).map(|c| &mut c.kind)
                        {
                            *state = st;
                        }
                    } else if self.cps.len() > i {
                        self.cut_to(i);
                    }
                    if ok {
                        self.cont = self.next;
                        return Ok(true);
                    }
                }
            }
        }
    }

    /// The call's first-argument key as a word ([`Key::word`]), without
    /// building the key for the common cells.
    #[inline(always)]
    fn call_word(&self) -> u64 {
        let Some(&a) = self.areg.first() else {
            return 0;
        };
        match self.heap.deref(a) {
            Cell::Ref(_) => 0,
            Cell::Atom(a) => Key::Atom(a).word(),
            Cell::Lst(_) => Key::Fun(atoms::DOT, 2).word(),
            c => Key::of(&self.heap, c).word(),
        }
    }

    #[inline(always)]
    fn call_key(&self) -> Key {
        match self.areg.first() {
            Some(&a) => Key::of(&self.heap, self.heap.deref(a)),
            None => Key::Any,
        }
    }

    // --------------------------------------------------------------- calls

    /// Unify the head of `cl` with the argument registers and enter its body.
    fn enter_clause(&mut self, cl: &Clause, cont: Cont, cut_b: u32) -> bool {
        let nv = cl.nvars as usize;
        // The slots stay allocated at the largest size seen; only the
        // clause's own are reset.
        if self.slots.len() < nv {
            self.slots.resize(nv, UNSET);
        }
        self.slots[cl.reset_from as usize..nv].fill(UNSET);
        // `run_head` reads the registers unchecked (see `Machine::reg`).
        if self.areg.len() < cl.arity as usize || !self.run_head(cl) {
            return false;
        }
        if cl.body.is_empty() {
            self.cont = cont;
            return true;
        }
        let mut pc = 0;
        if cl.prefix != 0 && cl.prefix != compile::NO_PREFIX {
            match self.run_prefix(cl, cut_b) {
                None => return false,
                Some(p) => pc = p,
            }
            if pc as usize == cl.body.len() {
                self.cont = cont;
                return true;
            }
        }
        if pc == cl.prefix && pc as usize + 1 == cl.body.len() {
            if let Instr::Call(p, _) = &cl.body[pc as usize] {
                // A chain rule `H :- G.`: build G's arguments straight from
                // the head's bindings and call it with the caller's
                // continuation. No frame is needed (binarisation).
                let p: &Predicate = p;
                let mut areg = std::mem::take(&mut self.areg);
                areg.clear();
                for put in cl.chain.iter() {
                    let v = match *put {
                        Put::Slot(n) => self.slot(n),
                        Put::Fresh(n) => {
                            let v = self.heap.new_var();
                            self.set_slot(n, v);
                            v
                        }
                        Put::Const(c) => c,
                        Put::Build(t) => self.build(cl, t),
                    };
                    areg.push(v);
                }
                self.areg = areg;
                self.pending = Some(p as *const Predicate);
                self.next = cont;
                return true;
            }
        }
        // The frame's variables: the slots the head set (all of those
        // below `reset_from`, some above), a new variable for the rest.
        let base = self.heap.len() as u32;
        let set = (cl.reset_from as usize).min(nv);
        push_cells(&mut self.heap.cells, &self.slots[..set]);
        for n in set..nv {
            let s = self.slots[n];
            self.heap.cells.push(if is_unset(s) {
                Cell::Ref(base + n as u32)
            } else {
                s
            });
        }
        let idx = self.alloc_frame(Frame {
            clause: cl,
            vars: base,
            cut_b,
            cont,
        });
        self.cont = Cont { frame: idx, pc };
        true
    }

    /// Run the inline prefix of `cl`'s body ([`Clause::prefix`]) on the
    /// head's slots, without a frame: how far it got (the prefix's end,
    /// or an instruction that needs its builtin's call: an error, a case
    /// the inline form leaves to the call, the inference limit), or `None`
    /// when an instruction failed.
    #[inline(never)]
    fn run_prefix(&mut self, cl: &Clause, cut_b: u32) -> Option<u32> {
        let mut pc = 0;
        while pc < cl.prefix {
            match &cl.body[pc as usize] {
                Instr::Cut => self.cut_to(cut_b as usize),
                Instr::Fail => return None,
                Instr::Inline(op, base, _) => {
                    if self.inferences >= self.stop_at {
                        break;
                    }
                    // A type test of a variable the head set (`var(G), !,
                    // fail`, `nonvar(Y), Y = star(X), !`): read the slot,
                    // without the general inline form's set-up (a third
                    // of the prefix's cost in `meta_qsort`).
                    if op.is_type_test() {
                        if let Cell::Ref(n) = cl.template_cell(*base) {
                            let s = self.slot(n);
                            if !is_unset(s) {
                                self.inferences += 1;
                                if !op.test(self.heap.deref(s)) {
                                    return None;
                                }
                                pc += 1;
                                continue;
                            }
                        }
                    }
                    let ok = self.inline::<false>(*op, cl, *base, 0);
                    let Some(ok) = ok else {
                        break;
                    };
                    self.inferences += 1;
                    if !ok {
                        return None;
                    }
                }
                _ => break,
            }
            pc += 1;
        }
        Some(pc)
    }

    /// Call a user predicate with the argument registers. `Ok(false)` on
    /// immediate failure.
    fn call_user(&mut self, mut pred: &Predicate, mut cont: Cont) -> PResult<bool> {
        loop {
            let clauses = self.clause_snapshot(pred);
            // SAFETY: the snapshot is kept alive by `self.pcache` until the next
            // `clause_snapshot` call, and nothing below calls it before the
            // clause is entered (a chain rule leaves its goal pending; the next
            // round of this loop takes a new snapshot once this one's clause is
            // no longer needed).
            let clauses: &database::ClauseList = unsafe { &*clauses };
            let kw = self.call_word();
            let gen = database::GENERATION.load(Ordering::Acquire);
            let Some(i) = clauses.find_word(kw, || self.call_key(), 0, |c| c.alive_at(gen)) else {
                if clauses.is_empty() && !pred.defined.load(Ordering::Relaxed) && !pred.is_dynamic()
                {
                    return self.unknown_procedure(pred);
                }
                return Ok(false);
            };
            let later = clauses.find_word(
                kw,
                || self.call_key(),
                i + 1,
                |c| c.alive_at(gen) && self.head_may_match(c),
            );
            let cut_b = self.cps.len() as u32;
            if let Some(j) = later {
                // The snapshot `clauses` points into is the cache's.
                self.push_cp(
                    CpKind::Clauses {
                        clauses: clauses as *const database::ClauseList,
                        next: j as u32,
                        gen,
                    },
                    cont,
                    pred.arity as usize,
                );
            }
            if !self.enter_clause(&clauses[i], cont, cut_b) {
                return Ok(false);
            }
            // A chain rule left its goal pending. A user predicate is called
            // here, as the run loop would call it, without the way back up
            // through it: the loop of a recursion like `app/3` stays in this
            // function. A native, or a poll that is due, goes back to the loop.
            let Some(p) = self.pending else {
                return Ok(true);
            };
            // SAFETY: predicates live as long as the database.
            let p: &Predicate = unsafe { &*p };
            if p.native.get().is_some() || self.polls.wrapping_add(1) & 0xfff == 0 {
                return Ok(true);
            }
            self.pending = None;
            self.polls = self.polls.wrapping_add(1);
            self.inferences += 1;
            if self.inferences > self.stop_at && !limit_exempt(p.name) {
                return Err(self.limit_exceeded());
            }
            pred = p;
            cont = self.next;
        }
    }

    /// Could the head of `cl` match the call in the argument registers? A
    /// shallow test of every argument (the principal functor, and for a list
    /// its first element too), used only to decide whether a later clause
    /// is worth a choicepoint: it gives SWI-Prolog's determinism for clauses
    /// told apart by another argument or inside a list (`name([world|S], S)`
    /// against `name([prolog|S], S)`), without its JIT indexes.
    fn head_may_match(&self, cl: &Clause) -> bool {
        if cl.matches_any || self.areg.len() < cl.arity as usize {
            return true;
        }
        let heap = &self.heap;
        // A subterm against a dereferenced heap cell.
        let sub = |s: Sub, h: Cell| match (s, h) {
            (_, Cell::Ref(_)) | (Sub::First(_) | Sub::Val(_), _) => true,
            (Sub::Const(c), h) => h == c,
            (Sub::Tmpl(Cell::Cmp(i)), Cell::Cmp(j)) => {
                cl.template_cell(i) == heap.cells[j as usize]
            }
            (Sub::Tmpl(Cell::Lst(_)), Cell::Lst(_)) => true,
            (Sub::Tmpl(Cell::Cmp(_) | Cell::Lst(_)), _) => false,
            _ => true,
        };
        cl.head_ops.iter().all(|op| match *op {
            HeadOp::First(..) | HeadOp::Val(..) | HeadOp::Tmpl(..) => true,
            HeadOp::Const(a, c) => sub(Sub::Const(c), heap.deref(self.reg(a))),
            HeadOp::List(a, s0, _) => match heap.deref(self.reg(a)) {
                Cell::Ref(_) => true,
                Cell::Lst(j) => sub(s0, heap.deref(heap.cells[j as usize])),
                _ => false,
            },
            HeadOp::Struct(a, f, _) => match heap.deref(self.reg(a)) {
                Cell::Ref(_) => true,
                Cell::Cmp(j) => heap.cells[j as usize] == f,
                _ => false,
            },
        })
    }

    /// The clause list of `pred` as this engine last saw it, refreshed when
    /// the predicate has changed since. Cheaper than loading the shared
    /// `ArcSwap` on every call: one atomic load of the version.
    #[inline]
    fn clause_snapshot(&mut self, pred: &Predicate) -> *const database::ClauseList {
        let id = pred.id as usize;
        let v = pred.version.load(Ordering::Acquire);
        if let Some((at, Some(a))) = self.pcache.get(id) {
            if *at == v {
                return Arc::as_ptr(a);
            }
        }
        self.refresh_snapshot(pred, v)
    }

    /// [`Machine::clause_snapshot`] when the cache has no snapshot of
    /// `pred` at version `v`.
    #[cold]
    #[inline(never)]
    fn refresh_snapshot(&mut self, pred: &Predicate, v: u64) -> *const database::ClauseList {
        let id = pred.id as usize;
        if id >= self.pcache.len() {
            self.pcache.resize(id + 1, (u64::MAX, None));
        }
        let fresh = pred.clauses.load_full();
        let ptr = Arc::as_ptr(&fresh);
        // The old snapshot may still hold the clause of a running frame or
        // a choicepoint's alternatives: it is retired, not dropped.
        let old = std::mem::replace(&mut self.pcache[id], (v, Some(fresh)));
        if let Some(old) = old.1 {
            self.keep.retired.push(old);
            self.note_kept();
        }
        ptr
    }

    fn unknown_procedure(&mut self, pred: &Predicate) -> PResult<bool> {
        let flag = self
            .db
            .flags
            .read()
            .map(|f| f.unknown)
            .unwrap_or(atoms::FAIL);
        if flag.name() == "fail" {
            return Ok(false);
        }
        if flag.name() == "warning" {
            // ISO 7.11.2.4: a warning, then failure.
            let name = crate::term::write::quoted_name(pred.name.name());
            let text = format!("Warning: Unknown procedure: {name}/{}\n", pred.arity);
            match self.db.warn.get() {
                Some(warn) => warn(self, &text),
                None => eprint!("{text}"),
            }
            return Ok(false);
        }
        self.cur_pred = (pred.name, pred.arity);
        Err(PrologError::Existence(
            atoms::PROCEDURE,
            Culprit::Indicator(pred.name, pred.arity),
        ))
    }

    /// Dispatch a call of `pred` with the argument registers, continuing with
    /// `cont`. `Ok(false)` means the call failed at once. A native that
    /// meta-calls a plain goal leaves it in `pending` for the run loop.
    fn dispatch(&mut self, pred: &Predicate, cont: Cont) -> PResult<bool> {
        self.inferences += 1;
        if self.inferences > self.stop_at && !limit_exempt(pred.name) {
            return Err(self.limit_exceeded());
        }
        let Some(nat) = pred.native.get() else {
            return self.call_user(pred, cont);
        };
        self.cur_pred = (pred.name, pred.arity);
        self.next = cont;
        let mut args = std::mem::take(&mut self.areg);
        let r = match nat.func {
            NativeFn::Det(f) => f(self, &args),
            NativeFn::NonDet(f) => {
                // The choicepoint is made before the first call so that
                // backtracking into the native undoes what its first answer
                // bound (and cuts away the cells it built).
                self.areg = std::mem::take(&mut args);
                let idx = self.cps.len();
                self.push_cp(
                    CpKind::Native {
                        pred,
                        func: f,
                        state: None,
                    },
                    cont,
                    pred.arity as usize,
                );
                args = std::mem::take(&mut self.areg);
                let mut st = None;
                let r = f(self, &args, &mut st);
                if let (Ok(true), Some(s)) = (&r, st) {
                    if let Some(CpKind::Native { state, .. }) =
                        self.cps.get_mut(idx).map(|c| &mut c.kind)
                    {
                        *state = Some(s);
                    }
                    if self.pending.is_none() {
                        self.areg = args;
                    }
                    self.cont = self.next;
                    return Ok(true);
                }
                // A deterministic exit: drop the choicepoint and the trail
                // entries it made necessary (for cells younger than the
                // choicepoint below it), as a call without one would have.
                let trail_mark = self
                    .cps
                    .get(idx)
                    .map_or(self.trail.len(), |c| c.trail_top as usize);
                self.cut_to(idx);
                self.tidy_trail(trail_mark);
                r
            }
        };
        if self.pending.is_none() {
            self.areg = args;
        }
        match r {
            Ok(true) => {
                self.cont = self.next;
                Ok(true)
            }
            Ok(false) => {
                self.pending = None;
                Ok(false)
            }
            Err(e) => {
                self.pending = None;
                Err(e)
            }
        }
    }

    /// From a native: call `goal` (a heap term) next, as `call/1` does (cut
    /// inside is local), continuing with `self.next` afterwards.
    pub fn meta_call(&mut self, goal: Cell) -> PResult<()> {
        let g = self.deref(goal);
        let (name, arity, args) = match g {
            Cell::Ref(_) => return Err(PrologError::Instantiation),
            Cell::Atom(a) => (a, 0, 0),
            Cell::Cmp(_) | Cell::Lst(_) => match self.heap.functor_of(g) {
                Some(x) => x,
                None => return Err(PrologError::type_err("callable", g)),
            },
            _ => return Err(PrologError::type_err("callable", g)),
        };
        let control = matches!(
            (name.name(), arity),
            (",", 2)
                | (";", 2)
                | ("->", 2)
                | ("*->", 2)
                | ("\\+", 1)
                | ("!", 0)
                | ("|", 2)
                | (":", 2)
                | ("true", 0)
                | ("fail", 0)
                | ("false", 0)
        );
        if !control {
            let p = self.db.pred(name, arity);
            self.areg.clear();
            for k in 0..arity {
                let c = self.heap.cells[(args + k) as usize];
                self.areg.push(c);
            }
            self.pending = Some(Arc::as_ptr(&p));
            return Ok(());
        }
        check_callable_body(&self.heap, g)?;
        let (clause, vars) = compile::compile_goal(&self.heap, &self.db, g)?;
        let next = self.next;
        self.next = self.push_goal_frame(Arc::new(clause), &vars, next);
        Ok(())
    }

    /// From a native: `catch(Goal, Catcher, Recovery)`.
    pub fn catch_call(&mut self, goal: Cell, catcher: Cell, recovery: Cell) -> PResult<()> {
        let idx = self.cps.len();
        let next = self.next;
        self.areg.clear();
        self.areg.push(catcher);
        self.areg.push(recovery);
        self.push_cp(CpKind::Catch { active: true }, next, 2);
        self.areg.clear();
        let exit = Arc::as_ptr(&self.catch_exit);
        self.next = self.push_frame_of(exit, &[Cell::Int(idx as i64)], next);
        self.meta_call(goal)
    }

    /// `'$catch_exit'(Index)`: the goal of the catch frame at `Index` exited.
    pub fn catch_exit(&mut self, idx: usize) {
        if idx + 1 == self.cps.len() {
            self.pop_cp();
        } else if let Some(cp) = self.cps.get_mut(idx) {
            if let CpKind::Catch { active } = &mut cp.kind {
                *active = false;
                self.trail.push(TrailEntry::CatchActive(idx as u32));
            }
        }
    }

    /// Disable the choicepoint at `idx` (soft-cut).
    fn soft_cut(&mut self, idx: usize) {
        if let Some(cp) = self.cps.get_mut(idx) {
            if matches!(cp.kind, CpKind::Alt { .. }) {
                cp.kind = CpKind::Disabled;
            }
        }
    }

    // ------------------------------------------------------------ running

    /// Run until the query is proved (`Ok(true)`), fails back to its barrier
    /// (`Ok(false)`) or raises an uncaught error.
    ///
    /// A panic in a native (a bug of envision, never the program's fault)
    /// is caught here and thrown as `error(system_error(Message), Name/Arity)`
    /// naming the predicate that was running, so that `catch/3` can handle it
    /// and the choicepoint it unwinds to restores the stacks.
    pub fn run(&mut self) -> PResult<bool> {
        loop {
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.run_inner()))
                .unwrap_or_else(|p| {
                    self.pending = None;
                    Err(PrologError::from_panic(p.as_ref()))
                });
            match r {
                Ok(b) => return Ok(b),
                Err(e) => {
                    if !self.throw(e)? {
                        return Ok(false);
                    }
                }
            }
        }
    }

    fn run_inner(&mut self) -> PResult<bool> {
        loop {
            if let Some(p) = self.pending.take() {
                // Chain rules and meta-calls arrive here: poll as a call
                // instruction does (Ctrl-C, garbage collection, limits).
                self.polls = self.polls.wrapping_add(1);
                // SAFETY: predicates live as long as the database.
                let p = unsafe { &*p };
                if self.poll_due() && !limit_exempt(p.name) {
                    // The pending call's arguments are in the registers,
                    // which the collector treats as roots.
                    self.poll()?;
                }
                let next = self.next;
                if !self.dispatch(p, next)? && !self.backtrack()? {
                    return Ok(false);
                }
                continue;
            }
            if self.cont.frame == DONE {
                return Ok(true);
            }
            let f = self.cont.frame as usize;
            let pc = self.cont.pc as usize;
            // SAFETY: the frame (and so its clause) stays alive while its
            // instruction is decoded; the clause is an `Arc` owned by the
            // frame, and a frame is only dropped by backtracking or frame
            // reuse, which happen after the arguments are built.
            let (cl, vars, parent, cut_b) = {
                let fr = &self.frames[f];
                (fr.clause, fr.vars, fr.cont, fr.cut_b)
            };
            let cl: &Clause = unsafe { &*cl };
            if pc >= cl.body.len() {
                self.cont = parent;
                continue;
            }
            match &cl.body[pc] {
                Instr::Call(p, base) => {
                    let p: &Predicate = p;
                    let p: *const Predicate = p;
                    // SAFETY: predicates live as long as the database.
                    if !self.call_instr(unsafe { &*p }, cl, *base, vars, f, pc, parent)? {
                        return Ok(false);
                    }
                }
                Instr::Cut => {
                    self.cut_to(cut_b as usize);
                    self.cont.pc += 1;
                }
                Instr::Alt(l) => {
                    let l = *l;
                    self.push_cp(
                        CpKind::Alt {
                            frame: f as u32,
                            pc: l,
                        },
                        Cont::DONE,
                        0,
                    );
                    self.cont.pc += 1;
                }
                Instr::Jump(l) => self.cont.pc = *l,
                Instr::MarkCp(v) => {
                    let a = vars + v;
                    let h = self.cps.len() as i64;
                    self.bind(a, Cell::Int(h));
                    self.cont.pc += 1;
                }
                Instr::CutTo(v, keep) => {
                    if let Cell::Int(h) = self.heap.deref(Cell::Ref(vars + v)) {
                        self.cut_to(h as usize + *keep as usize);
                    }
                    self.cont.pc += 1;
                }
                Instr::SoftCut(v) => {
                    if let Cell::Int(h) = self.heap.deref(Cell::Ref(vars + v)) {
                        self.soft_cut(h as usize);
                    }
                    self.cont.pc += 1;
                }
                Instr::Fail => {
                    if !self.backtrack()? {
                        return Ok(false);
                    }
                }
                Instr::Inline(op, base, p) => {
                    let (op, base) = (*op, *base);
                    // An inference, as the call it stands for; at the limit
                    // the call raises it.
                    let ok = if self.inferences < self.stop_at {
                        self.inline::<true>(op, cl, base, vars)
                    } else {
                        None
                    };
                    let Some(ok) = ok else {
                        // The builtin's own call, for the cases the inline
                        // form leaves to it.
                        let p: &Predicate = p;
                        let p: *const Predicate = p;
                        // SAFETY: predicates live as long as the database.
                        if !self.call_instr(unsafe { &*p }, cl, base, vars, f, pc, parent)? {
                            return Ok(false);
                        }
                        continue;
                    };
                    self.inferences += 1;
                    // The poll comes after: the collector moves the frame's
                    // variables, read above.
                    self.polls = self.polls.wrapping_add(1);
                    if self.poll_due() {
                        self.poll()?;
                    }
                    if ok {
                        self.cont.pc += 1;
                    } else if !self.backtrack()? {
                        return Ok(false);
                    }
                }
            }
        }
    }

    /// Call instruction `pc` of frame `f`'s clause `cl`: `p` with the
    /// arguments at template cell `base`, continuing with the next
    /// instruction, or with `parent` after the last. `Ok(false)` when it
    /// failed and nothing is left to backtrack to.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn call_instr(
        &mut self,
        p: &Predicate,
        cl: &Clause,
        base: u32,
        vars: u32,
        f: usize,
        pc: usize,
        parent: Cont,
    ) -> PResult<bool> {
        let n = p.arity as usize;
        self.areg.clear();
        self.areg.reserve(n);
        for k in 0..n {
            let t = cl.template_cell(base + k as u32);
            let v = self.frame_arg(cl, t, vars);
            // SAFETY: room for `n` cells was reserved above and
            // building an argument never touches the registers.
            unsafe {
                self.areg.as_mut_ptr().add(k).write(v);
                self.areg.set_len(k + 1);
            }
        }
        let next = if pc + 1 == cl.body.len() {
            parent
        } else {
            Cont {
                frame: f as u32,
                pc: pc as u32 + 1,
            }
        };
        self.polls = self.polls.wrapping_add(1);
        // Not before a native that puts an outer limit back: an error from
        // the poll (memory, Ctrl-C) would leave the inner limit in force.
        // The next call polls instead.
        if self.poll_due() && !limit_exempt(p.name) {
            self.poll()?;
        }
        Ok(self.dispatch(p, next)? || self.backtrack()?)
    }

    /// Run an inline builtin ([`Inline`]) over the arguments at template
    /// cell `base` of `cl` (a frame's clause, its variables at `vars`):
    /// whether it succeeded, or `None` for a case it leaves to the
    /// builtin's call (which then raises any error).
    #[inline(always)]
    ///
    /// With `FRAME` false the clause's variables are the head's slots (the
    /// inline prefix of a body that `enter_clause` runs without a frame).
    fn inline<const FRAME: bool>(
        &mut self,
        op: Inline,
        cl: &Clause,
        base: u32,
        vars: u32,
    ) -> Option<bool> {
        use crate::library::arith_preds::fast_eval_template;
        // A function, not a closure: the closure was not inlined.
        #[inline(always)]
        fn arg<const FRAME: bool>(m: &mut Machine, cl: &Clause, at: u32, vars: u32) -> Cell {
            let t = cl.template_cell(at);
            if FRAME {
                m.frame_arg(cl, t, vars)
            } else {
                match t {
                    Cell::Ref(n) => m.var_of(n),
                    Cell::Atom(_) | Cell::Int(_) | Cell::Flt(_) => t,
                    _ => m.build_in::<false>(cl, t, 0),
                }
            }
        }
        // An output argument: with `FRAME` false, a variable met here first
        // (its slot unset) takes the value itself, as WAM's get_variable
        // does, instead of a new heap variable bound to it that the frame
        // made after the prefix would reach through one more reference.
        #[inline(always)]
        fn out<const FRAME: bool>(
            m: &mut Machine,
            cl: &Clause,
            at: u32,
            vars: u32,
            value: Cell,
        ) -> bool {
            if !FRAME {
                if let Cell::Ref(n) = cl.template_cell(at) {
                    if is_unset(m.slot(n)) {
                        m.set_slot(n, value);
                        return true;
                    }
                }
            }
            let a = arg::<FRAME>(m, cl, at, vars);
            m.unify(a, value)
        }
        // Arithmetic reads its expressions from the template, unbuilt.
        let eval = |m: &Machine, k: u32| {
            fast_eval_template::<FRAME>(m, cl, cl.template_cell(base + k), vars)
        };
        match op {
            Inline::Is => {
                let v = eval(self, 1)?;
                return Some(out::<FRAME>(self, cl, base, vars, Cell::Int(v)));
            }
            Inline::Lt | Inline::Gt | Inline::Le | Inline::Ge | Inline::ArEq | Inline::ArNe => {
                let x = eval(self, 0)?;
                let y = eval(self, 1)?;
                return Some(match op {
                    Inline::Lt => x < y,
                    Inline::Gt => x > y,
                    Inline::Le => x <= y,
                    Inline::Ge => x >= y,
                    Inline::ArEq => x == y,
                    _ => x != y,
                });
            }
            _ => {}
        }
        if op == Inline::Unify && !FRAME {
            // `X = T` with `X` met first: `X` is `T`, built (unless building
            // `T` made `X`, as in `X = f(X)`).
            if let Cell::Ref(n) = cl.template_cell(base) {
                if is_unset(self.slot(n)) {
                    let b = arg::<FRAME>(self, cl, base + 1, vars);
                    return Some(out::<FRAME>(self, cl, base, vars, b));
                }
            }
        }
        let a = arg::<FRAME>(self, cl, base, vars);
        Some(match op {
            Inline::Unify => {
                let b = arg::<FRAME>(self, cl, base + 1, vars);
                self.unify(a, b)
            }
            Inline::Same | Inline::NotSame => {
                let b = arg::<FRAME>(self, cl, base + 1, vars);
                (unify::compare(&self.heap, a, b) == std::cmp::Ordering::Equal)
                    == (op == Inline::Same)
            }
            Inline::Arg => {
                let Cell::Int(i) = self.heap.deref(a) else {
                    return None;
                };
                let t = arg::<FRAME>(self, cl, base + 1, vars);
                let t = self.heap.deref(t);
                let (_, arity, first) = match t {
                    Cell::Cmp(_) | Cell::Lst(_) => self.heap.functor_of(t)?,
                    _ => return None,
                };
                if i < 1 || i > arity as i64 {
                    return None;
                }
                let x = self.heap.cell(first + i as u32 - 1);
                out::<FRAME>(self, cl, base + 2, vars, x)
            }
            Inline::Functor => {
                let t = self.heap.deref(a);
                if matches!(t, Cell::Ref(_)) {
                    return None;
                }
                let (name, arity) = match self.heap.functor_of(t) {
                    Some((f, n, _)) => (Cell::Atom(f), n as i64),
                    None => (t, 0),
                };
                out::<FRAME>(self, cl, base + 1, vars, name)
                    && out::<FRAME>(self, cl, base + 2, vars, Cell::Int(arity))
            }
            _ => op.test(self.heap.deref(a)),
        })
    }

    /// The ball of an exceeded limit: `time_limit_exceeded` once the
    /// deadline has passed, else `inference_limit_exceeded`. The limit is
    /// not lifted: every call but those of the handlers that put the outer
    /// limit back (`limit_exempt`) throws again, so that a goal that
    /// catches the ball and goes on is stopped at its next call.
    #[cold]
    pub fn limit_exceeded(&mut self) -> PrologError {
        let ball = if self.deadline_passed {
            "time_limit_exceeded"
        } else {
            "inference_limit_exceeded"
        };
        PrologError::Thrown(FlatTerm::atomic(Cell::Atom(Atom::new(ball))))
    }

    /// The inference count at which the running call stops (`u64::MAX`:
    /// no limit).
    pub fn inference_limit(&self) -> u64 {
        self.inference_limit
    }

    /// Put an inference limit in force (an absolute count; `u64::MAX`: none).
    pub fn set_inference_limit(&mut self, limit: u64) {
        self.inference_limit = limit;
        self.update_stop();
    }

    /// The deadline of `call_with_time_limit/2`, if one is in force.
    pub fn deadline(&self) -> Option<std::time::Instant> {
        self.deadline
    }

    /// Put a deadline in force (or none).
    pub fn set_deadline(&mut self, deadline: Option<std::time::Instant>) {
        self.deadline = deadline;
        self.deadline_passed = deadline.is_some_and(|d| std::time::Instant::now() >= d);
        self.update_stop();
    }

    /// Look at the clock: has the deadline passed? (From here on every
    /// call throws `time_limit_exceeded`.)
    pub fn check_deadline(&mut self) -> bool {
        if !self.deadline_passed
            && self
                .deadline
                .is_some_and(|d| std::time::Instant::now() >= d)
        {
            self.deadline_passed = true;
            self.update_stop();
        }
        self.deadline_passed
    }

    fn update_stop(&mut self) {
        self.stop_at = if self.deadline_passed {
            0
        } else {
            self.inference_limit
        };
    }

    /// How many choicepoints there are (`call_with_inference_limit/3` tells
    /// a deterministic exit by it).
    pub fn choice_count(&self) -> usize {
        self.cps.len()
    }

    /// Make the next call poll (Ctrl-C, the deadline, memory): for a native
    /// that has just done much work in one step (an integer of a million
    /// bits), after which waiting for the usual 4,096 calls could mean
    /// waiting hours.
    #[inline]
    pub fn poll_soon(&mut self) {
        self.polls |= 0xfff;
    }

    /// Is a poll due at this call: every 4,096 calls, or once the heap has
    /// grown by [`POLL_HEAP_CELLS`] since the last poll. A native can build
    /// tens of megabytes in one call (a copy of a term that shares its
    /// subterms, unrolled), and a few calls of it would pass any stack limit
    /// long before the 4,096th call checked it.
    #[inline(always)]
    fn poll_due(&self) -> bool {
        self.polls & 0xfff == 0 || self.heap.cells.len() > self.poll_heap_at
    }

    /// Periodic checks: interrupts, limits, memory, garbage collection.
    fn poll(&mut self) -> PResult<()> {
        if self.interrupt.swap(false, Ordering::Relaxed) {
            return Err(PrologError::Thrown(FlatTerm::atomic(Cell::Atom(
                Atom::new("$aborted"),
            ))));
        }
        // A passed deadline is thrown by the next call or retry (not
        // here, where the call may be a handler's).
        self.check_deadline();
        if self.heap.len() > self.gc_threshold || self.heap.side_bytes() > self.gc_side_threshold {
            self.gc();
            let live = self.heap.len();
            self.gc_threshold = (live * 2).max(GC_MIN_CELLS);
            self.gc_side_threshold = (self.heap.side_bytes() * 2).max(GC_MIN_SIDE_BYTES);
        }
        let limit = self.stack_limit();
        if self.stack_used() > limit {
            self.gc();
            if self.stack_used() > limit {
                // No predicate is to blame: leave the context unbound.
                self.cur_pred = (atoms::EMPTY, 0);
                return Err(PrologError::Resource(Atom::new("memory")));
            }
        }
        self.poll_heap_at = self.heap.cells.len() + POLL_HEAP_CELLS;
        Ok(())
    }

    /// The atom of a text a program made (`atom_codes/2`, `atom_concat/3`,
    /// `term_to_atom/2`, `format/3` to an atom, ...): atoms are never freed,
    /// so the atom table, all engines' atoms together, may hold at most the
    /// `stack_limit` flag's bytes; a new atom past that is
    /// `resource_error(memory)`. (A program that quotes a term into an atom
    /// and recurses on it doubles the table at each level.)
    pub fn new_atom(&self, s: &str) -> PResult<Atom> {
        Atom::new_within(s, || self.stack_limit())
            .ok_or_else(|| PrologError::Resource(Atom::new("memory")))
    }

    /// The `stack_limit` flag, in bytes.
    pub fn stack_limit(&self) -> u64 {
        self.db
            .flags
            .read()
            .map(|f| f.stack_limit)
            .unwrap_or(1 << 30)
    }

    /// The bytes the `stack_limit` flag bounds: the heap (its cells, and
    /// the texts of its strings and digits of its big integers), frames,
    /// choicepoints, trail and the answers `findall/3` has collected so far
    /// (which live off the heap until the bag is made a list; a bag an
    /// exception abandoned, its choicepoint gone, is not counted).
    pub fn stack_used(&self) -> u64 {
        let bags: usize = self
            .bags
            .iter()
            .filter(|b| b.cp_height < self.cps.len())
            .map(|b| b.cells)
            .sum();
        ((self.heap.len() + bags) * std::mem::size_of::<Cell>()
            + self.frames.len() * std::mem::size_of::<Frame>()
            + self.cps.len() * std::mem::size_of::<ChoicePoint>()
            + self.trail.len() * std::mem::size_of::<TrailEntry>()) as u64
            + self.heap.side_bytes()
    }

    // ----------------------------------------------------------- errors

    /// The ISO error term for `e` on the heap.
    pub fn error_term(&mut self, e: &PrologError) -> Cell {
        let (name, arity) = self.cur_pred;
        let culprit = |m: &mut Machine, c: &Culprit| -> Cell {
            match c {
                Culprit::Cell(c) => *c,
                Culprit::Flat(f) => {
                    let mut v = Vec::new();
                    copy::materialize(&mut m.heap, f, &mut v)
                }
                Culprit::Indicator(n, a) => m
                    .heap
                    .compound(atoms::SLASH, &[Cell::Atom(*n), Cell::Int(*a as i64)]),
                Culprit::Atom(a) => Cell::Atom(*a),
            }
        };
        let formal = match e {
            PrologError::Instantiation => Cell::Atom(atoms::INSTANTIATION_ERROR),
            PrologError::Type(t, c) => {
                let c = culprit(self, c);
                self.heap.compound(atoms::TYPE_ERROR, &[Cell::Atom(*t), c])
            }
            PrologError::Domain(t, c) => {
                let c = culprit(self, c);
                self.heap
                    .compound(atoms::DOMAIN_ERROR, &[Cell::Atom(*t), c])
            }
            PrologError::Existence(t, c) => {
                let c = culprit(self, c);
                self.heap
                    .compound(atoms::EXISTENCE_ERROR, &[Cell::Atom(*t), c])
            }
            PrologError::Permission(a, t, c) => {
                let c = culprit(self, c);
                self.heap.compound(
                    atoms::PERMISSION_ERROR,
                    &[Cell::Atom(*a), Cell::Atom(*t), c],
                )
            }
            PrologError::Representation(a) => self
                .heap
                .compound(atoms::REPRESENTATION_ERROR, &[Cell::Atom(*a)]),
            PrologError::Evaluation(a) => self
                .heap
                .compound(atoms::EVALUATION_ERROR, &[Cell::Atom(*a)]),
            PrologError::Resource(a) => {
                self.heap.compound(atoms::RESOURCE_ERROR, &[Cell::Atom(*a)])
            }
            PrologError::Syntax(m) => {
                let a = Cell::Atom(Atom::new(m));
                self.heap.compound(atoms::SYNTAX_ERROR, &[a])
            }
            PrologError::Uninstantiation(c) => {
                let c = culprit(self, c);
                self.heap.compound(Atom::new("uninstantiation_error"), &[c])
            }
            PrologError::System(msg) => {
                let a = Cell::Atom(Atom::new(msg));
                self.heap.compound(Atom::new("system_error"), &[a])
            }
            PrologError::Thrown(f) => {
                let mut v = Vec::new();
                return copy::materialize(&mut self.heap, f, &mut v);
            }
            PrologError::Halt(n) => {
                return self.heap.compound(atoms::HALT, &[Cell::Int(*n as i64)]);
            }
        };
        let ctx = if name == atoms::EMPTY {
            self.heap.new_var()
        } else {
            self.heap
                .compound(atoms::SLASH, &[Cell::Atom(name), Cell::Int(arity as i64)])
        };
        self.heap.compound(atoms::ERROR, &[formal, ctx])
    }

    /// The error as an owned ball.
    pub fn error_ball(&mut self, e: &PrologError) -> FlatTerm {
        if let PrologError::Thrown(f) = e {
            return f.clone();
        }
        let t = self.error_term(e);
        copy::flat_of(&self.heap, t)
    }

    /// Unwind to the innermost active `catch/3` whose catcher unifies with
    /// the ball, and continue with its recovery; `Err` if none does before
    /// the current query's barrier.
    fn throw(&mut self, e: PrologError) -> PResult<bool> {
        if let PrologError::Halt(_) = e {
            return Err(e);
        }
        let mut ball = self.error_ball(&e);
        // Handles in the ball outlive the backtracking that unwinding does;
        // each throw is balanced by one `Returned` or one `Dropped`.
        self.handles_escape(&ball, handles::Escape::Carried);
        let mut aborted = matches!(ball.root(), Cell::Atom(a) if a.name() == "$aborted");
        loop {
            let Some(i) = self.cps.len().checked_sub(1) else {
                self.handles_escape(&ball, handles::Escape::Dropped);
                return Err(PrologError::Thrown(ball));
            };
            match self.cps[i].kind {
                CpKind::Barrier => {
                    self.handles_escape(&ball, handles::Escape::Dropped);
                    return Err(PrologError::Thrown(ball));
                }
                CpKind::Catch { active: true } if !aborted => {
                    self.restore(i);
                    let ab = self.cps[i].args_base as usize;
                    let (catcher, recovery) = (self.argstack[ab], self.argstack[ab + 1]);
                    let cont = self.cps[i].cont;
                    self.pop_cp();
                    let mark = self.trail.len();
                    let mut v = Vec::new();
                    let b = copy::materialize(&mut self.heap, &ball, &mut v);
                    if self.unify(catcher, b) {
                        // The ball's copy is on the heap again.
                        self.handles_escape(&ball, handles::Escape::Returned);
                        self.next = cont;
                        self.cur_pred = (atoms::CATCH, 3);
                        match self.meta_call(recovery) {
                            Ok(()) => {
                                if self.pending.is_none() {
                                    self.cont = self.next;
                                }
                                return Ok(true);
                            }
                            // A recovery that cannot start (a variable, a
                            // number) raises its error to the catches
                            // outside this one.
                            Err(e) => {
                                self.pending = None;
                                ball = self.error_ball(&e);
                                self.handles_escape(&ball, handles::Escape::Carried);
                                aborted =
                                    matches!(ball.root(), Cell::Atom(a) if a.name() == "$aborted");
                                continue;
                            }
                        }
                    }
                    self.undo_trail(mark);
                }
                _ => self.pop_cp(),
            }
        }
    }

    // ------------------------------------------------------------ queries

    /// Start proving `goal` as a (sub)query. Returns whether it succeeded;
    /// more answers with [`Machine::next_solution`]; always finish with
    /// [`Machine::end_query`].
    pub fn start_query(&mut self, goal: Cell) -> PResult<bool> {
        let areg = std::mem::take(&mut self.areg);
        self.saved.push(Saved {
            cont: self.cont,
            next: self.next,
            areg,
            barrier: self.cps.len(),
        });
        self.push_cp(CpKind::Barrier, Cont::DONE, 0);
        self.next = Cont::DONE;
        self.cur_pred = (atoms::CALL, 1);
        if let Err(e) = self.meta_call(goal) {
            self.pending = None;
            return match self.throw(e) {
                Ok(true) => self.run(),
                Ok(false) => Ok(false),
                Err(e) => Err(e),
            };
        }
        if self.pending.is_none() {
            self.cont = self.next;
        }
        self.run()
    }

    fn backtrack_or_throw(&mut self) -> PResult<bool> {
        match self.backtrack() {
            Ok(b) => Ok(b),
            Err(e) => self.throw(e),
        }
    }

    /// Look for the next answer of the current query.
    pub fn next_solution(&mut self) -> PResult<bool> {
        if !self.backtrack_or_throw()? {
            return Ok(false);
        }
        self.run()
    }

    /// Finish the current (sub)query: drop its choicepoints and restore the
    /// registers of whatever was running before. Bindings it made stay.
    pub fn end_query(&mut self) {
        if let Some(s) = self.saved.pop() {
            self.cut_to(s.barrier);
            self.cont = s.cont;
            self.next = s.next;
            self.areg = s.areg;
        }
    }

    /// Prove `goal` once (a directive, an initialization goal). Bindings are
    /// kept; choicepoints are dropped. The garbage collector may run: a
    /// caller that holds heap cells across this call must keep them in
    /// [`Machine::roots`] and read them back from there.
    pub fn solve_once(&mut self, goal: Cell) -> PResult<bool> {
        let r = self.start_query(goal);
        self.end_query();
        r
    }

    /// Forget every query in progress, nested ones included, and empty the
    /// stacks: after a panic in a native, the toplevel starts afresh.
    pub fn hard_reset(&mut self) {
        self.saved.clear();
        self.pending = None;
        self.roots.clear();
        self.reset();
    }

    /// Undo everything done since the machine was idle: used by the toplevel
    /// between queries so that the heap does not grow.
    pub fn reset(&mut self) {
        if self.saved.is_empty() {
            self.undo_trail(0);
            self.trail.clear();
            self.cps.clear();
            self.argstack.clear();
            self.frames.clear();
            // No frame or choicepoint is left to point at what it held.
            self.keep.retired.clear();
            self.keep.held.clear();
            self.keep.sweep_at = KEEP_MIN;
            self.heap.clear();
            self.poll_heap_at = POLL_HEAP_CELLS;
            self.hb = 0;
            // Bags an exception abandoned: their carried handles are
            // dropped (the trail above has been undone already).
            for b in std::mem::take(&mut self.bags) {
                for t in &b.answers {
                    self.handles_escape(t, handles::Escape::Dropped);
                }
            }
            self.cont = Cont::DONE;
            self.next = Cont::DONE;
            // No limit outlives the queries that set it.
            self.set_inference_limit(u64::MAX);
            self.set_deadline(None);
        }
    }
}

/// Append `src` to `dst`: `extend_from_slice` with the short copies
/// (a call's registers, a frame's variables) made inline. The library's
/// `memcpy`, which `extend_from_slice` and any copying loop become, was
/// about 2.5 % of `browse`, `boyer` and `serialise` (perf), most of it the
/// cost of calling it for a few cells.
#[inline(always)]
fn push_cells(dst: &mut Vec<Cell>, src: &[Cell]) {
    #[inline(always)]
    fn fixed<const N: usize>(dst: &mut Vec<Cell>, src: &[Cell]) {
        let len = dst.len();
        dst.reserve(N);
        // SAFETY: `src` holds N cells (the caller matched its length),
        // room for N more was reserved, and the two do not overlap (`dst`
        // is borrowed mutably).
        unsafe {
            std::ptr::copy_nonoverlapping(src.as_ptr(), dst.as_mut_ptr().add(len), N);
            dst.set_len(len + N);
        }
    }
    match src.len() {
        0 => {}
        1 => dst.push(src[0]),
        2 => fixed::<2>(dst, src),
        3 => fixed::<3>(dst, src),
        4 => fixed::<4>(dst, src),
        5 => fixed::<5>(dst, src),
        6 => fixed::<6>(dst, src),
        _ => dst.extend_from_slice(src),
    }
}

/// The natives that run whatever the limits: the handlers and restorers of
/// `call_with_inference_limit/3` and `call_with_time_limit/2`
/// (`library/limits.rs`), which put the outer limit back.
#[cold]
fn limit_exempt(name: Atom) -> bool {
    matches!(
        name.name(),
        "$cwil_ball" | "$ctl_ball" | "$set_inference_limit" | "$set_time_deadline"
    )
}

/// ISO 7.6.2: a goal whose body contains a number (at a goal position) is
/// not callable, raised before anything runs.
fn check_callable_body(heap: &Heap, g: Cell) -> PResult<()> {
    let mut work = vec![g];
    // A cyclic control structure (`G = (a, G), call(G)`) has no end: past
    // this many goals it is a resource error, not a hang.
    let mut budget = MAX_BODY_GOALS;
    while let Some(t) = work.pop() {
        budget = budget
            .checked_sub(1)
            .ok_or(PrologError::Resource(Atom::new("memory")))?;
        let t = heap.deref(t);
        match t {
            Cell::Ref(_) | Cell::Atom(_) => {}
            Cell::Cmp(_) | Cell::Lst(_) => {
                if let Some((f, n, a)) = heap.functor_of(t) {
                    let ctl = matches!(
                        (f.name(), n),
                        (",", 2) | (";", 2) | ("->", 2) | ("*->", 2) | ("|", 2)
                    );
                    if ctl {
                        work.push(heap.cell(a));
                        work.push(heap.cell(a + 1));
                    }
                }
            }
            _ => {
                return Err(PrologError::Type(
                    atoms::CALLABLE,
                    Culprit::Flat(copy::flat_of(heap, g)),
                ))
            }
        }
    }
    Ok(())
}

impl Machine {
    /// Throw away the heap above `heap_mark` and the trail entries that
    /// point there, after a piece of work (a clause being loaded) whose terms
    /// nothing older can reference. Only valid when no choicepoint was made
    /// above the mark and is still alive.
    pub fn discard_above(&mut self, heap_mark: usize, trail_mark: usize) {
        if self
            .cps
            .last()
            .is_some_and(|c| c.heap_top as usize > heap_mark)
        {
            return;
        }
        let from = trail_mark.min(self.trail.len());
        let kept: Vec<TrailEntry> = self
            .trail
            .drain(from..)
            .filter(|e| {
                !matches!(e, TrailEntry::Bind(a) | TrailEntry::Assign(a, _)
                    if *a as usize >= heap_mark)
            })
            .collect();
        self.trail.extend(kept);
        self.heap.cells.truncate(heap_mark);
    }

    /// Bytes in use on the stacks, for `statistics/2`: (heap, frames and
    /// choicepoints, trail).
    pub fn stack_bytes(&self) -> (usize, usize, usize) {
        (
            self.heap.len() * std::mem::size_of::<Cell>(),
            self.frames.len() * std::mem::size_of::<Frame>()
                + self.cps.len() * std::mem::size_of::<ChoicePoint>(),
            self.trail.len() * std::mem::size_of::<TrailEntry>(),
        )
    }

    /// Trail height (for [`Machine::discard_above`]).
    pub fn trail_len(&self) -> usize {
        self.trail.len()
    }
}

impl Machine {
    /// Does the current query have choicepoints left (so that asking for
    /// another answer may find one)?
    pub fn query_has_alternatives(&self) -> bool {
        let base = self.saved.last().map_or(0, |s| s.barrier + 1);
        self.cps[base.min(self.cps.len())..].iter().any(|c| {
            matches!(
                c.kind,
                CpKind::Clauses { .. } | CpKind::Alt { .. } | CpKind::Native { .. }
            )
        })
    }
}
