//! `writeq` output reads back as the same term, for every operator case:
//! prefix, infix and postfix operators of each type and priority, operators
//! as atoms and as arguments, negative numbers, special atoms, quoted atoms
//! with escapes, curly terms, lists, strings and deep nesting. The term read
//! back is compared with the original cell by cell, each read from its own
//! store.

use envision_interpreter::reader::{OpTable, OpType, Quotes, ReadFlags, Reader};
use envision_interpreter::term::write::{write_term, WriteOptions};
use envision_interpreter::term::{Atom, FlatTerm};

/// Double-quoted text as a string object (SWI's default), so that the
/// cases hold strings as well as code lists.
fn flags() -> ReadFlags {
    ReadFlags {
        double_quotes: Quotes::String,
        ..ReadFlags::default()
    }
}

fn read(text: &str, ops: &OpTable) -> FlatTerm {
    let src = format!("{text} .");
    match Reader::new(&src).next_term(ops, &flags()) {
        Ok(Some(rt)) => rt.term,
        other => panic!("cannot read {text:?}: {other:?}"),
    }
}

fn writeq(t: &FlatTerm, ops: &OpTable) -> String {
    let opts = WriteOptions {
        quoted: true,
        ..WriteOptions::default()
    };
    let mut s = String::new();
    write_term(t, t.root(), &opts, ops, &mut s);
    s
}

/// Write `text`'s term with `write`, read the text back and say how it
/// differs, if it does.
fn check_roundtrip(
    text: &str,
    ops: &OpTable,
    write: &dyn Fn(&FlatTerm, &OpTable) -> String,
) -> Result<(), String> {
    let t = read(text, ops);
    let w = write(&t, ops);
    let src = format!("{w} .");
    let t2 = match Reader::new(&src).next_term(ops, &flags()) {
        Ok(Some(rt)) => rt.term,
        other => {
            return Err(format!(
                "{text:?} was written {w:?}, which does not read: {other:?}"
            ))
        }
    };
    if t.is_variant(&t2) && t.nvars == t2.nvars {
        Ok(())
    } else {
        Err(format!(
            "{text:?} was written {w:?}, which reads back differently"
        ))
    }
}

fn roundtrip(text: &str, ops: &OpTable) {
    if let Err(e) = check_roundtrip(text, ops, &writeq) {
        panic!("{e}");
    }
}

/// The cases of every type: operators, numbers, atoms, strings, lists.
const CASES: &[&str] = &[
    "a:-b,c;d->e",
    "(a:-b):-c",
    "f((a:-b))",
    "f((a,b))",
    "f((a;b))",
    "f(;)",
    "f(:-, -, [-])",
    "- 1",
    "-(1)",
    "-(-(1))",
    "- (-1)",
    "-(a)",
    "-(-(a))",
    "1 - -1",
    "a- (-1)",
    "2-(3-4)",
    "(2-3)-4",
    "(2**3)**4",
    "2^3^4",
    "(2^3)^4",
    "\\+a",
    "\\+ (a,b)",
    "- (a,b)",
    "a=b",
    "x is 1+2*3",
    "(1+2)*3",
    "a mod b",
    "(a,b) mod c",
    "f(a mod b, c rem d)",
    "dynamic foo/1",
    "[a,b|c]",
    "[(a:-b)]",
    "[a|[]]",
    "{a,b}",
    "'{}'(x)",
    "'[]'",
    "[]",
    "{}",
    "'hello world'",
    "'it''s'",
    "'\\n\\t\\\\'",
    "'A'",
    "'_x'",
    "f(',', '|', '[]', '{}')",
    "(a===>b)===>c",
    "a===>(b===>c)",
    "a ++ ++",
    "not_op (not_op a)",
    "a @@",
    "(a @@) @@",
    "a= (\\+b)",
    "f(a:-b, c)",
    "a **> b **> c",
    "(a **> b) **> c",
    "f(X, Y, X)",
    "g(_, _)",
    "1.0e10",
    "1.5e-7",
    "-0.0",
    "123456789012345678901234567890",
    "-123456789012345678901234567890",
    "\"codes\"",
    "f(\"codes\", [\"\"], 0'c)",
    "[0'a, 0'b]",
    "0'a",
    "- - - a",
    "f(- 1, -(1), - a)",
    "(:-)",
    "(- , -)",
];

