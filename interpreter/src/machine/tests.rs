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

/// Read the query `q` onto the heap: the goal, its variables (in order of
/// first occurrence) and the read term.
fn goal(m: &mut Machine, q: &str) -> (Cell, Vec<Cell>, crate::reader::ReadTerm) {
    let ops = m.db.ops.read().unwrap().clone();
    let flags = m.db.read_flags();
    let text = format!("{q} .");
    let rt = Reader::new(&text).next_term(&ops, &flags).unwrap().unwrap();
    let mut vars = Vec::new();
    let g = copy::materialize(&mut m.heap, &rt.term, &mut vars);
    (g, vars, rt)
}

/// Run a query; return the text of `X` for every answer (or "true").
fn answers(m: &mut Machine, q: &str) -> Vec<String> {
    let (g, vars, rt) = goal(m, q);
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
    let (g, _, _) = goal(&mut m, "len([a,b,c], X)");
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

/// A predicate long enough for the first-argument hash index
/// (`index.rs`), with keys of every type and clauses with a variable first
/// argument among them, so that a key's candidates must interleave both.
const INDEXED: &str = "
:- dynamic(ix/2).
ix(1, int1).
ix(1.0, flt1).
ix(a, atom_a).
ix(_, var1).
ix(123456789012345678901234567890, big1).
ix(123456789012345678901234567891, big2).
ix(f(1), f1).
ix(f(1, 2), f2).
ix([x], list1).
ix([], nil).
ix(b, atom_b).
ix(2, int2).
ix(-1, neg1).
ix(1, int1b).
ix(k1, k). ix(k2, k). ix(k3, k). ix(k4, k). ix(k5, k). ix(k6, k).
ix(k7, k). ix(k8, k). ix(k9, k). ix(k10, k).
ix(_, var2).
";

fn all_of(m: &mut Machine, key: &str) -> Vec<String> {
    answers(m, &format!("findall(V, ix({key}, V), X)"))
}

#[test]
fn first_argument_index_keys_of_every_type() {
    let mut m = machine(INDEXED);
    assert_eq!(all_of(&mut m, "1"), vec!["[int1,var1,int1b,var2]"]);
    // 1 and 1.0 are different keys.
    assert_eq!(all_of(&mut m, "1.0"), vec!["[flt1,var1,var2]"]);
    assert_eq!(all_of(&mut m, "-1"), vec!["[var1,neg1,var2]"]);
    assert_eq!(all_of(&mut m, "a"), vec!["[atom_a,var1,var2]"]);
    assert_eq!(all_of(&mut m, "zzz"), vec!["[var1,var2]"]);
    assert_eq!(
        all_of(&mut m, "123456789012345678901234567890"),
        vec!["[var1,big1,var2]"]
    );
    assert_eq!(
        all_of(&mut m, "123456789012345678901234567891"),
        vec!["[var1,big2,var2]"]
    );
    assert_eq!(all_of(&mut m, "f(_)"), vec!["[var1,f1,var2]"]);
    assert_eq!(all_of(&mut m, "f(2)"), vec!["[var1,var2]"]);
    assert_eq!(all_of(&mut m, "f(_, _)"), vec!["[var1,f2,var2]"]);
    assert_eq!(all_of(&mut m, "[_]"), vec!["[var1,list1,var2]"]);
    assert_eq!(all_of(&mut m, "[]"), vec!["[var1,nil,var2]"]);
    assert_eq!(all_of(&mut m, "k7"), vec!["[var1,k,var2]"]);
    // An unbound first argument sees every clause, in order.
    assert_eq!(
        answers(&mut m, "findall(V, ix(_, V), L), length(L, X)"),
        vec!["25"]
    );
    // Strings: added at run time, so that the index (built above) is
    // extended by assertz/1 and asserta/1 rather than built afresh.
    assert_eq!(
        answers(
            &mut m,
            "atom_string(s, S), assertz(ix(S, str1)), atom_string(t, T), \
             asserta(ix(T, str2)), findall(V, ix(S, V), X)"
        ),
        vec!["[var1,var2,str1]"]
    );
    assert_eq!(
        answers(&mut m, "atom_string(t, T), findall(V, ix(T, V), X)"),
        vec!["[str2,var1,var2]"]
    );
    assert_eq!(
        answers(&mut m, "asserta(ix(_, var0)), findall(V, ix(1, V), X)"),
        vec!["[var0,int1,var1,int1b,var2]"]
    );
    assert_eq!(
        answers(&mut m, "assertz(ix(1, int1c)), findall(V, ix(1, V), X)"),
        vec!["[var0,int1,var1,int1b,var2,int1c]"]
    );
    // A new key after the index exists.
    assert_eq!(
        answers(&mut m, "assertz(ix(new, n)), findall(V, ix(new, V), X)"),
        vec!["[var0,var1,var2,n]"]
    );
    // The last clause for a key leaves no choicepoint behind.
    assert_eq!(
        answers(&mut m, "ix(k9, X)"),
        vec!["var0", "var1", "k", "var2"]
    );
}

#[test]
fn first_argument_index_keeps_the_logical_update_view() {
    let mut m = machine(INDEXED);
    // Clauses asserted during the iteration are not seen by it...
    assert_eq!(
        answers(&mut m, "findall(V, (ix(a, V), assertz(ix(a, late))), X)"),
        vec!["[atom_a,var1,var2]"]
    );
    // ...but by the next call.
    assert_eq!(
        all_of(&mut m, "a"),
        vec!["[atom_a,var1,var2,late,late,late]"]
    );
    // Clauses retracted during the iteration are still seen by it.
    assert_eq!(
        answers(&mut m, "findall(V, (ix(a, V), once(retract(ix(a, _)))), X)"),
        vec!["[atom_a,var1,var2,late,late,late]"]
    );
    // Each retract(ix(a, _)) took the first matching clause left, var1 and
    // var2 included (they match `a`); six of them went.
    assert_eq!(all_of(&mut m, "a"), vec!["[]"]);
    assert_eq!(all_of(&mut m, "1"), vec!["[int1,int1b]"]);
    assert_eq!(
        answers(&mut m, "findall(V, ix(_, V), L), length(L, X)"),
        vec!["22"]
    );
}

#[test]
fn retract_from_the_middle_of_an_indexed_predicate() {
    // The sieve pattern: many facts, retracted by key from the middle,
    // with the list compacted once half of it is dead.
    let mut m = machine(":- dynamic(c/1).");
    assert_eq!(
        answers(
            &mut m,
            "forall(between(1, 3000, I), assertz(c(I))), \
             forall((between(1, 3000, I), I mod 3 =\\= 1), retract(c(I))), \
             findall(I, c(I), L), length(L, X)"
        ),
        vec!["1000"]
    );
    assert_eq!(
        answers(&mut m, "findall(I, c(I), L), sum_list(L, X)"),
        vec![format!("{}", (0..1000).map(|k| 3 * k + 1).sum::<i64>())]
    );
    assert!(answers(&mut m, "c(3)").is_empty());
    assert_eq!(answers(&mut m, "c(2998), X = yes"), vec!["yes"]);
    assert!(answers(&mut m, "retract(c(2))").is_empty());
    assert_eq!(answers(&mut m, "retract(c(2998)), X = gone"), vec!["gone"]);
    assert!(answers(&mut m, "c(2998)").is_empty());
    assert_eq!(
        answers(
            &mut m,
            "retractall(c(4)), findall(I, c(I), L), length(L, X)"
        ),
        vec!["998"]
    );
}

#[test]
fn garbage_collection_statistics_are_real_figures() {
    // `waste` leaves a 100,000-element list that nothing references.
    let mut m = machine("waste :- numlist(1, 100000, _).");
    assert_eq!(
        answers(
            &mut m,
            "numlist(1, 1000, Keep), waste, garbage_collect, \
             statistics(garbage_collection, [C, F, T, L]), \
             C >= 1, F >= 200000 * 16, integer(T), T >= 0, \
             L >= 2000 * 16, length(Keep, 1000), X = ok"
        ),
        vec!["ok"]
    );
}

/// Heads of every shape the head compiler handles (first and later
/// occurrences, constants, lists and structures in read and write mode,
/// nested templates, floats, big integers, strings, variables first met
/// inside a nested term and used again after it), and chain rules whose
/// goal has variables the head does not. Each call's answers through the
/// compiled clauses must be variants of its answers through `clause/2`,
/// whose general unification of the stored clause term is the oracle.
const HEADS: &str = r#"
:- dynamic h/2, l/3, s/3, c/5, n/3, k/2, w/3.
h(X, X).
h([X|X], X).
h(f(X, [X|Y]), Y).
h([a, b|T], T).
l([X|L1], L2, [X|L3]) :- l(L1, L2, L3).
l([], L, L).
s(g(h(X), Y), X, Y).
s(g(X, k(X)), [X|Z], Z).
s(f(1.5, "str", 12345678901234567890123, -0.0), a, b).
c(a, 1, 2.5, "s", 123456789012345678901234567890).
c(X, Y, [Y|X], f(X, Y, Z), Z).
n(f(g(A, B), A), [B|C], C).
n(p([X|Y], Y), X, q).
k(X, Y) :- k2(Y, Z, f(Z, X), _W).
k(X, [X|T]) :- k2(T, _, _, _).
k2(1, a, f(a, b), w).
k2([], b, _, _).
w(X, g(X, Y), Y) :- w2(Y, [X, Y, Z], Z).
w2(Y, [_, Y, Y], Y).
"#;

#[test]
fn compiled_heads_unify_as_clause_terms_do() {
    let mut m = machine(HEADS);
    let calls = [
        "h(A, B)",
        "h(1, B)",
        "h(A, 2)",
        "h(1, 1)",
        "h([a|a], a)",
        "h([a|b], B)",
        "h(f(1, [1|t]), B)",
        "h(f(A, [2|t]), B)",
        "h(f(A, B), t)",
        "h([a, b, c], B)",
        "h([A, B|C], [c])",
        "h([a, x|T], B)",
        "h(A, [a])",
        "l([1, 2], [3], R)",
        "l(A, B, [1, 2])",
        "l([1|A], B, [C, 2, 3])",
        "l(A, [x], [y, x])",
        "s(A, B, C)",
        "s(g(h(1), 2), B, C)",
        "s(g(A, k(A)), B, C)",
        "s(g(1, k(2)), B, C)",
        "s(g(A, k(1)), [A, e], Z)",
        "s(f(1.5, \"str\", 12345678901234567890123, -0.0), A, B)",
        "s(f(1.5, \"other\", B, C), A, D)",
        "s(f(F, S, I, Z), A, B)",
        "s(f(1.5, \"str\", 12345678901234567890124, -0.0), A, B)",
        "c(A, B, C, D, E)",
        "c(a, 1, 2.5, \"s\", 123456789012345678901234567890)",
        "c(a, 1, 2.5, \"s\", 123456789012345678901234567891)",
        "c(q, r, [r|q], f(q, r, z), E)",
        "c(q, r, [s|q], D, E)",
        "c(A, B, C, f(A, B, 7), 7)",
        "c(2.5, B, C, D, E)",
        "n(A, B, C)",
        "n(f(g(1, 2), 1), [2, 3], C)",
        "n(f(g(1, 2), 3), B, C)",
        "n(p([1, 2], [2]), A, B)",
        "n(p(A, [z]), 1, q)",
        "n(p([a|b], c), A, B)",
        "k(A, B)",
        "k(1, B)",
        "k(A, [x|B])",
        "k(A, 1)",
        "k(a, [b])",
        "w(A, B, C)",
        "w(1, g(A, B), C)",
        "w(A, g(1, 2), 2)",
        "w(A, g(B, 2), 3)",
    ];
    for call in calls {
        let q = format!(
            "G = {call}, copy_term(G, G1), copy_term(G, G2), \
             findall(G1, G1, L1), findall(G2, (clause(G2, B), call(B)), L2), \
             ( L1 =@= L2 -> X = same ; X = differ(L1, L2) )"
        );
        assert_eq!(answers(&mut m, &q), vec!["same".to_string()], "{call}");
    }
    // The oracle is not vacuous: the answers themselves, by hand.
    let expect = [
        ("findall(B, h([a, b, c], B), X)", "[[a,b,c],[c]]"),
        ("findall(C, l([1|A], B, [C, 2, 3]), X)", "[1,1,1]"),
        (
            "findall(A-Z, s(g(A, k(1)), [1, e], Z), X)",
            "[h([1,e])-k(1),1-[e]]",
        ),
        (
            "findall(B, k(A, B), X), X = [1, [], [V|1], [W]], V \\== W",
            "[1,[],[_|1],[_]]",
        ),
        ("findall(A-B-C, w(A, B, C), [X])", "_-g(_,_)-_"),
    ];
    for (q, x) in expect {
        let got = answers(&mut m, q);
        assert_eq!(got.len(), 1, "{q}");
        let shape: String = got[0]
            .split('_')
            .enumerate()
            .map(|(i, part)| {
                if i == 0 {
                    part.to_string()
                } else {
                    format!(
                        "_{}",
                        part.trim_start_matches(|c: char| c.is_ascii_alphanumeric())
                    )
                }
            })
            .collect();
        assert_eq!(shape, x, "{q}");
    }
}

/// Backtracking into the other branch of a disjunction is an inference:
/// a body that makes no call between its 2^40 answers still runs out of
/// an inference limit (it ran for hours before), and the count is real.
#[test]
fn backtracking_through_disjunctions_counts_inferences() {
    let body = vec!["( true ; true )"; 40].join(", ");
    let mut m = machine(&format!(
        "q :- {body}, fail.\nr :- ( fail ; fail ; true ).\n"
    ));
    assert_eq!(
        answers(&mut m, "call_with_inference_limit(q, 100000, X)"),
        vec!["inference_limit_exceeded"]
    );
    // r: the call, then two retries of its disjunction's alternatives.
    assert_eq!(
        answers(
            &mut m,
            "statistics(inferences, A), r, statistics(inferences, B), X is B - A"
        ),
        vec!["4"]
    );
}

/// Copying a small cyclic term off the heap (`findall/3`, `nb_setval/2`,
/// an exception ball) remembers where it has been within a few steps, as
/// the term walks of term/cycles.rs do, instead of unrolling the cycle
/// 2^20 times first: the copy of `X = f(X)` or `L = [a, b|L]` is a few
/// cells, and materialized again it is the same cyclic term.
#[test]
fn copying_a_small_cyclic_term_stays_small() {
    use crate::machine::heap::Heap;
    use crate::term::Atom;
    let mut h = Heap::default();
    let x = h.new_var();
    let f = h.compound(Atom::new("f"), &[x]);
    let Cell::Ref(a) = x else { unreachable!() };
    h.cells[a as usize] = f;
    let flat = copy::flat_of(&h, f);
    assert!(flat.cells.len() < 16, "{} cells", flat.cells.len());
    let l = h.new_var();
    let list = h.list_with_tail(&[Cell::Atom(Atom::new("a")), Cell::Atom(Atom::new("b"))], l);
    let Cell::Ref(b) = l else { unreachable!() };
    h.cells[b as usize] = list;
    let flat_l = copy::flat_of(&h, list);
    assert!(flat_l.cells.len() < 32, "{} cells", flat_l.cells.len());
    let mut m = machine("");
    assert_eq!(
        answers(
            &mut m,
            "Z = f(Z), findall(Z, true, [Y]), ( Y = f(Y) -> X = yes ; X = no )"
        ),
        vec!["yes"]
    );
    assert_eq!(
        answers(
            &mut m,
            "L = [a, b|L], nb_setval(k, L), nb_getval(k, M), M = [P, Q, R, S|_], X = P-Q-R-S"
        ),
        vec!["a-b-a-b"]
    );
}

/// Every inline builtin ([`crate::machine::compile::Inline`]) answers as
/// its call does: over all argument tuples drawn from a set of terms of
/// every kind (unbound, atoms, small and big integers, floats, strings,
/// compounds, lists, expressions), the answers of a body that runs it in
/// place (followed by a second goal: a body of one goal is a call) and of a
/// call of it built with `=..` (which the inline form does not reach) are
/// the same list, bindings included, or the same error.
#[test]
fn inline_builtins_answer_as_their_calls_do() {
    let ops: &[(&str, usize)] = &[
        ("=", 2),
        ("==", 2),
        ("\\==", 2),
        ("var", 1),
        ("nonvar", 1),
        ("atom", 1),
        ("number", 1),
        ("integer", 1),
        ("float", 1),
        ("atomic", 1),
        ("compound", 1),
        ("callable", 1),
        ("is", 2),
        ("<", 2),
        (">", 2),
        ("=<", 2),
        (">=", 2),
        ("=:=", 2),
        ("=\\=", 2),
        ("arg", 3),
        ("functor", 3),
    ];
    let mut prog = String::from(
        "vals([_, a, foo, [], 3, -1, 0, 2, 2.5, 100000000000000000000, \"s\", f(_), \
         f(a, b), g(_, _, c), [1, 2], 1 + 2, 3 * 4 - 1, 7 // 0, 9223372036854775807 + 1, \
         max(2, 5) mod 3, -(1)]).\n\
         ok.\n\
         outcome(G, As, R) :- catch(findall(As, G, R), error(E, _), R = error(E)).\n",
    );
    for (i, (op, n)) in ops.iter().enumerate() {
        let vars: Vec<String> = (0..*n).map(|k| format!("A{k}")).collect();
        let vs = vars.join(", ");
        let q = crate::term::write::quoted_name(op);
        prog.push_str(&format!(
            "inl{i}({vs}) :- {q}({vs}), ok.\n\
             nat{i}({vs}) :- G =.. [{q}, {vs}], call(G).\n"
        ));
    }
    let mut m = machine(&prog);
    let mut checked = 0;
    for (i, (op, n)) in ops.iter().enumerate() {
        // The body runs the builtin in place.
        let p =
            m.db.lookup(crate::term::Atom::new(&format!("inl{i}")), *n as u32);
        let inline = p.is_some_and(|p| {
            matches!(
                p.clauses.load().first().map(|c| &c.body[0]),
                Some(crate::machine::compile::Instr::Inline(..))
            )
        });
        assert!(inline, "{op} is not inline");
        let vars: Vec<String> = (0..*n).map(|k| format!("A{k}")).collect();
        let vs = vars.join(", ");
        let draws: Vec<String> = vars.iter().map(|v| format!("member({v}, Vs)")).collect();
        let q = format!(
            "vals(Vs), findall(x, ({}), L), length(L, N), \
             forall(({}), (copy_term([{vs}], C), \
             outcome(inl{i}({vs}), [{vs}], R1), C = [{vs2}], \
             outcome(nat{i}({vs2}), [{vs2}], R2), \
             (R1 =@= R2 -> true ; throw(differ({op}, [{vs}], R1, R2))))), X = N",
            draws.join(", "),
            draws.join(", "),
            vs2 = (0..*n)
                .map(|k| format!("B{k}"))
                .collect::<Vec<_>>()
                .join(", "),
        );
        let a = answers(&mut m, &q);
        assert_eq!(a.len(), 1, "{op}: {a:?}");
        let count: usize = a[0].parse().unwrap_or_else(|_| panic!("{op}: {a:?}"));
        checked += count;
    }
    // 9 tests of one argument, 10 of two and 2 of three over 21 values.
    assert_eq!(checked, 9 * 21 + 10 * 21 * 21 + 2 * 21 * 21 * 21);
}

/// An evaluation of an expression that shares its subterms runs in steps
/// exponential in its size (`T = X-X` nested sixty times: 2^60 steps, in
/// one call of `is/2`); Ctrl-C stops it within a million steps (found by
/// the `run_program` fuzz target, where a time limit did not stop it).
#[test]
fn ctrl_c_stops_a_long_evaluation() {
    let mut m = machine(
        "deep(0, X, X) :- !.\n\
         deep(N, X, Y) :- N1 is N - 1, deep(N1, X - X, Y).\n",
    );
    let flag = m.interrupt.clone();
    let presser = std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_millis(200));
        flag.store(true, std::sync::atomic::Ordering::Relaxed);
    });
    let started = std::time::Instant::now();
    let a = answers(&mut m, "deep(60, 1, T), X is min(T, 2)");
    presser.join().expect("the presser thread ends");
    assert!(
        started.elapsed() < std::time::Duration::from_secs(20),
        "{a:?}"
    );
    assert_eq!(a.len(), 1, "{a:?}");
    assert!(a[0].starts_with("error"), "{a:?}");
}

