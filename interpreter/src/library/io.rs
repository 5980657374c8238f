//! Input and output (ISO 13211-1 7.10, 8.11-8.14, and SWI-Prolog's
//! extensions): opening and closing streams, the current streams and their
//! properties, character, code and byte I/O, term output (`write/1` and
//! friends, `write_term/2` options), term input (`read_term/2` options),
//! `format/1,2,3`, `print_message/2`, file-system tests, Edinburgh I/O and
//! `char_conversion/2`.
//!
//! The stream table itself is `streams.rs`; this file turns Prolog arguments
//! into stream indices, checks them in the order ISO lists the errors (for
//! `get_char/2`: stream instantiation, then the character's type, then the
//! stream's domain, existence, direction and type, then the end-of-file
//! action), and raises the ISO error terms. Where SWI-Prolog accepts more
//! than ISO (`put_char(1)`, `get_char(S, 1)` reading and failing) ISO's
//! error is raised.
//!
//! A few natives run Prolog in a nested query (arithmetic for `tab/1` and
//! `format/2`'s numeric directives, the user's `portray/1` for `print/1`).
//! The collector may move heap cells while such a query runs, and the
//! arguments of a running native are not among its roots; [`once_keep`]
//! parks the cells a native still needs in the argument registers, which the
//! nested query saves and the collector updates.

use crate::library::args::{bound2, single_char};
use crate::library::arith::Stop;
use crate::library::arith_preds::stopped;
use crate::library::format::{format_with, FormatError, FormatNumber};
use crate::library::messages;
use crate::library::streams::{Redirect, Sink, Source, Stream, Streams, USER_INPUT, USER_OUTPUT};
use crate::machine::copy;
use crate::machine::database::{Builtin, NativeFn::Det};
use crate::machine::error::{Culprit, PResult, PrologError};
use crate::machine::Machine;
use crate::reader::{ReadError, ReadTerm, Reader};
use crate::term::write::{write_term, StopCheck, WriteOptions};
use crate::term::{atoms, Atom, Cell, FlatTerm, Store};
use std::path::{Component, Path, PathBuf};

// ------------------------------------------------------------------ helpers

fn st(m: &mut Machine) -> &mut Streams {
    m.ext::<Streams>()
}

/// `'$stream'(N)`, the term naming stream `i`.
pub fn stream_term(m: &mut Machine, i: usize) -> Cell {
    m.heap
        .compound(Atom::new("$stream"), &[Cell::Int(i as i64)])
}

/// The culprit for an implicit stream (the current input or output): its
/// first alias, or its stream term.
fn implicit_culprit(m: &mut Machine, i: usize) -> Cell {
    match st(m).aliases_of(i).first() {
        Some(&a) => Cell::Atom(a),
        None => stream_term(m, i),
    }
}

/// Make errors raised from here on name `name/arity` as their context (for
/// the `'$helper'` natives of library predicates written in Prolog).
fn context(m: &mut Machine, name: &str, arity: u32) {
    m.cur_pred = (Atom::new(name), arity);
}

/// `error(Formal, Name/Arity)` for a formal term the engine has no variant
/// for (`format(Msg)`, `format_argument_type(D, Culprit)`, syntax errors
/// with a stream position).
fn custom_error(m: &mut Machine, formal: Cell, ctx: Option<Cell>) -> PrologError {
    let ctx = match ctx {
        Some(c) => c,
        None => {
            let (name, arity) = m.cur_pred;
            m.heap
                .compound(atoms::SLASH, &[Cell::Atom(name), Cell::Int(arity as i64)])
        }
    };
    let t = m.heap.compound(atoms::ERROR, &[formal, ctx]);
    PrologError::Thrown(copy::flat_of(&m.heap, t))
}

/// Prove `goal` once in a nested query while keeping `keep` valid: the
/// cells are parked in the argument registers (saved by the nested query,
/// and updated if the collector runs) and read back afterwards. The error
/// context of the running native is restored too.
fn once_keep(m: &mut Machine, goal: Cell, keep: &mut [Cell]) -> PResult<bool> {
    let ctx = m.cur_pred;
    let outer = std::mem::replace(&mut m.areg, keep.to_vec());
    let r = m.solve_once(goal);
    for (k, c) in keep.iter_mut().enumerate() {
        if let Some(&v) = m.areg.get(k) {
            *c = v;
        }
    }
    m.areg = outer;
    m.cur_pred = ctx;
    r
}

/// An error raised by a nested query with its context (`is/2`) replaced by
/// the running native's, so that `tab(a)` reports `tab/1` as SWI-Prolog
/// does.
fn recontext(m: &mut Machine, e: PrologError) -> PrologError {
    let PrologError::Thrown(ball) = &e else {
        return e;
    };
    let mut vars = Vec::new();
    let b = copy::materialize(&mut m.heap, ball, &mut vars);
    match m.heap.functor_of(b) {
        Some((f, 2, a)) if f == atoms::ERROR => {
            let formal = m.heap.cell(a);
            custom_error(m, formal, None)
        }
        _ => e,
    }
}

/// Evaluate an arithmetic expression with `is/2` (the arithmetic library
/// owns evaluation); integers are taken as they are.
fn eval(m: &mut Machine, expr: Cell, keep: &mut Vec<Cell>) -> PResult<Cell> {
    let e = m.deref(expr);
    if e.is_integer() {
        return Ok(e);
    }
    if let Cell::Ref(_) = e {
        return Err(PrologError::Instantiation);
    }
    let r = m.heap.new_var();
    let goal = m.heap.compound(Atom::new("is"), &[r, e]);
    keep.push(r);
    let res = once_keep(m, goal, keep);
    let r = keep.pop().unwrap_or(r);
    match res {
        Ok(true) => Ok(m.deref(r)),
        Ok(false) => Err(PrologError::evaluation_err("undefined")),
        Err(e) => Err(recontext(m, e)),
    }
}

/// Items of a proper list; `Err(Some(tail))` at a partial list's unbound
/// tail, `Err(None)` when it is not a list (a cyclic one included).
fn list_items(m: &Machine, l: Cell) -> Result<Vec<Cell>, Option<Cell>> {
    use crate::library::type_check::{list_shape, ListShape};
    match list_shape(&m.heap, l) {
        ListShape::Proper(_) => crate::library::args::list_items(m, l).map_err(|_| None),
        ListShape::Partial(_, tail) => Err(Some(tail)),
        _ => Err(None),
    }
}

/// The items of an option list, with ISO's errors (8.11.5.3, 8.14.2.3): a
/// partial list or a variable element is an instantiation error, anything
/// else not a list a type error.
fn option_items(m: &Machine, l: Cell) -> PResult<Vec<Cell>> {
    match list_items(m, l) {
        Ok(v) => {
            if v.iter().any(|&c| matches!(m.deref(c), Cell::Ref(_))) {
                return Err(PrologError::Instantiation);
            }
            Ok(v.into_iter().map(|c| m.deref(c)).collect())
        }
        Err(Some(_)) => Err(PrologError::Instantiation),
        Err(None) => Err(PrologError::type_err("list", m.deref(l))),
    }
}

/// Name and the single argument of an option term `name(Arg)`.
fn option1(m: &Machine, o: Cell) -> Option<(&'static str, Cell)> {
    match m.heap.functor_of(o) {
        Some((f, 1, a)) if matches!(o, Cell::Cmp(_)) => Some((f.name(), m.deref(m.heap.cell(a)))),
        _ => None,
    }
}

/// `true`/`false` of a boolean option, or `None`.
fn boolean(c: Cell) -> Option<bool> {
    match c {
        Cell::Atom(a) if a == atoms::TRUE => Some(true),
        Cell::Atom(a) if a == atoms::FALSE => Some(false),
        _ => None,
    }
}

/// Text of an atom or string (file names, format texts).
fn atomic_text(m: &Machine, c: Cell) -> Option<String> {
    match m.deref(c) {
        Cell::Atom(a) => Some(a.name().to_string()),
        Cell::Str(i) => Some(m.heap.string(i).to_string()),
        _ => None,
    }
}

/// Text of an atom, string, code list or character list.
fn any_text(m: &Machine, c: Cell) -> Option<String> {
    let c = m.deref(c);
    if let Some(t) = atomic_text(m, c) {
        return Some(if c == Cell::Atom(atoms::NIL) {
            String::new()
        } else {
            t
        });
    }
    let items = list_items(m, c).ok()?;
    let mut s = String::new();
    for it in items {
        match m.deref(it) {
            Cell::Int(n) => s.push(u32::try_from(n).ok().and_then(char::from_u32)?),
            Cell::Atom(a) => {
                let mut cs = a.name().chars();
                let ch = cs.next()?;
                if cs.next().is_some() {
                    return None;
                }
                s.push(ch);
            }
            _ => return None,
        }
    }
    Some(s)
}

/// The one-character atom of `ch` (ASCII ones cached: `get_char/2` in a
/// loop should not take the atom table's lock for every character).
fn char_atom(ch: char) -> Cell {
    static ASCII: std::sync::OnceLock<Vec<Atom>> = std::sync::OnceLock::new();
    if ch.is_ascii() {
        let t = ASCII.get_or_init(|| {
            (0u8..128)
                .map(|b| Atom::new((b as char).encode_utf8(&mut [0u8; 4])))
                .collect()
        });
        return Cell::Atom(t[ch as usize]);
    }
    let mut b = [0u8; 4];
    Cell::Atom(Atom::new(ch.encode_utf8(&mut b)))
}

// --------------------------------------------------------- stream lookup

/// The stream a stream-or-alias argument names (ISO 7.10.2.1): a variable
/// is an instantiation error, an unknown alias or a closed stream an
/// existence error, anything else a domain error.
pub fn resolve(m: &mut Machine, c: Cell) -> PResult<usize> {
    let c = m.deref(c);
    match c {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(a) => {
            // Edinburgh `user` names the standard streams too; which one
            // depends on the direction, settled by the caller.
            match st(m).alias(a) {
                Some(i) if st(m).get(i).is_some() => Ok(i),
                _ if a == atoms::USER => Ok(USER_INPUT),
                _ => Err(PrologError::existence_err("stream", c)),
            }
        }
        Cell::Cmp(_) => match m.heap.functor_of(c) {
            Some((f, 1, a)) if f.name() == "$stream" => match m.deref(m.heap.cell(a)) {
                Cell::Int(n) if n >= 0 && st(m).get(n as usize).is_some() => Ok(n as usize),
                Cell::Int(_) => Err(PrologError::existence_err("stream", c)),
                _ => Err(PrologError::domain_err("stream_or_alias", c)),
            },
            _ => Err(PrologError::domain_err("stream_or_alias", c)),
        },
        _ => Err(PrologError::domain_err("stream_or_alias", c)),
    }
}

/// Unit of a character-level operation.
#[derive(Clone, Copy, PartialEq)]
enum Unit {
    Char,
    Code,
    Byte,
}

/// The culprit of a stream error: the stream argument as given, or for an
/// implicit stream its first alias or its stream term (built only when an
/// error is raised, so that the hot path allocates nothing).
fn culprit(m: &mut Machine, arg: Option<Cell>, i: usize) -> Cell {
    match arg {
        Some(c) => c,
        None => implicit_culprit(m, i),
    }
}

/// Why a stream does not suit an operation (direction or type).
fn unfit(s: &Stream, output: bool, unit: Unit) -> Option<&'static str> {
    let dir_ok = if output {
        s.sink.is_some()
    } else {
        s.source.is_some()
    };
    if !dir_ok {
        Some("stream")
    } else if s.binary && unit != Unit::Byte {
        Some("binary_stream")
    } else if !s.binary && unit == Unit::Byte {
        Some("text_stream")
    } else {
        None
    }
}

