//! System predicates: Prolog flags (ISO 13211-1 8.17), operators (8.14.3,
//! 8.14.4), and SWI-Prolog's global variables, `statistics/0,2`, garbage
//! collection, the environment and `shell/1,2`, `help/1`, and the random
//! numbers of `library(random)`.
//!
//! Flags that the engine reads (`double_quotes`, `back_quotes`, `unknown`,
//! `occurs_check`, `stack_limit`) live in the database's [`Flags`]; the
//! others are computed (`bounded`, `max_integer`, `version`, ...) or kept in
//! `Flags::other` when set. Errors are ISO's: an unknown flag is
//! `domain_error(prolog_flag, F)`, a bad value `domain_error(flag_value,
//! F+V)`, a read-only flag `permission_error(modify, flag, F)`.
//!
//! Every random choice of an engine (`random/1`, `random_between/3`,
//! `random_member/2`, `random_permutation/2`, ...) comes from one generator,
//! [`Rng`], kept in the engine's `ext` state: xoshiro256** seeded through
//! splitmix64. It starts from a seed taken from the clock and the process,
//! as SWI-Prolog's does, and `set_random(seed(N))` makes every later choice
//! of that engine reproducible.
//!
//! [`Flags`]: crate::machine::database::Flags

use crate::library::args::{bound2, int as int_arg, list_items, text as text_of};
use crate::library::database::answers;
use crate::machine::copy;
use crate::machine::database::{
    Builtin,
    NativeFn::{Det, NonDet},
};
use crate::machine::error::{Culprit, PResult, PrologError};
use crate::machine::handles::Escape;
use crate::machine::Machine;
use crate::reader::{OpClass, OpType, Quotes};
use crate::term::{atoms, Atom, Cell, FlatTerm, Store};
use std::any::Any;
use std::sync::OnceLock;
use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// The resumption state of a nondeterministic native.
type State = Option<Box<dyn Any + Send>>;

fn atom(s: &str) -> Cell {
    Cell::Atom(Atom::new(s))
}

/// `Culprit::Flat` of a heap term.
fn flat(m: &Machine, c: Cell) -> Culprit {
    Culprit::Flat(copy::flat_of(&m.heap, c))
}

// ------------------------------------------------------------------- flags

/// How a flag may change.
#[derive(Clone, Copy)]
enum Kind {
    /// Read-only.
    Fixed,
    /// One of these atoms.
    Choice(&'static [&'static str]),
    /// A positive integer.
    Positive,
    /// Any term.
    Any,
}

const BOOL: &[&str] = &["true", "false"];

/// The largest arity of a compound (`max_arity` under the `iso` flag): the
/// arity field of a functor cell.
pub const MAX_ARITY: u32 = u32::MAX;
const QUOTES: &[&str] = &["codes", "chars", "atom", "string"];

/// The flags envision knows, sorted by name.
const FLAGS: &[(&str, Kind)] = &[
    ("address_bits", Kind::Fixed),
    ("answer_write_options", Kind::Any),
    ("arch", Kind::Fixed),
    ("argv", Kind::Any),
    ("back_quotes", Kind::Choice(QUOTES)),
    ("bounded", Kind::Fixed),
    ("char_conversion", Kind::Choice(BOOL)),
    ("cpu_count", Kind::Fixed),
    ("debug", Kind::Choice(&["true", "false", "on", "off"])),
    ("dialect", Kind::Fixed),
    ("double_quotes", Kind::Choice(QUOTES)),
    ("encoding", Kind::Fixed),
    ("executable", Kind::Fixed),
    ("float_max", Kind::Fixed),
    ("float_max_integer", Kind::Fixed),
    ("float_min", Kind::Fixed),
    ("gc", Kind::Choice(BOOL)),
    ("integer_rounding_function", Kind::Fixed),
    ("iso", Kind::Choice(BOOL)),
    ("last_call_optimisation", Kind::Choice(BOOL)),
    ("max_arity", Kind::Fixed),
    ("max_char_code", Kind::Fixed),
    ("max_integer", Kind::Fixed),
    ("max_tagged_integer", Kind::Fixed),
    ("min_integer", Kind::Fixed),
    ("min_tagged_integer", Kind::Fixed),
    ("occurs_check", Kind::Choice(&["false", "true", "error"])),
    ("os_argv", Kind::Any),
    ("pid", Kind::Fixed),
    ("prefer_rationals", Kind::Fixed),
    ("stack_limit", Kind::Positive),
    ("unix", Kind::Fixed),
    ("unknown", Kind::Choice(&["error", "fail", "warning"])),
    ("verbose", Kind::Choice(&["normal", "silent"])),
    ("version", Kind::Fixed),
    ("version_data", Kind::Fixed),
];

fn flag_kind(name: &str) -> Option<Kind> {
    FLAGS.iter().find(|(n, _)| *n == name).map(|(_, k)| *k)
}

fn quotes_name(q: Quotes) -> &'static str {
    match q {
        Quotes::Codes => "codes",
        Quotes::Chars => "chars",
        Quotes::Atom => "atom",
        Quotes::String => "string",
    }
}

fn quotes_of(s: &str) -> Option<Quotes> {
    Some(match s {
        "codes" => Quotes::Codes,
        "chars" => Quotes::Chars,
        "atom" => Quotes::Atom,
        "string" => Quotes::String,
        _ => return None,
    })
}

/// envision's version as SWI's integer: 10000 * major + 100 * minor + patch.
fn version_parts() -> (i64, i64, i64) {
    let mut it = crate::VERSION
        .split('.')
        .map(|p| p.parse::<i64>().unwrap_or(0));
    (
        it.next().unwrap_or(0),
        it.next().unwrap_or(0),
        it.next().unwrap_or(0),
    )
}

fn atom_list(m: &mut Machine, items: impl Iterator<Item = String>) -> Cell {
    let cells: Vec<Cell> = items.map(|s| atom(&s)).collect();
    m.heap.list(&cells)
}