/// Structures unify argument by argument without the general walk until an
/// argument needs it (`Machine::unify`'s fast path): the walk must take
/// over at any argument, with the rest after it, and a clash at any
/// argument must fail the whole. Each case puts the nested argument, or the
/// clash, at another position. `u/2` unifies in its body, so that no
/// compiled head takes the terms apart first.
#[test]
fn structures_unify_whichever_argument_needs_the_walk() {
    let mut m = machine("u(A, B) :- A = B.");
    for (q, want) in [
        ("u(f(g(b), Y, c), f(g(Z), d, c)), X = Z-Y", Some("b-d")),
        ("u(f(a, g(Z), Y), f(a, g(b), c)), X = Z-Y", Some("b-c")),
        (
            "u(f(a, Y, g(Z, W)), f(a, b, g(c, [Y]))), X = Z-W",
            Some("c-[b]"),
        ),
        ("u(f(V, h(V)), f(g(Y), h(g(1)))), X = V-Y", Some("g(1)-1")),
        ("T = f(T, a), S = f(S, a), u(T, S), X = ok", Some("ok")),
        ("u(f(a, g(_), c), f(a, g(_), d))", None),
        ("u(f(a, g(_), c), f(b, g(_), c))", None),
        ("u(f(g(1), h(2)), f(g(1), h(3)))", None),
        ("u(f(Y, g(Y)), f(1, g(2)))", None),
        ("u(f(a, b), g(a, b))", None),
        ("u(f(a, b), f(a, b, c))", None),
    ] {
        let want: Vec<String> = want.into_iter().map(String::from).collect();
        assert_eq!(answers(&mut m, q), want, "{q}");
    }
}

