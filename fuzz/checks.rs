//! The checks the fuzz targets run, shared with the seeded test that runs
//! them on stable Rust in the ordinary `cargo test`
//! (`interpreter/tests/fuzz_seeded.rs` includes this file by path).
//!
//! Each check takes arbitrary bytes and panics only on a bug: the reader
//! must never panic or hang on any text, `writeq` output must read back as
//! the same term under the operator table in force, and a program must
//! consult and run under an inference limit without a panic in the engine,
//! with every query ending (the limit and the stack limit stop it).

use envision_interpreter::library;
use envision_interpreter::machine::copy;
use envision_interpreter::reader::{OpClass, OpTable, OpType, Quotes, ReadFlags, Reader};
use envision_interpreter::term::write::{write_term, WriteOptions};
use envision_interpreter::term::{Atom, Cell, FlatTerm};
use envision_interpreter::{Database, Machine};
use std::sync::Arc;

/// The most terms a check reads from one input: the reader skips a bad
/// clause and goes on, so a long input of many bad clauses still ends.
const MAX_TERMS: usize = 200;

/// The reader flags the checks vary: the `iso` flag and what double quotes
/// mean.
fn read_flags(iso: bool, strings: bool) -> ReadFlags {
    ReadFlags {
        double_quotes: if strings {
            Quotes::String
        } else {
            Quotes::Codes
        },
        iso,
        ..ReadFlags::default()
    }
}

/// The reader on arbitrary bytes (as UTF-8, bad bytes replaced), under
/// both readings of the `iso` flag: every term read or a syntax error,
/// never a panic, and the position always moves on.
pub fn read_bytes(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let ops = OpTable::with_defaults();
    for iso in [false, true] {
        let flags = read_flags(iso, !iso);
        let mut r = Reader::new(&text);
        for _ in 0..MAX_TERMS {
            let before = r.position();
            match r.next_term(&ops, &flags) {
                Ok(None) => break,
                Ok(Some(_)) | Err(envision_interpreter::reader::ReadError::Syntax { .. }) => {
                    assert!(
                        r.position() > before,
                        "the reader did not move on at byte {before} of {text:?}"
                    );
                }
                Err(envision_interpreter::reader::ReadError::Incomplete) => break,
            }
        }
    }
}

/// Operator names the first byte of a round-trip input may define: symbol
/// chars, letters, solo chars and names already operators.
const OP_NAMES: &[&str] = &[
    "++", "~", "#", "&", "**", "fy", "yf", "p", "$", "@@", "-", "+", "\\", "^", "?", "-->", "is",
    "=", "e", "dynamic",
];

const PRIORITIES: [u32; 8] = [1, 100, 200, 500, 700, 999, 1000, 1200];

/// The default operator table with the operators the leading bytes name
/// (three bytes each: name, type, priority), as `op/3` allows them under
/// ISO: no infix and postfix operator of one name.
fn ops_from(data: &[u8]) -> OpTable {
    let mut ops = OpTable::with_defaults();
    for c in data.chunks_exact(3) {
        let name = Atom::new(OP_NAMES[c[0] as usize % OP_NAMES.len()]);
        let typ = OpType::ALL[c[1] as usize % OpType::ALL.len()];
        let infix = typ.class() == OpClass::Infix;
        let postfix = typ.class() == OpClass::Postfix;
        if (infix && ops.postfix(name).is_some()) || (postfix && ops.infix(name).is_some()) {
            continue;
        }
        ops.add(PRIORITIES[c[2] as usize % PRIORITIES.len()], typ, name);
    }
    ops
}

/// `'$VAR'(N)` is written as a variable name by `writeq`: not the same term
/// read back.
fn has_numbervar(t: &FlatTerm) -> bool {
    t.cells
        .iter()
        .any(|c| matches!(c, Cell::Fun(f, 1) if f.name() == "$VAR"))
}

