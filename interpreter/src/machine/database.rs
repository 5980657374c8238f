//! The program: predicates, their clauses, and the registry of natives.
//!
//! One `Database` is shared (behind an `Arc`) by every engine of a process, so
//! that a projection can run its own engine on another thread over the same
//! knowledge base. Reads are lock-free on the hot path: a predicate object is
//! created once and never replaced, and its clause list is an `ArcSwap` of an
//! immutable vector. A call takes a snapshot of that vector, which is exactly
//! ISO's logical update view (7.5.4): clauses asserted or retracted while a
//! call is running are not seen by it. Writers (assert, retract, consult)
//! build a new snapshot and swap it in.
//!
//! A snapshot is a [`ClauseList`]: a window on a shared buffer that has
//! room at both ends, so that `assertz/1` and `asserta/1` (and `retract/1`
//! of the first clause) make a new snapshot in amortised constant time
//! instead of copying the whole list: asserting 100,000 facts is linear.

use super::compile::{Clause, Key};
use super::index::{ArgIndex, INDEX_MIN};
use super::Machine;
use crate::machine::error::PResult;
use crate::reader::{OpTable, Quotes};
use crate::term::{Atom, Cell, FlatTerm};
use arc_swap::ArcSwap;
use rustc_hash::{FxHashMap, FxHashSet};
use std::any::Any;
use std::cell::UnsafeCell;
use std::mem::MaybeUninit;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock, RwLock};

/// The storage behind clause snapshots: slots of which `lo..hi` hold
/// clauses. A slot is written once, by a writer holding the predicate's
/// write lock, and only just outside `lo..hi`, where no snapshot looks;
/// the slots a snapshot covers are never written again, so readers share
/// them without locks.
struct ClauseBuf {
    slots: Box<[UnsafeCell<MaybeUninit<Arc<Clause>>>]>,
    lo: AtomicUsize,
    hi: AtomicUsize,
    /// The first-argument index of slots `lo..hi`, built by the first call
    /// that wants it. Its lock also orders a writer's slot write against
    /// the build, so that no clause is left out of it.
    index: RwLock<Option<ArgIndex>>,
}

// SAFETY: the slots hold `Arc<Clause>` (Send and Sync). Every write goes to
// a slot outside `lo..hi` under the predicate's write lock, and readers
// only read slots inside the window of a snapshot, which lies in `lo..hi`
// and was published through the `ArcSwap` (release/acquire).
unsafe impl Sync for ClauseBuf {}
// SAFETY: as above; the buffer owns its initialised slots.
unsafe impl Send for ClauseBuf {}

impl Drop for ClauseBuf {
    fn drop(&mut self) {
        let (lo, hi) = (*self.lo.get_mut(), *self.hi.get_mut());
        for s in &mut self.slots[lo..hi] {
            // SAFETY: slots lo..hi are initialised, and dropped once here.
            unsafe { s.get_mut().assume_init_drop() };
        }
    }
}

/// An immutable snapshot of a predicate's clauses: it dereferences to a
/// slice. Making the snapshot with one more clause at either end, or one
/// clause less at either end, shares the storage and costs O(1) amortised;
/// other changes copy.
pub struct ClauseList {
    buf: Arc<ClauseBuf>,
    start: usize,
    len: usize,
}

impl Default for ClauseList {
    fn default() -> Self {
        ClauseList::with_room(&[], 0, 0)
    }
}

impl std::ops::Deref for ClauseList {
    type Target = [Arc<Clause>];
    fn deref(&self) -> &[Arc<Clause>] {
        if self.len == 0 {
            return &[];
        }
        // SAFETY: `start..start + len` lies in the buffer's initialised
        // window and those slots are never written while the buffer lives;
        // `UnsafeCell<MaybeUninit<T>>` has the layout of `T`.
        unsafe {
            std::slice::from_raw_parts(
                self.buf.slots.as_ptr().add(self.start) as *const Arc<Clause>,
                self.len,
            )
        }
    }
}