/// Arithmetic in a clause body is evaluated from the clause's template,
/// without building the expression (`fast_eval_template`): every operator
/// of the fast path, and some it leaves to the evaluator, in the shapes the
/// template path treats apart (an operator over two numbers or variables,
/// a nested expression, a unary operator), over values of every kind, must
/// answer, and raise, as `is/2` and the comparisons called on the built
/// term do. The reference adds zero six times over, deeper than any fast
/// path looks, so that the full evaluator computes it.
#[test]
fn arithmetic_from_the_template_answers_as_the_builtins_do() {
    let binary = [
        "+", "-", "*", "//", "mod", "rem", ">>", "<<", "/\\", "\\/", "min", "max", "/", "**",
        "div", "atan2",
    ];
    let mut prog = String::from(
        "vals([_, a, [], 3, -7, 0, 2, 63, 64, 2.5, 100000000000000000000, \
         9223372036854775807, -9223372036854775808, f(1), 1 + 2, max(2, 5) mod 3, -(1)]).\n\
         outcome(G, As, R) :- catch(findall(As, G, R), error(E, _), R = error(E)).\n\
         deep(E, ((((((E + 0) + 0) + 0) + 0) + 0) + 0)).\n\
         nat_is(R, E) :- deep(E, D), G =.. [is, R, D], call(G).\n\
         nat_lt(X, Y) :- deep(X, D), G =.. [<, D, Y], call(G).\n\
         nat_eq(X, Y) :- deep(Y, D), G =.. [=:=, X, D], call(G).\n",
    );
    // Each shape: the inline clause, and the expression it evaluates as a
    // term (for the builtin's call).
    let mut shapes = Vec::new();
    for (i, op) in binary.iter().enumerate() {
        let q = crate::term::write::quoted_name(op);
        for (j, (body, term)) in [
            ("R is {q}(A, B)", "E = {q}(A, B), nat_is(R, E)"),
            ("R is {q}(A, 3)", "E = {q}(A, 3), nat_is(R, E)"),
            ("R is {q}(7, B)", "E = {q}(7, B), nat_is(R, E)"),
            (
                "R is {q}(A, B) + {q}(B, 2)",
                "E = {q}(A, B) + {q}(B, 2), nat_is(R, E)",
            ),
            (
                "{q}(A, B) < B - 1, R = y",
                "E = {q}(A, B), nat_lt(E, B - 1), R = y",
            ),
            (
                "A + 1 =:= {q}(B, A), R = y",
                "E = {q}(B, A), nat_eq(A + 1, E), R = y",
            ),
        ]
        .iter()
        .enumerate()
        {
            let body = body.replace("{q}", &q);
            let term = term.replace("{q}", &q);
            prog.push_str(&format!(
                "inl_{i}_{j}(R, A, B) :- {body}.\nref_{i}_{j}(R, A, B) :- {term}.\n"
            ));
            shapes.push(format!("{i}_{j}"));
        }
    }
    for (j, op) in ["-", "abs", "sign"].iter().enumerate() {
        prog.push_str(&format!(
            "inl_u{j}(R, A, _) :- R is {op}(A) - 1.\n\
             ref_u{j}(R, A, _) :- E = {op}(A) - 1, nat_is(R, E).\n"
        ));
        shapes.push(format!("u{j}"));
    }
    let mut m = machine(&prog);
    let mut checked = 0;
    for s in &shapes {
        let q = format!(
            "vals(Vs), findall(x, (member(A, Vs), member(B, Vs)), L), length(L, N), \
             forall((member(A, Vs), member(B, Vs)), \
             (outcome(inl_{s}(R1, A, B), R1, O1), outcome(ref_{s}(R2, A, B), R2, O2), \
             (O1 =@= O2 -> true ; throw(differ({s}, A, B, O1, O2))))), X = N"
        );
        let a = answers(&mut m, &q);
        assert_eq!(a.len(), 1, "{s}: {a:?}");
        checked += a[0]
            .parse::<usize>()
            .unwrap_or_else(|_| panic!("{s}: {a:?}"));
    }
    assert_eq!(checked, shapes.len() * 17 * 17);
}