/// The value of a known or user flag, built on the heap.
fn flag_value(m: &mut Machine, name: Atom) -> Option<Cell> {
    let (dq, bq, unknown, occurs, limit, iso, stored) = {
        let f = m.db.flags.read().unwrap_or_else(|e| e.into_inner());
        (
            f.double_quotes,
            f.back_quotes,
            f.unknown,
            f.occurs_check,
            f.stack_limit,
            f.iso,
            f.other.get(&name).cloned(),
        )
    };
    if let Some(t) = stored {
        let mut vars = Vec::new();
        return Some(copy::materialize(&mut m.heap, &t, &mut vars));
    }
    let n = name.name();
    flag_kind(n)?;
    let (maj, min, pat) = version_parts();
    Some(match n {
        "address_bits" => Cell::Int(usize::BITS as i64),
        "answer_write_options" => {
            let q = m.heap.compound(Atom::new("quoted"), &[atom("true")]);
            let p = m.heap.compound(Atom::new("portray"), &[atom("true")]);
            let d = m.heap.compound(Atom::new("max_depth"), &[Cell::Int(10)]);
            let s = m
                .heap
                .compound(Atom::new("spacing"), &[atom("next_argument")]);
            m.heap.list(&[q, p, d, s])
        }
        "arch" => atom(&format!(
            "{}-{}",
            std::env::consts::ARCH,
            std::env::consts::OS
        )),
        "argv" => {
            // SWI: the program, then the arguments Prolog did not process
            // (those after `--`).
            let args: Vec<String> = std::env::args().collect();
            let rest = args
                .iter()
                .position(|a| a == "--")
                .map(|i| args[i + 1..].to_vec())
                .unwrap_or_default();
            let prog = args.first().cloned().unwrap_or_default();
            atom_list(m, std::iter::once(prog).chain(rest))
        }
        "os_argv" => atom_list(m, std::env::args()),
        "back_quotes" => atom(quotes_name(bq)),
        "double_quotes" => atom(quotes_name(dq)),
        "iso" => atom(if iso { "true" } else { "false" }),
        // ISO's `debug` flag is `on` or `off` (7.11.2.4); SWI-Prolog says
        // `false`.
        "debug" if iso => atom("off"),
        "bounded" | "prefer_rationals" | "char_conversion" | "debug" => atom("false"),
        "gc" | "last_call_optimisation" => atom("true"),
        "cpu_count" => Cell::Int(
            std::thread::available_parallelism()
                .map(|n| n.get() as i64)
                .unwrap_or(1),
        ),
        "dialect" => atom("envision"),
        "encoding" => atom("utf8"),
        "executable" => atom(
            &std::env::current_exe()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
        ),
        "float_max" => Cell::Flt(f64::MAX),
        "float_min" => Cell::Flt(f64::MIN_POSITIVE),
        "float_max_integer" => Cell::Flt(9007199254740992.0),
        "integer_rounding_function" => atom("toward_zero"),
        // ISO: an integer (7.11.1.3); SWI-Prolog: `unbounded`.
        "max_arity" if iso => Cell::Int(i64::from(MAX_ARITY)),
        "max_arity" => atom("unbounded"),
        "max_char_code" => Cell::Int(0x10ffff),
        // Integers are unbounded; these are the limits of the one-cell
        // (untagged big-integer free) representation.
        "max_integer" | "max_tagged_integer" => Cell::Int(i64::MAX),
        "min_integer" | "min_tagged_integer" => Cell::Int(i64::MIN),
        "occurs_check" => Cell::Atom(occurs),
        "pid" => Cell::Int(std::process::id() as i64),
        "stack_limit" => m.heap.int(limit.into()),
        "unix" => atom(if cfg!(unix) { "true" } else { "false" }),
        "unknown" => Cell::Atom(unknown),
        "verbose" => atom("normal"),
        "version" => Cell::Int(maj * 10000 + min * 100 + pat),
        "version_data" => {
            let nil = Cell::Atom(atoms::NIL);
            m.heap.compound(
                Atom::new("envision"),
                &[Cell::Int(maj), Cell::Int(min), Cell::Int(pat), nil],
            )
        }
        _ => return None,
    })
}

/// Every flag name: the known ones and those created by
/// `create_prolog_flag/3`, sorted.
fn flag_names(m: &Machine) -> Vec<Atom> {
    let mut v: Vec<Atom> = FLAGS.iter().map(|(n, _)| Atom::new(n)).collect();
    let f = m.db.flags.read().unwrap_or_else(|e| e.into_inner());
    for k in f.other.keys() {
        if !v.contains(k) {
            v.push(*k);
        }
    }
    v.sort_by(|a, b| a.name().cmp(b.name()));
    v
}

/// `current_prolog_flag(Flag, Value)`: ISO 8.17.2. An atom that names no
/// flag fails, as in SWI-Prolog.
fn current_prolog_flag(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    let f = m.deref(args[0]);
    match f {
        Cell::Atom(a) => match flag_value(m, a) {
            Some(v) => Ok(m.unify(args[1], v)),
            // ISO 8.17.2.3 c); SWI-Prolog fails.
            None if m.db.flags.read().map(|f| f.iso).unwrap_or(false) => Err(PrologError::Domain(
                Atom::new("prolog_flag"),
                Culprit::Atom(a),
            )),
            None => Ok(false),
        },
        Cell::Ref(_) => {
            let target = m.heap.compound(atoms::MINUS, &[f, args[1]]);
            answers(m, target, st, |m| {
                let mut out = Vec::new();
                for n in flag_names(m) {
                    if let Some(v) = flag_value(m, n) {
                        let p = m.heap.compound(atoms::MINUS, &[Cell::Atom(n), v]);
                        out.push(copy::flat_of(&m.heap, p));
                    }
                }
                Ok(out)
            })
        }
        _ => Err(PrologError::type_err("atom", f)),
    }
}