impl ClauseList {
    /// A fresh buffer holding `items`, with room for `front` clauses before
    /// and `back` after.
    fn with_room(items: &[Arc<Clause>], front: usize, back: usize) -> ClauseList {
        let cap = front + items.len() + back;
        let slots: Box<[UnsafeCell<MaybeUninit<Arc<Clause>>>]> = (0..cap)
            .map(|_| UnsafeCell::new(MaybeUninit::uninit()))
            .collect();
        for (i, c) in items.iter().enumerate() {
            // SAFETY: the buffer is not shared yet.
            unsafe { (*slots[front + i].get()).write(c.clone()) };
        }
        ClauseList {
            buf: Arc::new(ClauseBuf {
                slots,
                lo: AtomicUsize::new(front),
                hi: AtomicUsize::new(front + items.len()),
                index: RwLock::new(None),
            }),
            start: front,
            len: items.len(),
        }
    }

    /// A copy with fresh room on both sides.
    fn regrown(&self) -> ClauseList {
        ClauseList::with_room(self, self.len / 2 + 4, self.len + 8)
    }

    /// This snapshot with `c` added at the end (`front` false) or the front.
    /// Only called by a writer holding the predicate's write lock.
    fn with(&self, c: Arc<Clause>, front: bool) -> ClauseList {
        let b = &self.buf;
        let end = self.start + self.len;
        if front {
            if self.start == b.lo.load(Ordering::Acquire) && self.start > 0 {
                let i = self.start - 1;
                let mut ix = b.index.write().unwrap_or_else(|e| e.into_inner());
                if let Some(ix) = ix.as_mut() {
                    ix.add(i as u32, c.key, true);
                }
                // SAFETY: slot i is outside lo..hi, so no snapshot covers it,
                // and writers are serialised by the write lock.
                unsafe { (*b.slots[i].get()).write(c) };
                b.lo.store(i, Ordering::Release);
                return ClauseList {
                    buf: b.clone(),
                    start: i,
                    len: self.len + 1,
                };
            }
        } else if end == b.hi.load(Ordering::Acquire) && end < b.slots.len() {
            let mut ix = b.index.write().unwrap_or_else(|e| e.into_inner());
            if let Some(ix) = ix.as_mut() {
                ix.add(end as u32, c.key, false);
            }
            // SAFETY: as above, for slot `end`.
            unsafe { (*b.slots[end].get()).write(c) };
            b.hi.store(end + 1, Ordering::Release);
            return ClauseList {
                buf: b.clone(),
                start: self.start,
                len: self.len + 1,
            };
        }
        self.regrown().with(c, front)
    }

    /// The first clause at index `from` or later that a call with first
    /// argument key `key` can match and `accept` takes (it checks the
    /// generation, and whatever else the caller wants). A long list
    /// answers from its first-argument index, a short one by a scan.
    #[inline]
    pub fn find(
        &self,
        key: Key,
        from: usize,
        mut accept: impl FnMut(&Arc<Clause>) -> bool,
    ) -> Option<usize> {
        if self.len < INDEX_MIN || key == Key::Any {
            return (from..self.len).find(|&i| {
                let c = &self[i];
                c.key.matches(key) && accept(c)
            });
        }
        self.find_indexed(key, from, accept)
    }

    /// [`ClauseList::find`] with the call's key also as a word
    /// ([`Key::word`]): a short list is scanned comparing words, and the
    /// key itself is asked for only when the list's index answers.
    #[inline(always)]
    pub fn find_word(
        &self,
        kw: u64,
        key: impl FnOnce() -> Key,
        from: usize,
        mut accept: impl FnMut(&Arc<Clause>) -> bool,
    ) -> Option<usize> {
        if self.len < INDEX_MIN || kw == 0 {
            let cs: &[Arc<Clause>] = self;
            return cs.get(from..).and_then(|rest| {
                rest.iter()
                    .position(|c| Key::words_match(c.kw, kw) && accept(c))
                    .map(|i| i + from)
            });
        }
        self.find_indexed(key(), from, accept)
    }

    fn find_indexed(
        &self,
        key: Key,
        from: usize,
        mut accept: impl FnMut(&Arc<Clause>) -> bool,
    ) -> Option<usize> {
        let b = &self.buf;
        let ix = b.index.read().unwrap_or_else(|e| e.into_inner());
        let ix = match ix.as_ref() {
            Some(_) => ix,
            None => {
                drop(ix);
                let mut w = b.index.write().unwrap_or_else(|e| e.into_inner());
                if w.is_none() {
                    let (lo, hi) = (b.lo.load(Ordering::Acquire), b.hi.load(Ordering::Acquire));
                    // SAFETY: slots lo..hi are initialised and never written
                    // again; the index lock keeps writers from moving lo or
                    // hi while this reads them.
                    let keys =
                        (lo..hi).map(|i| unsafe { (*b.slots[i].get()).assume_init_ref() }.key);
                    *w = Some(ArgIndex::build(lo, keys));
                }
                drop(w);
                b.index.read().unwrap_or_else(|e| e.into_inner())
            }
        };
        let q = ix.as_ref()?.candidates(key);
        let lo = (self.start + from) as u32;
        let hi = (self.start + self.len) as u32;
        let first = q.partition_point(|&p| p < lo);
        for &p in q.range(first..) {
            if p >= hi {
                break;
            }
            let i = (p - self.start as u32) as usize;
            if accept(&self[i]) {
                return Some(i);
            }
        }
        None
    }