/// A body of inline builtins, cuts and `fail` before one call (or before
/// its end) runs on the head's slots without a frame (`Clause::prefix`). Each body
/// here answers, and raises, as the same body run by `call/1` (which runs
/// it in a frame); the bodies cover variables first met in the prefix and
/// used by the call, every kind of inline builtin, a failure in the
/// prefix, and builtins that must fall back to their call (an unbound or
/// non-numeric operand, `arg/3` out of range).
#[test]
fn an_inline_prefix_answers_as_the_same_body_in_a_frame() {
    let bodies = [
        "Y is X + 1, q(Y, Z)",
        "Y is X * 2 - 1, Y > 0, q(Y, Z)",
        "X > 1, Y = f(X, W), Y = f(_, W), q(Y, Z)",
        "Y = g(X, _), functor(Y, F, N), arg(1, Y, A), q(F/N-A, Z)",
        "arg(3, f(X), A), q(A, Z)",
        "var(V), V = X, nonvar(V), atom(X), q(V, Z)",
        "integer(X), X =:= 2, q(X, Z)",
        "X == a, q(X, Z)",
        "X \\== a, Y is X - 0, q(Y, Z)",
        "Y is X + W, q(Y, Z)",
        "Z = X",
        "X = 2, Z = two",
        "number(X), Y is X // 0, Z = Y",
        "atom(X), fail",
        "integer(X), X > 1, !, fail",
        "!, Z = X",
        // A guard, then a body that needs a frame made after it.
        "integer(X), X > 1, Y is X - 1, q(Y, A), q(A, Z)",
        "atom(X), !, q(X, A), Z = A",
        "nonvar(X), X = f(W), !, q(W, A), q(A, Z)",
        "Y is X * 3, ( Y > 4 -> Z = big(Y) ; Z = small(Y) )",
        "X \\== 0, Y = g(X, V), q(Y, A), Z = A-V",
        // Outputs met first in the prefix take their values directly.
        "A = B, B = X, A == X, q(A, Z)",
        "functor(X, F, N), arg(1, f(N), M), q(F-M, Z)",
        "Y = f(A, B), A = X, B = A, q(Y, Z)",
        "N is 3, arg(N, h(1, 2, X), A), A == X, q(A, Z)",
    ];
    let mut prog = String::from(
        "q(Y, Z) :- Z = got(Y).\n\
         vals([_, a, 0, 1, 2, 7, 2.5, f(1), \"s\"]).\n\
         outcome(G, As, R) :- catch(findall(As, G, R), error(E, _), R = error(E)).\n",
    );
    for (i, b) in bodies.iter().enumerate() {
        prog.push_str(&format!(
            "pre{i}(X, Z) :- {b}.\nref{i}(X, Z) :- call(({b})).\n"
        ));
    }
    let mut m = machine(&prog);
    for (i, body) in bodies.iter().enumerate() {
        // The compiled clause has the prefix form.
        let p =
            m.db.lookup(crate::term::Atom::new(&format!("pre{i}")), 2)
                .expect("defined");
        let prefix = p.clauses.load().first().map(|c| c.prefix);
        assert_ne!(prefix, Some(super::compile::NO_PREFIX), "{}", body);
        let q = format!(
            "vals(Vs), forall(member(X, Vs), (copy_term(X, Y), \
             outcome(pre{i}(X, Z1), X-Z1, O1), outcome(ref{i}(Y, Z2), Y-Z2, O2), \
             (O1 =@= O2 -> true ; throw(differ({i}, X, O1, O2))))), X = same"
        );
        assert_eq!(answers(&mut m, &q), vec!["same"], "{}", body);
    }
}

