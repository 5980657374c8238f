//! Embedding: an engine with the interpreter's library and the world
//! library loaded, and goals run from text. Integration tests and criterion
//! benches use it; so can a program that embeds envision.

use envision_interpreter::library::load;
use envision_interpreter::machine::copy;
use envision_interpreter::{Cell, Database, Machine, PResult, PrologError};
use std::path::PathBuf;
use std::sync::Arc;

/// A fresh engine with every builtin and both preludes.
pub fn engine() -> PResult<Machine> {
    let db = Arc::new(Database::new());
    envision_interpreter::library::register_all(&db);
    crate::register(&db);
    let mut m = Machine::new(db);
    load::load_prelude(&mut m)?;
    crate::load_prelude(&mut m)?;
    Ok(m)
}

/// Run `goal` (Prolog text, without the final full stop) once; the values
/// of its named variables `want`, as numbers where they are numbers.
pub fn query(m: &mut Machine, goal: &str, want: &[&str]) -> PResult<Option<Vec<Option<f64>>>> {
    let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner()).clone();
    let flags = m.db.read_flags();
    let src = format!("{goal} .");
    let mut rd = envision_interpreter::reader::Reader::new(&src);
    let rt = match rd.next_term(&ops, &flags) {
        Ok(Some(rt)) => rt,
        _ => return Err(PrologError::Syntax(format!("cannot read goal: {goal}"))),
    };
    let mut vars = Vec::new();
    let g = copy::materialize(&mut m.heap, &rt.term, &mut vars);
    let ok = m.solve_once(g)?;
    let out = if ok {
        Some(
            want.iter()
                .map(|n| {
                    let v = rt
                        .var_names
                        .iter()
                        .find(|(name, _)| name == n)
                        .map(|(_, k)| vars[*k as usize])?;
                    match m.deref(v) {
                        Cell::Int(i) => Some(i as f64),
                        Cell::Flt(f) => Some(f),
                        _ => None,
                    }
                })
                .collect(),
        )
    } else {
        None
    };
    m.reset();
    Ok(out)
}

/// Does `goal` succeed?
pub fn holds(m: &mut Machine, goal: &str) -> PResult<bool> {
    Ok(query(m, goal, &[])?.is_some())
}

/// Run `goal` and panic with it if it does not succeed: for tests and
/// benches, which set up scenes goal by goal.
pub fn assert_holds(m: &mut Machine, goal: &str) {
    assert!(holds(m, goal).unwrap_or(false), "{goal}");
}

/// The folder of real models made by others (the PR2, the IAI kitchen,
/// household objects): `ENVISION_DATA` when it names a folder, else
/// `../shared/data` beside the checkout; `None` when neither exists, and
/// the tests that need it then say "skipped".
pub fn shared_data() -> Option<PathBuf> {
    if let Ok(d) = std::env::var("ENVISION_DATA") {
        let p = PathBuf::from(d);
        if p.is_dir() {
            return Some(p);
        }
    }
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data");
    p.is_dir().then_some(p)
}