    /// Do two snapshots share their storage? Then an index into one is
    /// `start` apart from the same clause's index into the other.
    fn offset_in(&self, other: &ClauseList, i: usize) -> Option<usize> {
        if !Arc::ptr_eq(&self.buf, &other.buf) {
            return None;
        }
        let abs = other.start + i;
        (abs >= self.start && abs < self.start + self.len).then(|| abs - self.start)
    }

    /// This snapshot without the clause at index `i`.
    fn without(&self, i: usize) -> ClauseList {
        let cap = self.buf.slots.len();
        if (i == 0 || i + 1 == self.len) && (self.len * 4 > cap || cap <= 64) {
            let start = if i == 0 { self.start + 1 } else { self.start };
            return ClauseList {
                buf: self.buf.clone(),
                start,
                len: self.len - 1,
            };
        }
        // Copy, which also lets go of clauses removed before.
        let mut v: Vec<Arc<Clause>> = Vec::with_capacity(self.len);
        v.extend(self[..i].iter().cloned());
        v.extend(self[i + 1..].iter().cloned());
        ClauseList::with_room(&v, v.len() / 2 + 4, v.len() + 8)
    }
}

/// A deterministic native predicate: succeed (`Ok(true)`), fail, or raise.
pub type DetFn = fn(&mut Machine, &[Cell]) -> PResult<bool>;

/// A nondeterministic native predicate. It is first called with `None`; if it
/// succeeds and leaves a state in the option, the engine keeps a choicepoint
/// and calls it again with that state (and the same arguments) on
/// backtracking. It must keep heap references in the arguments, never in the
/// state, because the garbage collector moves heap cells.
pub type NonDetFn = fn(&mut Machine, &[Cell], &mut Option<Box<dyn Any + Send>>) -> PResult<bool>;

/// The code of a native.
#[derive(Clone, Copy)]
pub enum NativeFn {
    /// Deterministic.
    Det(DetFn),
    /// Nondeterministic, resumable.
    NonDet(NonDetFn),
}

/// One entry of a builtin table (one table per library file; see style.md).
pub struct Builtin {
    /// Predicate name.
    pub name: &'static str,
    /// Arity.
    pub arity: u32,
    /// The code.
    pub func: NativeFn,
    /// Argument modes as `help/1` prints them, e.g. `+atom, ?integer`.
    pub modes: &'static str,
    /// One line of documentation for `help/1`.
    pub doc: &'static str,
    /// Is this an ISO 13211-1 builtin?
    pub iso: bool,
}

/// A registered native with its documentation.
pub struct Native {
    /// The code.
    pub func: NativeFn,
    /// Modes for `help/1`.
    pub modes: &'static str,
    /// Doc line for `help/1`.
    pub doc: &'static str,
    /// ISO builtin?
    pub iso: bool,
}

/// A predicate: a name/arity with either native code or clauses.
pub struct Predicate {
    /// Name.
    pub name: Atom,
    /// Arity.
    pub arity: u32,
    /// The clauses, an immutable snapshot swapped on change.
    pub clauses: ArcSwap<ClauseList>,
    /// Native code, when this is a builtin.
    pub native: OnceLock<Native>,
    /// Declared `dynamic`.
    pub dynamic: AtomicBool,
    /// Has clauses or a declaration: calling it never raises an existence error.
    pub defined: AtomicBool,
    /// Declared `discontiguous`.
    pub discontiguous: AtomicBool,
    /// Defined by the prelude (a library predicate users may not redefine
    /// silently; listed by `predicate_property(P, built_in)`).
    pub library: AtomicBool,
    /// Writers serialise here so that two asserts do not lose each other.
    pub write_lock: Mutex<()>,
    /// A process-unique number, so that engines can cache per predicate in
    /// a plain vector.
    pub id: u32,
    /// Retracted clauses still in `clauses` (see [`GENERATION`]).
    pub dead: std::sync::atomic::AtomicUsize,
    /// Bumped after every change of `clauses`: an engine's cached snapshot
    /// is valid while the version it was taken at is current.
    pub version: AtomicU64,
}