/// `domain_error(flag_value, Flag+Value)`.
fn bad_value(m: &mut Machine, f: Cell, v: Cell) -> PrologError {
    let c = m.heap.compound(atoms::PLUS, &[f, v]);
    PrologError::Domain(Atom::new("flag_value"), flat(m, c))
}

/// Is the term free of variables?
fn ground(m: &Machine, c: Cell) -> bool {
    let mut work = vec![c];
    while let Some(t) = work.pop() {
        match m.deref(t) {
            Cell::Ref(_) => return false,
            t @ (Cell::Cmp(_) | Cell::Lst(_)) => {
                if let Some((_, n, a)) = m.heap.functor_of(t) {
                    for k in 0..n {
                        work.push(m.heap.cell(a + k));
                    }
                }
            }
            _ => {}
        }
    }
    true
}

/// The flag and the value of `set_prolog_flag/2` and `create_prolog_flag/3`
/// (dereferenced) and the flag's name: both bound (ISO 8.17.1.3 a, b), the
/// flag an atom (c).
fn flag_args(m: &Machine, args: &[Cell]) -> PResult<(Cell, Atom, Cell)> {
    let (f, v) = bound2(m, args[0], args[1])?;
    let Cell::Atom(name) = f else {
        return Err(PrologError::type_err("atom", f));
    };
    Ok((f, name, v))
}

/// `set_prolog_flag(Flag, Value)`: ISO 8.17.1.
fn set_prolog_flag(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (f, name, v) = flag_args(m, args)?;
    let user_flag = {
        let fl = m.db.flags.read().unwrap_or_else(|e| e.into_inner());
        fl.other.contains_key(&name)
    };
    let kind = match flag_kind(name.name()) {
        Some(k) => k,
        None if user_flag => Kind::Any,
        None => {
            return Err(PrologError::Domain(
                Atom::new("prolog_flag"),
                Culprit::Atom(name),
            ))
        }
    };
    match kind {
        Kind::Fixed => Err(PrologError::Permission(
            Atom::new("modify"),
            Atom::new("flag"),
            Culprit::Atom(name),
        )),
        Kind::Choice(ok) => {
            let Cell::Atom(val) = v else {
                return Err(bad_value(m, f, v));
            };
            if !ok.contains(&val.name()) {
                return Err(bad_value(m, f, v));
            }
            let mut fl = m.db.flags.write().unwrap_or_else(|e| e.into_inner());
            match name.name() {
                "double_quotes" => {
                    fl.double_quotes = quotes_of(val.name()).unwrap_or(Quotes::Codes)
                }
                "back_quotes" => fl.back_quotes = quotes_of(val.name()).unwrap_or(Quotes::Codes),
                "unknown" => fl.unknown = val,
                "occurs_check" => fl.occurs_check = val,
                "iso" => fl.iso = val.name() == "true",
                _ => {
                    fl.other.insert(name, FlatTerm::atomic(v));
                }
            }
            Ok(true)
        }
        Kind::Positive => {
            let n = match v {
                Cell::Int(n) if n > 0 => n as u64,
                _ => return Err(bad_value(m, f, v)),
            };
            m.db.flags
                .write()
                .unwrap_or_else(|e| e.into_inner())
                .stack_limit = n;
            Ok(true)
        }
        Kind::Any => {
            if !ground(m, v) {
                return Err(PrologError::Instantiation);
            }
            store_other_flag(m, name, v);
            Ok(true)
        }
    }
}

/// `create_prolog_flag(Flag, Value, Options)` (SWI-Prolog): define a new
/// flag (options are accepted and ignored), or set an existing one.
fn create_prolog_flag(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, name, v) = flag_args(m, args)?;
    if flag_kind(name.name()).is_some() {
        return set_prolog_flag(m, args);
    }
    if !ground(m, v) {
        return Err(PrologError::Instantiation);
    }
    store_other_flag(m, name, v);
    Ok(true)
}

/// Keep a copy of a ground value for a flag the engine itself does not read.
fn store_other_flag(m: &mut Machine, name: Atom, v: Cell) {
    let t = copy::flat_of(&m.heap, v);
    m.handles_escape(&t, Escape::Kept);
    m.db.flags
        .write()
        .unwrap_or_else(|e| e.into_inner())
        .other
        .insert(name, t);
}

// --------------------------------------------------------------- operators

/// An operator priority (0..1200): ISO 8.14.3.3 b, d.
fn priority_of(m: &Machine, c: Cell) -> PResult<u32> {
    match m.deref(c) {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Int(p) if (0..=1200).contains(&p) => Ok(p as u32),
        c @ (Cell::Int(_) | Cell::Big(_)) => Err(PrologError::domain_err("operator_priority", c)),
        c => Err(PrologError::type_err("integer", c)),
    }
}

/// An operator specifier: ISO 8.14.3.3 c, e.
fn specifier_of(m: &Machine, c: Cell) -> PResult<OpType> {
    match m.deref(c) {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(a) => OpType::from_name(a.name())
            .ok_or_else(|| PrologError::domain_err("operator_specifier", Cell::Atom(a))),
        c => Err(PrologError::type_err("atom", c)),
    }
}

