//! Atoms, characters, strings and text conversion: the builtins of ISO
//! 13211-1 8.16 (`atom_length/2`, `atom_concat/3`, `sub_atom/5`,
//! `atom_chars/2`, `atom_codes/2`, `char_code/2`, `number_chars/2`,
//! `number_codes/2`) and SWI-Prolog's text and string predicates
//! (`atom_string/2`, `split_string/4`, `sub_string/5`, `term_to_atom/2`,
//! `char_type/2`, ...).
//!
//! Text is handled as Rust `String`s: an atom's text is its UTF-8 name, and
//! every length and position is counted in characters, never in bytes
//! (`sub_atom('héllo', 1, 1, _, é)`). Like SWI-Prolog, most predicates take
//! any *text* where text is read: an atom, a string, a number (its written
//! form), or a list of character codes or of one-character atoms
//! ([`text_of`], [`text_arg`]). The ISO atom predicates (`atom_codes/2`,
//! `atom_concat/3`, `sub_atom/5`, ...) take only atomic terms there, as ISO
//! says. One thing differs from SWI-Prolog 7+, where `[]` is not an atom:
//! in envision `[]` is the atom `'[]'` (as in ISO), and with the default
//! `double_quotes=codes` the text `""` reads as `[]` too. So where a list is
//! accepted as text, `[]` is the empty text (`atom_length("", 0)`,
//! `split_string("", "", "", [""])`), and where only atomic terms are (the
//! ISO atom predicates) it is the two-character atom `'[]'`.
//!
//! Nondeterministic predicates (`atom_concat/3` with an unbound prefix and
//! suffix, `sub_atom/5`, `char_type/2`, ...) are resumable natives whose
//! state is plain Rust data (the text, character offsets, the next
//! candidate), never heap cells, and which look one answer ahead so that the
//! last answer leaves no choicepoint.

use crate::library::args::{only_char, single_char};
use crate::machine::copy;
use crate::machine::database::{
    Builtin,
    NativeFn::{Det, NonDet},
};
use crate::machine::error::{PResult, PrologError};
use crate::machine::{Heap, Machine};
use crate::reader::lexer::{Lexer, TokenKind};
use crate::reader::{ReadError, ReadTerm, Reader};
use crate::term::chars::is_symbol_char;
use crate::term::write::{format_float, write_term, WriteOptions};
use crate::term::{atoms, Atom, Cell, Store};
use num_bigint::BigInt;
use std::any::Any;

/// The resumable state of a nondeterministic native.
type State = Option<Box<dyn Any + Send>>;

// ===================================================================== text

/// What a term that should be a list turned out to be.
enum ListShape {
    /// A proper list: its elements (not dereferenced).
    Proper(Vec<Cell>),
    /// A list ending in an unbound variable (or a variable).
    Partial,
    /// Neither (ends in something other than `[]`, or is cyclic).
    Not,
}

/// Walk a list without recursion. A cyclic list (found with Brent's
/// algorithm: the walk meets a tail it saw at the last power of two) is no
/// list.
fn list_items(m: &Machine, l: Cell) -> ListShape {
    let mut items = Vec::new();
    let mut c = m.deref(l);
    let mut seen = c;
    let mut power = 1usize;
    let mut steps = 0usize;
    loop {
        match c {
            Cell::Atom(atoms::NIL) => return ListShape::Proper(items),
            Cell::Ref(_) => return ListShape::Partial,
            Cell::Lst(_) | Cell::Cmp(_) => match m.heap.functor_of(c) {
                Some((f, 2, a)) if f == atoms::DOT => {
                    items.push(m.heap.cell(a));
                    c = m.deref(m.heap.cell(a + 1));
                    if c == seen {
                        return ListShape::Not;
                    }
                    steps += 1;
                    if steps == power {
                        seen = c;
                        power *= 2;
                        steps = 0;
                    }
                }
                _ => return ListShape::Not,
            },
            _ => return ListShape::Not,
        }
    }
}

/// ISO 8.16.*: a bound argument that must be a list (or a partial list)
/// raises `type_error(list, L)` when it is neither. SWI-Prolog checks this
/// even when the other argument is bound (`atom_chars(abc, foo)`).
fn check_list(m: &Machine, l: Cell) -> PResult<()> {
    match list_items(m, l) {
        ListShape::Not => Err(PrologError::type_err("list", m.deref(l))),
        _ => Ok(()),
    }
}

/// The written form of a number (as `write/1` prints it), `None` for
/// anything else.
fn number_text(m: &Machine, c: Cell) -> Option<String> {
    match c {
        Cell::Int(i) => Some(i.to_string()),
        Cell::Big(i) => Some(m.heap.big(i).to_string()),
        Cell::Flt(f) => {
            let mut s = String::new();
            format_float(f, &mut s);
            Some(s)
        }
        _ => None,
    }
}

/// The character of a code, ISO 7.1.2.2: a code names a Unicode scalar
/// value. An out-of-range integer cannot be represented
/// (`representation_error(character_code)`, ISO 8.16.5.3 d); SWI-Prolog's
/// `type_error(character_code, E)` for anything that is no integer.
fn code_char(e: Cell) -> PResult<char> {
    match e {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Int(i) => u32::try_from(i)
            .ok()
            .and_then(char::from_u32)
            .ok_or_else(|| PrologError::representation_err("character_code")),
        Cell::Big(_) => Err(PrologError::representation_err("character_code")),
        _ => Err(PrologError::type_err("character_code", e)),
    }
}

/// ISO 7.1.4.1 character lists: each element must be a one-character
/// atom, else `type_error(character, E)`.
fn char_elem(e: Cell) -> PResult<char> {
    match e {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        _ => single_char(e).ok_or_else(|| PrologError::type_err("character", e)),
    }
}

/// The text of a proper list of codes or of characters. Which of the two it
/// is is told by its first element, as SWI-Prolog does; when that element
/// is neither, `chars` says which kind the error names.
fn list_text(m: &Machine, items: &[Cell], chars: bool) -> PResult<String> {
    let chars = match items.first().map(|&e| m.deref(e)) {
        Some(Cell::Int(_)) | Some(Cell::Big(_)) => false,
        Some(e) if single_char(e).is_some() => true,
        _ => chars,
    };
    let mut s = String::with_capacity(items.len());
    for &e in items {
        let e = m.deref(e);
        s.push(if chars { char_elem(e)? } else { code_char(e)? });
    }
    Ok(s)
}

/// A term as text, SWI-Prolog's "text" conversion: an atom, a string, a
/// number (its written form), or a proper list of character codes or of
/// one-character atoms. `[]` is the empty list and so the empty text (see
/// the module documentation). `None` for anything else, including partial
/// lists and lists with bad elements. Other libraries use this where they
/// accept text (`format/2`'s format, `write/1` of a string, ...).
pub fn text_of(m: &Machine, c: Cell) -> Option<String> {
    text_arg(m, c, "text").ok()
}

/// As [`text_of`], for the argument of a builtin: raises the error ISO and
/// SWI-Prolog give for a term that is not text. An unbound term or a
/// partial list (or one with an unbound element) is an
/// `instantiation_error`; a compound term or improper list is
/// `type_error(What, Culprit)` (`what` is the type the builtin names:
/// `text`, `atom`, `string`, `atomic`); a bad list element is
/// `type_error(character_code, E)` or `type_error(character, E)`, and an
/// integer that is no character code `representation_error(character_code)`.
pub fn text_arg(m: &Machine, c: Cell, what: &str) -> PResult<String> {
    let c = m.deref(c);
    match c {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(atoms::NIL) => Ok(String::new()),
        Cell::Atom(a) => Ok(a.name().to_string()),
        Cell::Str(i) => Ok(m.heap.string(i).to_string()),
        Cell::Int(_) | Cell::Big(_) | Cell::Flt(_) => Ok(number_text(m, c).unwrap_or_default()),
        Cell::Lst(_) | Cell::Cmp(_) => match list_items(m, c) {
            ListShape::Partial => Err(PrologError::Instantiation),
            ListShape::Not => Err(PrologError::type_err(what, c)),
            ListShape::Proper(items) => list_text(m, &items, false),
        },
        Cell::Fun(..) => Err(PrologError::type_err(what, c)),
    }
}

/// The text of an atomic term, for the ISO atom predicates: an atom (`[]`
/// is `'[]'` here), a string or a number. A variable is an
/// `instantiation_error`, anything else (lists included)
/// `type_error(What, Culprit)`. Under the `iso` flag only an atom is text:
/// anything else is `type_error(atom, Culprit)` (ISO 8.16).
fn atomic_arg(m: &Machine, c: Cell, what: &str) -> PResult<String> {
    let c = m.deref(c);
    if iso(m) && !matches!(c, Cell::Ref(_) | Cell::Atom(_)) {
        return Err(PrologError::type_err("atom", c));
    }
    atomic_text(m, c, what)
}

/// [`atomic_arg`] whatever the `iso` flag (for SWI-Prolog's own predicates).
fn atomic_text(m: &Machine, c: Cell, what: &str) -> PResult<String> {
    let c = m.deref(c);
    match c {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(a) => Ok(a.name().to_string()),
        Cell::Str(i) => Ok(m.heap.string(i).to_string()),
        Cell::Int(_) | Cell::Big(_) | Cell::Flt(_) => Ok(number_text(m, c).unwrap_or_default()),
        _ => Err(PrologError::type_err(what, c)),
    }
}

/// Is the `iso` flag on?
pub fn iso(m: &Machine) -> bool {
    m.db.flags.read().map(|f| f.iso).unwrap_or(false)
}

/// A bound code or character list as text (`atom_codes/2`, `number_chars/2`
/// ... when the text is to be made from the list): partial lists and
/// unbound elements are instantiation errors, other terms
/// `type_error(list, L)`. A string is taken too, as SWI-Prolog does (with
/// `double_quotes=string`, `atom_codes(A, "abc")` gives `abc`).
fn list_arg(m: &Machine, l: Cell, chars: bool) -> PResult<String> {
    if let Cell::Str(i) = m.deref(l) {
        return Ok(m.heap.string(i).to_string());
    }
    match list_items(m, l) {
        ListShape::Partial => Err(PrologError::Instantiation),
        ListShape::Not => Err(PrologError::type_err("list", m.deref(l))),
        ListShape::Proper(items) => list_text(m, &items, chars),
    }
}