/// The checks of ISO 8.13.1.3 and 8.14.2.3 on stream `i` for an operation
/// on `unit`s in one direction: `existence_error(stream, S)` once it is
/// closed, `permission_error(output, stream, S)` (or `input`) when it goes
/// the other way, `binary_stream` or `text_stream` when it holds the other
/// kind of data. `arg` is the stream argument as given, the culprit (`None`:
/// the current stream).
fn check_fit(
    m: &mut Machine,
    i: usize,
    arg: Option<Cell>,
    output: bool,
    unit: Unit,
) -> PResult<()> {
    let why = match st(m).get(i) {
        None => {
            let c = culprit(m, arg, i);
            return Err(PrologError::existence_err("stream", c));
        }
        Some(s) => unfit(s, output, unit),
    };
    match why {
        None => Ok(()),
        Some(w) => {
            let c = culprit(m, arg, i);
            let action = if output { "output" } else { "input" };
            Err(PrologError::permission_err(action, w, c))
        }
    }
}

/// An output stream for an operation on `unit`s (`None`: the current
/// output), with the direction and type checks of ISO 8.14.2.3.
fn output_stream(m: &mut Machine, arg: Option<Cell>, unit: Unit) -> PResult<usize> {
    let arg = arg.map(|c| m.deref(c));
    let i = match arg {
        Some(c) => match resolve(m, c)? {
            // `user` as an output stream is user_output.
            USER_INPUT if c == Cell::Atom(atoms::USER) => USER_OUTPUT,
            i => i,
        },
        None => st(m).cur_output(),
    };
    check_fit(m, i, arg, true, unit)?;
    Ok(i)
}

/// An input stream for an operation on `unit`s (`None`: the current
/// input), with ISO 8.13.1.3's checks; also the argument, dereferenced,
/// for the culprit of later errors.
fn input_stream(m: &mut Machine, arg: Option<Cell>, unit: Unit) -> PResult<(usize, Option<Cell>)> {
    let arg = arg.map(|c| m.deref(c));
    let i = match arg {
        Some(c) => resolve(m, c)?,
        None => st(m).cur_input(),
    };
    check_fit(m, i, arg, false, unit)?;
    Ok((i, arg))
}

/// Before reading from a stream: ISO 7.10.2.9's `eof_action` for a stream
/// already past its end. `Ok(true)`: read; `Ok(false)`: answer end of file
/// again (`eof_code`).
fn past_check(m: &mut Machine, i: usize, arg: Option<Cell>) -> PResult<bool> {
    let Some(s) = st(m).get_mut(i) else {
        return Ok(true);
    };
    if !s.past_eof {
        return Ok(true);
    }
    match s.eof_action.name() {
        "error" => {
            let c = culprit(m, arg, i);
            Err(PrologError::permission_err(
                "input",
                "past_end_of_stream",
                c,
            ))
        }
        "reset" => {
            s.past_eof = false;
            Ok(true)
        }
        _ => Ok(false),
    }
}

fn set_past(m: &mut Machine, i: usize) {
    if let Some(s) = st(m).get_mut(i) {
        s.past_eof = true;
    }
}

/// Write text to stream `i`; standard output is flushed before standard
/// error is written so that merged transcripts keep their order. A memory
/// stream's text (`with_output_to/2`, `format/3` to an atom or a string)
/// is memory the program holds, so it counts against the `stack_limit`
/// flag: text that would not fit in what is left of it is
/// `resource_error(memory)`, and is not written. (A program that writes a
/// term into a string and recurses on the string doubles it each level; it
/// used to end with the process killed for memory.)
pub fn emit(m: &mut Machine, i: usize, text: &str) -> PResult<()> {
    let held = st(m).get(i).and_then(|x| match &x.sink {
        Some(Sink::Memory(t)) => Some(t.len()),
        _ => None,
    });
    if let Some(held) = held {
        let room = m.stack_limit().saturating_sub(m.stack_used());
        if (held + text.len()) as u64 > room {
            return Err(PrologError::Resource(Atom::new("memory")));
        }
    }
    let s = st(m);
    if s.get(i).is_some_and(|x| x.is_stderr()) {
        if let Some(o) = s.get_mut(USER_OUTPUT) {
            o.flush();
        }
    }
    if let Some(x) = s.get_mut(i) {
        x.write_str(text);
    }
    Ok(())
}

// ------------------------------------------------------ open and close

fn open3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    open_impl(m, args[0], args[1], args[2], Cell::Atom(atoms::NIL))
}

fn open4(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    open_impl(m, args[0], args[1], args[2], args[3])
}

/// Options of `open/4`, checked.
struct OpenOpts {
    binary: bool,
    alias: Option<Atom>,
    eof_action: Option<Atom>,
}

fn open_options(m: &mut Machine, l: Cell) -> PResult<OpenOpts> {
    let mut o = OpenOpts {
        binary: false,
        alias: None,
        eof_action: None,
    };
    for opt in option_items(m, l)? {
        let bad = || PrologError::domain_err("stream_option", opt);
        let (name, v) = option1(m, opt).ok_or_else(bad)?;
        match name {
            "type" => match v {
                Cell::Ref(_) => return Err(PrologError::Instantiation),
                Cell::Atom(a) if a.name() == "text" => o.binary = false,
                Cell::Atom(a) if a.name() == "binary" => o.binary = true,
                _ => return Err(bad()),
            },
            "alias" => match v {
                Cell::Ref(_) => return Err(PrologError::Instantiation),
                Cell::Atom(a) => o.alias = Some(a),
                _ => return Err(bad()),
            },
            "eof_action" => match v {
                Cell::Ref(_) => return Err(PrologError::Instantiation),
                Cell::Atom(a) if matches!(a.name(), "error" | "eof_code" | "reset") => {
                    o.eof_action = Some(a)
                }
                _ => return Err(bad()),
            },
            "reposition" => match v {
                Cell::Ref(_) => return Err(PrologError::Instantiation),
                // Streams here cannot be repositioned (ISO 7.10.2.11: a
                // processor may refuse `reposition(true)`).
                c if boolean(c) == Some(false) => {}
                c if boolean(c) == Some(true) => {
                    return Err(PrologError::permission_err("open", "source_sink", opt))
                }
                _ => return Err(bad()),
            },
            // SWI-Prolog's options that do not change what envision does.
            "encoding" | "bom" | "buffer" | "close_on_abort" | "lock" | "wait" | "create"
            | "newline" | "locale" => {
                if let Cell::Ref(_) = v {
                    return Err(PrologError::Instantiation);
                }
            }
            _ => return Err(bad()),
        }
    }
    Ok(o)
}

fn open_impl(m: &mut Machine, src: Cell, mode: Cell, s: Cell, opts: Cell) -> PResult<bool> {
    let (src, mode) = bound2(m, src, mode)?;
    let s = m.deref(s);
    let mode_atom = match mode {
        Cell::Atom(a) => a,
        _ => return Err(PrologError::type_err("atom", mode)),
    };
    let o = open_options(m, opts)?;
    if !matches!(mode_atom.name(), "read" | "write" | "append") {
        return Err(PrologError::domain_err("io_mode", mode));
    }
    if !matches!(s, Cell::Ref(_)) {
        return Err(PrologError::Uninstantiation(Culprit::Cell(s)));
    }
    let name = match src {
        Cell::Lst(_) => any_text(m, src),
        _ => atomic_text(m, src),
    };
    let Some(name) = name else {
        return Err(PrologError::domain_err("source_sink", src));
    };
    if let Some(a) = o.alias {
        if st(m).alias(a).is_some() {
            let t = m.heap.compound(Atom::new("alias"), &[Cell::Atom(a)]);
            return Err(PrologError::permission_err("open", "source_sink", t));
        }
    }
    let mut stream = open_file(&name, mode_atom.name(), o.binary).map_err(|k| match k {
        std::io::ErrorKind::NotFound => PrologError::existence_err("source_sink", src),
        _ => PrologError::permission_err("open", "source_sink", src),
    })?;
    stream.mode = mode_atom;
    if let Some(a) = o.eof_action {
        stream.eof_action = a;
    }
    let i = st(m).add(stream);
    if let Some(a) = o.alias {
        st(m).set_alias(i, a);
    }
    let t = stream_term(m, i);
    Ok(m.unify(s, t))
}

/// Open a file as a stream (the path is taken relative to the working
/// directory, as SWI-Prolog does).
fn open_file(name: &str, mode: &str, binary: bool) -> Result<Stream, std::io::ErrorKind> {
    let path = Path::new(name);
    let mut s = match mode {
        "read" => {
            if path.is_dir() {
                return Err(std::io::ErrorKind::PermissionDenied);
            }
            let data = std::fs::read(path).map_err(|e| e.kind())?;
            let source = if binary {
                Source::Bytes { data, pos: 0 }
            } else {
                Source::Text {
                    text: String::from_utf8_lossy(&data).into_owned(),
                    pos: 0,
                }
            };
            Stream::input(name, source)
        }
        _ => {
            if path.is_dir() {
                return Err(std::io::ErrorKind::PermissionDenied);
            }
            let f = std::fs::OpenOptions::new()
                .write(true)
                .create(true)
                .append(mode == "append")
                .truncate(mode == "write")
                .open(path)
                .map_err(|e| e.kind())?;
            Stream::output(name, Sink::File(std::io::BufWriter::new(f)))
        }
    };
    s.is_file = true;
    s.binary = binary;
    Ok(s)
}

fn close1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    close_impl(m, args[0], Cell::Atom(atoms::NIL))
}

fn close2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    close_impl(m, args[0], args[1])
}

fn close_impl(m: &mut Machine, s: Cell, opts: Cell) -> PResult<bool> {
    if let Cell::Ref(_) = m.deref(s) {
        return Err(PrologError::Instantiation);
    }
    for opt in option_items(m, opts)? {
        match option1(m, opt) {
            Some(("force", Cell::Ref(_))) => return Err(PrologError::Instantiation),
            Some(("force", v)) if boolean(v).is_some() => {}
            _ => return Err(PrologError::domain_err("close_option", opt)),
        }
    }
    let i = resolve(m, s)?;
    st(m).close(i);
    Ok(true)
}

// ------------------------------------------------------ current streams

fn current_input(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let i = st(m).cur_input();
    current_stream(m, args[0], i)
}

fn current_output(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let i = st(m).cur_output();
    current_stream(m, args[0], i)
}

/// `current_input(S)` / `current_output(S)`: S unifies with the stream
/// term; a bound S may also be an alias (as in SWI-Prolog).
fn current_stream(m: &mut Machine, s: Cell, i: usize) -> PResult<bool> {
    let s = m.deref(s);
    match s {
        Cell::Ref(_) => {
            let t = stream_term(m, i);
            Ok(m.unify(s, t))
        }
        Cell::Atom(_) | Cell::Cmp(_) => {
            let k = resolve(m, s)?;
            Ok(k == i || (k == USER_INPUT && s == Cell::Atom(atoms::USER) && i == USER_OUTPUT))
        }
        _ => Err(PrologError::domain_err("stream_or_alias", s)),
    }
}

fn set_input(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (i, _) = input_any(m, args[0])?;
    st(m).cur_in = i;
    Ok(true)
}

fn set_output(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let i = output_any(m, args[0])?;
    st(m).cur_out = i;
    Ok(true)
}

/// An input stream of either type.
fn input_any(m: &mut Machine, c: Cell) -> PResult<(usize, Cell)> {
    let c = m.deref(c);
    let i = resolve(m, c)?;
    if st(m).get(i).is_some_and(|s| s.source.is_none()) {
        return Err(PrologError::permission_err("input", "stream", c));
    }
    Ok((i, c))
}

/// An output stream of either type.
fn output_any(m: &mut Machine, c: Cell) -> PResult<usize> {
    let c = m.deref(c);
    let i = match resolve(m, c)? {
        USER_INPUT if c == Cell::Atom(atoms::USER) => USER_OUTPUT,
        i => i,
    };
    if st(m).get(i).is_some_and(|s| s.sink.is_none()) {
        return Err(PrologError::permission_err("output", "stream", c));
    }
    Ok(i)
}