/// `op(Priority, Specifier, Operators)`: ISO 8.14.3 (with Cor.2's rules
/// for `|`). Everything is checked before the table changes.
fn op3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let p = priority_of(m, args[0])?;
    let typ = specifier_of(m, args[1])?;
    // The operator names: an atom or a list of atoms.
    // `user:(===>)` is the plain operator: envision has one module.
    let strip = |m: &Machine, c: Cell| crate::library::database::strip_module(m, c);
    let ops = strip(m, args[2]);
    let mut names = Vec::new();
    match ops {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(atoms::NIL) => {}
        Cell::Atom(a) => names.push(a),
        Cell::Lst(_) => {
            // The shared list reader: a partial list is an instantiation
            // error, a cyclic one `type_error(list, _)`.
            for item in list_items(m, ops)? {
                match strip(m, item) {
                    Cell::Ref(_) => return Err(PrologError::Instantiation),
                    Cell::Atom(x) => names.push(x),
                    x => return Err(PrologError::type_err("atom", x)),
                }
            }
        }
        c => return Err(PrologError::type_err("list", c)),
    }
    let create = |a: Atom| {
        PrologError::Permission(Atom::new("create"), Atom::new("operator"), Culprit::Atom(a))
    };
    {
        let table = m.db.ops.read().unwrap_or_else(|e| e.into_inner());
        for &a in &names {
            if a == atoms::COMMA {
                return Err(PrologError::Permission(
                    Atom::new("modify"),
                    Atom::new("operator"),
                    Culprit::Atom(a),
                ));
            }
            if a == atoms::BAR && (typ.class() != OpClass::Infix || (p > 0 && p < 1001)) {
                return Err(create(a));
            }
            if a == atoms::CURLY {
                return Err(create(a));
            }
            // ISO 6.3.4.3: no infix and postfix operator of the same name.
            let clash = match typ.class() {
                OpClass::Infix => table.postfix(a).is_some(),
                OpClass::Postfix => table.infix(a).is_some(),
                OpClass::Prefix => false,
            };
            if clash && p > 0 {
                return Err(create(a));
            }
        }
    }
    let mut table = m.db.ops.write().unwrap_or_else(|e| e.into_inner());
    for a in names {
        // A new definition replaces the one of the same class.
        table.add(0, typ, a);
        table.add(p, typ, a);
    }
    Ok(true)
}

/// `current_op(Priority, Specifier, Operator)`: ISO 8.14.4.
fn current_op3(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    match m.deref(args[0]) {
        Cell::Ref(_) => {}
        Cell::Int(p) if (0..=1200).contains(&p) => {}
        c => return Err(PrologError::domain_err("operator_priority", c)),
    }
    match m.deref(args[1]) {
        Cell::Ref(_) => {}
        Cell::Atom(a) if OpType::from_name(a.name()).is_some() => {}
        c => return Err(PrologError::domain_err("operator_specifier", c)),
    }
    let want = match m.deref(args[2]) {
        Cell::Ref(_) => None,
        Cell::Atom(a) => Some(a),
        c => return Err(PrologError::type_err("atom", c)),
    };
    let name = Atom::new("op");
    let target = m.heap.compound(name, &[args[0], args[1], args[2]]);
    answers(m, target, st, |m| {
        let table = m.db.ops.read().unwrap_or_else(|e| e.into_inner());
        Ok(table
            .all()
            .into_iter()
            .filter(|(_, _, a)| want.is_none_or(|w| w == *a))
            .map(|(p, t, a)| {
                let mut cells = vec![Cell::Cmp(1), Cell::Fun(name, 3)];
                cells.extend([Cell::Int(p as i64), atom(t.name()), Cell::Atom(a)]);
                FlatTerm {
                    cells,
                    ..Default::default()
                }
            })
            .collect())
    })
}

// -------------------------------------------------------- global variables

/// A global variable's key: an atom (SWI-Prolog).
fn key_of(m: &Machine, c: Cell) -> PResult<Atom> {
    match m.deref(c) {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(a) => Ok(a),
        c => Err(PrologError::type_err("atom", c)),
    }
}

/// `nb_setval(Key, Value)`: a copy of Value, kept on backtracking and
/// shared by the engines of the program.
fn nb_setval(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let k = key_of(m, args[0])?;
    let v = copy::flat_of(&m.heap, args[1]);
    m.handles_escape(&v, Escape::Kept);
    m.db.globals
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .insert(k, v);
    // The backtrackable value, if any, is superseded (SWI keeps one value
    // per key).
    m.bglobals.remove(&k);
    Ok(true)
}

/// `b_setval(Key, Value)`: Value itself (no copy), undone on backtracking.
fn b_setval(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let k = key_of(m, args[0])?;
    let v = m.deref(args[1]);
    m.set_bglobal(k, v);
    Ok(true)
}

/// The value of a global variable: the backtrackable one, else a copy of
/// the `nb_setval/2` one.
fn global_value(m: &mut Machine, k: Atom) -> Option<Cell> {
    if let Some(&v) = m.bglobals.get(&k) {
        return Some(v);
    }
    let t =
        m.db.globals
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(&k)
            .cloned()?;
    let mut vars = Vec::new();
    Some(copy::materialize(&mut m.heap, &t, &mut vars))
}

/// `nb_getval/2`, `b_getval/2`: `existence_error(variable, Key)` when the
/// key has no value, as in SWI-Prolog.
fn getval(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let k = key_of(m, args[0])?;
    match global_value(m, k) {
        Some(v) => Ok(m.unify(args[1], v)),
        None => Err(PrologError::Existence(
            Atom::new("variable"),
            Culprit::Atom(k),
        )),
    }
}

/// `nb_current(Key, Value)`: enumerate the global variables.
fn nb_current(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    match m.deref(args[0]) {
        Cell::Atom(k) => match global_value(m, k) {
            Some(v) => Ok(m.unify(args[1], v)),
            None => Ok(false),
        },
        Cell::Ref(_) => {
            let target = m.heap.compound(atoms::MINUS, &[args[0], args[1]]);
            answers(m, target, st, |m| {
                let mut keys: Vec<Atom> = m.bglobals.keys().copied().collect();
                keys.extend(
                    m.db.globals
                        .lock()
                        .unwrap_or_else(|e| e.into_inner())
                        .keys()
                        .copied(),
                );
                keys.sort_by(|a, b| a.name().cmp(b.name()));
                keys.dedup();
                let mut out = Vec::new();
                for k in keys {
                    if let Some(v) = global_value(m, k) {
                        let p = m.heap.compound(atoms::MINUS, &[Cell::Atom(k), v]);
                        out.push(copy::flat_of(&m.heap, p));
                    }
                }
                Ok(out)
            })
        }
        _ => Ok(false),
    }
}