/// The atom of a one-character text.
fn char_atom(c: char) -> Atom {
    let mut b = [0u8; 4];
    Atom::new(c.encode_utf8(&mut b))
}

/// The list of codes of a text.
fn codes_cell(m: &mut Machine, s: &str) -> Cell {
    let items: Vec<Cell> = s
        .chars()
        .map(|c| Cell::Int(i64::from(u32::from(c))))
        .collect();
    m.heap.list(&items)
}

/// The list of one-character atoms of a text.
fn chars_cell(m: &mut Machine, s: &str) -> Cell {
    let items: Vec<Cell> = s.chars().map(|c| Cell::Atom(char_atom(c))).collect();
    m.heap.list(&items)
}

/// How a builtin returns text.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Out {
    /// As an atom.
    Atom,
    /// As a string object.
    Str,
}

/// A new string object. (`Heap::string` by its path: the `Store` method
/// of the same name, which reads a string, would be picked otherwise.)
fn new_string(m: &mut Machine, s: &str) -> Cell {
    Heap::string(&mut m.heap, s)
}

/// A text result of `bytes` bytes must fit in what is left of the
/// `stack_limit` flag: `atom_concat(A, A, B)` in a loop doubles it each
/// step, and would otherwise end with the process killed for memory.
fn text_room(m: &Machine, bytes: usize) -> PResult<()> {
    fits(bytes, room(m))
}

/// What is left of the `stack_limit` flag, in bytes.
fn room(m: &Machine) -> u64 {
    m.stack_limit().saturating_sub(m.stack_used())
}

/// `resource_error(memory)` unless `bytes` fit in `room`.
fn fits(bytes: usize, room: u64) -> PResult<()> {
    if bytes as u64 > room {
        return Err(PrologError::Resource(Atom::new("memory")));
    }
    Ok(())
}

/// Text as a term of the given kind.
fn out_cell(m: &mut Machine, s: &str, kind: Out) -> PResult<Cell> {
    Ok(match kind {
        Out::Atom => Cell::Atom(m.new_atom(s)?),
        Out::Str => new_string(m, s),
    })
}

/// Unify `target` with the text `s` made a term of `kind` when it is
/// unbound; when it is bound, compare texts, as SWI-Prolog does for the
/// output of `atom_string/2`, `upcase_atom/2`, `atomic_list_concat/2`...
/// (`atom_string(abc, abc)` holds). A bound term that is no text fails.
fn unify_text(m: &mut Machine, target: Cell, s: &str, kind: Out) -> PResult<bool> {
    let t = m.deref(target);
    if let Cell::Ref(_) = t {
        let c = out_cell(m, s, kind)?;
        return Ok(m.unify(t, c));
    }
    Ok(text_of(m, t).is_some_and(|x| x == s))
}

/// A non-negative integer argument (a length or position): unbound, a
/// value, or an integer too big to be any position.
enum Count {
    Var,
    Val(usize),
    Huge,
}

/// ISO 8.16.1.3, 8.16.3.3: a length or position must be unbound or an
/// integer (`type_error(integer, C)`), and not negative
/// (`domain_error(not_less_than_zero, C)`).
fn count_arg(m: &Machine, c: Cell) -> PResult<Count> {
    let c = m.deref(c);
    match c {
        Cell::Ref(_) => Ok(Count::Var),
        Cell::Int(i) if i < 0 => Err(PrologError::domain_err("not_less_than_zero", c)),
        Cell::Int(i) => Ok(usize::try_from(i).map_or(Count::Huge, Count::Val)),
        Cell::Big(i) => {
            if m.heap.big(i).sign() == num_bigint::Sign::Minus {
                Err(PrologError::domain_err("not_less_than_zero", c))
            } else {
                Ok(Count::Huge)
            }
        }
        _ => Err(PrologError::type_err("integer", c)),
    }
}

/// Byte offsets of the characters of `s`, plus its length: the character
/// at index `i` spans `offs[i]..offs[i + 1]`.
fn char_offsets(s: &str) -> Vec<usize> {
    let mut v: Vec<usize> = s.char_indices().map(|(i, _)| i).collect();
    v.push(s.len());
    v
}

/// Uppercase of one character, keeping it when Unicode maps it to several
/// (`ß`): SWI-Prolog converts character by character with `towupper()`.
fn upper1(c: char) -> char {
    let mut u = c.to_uppercase();
    match (u.next(), u.next()) {
        (Some(x), None) => x,
        _ => c,
    }
}

/// Lowercase of one character, as [`upper1`].
fn lower1(c: char) -> char {
    let mut u = c.to_lowercase();
    match (u.next(), u.next()) {
        (Some(x), None) => x,
        _ => c,
    }
}

// ================================================================== numbers

/// A number as read from text.
enum Num {
    Int(i64),
    Big(BigInt),
    Flt(f64),
}

/// Parse `s` as a number with the reader's number syntax (ISO 6.4.4: `12`,
/// `0x1F`, `0'a`, `1.5e3`, `1_000`, SWI's `1.0Inf`), with an optional sign
/// written right before the digits (`-12`, and SWI-Prolog's `+12`; not
/// `- 12`). With `layout`, leading layout characters are skipped (ISO
/// 8.16.7: `number_codes(X, " 12")`); like SWI-Prolog, comments are not.
/// Nothing may follow the number.
fn parse_number(s: &str, layout: bool) -> Option<Num> {
    let t = if layout {
        s.trim_start_matches(|c: char| c.is_whitespace())
    } else {
        s
    };
    let (neg, body) = match t.strip_prefix('-') {
        Some(r) => (true, r),
        None => (false, t.strip_prefix('+').unwrap_or(t)),
    };
    if !body.starts_with(|c: char| c.is_ascii_digit()) {
        return None;
    }
    let tok = Lexer::new(body, 0).next_token().ok()?;
    if tok.layout_before || tok.start != 0 || tok.end != body.len() {
        return None;
    }
    match tok.kind {
        TokenKind::Int(i) => Some(Num::Int(if neg { -i } else { i })),
        TokenKind::BigInt(b) => Some(Num::Big(if neg { -b } else { b })),
        TokenKind::Float(f) => Some(Num::Flt(if neg { -f } else { f })),
        _ => None,
    }
}

/// A parsed number as a cell.
fn num_cell(m: &mut Machine, n: Num) -> Cell {
    match n {
        Num::Int(i) => Cell::Int(i),
        Num::Big(b) => m.heap.int(b),
        Num::Flt(f) => Cell::Flt(f),
    }
}

/// ISO 8.16.7.3 e: text that is no number is
/// `syntax_error(illegal_number)`.
fn illegal_number() -> PrologError {
    PrologError::Syntax("illegal_number".to_string())
}

// ============================================================ reading terms

/// SWI-Prolog's name for a syntax error the reader describes in words
/// (`operator expected` is `operator_expected`), so that a program can
/// catch `error(syntax_error(operator_expected), _)` as in SWI-Prolog.
pub fn syntax_error_name(message: &str) -> String {
    match message {
        "unexpected end of clause" => "end_of_clause".to_string(),
        "illegal start of term" => "cannot_start_term".to_string(),
        "operator priority clash" => "operator_clash".to_string(),
        "unexpected end of file" => "end_of_file".to_string(),
        m => m.replace(' ', "_"),
    }
}

/// Read one term from `text` as `term_to_atom/2` and friends do: the term
/// may end with an end token or with the end of the text; what follows an
/// end token is ignored, as in SWI-Prolog. `None` when the text is only
/// layout (SWI-Prolog then gives `end_of_file`).
fn parse_term(m: &Machine, text: &str) -> PResult<Option<ReadTerm>> {
    let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner());
    let flags = m.db.read_flags();
    let syntax = |message: &str| PrologError::Syntax(syntax_error_name(message));
    match Reader::new(text).next_term(&ops, &flags) {
        Ok(t) => Ok(t),
        Err(ReadError::Syntax { message, .. }) => Err(syntax(&message)),
        Err(ReadError::Incomplete) => {
            // No end token: add one on a line of its own (after a possible
            // `%` comment), as SWI-Prolog reads text to its end.
            let closed = format!("{text}\n. ");
            match Reader::new(&closed).next_term(&ops, &flags) {
                Ok(t) => Ok(t),
                Err(ReadError::Syntax { message, .. }) => Err(syntax(&message)),
                Err(ReadError::Incomplete) => Err(syntax("unexpected end of file")),
            }
        }
    }
}

/// A term read from text, put on the heap: the term and its variables.
fn read_text(m: &mut Machine, text: &str) -> PResult<(Cell, Vec<Cell>, Option<ReadTerm>)> {
    match parse_term(m, text)? {
        None => Ok((Cell::Atom(atoms::END_OF_FILE), Vec::new(), None)),
        Some(rt) => {
            let mut vars = Vec::new();
            let t = copy::materialize(&mut m.heap, &rt.term, &mut vars);
            Ok((t, vars, Some(rt)))
        }
    }
}

/// `['X'=_A, ...]` for the named variables of a term read.
fn bindings(m: &mut Machine, names: &[(String, u32)], vars: &[Cell]) -> Cell {
    let mut items = Vec::with_capacity(names.len());
    for (n, i) in names {
        if let Some(&v) = vars.get(*i as usize) {
            let name = Cell::Atom(Atom::new(n));
            items.push(m.heap.compound(atoms::EQUALS, &[name, v]));
        }
    }
    m.heap.list(&items)
}

/// A term as `term_to_atom/2` and `term_string/2` write it: quoted, and
/// (unlike `writeq/1`, as in SWI-Prolog) without `numbervars`; by a writer
/// that Ctrl-C, a time limit and the memory limit stop
/// (`io::stoppable_text`).
fn term_text(m: &mut Machine, t: Cell) -> PResult<String> {
    super::io::stoppable_text(m, |m, stop| {
        let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner());
        let opts = WriteOptions {
            quoted: true,
            stop,
            ..WriteOptions::default()
        };
        let mut s = String::new();
        write_term(&m.heap, t, &opts, &ops, &mut s);
        s
    })
}

// ============================================================ ISO 8.16

/// `atom_length(+Atom, ?Length)`, ISO 8.16.1. Any text is accepted, as in
/// SWI-Prolog (`atom_length(123, 3)`); a negative length is ISO's
/// `domain_error(not_less_than_zero)` (SWI-Prolog fails).
fn atom_length(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    if iso(m) {
        // ISO 8.16.1.3: only an atom has an atom length.
        atomic_arg(m, args[0], "atom")?;
    }
    length_of(m, args, true)
}