/// A cut in an inline prefix cuts the clause's alternatives, as in a frame.
#[test]
fn a_cut_in_an_inline_prefix_commits() {
    let mut m = machine(
        "p(X, Y) :- X > 1, !, Y = big.\n\
         p(X, Y) :- X > 0, !, Y is X * 10, r(Y).\n\
         p(_, small).\n\
         r(_).\n\
         s(X, Y) :- X > 1, !, Y = big, fail.\n\
         s(_, small).\n",
    );
    assert_eq!(answers(&mut m, "p(5, X)"), vec!["big"]);
    assert_eq!(answers(&mut m, "p(1, X)"), vec!["10"]);
    assert_eq!(answers(&mut m, "p(0, X)"), vec!["small"]);
    assert!(answers(&mut m, "s(5, _)").is_empty());
    assert_eq!(answers(&mut m, "s(0, X)"), vec!["small"]);
    assert_eq!(
        answers(&mut m, "findall(Y, (member(X, [3, 1, 0]), p(X, Y)), X)"),
        vec!["[big,10,small]"]
    );
}

/// Is every frame's clause owned by the engine's snapshots or its
/// [`super::Keep`]? (Frames point at their clauses without a count.)
fn every_frame_clause_is_owned(m: &Machine) -> bool {
    use std::collections::HashSet;
    let mut owned: HashSet<*const super::Clause> = HashSet::new();
    owned.insert(Arc::as_ptr(&m.catch_exit));
    let lists = m.pcache.iter().filter_map(|e| e.1.as_ref());
    for l in lists.chain(m.keep.retired.iter()) {
        owned.extend(l.iter().map(Arc::as_ptr));
    }
    owned.extend(m.keep.held.iter().map(Arc::as_ptr));
    m.frames.iter().all(|f| owned.contains(&f.clause))
}