// -------------------------------------------------------------- statistics

/// When the program started (set by the prelude's first directive).
static START: OnceLock<(Instant, SystemTime)> = OnceLock::new();

fn start() -> (Instant, SystemTime) {
    *START.get_or_init(|| (Instant::now(), SystemTime::now()))
}

/// `'$system_init'`: note the start time.
fn system_init(_m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    start();
    Ok(true)
}

/// CPU seconds of a clock (`CLOCK_THREAD_CPUTIME_ID` is the engine's).
fn cpu_secs(clock: libc::clockid_t) -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime only writes the timespec it is given.
    let r = unsafe { libc::clock_gettime(clock, &mut ts) };
    if r != 0 {
        return 0.0;
    }
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// System CPU seconds of the process.
fn system_secs() -> f64 {
    // SAFETY: an all-zero rusage is a valid value to overwrite.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: getrusage only writes the struct it is given.
    let r = unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut ru) };
    if r != 0 {
        return 0.0;
    }
    ru.ru_stime.tv_sec as f64 + ru.ru_stime.tv_usec as f64 * 1e-6
}

fn epoch_secs(t: SystemTime) -> f64 {
    t.duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

/// The "since last time" part of the `[Total, SinceLast]` keys.
#[derive(Default)]
struct Since {
    runtime: i64,
    walltime: i64,
    real_time: i64,
    system_time: i64,
}

/// `[Now, Now - Last]`, remembering Now.
fn pair(m: &mut Machine, now: i64, last: fn(&mut Since) -> &mut i64) -> Cell {
    let l = last(m.ext::<Since>());
    let d = now - *l;
    *l = now;
    m.heap.list(&[Cell::Int(now), Cell::Int(d)])
}

/// `statistics(Key, Value)` (SWI-Prolog's keys).
fn statistics2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let k = match m.deref(args[0]) {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(a) => a,
        c => return Err(PrologError::type_err("atom", c)),
    };
    let (heap, local, trail) = m.stack_bytes();
    let v = match k.name() {
        "runtime" => {
            let ms = (cpu_secs(libc::CLOCK_THREAD_CPUTIME_ID) * 1000.0) as i64;
            pair(m, ms, |s| &mut s.runtime)
        }
        "cputime" => Cell::Flt(cpu_secs(libc::CLOCK_THREAD_CPUTIME_ID)),
        "process_cputime" => Cell::Flt(cpu_secs(libc::CLOCK_PROCESS_CPUTIME_ID)),
        "walltime" => {
            let ms = start().0.elapsed().as_millis() as i64;
            pair(m, ms, |s| &mut s.walltime)
        }
        "real_time" => {
            let s = epoch_secs(SystemTime::now()) as i64;
            pair(m, s, |s| &mut s.real_time)
        }
        "system_time" => {
            let ms = (system_secs() * 1000.0) as i64;
            pair(m, ms, |s| &mut s.system_time)
        }
        "inferences" => m.heap.int(m.inferences.into()),
        "epoch" | "process_epoch" => Cell::Flt(epoch_secs(start().1)),
        "atoms" => Cell::Int(Atom::count() as i64),
        "predicates" => Cell::Int(m.db.all_preds().len() as i64),
        "clauses" => Cell::Int(
            m.db.all_preds()
                .iter()
                .map(|p| p.clauses.load().len() as i64)
                .sum(),
        ),
        "stack" => Cell::Int((heap + local + trail) as i64),
        "globalused" => Cell::Int(heap as i64),
        "localused" => Cell::Int(local as i64),
        "trailused" => Cell::Int(trail as i64),
        "stack_limit" => {
            let l = m.db.flags.read().map(|f| f.stack_limit).unwrap_or(1 << 30);
            m.heap.int(l.into())
        }
        "garbage_collection" => {
            // [Count, BytesFreed, Milliseconds, BytesLeft], as SWI-Prolog.
            let cell = std::mem::size_of::<Cell>() as u64;
            let freed = m.gc_reclaimed * cell;
            let (c, f) = (Cell::Int(m.gc_count as i64), m.heap.int(freed.into()));
            let ms = Cell::Int(m.gc_time.as_millis() as i64);
            let left = m.heap.int((m.gc_left * cell).into());
            m.heap.list(&[c, f, ms, left])
        }
        _ => {
            return Err(PrologError::Domain(
                Atom::new("statistics_key"),
                Culprit::Atom(k),
            ))
        }
    };
    Ok(m.unify(args[1], v))
}

/// `1234567` as `1,234,567`.
fn grouped(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    out
}

/// `statistics/0`: a summary on `user_error`, in the spirit of SWI's.
fn statistics0(m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    let cpu = cpu_secs(libc::CLOCK_THREAD_CPUTIME_ID);
    let preds = m.db.all_preds();
    let nclauses: usize = preds.iter().map(|p| p.clauses.load().len()).sum();
    let (heap, local, trail) = m.stack_bytes();
    let text = format!(
        "% {:.3} seconds cpu time for {} inferences\n\
         % {} atoms, {} predicates, {} clauses\n\
         % Stacks: {} bytes heap, {} bytes local, {} bytes trail (limit {} bytes)\n\
         % {} garbage collections reclaimed {} bytes\n",
        cpu,
        grouped(m.inferences),
        grouped(Atom::count() as u64),
        grouped(preds.len() as u64),
        grouped(nclauses as u64),
        grouped(heap as u64),
        grouped(local as u64),
        grouped(trail as u64),
        grouped(m.db.flags.read().map(|f| f.stack_limit).unwrap_or(1 << 30)),
        grouped(m.gc_count),
        grouped(m.gc_reclaimed * std::mem::size_of::<Cell>() as u64),
    );
    to_user_error(m, &text);
    Ok(true)
}

