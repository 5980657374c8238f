//! Atoms: interned names shared by every engine in the process.
//!
//! An atom is a `u32` index into one global table, so that comparing two atoms
//! is comparing two integers and a term cell stays `Copy`. Projections run
//! engines on several threads over one shared program, so the table is shared:
//! interning a new name takes a lock, but reading an atom's text does not, and
//! looking a known name up takes no lock after a thread's first time. Engines
//! ask for atoms' texts all the time (builtins compare names, the world
//! predicates read facts by name), and a read lock is an atomic write to one
//! word every thread shares: two projection threads spent 44 % of their time
//! passing that word between their cores. The texts are kept, besides the
//! table, in slots that are written once and read with one atomic load.
//! Atoms are never freed: the set of names a knowledge base uses is small and
//! bounded. What a program makes at run time is bounded instead: the table
//! keeps the bytes it holds ([`text_bytes`]), and the texts a program turns
//! into atoms (`atom_codes/2`, `atom_concat/3`, `term_to_atom/2`, ...) are
//! interned through [`Atom::new_within`], which refuses a new atom once the
//! table would pass the engine's `stack_limit` (a `resource_error(memory)`
//! then, where the process would otherwise grow until it is killed).

use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{LazyLock, OnceLock, RwLock};

/// The bytes the atom table holds: each atom's text and its bookkeeping
/// (the table's entry, its index entry and its slot; [`atom_cost`]).
static TEXT_BYTES: AtomicU64 = AtomicU64::new(0);

/// What one atom of `len` bytes costs the table: its text, and about a
/// hundred bytes for its entries in the table, the index, the slots and the
/// threads' maps of known names (measured: a million new atoms of 20 bytes
/// take about 110 MB).
fn atom_cost(len: usize) -> u64 {
    len as u64 + 96
}

/// The bytes the atom table holds, all atoms of the process.
pub fn text_bytes() -> u64 {
    TEXT_BYTES.load(Ordering::Relaxed)
}

/// An interned atom.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub struct Atom(pub u32);

struct Interner {
    names: Vec<&'static str>,
    index: FxHashMap<&'static str, u32>,
}

static TABLE: LazyLock<RwLock<Interner>> = LazyLock::new(|| {
    let mut t = Interner {
        names: Vec::new(),
        index: FxHashMap::default(),
    };
    for name in WELL_KNOWN {
        t.intern(name);
    }
    RwLock::new(t)
});

impl Interner {
    fn intern(&mut self, s: &str) -> u32 {
        if let Some(&i) = self.index.get(s) {
            return i;
        }
        // Leaking is deliberate: atoms live as long as the process.
        let s: &'static str = Box::leak(s.to_owned().into_boxed_str());
        TEXT_BYTES.fetch_add(atom_cost(s.len()), Ordering::Relaxed);
        let i = self.names.len() as u32;
        self.names.push(s);
        self.index.insert(s, i);
        // Before the atom is handed out: whoever gets it sees its text.
        let _ = slot(i).set(s);
        i
    }
}

/// Slots in the first chunk of [`TEXTS`]; chunk `k` has `FIRST << k`, so
/// 23 chunks hold every `u32`.
const FIRST: u64 = 1024;