/// `writeq` and `write_canonical`, then read back: the same term. The first
/// byte says the flags (bit 0: `iso`, bit 1: strings for double quotes)
/// and how many operators the next bytes define (bits 2-4, three bytes
/// each); the rest is text, each term of which is written and read back
/// under that table. Terms that do not read are skipped.
pub fn writeq_read(data: &[u8]) {
    let Some((&head, rest)) = data.split_first() else {
        return;
    };
    let iso = head & 1 != 0;
    let flags = read_flags(iso, head & 2 != 0);
    let nops = ((head >> 2) & 7) as usize;
    let (opbytes, text) = rest.split_at((nops * 3).min(rest.len()));
    let ops = ops_from(opbytes);
    let text = String::from_utf8_lossy(text);
    let mut r = Reader::new(&text);
    for _ in 0..MAX_TERMS {
        let t = match r.next_term(&ops, &flags) {
            Ok(Some(rt)) => rt.term,
            Ok(None) | Err(envision_interpreter::reader::ReadError::Incomplete) => break,
            Err(_) => continue,
        };
        if has_numbervar(&t) {
            continue;
        }
        let writeq = WriteOptions {
            iso,
            ..WriteOptions::writeq()
        };
        let canonical = WriteOptions {
            iso,
            ..WriteOptions::canonical()
        };
        for (how, opts) in [("writeq", writeq), ("write_canonical", canonical)] {
            let mut out = String::new();
            write_term(&t, t.root(), &opts, &ops, &mut out);
            let src = format!("{out} .");
            match Reader::new(&src).next_term(&ops, &flags) {
                Ok(Some(back)) if t.is_variant(&back.term) => {}
                Ok(Some(back)) => {
                    let mut again = String::new();
                    write_term(&back.term, back.term.root(), &opts, &ops, &mut again);
                    panic!(
                        "{how} (iso={iso}) wrote {out:?}, which reads back as {again:?}; ops {:?}",
                        op_list(&ops)
                    );
                }
                other => panic!(
                    "{how} (iso={iso}) wrote {out:?}, which does not read back: {other:?}; ops {:?}",
                    op_list(&ops)
                ),
            }
        }
    }
}

/// The operators of `OP_NAMES` in a table, for a failure's message.
fn op_list(ops: &OpTable) -> Vec<String> {
    ops.all()
        .into_iter()
        .filter(|(_, _, a)| OP_NAMES.contains(&a.name()))
        .map(|(p, t, a)| format!("op({p}, {}, {:?})", t.name(), a.name()))
        .collect()
}

/// The bytes of an input, read as choices; past the end every choice is 0,
/// so any input makes a (small) program.
struct Choices<'a> {
    data: &'a [u8],
    at: usize,
}

impl Choices<'_> {
    fn below(&mut self, n: usize) -> usize {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b as usize % n
    }

    fn pick(&mut self, items: &[&'static str]) -> &'static str {
        items[self.below(items.len())]
    }

    fn done(&self) -> bool {
        self.at >= self.data.len()
    }
}

/// Atomic terms of the generated programs.
const ATOMICS: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "-1",
    "7",
    "255",
    "1114112",
    "100000",
    "0.5",
    "-2.5",
    "1.0e300",
    "1.0Inf",
    "a",
    "b",
    "[]",
    "''",
    "'hello world'",
    "f",
    "\"ab\"",
    "`xy`",
    "0'a",
    "123456789012345678901234567890",
    "-9223372036854775808",
    "9223372036854775807",
    "{}",
    "abc",
    "'\\n'",
    "é",
];

/// Functors (name/arity) of the generated compound terms: evaluable ones
/// too, so that `is/2` sees them.
const FUNCTORS: &[(&str, usize)] = &[
    ("f", 1),
    ("g", 2),
    ("+", 2),
    ("-", 2),
    ("*", 2),
    ("/", 2),
    ("//", 2),
    ("mod", 2),
    ("**", 2),
    ("^", 2),
    (">>", 2),
    ("<<", 2),
    ("-", 1),
    ("abs", 1),
    ("max", 2),
    ("min", 2),
    ("sqrt", 1),
    ("float", 1),
    ("integer", 1),
    ("truncate", 1),
    ("gcd", 2),
    ("msb", 1),
    ("atan2", 2),
    ("cot", 1),
    ("'.'", 2),
    ("'$VAR'", 1),
    ("{}", 1),
    ("-", 2),
];