#[test]
fn a_retracted_clause_runs_on_in_its_frame_while_the_program_churns() {
    // A frame points at its clause without a count of its own (see
    // `Keep`). Here the running clause retracts itself, and then enough
    // calls of changed predicates follow to sweep the engine's owners many
    // times over. At the first answer the clause's frame is still live
    // (`member/2` left a choicepoint in it) and must be owned; the rest of
    // its body must run as compiled on backtracking.
    let mut m = machine(
        ":- dynamic(self/1). :- dynamic(junk/1).
         self(X) :- retract((self(_) :- _)), churn(2000), member(Y, [1, 2]),
             A = f(Y, 2, 3), B = g(A, A), C = [B, B, B], length(C, N),
             X = done(N, A, B).
         churn(0) :- !.
         churn(N) :- \\+ self(_), assertz(junk(N)), junk(N), retract(junk(N)),
             assertz((junk(N) :- a, b, c, d, e)), retract((junk(N) :- _)),
             N1 is N - 1, churn(N1).",
    );
    let (g, vars, _) = goal(&mut m, "self(X)");
    m.roots.push(vars[0]);
    let text = |m: &mut Machine| {
        let x = m.roots[0];
        library::messages::term_text(m, x, true)
    };
    assert_eq!(m.start_query(g).ok(), Some(true));
    assert!(every_frame_clause_is_owned(&m));
    assert_eq!(text(&mut m), "done(3,f(1,2,3),g(f(1,2,3),f(1,2,3)))");
    assert_eq!(m.next_solution().ok(), Some(true));
    assert_eq!(text(&mut m), "done(3,f(2,2,3),g(f(2,2,3),f(2,2,3)))");
    assert_eq!(m.next_solution().ok(), Some(false));
    m.end_query();
    m.roots.clear();
    m.reset();
    // It is gone for the calls after.
    assert!(answers(&mut m, "self(X)").is_empty());
}

#[test]
fn what_frames_point_at_is_given_back_as_the_program_changes() {
    // Every change of a predicate retires the engine's snapshot of it; in
    // a long loop the owners are swept, not kept to the query's end.
    let mut m = machine(
        ":- dynamic(c/1).
         loop(0) :- !.
         loop(N) :- assertz(c(N)), c(N), retract(c(N)), call((true, true)),
             N1 is N - 1, loop(N1).",
    );
    let (g, _, _) = goal(&mut m, "loop(100000), statistics(inferences, X)");
    assert_eq!(m.start_query(g).ok(), Some(true));
    let kept = m.keep.retired.len() + m.keep.held.len();
    assert!(kept < 2 * super::KEEP_MIN, "{kept} owners kept");
    m.end_query();
    m.reset();
    assert_eq!(m.keep.retired.len() + m.keep.held.len(), 0);
}