/// Write to `user_error`, after flushing `user_output` so that the two
/// interleave as written.
fn to_user_error(m: &mut Machine, s: &str) {
    crate::library::flush_user_output(m);
    if let Some(Some(e)) = m
        .ext::<crate::library::streams::Streams>()
        .table
        .get_mut(crate::library::streams::USER_ERROR)
    {
        e.write_str(s);
    }
}

/// `garbage_collect/0`.
/// `'$panic'(+Text)`: a Rust panic with `Text`, on purpose. Nothing a
/// program should call: it exists so that tests can show that a panic in
/// native code (a bug) becomes `error(system_error(Message), Context)` at
/// every entry point (queries, `-g`, `-t`, directives, initialization).
fn panic1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let t = crate::library::messages::term_text(m, args[0], false);
    panic!("{t}")
}

fn garbage_collect(m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    m.gc();
    Ok(true)
}

// ------------------------------------------------------------- environment

/// `getenv(Name, Value)`: fails when the variable is not set.
fn getenv2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let n = text_of(m, args[0])?;
    match std::env::var_os(&n) {
        Some(v) if !n.is_empty() && !n.contains('=') => {
            let v = atom(&v.to_string_lossy());
            Ok(m.unify(args[1], v))
        }
        _ => Ok(false),
    }
}

/// `setenv(Name, Value)`.
fn setenv2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let n = text_of(m, args[0])?;
    let v = text_of(m, args[1])?;
    if n.is_empty() || n.contains('=') || n.contains('\0') || v.contains('\0') {
        return Err(PrologError::domain_err(
            "environment_variable",
            m.deref(args[0]),
        ));
    }
    std::env::set_var(n, v);
    Ok(true)
}

/// `unsetenv(Name)`: succeeds also when the variable is not set.
fn unsetenv1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let n = text_of(m, args[0])?;
    if !n.is_empty() && !n.contains('=') && !n.contains('\0') {
        std::env::remove_var(n);
    }
    Ok(true)
}

/// Run a command with `sh -c`; its exit status (128 + signal when killed).
fn run_shell(m: &mut Machine, c: Cell) -> PResult<i64> {
    let cmd = text_of(m, c)?;
    crate::library::flush_all(m);
    let st = std::process::Command::new("sh")
        .arg("-c")
        .arg(&cmd)
        .status()
        .map_err(|_| {
            PrologError::Existence(Atom::new("program"), Culprit::Atom(Atom::new("sh")))
        })?;
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = st.signal() {
            return Ok(128 + sig as i64);
        }
    }
    Ok(st.code().unwrap_or(1) as i64)
}

/// `shell(Command)`: succeeds when the command exits with status 0.
fn shell1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(run_shell(m, args[0])? == 0)
}

/// `shell(Command, Status)`.
fn shell2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let s = run_shell(m, args[0])?;
    Ok(m.unify(args[1], Cell::Int(s)))
}

// -------------------------------------------------------------------- help

/// The `%% name(Args)` doc comments of the library sources for
/// `name/arity` (or any arity): (arity, head line, prose).
fn prelude_docs(
    sources: &[(String, String)],
    name: &str,
    arity: Option<u32>,
) -> Vec<(u32, String, String)> {
    let mut out = Vec::new();
    for (_, text) in sources {
        let lines: Vec<&str> = text.lines().collect();
        for (i, l) in lines.iter().enumerate() {
            let Some(head) = l.strip_prefix("%% ") else {
                continue;
            };
            let head = head.trim();
            let Some(rest) = head.strip_prefix(name) else {
                continue;
            };
            let ar = if rest.is_empty() {
                0
            } else if let Some(inner) = rest.strip_prefix('(').and_then(|r| r.strip_suffix(')')) {
                // Count the top-level commas of the argument list.
                let mut depth = 0;
                let mut n = 1;
                for ch in inner.chars() {
                    match ch {
                        '(' | '[' | '{' => depth += 1,
                        ')' | ']' | '}' => depth -= 1,
                        ',' if depth == 0 => n += 1,
                        _ => {}
                    }
                }
                n
            } else {
                continue;
            };
            if arity.is_some_and(|a| a != ar) {
                continue;
            }
            let mut prose = Vec::new();
            for p in &lines[i + 1..] {
                match p.strip_prefix('%') {
                    Some(t) if !t.starts_with('%') => prose.push(t.trim()),
                    _ => break,
                }
            }
            out.push((ar, head.to_string(), prose.join(" ")));
        }
    }
    out
}

/// `help(Name)`, `help(Name/Arity)`: the modes and documentation of the
/// predicates of that name.
fn help1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let spec = crate::library::database::strip_module(m, args[0]);
    let (name, arity) = match spec {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(a) => (a, None),
        _ => match m.heap.functor_of(spec) {
            Some((f, 2, a)) if f == atoms::SLASH || f.name() == "//" => {
                let n = m.deref(m.heap.cell(a));
                let ar = m.deref(m.heap.cell(a + 1));
                let extra = if f == atoms::SLASH { 0 } else { 2 };
                match (n, ar) {
                    (Cell::Atom(n), Cell::Int(k)) if k >= 0 => (n, Some(k as u32 + extra)),
                    (Cell::Atom(n), Cell::Ref(_)) => (n, None),
                    (Cell::Ref(_), _) => return Err(PrologError::Instantiation),
                    _ => return Err(PrologError::type_err("predicate_indicator", spec)),
                }
            }
            _ => return Err(PrologError::type_err("predicate_indicator", spec)),
        },
    };
    let mut text = String::new();
    let mut natives: Vec<(u32, String)> = m
        .db
        .all_preds()
        .iter()
        .filter(|p| p.name == name && arity.is_none_or(|a| a == p.arity))
        .filter_map(|p| p.native.get().map(|n| (p.arity, n)))
        .map(|(ar, n)| {
            let mut head =
                crate::library::messages::flat_text(m, &FlatTerm::atomic(Cell::Atom(name)), true);
            if ar > 0 {
                head.push('(');
                head.push_str(n.modes);
                head.push(')');
            }
            (ar, format!("{head}: {}\n", n.doc))
        })
        .collect();
    let sources =
        m.db.library_sources
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
    let mut docs: Vec<(u32, String)> = prelude_docs(&sources, name.name(), arity)
        .into_iter()
        .map(|(ar, head, prose)| {
            if prose.is_empty() {
                (ar, format!("{head}\n"))
            } else {
                (ar, format!("{head}: {prose}\n"))
            }
        })
        .collect();
    natives.append(&mut docs);
    natives.sort_by_key(|(ar, _)| *ar);
    for (_, t) in &natives {
        text.push_str(t);
    }
    if natives.is_empty() {
        let what = crate::library::messages::term_text(m, spec, true);
        to_user_error(m, &format!("Warning: No help for {what}.\n"));
        return Ok(true);
    }
    crate::library::write_out(m, &text);
    Ok(true)
}

