//! Unit tests of the solver: cut, if-then-else, negation, catch/throw,
//! first-argument indexing, deep recursion and the garbage collector, run
//! with no library beyond the control table.

use super::Machine;
use crate::library;
use crate::machine::copy;
use crate::machine::database::Database;
use crate::reader::Reader;
use crate::term::{Cell, Store};
use std::sync::Arc;

fn machine(program: &str) -> Machine {
    let db = Arc::new(Database::new());
    library::register_all(&db);
    let mut m = Machine::new(db);
    library::load::load_prelude(&mut m).expect("prelude loads");
    library::load::load_text(&mut m, program, "test").expect("program loads");
    m
}

/// Run a query; return the text of `X` for every answer (or "true").
fn answers(m: &mut Machine, q: &str) -> Vec<String> {
    let ops = m.db.ops.read().unwrap().clone();
    let flags = m.db.read_flags();
    let text = format!("{q} .");
    let rt = Reader::new(&text).next_term(&ops, &flags).unwrap().unwrap();
    let mut vars = Vec::new();
    let g = copy::materialize(&mut m.heap, &rt.term, &mut vars);
    let x = rt
        .var_names
        .iter()
        .find(|(n, _)| n == "X")
        .map(|(_, i)| vars[*i as usize]);
    let mut out = Vec::new();
    let mut r = m.start_query(g);
    while let Ok(true) = r {
        out.push(match x {
            Some(c) => library::messages::term_text(m, c, true),
            None => "true".into(),
        });
        r = m.next_solution();
    }
    if let Err(e) = r {
        out.push(format!(
            "error: {}",
            library::messages::error_message(m, &e)
        ));
    }
    m.end_query();
    m.reset();
    out
}

const PROG: &str = "
p(1). p(2). p(3).
q(a). q(b).
first(X) :- p(X), !.
ite(X, R) :- ( p(X) -> eq(R, yes) ; eq(R, no) ).
eq(X, X).
neg(X) :- \\+ p(X).
cutcond(X) :- ( (p(X), !, eq(X, 2)) -> true ; eq(X, none) ).
soft(X) :- ( p(X) *-> true ; eq(X, none) ).
count(z).
count(s(N)) :- count(N).
len([], z).
len([_|T], s(N)) :- len(T, N).
mk(z, []).
mk(s(N), [a|T]) :- mk(N, T).
";

#[test]
fn cut_commits_to_first_answer() {
    let mut m = machine(PROG);
    assert_eq!(answers(&mut m, "first(X)"), vec!["1"]);
    assert_eq!(answers(&mut m, "p(X)"), vec!["1", "2", "3"]);
}

#[test]
fn if_then_else_and_negation() {
    let mut m = machine(PROG);
    assert_eq!(answers(&mut m, "ite(2, X)"), vec!["yes"]);
    assert_eq!(answers(&mut m, "ite(7, X)"), vec!["no"]);
    assert_eq!(answers(&mut m, "neg(7)"), vec!["true"]);
    assert!(answers(&mut m, "neg(1)").is_empty());
}

#[test]
fn cut_in_condition_is_local_and_keeps_else() {
    let mut m = machine(PROG);
    // The condition cuts to its first solution (1), then eq(1, 2) fails,
    // so the else branch runs.
    assert_eq!(answers(&mut m, "cutcond(X)"), vec!["none"]);
}

#[test]
fn soft_cut_keeps_condition_choicepoints() {
    let mut m = machine(PROG);
    assert_eq!(answers(&mut m, "soft(X)"), vec!["1", "2", "3"]);
}

#[test]
fn catch_and_throw() {
    let mut m = machine(PROG);
    assert_eq!(answers(&mut m, "catch(throw(b(1)), b(X), true)"), vec!["1"]);
    assert_eq!(
        answers(&mut m, "catch(catch(throw(x), y, true), X, true)"),
        vec!["x"]
    );
    // A catch whose goal has exited is no longer active.
    assert_eq!(
        answers(&mut m, "catch(catch(p(_), _, true), X, true), throw(out)")
            .last()
            .map(String::as_str),
        Some("error: Unhandled exception: Unknown message: out")
    );
}

#[test]
fn first_argument_indexing_leaves_no_choicepoint() {
    let mut m = machine(PROG);
    let ops = m.db.ops.read().unwrap().clone();
    let flags = m.db.read_flags();
    let rt = Reader::new("len([a,b,c], X) .")
        .next_term(&ops, &flags)
        .unwrap()
        .unwrap();
    let mut vars = Vec::new();
    let g = copy::materialize(&mut m.heap, &rt.term, &mut vars);
    assert!(m.start_query(g).unwrap());
    assert!(!m.query_has_alternatives());
    m.end_query();
}