fn user_ops() -> OpTable {
    let mut ops = OpTable::with_defaults();
    // User operators of every type, as op/3 would add them.
    ops.add(700, OpType::Xfx, Atom::new("===>"));
    ops.add(200, OpType::Xf, Atom::new("@@"));
    ops.add(100, OpType::Yf, Atom::new("++"));
    ops.add(900, OpType::Fx, Atom::new("not_op"));
    ops.add(300, OpType::Xfy, Atom::new("**>"));
    ops
}

#[test]
fn every_operator_case_round_trips() {
    let ops = user_ops();
    for c in CASES {
        roundtrip(c, &ops);
    }
}

#[test]
fn deep_terms_round_trip_without_recursion() {
    let ops = OpTable::with_defaults();
    let mut s = String::new();
    for _ in 0..100_000 {
        s.push_str("f(");
    }
    s.push('a');
    for _ in 0..100_000 {
        s.push(')');
    }
    let h = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || roundtrip(&s, &ops))
        .expect("thread");
    h.join().expect("no stack overflow");
}

/// The check can fail: writers broken on purpose, each in a way that changes
/// a compound, a big integer or a string but still writes text that reads,
/// are caught on the cases they break. (The first version of this test read
/// both terms' roots from the first term's store, so it compared a compound,
/// a big integer or a string with itself and passed every one of these.)
#[test]
fn a_broken_writer_fails_the_check() {
    let ops = user_ops();
    type Writer = Box<dyn Fn(&FlatTerm, &OpTable) -> String>;
    let broken: Vec<(&str, Writer, &[&str])> = vec![
        (
            "drops the parentheses",
            Box::new(|t, o| writeq(t, o).replace(['(', ')'], " ")),
            &["f((a,b))", "2-(3-4)", "(2^3)^4", "(1+2)*3"],
        ),
        (
            "drops a big integer's last digit",
            Box::new(|t, o| {
                let w = writeq(t, o);
                if w.len() > 20 && w.ends_with('0') {
                    w[..w.len() - 1].to_string()
                } else {
                    w
                }
            }),
            &[
                "123456789012345678901234567890",
                "-123456789012345678901234567890",
            ],
        ),
        (
            "changes a string's text",
            Box::new(|t, o| writeq(t, o).replace("codes", "codez")),
            &["\"codes\"", "f(\"codes\", [])"],
        ),
        (
            "swaps the arguments of a compound",
            Box::new(|t, o| {
                writeq(t, o)
                    .replace("a=b", "b=a")
                    .replace("a mod b", "b mod a")
            }),
            &["a=b", "f(a mod b, c rem d)"],
        ),
        (
            "names every variable the same",
            Box::new(|t, o| writeq(t, o).replace("_G", "_A").replace("_1", "_0")),
            &["f(X, Y, X)"],
        ),
    ];
    for (how, w, breaks) in &broken {
        for c in *breaks {
            assert!(
                check_roundtrip(c, &ops, w.as_ref()).is_err(),
                "a writer that {how} passes the check on {c:?}"
            );
        }
    }
    // The honest writer passes every case the broken ones fail.
    for (_, _, breaks) in &broken {
        for c in *breaks {
            assert_eq!(check_roundtrip(c, &ops, &writeq), Ok(()), "{c}");
        }
    }
}

#[test]
fn variants_are_told_from_terms_that_differ() {
    let ops = OpTable::with_defaults();
    let same = [
        ("f(X, Y, X)", "f(A, B, A)"),
        ("[a, \"s\" | T]", "[a, \"s\" | U]"),
        (
            "g(123456789012345678901234567890)",
            "g(123456789012345678901234567890)",
        ),
        ("h(nan)", "h(nan)"),
    ];
    for (a, b) in same {
        let (ta, tb) = (read(a, &ops), read(b, &ops));
        assert!(ta.is_variant(&tb), "{a} ~ {b}");
    }
    let differ = [
        ("f(X, Y, X)", "f(A, B, B)"),
        ("f(X, X)", "f(A, B)"),
        ("f(A, B)", "f(X, X)"),
        ("[a]", "'[|]'(a)"),
        (
            "g(123456789012345678901234567890)",
            "g(123456789012345678901234567891)",
        ),
        ("\"ab\"", "\"ac\""),
        ("1.0", "1"),
        ("0.0", "-0.0"),
        ("f(a)", "f(a, b)"),
    ];
    for (a, b) in differ {
        let (ta, tb) = (read(a, &ops), read(b, &ops));
        assert!(!ta.is_variant(&tb), "{a} !~ {b}");
    }
}
