//! Handle terms: terms such as `'$world'(N)` that name values a library
//! keeps outside the heap (the world library's worlds, its timelines).
//!
//! A library may reclaim such a value when backtracking undoes its
//! creation, but a copy of its handle can leave the reach of backtracking:
//! into a `findall/3` bag, a thrown ball, an asserted clause, a global
//! variable. The machine knows nothing of what the handles name; a library
//! registers the handle's functor (name, arity 1, an integer argument) with
//! a hook, and the machine calls the hook with the integer wherever a copy
//! of a term escapes and wherever a carried copy comes back onto the heap.
//! The library decides what that means for the value (see the builtins
//! crate's `handles` module).

use super::Machine;
use crate::term::{Atom, Cell, FlatTerm};

/// Where a copy of a handle went.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Escape {
    /// Into a store that outlives backtracking and that never says when it
    /// forgets the copy: the program (`assert/1`), a global variable
    /// (`nb_setval/2`), a flag.
    Kept,
    /// Into a store whose copy comes back onto the heap once: a `findall/3`
    /// bag, a thrown ball. Each `Carried` is followed by one `Returned` or
    /// one `Dropped`.
    Carried,
    /// A carried copy came back onto the heap here (the list `findall/3`
    /// returns, the ball a catcher unifies with).
    Returned,
    /// A carried copy was thrown away (a bag abandoned by an exception, a
    /// ball that left the query uncaught).
    Dropped,
}

/// What a library does when a handle's copy goes somewhere: called with the
/// handle's integer argument.
pub type HandleHook = fn(&mut Machine, i64, Escape);

/// A registered handle functor: `name(Int)`.
#[derive(Clone, Copy)]
pub struct HandleKind {
    /// The functor's name (arity 1).
    pub name: Atom,
    /// Called for each handle of this kind in an escaping copy.
    pub hook: HandleHook,
}

impl Machine {
    /// Tell the libraries owning handles found in `t` that this copy went
    /// `how`. One linear pass over the flat term's cells (no recursion); a
    /// no-op when no library registered a handle kind.
    pub fn handles_escape(&mut self, t: &FlatTerm, how: Escape) {
        let found: Vec<(HandleHook, i64)> = {
            let kinds = self
                .db
                .handle_kinds
                .read()
                .unwrap_or_else(|e| e.into_inner());
            if kinds.is_empty() {
                return;
            }
            let cells = &t.cells;
            let mut out = Vec::new();
            for i in 0..cells.len().saturating_sub(1) {
                if let Cell::Fun(f, 1) = cells[i] {
                    if let Some(k) = kinds.iter().find(|k| k.name == f) {
                        if let Cell::Int(n) = cells[i + 1] {
                            out.push((k.hook, n));
                        }
                    }
                }
            }
            out
        };
        for (hook, n) in found {
            hook(self, n, how);
        }
    }
}