fn flush_output0(m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    let i = st(m).cur_output();
    if let Some(s) = st(m).get_mut(i) {
        s.flush();
    }
    Ok(true)
}

fn flush_output1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let i = output_any(m, args[0])?;
    if let Some(s) = st(m).get_mut(i) {
        s.flush();
    }
    Ok(true)
}

fn at_end_of_stream0(m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    let i = st(m).cur_input();
    Ok(at_end(m, i))
}

fn at_end_of_stream1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (i, _) = input_any(m, args[0])?;
    Ok(at_end(m, i))
}

fn at_end(m: &mut Machine, i: usize) -> bool {
    let s = st(m);
    s.get(i).is_some_and(|x| x.past_eof) || s.at_eof(i)
}

fn is_stream(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let c = m.deref(args[0]);
    if let Cell::Ref(_) = c {
        return Ok(false);
    }
    Ok(resolve(m, c).is_ok())
}

// ------------------------------------------------------ stream properties

/// Is `p` (bound) a stream property ISO or SWI-Prolog knows?
fn known_property(m: &Machine, p: Cell) -> bool {
    match p {
        Cell::Atom(a) => matches!(a.name(), "input" | "output"),
        Cell::Cmp(_) => matches!(
            m.heap.functor_of(p),
            Some((f, 1, _)) if matches!(
                f.name(),
                "file_name" | "mode" | "alias" | "position" | "end_of_stream"
                    | "eof_action" | "reposition" | "type" | "line_count"
                    | "buffer" | "encoding" | "newline"
            )
        ),
        _ => false,
    }
}

/// `'$stream_properties'(S, P, Pairs)`: the `Stream-Property` pairs that
/// `stream_property/2` enumerates (prelude), filtered by what is bound.
fn stream_properties(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    context(m, "stream_property", 2);
    let s = m.deref(args[0]);
    let p = m.deref(args[1]);
    let only = match s {
        Cell::Ref(_) => None,
        _ => Some(resolve(m, s)?),
    };
    if !matches!(p, Cell::Ref(_)) && !known_property(m, p) {
        return Err(PrologError::domain_err("stream_property", p));
    }
    let want: Option<&str> = match p {
        Cell::Ref(_) => None,
        Cell::Atom(a) => Some(a.name()),
        _ => m.heap.functor_of(p).map(|(f, _, _)| f.name()),
    };
    // A bound atomic argument (`alias(user_output)`) narrows the list, so
    // that the call leaves no choicepoint, as in SWI-Prolog.
    let want_arg: Option<Cell> = match m.heap.functor_of(p) {
        Some((_, 1, a)) if matches!(p, Cell::Cmp(_)) => {
            Some(m.deref(m.heap.cell(a))).filter(|c| matches!(c, Cell::Atom(_) | Cell::Int(_)))
        }
        _ => None,
    };
    let n = st(m).table.len();
    let mut pairs = Vec::new();
    for i in 0..n {
        if only.is_some_and(|k| k != i) || st(m).get(i).is_none() {
            continue;
        }
        let props = properties_of(m, i);
        // A bound stream argument (maybe an alias) is kept as given, so
        // that the pairs unify with it.
        let sterm = if only.is_some() { s } else { stream_term(m, i) };
        for (name, prop) in props {
            if want.is_some_and(|w| w != name) {
                continue;
            }
            if let (Some(w), Some((_, 1, a))) = (want_arg, m.heap.functor_of(prop)) {
                if m.deref(m.heap.cell(a)) != w {
                    continue;
                }
            }
            pairs.push(m.heap.compound(atoms::MINUS, &[sterm, prop]));
        }
    }
    let l = m.heap.list(&pairs);
    Ok(m.unify(args[2], l))
}