/// `string_length(+String, ?Length)`: as `atom_length/2`; like SWI-Prolog
/// a negative length fails.
fn string_length(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    length_of(m, args, false)
}

fn length_of(m: &mut Machine, args: &[Cell], iso: bool) -> PResult<bool> {
    let t = text_arg(m, args[0], "text")?;
    let l = m.deref(args[1]);
    let n = t.chars().count() as i64;
    match l {
        Cell::Ref(_) => Ok(m.unify(l, Cell::Int(n))),
        Cell::Int(i) if i < 0 && iso => Err(PrologError::domain_err("not_less_than_zero", l)),
        Cell::Int(i) => Ok(i == n),
        Cell::Big(i) if iso && m.heap.big(i).sign() == num_bigint::Sign::Minus => {
            Err(PrologError::domain_err("not_less_than_zero", l))
        }
        Cell::Big(_) => Ok(false),
        _ => Err(PrologError::type_err("integer", l)),
    }
}

/// `atom_chars(?Atom, ?Chars)`, ISO 8.16.4.
fn atom_chars(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    text_list(m, args, true, Out::Atom)
}

/// `atom_codes(?Atom, ?Codes)`, ISO 8.16.5.
fn atom_codes(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    text_list(m, args, false, Out::Atom)
}

/// `string_chars(?String, ?Chars)`.
fn string_chars(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    text_list(m, args, true, Out::Str)
}

/// `string_codes(?String, ?Codes)`.
fn string_codes(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    text_list(m, args, false, Out::Str)
}

/// The four text/list conversions. When the text is bound its list is
/// built and unified (the atom predicates take atomic terms only, ISO
/// 8.16.4.3 b; the string ones any text); otherwise the list must be a
/// proper list of codes or characters.
fn text_list(m: &mut Machine, args: &[Cell], chars: bool, kind: Out) -> PResult<bool> {
    let a = m.deref(args[0]);
    if !matches!(a, Cell::Ref(_)) {
        let t = match kind {
            Out::Atom => atomic_arg(m, a, "atom")?,
            Out::Str => text_arg(m, a, "text")?,
        };
        if kind == Out::Atom {
            check_list(m, args[1])?;
        }
        let l = if chars {
            chars_cell(m, &t)
        } else {
            codes_cell(m, &t)
        };
        return Ok(m.unify(args[1], l));
    }
    let t = list_arg(m, args[1], chars)?;
    let c = out_cell(m, &t, kind)?;
    Ok(m.unify(a, c))
}

/// `char_code(?Char, ?Code)`, ISO 8.16.6.
fn char_code(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let c = m.deref(args[0]);
    let n = m.deref(args[1]);
    if !matches!(n, Cell::Ref(_) | Cell::Int(_) | Cell::Big(_)) {
        return Err(PrologError::type_err("integer", n));
    }
    match c {
        Cell::Ref(_) => {
            if let Cell::Ref(_) = n {
                return Err(PrologError::Instantiation);
            }
            let ch = code_char(n)?;
            Ok(m.unify(c, Cell::Atom(char_atom(ch))))
        }
        _ => {
            let ch = single_char(c).ok_or_else(|| PrologError::type_err("character", c))?;
            Ok(m.unify(n, Cell::Int(i64::from(u32::from(ch)))))
        }
    }
}

/// The state of `atom_concat/3` and friends enumerating the splits of a
/// text: the text and the byte offset of the next split.
struct SplitState {
    text: String,
    next: usize,
    kind: Out,
}

/// `atom_concat(?A, ?B, ?AB)`, ISO 8.16.2.
fn atom_concat(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    concat3(m, args, st, Concat::Atom)
}

/// `string_concat(?A, ?B, ?AB)`: strings out, any text in.
fn string_concat(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    concat3(m, args, st, Concat::Str)
}

/// `text_concat(?A, ?B, ?AB)`: as `atom_concat/3`, but the result is a
/// string when an input is (SWI-Prolog's documented behaviour).
fn text_concat(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    concat3(m, args, st, Concat::Text)
}

/// Which of the concatenations.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Concat {
    Atom,
    Str,
    Text,
}

fn concat3(m: &mut Machine, args: &[Cell], st: &mut State, how: Concat) -> PResult<bool> {
    if let Some(s) = st.take() {
        return match s.downcast::<SplitState>() {
            Ok(s) => split_next(m, args, *s, st),
            Err(_) => Ok(false),
        };
    }
    let text = |m: &Machine, c: Cell| -> PResult<String> {
        match how {
            Concat::Str => text_arg(m, c, "atomic"),
            Concat::Text if iso(m) => text_arg(m, c, "atomic"),
            _ => atomic_arg(m, c, "atomic"),
        }
    };
    let a = m.deref(args[0]);
    let b = m.deref(args[1]);
    let c = m.deref(args[2]);
    let av = matches!(a, Cell::Ref(_));
    let bv = matches!(b, Cell::Ref(_));
    let ta = if av { None } else { Some(text(m, a)?) };
    let tb = if bv { None } else { Some(text(m, b)?) };
    if let (Some(ta), Some(tb)) = (&ta, &tb) {
        if !matches!(c, Cell::Ref(_)) {
            let tc = text(m, c)?;
            return Ok(tc.len() == ta.len() + tb.len()
                && tc.starts_with(ta.as_str())
                && tc.ends_with(tb.as_str()));
        }
        let kind = match how {
            Concat::Atom => Out::Atom,
            Concat::Str => Out::Str,
            Concat::Text if matches!(a, Cell::Str(_)) || matches!(b, Cell::Str(_)) => Out::Str,
            Concat::Text => Out::Atom,
        };
        text_room(m, ta.len() + tb.len())?;
        let r = out_cell(m, &format!("{ta}{tb}"), kind)?;
        return Ok(m.unify(c, r));
    }
    if let Cell::Ref(_) = c {
        return Err(PrologError::Instantiation);
    }
    let tc = text(m, c)?;
    let kind = match how {
        Concat::Atom => Out::Atom,
        Concat::Str => Out::Str,
        Concat::Text if matches!(c, Cell::Str(_)) => Out::Str,
        Concat::Text => Out::Atom,
    };
    // One part known: the other is what remains of the whole.
    let rest = match (&ta, &tb) {
        (Some(ta), _) => Some((tc.strip_prefix(ta.as_str()), b)),
        (_, Some(tb)) => Some((tc.strip_suffix(tb.as_str()), a)),
        _ => None,
    };
    if let Some((rest, other)) = rest {
        return Ok(match rest {
            Some(rest) => {
                let r = out_cell(m, rest, kind)?;
                m.unify(other, r)
            }
            None => false,
        });
    }
    split_next(
        m,
        args,
        SplitState {
            text: tc,
            next: 0,
            kind,
        },
        st,
    )
}

/// The split of the text at `s.next`, leaving a state for the next one.
fn split_next(m: &mut Machine, args: &[Cell], mut s: SplitState, st: &mut State) -> PResult<bool> {
    let at = s.next;
    if at > s.text.len() || !s.text.is_char_boundary(at) {
        return Ok(false);
    }
    let (pre, post) = s.text.split_at(at);
    let x = out_cell(m, pre, s.kind)?;
    let y = out_cell(m, post, s.kind)?;
    if let Some(ch) = post.chars().next() {
        s.next = at + ch.len_utf8();
        *st = Some(Box::new(s));
    }
    Ok(m.unify(args[0], x) && m.unify(args[1], y))
}

// ------------------------------------------------------------- sub_atom/5

/// How `sub_atom/5` enumerates: the occurrences of a known sub-text, or
/// every (Before, Length) pair the bound arguments allow.
enum SubMode {
    /// Search for `sub` (`len` characters) from byte offset `from`.
    Search {
        sub: String,
        len: usize,
        from: usize,
    },
    /// Candidates in order of Before, then Length, from (`b`, `l`).
    Enum {
        bfix: Option<usize>,
        lfix: Option<usize>,
        afix: Option<usize>,
        b: usize,
        l: usize,
    },
}

/// The state of `sub_atom/5` and `sub_string/5`: the text, its character
/// offsets, where the enumeration stands and the answer found ahead.
struct SubState {
    text: String,
    offs: Vec<usize>,
    mode: SubMode,
    ahead: (usize, usize),
}

/// The next answer (Before, Length) of the enumeration, moving past it.
fn sub_next(text: &str, offs: &[usize], mode: &mut SubMode) -> Option<(usize, usize)> {
    let n = offs.len() - 1;
    match mode {
        SubMode::Search { sub, len, from } => {
            let at = *from + text.get(*from..)?.find(sub.as_str())?;
            // Occurrences may overlap: go on one character later (past the
            // end of the text after an empty match there).
            *from = at + text[at..].chars().next().map_or(1, char::len_utf8);
            let b = offs.binary_search(&at).ok()?;
            Some((b, *len))
        }
        SubMode::Enum {
            bfix,
            lfix,
            afix,
            b,
            l,
        } => loop {
            if let Some(bf) = *bfix {
                if *b < bf {
                    *b = bf;
                    *l = 0;
                } else if *b > bf {
                    return None;
                }
            }
            if *b > n {
                return None;
            }
            let room = n - *b;
            let (lo, hi) = match (*lfix, *afix) {
                (Some(lf), Some(af)) if lf.saturating_add(af) == room => (lf, lf),
                (Some(lf), None) => (lf, lf),
                (None, Some(af)) if af <= room => (room - af, room - af),
                (None, None) => (0, room),
                _ => (1, 0),
            };
            let cand = (*l).max(lo);
            if cand <= hi && cand <= room {
                *l = cand + 1;
                return Some((*b, cand));
            }
            *b += 1;
            *l = 0;
        },
    }
}

/// `sub_atom(+Atom, ?Before, ?Length, ?After, ?Sub)`, ISO 8.16.3.
fn sub_atom(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    sub5(m, args, st, Out::Atom)
}

/// `sub_string(+String, ?Before, ?Length, ?After, ?Sub)`.
fn sub_string(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    sub5(m, args, st, Out::Str)
}