/// The clause generation: bumped by every retract. A call remembers the
/// generation it started at and skips clauses retracted after it.
pub static GENERATION: AtomicU64 = AtomicU64::new(1);

/// Lists this short are copied on a retract from the middle; longer ones
/// keep the retracted clause in place until half of them are dead.
const LAZY_REMOVAL_MIN: usize = 32;

/// Source of predicate ids.
static NEXT_PRED_ID: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);

impl Predicate {
    fn new(name: Atom, arity: u32) -> Predicate {
        Predicate {
            name,
            arity,
            clauses: ArcSwap::from_pointee(ClauseList::default()),
            native: OnceLock::new(),
            dynamic: AtomicBool::new(false),
            defined: AtomicBool::new(false),
            discontiguous: AtomicBool::new(false),
            library: AtomicBool::new(false),
            write_lock: Mutex::new(()),
            id: NEXT_PRED_ID.fetch_add(1, Ordering::Relaxed),
            version: AtomicU64::new(0),
            dead: std::sync::atomic::AtomicUsize::new(0),
        }
    }

    fn publish(&self, v: Arc<ClauseList>) {
        self.clauses.store(v);
        self.version.fetch_add(1, Ordering::Release);
    }

    /// Is this a native (builtin) predicate?
    pub fn is_native(&self) -> bool {
        self.native.get().is_some()
    }

    /// Is it a builtin of either kind (native or library), which user code
    /// may not modify?
    pub fn is_builtin(&self) -> bool {
        self.is_native() || self.library.load(Ordering::Relaxed)
    }

    /// Is it dynamic?
    pub fn is_dynamic(&self) -> bool {
        self.dynamic.load(Ordering::Relaxed)
    }

    /// Add a clause at the end (`assertz`) or the front (`asserta`), in
    /// amortised constant time.
    pub fn add_clause(&self, c: Clause, front: bool) {
        let _g = self.write_lock.lock().unwrap_or_else(|e| e.into_inner());
        let old = self.clauses.load_full();
        self.publish(Arc::new(old.with(Arc::new(c), front)));
        self.defined.store(true, Ordering::Relaxed);
    }

    /// Add many clauses at the end at once (consult), without quadratic copying.
    pub fn add_clauses(&self, cs: Vec<Clause>) {
        let _g = self.write_lock.lock().unwrap_or_else(|e| e.into_inner());
        let mut cur = self.clauses.load_full();
        for c in cs {
            // Unpublished snapshots end at the buffer's tip, so each step
            // extends it in place.
            cur = Arc::new(cur.with(Arc::new(c), false));
        }
        self.publish(cur);
        self.defined.store(true, Ordering::Relaxed);
    }

    /// Remove one clause (by identity). Returns whether it was still there.
    pub fn remove_clause(&self, c: &Arc<Clause>) -> bool {
        self.remove_clause_found(c, None)
    }

    /// Remove one clause (by identity), found at index `at.1` of snapshot
    /// `at.0`: when that snapshot shares its storage with the current one
    /// the clause is located without a scan. Returns whether it was still
    /// there.
    pub fn remove_clause_found(&self, c: &Arc<Clause>, at: Option<(&ClauseList, usize)>) -> bool {
        let _g = self.write_lock.lock().unwrap_or_else(|e| e.into_inner());
        if c.erased.load(Ordering::Relaxed) {
            return false;
        }
        let old = self.clauses.load_full();
        let hint = at
            .and_then(|(snap, i)| old.offset_in(snap, i))
            .filter(|&i| Arc::ptr_eq(&old[i], c));
        let Some(i) = hint.or_else(|| old.iter().position(|x| Arc::ptr_eq(x, c))) else {
            return false;
        };
        // Calls from now on do not see it; calls already running still do.
        let g = GENERATION.fetch_add(1, Ordering::SeqCst) + 1;
        c.died.store(g, Ordering::Release);
        c.erased.store(true, Ordering::Relaxed);
        let n = old.len();
        if i == 0 || i + 1 == n || n <= LAZY_REMOVAL_MIN {
            // At either end (O(1)) or in a short list: remove it now, with
            // any retracted clauses it leaves at the ends.
            let mut cur = old.without(i);
            while !cur.is_empty() && cur[0].erased.load(Ordering::Relaxed) {
                cur = cur.without(0);
            }
            while !cur.is_empty() && cur[cur.len() - 1].erased.load(Ordering::Relaxed) {
                cur = cur.without(cur.len() - 1);
            }
            self.publish(Arc::new(cur));
            return true;
        }
        // From the middle of a long list: leave it in place (calls skip it
        // by generation) and compact once half the list is dead.
        let dead = self.dead.fetch_add(1, Ordering::Relaxed) + 1;
        if dead * 2 > n {
            let kept: Vec<Arc<Clause>> = old
                .iter()
                .filter(|x| !x.erased.load(Ordering::Relaxed))
                .cloned()
                .collect();
            let k = kept.len();
            self.dead.store(0, Ordering::Relaxed);
            self.publish(Arc::new(ClauseList::with_room(&kept, k / 2 + 4, k + 8)));
        }
        true
    }