// ------------------------------------------------------------------ random

/// The random generator of an engine, shared with arithmetic's `random/1`
/// and `random_float` functions and with the world library's sampling: one
/// per engine (`m.ext::<Rng>()`), starting from a fixed seed, so that
/// `set_random(seed(N))` (or nothing at all) makes a run reproducible.
pub use crate::library::arith::Rng;

/// `set_random(seed(Seed))`: Seed an integer, or `random` for a fresh seed.
fn set_random1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let opt = m.deref(args[0]);
    if let Cell::Ref(_) = opt {
        return Err(PrologError::Instantiation);
    }
    let Some((f, 1, a)) = m.heap.functor_of(opt).filter(|x| x.0.name() == "seed") else {
        return Err(PrologError::domain_err("random_option", opt));
    };
    let _ = f;
    let seed = match m.deref(m.heap.cell(a)) {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Int(n) => n as u64,
        Cell::Big(i) => {
            let (_, digits) = m.heap.big(i).to_u64_digits();
            digits.iter().fold(0u64, |h, d| {
                h.rotate_left(17) ^ d.wrapping_mul(0x9e3779b97f4a7c15)
            })
        }
        Cell::Atom(r) if r.name() == "random" => Rng::default().next_u64(),
        c => return Err(PrologError::type_err("seed", c)),
    };
    *m.ext::<Rng>() = Rng::seeded(seed);
    Ok(true)
}

/// `random(X)`: X is a float in (0.0, 1.0).
fn random1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let f = m.ext::<Rng>().float();
    Ok(m.unify(args[0], Cell::Flt(f)))
}

/// A uniform integer in `lo..=hi` (`lo <= hi`).
fn between_incl(m: &mut Machine, lo: i64, hi: i64) -> i64 {
    let span = (hi as i128 - lo as i128) as u128 + 1;
    let r = if span > u64::MAX as u128 {
        m.ext::<Rng>().next_u64() as i128
    } else {
        m.ext::<Rng>().below(span as u64) as i128
    };
    (lo as i128 + r) as i64
}

/// `random_between(L, H, X)`: an integer with L =< X =< H; fails when H < L.
fn random_between3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let lo = int_arg(m, args[0])?;
    let hi = int_arg(m, args[1])?;
    if hi < lo {
        return Ok(false);
    }
    let x = between_incl(m, lo, hi);
    Ok(m.unify(args[2], Cell::Int(x)))
}

/// `random(L, H, X)`: an integer L =< X < H when both are integers, else
/// a float L =< X < H (SWI `library(random)`).
fn random3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (l, h) = (m.deref(args[0]), m.deref(args[1]));
    match (l, h) {
        (Cell::Ref(_), _) | (_, Cell::Ref(_)) => Err(PrologError::Instantiation),
        (Cell::Int(lo), Cell::Int(hi)) => {
            if hi <= lo {
                return Ok(false);
            }
            let x = between_incl(m, lo, hi - 1);
            Ok(m.unify(args[2], Cell::Int(x)))
        }
        _ => {
            let num = |c: Cell| match c {
                Cell::Int(n) => Ok(n as f64),
                Cell::Flt(f) => Ok(f),
                c => Err(PrologError::type_err("number", c)),
            };
            let (lo, hi) = (num(l)?, num(h)?);
            let f = m.ext::<Rng>().float();
            Ok(m.unify(args[2], Cell::Flt(lo + (hi - lo) * f)))
        }
    }
}

/// `random_member(X, List)`: X is a random element; fails on `[]`.
fn random_member2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let items = list_items(m, args[1])?;
    if items.is_empty() {
        return Ok(false);
    }
    let i = m.ext::<Rng>().below(items.len() as u64) as usize;
    Ok(m.unify(args[0], items[i]))
}

/// `random_permutation(List, Perm)`: a random permutation (Fisher-Yates),
/// in either direction.
fn random_permutation2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (from, to) = match list_items(m, args[0]) {
        Ok(v) => (v, args[1]),
        Err(PrologError::Instantiation) => match list_items(m, args[1]) {
            Ok(v) => (v, args[0]),
            Err(e) => {
                return Err(match e {
                    PrologError::Type(..) => PrologError::Instantiation,
                    e => e,
                })
            }
        },
        Err(e) => return Err(e),
    };
    let mut v = from;
    for i in (1..v.len()).rev() {
        let j = m.ext::<Rng>().below(i as u64 + 1) as usize;
        v.swap(i, j);
    }
    let l = m.heap.list(&v);
    Ok(m.unify(to, l))
}

// ------------------------------------------------------------------- table