fn sub5(m: &mut Machine, args: &[Cell], st: &mut State, kind: Out) -> PResult<bool> {
    let mut s = match st.take() {
        Some(s) => match s.downcast::<SubState>() {
            Ok(s) => *s,
            Err(_) => return Ok(false),
        },
        None => {
            let Some(mut s) = sub_start(m, args, kind)? else {
                return Ok(false);
            };
            match sub_next(&s.text, &s.offs, &mut s.mode) {
                Some(first) => s.ahead = first,
                None => return Ok(false),
            }
            s
        }
    };
    let (b, l) = s.ahead;
    let n = s.offs.len() - 1;
    let sub = s
        .text
        .get(s.offs[b]..s.offs[b + l])
        .unwrap_or("")
        .to_string();
    // Look one answer ahead, so that the last one leaves no choicepoint.
    if let Some(next) = sub_next(&s.text, &s.offs, &mut s.mode) {
        s.ahead = next;
        *st = Some(Box::new(s));
    }
    let subc = m.deref(args[4]);
    if let Cell::Ref(_) = subc {
        let c = out_cell(m, &sub, kind)?;
        if !m.unify(subc, c) {
            return Ok(false);
        }
    }
    Ok(m.unify(args[1], Cell::Int(b as i64))
        && m.unify(args[2], Cell::Int(l as i64))
        && m.unify(args[3], Cell::Int((n - b - l) as i64)))
}

/// Check the arguments of `sub_atom/5` and set up the enumeration; `None`
/// when there can be no answer.
fn sub_start(m: &mut Machine, args: &[Cell], kind: Out) -> PResult<Option<SubState>> {
    let what = match kind {
        Out::Atom => "atom",
        Out::Str => "string",
    };
    let t = m.deref(args[0]);
    let text = match kind {
        Out::Atom => atomic_arg(m, t, what)?,
        Out::Str => text_arg(m, t, what)?,
    };
    let bc = count_arg(m, args[1])?;
    let lc = count_arg(m, args[2])?;
    let ac = count_arg(m, args[3])?;
    let sc = m.deref(args[4]);
    let sub = match sc {
        Cell::Ref(_) => None,
        _ => Some(match kind {
            Out::Atom => atomic_arg(m, sc, what)?,
            Out::Str => text_arg(m, sc, what)?,
        }),
    };
    let fix = |c: Count| -> Option<Option<usize>> {
        match c {
            Count::Var => Some(None),
            Count::Val(v) => Some(Some(v)),
            Count::Huge => None,
        }
    };
    let (Some(bfix), Some(lfix), Some(afix)) = (fix(bc), fix(lc), fix(ac)) else {
        return Ok(None);
    };
    let offs = char_offsets(&text);
    let n = offs.len() - 1;
    let mode = match sub {
        Some(sub) => {
            let len = sub.chars().count();
            if lfix.is_some_and(|l| l != len) || len > n {
                return Ok(None);
            }
            // A known position makes the answer a single comparison.
            let at = match (bfix, afix) {
                (Some(b), _) => Some(b),
                (None, Some(a)) => match n.checked_sub(a.saturating_add(len)) {
                    Some(b) => Some(b),
                    None => return Ok(None),
                },
                (None, None) => None,
            };
            match at {
                Some(b) => {
                    if b.saturating_add(len) > n
                        || afix.is_some_and(|a| a.saturating_add(b).saturating_add(len) != n)
                        || text.get(offs[b]..offs[b + len]) != Some(sub.as_str())
                    {
                        return Ok(None);
                    }
                    SubMode::Enum {
                        bfix: Some(b),
                        lfix: Some(len),
                        afix: None,
                        b,
                        l: len,
                    }
                }
                None => SubMode::Search { sub, len, from: 0 },
            }
        }
        None => {
            // Before and Length and After add up to the length: two of them
            // fix the third.
            let bfix = match (bfix, lfix, afix) {
                (None, Some(l), Some(a)) => match n.checked_sub(l.saturating_add(a)) {
                    Some(b) => Some(b),
                    None => return Ok(None),
                },
                (b, _, _) => b,
            };
            SubMode::Enum {
                bfix,
                lfix,
                afix,
                b: 0,
                l: 0,
            }
        }
    };
    Ok(Some(SubState {
        text,
        offs,
        mode,
        ahead: (0, 0),
    }))
}

/// `number_codes(?Number, ?Codes)`, ISO 8.16.8.
fn number_codes(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    number_list(m, args, false)
}

/// `number_chars(?Number, ?Chars)`, ISO 8.16.7.
fn number_chars(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    number_list(m, args, true)
}

/// ISO 8.16.7: when the list is complete it is parsed (and the number
/// compared by unification: `number_chars(3, [' ', '3'])` holds); a
/// partial list is built from the number.
fn number_list(m: &mut Machine, args: &[Cell], chars: bool) -> PResult<bool> {
    let n = m.deref(args[0]);
    if !matches!(n, Cell::Ref(_)) && !n.is_number() {
        return Err(PrologError::type_err("number", n));
    }
    let complete = match list_items(m, args[1]) {
        _ if matches!(m.deref(args[1]), Cell::Str(_)) => true,
        ListShape::Not => return Err(PrologError::type_err("list", m.deref(args[1]))),
        ListShape::Partial => false,
        ListShape::Proper(items) => !items.iter().any(|&e| matches!(m.deref(e), Cell::Ref(_))),
    };
    if complete {
        let t = list_arg(m, args[1], chars)?;
        let v = parse_number(&t, true).ok_or_else(illegal_number)?;
        let c = num_cell(m, v);
        return Ok(m.unify(n, c));
    }
    if let Cell::Ref(_) = n {
        return Err(PrologError::Instantiation);
    }
    let t = number_text(m, n).unwrap_or_default();
    let l = if chars {
        chars_cell(m, &t)
    } else {
        codes_cell(m, &t)
    };
    Ok(m.unify(args[1], l))
}

// ======================================================== SWI conversions

/// `atom_number(?Atom, ?Number)`: SWI-Prolog's; fails when Atom is not the
/// text of a number (no layout allowed around it).
fn atom_number(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let a = m.deref(args[0]);
    let n = m.deref(args[1]);
    match a {
        Cell::Ref(_) => match n {
            Cell::Ref(_) => Err(PrologError::Instantiation),
            _ if n.is_number() => {
                let t = number_text(m, n).unwrap_or_default();
                let t = m.new_atom(&t)?;
                Ok(m.unify(a, Cell::Atom(t)))
            }
            _ => Err(PrologError::type_err("number", n)),
        },
        Cell::Atom(x) => atom_number_text(m, x.name(), n),
        Cell::Str(i) => {
            let t = m.heap.string(i).to_string();
            atom_number_text(m, &t, n)
        }
        _ => Err(PrologError::type_err("atom", a)),
    }
}

fn atom_number_text(m: &mut Machine, t: &str, n: Cell) -> PResult<bool> {
    match parse_number(t, false) {
        Some(v) => {
            let c = num_cell(m, v);
            Ok(m.unify(n, c))
        }
        None => Ok(false),
    }
}

/// `atom_string(?Atom, ?String)`.
fn atom_string(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    convert2(
        m,
        args[0],
        args[1],
        ("atom", Out::Atom),
        ("string", Out::Str),
    )
}

/// `string_to_atom(?String, ?Atom)`.
fn string_to_atom(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    convert2(
        m,
        args[0],
        args[1],
        ("string", Out::Str),
        ("atom", Out::Atom),
    )
}

/// Text in one of two forms: from whichever side is bound to the other;
/// when both are, their texts are compared.
fn convert2(m: &mut Machine, x: Cell, y: Cell, xs: (&str, Out), ys: (&str, Out)) -> PResult<bool> {
    let x = m.deref(x);
    if !matches!(x, Cell::Ref(_)) {
        let t = text_arg(m, x, xs.0)?;
        let y = m.deref(y);
        if !matches!(y, Cell::Ref(_)) {
            return Ok(text_arg(m, y, ys.0)? == t);
        }
        return unify_text(m, y, &t, ys.1);
    }
    let y = m.deref(y);
    if let Cell::Ref(_) = y {
        return Err(PrologError::Instantiation);
    }
    let t = text_arg(m, y, ys.0)?;
    unify_text(m, x, &t, xs.1)
}

/// `number_string(?Number, ?String)`: as SWI-Prolog documents it, layout
/// around the number is ignored and text that is no number fails.
fn number_string(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let n = m.deref(args[0]);
    let s = m.deref(args[1]);
    if !matches!(s, Cell::Ref(_)) {
        let t = text_arg(m, s, "string")?;
        return match parse_number(t.trim(), false) {
            Some(v) => {
                let c = num_cell(m, v);
                Ok(m.unify(n, c))
            }
            None => Ok(false),
        };
    }
    match n {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        _ if n.is_number() => {
            let t = number_text(m, n).unwrap_or_default();
            let c = new_string(m, &t);
            Ok(m.unify(s, c))
        }
        _ => Err(PrologError::type_err("number", n)),
    }
}

/// `term_to_atom(?Term, ?Atom)`: parse Atom when it is bound, else write
/// Term quoted.
fn term_to_atom(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    term_text2(m, args, Out::Atom)
}

/// `term_string(?Term, ?String)`.
fn term_string(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    term_text2(m, args, Out::Str)
}

fn term_text2(m: &mut Machine, args: &[Cell], kind: Out) -> PResult<bool> {
    let a = m.deref(args[1]);
    if !matches!(a, Cell::Ref(_)) {
        let text = text_arg(m, a, "text")?;
        let (t, _, _) = read_text(m, &text)?;
        return Ok(m.unify(args[0], t));
    }
    let s = term_text(m, args[0])?;
    let c = out_cell(m, &s, kind)?;
    Ok(m.unify(a, c))
}

/// `atom_to_term(+Atom, -Term, -Bindings)`: Bindings is `['X'=X, ...]`.
fn atom_to_term(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let text = text_arg(m, args[0], "text")?;
    let (t, vars, rt) = read_text(m, &text)?;
    let names = rt.map(|r| r.var_names).unwrap_or_default();
    let b = bindings(m, &names, &vars);
    Ok(m.unify(args[1], t) && m.unify(args[2], b))
}