/// Goals of the generated clause bodies: `#` is replaced by a term, `&` by
/// a goal (at most a few levels deep), `?` by a variable. `tab/1`'s count
/// goes through `min(_, 1000)` (which `tab/1` evaluates itself, so a
/// non-integer, an unbound or a negative count still reaches it): a count
/// such as 9223372036854775807 writes 2^26 spaces a call (`tab/1`'s
/// bound), about 40 ms, and a recursive program calls it hundreds of times
/// within the inference limit (one input took 94 s).
const GOALS: &[&str] = &[
    "p(#)",
    "q(#, #)",
    "r",
    "p(?)",
    "q(?, ?)",
    "!",
    "true",
    "fail",
    "(& ; &)",
    "(& -> & ; &)",
    "(& *-> & ; &)",
    "\\+ &",
    "call(&)",
    "once(&)",
    "catch(&, ?, true)",
    "findall(#, &, ?)",
    "forall(&, &)",
    "? is #",
    "? = #",
    "# == #",
    "# @< #",
    "compare(?, #, #)",
    "functor(?, #, #)",
    "functor(#, ?, ?)",
    "arg(#, #, ?)",
    "? =.. #",
    "# =.. ?",
    "copy_term(#, ?)",
    "atom_codes(#, ?)",
    "atom_codes(?, #)",
    "atom_chars(#, ?)",
    "atom_length(#, ?)",
    "atom_concat(#, #, ?)",
    "atom_concat(?, ?, #)",
    "sub_atom(#, ?, ?, ?, ?)",
    "number_codes(?, #)",
    "atom_number(#, ?)",
    "char_code(?, #)",
    "length(?, #)",
    "length(#, ?)",
    "between(#, #, ?)",
    "msort(#, ?)",
    "sort(#, ?)",
    "sort(0, @>=, #, ?)",
    "keysort(#, ?)",
    "assertz(d(#))",
    "retract(d(?))",
    "d(?)",
    "succ(?, #)",
    "plus(#, ?, #)",
    "term_to_atom(#, ?)",
    "format(atom(?), #, #)",
    "atom_to_term(#, ?, ?)",
    "with_output_to(string(?), writeq(#))",
    "with_output_to(string(?), print(#))",
    "string_concat(#, #, ?)",
    "split_string(#, #, #, ?)",
    "sub_string(#, ?, ?, ?, ?)",
    "number_string(?, #)",
    "nth0(#, #, ?)",
    "append(?, ?, #)",
    "reverse(#, ?)",
    "sum_list(#, ?)",
    "numlist(#, #, ?)",
    "last(#, ?)",
    "setof(?, &, ?)",
    "bagof(?, ?^(&), ?)",
    "aggregate_all(count, &, ?)",
    "call_with_inference_limit(&, #, ?)",
    "tab(0)",
    "throw(#)",
    "nb_setval(k, #)",
    "b_setval(k, #)",
    "nb_getval(k, ?)",
    "b_getval(k, ?)",
    "term_variables(#, ?)",
    "copy_term(#, ?)",
    "msort(?, ?)",
    "ground(#)",
    "callable(#)",
    "is_list(#)",
    "tab(min(#, 1000))",
    "succ_or_zero(#)",
    "p(#), p(?)",
    "atom_string(#, ?)",
    "string_code(#, #, ?)",
    "upcase_atom(#, ?)",
    "number_vars(#)",
    "numbervars(#, 0, ?)",
    "read_term_from_atom(#, ?, [])",
    "sort(#, #, #, ?)",
    "last([#, #], ?)",
    "max_list(#, ?)",
    "list_to_set(#, ?)",
    "subsumes_term(#, #)",
    "unify_with_occurs_check(?, #)",
    "tab(min(?, 1000))",
];

/// The goals without a goal inside (where the depth runs out).
const FLAT_GOALS: &[&str] = &[
    "p(#)",
    "r",
    "true",
    "fail",
    "? is #",
    "? = #",
    "atom_length(#, ?)",
    "d(?)",
];

/// Heads of the generated clauses.
const HEADS: &[&str] = &["p(#)", "q(#, #)", "r", "main", "p(?)", "q(?, ?)"];

/// Variable names of a clause.
const VARS: &[&str] = &["X", "Y", "Z", "W", "_"];