/// The properties of stream `i`, in SWI-Prolog's order.
fn properties_of(m: &mut Machine, i: usize) -> Vec<(&'static str, Cell)> {
    let mut out: Vec<(&'static str, Cell)> = Vec::new();
    let aliases = st(m).aliases_of(i);
    let eos = st(m).end_of_stream(i);
    let Some(s) = st(m).get(i) else {
        return out;
    };
    let file = s.is_file.then(|| s.name.clone());
    let mode = s.mode;
    let input = s.source.is_some();
    let (chars, lines, col, bytes) = (s.chars, s.lines, s.column, s.bytes);
    let eof_action = s.eof_action;
    let binary = s.binary;
    let h = &mut m.heap;
    if let Some(f) = file {
        let abs = absolute(&f);
        let a = Cell::Atom(Atom::new(&abs.to_string_lossy()));
        out.push(("file_name", h.compound(Atom::new("file_name"), &[a])));
    }
    out.push(("mode", h.compound(Atom::new("mode"), &[Cell::Atom(mode)])));
    if input {
        out.push(("input", Cell::Atom(Atom::new("input"))));
    } else {
        out.push(("output", Cell::Atom(Atom::new("output"))));
    }
    for a in aliases {
        out.push(("alias", h.compound(Atom::new("alias"), &[Cell::Atom(a)])));
    }
    let pos = h.compound(
        Atom::new("$stream_position"),
        &[
            Cell::Int(chars as i64),
            Cell::Int(lines as i64 + 1),
            Cell::Int(col as i64),
            Cell::Int(bytes as i64),
        ],
    );
    out.push(("position", h.compound(Atom::new("position"), &[pos])));
    if input {
        let e = Cell::Atom(Atom::new(eos));
        out.push((
            "end_of_stream",
            h.compound(Atom::new("end_of_stream"), &[e]),
        ));
    }
    out.push((
        "eof_action",
        h.compound(Atom::new("eof_action"), &[Cell::Atom(eof_action)]),
    ));
    out.push((
        "reposition",
        h.compound(Atom::new("reposition"), &[Cell::Atom(atoms::FALSE)]),
    ));
    let ty = Cell::Atom(Atom::new(if binary { "binary" } else { "text" }));
    out.push(("type", h.compound(Atom::new("type"), &[ty])));
    out
}

fn set_stream(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (s, p) = bound2(m, args[0], args[1])?;
    let i = resolve(m, s)?;
    let Some((name, v)) = option1(m, p) else {
        return Err(PrologError::domain_err("stream_attribute", p));
    };
    if let Cell::Ref(_) = v {
        return Err(PrologError::Instantiation);
    }
    match name {
        "alias" => match v {
            Cell::Atom(a) => st(m).set_alias(i, a),
            _ => return Err(PrologError::type_err("atom", v)),
        },
        "eof_action" => match v {
            Cell::Atom(a) if matches!(a.name(), "error" | "eof_code" | "reset") => {
                if let Some(x) = st(m).get_mut(i) {
                    x.eof_action = a;
                }
            }
            _ => return Err(PrologError::domain_err("eof_action", v)),
        },
        "type" => match v {
            Cell::Atom(a) if matches!(a.name(), "text" | "binary") => {
                let binary = a.name() == "binary";
                if let Some(x) = st(m).get_mut(i) {
                    // A text file read whole becomes bytes and back.
                    x.source = match x.source.take() {
                        Some(Source::Text { text, pos }) if binary => Some(Source::Bytes {
                            data: text.into_bytes(),
                            pos,
                        }),
                        Some(Source::Bytes { data, pos }) if !binary => Some(Source::Text {
                            text: String::from_utf8_lossy(&data).into_owned(),
                            pos: pos.min(data.len()),
                        }),
                        other => other,
                    };
                    x.binary = binary;
                }
            }
            _ => return Err(PrologError::domain_err("type", v)),
        },
        "line_position" => match v {
            Cell::Int(n) if n >= 0 => {
                if let Some(x) = st(m).get_mut(i) {
                    x.column = n as usize;
                }
            }
            _ => return Err(PrologError::type_err("integer", v)),
        },
        // Accepted and without effect here.
        "buffer"
        | "buffer_size"
        | "close_on_abort"
        | "encoding"
        | "newline"
        | "timeout"
        | "record_position"
        | "representation_errors"
        | "tty"
        | "file_name"
        | "close_on_exec"
        | "locale"
        | "write_errors" => {}
        _ => return Err(PrologError::domain_err("stream_attribute", p)),
    }
    Ok(true)
}

fn line_count(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let i = resolve(m, args[0])?;
    let n = st(m).get(i).map_or(0, |s| s.lines) as i64 + 1;
    Ok(m.unify(args[1], Cell::Int(n)))
}

fn line_position(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let i = resolve(m, args[0])?;
    let n = st(m).get(i).map_or(0, |s| s.column) as i64;
    Ok(m.unify(args[1], Cell::Int(n)))
}

fn character_count(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let i = resolve(m, args[0])?;
    let n = st(m).get(i).map_or(0, |s| s.chars) as i64;
    Ok(m.unify(args[1], Cell::Int(n)))
}

// --------------------------------------------------- character I/O

/// Check the element argument of `get_char/2` and friends (ISO 8.12.1.3 b,
/// 8.13.1.3 b): a variable, or what the operation could return.
fn check_in_unit(m: &Machine, x: Cell, unit: Unit) -> PResult<()> {
    let x = m.deref(x);
    if let Cell::Ref(_) = x {
        return Ok(());
    }
    match unit {
        Unit::Char => {
            if single_char(x).is_some() || x == Cell::Atom(atoms::END_OF_FILE) {
                Ok(())
            } else {
                Err(PrologError::type_err("in_character", x))
            }
        }
        Unit::Code => match x {
            Cell::Int(-1) => Ok(()),
            Cell::Int(n) if u32::try_from(n).ok().and_then(char::from_u32).is_some() => Ok(()),
            Cell::Int(_) | Cell::Big(_) => {
                Err(PrologError::representation_err("in_character_code"))
            }
            _ => Err(PrologError::type_err("integer", x)),
        },
        Unit::Byte => match x {
            Cell::Int(n) if (-1..=255).contains(&n) => Ok(()),
            _ => Err(PrologError::type_err("in_byte", x)),
        },
    }
}

/// Natives that come in two forms, on the current stream (`name/N`) and on
/// a stream given first (`name/N+1`, the same arguments after it): both one
/// call of a function that takes the stream argument as an `Option` (`None`:
/// the current one), the argument, and what the row adds (the unit, the
/// write options, ...).
macro_rules! stream_forms {
    ($($one:ident, $two:ident => $imp:ident($($how:expr),+);)+) => {
        $(
            fn $one(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
                $imp(m, None, a[0], $($how),+)
            }
            fn $two(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
                $imp(m, Some(a[0]), a[1], $($how),+)
            }
        )+
    };
}

/// `get_char/1,2`, `get_code/1,2`, `get_byte/1,2` and the `peek_` forms.
fn get_impl(m: &mut Machine, s: Option<Cell>, x: Cell, unit: Unit, peek: bool) -> PResult<bool> {
    if let Some(s) = s {
        if let Cell::Ref(_) = m.deref(s) {
            return Err(PrologError::Instantiation);
        }
    }
    check_in_unit(m, x, unit)?;
    let (i, arg) = input_stream(m, s, unit)?;
    let eof = match unit {
        Unit::Char => Cell::Atom(atoms::END_OF_FILE),
        _ => Cell::Int(-1),
    };
    if !past_check(m, i, arg)? {
        return Ok(m.unify(x, eof));
    }
    let got = match unit {
        Unit::Byte => {
            let b = if peek {
                st(m).peek_byte(i)
            } else {
                st(m).get_byte(i)
            };
            b.map(|b| Cell::Int(b as i64))
        }
        _ => {
            let c = if peek {
                st(m).peek_char(i)
            } else {
                st(m).get_char(i)
            };
            c.map(|c| match unit {
                Unit::Char => char_atom(c),
                _ => Cell::Int(c as i64),
            })
        }
    };
    match got {
        Some(v) => Ok(m.unify(x, v)),
        None => {
            if !peek {
                set_past(m, i);
            }
            Ok(m.unify(x, eof))
        }
    }
}

/// `put_char/1,2`, `put_code/1,2`, `put_byte/1,2` (ISO 8.12.3, 8.13.3).
fn put_impl(m: &mut Machine, s: Option<Cell>, x: Cell, unit: Unit) -> PResult<bool> {
    if let Some(s) = s {
        if let Cell::Ref(_) = m.deref(s) {
            return Err(PrologError::Instantiation);
        }
    }
    let x = m.deref(x);
    if let Cell::Ref(_) = x {
        return Err(PrologError::Instantiation);
    }
    let text: Option<char> = match unit {
        Unit::Char => Some(single_char(x).ok_or_else(|| PrologError::type_err("character", x))?),
        Unit::Code => match x {
            Cell::Int(n) => Some(
                u32::try_from(n)
                    .ok()
                    .and_then(char::from_u32)
                    .ok_or_else(|| PrologError::representation_err("character_code"))?,
            ),
            Cell::Big(_) => return Err(PrologError::representation_err("character_code")),
            _ => return Err(PrologError::type_err("integer", x)),
        },
        Unit::Byte => match x {
            Cell::Int(n) if (0..=255).contains(&n) => None,
            _ => return Err(PrologError::type_err("byte", x)),
        },
    };
    let i = output_stream(m, s, unit)?;
    match text {
        Some(c) => {
            let mut b = [0u8; 4];
            emit(m, i, c.encode_utf8(&mut b))?;
        }
        None => {
            if let (Cell::Int(n), Some(s)) = (x, st(m).get_mut(i)) {
                s.write_bytes(&[n as u8]);
            }
        }
    }
    Ok(true)
}

stream_forms! {
    get_char1, get_char2 => get_impl(Unit::Char, false);
    get_code1, get_code2 => get_impl(Unit::Code, false);
    get_byte1, get_byte2 => get_impl(Unit::Byte, false);
    peek_char1, peek_char2 => get_impl(Unit::Char, true);
    peek_code1, peek_code2 => get_impl(Unit::Code, true);
    peek_byte1, peek_byte2 => get_impl(Unit::Byte, true);
    put_char1, put_char2 => put_impl(Unit::Char);
    put_code1, put_code2 => put_impl(Unit::Code);
    put_byte1, put_byte2 => put_impl(Unit::Byte);
}

fn nl0(m: &mut Machine, _a: &[Cell]) -> PResult<bool> {
    let i = output_stream(m, None, Unit::Char)?;
    emit(m, i, "\n")?;
    Ok(true)
}

fn nl1(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let i = output_stream(m, Some(a[0]), Unit::Char)?;
    emit(m, i, "\n")?;
    Ok(true)
}

/// `tab(N)`: N spaces; N is evaluated (`tab(N-1)`), as in SWI-Prolog.
fn tab_impl(m: &mut Machine, s: Option<Cell>, n: Cell) -> PResult<bool> {
    let mut keep: Vec<Cell> = s.into_iter().collect();
    let v = eval(m, n, &mut keep)?;
    let s = keep.first().copied();
    let n = match v {
        Cell::Int(n) => n,
        Cell::Big(_) => return Err(PrologError::Resource(Atom::new("memory"))),
        other => return Err(PrologError::type_err("integer", other)),
    };
    let i = output_stream(m, s, Unit::Char)?;
    if n > 0 {
        emit(m, i, &" ".repeat(n.min(1 << 26) as usize))?;
    }
    Ok(true)
}

fn tab1(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    tab_impl(m, None, a[0])
}

fn tab2(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    if let Cell::Ref(_) = m.deref(a[0]) {
        return Err(PrologError::Instantiation);
    }
    tab_impl(m, Some(a[0]), a[1])
}

// ------------------------------------------------------------ term output

/// `write_term/2` options, parsed.
struct WOpts {
    quoted: bool,
    ignore_ops: bool,
    numbervars: bool,
    max_depth: usize,
    var_names: Option<Vec<(String, Cell)>>,
    spacing: bool,
    portray: bool,
    fullstop: bool,
    nl: bool,
    priority: u32,
    brace_terms: bool,
    dotlists: bool,
    quote_non_ascii: bool,
    canonical: bool,
}

impl WOpts {
    fn plain() -> WOpts {
        WOpts {
            quoted: false,
            ignore_ops: false,
            numbervars: false,
            max_depth: 0,
            var_names: None,
            spacing: false,
            portray: false,
            fullstop: false,
            nl: false,
            priority: 1200,
            brace_terms: true,
            dotlists: false,
            quote_non_ascii: false,
            canonical: false,
        }
    }

    fn write() -> WOpts {
        WOpts {
            numbervars: true,
            ..WOpts::plain()
        }
    }

    fn writeq() -> WOpts {
        WOpts {
            quoted: true,
            numbervars: true,
            ..WOpts::plain()
        }
    }

    fn print() -> WOpts {
        WOpts {
            portray: true,
            ..WOpts::writeq()
        }
    }

    fn canonical() -> WOpts {
        WOpts {
            quoted: true,
            ignore_ops: true,
            brace_terms: false,
            quote_non_ascii: true,
            canonical: true,
            ..WOpts::plain()
        }
    }
}

/// Parse a `write_term/2` option list (ISO 8.14.2.3: an unknown option or
/// a bad value is `domain_error(write_option, O)`).
fn write_options(m: &Machine, l: Cell) -> PResult<WOpts> {
    let mut o = WOpts::plain();
    for opt in option_items(m, l)? {
        let bad = || PrologError::domain_err("write_option", opt);
        let (name, v) = option1(m, opt).ok_or_else(bad)?;
        if let Cell::Ref(_) = v {
            return Err(PrologError::Instantiation);
        }
        let b = boolean(v);
        match name {
            "quoted" => o.quoted = b.ok_or_else(bad)?,
            "ignore_ops" => o.ignore_ops = b.ok_or_else(bad)?,
            "numbervars" => o.numbervars = b.ok_or_else(bad)?,
            "portray" | "portrayed" => o.portray = b.ok_or_else(bad)?,
            "fullstop" => o.fullstop = b.ok_or_else(bad)?,
            "nl" => o.nl = b.ok_or_else(bad)?,
            "brace_terms" => o.brace_terms = b.ok_or_else(bad)?,
            "dotlists" => o.dotlists = b.ok_or_else(bad)?,
            "quote_non_ascii" => o.quote_non_ascii = b.ok_or_else(bad)?,
            "character_escapes"
            | "cycles"
            | "no_lists"
            | "partial"
            | "character_escapes_unicode" => {
                b.ok_or_else(bad)?;
            }
            "max_depth" => match v {
                Cell::Int(n) if n >= 0 => o.max_depth = n as usize,
                _ => return Err(bad()),
            },
            "priority" => match v {
                Cell::Int(n) if (0..=1200).contains(&n) => o.priority = n as u32,
                _ => return Err(bad()),
            },
            "spacing" => match v {
                Cell::Atom(a) if a.name() == "next_argument" => o.spacing = true,
                Cell::Atom(a) if a.name() == "standard" => o.spacing = false,
                _ => return Err(bad()),
            },
            "variable_names" => {
                let items = match list_items(m, v) {
                    Ok(items) => items,
                    Err(Some(_)) => return Err(PrologError::Instantiation),
                    Err(None) => return Err(bad()),
                };
                let mut names = Vec::new();
                for it in items {
                    let it = m.deref(it);
                    match m.heap.functor_of(it) {
                        Some((f, 2, a)) if f == atoms::EQUALS && matches!(it, Cell::Cmp(_)) => {
                            match m.deref(m.heap.cell(a)) {
                                Cell::Atom(n) => {
                                    names.push((n.name().to_string(), m.heap.cell(a + 1)))
                                }
                                Cell::Ref(_) => return Err(PrologError::Instantiation),
                                _ => return Err(bad()),
                            }
                        }
                        _ if matches!(it, Cell::Ref(_)) => return Err(PrologError::Instantiation),
                        _ => return Err(bad()),
                    }
                }
                o.var_names = Some(names);
            }
            // SWI-Prolog's options that change nothing here.
            "attributes" | "back_quotes" | "blobs" | "module" | "portray_goal" | "float_format" => {
            }
            _ => return Err(bad()),
        }
    }
    Ok(o)
}

/// Why the writer was stopped (see `WriteOptions::stop`).
#[derive(Clone, Copy)]
enum WriteStop {
    Interrupt,
    Deadline,
    Memory,
}

/// Text of `t` with options `o` (the user's `portray/1` aside), by a
/// writer that stops as [`stoppable_text`] says.
fn render(m: &mut Machine, t: Cell, o: &WOpts) -> PResult<String> {
    let iso = m.db.flags.read().map(|f| f.iso).unwrap_or(false);
    stoppable_text(m, |m, stop| render_with(m, t, o, iso, stop))
}

/// Text that `write` makes with a writer given a [`StopCheck`] (as its
/// `WriteOptions::stop`) from a [`WriteGuard`]; then raises as the guard
/// says.
pub(crate) fn stoppable_text(
    m: &mut Machine,
    write: impl FnOnce(&Machine, Option<StopCheck<'_>>) -> String,
) -> PResult<String> {
    let guard = WriteGuard::new(m);
    let check = |len: usize| guard.check(len);
    let text = write(m, Some(StopCheck(&check)));
    guard.finish(m)?;
    Ok(text)
}

/// What stops a writer (`WriteOptions::stop`): Ctrl-C, the deadline of
/// `call_with_time_limit/2`, and text longer than what is left of the
/// `stack_limit` flag. `finish` raises as a call would (`$aborted`,
/// `time_limit_exceeded`, `resource_error(memory)`). A term that shares its
/// subterms can write text exponential in its size: 369 MB took one
/// uninterruptible `print/1` 15 s, and `format("~w", [T])` of a term of
/// 2^40 leaves ran for hours (found by the `run_program` fuzz target).
pub(crate) struct WriteGuard {
    room: u64,
    deadline: Option<std::time::Instant>,
    interrupt: std::sync::Arc<std::sync::atomic::AtomicBool>,
    why: std::cell::Cell<Option<WriteStop>>,
}

impl WriteGuard {
    pub(crate) fn new(m: &Machine) -> WriteGuard {
        WriteGuard {
            room: m.stack_limit().saturating_sub(m.stack_used()),
            deadline: m.deadline(),
            interrupt: m.interrupt.clone(),
            why: std::cell::Cell::new(None),
        }
    }

    /// Should a writer with `len` bytes of text so far stop?
    pub(crate) fn check(&self, len: usize) -> bool {
        let w = if self.interrupt.load(std::sync::atomic::Ordering::Relaxed) {
            Some(WriteStop::Interrupt)
        } else if self
            .deadline
            .is_some_and(|d| std::time::Instant::now() >= d)
        {
            Some(WriteStop::Deadline)
        } else if len as u64 > self.room {
            Some(WriteStop::Memory)
        } else {
            None
        };
        if w.is_some() {
            self.why.set(w);
        }
        w.is_some()
    }

    /// The error for a writer that was stopped, if one was.
    pub(crate) fn finish(&self, m: &mut Machine) -> PResult<()> {
        match self.why.get() {
            None => Ok(()),
            Some(WriteStop::Memory) => Err(PrologError::Resource(Atom::new("memory"))),
            Some(WriteStop::Deadline) => Err(stopped(m, Stop::Deadline)),
            Some(WriteStop::Interrupt) => Err(stopped(m, Stop::Interrupt)),
        }
    }
}

fn render_with(m: &Machine, t: Cell, o: &WOpts, iso: bool, stop: Option<StopCheck<'_>>) -> String {
    let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner());
    let opts = WriteOptions {
        quoted: o.quoted,
        ignore_ops: o.ignore_ops,
        numbervars: o.numbervars,
        max_depth: o.max_depth,
        var_names: o.var_names.as_deref(),
        spacing_next_argument: o.spacing,
        brace_terms: o.brace_terms,
        // ISO's write_canonical writes lists as `'.'(a,[])` (conformity #34).
        dotlists: o.dotlists || (iso && o.canonical),
        priority: o.priority,
        canonical_vars: o.canonical,
        quote_non_ascii: o.quote_non_ascii,
        iso,
        stop,
    };
    let mut s = String::new();
    write_term(&m.heap, t, &opts, &ops, &mut s);
    s
}

/// Has the user defined `portray/1`?
fn has_portray(m: &Machine) -> bool {
    m.db.lookup(Atom::new("portray"), 1)
        .is_some_and(|p| !p.clauses.load().is_empty())
}

/// Write `t` to the stream `s` (or the current output). With `portray`
/// the user's `portray/1` is tried on the whole term first (SWI-Prolog
/// also tries it on every subterm; envision only on the term itself).
fn write_impl(m: &mut Machine, s: Option<Cell>, t: Cell, o: WOpts) -> PResult<bool> {
    let i = output_stream(m, s, Unit::Char)?;
    let mut t = t;
    if o.portray && has_portray(m) {
        let prev = st(m).cur_out;
        st(m).cur_out = i;
        let goal = m.heap.compound(Atom::new("portray"), &[t]);
        let mut keep = [t];
        let r = once_keep(m, goal, &mut keep);
        t = keep[0];
        st(m).cur_out = prev;
        if r? {
            if o.nl {
                emit(m, i, "\n")?;
            }
            return Ok(true);
        }
    }
    let mut text = render(m, t, &o)?;
    if o.fullstop {
        // A full stop needs layout after symbol characters (`a+ .`).
        if text
            .chars()
            .last()
            .is_some_and(|c| "#$&*+-./:<=>?@\\^~".contains(c))
        {
            text.push(' ');
        }
        text.push('.');
        if o.nl {
            text.push('\n');
        }
    } else if o.nl {
        text.push('\n');
    }
    emit(m, i, &text)?;
    Ok(true)
}

fn stream_arg(m: &Machine, s: Cell) -> PResult<Cell> {
    match m.deref(s) {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        c => Ok(c),
    }
}

// The stream of a `/2` form is checked first (an instantiation error
// before anything else), by `output_stream` in `write_impl`.
stream_forms! {
    write1, write2 => write_impl(WOpts::write());
    writeln1, writeln2 => write_impl(WOpts { nl: true, ..WOpts::write() });
    writeq1, writeq2 => write_impl(WOpts::writeq());
    print1, print2 => write_impl(WOpts::print());
    write_canonical1, write_canonical2 => write_impl(WOpts::canonical());
}

fn write_term2(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let o = write_options(m, a[1])?;
    write_impl(m, None, a[0], o)
}
fn write_term3(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let s = stream_arg(m, a[0])?;
    let o = write_options(m, a[2])?;
    write_impl(m, Some(s), a[1], o)
}

// ------------------------------------------------------------- term input

/// What to do on a syntax error (`syntax_errors/1` of `read_term/2`).
#[derive(Clone, Copy, PartialEq)]
enum OnSyntax {
    Error,
    Fail,
    Quiet,
    Dec10,
}

/// `read_term/2` options, parsed (the output arguments are unified after
/// reading).
struct ROpts {
    variable_names: Option<Cell>,
    variables: Option<Cell>,
    singletons: Option<Cell>,
    term_position: Option<Cell>,
    on_syntax: OnSyntax,
}

fn read_options(m: &Machine, l: Cell) -> PResult<ROpts> {
    let mut o = ROpts {
        variable_names: None,
        variables: None,
        singletons: None,
        term_position: None,
        on_syntax: OnSyntax::Error,
    };
    for opt in option_items(m, l)? {
        let bad = || PrologError::domain_err("read_option", opt);
        let (name, v) = option1(m, opt).ok_or_else(bad)?;
        match name {
            "variable_names" => o.variable_names = Some(v),
            "variables" => o.variables = Some(v),
            "singletons" => o.singletons = Some(v),
            "term_position" => o.term_position = Some(v),
            "syntax_errors" => {
                o.on_syntax = match v {
                    Cell::Ref(_) => return Err(PrologError::Instantiation),
                    Cell::Atom(a) => match a.name() {
                        "error" => OnSyntax::Error,
                        "fail" => OnSyntax::Fail,
                        "quiet" => OnSyntax::Quiet,
                        "dec10" => OnSyntax::Dec10,
                        _ => return Err(bad()),
                    },
                    _ => return Err(bad()),
                }
            }
            // SWI-Prolog's options that change nothing here (the output
            // ones stay unbound).
            "backquoted_string" | "character_escapes" | "comments" | "cycles" | "dotlists"
            | "double_quotes" | "module" | "quasi_quotations" | "subterm_positions"
            | "var_prefix" | "process_comment" => {}
            _ => return Err(bad()),
        }
    }
    Ok(o)
}

/// Read the next term of text input stream `i`. `Ok(None)` at the end of
/// the input. Syntax errors are raised as SWI-Prolog raises them:
/// `error(syntax_error(Message), file(File, Line, LinePos, CharNo))` for a
/// file, `stream(S, Line, LinePos, CharNo)` otherwise; the text up to the
/// end of the bad clause is skipped, so that the next read goes on after it.
fn read_term_from(m: &mut Machine, i: usize, arg: Option<Cell>) -> PResult<Option<ReadTerm>> {
    let db = m.db.clone();
    loop {
        let flags = db.read_flags();
        let (res, used, len) = {
            let ops = db.ops.read().unwrap_or_else(|e| e.into_inner());
            let text = st(m).avail(i);
            let mut rd = Reader::new(text);
            let r = rd.next_term(&ops, &flags);
            (r, rd.position(), text.len())
        };
        match res {
            Ok(Some(rt)) => {
                st(m).consume(i, used);
                return Ok(Some(rt));
            }
            Ok(None) => {
                if st(m).more(i) {
                    continue;
                }
                st(m).consume(i, len);
                return Ok(None);
            }
            Err(ReadError::Incomplete) => {
                if st(m).more(i) {
                    continue;
                }
                let (line, col) = {
                    let text = st(m).avail(i);
                    end_position(text)
                };
                let c = culprit(m, arg, i);
                let e = syntax_error(m, i, c, "end_of_file", line, col);
                st(m).consume(i, len);
                return Err(e);
            }
            Err(ReadError::Syntax {
                line,
                column,
                message,
            }) => {
                let msg = message.replace(' ', "_");
                let c = culprit(m, arg, i);
                let e = syntax_error(m, i, c, &msg, line, column);
                st(m).consume(i, used.max(1).min(len));
                return Err(e);
            }
        }
    }
}

/// Line and column (1-based) just past the end of `text`.
fn end_position(text: &str) -> (usize, usize) {
    let line = text.matches('\n').count() + 1;
    let col = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The syntax error term at `line:column` (1-based, relative to the unread
/// text of stream `i`).
fn syntax_error(
    m: &mut Machine,
    i: usize,
    culprit: Cell,
    msg: &str,
    line: usize,
    column: usize,
) -> PrologError {
    let (lines0, col0, chars0, file) = {
        let s = st(m);
        let base = s.get(i).map_or((0, 0, 0, None), |x| {
            (
                x.lines,
                x.column,
                x.chars,
                x.is_file.then(|| x.name.clone()),
            )
        });
        base
    };
    // Characters before the error in the unread text.
    let offset: usize = {
        let text = st(m).avail(i);
        let mut n = 0;
        for (k, l) in text.split('\n').enumerate() {
            if k + 1 == line {
                n += column.saturating_sub(1).min(l.chars().count());
                break;
            }
            n += l.chars().count() + 1;
        }
        n
    };
    let abs_line = lines0 + line;
    let linepos = if line == 1 { col0 } else { 0 } + column.saturating_sub(1);
    let nums = [
        Cell::Int(abs_line as i64),
        Cell::Int(linepos as i64),
        Cell::Int((chars0 + offset) as i64),
    ];
    let ctx = match file {
        Some(f) => {
            let name = Cell::Atom(Atom::new(&f));
            m.heap
                .compound(Atom::new("file"), &[name, nums[0], nums[1], nums[2]])
        }
        None => m
            .heap
            .compound(Atom::new("stream"), &[culprit, nums[0], nums[1], nums[2]]),
    };
    let formal = m
        .heap
        .compound(atoms::SYNTAX_ERROR, &[Cell::Atom(Atom::new(msg))]);
    custom_error(m, formal, Some(ctx))
}

fn read_impl(m: &mut Machine, s: Option<Cell>, t: Cell, opts: Cell) -> PResult<bool> {
    if let Some(s) = s {
        if let Cell::Ref(_) = m.deref(s) {
            return Err(PrologError::Instantiation);
        }
    }
    let o = read_options(m, opts)?;
    let (i, arg) = input_stream(m, s, Unit::Char)?;
    if !past_check(m, i, arg)? {
        return unify_read(m, None, t, &o, i);
    }
    loop {
        match read_term_from(m, i, arg) {
            Ok(rt) => {
                if rt.is_none() {
                    set_past(m, i);
                }
                return unify_read(m, rt, t, &o, i);
            }
            Err(e) => match o.on_syntax {
                OnSyntax::Error => return Err(e),
                OnSyntax::Fail | OnSyntax::Quiet => return Ok(false),
                OnSyntax::Dec10 => {
                    let msg = messages::error_message(m, &e);
                    emit(
                        m,
                        crate::library::streams::USER_ERROR,
                        &format!("ERROR: {msg}\n"),
                    )?;
                }
            },
        }
    }
}

/// Unify the term read (or `end_of_file`) and the option outputs.
fn unify_read(
    m: &mut Machine,
    rt: Option<ReadTerm>,
    t: Cell,
    o: &ROpts,
    i: usize,
) -> PResult<bool> {
    let pos = {
        let s = st(m).get(i);
        s.map_or([0, 1, 0, 0], |s| {
            [
                s.chars as i64,
                s.lines as i64 + 1,
                s.column as i64,
                s.bytes as i64,
            ]
        })
    };
    let (term, names, singles, vars) = match rt {
        None => (
            Cell::Atom(atoms::END_OF_FILE),
            Vec::new(),
            Vec::new(),
            Vec::new(),
        ),
        Some(rt) => {
            let mut vars = Vec::new();
            let term = copy::materialize(&mut m.heap, &rt.term, &mut vars);
            let count = occurrences(&rt.term);
            let singles: Vec<(String, u32)> = rt
                .var_names
                .iter()
                .filter(|(_, n)| count.get(*n as usize).copied().unwrap_or(0) == 1)
                .cloned()
                .collect();
            (term, rt.var_names, singles, vars)
        }
    };
    if !m.unify(t, term) {
        return Ok(false);
    }
    let pairs = |m: &mut Machine, l: &[(String, u32)], vars: &[Cell]| -> Cell {
        let items: Vec<Cell> = l
            .iter()
            .map(|(n, k)| {
                let v = vars
                    .get(*k as usize)
                    .copied()
                    .unwrap_or(Cell::Atom(atoms::NIL));
                m.heap
                    .compound(atoms::EQUALS, &[Cell::Atom(Atom::new(n)), v])
            })
            .collect();
        m.heap.list(&items)
    };
    if let Some(c) = o.variable_names {
        let l = pairs(m, &names, &vars);
        if !m.unify(c, l) {
            return Ok(false);
        }
    }
    if let Some(c) = o.singletons {
        let l = pairs(m, &singles, &vars);
        if !m.unify(c, l) {
            return Ok(false);
        }
    }
    if let Some(c) = o.variables {
        let l = m.heap.list(&vars);
        if !m.unify(c, l) {
            return Ok(false);
        }
    }
    if let Some(c) = o.term_position {
        let p = m
            .heap
            .compound(Atom::new("$stream_position"), &pos.map(Cell::Int));
        if !m.unify(c, p) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// How often each variable of a flat term occurs.
fn occurrences(t: &FlatTerm) -> Vec<u32> {
    let mut count = vec![0u32; t.nvars as usize];
    for c in &t.cells {
        if let Cell::Ref(n) = c {
            if let Some(k) = count.get_mut(*n as usize) {
                *k += 1;
            }
        }
    }
    count
}

stream_forms! {
    read1, read2 => read_impl(Cell::Atom(atoms::NIL));
}
fn read_term2(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    read_impl(m, None, a[0], a[1])
}
fn read_term3(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    read_impl(m, Some(a[0]), a[1], a[2])
}

// ----------------------------------------------------------------- format

/// Where `format/3` sends its text.
enum FmtSink {
    Stream(usize),
    /// `atom(A)`, `string(S)`, `codes(C)`, `codes(C, T)`, `chars(C)`,
    /// `chars(C, T)`: the kind and the output arguments.
    Memory(&'static str, Cell, Option<Cell>),
}

/// A memory sink spec (`atom(A)` ...), or `None`.
fn memory_spec(m: &Machine, c: Cell) -> Option<(&'static str, Cell, Option<Cell>)> {
    let (f, n, a) = m.heap.functor_of(c).filter(|_| matches!(c, Cell::Cmp(_)))?;
    let kind = match (f.name(), n) {
        ("atom", 1) => "atom",
        ("string", 1) => "string",
        ("codes", 1 | 2) => "codes",
        ("chars", 1 | 2) => "chars",
        _ => return None,
    };
    let tail = (n == 2).then(|| m.heap.cell(a + 1));
    Some((kind, m.heap.cell(a), tail))
}

/// Unify the text captured for a memory sink.
fn unify_memory(
    m: &mut Machine,
    kind: &str,
    out: Cell,
    tail: Option<Cell>,
    text: &str,
) -> PResult<bool> {
    let v = match kind {
        "atom" => Cell::Atom(m.new_atom(text)?),
        "string" => crate::machine::Heap::string(&mut m.heap, text),
        "codes" => {
            let items: Vec<Cell> = text.chars().map(|c| Cell::Int(c as i64)).collect();
            let t = tail.unwrap_or(Cell::Atom(atoms::NIL));
            m.heap.list_with_tail(&items, t)
        }
        _ => {
            let items: Vec<Cell> = text.chars().map(char_atom).collect();
            let t = tail.unwrap_or(Cell::Atom(atoms::NIL));
            m.heap.list_with_tail(&items, t)
        }
    };
    Ok(m.unify(out, v))
}

/// The ISO error for a format engine error (SWI-Prolog's terms).
fn format_error(m: &mut Machine, e: FormatError) -> PrologError {
    match e {
        FormatError::NotEnoughArguments
        | FormatError::TooManyArguments
        | FormatError::StarArgument => {
            let msg = Cell::Atom(Atom::new(&e.to_string()));
            let f = m.heap.compound(Atom::new("format"), &[msg]);
            custom_error(m, f, None)
        }
        // SWI-Prolog reports a text ending in `~` as the directive NUL.
        FormatError::UnknownDirective(None) => PrologError::Existence(
            Atom::new("format_character"),
            Culprit::Atom(Atom::new("\0")),
        ),
        FormatError::Instantiation => PrologError::Instantiation,
        FormatError::ArgumentType(d, c) => {
            let f = m
                .heap
                .compound(Atom::new("format_argument_type"), &[char_atom(d), c]);
            custom_error(m, f, None)
        }
        FormatError::Type(t, c) => {
            let c = m.deref(c);
            if t == "evaluable" {
                let (name, arity) = match c {
                    Cell::Atom(a) => (a, 0),
                    _ => m
                        .heap
                        .functor_of(c)
                        .map_or((atoms::EMPTY, 0), |(f, n, _)| (f, n)),
                };
                PrologError::Type(Atom::new(t), Culprit::Indicator(name, arity))
            } else {
                PrologError::type_err(t, c)
            }
        }
        FormatError::Domain(d, c) => PrologError::domain_err(d, c),
        FormatError::UnknownDirective(Some(c)) => PrologError::Existence(
            Atom::new("format_character"),
            Culprit::Atom({
                let mut b = [0u8; 4];
                Atom::new(c.encode_utf8(&mut b))
            }),
        ),
        FormatError::TooLarge(_) => PrologError::Resource(Atom::new("memory")),
    }
}

/// Run the format engine over `fmt` and `args`, evaluating arithmetic
/// arguments of numeric directives (`format("~d", [1+2])` prints `3`) with
/// `is/2`. The engine's evaluator cannot run Prolog (it borrows the heap),
/// so the text is formatted twice: a first pass records which arguments
/// need evaluation, they are evaluated, and the second pass takes the
/// values. Returns the text (also what was produced before an error).
fn run_format(
    m: &mut Machine,
    fmt: &str,
    args: &mut [Cell],
    extra: &mut [Cell],
    column: usize,
) -> (String, PResult<()>) {
    let db = m.db.clone();
    let mut wanted: Vec<Cell> = Vec::new();
    {
        let ops = db.ops.read().unwrap_or_else(|e| e.into_inner());
        let mut rec = |c: Cell| -> Result<FormatNumber, FormatError> {
            wanted.push(c);
            Ok(FormatNumber::Int(0))
        };
        let mut scratch = String::new();
        let guard = WriteGuard::new(m);
        let check = |len: usize| guard.check(len);
        let _ = format_with(
            &m.heap,
            fmt,
            args,
            &ops,
            &mut scratch,
            column,
            Some(&mut rec),
            Some(StopCheck(&check)),
        );
        drop(ops);
        if let Err(e) = guard.finish(m) {
            return (String::new(), Err(e));
        }
    }
    let mut values: Vec<Result<FormatNumber, PrologError>> = Vec::new();
    let n_args = args.len();
    for k in 0..wanted.len() {
        // Keep the arguments and the expressions still to evaluate valid
        // across the nested query.
        let mut keep: Vec<Cell> = args.to_vec();
        keep.extend_from_slice(extra);
        keep.extend_from_slice(&wanted[k..]);
        let expr = wanted[k];
        let r = eval(m, expr, &mut keep);
        let n_extra = extra.len();
        args.copy_from_slice(&keep[..n_args]);
        extra.copy_from_slice(&keep[n_args..n_args + n_extra]);
        wanted[k..].copy_from_slice(&keep[n_args + n_extra..]);
        values.push(match r {
            Ok(Cell::Int(i)) => Ok(FormatNumber::Int(i)),
            Ok(Cell::Big(i)) => Ok(FormatNumber::Big(m.heap.big(i).clone())),
            Ok(Cell::Flt(f)) => Ok(FormatNumber::Flt(f)),
            Ok(other) => Err(PrologError::type_err("evaluable", other)),
            Err(e) => Err(e),
        });
    }
    let mut out = String::new();
    let mut stashed: Option<PrologError> = None;
    let guard = WriteGuard::new(m);
    let check = |len: usize| guard.check(len);
    let r = {
        let ops = db.ops.read().unwrap_or_else(|e| e.into_inner());
        let mut next = values.into_iter();
        let mut take = |_c: Cell| -> Result<FormatNumber, FormatError> {
            match next.next() {
                Some(Ok(v)) => Ok(v),
                Some(Err(e)) => {
                    stashed = Some(e);
                    Err(FormatError::Instantiation)
                }
                None => Err(FormatError::Instantiation),
            }
        };
        format_with(
            &m.heap,
            fmt,
            args,
            &ops,
            &mut out,
            column,
            Some(&mut take),
            Some(StopCheck(&check)),
        )
    };
    if let Err(e) = guard.finish(m) {
        return (out, Err(e));
    }
    let r = match (r, stashed) {
        (Ok(()), _) => Ok(()),
        (Err(_), Some(e)) => Err(e),
        (Err(e), None) => Err(format_error(m, e)),
    };
    (out, r)
}

/// The format text and argument list of `format/2,3`.
fn format_inputs(m: &Machine, f: Cell, args: Cell) -> PResult<(String, Vec<Cell>)> {
    let f = m.deref(f);
    if let Cell::Ref(_) = f {
        return Err(PrologError::Instantiation);
    }
    let text = any_text(m, f).ok_or_else(|| PrologError::type_err("text", f))?;
    // A non-list argument is the one argument (SWI-Prolog).
    let items = match list_items(m, args) {
        Ok(v) => v,
        Err(_) => vec![m.deref(args)],
    };
    Ok((text, items))
}

fn format1(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    format_impl(m, None, a[0], Cell::Atom(atoms::NIL))
}
fn format2(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    format_impl(m, None, a[0], a[1])
}
fn format3(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    format_impl(m, Some(a[0]), a[1], a[2])
}

fn format_impl(m: &mut Machine, sink: Option<Cell>, f: Cell, args: Cell) -> PResult<bool> {
    let sink = match sink.map(|c| m.deref(c)) {
        None => FmtSink::Stream(output_stream(m, None, Unit::Char)?),
        Some(Cell::Ref(_)) => return Err(PrologError::Instantiation),
        Some(c) => match memory_spec(m, c) {
            Some((k, o, t)) => FmtSink::Memory(k, o, t),
            None => match c {
                Cell::Atom(_) => FmtSink::Stream(output_stream(m, Some(c), Unit::Char)?),
                Cell::Cmp(_)
                    if m.heap
                        .functor_of(c)
                        .is_some_and(|x| x.0.name() == "$stream") =>
                {
                    FmtSink::Stream(output_stream(m, Some(c), Unit::Char)?)
                }
                _ => return Err(PrologError::type_err("output", c)),
            },
        },
    };
    let (text, mut items) = format_inputs(m, f, args)?;
    match sink {
        FmtSink::Stream(i) => {
            let column = st(m).get(i).map_or(0, |s| s.column);
            let (out, r) = run_format(m, &text, &mut items, &mut [], column);
            emit(m, i, &out)?;
            r?;
            Ok(true)
        }
        FmtSink::Memory(kind, o, t) => {
            let mut keep = vec![o];
            keep.extend(t);
            let (out, r) = run_format(m, &text, &mut items, &mut keep, 0);
            r?;
            // The text becomes an atom, a string or a list: memory the
            // program holds, counted against the `stack_limit` flag as a
            // memory stream's text is (see `emit`).
            let room = m.stack_limit().saturating_sub(m.stack_used());
            if out.len() as u64 > room {
                return Err(PrologError::Resource(Atom::new("memory")));
            }
            let (o, t) = (keep[0], keep.get(1).copied());
            unify_memory(m, kind, o, t, &out)
        }
    }
}

// -------------------------------------------------------- with_output_to

/// `'$wot_open'(Spec, Goal, Token)`: start capturing output for
/// `with_output_to/2` (prelude): output goes to a fresh memory stream (or
/// to the stream `Spec` names) until `'$wot_close'/1` or `'$wot_done'/2`.
/// An undo entry restores the output should the goal be aborted without
/// either running.
fn wot_open(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    context(m, "with_output_to", 2);
    let spec = m.deref(a[0]);
    if matches!(spec, Cell::Ref(_)) || matches!(m.deref(a[1]), Cell::Ref(_)) {
        return Err(PrologError::Instantiation);
    }
    let (target, memory) = if memory_spec(m, spec).is_some() {
        let mut s = Stream::output("with_output_to", Sink::Memory(String::new()));
        s.internal = true;
        (st(m).add(s), true)
    } else {
        match spec {
            Cell::Atom(_) => (output_stream(m, Some(spec), Unit::Char)?, false),
            Cell::Cmp(_)
                if m.heap
                    .functor_of(spec)
                    .is_some_and(|x| x.0.name() == "$stream") =>
            {
                (output_stream(m, Some(spec), Unit::Char)?, false)
            }
            _ => return Err(PrologError::type_err("output", spec)),
        }
    };
    let streams = st(m);
    let token = streams.new_token();
    let prev = streams.cur_output();
    streams.redirects.push(Redirect {
        token,
        target,
        prev,
        memory,
    });
    streams.cur_out = target;
    m.push_undo(Box::new(move |m: &mut Machine| {
        end_redirect(m, token);
    }));
    Ok(m.unify(a[2], Cell::Int(token as i64)))
}

/// End redirection `token`: restore the output, close the memory stream,
/// and return what it captured (`None` if the redirection already ended).
fn end_redirect(m: &mut Machine, token: u64) -> Option<String> {
    let s = st(m);
    let k = s.redirects.iter().position(|r| r.token == token)?;
    let r = s.redirects.remove(k);
    s.cur_out = if s.get(r.prev).is_some() {
        r.prev
    } else {
        USER_OUTPUT
    };
    if !r.memory {
        return Some(String::new());
    }
    let text = match s.get_mut(r.target).and_then(|x| x.sink.as_mut()) {
        Some(Sink::Memory(t)) => std::mem::take(t),
        _ => String::new(),
    };
    s.close(r.target);
    Some(text)
}

fn token_of(m: &Machine, c: Cell) -> u64 {
    match m.deref(c) {
        Cell::Int(n) if n > 0 => n as u64,
        _ => 0,
    }
}

/// `'$wot_close'(Token)`: end the capture, dropping the text.
fn wot_close(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let t = token_of(m, a[0]);
    end_redirect(m, t);
    Ok(true)
}

/// `'$wot_done'(Token, Spec)`: end the capture and unify the text with the
/// output argument of `Spec`.
fn wot_done(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let t = token_of(m, a[0]);
    let text = end_redirect(m, t).unwrap_or_default();
    let spec = m.deref(a[1]);
    match memory_spec(m, spec) {
        Some((kind, o, tail)) => unify_memory(m, kind, o, tail, &text),
        None => Ok(true),
    }
}

// ---------------------------------------------------------- print_message

/// `print_message(Kind, Message)`: errors and warnings go to `user_error`
/// as SWI-Prolog prints them at the toplevel (`ERROR: ...`,
/// `Warning: ...`); informational, silent, debug and banner messages print
/// nothing (envision has no verbose mode); help and other kinds print the
/// text alone.
fn print_message(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let kind = m.deref(a[0]);
    let prefix = match kind {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(k) => match k.name() {
            "error" => Some("ERROR: "),
            "warning" => Some("Warning: "),
            "informational" | "silent" | "banner" => return Ok(true),
            _ => None,
        },
        _ if m
            .heap
            .functor_of(kind)
            .is_some_and(|x| x.0.name() == "debug") =>
        {
            return Ok(true)
        }
        _ => None,
    };
    let text = message_text(m, a[1]);
    let mut out = String::new();
    if let Some(p) = prefix {
        out.push_str(p);
    }
    out.push_str(&text);
    out.push('\n');
    emit(m, crate::library::streams::USER_ERROR, &out)?;
    Ok(true)
}

/// `'$message_text'(+Message, -Text)`: what print_message/2 prints for
/// Message, without its prefix, as an atom (for plunit's report).
fn message_text2(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let text = message_text(m, a[0]);
    Ok(m.unify(a[1], Cell::Atom(Atom::new(&text))))
}

/// The text of a message term: `format(Fmt, Args)`, an error term (in the
/// words of `messages.rs`, after `Name/Arity: ` when the context names a
/// predicate), or `Unknown message: Term`.
fn message_text(m: &mut Machine, msg: Cell) -> String {
    let mut msg = m.deref(msg);
    match m.heap.functor_of(msg) {
        Some((f, 2, a)) if f.name() == "format" && matches!(msg, Cell::Cmp(_)) => {
            if let Ok((fmt, mut items)) = format_inputs(m, m.heap.cell(a), m.heap.cell(a + 1)) {
                // The message term stays valid for the fallback below.
                let mut keep = [msg];
                let (out, r) = run_format(m, &fmt, &mut items, &mut keep, 0);
                msg = keep[0];
                if r.is_ok() {
                    return out;
                }
            }
        }
        Some((f, 2, a)) if f == atoms::ERROR && matches!(msg, Cell::Cmp(_)) => {
            let ctx = m.deref(m.heap.cell(a + 1));
            let mut prefix = String::new();
            if let Some((c, 2, ca)) = m.heap.functor_of(ctx) {
                let pi = m.deref(m.heap.cell(ca));
                if c == atoms::CONTEXT && !matches!(pi, Cell::Ref(_)) {
                    prefix = format!("{}: ", messages::term_text(m, pi, true));
                }
            }
            let ball = copy::flat_of(&m.heap, msg);
            return prefix + &messages::ball_message(m, &ball);
        }
        _ => {}
    }
    format!("Unknown message: {}", messages::term_text(m, msg, true))
}

// --------------------------------------------------------- files

/// A file name argument: atom or string; a variable is an instantiation
/// error, anything else `type_error(text, X)` as in SWI-Prolog.
fn file_arg(m: &Machine, c: Cell) -> PResult<String> {
    let c = m.deref(c);
    if let Cell::Ref(_) = c {
        return Err(PrologError::Instantiation);
    }
    if c == Cell::Atom(atoms::NIL) {
        return Ok("[]".to_string());
    }
    any_text(m, c).ok_or_else(|| PrologError::type_err("text", c))
}

fn exists_file(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let f = file_arg(m, a[0])?;
    Ok(Path::new(&f).is_file())
}

fn exists_directory(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let f = file_arg(m, a[0])?;
    Ok(Path::new(&f).is_dir())
}

/// `path` made absolute against the working directory and normalised
/// lexically (`.`, `..` and doubled separators go), as SWI-Prolog's
/// `absolute_file_name/2` does.
fn absolute(path: &str) -> PathBuf {
    let p = Path::new(path);
    let joined = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir()
            .unwrap_or_else(|_| PathBuf::from("/"))
            .join(p)
    };
    let mut out = PathBuf::new();
    for c in joined.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

fn absolute_file_name2(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    absolute_impl(m, a[0], a[1], Cell::Atom(atoms::NIL))
}

fn absolute_file_name3(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    absolute_impl(m, a[0], a[1], a[2])
}

/// `absolute_file_name(Spec, Abs, Options)` for plain file specs, with the
/// options `extensions(L)`, `access(A)`, `file_type(T)`, `file_errors(E)`,
/// `relative_to(D)` and `solutions(S)`. A compound spec (`library(X)`)
/// names a file search path, of which envision has none: it fails.
fn absolute_impl(m: &mut Machine, spec: Cell, abs: Cell, opts: Cell) -> PResult<bool> {
    let spec = m.deref(spec);
    if let Cell::Ref(_) = spec {
        return Err(PrologError::Instantiation);
    }
    let mut exts: Vec<String> = vec![String::new()];
    let mut access = "none";
    let mut dir = false;
    let mut errors = true;
    let mut base: Option<String> = None;
    for opt in option_items(m, opts)? {
        let bad = || PrologError::domain_err("absolute_file_name_option", opt);
        let (name, v) = option1(m, opt).ok_or_else(bad)?;
        if let Cell::Ref(_) = v {
            return Err(PrologError::Instantiation);
        }
        match name {
            "extensions" => {
                let items = list_items(m, v).map_err(|_| bad())?;
                exts = items
                    .iter()
                    .map(|&c| atomic_text(m, c).ok_or_else(bad))
                    .collect::<PResult<_>>()?;
            }
            "access" => {
                access = match v {
                    Cell::Atom(a)
                        if matches!(
                            a.name(),
                            "read" | "write" | "append" | "execute" | "exist" | "none"
                        ) =>
                    {
                        a.name()
                    }
                    _ => return Err(bad()),
                }
            }
            "file_type" => match v {
                Cell::Atom(a) => match a.name() {
                    "directory" => dir = true,
                    "prolog" | "source" => exts = vec!["pl".into(), String::new()],
                    "txt" | "regular" | "executable" => {}
                    _ => return Err(bad()),
                },
                _ => return Err(bad()),
            },
            "file_errors" => {
                errors = match v {
                    Cell::Atom(a) if a.name() == "error" => true,
                    Cell::Atom(a) if a.name() == "fail" => false,
                    _ => return Err(bad()),
                }
            }
            "relative_to" => base = Some(atomic_text(m, v).ok_or_else(bad)?),
            "solutions" | "expand" => {}
            _ => return Err(bad()),
        }
    }
    let text = match spec {
        Cell::Lst(_) => any_text(m, spec),
        _ => atomic_text(m, spec),
    };
    let Some(text) = text else {
        if spec.is_compound() {
            return Ok(false);
        }
        return Err(PrologError::type_err("text", spec));
    };
    let text = match (&base, Path::new(&text).is_absolute()) {
        (Some(b), false) => {
            let b = Path::new(b);
            // relative_to a file means its directory.
            let d = if b.is_file() {
                b.parent().unwrap_or(b).to_path_buf()
            } else {
                b.to_path_buf()
            };
            d.join(&text).to_string_lossy().into_owned()
        }
        _ => text,
    };
    let candidates: Vec<PathBuf> = exts
        .iter()
        .map(|e| {
            let has = Path::new(&text)
                .extension()
                .is_some_and(|x| x == e.as_str());
            if e.is_empty() || has {
                absolute(&text)
            } else {
                absolute(&format!("{text}.{e}"))
            }
        })
        .collect();
    let fits = |p: &Path| -> bool {
        if dir {
            p.is_dir()
        } else if access == "none" {
            p.exists()
        } else if matches!(access, "write" | "append") {
            !p.is_dir()
        } else {
            p.is_file()
        }
    };
    let found = candidates.iter().find(|p| fits(p)).cloned();
    let result = match found {
        Some(p) => p,
        None if access == "none" && !dir => match candidates.first() {
            Some(p) => p.clone(),
            None => return Ok(false),
        },
        None if matches!(access, "write" | "append") => match candidates.first() {
            Some(p) => p.clone(),
            None => return Ok(false),
        },
        None => {
            if errors {
                return Err(PrologError::existence_err("source_sink", spec));
            }
            return Ok(false);
        }
    };
    let a = Cell::Atom(Atom::new(&result.to_string_lossy()));
    Ok(m.unify(abs, a))
}

// ------------------------------------------------------- Edinburgh I/O

/// `see(F)`: make F the current input: a stream or alias, a file already
/// opened by `see/1`, or a file opened now.
fn see(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let i = edinburgh_open(m, a[0], "read")?;
    st(m).cur_in = i;
    Ok(true)
}

fn tell(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let i = edinburgh_open(m, a[0], "write")?;
    st(m).cur_out = i;
    Ok(true)
}

fn append1(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let i = edinburgh_open(m, a[0], "append")?;
    st(m).cur_out = i;
    Ok(true)
}

fn edinburgh_open(m: &mut Machine, f: Cell, mode: &str) -> PResult<usize> {
    let f = m.deref(f);
    let input = mode == "read";
    match f {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(a) if a == atoms::USER => {
            return Ok(if input { USER_INPUT } else { USER_OUTPUT })
        }
        Cell::Atom(a) if st(m).alias(a).is_some() => {
            return if input {
                input_any(m, f).map(|x| x.0)
            } else {
                output_any(m, f)
            };
        }
        Cell::Cmp(_) => {
            return if input {
                input_any(m, f).map(|x| x.0)
            } else {
                output_any(m, f)
            };
        }
        Cell::Atom(_) => {}
        _ => return Err(PrologError::type_err("atom", f)),
    }
    let name = atomic_text(m, f).unwrap_or_default();
    let streams = st(m);
    let known = streams
        .edinburgh
        .iter()
        .find(|(n, i)| {
            *n == name
                && streams.get(*i).is_some_and(|x| {
                    if input {
                        x.source.is_some()
                    } else {
                        x.sink.is_some()
                    }
                })
        })
        .map(|&(_, i)| i);
    if let Some(i) = known {
        return Ok(i);
    }
    let mut s = open_file(&name, mode, false).map_err(|k| match k {
        std::io::ErrorKind::NotFound => PrologError::existence_err("source_sink", f),
        _ => PrologError::permission_err("open", "source_sink", f),
    })?;
    s.mode = Atom::new(mode);
    let i = st(m).add(s);
    st(m).edinburgh.push((name, i));
    Ok(i)
}

fn seen(m: &mut Machine, _a: &[Cell]) -> PResult<bool> {
    let i = st(m).cur_input();
    st(m).close(i);
    st(m).cur_in = USER_INPUT;
    Ok(true)
}

fn told(m: &mut Machine, _a: &[Cell]) -> PResult<bool> {
    let i = st(m).cur_output();
    st(m).close(i);
    st(m).cur_out = USER_OUTPUT;
    Ok(true)
}

/// How `seeing/1` and `telling/1` name the current stream `i`: `user` for
/// the standard one of its direction (`user`), else its stream term.
fn edinburgh_name(m: &mut Machine, i: usize, user: usize) -> Cell {
    if i == user {
        Cell::Atom(atoms::USER)
    } else {
        stream_term(m, i)
    }
}

fn seeing(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let i = st(m).cur_input();
    let t = edinburgh_name(m, i, USER_INPUT);
    Ok(m.unify(a[0], t))
}

fn telling(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let i = st(m).cur_output();
    let t = edinburgh_name(m, i, USER_OUTPUT);
    Ok(m.unify(a[0], t))
}

// ----------------------------------------------------- char_conversion

/// A character argument of `char_conversion/2`.
fn conv_char(m: &Machine, c: Cell) -> PResult<Option<char>> {
    match m.deref(c) {
        Cell::Ref(_) => Ok(None),
        x => single_char(x)
            .map(Some)
            .ok_or_else(|| PrologError::type_err("character", x)),
    }
}

/// `char_conversion(In, Out)` (ISO 8.14.5): accepted and without effect:
/// the conversion table stays the identity (the flag `char_conversion` is
/// off in SWI-Prolog too).
fn char_conversion(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let i = conv_char(m, a[0])?;
    let o = conv_char(m, a[1])?;
    if i.is_none() || o.is_none() {
        return Err(PrologError::Instantiation);
    }
    Ok(true)
}

/// `current_char_conversion(In, Out)`: with the identity table, Out is In.
fn current_char_conversion(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let i = conv_char(m, a[0])?;
    let o = conv_char(m, a[1])?;
    match (i, o) {
        (Some(c), _) => Ok(m.unify(a[1], char_atom(c))),
        (None, Some(c)) => Ok(m.unify(a[0], char_atom(c))),
        (None, None) => Ok(false),
    }
}

/// This file's table.
pub const IO: &[Builtin] = &[
    builtin!("open", 3, Det(open3), "+source_sink, +mode, -stream", "Open a file for read, write or append.", true),
    builtin!("open", 4, Det(open4), "+source_sink, +mode, -stream, +options", "Open a file with options type(T), alias(A), eof_action(A).", true),
    builtin!("close", 1, Det(close1), "+stream", "Close a stream.", true),
    builtin!("close", 2, Det(close2), "+stream, +options", "Close a stream; option force(Bool).", true),
    builtin!("current_input", 1, Det(current_input), "?stream", "The current input stream.", true),
    builtin!("current_output", 1, Det(current_output), "?stream", "The current output stream.", true),
    builtin!("set_input", 1, Det(set_input), "+stream", "Make a stream the current input.", true),
    builtin!("set_output", 1, Det(set_output), "+stream", "Make a stream the current output.", true),
    builtin!("flush_output", 0, Det(flush_output0), "", "Flush the current output.", true),
    builtin!("flush_output", 1, Det(flush_output1), "+stream", "Flush an output stream.", true),
    builtin!("at_end_of_stream", 0, Det(at_end_of_stream0), "", "The current input has nothing more to read.", true),
    builtin!("at_end_of_stream", 1, Det(at_end_of_stream1), "+stream", "The stream has nothing more to read.", true),
    builtin!("set_stream", 2, Det(set_stream), "+stream, +attribute", "Change alias(A), eof_action(A), type(T), line_position(N) of a stream.", false),
    builtin!("is_stream", 1, Det(is_stream), "@term", "The term names an open stream.", false),
    builtin!("line_count", 2, Det(line_count), "+stream, -integer", "Current line number (1-based) of a stream.", false),
    builtin!("line_position", 2, Det(line_position), "+stream, -integer", "Current column (0-based) of a stream.", false),
    builtin!("character_count", 2, Det(character_count), "+stream, -integer", "Characters read or written on a stream.", false),
    builtin!("$stream_properties", 3, Det(stream_properties), "?stream, ?property, -pairs", "Stream-Property pairs for stream_property/2.", false),
    builtin!("get_char", 1, Det(get_char1), "?in_character", "Read a character from the current input.", true),
    builtin!("get_char", 2, Det(get_char2), "+stream, ?in_character", "Read a character.", true),
    builtin!("get_code", 1, Det(get_code1), "?in_character_code", "Read a character code from the current input.", true),
    builtin!("get_code", 2, Det(get_code2), "+stream, ?in_character_code", "Read a character code.", true),
    builtin!("get_byte", 1, Det(get_byte1), "?in_byte", "Read a byte from the current (binary) input.", true),
    builtin!("get_byte", 2, Det(get_byte2), "+stream, ?in_byte", "Read a byte from a binary stream.", true),
    builtin!("peek_char", 1, Det(peek_char1), "?in_character", "The next character of the current input, not consumed.", true),
    builtin!("peek_char", 2, Det(peek_char2), "+stream, ?in_character", "The next character, not consumed.", true),
    builtin!("peek_code", 1, Det(peek_code1), "?in_character_code", "The next character code of the current input, not consumed.", true),
    builtin!("peek_code", 2, Det(peek_code2), "+stream, ?in_character_code", "The next character code, not consumed.", true),
    builtin!("peek_byte", 1, Det(peek_byte1), "?in_byte", "The next byte of the current input, not consumed.", true),
    builtin!("peek_byte", 2, Det(peek_byte2), "+stream, ?in_byte", "The next byte, not consumed.", true),
    builtin!("put_char", 1, Det(put_char1), "+character", "Write a character to the current output.", true),
    builtin!("put_char", 2, Det(put_char2), "+stream, +character", "Write a character.", true),
    builtin!("put_code", 1, Det(put_code1), "+character_code", "Write a character code to the current output.", true),
    builtin!("put_code", 2, Det(put_code2), "+stream, +character_code", "Write a character code.", true),
    builtin!("put_byte", 1, Det(put_byte1), "+byte", "Write a byte to the current (binary) output.", true),
    builtin!("put_byte", 2, Det(put_byte2), "+stream, +byte", "Write a byte to a binary stream.", true),
    builtin!("nl", 0, Det(nl0), "", "Write a newline to the current output.", true),
    builtin!("nl", 1, Det(nl1), "+stream", "Write a newline.", true),
    builtin!("tab", 1, Det(tab1), "+evaluable", "Write N spaces to the current output (N is evaluated).", false),
    builtin!("tab", 2, Det(tab2), "+stream, +evaluable", "Write N spaces (N is evaluated).", false),
    builtin!("write", 1, Det(write1), "@term", "Write a term, unquoted.", true),
    builtin!("write", 2, Det(write2), "+stream, @term", "Write a term, unquoted.", true),
    builtin!("writeln", 1, Det(writeln1), "@term", "Write a term and a newline.", false),
    builtin!("writeln", 2, Det(writeln2), "+stream, @term", "Write a term and a newline.", false),
    builtin!("writeq", 1, Det(writeq1), "@term", "Write a term, quoted so that it reads back.", true),
    builtin!("writeq", 2, Det(writeq2), "+stream, @term", "Write a term, quoted.", true),
    builtin!("print", 1, Det(print1), "@term", "Write a term with portray/1 and writeq/1.", true),
    builtin!("print", 2, Det(print2), "+stream, @term", "Write a term with portray/1 and writeq/1.", true),
    builtin!("write_canonical", 1, Det(write_canonical1), "@term", "Write a term quoted, ignoring operators.", true),
    builtin!("write_canonical", 2, Det(write_canonical2), "+stream, @term", "Write a term quoted, ignoring operators.", true),
    builtin!("write_term", 2, Det(write_term2), "@term, +options", "Write a term with options quoted, ignore_ops, numbervars, max_depth, variable_names, portray, spacing.", true),
    builtin!("write_term", 3, Det(write_term3), "+stream, @term, +options", "Write a term with options.", true),
    builtin!("read", 1, Det(read1), "-term", "Read a term from the current input.", true),
    builtin!("read", 2, Det(read2), "+stream, -term", "Read a term.", true),
    builtin!("read_term", 2, Det(read_term2), "-term, +options", "Read a term with options variable_names, variables, singletons.", true),
    builtin!("read_term", 3, Det(read_term3), "+stream, -term, +options", "Read a term with options.", true),
    builtin!("format", 1, Det(format1), "+format", "Write formatted text.", false),
    builtin!("format", 2, Det(format2), "+format, +arguments", "Write formatted text.", false),
    builtin!("format", 3, Det(format3), "+sink, +format, +arguments", "Write formatted text to a stream or to atom(A), string(S), codes(C), chars(C).", false),
    builtin!("$wot_open", 3, Det(wot_open), "+spec, +goal, -token", "Start capturing output for with_output_to/2.", false),
    builtin!("$wot_close", 1, Det(wot_close), "+token", "Stop capturing output, dropping it.", false),
    builtin!("$wot_done", 2, Det(wot_done), "+token, +spec", "Stop capturing output and unify it.", false),
    builtin!("print_message", 2, Det(print_message), "+kind, +message", "Print a message on user_error (error, warning).", false),
    builtin!("$message_text", 2, Det(message_text2), "+message, -atom", "Internal: the text print_message/2 prints.", false),
    builtin!("exists_file", 1, Det(exists_file), "+file", "The file exists (and is not a directory).", false),
    builtin!("exists_directory", 1, Det(exists_directory), "+directory", "The directory exists.", false),
    builtin!("absolute_file_name", 2, Det(absolute_file_name2), "+spec, -absolute", "The absolute file name of a spec.", false),
    builtin!("absolute_file_name", 3, Det(absolute_file_name3), "+spec, -absolute, +options", "The absolute file name, with extensions(L), access(A), file_type(T), file_errors(E).", false),
    builtin!("see", 1, Det(see), "+source", "Make a file or stream the current input (Edinburgh).", false),
    builtin!("seen", 0, Det(seen), "", "Close the current input (Edinburgh).", false),
    builtin!("seeing", 1, Det(seeing), "?source", "The current input (Edinburgh).", false),
    builtin!("tell", 1, Det(tell), "+sink", "Make a file or stream the current output (Edinburgh).", false),
    builtin!("append", 1, Det(append1), "+sink", "Open a file for appending as the current output (Edinburgh).", false),
    builtin!("told", 0, Det(told), "", "Close the current output (Edinburgh).", false),
    builtin!("telling", 1, Det(telling), "?sink", "The current output (Edinburgh).", false),
    builtin!("char_conversion", 2, Det(char_conversion), "+character, +character", "Accepted; the conversion table stays the identity.", true),
    builtin!("current_char_conversion", 2, Det(current_char_conversion), "?character, ?character", "The identity conversion.", true),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absolute_paths_are_normalised() {
        assert_eq!(absolute("/tmp/./a//b/../c"), PathBuf::from("/tmp/a/c"));
        assert_eq!(absolute("/.."), PathBuf::from("/"));
        assert!(absolute("x").is_absolute());
    }

    #[test]
    fn end_position_is_after_the_text() {
        assert_eq!(end_position("foo("), (1, 5));
        assert_eq!(end_position("a\nbc"), (2, 3));
        assert_eq!(end_position(""), (1, 1));
    }

    #[test]
    fn char_atoms_are_the_interned_atoms() {
        assert_eq!(char_atom('a'), Cell::Atom(Atom::new("a")));
        assert_eq!(char_atom('é'), Cell::Atom(Atom::new("é")));
        assert_eq!(single_char(char_atom('\n')), Some('\n'));
    }
}