/// `read_term_from_atom(+Atom, -Term, +Options)`: the options
/// `variable_names/1`, `variables/1` and `singletons/1` of `read_term/2`
/// are filled in; others are ignored.
fn read_term_from_atom(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let text = text_arg(m, args[0], "text")?;
    let (t, vars, rt) = read_text(m, &text)?;
    if !m.unify(args[1], t) {
        return Ok(false);
    }
    let ListShape::Proper(opts) = list_items(m, args[2]) else {
        return Ok(true);
    };
    for o in opts {
        let o = m.deref(o);
        let Some((name, 1, a)) = m.heap.functor_of(o) else {
            continue;
        };
        let v = match name.name() {
            "variable_names" => {
                let names = rt.as_ref().map(|r| r.var_names.clone()).unwrap_or_default();
                bindings(m, &names, &vars)
            }
            "singletons" => {
                let names = rt
                    .as_ref()
                    .map(|r| r.singletons.clone())
                    .unwrap_or_default();
                bindings(m, &names, &vars)
            }
            "variables" => m.heap.list(&vars),
            _ => continue,
        };
        let arg = m.heap.cell(a);
        if !m.unify(arg, v) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// `upcase_atom(+Any, -Upper)`.
fn upcase_atom(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    case_convert(m, args, upper1, Out::Atom)
}

/// `downcase_atom(+Any, -Lower)`.
fn downcase_atom(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    case_convert(m, args, lower1, Out::Atom)
}

/// `string_upper(+String, -Upper)`.
fn string_upper(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    case_convert(m, args, upper1, Out::Str)
}

/// `string_lower(+String, -Lower)`.
fn string_lower(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    case_convert(m, args, lower1, Out::Str)
}

/// Case conversion character by character (SWI-Prolog's `towupper()`).
/// The atom versions take atomic input and raise `type_error(atom, U)` for
/// a compound output, as SWI-Prolog does.
fn case_convert(m: &mut Machine, args: &[Cell], f: fn(char) -> char, kind: Out) -> PResult<bool> {
    let t = match kind {
        Out::Atom => atomic_text(m, args[0], "atomic")?,
        Out::Str => text_arg(m, args[0], "atomic")?,
    };
    let r: String = t.chars().map(f).collect();
    let u = m.deref(args[1]);
    if kind == Out::Atom && u.is_compound() {
        return Err(PrologError::type_err("atom", u));
    }
    unify_text(m, u, &r, kind)
}

/// `atomic_list_concat(+List, -Atom)`.
fn atomic_list_concat2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let items = match list_items(m, args[0]) {
        ListShape::Partial => return Err(PrologError::Instantiation),
        ListShape::Not => return Err(PrologError::type_err("list", m.deref(args[0]))),
        ListShape::Proper(items) => items,
    };
    let mut s = String::new();
    let room = room(m);
    for e in items {
        s.push_str(&text_arg(m, e, "text")?);
        fits(s.len(), room)?;
    }
    unify_text(m, args[1], &s, Out::Atom)
}

/// `atomic_list_concat(?List, +Separator, ?Atom)`: join List with the
/// separator; when List is not a list of bound elements, split Atom at each
/// separator (SWI-Prolog's split mode: `atomic_list_concat(L, -, 'a-b')`
/// gives `[a,b]`).
fn atomic_list_concat3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let sep_c = m.deref(args[1]);
    let sep = text_arg(m, sep_c, "text")?;
    let items = match list_items(m, args[0]) {
        ListShape::Not => return Err(PrologError::type_err("list", m.deref(args[0]))),
        ListShape::Partial => None,
        ListShape::Proper(items) => {
            if items.iter().any(|&e| matches!(m.deref(e), Cell::Ref(_))) {
                None
            } else {
                Some(items)
            }
        }
    };
    if let Some(items) = items {
        let mut s = String::new();
        let room = room(m);
        for (i, e) in items.into_iter().enumerate() {
            if i > 0 {
                s.push_str(&sep);
            }
            s.push_str(&text_arg(m, e, "text")?);
            fits(s.len(), room)?;
        }
        return unify_text(m, args[2], &s, Out::Atom);
    }
    let full_c = m.deref(args[2]);
    if let Cell::Ref(_) = full_c {
        return Err(PrologError::Instantiation);
    }
    let full = text_arg(m, full_c, "atomic")?;
    if sep.is_empty() {
        return Err(PrologError::domain_err("non_empty_atom", sep_c));
    }
    let parts: Vec<Cell> = full
        .split(sep.as_str())
        .map(|p| Cell::Atom(Atom::new(p)))
        .collect();
    let l = m.heap.list(&parts);
    Ok(m.unify(args[0], l))
}

/// Text for `split_string/4`: like SWI-Prolog, a number is no text here.
fn split_text_arg(m: &Machine, c: Cell) -> PResult<String> {
    let c = m.deref(c);
    if c.is_number() {
        return Err(PrologError::type_err("text", c));
    }
    text_arg(m, c, "text")
}

/// `split_string(+String, +SepChars, +PadChars, -SubStrings)`, exactly
/// SWI-Prolog's algorithm (see [`split_fields`]).
fn split_string(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let s = split_text_arg(m, args[0])?;
    let sep = split_text_arg(m, args[1])?;
    let pad = split_text_arg(m, args[2])?;
    let parts = split_fields(&s, &sep, &pad);
    let cells: Vec<Cell> = parts.iter().map(|p| new_string(m, p)).collect();
    let l = m.heap.list(&cells);
    Ok(m.unify(args[3], l))
}

/// The fields of `split_string/4`, as SWI-Prolog computes them: pad
/// characters are skipped at the end of the string and before each field,
/// the field ends at the next separator, and pad characters before that
/// separator are dropped. Skipping the padding before a field may run over
/// separators that are pad characters too, so that runs of them count as
/// one (`split_string("/home//jan", "/", "/", ["home", "jan"])`); but right
/// after a separator that is no pad character, a separator ends an empty
/// field (`split_string("x  a", "x ", " ", ["", "", "a"])`).
fn split_fields<'a>(s: &'a str, sep: &str, pad: &str) -> Vec<&'a str> {
    let chars: Vec<(usize, char)> = s.char_indices().collect();
    let at = |i: usize| chars.get(i).map_or(s.len(), |&(b, _)| b);
    let is_pad = |i: usize| chars.get(i).is_some_and(|&(_, c)| pad.contains(c));
    let is_sep = |i: usize| chars.get(i).is_some_and(|&(_, c)| sep.contains(c));
    let mut end = chars.len();
    while end > 0 && is_pad(end - 1) {
        end -= 1;
    }
    let mut out = Vec::new();
    let mut i = 0;
    let mut skip_padding = true;
    loop {
        if skip_padding {
            while i < end && is_pad(i) {
                i += 1;
            }
            if i == end {
                out.push("");
                break;
            }
        }
        let first = i;
        while i < end && !is_sep(i) {
            i += 1;
        }
        let sep_at = i;
        while i > first && is_pad(i - 1) {
            i -= 1;
        }
        out.push(&s[at(first)..at(i)]);
        if sep_at == end {
            break;
        }
        i = sep_at + 1;
        skip_padding = is_pad(sep_at) || !is_sep(sep_at + 1);
    }
    out
}

/// `string_code(?Index, +String, ?Code)`: the code at 1-based Index;
/// fails out of range (0 included), as SWI-Prolog does, and enumerates the
/// characters when Index is unbound.
fn string_code(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    let (s, idx, k) = match st.take().map(|b| b.downcast::<(String, usize, usize)>()) {
        Some(Ok(b)) => *b,
        Some(Err(_)) => return Ok(false),
        None => {
            let i = m.deref(args[0]);
            let idx = match i {
                Cell::Ref(_) => None,
                Cell::Int(k) if k < 0 => {
                    return Err(PrologError::domain_err("not_less_than_zero", i))
                }
                Cell::Int(k) => Some(usize::try_from(k).unwrap_or(usize::MAX)),
                Cell::Big(_) => Some(usize::MAX),
                _ => return Err(PrologError::type_err("integer", i)),
            };
            let s = text_arg(m, args[1], "text")?;
            match idx {
                Some(k) => {
                    let c = k.checked_sub(1).and_then(|k| s.chars().nth(k));
                    return Ok(match c {
                        Some(c) => m.unify(args[2], Cell::Int(i64::from(u32::from(c)))),
                        None => false,
                    });
                }
                None => (s, 0, 1),
            }
        }
    };
    // Enumerating: `idx` is the byte offset of the `k`-th character.
    let Some(c) = s.get(idx..).and_then(|r| r.chars().next()) else {
        return Ok(false);
    };
    let next = idx + c.len_utf8();
    if next < s.len() {
        *st = Some(Box::new((s, next, k + 1)));
    }
    Ok(m.unify(args[0], Cell::Int(k as i64))
        && m.unify(args[2], Cell::Int(i64::from(u32::from(c)))))
}

// ===================================================== char_type/code_type

/// The character classes of `char_type/2`, in SWI-Prolog's enumeration
/// order.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Ct {
    Alnum,
    Alpha,
    Csym,
    Csymf,
    VarStart,
    AtomStart,
    IdContinue,
    Symbol,
    Decimal,
    DecimalW,
    Ascii,
    White,
    Cntrl,
    Digit,
    Print,
    Space,
    EndOfLine,
    Newline,
    Graph,
    Lower,
    Upper,
    Punct,
    Period,
    Quote,
    LowerU,
    UpperL,
    ToLower,
    ToUpper,
    Paren,
    DigitW,
    XdigitW,
    EndOfFile,
}

/// Name, arity and class, in SWI-Prolog's enumeration order (its table
/// lists `csymf` twice, so `char_type(a, T)` gives it twice, and so do we).
const CTYPES: &[(&str, u32, Ct)] = &[
    ("alnum", 0, Ct::Alnum),
    ("alpha", 0, Ct::Alpha),
    ("csym", 0, Ct::Csym),
    ("csymf", 0, Ct::Csymf),
    ("prolog_var_start", 0, Ct::VarStart),
    ("prolog_atom_start", 0, Ct::AtomStart),
    ("prolog_identifier_continue", 0, Ct::IdContinue),
    ("decimal", 0, Ct::Decimal),
    ("decimal", 1, Ct::DecimalW),
    ("prolog_symbol", 0, Ct::Symbol),
    ("csymf", 0, Ct::Csymf),
    ("ascii", 0, Ct::Ascii),
    ("white", 0, Ct::White),
    ("cntrl", 0, Ct::Cntrl),
    ("digit", 0, Ct::Digit),
    ("print", 0, Ct::Print),
    ("graph", 0, Ct::Graph),
    ("lower", 0, Ct::Lower),
    ("upper", 0, Ct::Upper),
    ("punct", 0, Ct::Punct),
    ("space", 0, Ct::Space),
    ("end_of_file", 0, Ct::EndOfFile),
    ("end_of_line", 0, Ct::EndOfLine),
    ("newline", 0, Ct::Newline),
    ("period", 0, Ct::Period),
    ("quote", 0, Ct::Quote),
    ("lower", 1, Ct::LowerU),
    ("upper", 1, Ct::UpperL),
    ("to_lower", 1, Ct::ToLower),
    ("to_upper", 1, Ct::ToUpper),
    ("paren", 1, Ct::Paren),
    ("digit", 1, Ct::DigitW),
    ("xdigit", 1, Ct::XdigitW),
];