/// Append the text of `template` to `out`, its `#` filled by terms, `&`
/// by goals (`depth` levels deep at most) and `?` by variables, with an
/// explicit work stack (no recursion) and a budget of placeholders.
fn expand(c: &mut Choices, template: &'static str, depth: usize, out: &mut String) {
    enum Job {
        Text(&'static str, usize),
        Term(usize),
    }
    let mut work: Vec<Job> = vec![Job::Text(template, depth)];
    let mut budget = 300usize;
    while let Some(job) = work.pop() {
        match job {
            Job::Text(s, d) => {
                let Some(i) = s.find(['#', '&', '?']) else {
                    out.push_str(s);
                    continue;
                };
                out.push_str(&s[..i]);
                work.push(Job::Text(&s[i + 1..], d));
                budget = budget.saturating_sub(1);
                match s.as_bytes()[i] {
                    b'#' => work.push(Job::Term(d)),
                    b'&' => {
                        let g = if d == 0 || budget == 0 {
                            FLAT_GOALS[c.below(FLAT_GOALS.len())]
                        } else {
                            GOALS[c.below(GOALS.len())]
                        };
                        work.push(Job::Text(g, d.saturating_sub(1)));
                    }
                    _ => out.push_str(c.pick(VARS)),
                }
            }
            Job::Term(d) => {
                budget = budget.saturating_sub(1);
                let r = c.below(10);
                if d == 0 || budget == 0 || r < 4 {
                    out.push_str(c.pick(ATOMICS));
                } else if r < 6 {
                    out.push_str(c.pick(VARS));
                } else if r < 8 {
                    let (name, arity) = FUNCTORS[c.below(FUNCTORS.len())];
                    out.push_str(name);
                    out.push('(');
                    work.push(Job::Text(")", 0));
                    for k in (0..arity).rev() {
                        work.push(Job::Term(d - 1));
                        if k > 0 {
                            work.push(Job::Text(", ", 0));
                        }
                    }
                } else {
                    // A list of up to three elements, perhaps with a tail.
                    out.push('[');
                    work.push(Job::Text("]", 0));
                    if c.below(3) == 0 {
                        work.push(Job::Term(d - 1));
                        work.push(Job::Text("|", 0));
                    }
                    let n = 1 + c.below(3);
                    for k in (0..n).rev() {
                        work.push(Job::Term(d - 1));
                        if k > 0 {
                            work.push(Job::Text(", ", 0));
                        }
                    }
                }
            }
        }
    }
}

/// A small program from the input's bytes: up to eight clauses over
/// `p/1`, `q/2`, `r/0` and `main/0`, and the dynamic `d/1`.
pub fn program_text(data: &[u8]) -> String {
    let mut c = Choices { data, at: 0 };
    let mut text = String::from(":- dynamic(d/1).\n");
    let clauses = 1 + c.below(8);
    for _ in 0..clauses {
        let mut clause = String::new();
        let head = HEADS[c.below(HEADS.len())];
        expand(&mut c, head, 2, &mut clause);
        let goals = c.below(4);
        for k in 0..goals {
            clause.push_str(if k == 0 { " :-\n    " } else { ",\n    " });
            expand(&mut c, "&", 3, &mut clause);
        }
        clause.push_str(".\n");
        text.push_str(&clause);
        if c.done() {
            break;
        }
    }
    text
}

/// The inference limit each query runs under. It bounds the number of
/// inferences, not the work: a program that enumerates longer and longer
/// lists (`reverse(X, Y)`, `length(L, N)` with both unbound, each answer
/// unified, sorted or copied whole) does work quadratic in the limit, and
/// any recursive program runs to the limit in every query. At 5,000 such
/// programs took 1.9 ms per input on average (86 % of it in `reverse/2` and
/// `length/2` enumerations) against 0.17 ms at 1,000, for the same corpus.
pub const INFERENCE_LIMIT: u64 = 1000;

/// The wall-clock time a query may run, a backstop behind the inference
/// limit for work that makes few inferences (a native over big data, such
/// as writing a long list). It was added when the limit counted only calls
/// and a recursive clause such as
/// `p(_) :- (true ; p(a)), ((true ; true) ; (true ; true)).` ran for ever
/// under `(p(X), fail ; true)`, backtracking through inline control
/// constructs between two calls (found by this target). The engine now
/// counts taking a disjunction's other branch as an inference, and that
/// program stops at its limit (the seeded test `fuzz_seeded` runs it).
/// Past the deadline the next call or retry throws `time_limit_exceeded`,
/// which goes through `call_with_inference_limit/3`'s handler like any
/// other ball (so the limit must still be put back) and is caught by the
/// query's `catch/3`.
pub const QUERY_DEADLINE: std::time::Duration = std::time::Duration::from_millis(100);

/// The queries each generated program is asked, each under the inference
/// limit (`{L}` stands for it).
const QUERIES: &[&str] = &[
    "catch(call_with_inference_limit(main, {L}, _), _, true)",
    "catch(call_with_inference_limit(findall(X-Y, q(X, Y), _), {L}, _), _, true)",
    "catch(call_with_inference_limit((p(X), fail ; true), {L}, _), _, true)",
    "catch(call_with_inference_limit((r, p(X), q(X, _)), {L}, _), _, true)",
];

/// Consult the program the bytes make and ask it the queries, each under
/// an inference limit and a 64 MB stack limit: whatever the program does,
/// every query ends, and the engine neither panics nor leaves a limit in
/// force.
pub fn run_program(data: &[u8]) {
    let text = program_text(data);
    run_text(&text);
}

/// The predicates a generated program defines, cleared before the next
/// one is consulted.
const PROGRAM_PREDICATES: &[(&str, u32)] = &[("p", 1), ("q", 2), ("r", 0), ("main", 0), ("d", 1)];

/// The fuzz engine: one per thread, made (and its prelude loaded) once,
/// with its queries read once.
struct Fuzz {
    m: Machine,
    /// The text and term of each of `QUERIES`.
    queries: Vec<(String, FlatTerm)>,
    /// `nb_setval(k, [])`, asked before each program.
    clear_k: FlatTerm,
}

thread_local! {
    /// One engine per thread: a fresh one per input would spend nearly all
    /// the time loading the prelude.
    static ENGINE: std::cell::RefCell<Option<Fuzz>> = const { std::cell::RefCell::new(None) };
}

/// A new fuzz engine: the prelude loaded, the 64 MB stack limit set, and
/// `user_output` discarding what is written to it (the writing and the
/// stream's counts still done; only the bytes are dropped), so that a
/// program that writes a megabyte (`tab(1114112)`, perhaps a thousand times
/// on backtracking) costs no system calls and floods no terminal.
fn new_engine() -> Fuzz {
    let db = Arc::new(Database::new());
    library::register_all(&db);
    let mut m = Machine::new(db);
    library::load::load_prelude(&mut m).expect("the prelude loads");
    let stack = read_query(&mut m, "set_prolog_flag(stack_limit, 67108864)");
    let _ = ask(&mut m, &stack, None);
    if let Some(Some(s)) = m
        .ext::<library::streams::Streams>()
        .table
        .get_mut(library::streams::USER_OUTPUT)
    {
        s.sink = Some(library::streams::Sink::Null);
    }
    let queries = QUERIES
        .iter()
        .map(|q| {
            let q = q.replace("{L}", &INFERENCE_LIMIT.to_string());
            let t = read_query(&mut m, &q);
            (q, t)
        })
        .collect();
    let clear_k = read_query(&mut m, "nb_setval(k, [])");
    Fuzz {
        m,
        queries,
        clear_k,
    }
}

/// Consult `text` and ask it the queries (see `run_program`), in this
/// thread's engine, with the program's predicates and the global variable
/// it may set cleared first, so that one input does not see another's.
pub fn run_text(text: &str) {
    ENGINE.with(|e| {
        let mut slot = e.borrow_mut();
        let f = slot.get_or_insert_with(new_engine);
        let m = &mut f.m;
        for (name, arity) in PROGRAM_PREDICATES {
            m.db.pred(Atom::new(name), *arity).clear();
        }
        let _ = ask(m, &f.clear_k, None);
        if library::load::load_text(m, text, "fuzz").is_err() {
            // `halt/0` in a directive: nothing more to run.
            return;
        }
        for (q, t) in &f.queries {
            let limit = ask(m, t, Some(QUERY_DEADLINE));
            assert_eq!(limit, u64::MAX, "a limit left in force by {q} in {text}");
        }
    });
}

/// The term of the query `q`, read under the engine's operators and flags.
fn read_query(m: &mut Machine, q: &str) -> FlatTerm {
    let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner()).clone();
    let flags = m.db.read_flags();
    let src = format!("{q} .");
    let Ok(Some(rt)) = Reader::new(&src).next_term(&ops, &flags) else {
        panic!("the query {q:?} does not read");
    };
    rt.term
}

/// Run `q` to its first answer (within `deadline`, if given) and end the
/// query; an error is an outcome, not a failure of the check. The
/// inference limit in force after the first answer (or failure, or error)
/// comes back; `reset` lifts the deadline.
fn ask(m: &mut Machine, q: &FlatTerm, deadline: Option<std::time::Duration>) -> u64 {
    let mut vars = Vec::new();
    let g = copy::materialize(&mut m.heap, q, &mut vars);
    m.set_deadline(deadline.map(|d| std::time::Instant::now() + d));
    let _ = m.start_query(g);
    let limit = m.inference_limit();
    m.end_query();
    m.reset();
    limit
}