/// This file's table.
pub const SYSTEM: &[Builtin] = &[
    builtin!(
        "$panic",
        1,
        Det(panic1),
        "+term",
        "A Rust panic, on purpose: tests that panics become system_error.",
        false
    ),
    builtin!(
        "set_prolog_flag",
        2,
        Det(set_prolog_flag),
        "+atom, +term",
        "Set a Prolog flag (double_quotes, unknown, occurs_check, stack_limit, ...).",
        true
    ),
    builtin!(
        "current_prolog_flag",
        2,
        NonDet(current_prolog_flag),
        "?atom, ?term",
        "Flag has Value; enumerates the flags when Flag is unbound.",
        true
    ),
    builtin!(
        "prolog_flag",
        2,
        NonDet(current_prolog_flag),
        "?atom, ?term",
        "Same as current_prolog_flag/2.",
        false
    ),
    builtin!(
        "create_prolog_flag",
        3,
        Det(create_prolog_flag),
        "+atom, +term, +list",
        "Create a new flag (or set an existing one); the options are ignored.",
        false
    ),
    builtin!(
        "op",
        3,
        Det(op3),
        "+integer, +atom, +atom_or_atom_list",
        "Define operators (priority 0 removes them).",
        true
    ),
    builtin!(
        "current_op",
        3,
        NonDet(current_op3),
        "?integer, ?atom, ?atom",
        "Operator is an operator of that priority and type.",
        true
    ),
    builtin!(
        "nb_setval",
        2,
        Det(nb_setval),
        "+atom, +term",
        "Set a global variable to a copy of Value (kept on backtracking).",
        false
    ),
    builtin!(
        "b_setval",
        2,
        Det(b_setval),
        "+atom, +term",
        "Set a global variable to Value, undone on backtracking.",
        false
    ),
    builtin!(
        "nb_getval",
        2,
        Det(getval),
        "+atom, -term",
        "The value of a global variable.",
        false
    ),
    builtin!(
        "b_getval",
        2,
        Det(getval),
        "+atom, -term",
        "The value of a global variable.",
        false
    ),
    builtin!(
        "nb_current",
        2,
        NonDet(nb_current),
        "?atom, ?term",
        "Enumerate the global variables and their values.",
        false
    ),
    builtin!(
        "statistics",
        2,
        Det(statistics2),
        "+atom, -term",
        "runtime, cputime, walltime, real_time, inferences, process_cputime, epoch, ...",
        false
    ),
    builtin!(
        "statistics",
        0,
        Det(statistics0),
        "",
        "Print a summary of time and memory used on user_error.",
        false
    ),
    builtin!(
        "garbage_collect",
        0,
        Det(garbage_collect),
        "",
        "Collect heap garbage now.",
        false
    ),
    builtin!(
        "$system_init",
        0,
        Det(system_init),
        "",
        "Internal: note the start time.",
        false
    ),
    builtin!(
        "getenv",
        2,
        Det(getenv2),
        "+text, -atom",
        "The value of an environment variable; fails when it is not set.",
        false
    ),
    builtin!(
        "setenv",
        2,
        Det(setenv2),
        "+text, +text",
        "Set an environment variable.",
        false
    ),
    builtin!(
        "unsetenv",
        1,
        Det(unsetenv1),
        "+text",
        "Remove an environment variable.",
        false
    ),
    builtin!(
        "shell",
        1,
        Det(shell1),
        "+text",
        "Run a command with sh; succeed if it exits with status 0.",
        false
    ),
    builtin!(
        "shell",
        2,
        Det(shell2),
        "+text, -integer",
        "Run a command with sh; Status is its exit status.",
        false
    ),
    builtin!(
        "help",
        1,
        Det(help1),
        "+predicate_indicator",
        "Print the modes and documentation of the predicates Name or Name/Arity.",
        false
    ),
    builtin!(
        "set_random",
        1,
        Det(set_random1),
        "+option",
        "seed(N) makes the random choices of this engine reproducible; seed(random) reseeds.",
        false
    ),
    builtin!(
        "random",
        1,
        Det(random1),
        "-float",
        "A random float in the open interval (0.0, 1.0).",
        false
    ),
    builtin!(
        "random",
        3,
        Det(random3),
        "+number, +number, -number",
        "A random integer L =< X < H (a float when L or H is one).",
        false
    ),
    builtin!(
        "random_between",
        3,
        Det(random_between3),
        "+integer, +integer, -integer",
        "A random integer L =< X =< H.",
        false
    ),
    builtin!(
        "random_member",
        2,
        Det(random_member2),
        "-term, +list",
        "A random element of List.",
        false
    ),
    builtin!(
        "random_permutation",
        2,
        Det(random_permutation2),
        "?list, ?list",
        "Perm is a random permutation of List.",
        false
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rng_is_reproducible_and_in_range() {
        let mut a = Rng::seeded(42);
        let mut b = Rng::seeded(42);
        for _ in 0..1000 {
            assert_eq!(a.next_u64(), b.next_u64());
            let f = a.float();
            assert!(f > 0.0 && f < 1.0);
            b.float();
            assert!(a.below(7) < 7);
            b.below(7);
        }
        assert_ne!(Rng::seeded(1).next_u64(), Rng::seeded(2).next_u64());
    }

    #[test]
    fn prelude_doc_comments() {
        let src: Vec<(String, String)> = crate::library::PRELUDE
            .iter()
            .map(|(f, t)| (f.to_string(), t.to_string()))
            .collect();
        let d = prelude_docs(&src, "once", Some(1));
        assert_eq!(d.len(), 1);
        assert!(d[0].1.starts_with("once("));
        assert!(!d[0].2.is_empty());
        assert!(prelude_docs(&src, "once", Some(2)).is_empty());
    }

    #[test]
    fn grouping() {
        assert_eq!(grouped(0), "0");
        assert_eq!(grouped(999), "999");
        assert_eq!(grouped(1000), "1,000");
        assert_eq!(grouped(1234567), "1,234,567");
    }
}
