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

#[cfg(test)]
mod tests {
    //! The hook is told of every escape, balanced for the carried ones.

    use super::Escape;
    use crate::library;
    use crate::machine::database::Database;
    use crate::machine::Machine;
    use crate::term::Atom;
    use std::sync::Arc;

    /// What the hook saw, in order (kept in the engine, not globally).
    #[derive(Default)]
    struct Seen(Vec<(i64, Escape)>);

    fn record(m: &mut Machine, id: i64, how: Escape) {
        m.ext::<Seen>().0.push((id, how));
    }

    fn seen_after(goal: &str) -> Vec<(i64, Escape)> {
        let db = Arc::new(Database::new());
        library::register_all(&db);
        db.register_handle_kind(Atom::new("$thing"), record);
        let mut m = Machine::new(db);
        library::load::load_prelude(&mut m).expect("prelude loads");
        let text = format!(":- {goal}.\n");
        library::load::load_text(&mut m, &text, "test").expect("goal runs");
        std::mem::take(&mut m.ext::<Seen>().0)
    }

    #[test]
    fn findall_carries_then_returns() {
        let s = seen_after("findall(X, member(X, ['$thing'(1), other(2), '$thing'(3)]), _)");
        assert_eq!(
            s,
            vec![
                (1, Escape::Carried),
                (3, Escape::Carried),
                (1, Escape::Returned),
                (3, Escape::Returned)
            ]
        );
    }

    #[test]
    fn a_caught_ball_carries_then_returns_and_an_abandoned_bag_drops() {
        let s = seen_after("catch(throw(got('$thing'(7))), got(_), true)");
        assert_eq!(s, vec![(7, Escape::Carried), (7, Escape::Returned)]);
        let s = seen_after(
            "catch(findall(X, (member(X, ['$thing'(4), '$thing'(5)]), (X = '$thing'(5) -> throw(stop) ; true)), _), stop, true), \
             findall(_, true, _)",
        );
        assert_eq!(
            s,
            vec![
                // The abandoned bag is dropped by the next findall (or
                // the end of the query); 5 was never added.
                (4, Escape::Carried),
                (4, Escape::Dropped),
            ]
        );
    }

    #[test]
    fn assert_and_nb_setval_keep() {
        let s = seen_after("assertz(saved('$thing'(9))), nb_setval(k, f('$thing'(10)))");
        assert_eq!(s, vec![(9, Escape::Kept), (10, Escape::Kept)]);
    }

    #[test]
    fn nothing_is_scanned_for_unregistered_functors() {
        let s = seen_after("findall(X, member(X, ['$other'(1)]), _), assertz(k('$thing'))");
        assert!(s.is_empty(), "{s:?}");
    }
}
