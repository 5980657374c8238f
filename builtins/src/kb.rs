//! The knowledge base's facts, read one way.
//!
//! The world library takes a few things from the KB rather than from its
//! arguments: short names (`alias/2`), URDF package roots
//! (`urdf_package_path/1`), a robot's camera (`robot_camera/3`,
//! `camera_link/2`), arms (`robot_arm/4`) and grasps (`grasp/4`). Every one
//! of them is read here, from the clauses a call made now would see: the
//! predicate's current snapshot without the clauses retracted from it (the
//! logical update view, ISO 7.5.4). A retracted clause can stay in a long
//! clause list, stamped dead, until the list is compacted, so reading the
//! raw store would still see it. Only facts count: a clause with a body is
//! a rule, which the world library cannot run from inside a native.

use envision_interpreter::machine::compile::Clause;
use envision_interpreter::machine::copy;
use envision_interpreter::{Atom, Cell, Machine, Store};
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// One fact of a KB predicate.
pub struct Fact {
    clause: Arc<Clause>,
    /// Address of the first argument in the clause's term.
    args: u32,
}

impl Fact {
    /// Argument `i` (from 0) as a cell of the clause's own term.
    fn arg(&self, i: u32) -> Cell {
        let t = &self.clause.term;
        t.deref(t.cell(self.args + i))
    }

    /// Argument `i` when it is an atom.
    pub fn atom(&self, i: u32) -> Option<Atom> {
        match self.arg(i) {
            Cell::Atom(a) => Some(a),
            _ => None,
        }
    }

    /// Argument `i` when it is text (an atom or a string).
    pub fn text(&self, i: u32) -> Option<String> {
        match self.arg(i) {
            Cell::Atom(a) => Some(a.name().to_string()),
            Cell::Str(s) => Some(self.clause.term.string(s).to_string()),
            _ => None,
        }
    }

    /// Argument `i` when it is `link(Model, Link)` of two atoms.
    pub fn link(&self, i: u32) -> Option<(Atom, Atom)> {
        let t = &self.clause.term;
        let (f, 2, a) = t.functor_of(self.arg(i))? else {
            return None;
        };
        if f.name() != "link" {
            return None;
        }
        match (t.deref(t.cell(a)), t.deref(t.cell(a + 1))) {
            (Cell::Atom(mn), Cell::Atom(ln)) => Some((mn, ln)),
            _ => None,
        }
    }

    /// The fact copied onto the heap (a fresh variable for each of its
    /// variables), for the readers of terms such as poses; arguments are
    /// read from the returned compound.
    pub fn to_heap(&self, m: &mut Machine) -> Cell {
        let mut vars = Vec::new();
        copy::materialize(&mut m.heap, &self.clause.term, &mut vars)
    }

    /// The address of argument `i` of a compound that [`Fact::to_heap`]
    /// returned.
    pub fn heap_arg(m: &Machine, c: Cell, i: u32) -> Cell {
        match m.heap.functor_of(m.deref(c)) {
            Some((_, _, a)) => m.heap.cell(a + i),
            None => c,
        }
    }
}

/// The facts of `name/arity` visible now, in clause order; none when the
/// KB does not define the predicate.
pub fn facts(m: &Machine, name: &str, arity: u32) -> Vec<Fact> {
    let Some(p) = m.db.lookup(Atom::new(name), arity) else {
        return Vec::new();
    };
    let snapshot = p.clauses.load();
    let mut out = Vec::new();
    for c in snapshot.iter() {
        // Retracted before now: the call this read stands for would not
        // see it.
        if c.erased.load(Ordering::Acquire) {
            continue;
        }
        let t = &c.term;
        let Some((f, k, a)) = t.functor_of(t.cells[0]) else {
            continue;
        };
        // A rule's term is `Head :- Body`.
        if k != arity || f.name() != name {
            continue;
        }
        out.push(Fact {
            clause: c.clone(),
            args: a,
        });
    }
    out
}

/// The facts of `name/arity` whose first argument is the atom `first`.
pub fn facts_about(m: &Machine, name: &str, arity: u32, first: Atom) -> Vec<Fact> {
    let mut v = facts(m, name, arity);
    v.retain(|f| f.atom(0) == Some(first));
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::embed::{engine, holds};

    fn names(m: &Machine) -> Vec<String> {
        facts(m, "kb_probe", 2)
            .iter()
            .filter_map(|f| f.text(0))
            .collect()
    }

    #[test]
    fn a_retracted_fact_is_gone_even_where_it_stays_in_the_store() {
        let mut m = engine().expect("engine");
        // Long enough that a retract from the middle leaves the clause in
        // the list, stamped dead (the store's lazy removal).
        assert!(holds(
            &mut m,
            "forall(between(1, 40, I), (atom_concat(p, I, A), assertz(kb_probe(A, I))))"
        )
        .expect("assert"));
        assert_eq!(names(&m).len(), 40);
        assert!(holds(&mut m, "retract(kb_probe(p20, _))").expect("retract"));
        let left = names(&m);
        assert_eq!(left.len(), 39);
        assert!(!left.iter().any(|n| n == "p20"));
        // The raw store still holds it: what this module exists to skip.
        let p = m.db.lookup(Atom::new("kb_probe"), 2).expect("defined");
        assert_eq!(p.clauses.load().len(), 40);
        assert_eq!(facts_about(&m, "kb_probe", 2, Atom::new("p21")).len(), 1);
    }

    #[test]
    fn rules_are_not_facts_and_arguments_read_as_they_are() {
        let mut m = engine().expect("engine");
        assert!(holds(
            &mut m,
            "atom_string(text, S), assertz(kb_probe(S, link(m, l))), assertz((kb_probe(rule, x) :- 1 < 2)), assertz(kb_probe(9, y))"
        )
        .expect("assert"));
        let fs = facts(&m, "kb_probe", 2);
        // The rule is skipped; the integer is no text.
        assert_eq!(fs.len(), 2);
        assert_eq!(fs[0].text(0).as_deref(), Some("text"));
        assert_eq!(fs[0].atom(0), None);
        assert_eq!(fs[0].link(1), Some((Atom::new("m"), Atom::new("l"))));
        assert_eq!(fs[1].text(0), None);
        assert_eq!(fs[1].atom(1), Some(Atom::new("y")));
        assert!(facts(&m, "no_such_predicate", 3).is_empty());
    }
}