#[test]
fn deep_recursion_and_gc() {
    // Build a 1,000,000-element list by non-tail recursion from a Peano
    // number made in Rust, measure it back, and collect: all on the
    // machine's own stacks, none on Rust's.
    let mut m = machine(PROG);
    let s = crate::term::Atom::new("s");
    let mut peano = Cell::Atom(crate::term::Atom::new("z"));
    for _ in 0..1_000_000 {
        peano = m.heap.compound(s, &[peano]);
    }
    let l = m.heap.new_var();
    let n2 = m.heap.new_var();
    let mk = m.heap.compound(crate::term::Atom::new("mk"), &[peano, l]);
    let len = m.heap.compound(crate::term::Atom::new("len"), &[l, n2]);
    let g = m.heap.compound(crate::term::atoms::COMMA, &[mk, len]);
    // Cells held across a query must be roots: the collector moves them.
    m.roots.push(n2);
    m.roots.push(peano);
    assert!(m.start_query(g).unwrap());
    let (n2, peano) = (m.roots[0], m.roots[1]);
    let r = m.deref(n2);
    assert!(crate::machine::unify::compare(&m.heap, r, m.deref(peano)).is_eq());
    let before = m.heap.len();
    m.gc();
    assert!(m.gc_count >= 1);
    assert!(m.heap.len() <= before);
    // The answer survives the collection.
    let r = m.deref(m.roots[0]);
    let mut k = 0;
    let mut c = r;
    while let Some((_, 1, a)) = m.heap.functor_of(c) {
        k += 1;
        c = m.deref(m.heap.cell(a));
    }
    assert_eq!(k, 1_000_000);
    m.end_query();
}

#[test]
fn engines_on_threads_share_one_program() {
    // Projections will run one engine per thread over one shared program:
    // each thread makes its own Machine over the same Database, reads the
    // consulted clauses, and asserts into a shared dynamic predicate.
    let db = Arc::new(Database::new());
    library::register_all(&db);
    {
        let mut m = Machine::new(db.clone());
        library::load::load_prelude(&mut m).expect("prelude loads");
        library::load::load_text(
            &mut m,
            ":- dynamic(seen/2).
             app([], L, L).
             app([H|T], L, [H|R]) :- app(T, L, R).
             nrev([], []).
             nrev([H|T], R) :- nrev(T, RT), app(RT, [H], R).
             work(Id) :- numlist(1, 300, L), nrev(L, R), R = [300|_],
                 forall(between(1, 50, K), assertz(seen(Id, K))).",
            "threads",
        )
        .expect("program loads");
    }
    let handles: Vec<_> = (0..4)
        .map(|id| {
            let db = db.clone();
            std::thread::spawn(move || {
                let mut m = Machine::new(db);
                for _ in 0..20 {
                    let g = m
                        .heap
                        .compound(crate::term::Atom::new("work"), &[Cell::Int(id)]);
                    assert!(m.solve_once(g).expect("no error"));
                    m.reset();
                }
            })
        })
        .collect();
    for h in handles {
        h.join().expect("thread finished");
    }
    let mut m = Machine::new(db);
    // 4 threads x 20 rounds x 50 facts, none lost by concurrent asserts.
    assert_eq!(
        answers(&mut m, "aggregate_all(count, seen(_, _), X)"),
        vec!["4000"]
    );
}

/// A native that panics, as a bug in native code would (the world library's
/// natives are native code too).
fn panicking(_m: &mut Machine, _args: &[Cell]) -> crate::machine::error::PResult<bool> {
    let v: Vec<u32> = Vec::new();
    Ok(v.iter().sum::<u32>() == *v.get(3).expect("a bug in a native"))
}

#[test]
fn a_panic_in_a_native_is_a_catchable_system_error() {
    use crate::machine::database::{Builtin, NativeFn};
    let db = Arc::new(Database::new());
    library::register_all(&db);
    db.register(&[Builtin {
        name: "buggy",
        arity: 1,
        func: NativeFn::Det(panicking),
        modes: "?term",
        doc: "Panics.",
        iso: false,
    }]);
    let mut m = Machine::new(db);
    library::load::load_prelude(&mut m).expect("prelude loads");
    library::load::load_text(
        &mut m,
        "t(X) :- catch(buggy(_), error(system_error(M), C), X = caught(M, C)).
         u(X) :- member(X, [1, 2, 3]), X >= 2, catch(buggy(X), _, fail) ; X = after.",
        "test",
    )
    .expect("program loads");
    let caught = answers(&mut m, "t(X)");
    let recovered = answers(&mut m, "u(X)");
    let uncaught = answers(&mut m, "buggy(X)");
    let after = answers(&mut m, "X = still_running");
    assert_eq!(caught, vec!["caught('panic: a bug in a native',buggy/1)"]);
    // The catch undoes what the failed branch bound and backtracking goes on.
    assert_eq!(recovered, vec!["after"]);
    assert_eq!(
        uncaught,
        vec!["error: error in system call: panic: a bug in a native"]
    );
    assert_eq!(after, vec!["still_running"]);
}

#[test]
fn an_error_of_a_recovery_goes_to_the_outer_catch() {
    let mut m = machine(PROG);
    // The inner catcher (a variable) takes the instantiation error of the
    // goal; its recovery (a variable too) raises another, which the outer
    // catch must see rather than the query.
    assert_eq!(
        answers(&mut m, "catch(catch(_, _, _), error(X, _), true)"),
        vec!["instantiation_error"]
    );
    assert_eq!(
        answers(&mut m, "catch(catch(throw(a), a, 1), error(X, _), true)"),
        vec!["type_error(callable,1)"]
    );
}