    /// Remove the given clauses (by identity) in one pass; returns how many
    /// were still there.
    pub fn remove_clauses(&self, doomed: &[Arc<Clause>]) -> usize {
        if doomed.len() == 1 {
            return self.remove_clause(&doomed[0]) as usize;
        }
        let _g = self.write_lock.lock().unwrap_or_else(|e| e.into_inner());
        let set: FxHashSet<*const Clause> = doomed.iter().map(Arc::as_ptr).collect();
        let old = self.clauses.load_full();
        let mut kept: Vec<Arc<Clause>> = Vec::with_capacity(old.len());
        let mut n = 0;
        let g = GENERATION.fetch_add(1, Ordering::SeqCst) + 1;
        for c in old.iter() {
            if set.contains(&Arc::as_ptr(c)) && !c.erased.load(Ordering::Relaxed) {
                c.died.store(g, Ordering::Release);
                c.erased.store(true, Ordering::Relaxed);
                n += 1;
            } else if !c.erased.load(Ordering::Relaxed) {
                kept.push(c.clone());
            }
        }
        self.dead.store(0, Ordering::Relaxed);
        if n > 0 {
            let k = kept.len();
            self.publish(Arc::new(ClauseList::with_room(&kept, k / 2 + 4, k + 8)));
        }
        n
    }

    /// Remove every clause.
    pub fn clear(&self) {
        let _g = self.write_lock.lock().unwrap_or_else(|e| e.into_inner());
        let g = GENERATION.fetch_add(1, Ordering::SeqCst) + 1;
        for c in self.clauses.load().iter() {
            if !c.erased.load(Ordering::Relaxed) {
                c.died.store(g, Ordering::Release);
            }
            c.erased.store(true, Ordering::Relaxed);
        }
        self.dead.store(0, Ordering::Relaxed);
        self.publish(Arc::new(ClauseList::default()));
    }
}

/// Prolog flags that the engine itself reads.
#[derive(Clone, Debug)]
pub struct Flags {
    /// `double_quotes`.
    pub double_quotes: Quotes,
    /// `back_quotes`.
    pub back_quotes: Quotes,
    /// `unknown`: `error`, `fail` or `warning`.
    pub unknown: Atom,
    /// `occurs_check` (only `false` is implemented).
    pub occurs_check: Atom,
    /// `stack_limit` in bytes.
    pub stack_limit: u64,
    /// `iso`: the reader, the writer and some builtins follow ISO 13211-1 to
    /// the letter.
    pub iso: bool,
    /// Every other flag (set with `set_prolog_flag/2`), by name.
    pub other: FxHashMap<Atom, FlatTerm>,
}

impl Default for Flags {
    fn default() -> Self {
        Flags {
            double_quotes: Quotes::Codes,
            back_quotes: Quotes::Codes,
            unknown: Atom::new("error"),
            occurs_check: Atom::new("false"),
            stack_limit: 1 << 30,
            iso: false,
            other: FxHashMap::default(),
        }
    }
}