/// Is the argument of the class a character (rather than a weight)?
fn ct_char_arg(ct: Ct) -> bool {
    matches!(
        ct,
        Ct::LowerU | Ct::UpperL | Ct::ToLower | Ct::ToUpper | Ct::Paren
    )
}

/// The zeros of the Unicode decimal digits (category Nd): each begins a
/// run of ten digits.
const DECIMAL_ZEROS: &[u32] = &[
    0x30, 0x660, 0x6f0, 0x7c0, 0x966, 0x9e6, 0xa66, 0xae6, 0xb66, 0xbe6, 0xc66, 0xce6, 0xd66,
    0xde6, 0xe50, 0xed0, 0xf20, 0x1040, 0x1090, 0x17e0, 0x1810, 0x1946, 0x19d0, 0x1a80, 0x1a90,
    0x1b50, 0x1bb0, 0x1c40, 0x1c50, 0xa620, 0xa8d0, 0xa900, 0xa9d0, 0xa9f0, 0xaa50, 0xabf0, 0xff10,
    0x104a0, 0x10d30, 0x11066, 0x110f0, 0x11136, 0x111d0, 0x112f0, 0x11450, 0x114d0, 0x11650,
    0x116c0, 0x11730, 0x118e0, 0x11950, 0x11c50, 0x11d50, 0x11da0, 0x16a60, 0x16ac0, 0x16b50,
    0x1d7ce, 0x1d7d8, 0x1d7e2, 0x1d7ec, 0x1d7f6, 0x1e140, 0x1e2f0, 0x1e950, 0x1fbf0,
];

/// The decimal weight of a character, if it is a decimal digit, as
/// SWI-Prolog gives it (which weighs the zeros of two runs of mathematical
/// digits, U+1D7D8 and U+1D7EC, 10; we do the same).
fn decimal_weight(c: char) -> Option<i64> {
    let c = u32::from(c);
    let i = DECIMAL_ZEROS.partition_point(|&z| z <= c);
    let z = *DECIMAL_ZEROS.get(i.checked_sub(1)?)?;
    match c - z {
        0 if z == 0x1d7d8 || z == 0x1d7ec => Some(10),
        w if w < 10 => Some(i64::from(w)),
        _ => None,
    }
}

/// Does the class hold for `code` (a character code, or -1 for end of
/// file)? `Some(None)` for a class without argument, `Some(Some(v))` with
/// the argument's value (a code, or a weight).
fn ct_eval(ct: Ct, code: i64) -> Option<Option<i64>> {
    if code == -1 {
        return (ct == Ct::EndOfFile).then_some(None);
    }
    let c = u32::try_from(code).ok().and_then(char::from_u32)?;
    let code_of = |c: char| i64::from(u32::from(c));
    let yes = |b: bool| b.then_some(None);
    match ct {
        Ct::Alnum => yes(c.is_alphanumeric()),
        // `iswalpha()` takes the decimal digits of other scripts as letters.
        Ct::Alpha => yes(c.is_alphabetic() || (!c.is_ascii() && decimal_weight(c).is_some())),
        Ct::Csym | Ct::IdContinue => yes(c.is_alphanumeric() || c == '_'),
        Ct::Csymf => yes(c == '_' || ct_eval(Ct::Alpha, code).is_some()),
        Ct::VarStart => yes(c.is_uppercase() || c == '_'),
        Ct::AtomStart => yes(c.is_alphabetic() && !c.is_uppercase()),
        Ct::Symbol => yes(is_symbol_char(c)),
        Ct::Digit => yes(c.is_ascii_digit()),
        Ct::DigitW => c.to_digit(10).map(|d| Some(i64::from(d))),
        Ct::Decimal => yes(decimal_weight(c).is_some()),
        Ct::DecimalW => decimal_weight(c).map(Some),
        Ct::Ascii => yes(c.is_ascii()),
        Ct::White => yes(c == ' ' || c == '\t'),
        Ct::Cntrl => yes(c.is_control()),
        Ct::Print => yes(!c.is_control()),
        // `iswspace()`: Unicode white space except the no-break spaces.
        Ct::Space => {
            yes(c.is_whitespace() && !matches!(c, '\u{85}' | '\u{a0}' | '\u{2007}' | '\u{202f}'))
        }
        Ct::EndOfLine => yes(('\n'..='\r').contains(&c)),
        Ct::Newline => yes(c == '\n'),
        Ct::Graph => yes(!c.is_control() && !c.is_whitespace()),
        Ct::Lower => yes(c.is_lowercase()),
        Ct::Upper => yes(c.is_uppercase()),
        Ct::Punct => yes(!c.is_control() && !c.is_whitespace() && !c.is_alphanumeric()),
        Ct::Period => yes(matches!(c, '.' | '!' | '?')),
        Ct::Quote => yes(matches!(c, '\'' | '"' | '`')),
        Ct::LowerU => c.is_lowercase().then(|| Some(code_of(upper1(c)))),
        Ct::UpperL => c.is_uppercase().then(|| Some(code_of(lower1(c)))),
        // SWI-Prolog's `to_lower(U)`: U is the uppercase of the character
        // (and `to_upper(L)` its lowercase): the names say that the
        // character is what U converts to.
        Ct::ToLower => Some(Some(code_of(upper1(c)))),
        Ct::ToUpper => Some(Some(code_of(lower1(c)))),
        Ct::Paren => match c {
            '(' => Some(Some(code_of(')'))),
            '[' => Some(Some(code_of(']'))),
            '{' => Some(Some(code_of('}'))),
            _ => None,
        },
        Ct::XdigitW => c.to_digit(16).map(|d| Some(i64::from(d))),
        Ct::EndOfFile => None,
    }
}

/// The character argument of `char_type/2` or `code_type/2`: unbound, or a
/// code (both predicates take a character or a code, as SWI-Prolog does;
/// -1 is end of file).
fn ct_char(m: &Machine, c: Cell) -> PResult<Option<i64>> {
    let c = m.deref(c);
    match c {
        Cell::Ref(_) => Ok(None),
        Cell::Int(i) if i == -1 || code_char(c).is_ok() => Ok(Some(i)),
        // SWI-Prolog: below -1 is no character, above the last code point
        // is out of the character domain.
        Cell::Int(i) if i < -1 => Err(PrologError::type_err("character", c)),
        Cell::Int(_) => Err(PrologError::domain_err("character", c)),
        Cell::Big(i) if m.heap.big(i).sign() == num_bigint::Sign::Minus => {
            Err(PrologError::type_err("character", c))
        }
        Cell::Big(_) => Err(PrologError::domain_err("character", c)),
        _ => {
            let ch = match c {
                Cell::Str(i) => only_char(m.heap.string(i)),
                _ => single_char(c),
            };
            ch.map(|ch| Some(i64::from(u32::from(ch))))
                .ok_or_else(|| PrologError::type_err("character", c))
        }
    }
}

/// A class term: the class and its argument cell (for classes with one).
fn ct_parse(m: &Machine, t: Cell) -> PResult<Option<(Ct, Option<Cell>)>> {
    let t = m.deref(t);
    let (name, arity, arg) = match t {
        Cell::Ref(_) => return Ok(None),
        Cell::Atom(a) => (a, 0, None),
        Cell::Cmp(_) => match m.heap.functor_of(t) {
            Some((f, 1, a)) => (f, 1, Some(m.heap.cell(a))),
            _ => return Err(PrologError::type_err("char_type", t)),
        },
        _ => return Err(PrologError::type_err("char_type", t)),
    };
    let ct = CTYPES
        .iter()
        .find(|(n, a, _)| *a == arity && *n == name.name())
        .map(|(_, _, ct)| *ct)
        .ok_or_else(|| PrologError::type_err("char_type", t))?;
    if let Some(a) = arg {
        // A bound character argument must be a character (or a code).
        let a = m.deref(a);
        if ct_char_arg(ct) && !matches!(a, Cell::Ref(_)) {
            ct_char(m, a)?;
        }
    }
    Ok(Some((ct, arg)))
}

/// Does the computed argument value `v` match the argument cell (without
/// binding it)?
fn ct_arg_matches(m: &Machine, ct: Cell, v: i64, is_char: bool) -> bool {
    let a = m.deref(ct);
    match a {
        Cell::Ref(_) => true,
        Cell::Int(i) => i == v,
        _ if is_char => single_char(a).is_some_and(|c| i64::from(u32::from(c)) == v),
        _ => false,
    }
}

/// The class holds for `code` with argument cell `arg`, checked without
/// binding anything.
fn ct_holds(m: &Machine, ct: Ct, arg: Option<Cell>, code: i64) -> bool {
    match (ct_eval(ct, code), arg) {
        (Some(None), None) => true,
        (Some(Some(v)), Some(a)) => ct_arg_matches(m, a, v, ct_char_arg(ct)),
        _ => false,
    }
}

/// A code as the kind of character term the predicate uses.
fn ct_out(code: i64, codes: bool) -> Cell {
    if codes || code < 0 {
        return Cell::Int(code);
    }
    match u32::try_from(code).ok().and_then(char::from_u32) {
        Some(c) => Cell::Atom(char_atom(c)),
        None => Cell::Int(code),
    }
}

/// Bind the class argument for `code` (the class is known to hold).
fn ct_bind(m: &mut Machine, ct: Ct, arg: Option<Cell>, code: i64, codes: bool) -> bool {
    match (ct_eval(ct, code), arg) {
        (Some(Some(v)), Some(a)) => {
            let a = m.deref(a);
            if let Cell::Ref(_) = a {
                let c = if ct_char_arg(ct) {
                    ct_out(v, codes)
                } else {
                    Cell::Int(v)
                };
                m.unify(a, c)
            } else {
                true
            }
        }
        (Some(None), None) => true,
        _ => false,
    }
}