/// The atoms' texts in chunks that are allocated once and never move, each
/// slot written once (by the interner, under its lock) and read with one
/// atomic load.
static TEXTS: [OnceLock<Box<[OnceLock<&'static str>]>>; 23] = [const { OnceLock::new() }; 23];

/// Which chunk of [`TEXTS`] holds atom `i`, and where in it.
fn place(i: u32) -> (usize, usize) {
    let m = i as u64 / FIRST + 1;
    let k = 63 - m.leading_zeros() as u64;
    (k as usize, (i as u64 - FIRST * ((1 << k) - 1)) as usize)
}

/// Atom `i`'s slot, its chunk allocated if need be (by the interner).
fn slot(i: u32) -> &'static OnceLock<&'static str> {
    let (k, j) = place(i);
    let chunk = TEXTS[k].get_or_init(|| (0..FIRST << k).map(|_| OnceLock::new()).collect());
    &chunk[j]
}

/// How many names a thread's map of known names holds at most.
const KNOWN_MAX: usize = 4096;

thread_local! {
    /// The names this thread has looked up, so that a known name costs a
    /// lookup in a map of the thread's own and no lock.
    static KNOWN: RefCell<FxHashMap<&'static str, u32>> = RefCell::new(FxHashMap::default());
}

impl Atom {
    /// Intern `s`.
    pub fn new(s: &str) -> Atom {
        match Atom::new_within(s, || u64::MAX) {
            Some(a) => a,
            // Not reached: no table is past `u64::MAX` bytes.
            None => Atom(0),
        }
    }

    /// Intern `s`, unless it is new and the table would then hold more
    /// than `limit()` bytes ([`text_bytes`]). A name already interned is
    /// always found, without asking for the limit (an engine reads it
    /// from its flags, under a lock).
    pub fn new_within(s: &str, limit: impl FnOnce() -> u64) -> Option<Atom> {
        if let Some(i) = KNOWN.with_borrow(|k| k.get(s).copied()) {
            return Some(Atom(i));
        }
        let known = TABLE.read().expect("atom table").index.get(s).copied();
        let i = match known {
            Some(i) => i,
            None => {
                let mut t = TABLE.write().expect("atom table");
                // Checked under the lock: another thread may have
                // interned it (or filled the table) meanwhile.
                if !t.index.contains_key(s)
                    && text_bytes().saturating_add(atom_cost(s.len())) > limit()
                {
                    return None;
                }
                t.intern(s)
            }
        };
        let a = Atom(i);
        KNOWN.with_borrow_mut(|k| {
            // Bounded: a program that makes millions of atoms keeps only
            // the table's copy of their index; the names asked for often
            // come back after a clear.
            if k.len() >= KNOWN_MAX {
                k.clear();
            }
            k.insert(a.name(), i)
        });
        Some(a)
    }

    /// The atom's text.
    pub fn name(self) -> &'static str {
        let (k, j) = place(self.0);
        if let Some(s) = TEXTS[k].get().and_then(|c| c[j].get()) {
            return s;
        }
        // Not reached for an atom the table handed out (its slot is set
        // first); the table itself says for any other.
        TABLE.read().expect("atom table").names[self.0 as usize]
    }

    /// Number of atoms interned so far (for completion and `current_atom`).
    pub fn count() -> usize {
        TABLE.read().expect("atom table").names.len()
    }
}

impl std::fmt::Display for Atom {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

macro_rules! well_known {
    ($($id:ident = $s:expr),* $(,)?) => {
        const WELL_KNOWN: &[&str] = &[$($s),*];
        /// Atoms every part of the engine names, interned first so that they are
        /// constants.
        #[allow(missing_docs)]
        pub mod atoms {
            use super::Atom;
            well_known!(@consts 0u32, $($id),*);
        }
    };
    (@consts $n:expr, $id:ident $(, $rest:ident)*) => {
        pub const $id: Atom = Atom($n);
        well_known!(@consts $n + 1u32 $(, $rest)*);
    };
    (@consts $n:expr) => {};
}

well_known! {
    NIL = "[]",
    DOT = ".",
    COMMA = ",",
    SEMI = ";",
    ARROW = "->",
    SOFT = "*->",
    NECK = ":-",
    TRUE = "true",
    FAIL = "fail",
    FALSE = "false",
    CALL = "call",
    CUT = "!",
    NOT = "\\+",
    MINUS = "-",
    PLUS = "+",
    CURLY = "{}",
    BAR = "|",
    ERROR = "error",
    EMPTY = "",
    SLASH = "/",
    EQUALS = "=",
    END_OF_FILE = "end_of_file",
    QUERY = "?-",
    CATCH = "catch",
    FINDALL = "findall",
    COLON = ":",
    ON = "on",
    OFF = "off",
    CODES = "codes",
    CHARS = "chars",
    ATOM = "atom",
    STRING = "string",
    VAR = "$VAR",
    USER = "user",
    EOF_CODE = "eof_code",
    NOT_EQ = "\\=",
    CARET = "^",
    STAR = "*",
    TYPE_ERROR = "type_error",
    DOMAIN_ERROR = "domain_error",
    INSTANTIATION_ERROR = "instantiation_error",
    EXISTENCE_ERROR = "existence_error",
    PERMISSION_ERROR = "permission_error",
    REPRESENTATION_ERROR = "representation_error",
    EVALUATION_ERROR = "evaluation_error",
    RESOURCE_ERROR = "resource_error",
    SYNTAX_ERROR = "syntax_error",
    SYSTEM_ERROR = "system_error",
    PROCEDURE = "procedure",
    CONTEXT = "context",
    END = "end",
    DYNAMIC = "dynamic",
    DISCONTIGUOUS = "discontiguous",
    INITIALIZATION = "initialization",
    MAIN = "main",
    HALT = "halt",
    CALLABLE = "callable",
    DOLLAR_CATCH_EXIT = "$catch_exit",
    DOLLAR_CALL_CLEANUP = "$call_cleanup",
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_cover_every_index_once() {
        // Consecutive indices land in consecutive slots, chunk after chunk.
        let mut last = place(0);
        assert_eq!(last, (0, 0));
        for i in 1..(FIRST as u32 * 40) {
            let (k, j) = place(i);
            if j == 0 {
                assert_eq!(k, last.0 + 1, "a new chunk at {i}");
                assert_eq!(
                    last.1 as u64 + 1,
                    FIRST << last.0,
                    "the old one full at {i}"
                );
            } else {
                assert_eq!((k, j), (last.0, last.1 + 1), "{i}");
            }
            last = (k, j);
        }
        assert_eq!(place(u32::MAX).0, 22);
        assert!((place(u32::MAX).1 as u64) < FIRST << 22);
    }

    #[test]
    fn threads_intern_and_read_the_same_atoms() {
        // Several threads intern overlapping sets of new names (past the
        // first chunk, and more than a thread's map of known names holds,
        // so it is cleared on the way) and read texts back without the
        // lock: every thread gets the same atom for a name, and its text.
        let names: Vec<String> = (0..6000).map(|k| format!("atom_test_{k}")).collect();
        let ids: Vec<Vec<u32>> = std::thread::scope(|s| {
            let hs: Vec<_> = (0..4)
                .map(|t| {
                    let names = &names;
                    s.spawn(move || {
                        let order: Vec<usize> = if t % 2 == 0 {
                            (0..names.len()).collect()
                        } else {
                            (0..names.len()).rev().collect()
                        };
                        let mut got = vec![0; names.len()];
                        for i in order {
                            let a = Atom::new(&names[i]);
                            assert_eq!(a.name(), names[i]);
                            assert_eq!(Atom::new(&names[i]), a, "again, from this thread's map");
                            got[i] = a.0;
                        }
                        got
                    })
                })
                .collect();
            hs.into_iter()
                .map(|h| h.join().expect("a thread"))
                .collect()
        });
        for other in &ids[1..] {
            assert_eq!(other, &ids[0]);
        }
        assert!(Atom::count() > 6000);
        assert_eq!(atoms::NIL.name(), "[]");
    }
}