/// The shared program.
pub struct Database {
    preds: RwLock<FxHashMap<(Atom, u32), Arc<Predicate>>>,
    /// The operator table.
    pub ops: RwLock<OpTable>,
    /// Prolog flags.
    pub flags: RwLock<Flags>,
    /// Values of `nb_setval/2`, shared like the program.
    pub globals: Mutex<FxHashMap<Atom, FlatTerm>>,
    /// Bumped whenever a predicate is created, for caches.
    pub generation: AtomicU64,
    /// Files loaded so far (absolute paths), for `ensure_loaded/1`.
    pub loaded_files: Mutex<Vec<String>>,
    /// The sources of the library predicates written in Prolog (every
    /// prelude consulted as library, the world library's too), by file
    /// name: `help/1` reads their `%%` doc comments.
    pub library_sources: Mutex<Vec<(String, String)>>,
    /// Handle functors registered by libraries (`'$world'/1`), told when a
    /// copy of one escapes backtracking (see `handles.rs`).
    pub handle_kinds: RwLock<Vec<super::handles::HandleKind>>,
    /// How the machine prints a warning (`unknown` set to `warning`): the
    /// library's, which flushes `user_output` first so that the two
    /// interleave as written; standard error when none is set.
    pub warn: std::sync::OnceLock<fn(&mut super::Machine, &str)>,
    /// The file each user predicate was loaded from (the last load that
    /// defined it), for `source_file/2`.
    pub pred_files: Mutex<rustc_hash::FxHashMap<(Atom, u32), String>>,
    /// Tabling declarations (`:- table`, `as incremental`); the tables
    /// themselves are per engine (`machine/tabling.rs`).
    pub tabling: RwLock<super::tabling::Decls>,
}

impl Default for Database {
    fn default() -> Self {
        Database::new()
    }
}

impl Database {
    /// An empty program with the default operators and flags.
    pub fn new() -> Database {
        Database {
            preds: RwLock::new(FxHashMap::default()),
            ops: RwLock::new(OpTable::with_defaults()),
            flags: RwLock::new(Flags::default()),
            globals: Mutex::new(FxHashMap::default()),
            generation: AtomicU64::new(0),
            loaded_files: Mutex::new(Vec::new()),
            library_sources: Mutex::new(Vec::new()),
            handle_kinds: RwLock::new(Vec::new()),
            warn: std::sync::OnceLock::new(),
            pred_files: Mutex::new(Default::default()),
            tabling: RwLock::new(Default::default()),
        }
    }

    /// Register a handle functor `name/1` whose escaping copies `hook` is
    /// told of (once per name: a second registration replaces the hook).
    pub fn register_handle_kind(&self, name: Atom, hook: super::handles::HandleHook) {
        let mut k = self.handle_kinds.write().unwrap_or_else(|e| e.into_inner());
        k.retain(|h| h.name != name);
        k.push(super::handles::HandleKind { name, hook });
    }

    /// The predicate `name/arity`, created (undefined) if it does not exist,
    /// so that compiled calls can point at it before it is defined.
    pub fn pred(&self, name: Atom, arity: u32) -> Arc<Predicate> {
        if let Some(p) = self
            .preds
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get(&(name, arity))
        {
            return p.clone();
        }
        let mut w = self.preds.write().unwrap_or_else(|e| e.into_inner());
        let p = w
            .entry((name, arity))
            .or_insert_with(|| Arc::new(Predicate::new(name, arity)))
            .clone();
        self.generation.fetch_add(1, Ordering::Relaxed);
        p
    }

    /// The predicate if it exists.
    pub fn lookup(&self, name: Atom, arity: u32) -> Option<Arc<Predicate>> {
        self.preds
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .get(&(name, arity))
            .cloned()
    }

    /// Every predicate object (defined or merely referenced).
    pub fn all_preds(&self) -> Vec<Arc<Predicate>> {
        let mut v: Vec<Arc<Predicate>> = self
            .preds
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .values()
            .cloned()
            .collect();
        v.sort_by(|a, b| a.name.name().cmp(b.name.name()).then(a.arity.cmp(&b.arity)));
        v
    }

    /// Register a table of natives.
    pub fn register(&self, table: &[Builtin]) {
        for b in table {
            let p = self.pred(Atom::new(b.name), b.arity);
            let _ = p.native.set(Native {
                func: b.func,
                modes: b.modes,
                doc: b.doc,
                iso: b.iso,
            });
            p.defined.store(true, Ordering::Relaxed);
        }
    }

    /// The read flags currently in force.
    pub fn read_flags(&self) -> crate::reader::ReadFlags {
        let f = self.flags.read().unwrap_or_else(|e| e.into_inner());
        crate::reader::ReadFlags {
            double_quotes: f.double_quotes,
            back_quotes: f.back_quotes,
            iso: f.iso,
        }
    }
}