/// The state of `char_type/2` enumerating.
enum CtState {
    /// Classes of a known character, from this index of [`CTYPES`].
    Types(usize),
    /// Characters from this code on (already known to be an answer).
    Codes(i64),
}

/// `char_type(?Char, ?Type)`.
fn char_type(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    ctype(m, args, st, false)
}

/// `code_type(?Code, ?Type)`.
fn code_type(m: &mut Machine, args: &[Cell], st: &mut State) -> PResult<bool> {
    ctype(m, args, st, true)
}

/// The last code point.
const MAX_CODE: i64 = 0x10ffff;

/// The first answer code at or after `from` for the class.
fn ct_scan(m: &Machine, ct: Ct, arg: Option<Cell>, from: i64, codes: bool) -> Option<i64> {
    let start = if codes { from } else { from.max(0) };
    (start..=MAX_CODE).find(|&c| ct_holds(m, ct, arg, c))
}

/// The character a class argument names, for the classes that have such
/// a reverse mapping in SWI-Prolog: `lower(U)` is the lowercase of an
/// uppercase U, `to_lower(U)` the lowercase of U, `paren(C)` the opening
/// bracket of C, `digit(W)` and `xdigit(W)` the (lowercase) digit of
/// weight W. `None` when there is no such character; `Some(None)` for the
/// classes without a reverse mapping.
fn ct_reverse(ct: Ct, v: i64) -> Option<Option<i64>> {
    let ch = u32::try_from(v).ok().and_then(char::from_u32);
    let code_of = |c: char| Some(Some(i64::from(u32::from(c))));
    match ct {
        Ct::LowerU => ch
            .filter(|c| c.is_uppercase())
            .and_then(|c| code_of(lower1(c))),
        Ct::UpperL => ch
            .filter(|c| c.is_lowercase())
            .and_then(|c| code_of(upper1(c))),
        Ct::ToLower => ch.and_then(|c| code_of(lower1(c))),
        Ct::ToUpper => ch.and_then(|c| code_of(upper1(c))),
        Ct::Paren => match ch? {
            ')' => code_of('('),
            ']' => code_of('['),
            '}' => code_of('{'),
            _ => None,
        },
        Ct::DigitW if (0..10).contains(&v) => u32::try_from(v)
            .ok()
            .and_then(|w| char::from_digit(w, 10))
            .and_then(code_of),
        Ct::XdigitW if (0..16).contains(&v) => u32::try_from(v)
            .ok()
            .and_then(|w| char::from_digit(w, 16))
            .and_then(code_of),
        Ct::DigitW | Ct::XdigitW => None,
        _ => Some(None),
    }
}

/// The value of a bound class argument: a code or weight (an integer) or a
/// character. `None` if it is unbound or neither.
fn ct_arg_value(m: &Machine, arg: Option<Cell>) -> Option<i64> {
    let a = m.deref(arg?);
    match a {
        Cell::Int(i) => Some(i),
        _ => single_char(a).map(|c| i64::from(u32::from(c))),
    }
}

fn ctype(m: &mut Machine, args: &[Cell], st: &mut State, codes: bool) -> PResult<bool> {
    let prev = match st.take() {
        Some(s) => match s.downcast::<CtState>() {
            Ok(s) => Some(*s),
            Err(_) => return Ok(false),
        },
        None => None,
    };
    let ch = ct_char(m, args[0])?;
    let ty = ct_parse(m, args[1])?;
    match (ch, ty) {
        (None, None) => Err(PrologError::Instantiation),
        (Some(code), Some((ct, arg))) => match ct_eval(ct, code) {
            None => Ok(false),
            Some(None) => Ok(true),
            Some(Some(v)) => {
                if arg.is_some_and(|a| ct_arg_matches(m, a, v, ct_char_arg(ct))) {
                    return Ok(ct_bind(m, ct, arg, code, codes));
                }
                // SWI-Prolog tries the other way round: `char_type(a,
                // to_lower(a))` holds because `a` is the lowercase of `a`.
                Ok(ct_arg_value(m, arg)
                    .and_then(|v| ct_reverse(ct, v))
                    .is_some_and(|r| r == Some(code)))
            }
        },
        (Some(code), None) => {
            let from = match prev {
                Some(CtState::Types(i)) => i,
                _ => 0,
            };
            let holds = |i: usize| ct_eval(CTYPES[i].2, code).is_some();
            let Some(i) = (from..CTYPES.len()).find(|&i| holds(i)) else {
                return Ok(false);
            };
            if let Some(j) = (i + 1..CTYPES.len()).find(|&j| holds(j)) {
                *st = Some(Box::new(CtState::Types(j)));
            }
            let (name, arity, ct) = CTYPES[i];
            let t = match (arity, ct_eval(ct, code)) {
                (1, Some(Some(v))) => {
                    let a = if ct_char_arg(ct) {
                        ct_out(v, codes)
                    } else {
                        Cell::Int(v)
                    };
                    m.heap.compound(Atom::new(name), &[a])
                }
                _ => Cell::Atom(Atom::new(name)),
            };
            Ok(m.unify(args[1], t))
        }
        (None, Some((ct, arg))) => {
            let code = match prev {
                Some(CtState::Codes(c)) => c,
                Some(CtState::Types(_)) => return Ok(false),
                None => {
                    // A bound argument that names the character gives it
                    // at once (`char_type(X, upper(a))` is `'A'`).
                    if let Some(a) = arg.filter(|&a| !matches!(m.deref(a), Cell::Ref(_))) {
                        let r = match ct_arg_value(m, Some(a)) {
                            Some(v) => ct_reverse(ct, v),
                            None if ct == Ct::DecimalW => Some(None),
                            None => return Err(PrologError::type_err("character", m.deref(a))),
                        };
                        match r {
                            None => return Ok(false),
                            Some(Some(c)) => {
                                let c = ct_out(c, codes);
                                return Ok(m.unify(args[0], c));
                            }
                            Some(None) => {}
                        }
                    }
                    match ct_scan(m, ct, arg, -1, codes) {
                        Some(c) => c,
                        None => return Ok(false),
                    }
                }
            };
            if let Some(next) = ct_scan(m, ct, arg, code + 1, codes) {
                *st = Some(Box::new(CtState::Codes(next)));
            }
            let c = ct_out(code, codes);
            Ok(m.unify(args[0], c) && ct_bind(m, ct, arg, code, codes))
        }
    }
}

// ==================================================================== table

/// This file's table.
pub const ATOMS: &[Builtin] = &[
    builtin!(
        "atom_length",
        2,
        Det(atom_length),
        "+text, ?integer",
        "Length is the number of characters of Atom (any text).",
        true
    ),
    builtin!(
        "atom_chars",
        2,
        Det(atom_chars),
        "?atom, ?list",
        "Chars is the list of one-character atoms of Atom.",
        true
    ),
    builtin!(
        "atom_codes",
        2,
        Det(atom_codes),
        "?atom, ?list",
        "Codes is the list of character codes of Atom.",
        true
    ),
    builtin!(
        "char_code",
        2,
        Det(char_code),
        "?character, ?integer",
        "Code is the character code of the one-character atom Char.",
        true
    ),
    builtin!(
        "atom_concat",
        3,
        NonDet(atom_concat),
        "?atomic, ?atomic, ?atomic",
        "AB is A followed by B; enumerates the splits of AB when A and B are unbound.",
        true
    ),
    builtin!(
        "sub_atom",
        5,
        NonDet(sub_atom),
        "+atom, ?integer, ?integer, ?integer, ?atom",
        "Sub is the part of Atom after Before characters, Length long, with After left.",
        true
    ),
    builtin!(
        "number_codes",
        2,
        Det(number_codes),
        "?number, ?list",
        "Codes is the text of Number as character codes (parsed when complete).",
        true
    ),
    builtin!(
        "number_chars",
        2,
        Det(number_chars),
        "?number, ?list",
        "Chars is the text of Number as characters (parsed when complete).",
        true
    ),
    builtin!(
        "atom_number",
        2,
        Det(atom_number),
        "?atom, ?number",
        "Atom is the text of Number; fails if Atom is no number.",
        false
    ),
    builtin!(
        "atom_string",
        2,
        Det(atom_string),
        "?atom, ?string",
        "Atom and String have the same text.",
        false
    ),
    builtin!(
        "number_string",
        2,
        Det(number_string),
        "?number, ?string",
        "String is the text of Number (layout around it ignored; fails if no number).",
        false
    ),
    builtin!(
        "term_to_atom",
        2,
        Det(term_to_atom),
        "?term, ?atom",
        "Atom is Term written quoted; parses Atom when it is bound.",
        false
    ),
    builtin!(
        "term_string",
        2,
        Det(term_string),
        "?term, ?string",
        "String is Term written quoted; parses String when it is bound.",
        false
    ),
    builtin!(
        "term_string",
        3,
        Det(term_string),
        "?term, ?string, +list",
        "As term_string/2 (the options are ignored).",
        false
    ),
    builtin!(
        "atom_to_term",
        3,
        Det(atom_to_term),
        "+text, -term, -list",
        "Parse Atom into Term; Bindings is the list of 'Name'=Var of its variables.",
        false
    ),
    builtin!(
        "read_term_from_atom",
        3,
        Det(read_term_from_atom),
        "+text, -term, +list",
        "Parse Atom into Term (options variable_names, variables, singletons).",
        false
    ),
    builtin!(
        "upcase_atom",
        2,
        Det(upcase_atom),
        "+atomic, ?atom",
        "Upper is Atom with every letter in upper case.",
        false
    ),
    builtin!(
        "downcase_atom",
        2,
        Det(downcase_atom),
        "+atomic, ?atom",
        "Lower is Atom with every letter in lower case.",
        false
    ),
    builtin!(
        "string_upper",
        2,
        Det(string_upper),
        "+text, ?string",
        "Upper is the string String with every letter in upper case.",
        false
    ),
    builtin!(
        "string_lower",
        2,
        Det(string_lower),
        "+text, ?string",
        "Lower is the string String with every letter in lower case.",
        false
    ),
    builtin!(
        "atomic_list_concat",
        2,
        Det(atomic_list_concat2),
        "+list, ?atom",
        "Atom is the concatenation of the texts in List.",
        false
    ),
    builtin!(
        "atomic_list_concat",
        3,
        Det(atomic_list_concat3),
        "?list, +text, ?atom",
        "Join List with Separator; split Atom at Separator when List is unbound.",
        false
    ),
    builtin!(
        "split_string",
        4,
        Det(split_string),
        "+text, +text, +text, -list",
        "Split String at SepChars into strings stripped of PadChars.",
        false
    ),
    builtin!(
        "string_concat",
        3,
        NonDet(string_concat),
        "?text, ?text, ?string",
        "AB is the string of A followed by B; enumerates splits when A and B are unbound.",
        false
    ),
    builtin!(
        "text_concat",
        3,
        NonDet(text_concat),
        "?atomic, ?atomic, ?atomic",
        "As atom_concat/3, giving a string when an argument is a string.",
        false
    ),
    builtin!(
        "string_chars",
        2,
        Det(string_chars),
        "?string, ?list",
        "Chars is the list of one-character atoms of String.",
        false
    ),
    builtin!(
        "string_codes",
        2,
        Det(string_codes),
        "?string, ?list",
        "Codes is the list of character codes of String.",
        false
    ),
    builtin!(
        "string_to_atom",
        2,
        Det(string_to_atom),
        "?string, ?atom",
        "String and Atom have the same text.",
        false
    ),
    builtin!(
        "string_length",
        2,
        Det(string_length),
        "+text, ?integer",
        "Length is the number of characters of String.",
        false
    ),
    builtin!(
        "string_code",
        3,
        NonDet(string_code),
        "?integer, +text, ?integer",
        "Code is the code of the Index-th character (1-based) of String.",
        false
    ),
    builtin!(
        "sub_string",
        5,
        NonDet(sub_string),
        "+text, ?integer, ?integer, ?integer, ?string",
        "As sub_atom/5, with strings.",
        false
    ),
    builtin!(
        "char_type",
        2,
        NonDet(char_type),
        "?character, ?term",
        "Char belongs to class Type (alpha, digit(W), to_lower(U), ...); enumerates.",
        false
    ),
    builtin!(
        "code_type",
        2,
        NonDet(code_type),
        "?integer, ?term",
        "As char_type/2, for character codes.",
        false
    ),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::database::Database;
    use crate::reader::Quotes;
    use std::sync::Arc;

    fn machine() -> Machine {
        let db = Arc::new(Database::new());
        crate::library::register_all(&db);
        let mut m = Machine::new(db);
        crate::library::load::load_prelude(&mut m).expect("the prelude loads");
        m
    }

    /// Prove `query` once; the values of its named variables, written
    /// quoted, or `None` when it fails.
    fn run(m: &mut Machine, query: &str) -> Option<Vec<(String, String)>> {
        let (goal, vars, rt) = read_text(m, query).expect("the query reads");
        if !m.solve_once(goal).expect("the query raises nothing") {
            return None;
        }
        let names = rt.map(|r| r.var_names).unwrap_or_default();
        Some(
            names
                .into_iter()
                .map(|(n, i)| (n, term_text(m, vars[i as usize]).expect("written")))
                .collect(),
        )
    }

    /// The value of variable `v` in the first answer of `query`.
    fn value(m: &mut Machine, query: &str, v: &str) -> String {
        let answer = run(m, query).unwrap_or_else(|| panic!("{query} fails"));
        answer
            .into_iter()
            .find(|(n, _)| n == v)
            .map(|(_, t)| t)
            .unwrap_or_else(|| panic!("{v} not in {query}"))
    }

    /// Is the value of `v` after `query` a string object?
    fn is_string(m: &mut Machine, query: &str, v: &str) -> bool {
        let (goal, vars, rt) = read_text(m, query).expect("the query reads");
        assert!(m.solve_once(goal).expect("no error"), "{query} fails");
        let names = rt.map(|r| r.var_names).unwrap_or_default();
        let (_, i) = names.into_iter().find(|(n, _)| n == v).expect("variable");
        matches!(m.deref(vars[i as usize]), Cell::Str(_))
    }

    #[test]
    fn double_quotes_codes_is_the_default() {
        let mut m = machine();
        assert_eq!(value(&mut m, "atom_codes(A, \"abc\")", "A"), "abc");
        assert_eq!(value(&mut m, "atom_length(\"\", L)", "L"), "0");
        assert_eq!(value(&mut m, "atom_string(A, \"\")", "A"), "''");
        assert_eq!(value(&mut m, "term_to_atom(T, '\"s\"')", "T"), "[115]");
        assert_eq!(
            value(&mut m, "split_string(\"a,b\", \",\", \"\", L)", "L"),
            "[\"a\",\"b\"]"
        );
        // A code list is no string object.
        assert!(!is_string(&mut m, "atom_codes(abc, X)", "X"));
        assert!(is_string(&mut m, "atom_string(abc, X)", "X"));
    }

    #[test]
    fn double_quotes_string() {
        let mut m = machine();
        m.db.flags
            .write()
            .unwrap_or_else(|e| e.into_inner())
            .double_quotes = Quotes::String;
        // "abc" now reads as a string object, and every text predicate
        // takes it.
        assert!(is_string(&mut m, "string_concat(\"ab\", \"c\", S)", "S"));
        assert_eq!(
            value(&mut m, "string_concat(\"ab\", \"c\", S)", "S"),
            "\"abc\""
        );
        assert_eq!(value(&mut m, "atom_length(\"héllo\", N)", "N"), "5");
        assert_eq!(value(&mut m, "atom_string(A, \"abc\")", "A"), "abc");
        assert_eq!(value(&mut m, "atom_codes(A, \"abc\")", "A"), "abc");
        assert_eq!(value(&mut m, "string_chars(\"ab\", L)", "L"), "[a,b]");
        assert_eq!(value(&mut m, "sub_atom(\"abc\", 1, 1, A, S)", "S"), "b");
        assert_eq!(
            value(&mut m, "sub_string(\"abc\", 1, 1, A, S)", "S"),
            "\"b\""
        );
        assert_eq!(
            value(&mut m, "split_string(\"/home//jan\", \"/\", \"/\", L)", "L"),
            "[\"home\",\"jan\"]"
        );
        assert!(is_string(&mut m, "term_to_atom(T, '\"s\"')", "T"));
        assert!(is_string(&mut m, "term_string(T, \"\\\"s\\\"\")", "T"));
        assert_eq!(
            value(&mut m, "atomic_list_concat([\"a\", b], X)", "X"),
            "ab"
        );
        assert_eq!(value(&mut m, "number_codes(N, \" 42\")", "N"), "42");
        // The empty string is no list here.
        assert_eq!(value(&mut m, "atom_length(\"\", L)", "L"), "0");
        assert_eq!(value(&mut m, "string_length(\"\", L)", "L"), "0");
    }

    #[test]
    fn split_fields_like_swi() {
        assert_eq!(split_fields("a.b.c", ".", ""), vec!["a", "b", "c"]);
        assert_eq!(
            split_fields("/home//jan///nice/path", "/", ""),
            vec!["", "home", "", "jan", "", "", "nice", "path"]
        );
        assert_eq!(split_fields("//a//b//", "/", "/"), vec!["a", "b"]);
        assert_eq!(split_fields("x  a", "x ", " "), vec!["", "", "a"]);
        assert_eq!(split_fields("  ", " ", " "), vec![""]);
        assert_eq!(split_fields("", "", ""), vec![""]);
        assert_eq!(split_fields("  a b  ", "", " "), vec!["a b"]);
        assert_eq!(split_fields("é,ö", ",", ""), vec!["é", "ö"]);
    }

    #[test]
    fn numbers_parse_with_the_reader_syntax() {
        let int = |s: &str, layout: bool| match parse_number(s, layout) {
            Some(Num::Int(i)) => Some(i),
            _ => None,
        };
        assert_eq!(int(" 12", true), Some(12));
        assert_eq!(int(" 12", false), None);
        assert_eq!(int("12 ", true), None);
        assert_eq!(int("-12", false), Some(-12));
        assert_eq!(int("+12", false), Some(12));
        assert_eq!(int("- 12", false), None);
        assert_eq!(int("0x1F", false), Some(31));
        assert_eq!(int("0'a", false), Some(97));
        assert_eq!(int("1_000", false), Some(1000));
        assert_eq!(int("/**/1", true), None);
        assert_eq!(int("", true), None);
        assert!(matches!(parse_number("1.5e3", false), Some(Num::Flt(f)) if f == 1500.0));
        assert!(matches!(parse_number("1.0Inf", false), Some(Num::Flt(f)) if f.is_infinite()));
        assert!(matches!(
            parse_number("99999999999999999999", false),
            Some(Num::Big(_))
        ));
        assert!(parse_number("1.", false).is_none());
        assert!(parse_number("foo", false).is_none());
    }

    #[test]
    fn cyclic_lists_are_no_text() {
        let mut m = machine();
        // [a, b | L] where L is the list itself.
        let a = m.heap.push(Cell::Atom(Atom::new("a")));
        m.heap.push(Cell::Lst(a + 2));
        m.heap.push(Cell::Atom(Atom::new("b")));
        m.heap.push(Cell::Lst(a));
        let l = Cell::Lst(a);
        assert!(matches!(list_items(&m, l), ListShape::Not));
        assert!(text_of(&m, l).is_none());
        assert!(matches!(
            text_arg(&m, l, "text"),
            Err(PrologError::Type(t, _)) if t.name() == "text"
        ));
    }

    #[test]
    fn decimal_weights() {
        assert_eq!(decimal_weight('7'), Some(7));
        assert_eq!(decimal_weight('٣'), Some(3));
        assert_eq!(decimal_weight('a'), None);
        assert_eq!(decimal_weight('\u{1d7d8}'), Some(10));
        assert_eq!(decimal_weight('\u{1d7d9}'), Some(1));
    }

    #[test]
    fn long_texts_do_not_recurse() {
        let mut m = machine();
        let n = 200_000;
        let long = "a".repeat(n);
        let q = format!("atom_codes('{long}', L), atom_codes(A, L), atom_length(A, N)");
        assert_eq!(value(&mut m, &q, "N"), n.to_string());
        let q = format!("sub_atom('{long}b', B, 1, 0, S)");
        assert_eq!(value(&mut m, &q, "B"), n.to_string());
    }
}
