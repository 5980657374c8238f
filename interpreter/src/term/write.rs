//! The term writer behind `write/1`, `print/1`, `writeq/1`, `write_canonical/1`
//! and `write_term/2`, producing SWI-Prolog 9's text byte for byte.
//!
//! Two things make this module what it is. First, SWI-Prolog decides where
//! spaces go by looking at the last character written and the first character
//! of the next token (`a- -1`, `a mod b`, `- (a,b)`, `1+2`), and remembers
//! whether that last token was a prefix or infix operator; [`Out`] reproduces
//! that token-gluing logic, so that what `writeq` prints reads back as the
//! same term. Second, terms can be a million cells deep (long lists, long
//! conjunctions, `f(f(f(...)))`), so the writer never recurses in Rust: it
//! runs a loop over an explicit stack of [`Task`]s that live on the heap.

use super::atom::{atoms, Atom};
use super::cell::Cell;
use super::cycles::{cycle_points, cycle_var, Factored};
use super::store::Store;
use crate::reader::{OpTable, OpType};
use crate::term::chars::{is_format_char, is_symbol_char};
use rustc_hash::FxHashMap;

/// How a term is written: the options of `write_term/2` that the writer
/// itself implements. The caller (the builtin) parses the option list.
#[derive(Clone, Copy, Debug)]
pub struct WriteOptions<'a> {
    /// Quote atoms and strings where needed so that the text reads back.
    pub quoted: bool,
    /// Write operator terms in canonical `f(A,B)` form (lists stay `[a,b]`).
    pub ignore_ops: bool,
    /// Write `'$VAR'(N)` as a variable name (`A`, `B1`, ...) and
    /// `'$VAR'('Name')` as `Name`.
    pub numbervars: bool,
    /// Depth limit; 0 means no limit. Deeper subterms print as `...` and long
    /// lists end in `|...]`, as in SWI-Prolog.
    pub max_depth: usize,
    /// The `variable_names(['X'=X, ...])` option: these variables print by
    /// name.
    pub var_names: Option<&'a [(String, Cell)]>,
    /// `spacing(next_argument)`: a space after each argument comma.
    pub spacing_next_argument: bool,
    /// `brace_terms(true)` (default): `{}(X)` prints as `{X}`.
    pub brace_terms: bool,
    /// `dotlists(true)`: lists print as `.(H,T)`.
    pub dotlists: bool,
    /// The context priority of the whole term (`priority(P)`, default 1200).
    pub priority: u32,
    /// Name variables the way `write_canonical/1` does: variables that occur
    /// more than once become `A`, `B`, ... in order of first occurrence, and
    /// variables that occur once become `_`.
    pub canonical_vars: bool,
    /// `quote_non_ascii(true)`: quote atoms with characters beyond ASCII
    /// (`write_canonical/1` does, so that the text reads back in any
    /// encoding).
    pub quote_non_ascii: bool,
    /// The `iso` flag: write for a strict ISO reader. `'$VAR'(N)` is a
    /// variable name only for an integer `N >= 0`; the operand of a prefix
    /// `-` or `+` that is a number or an infix or postfix operator term is
    /// bracketed (`- (1)`: ISO reads `- 1` as a number); an operator atom is
    /// bracketed except as an argument; `'|'(a, b)` is written with the bar
    /// as an infix operator.
    pub iso: bool,
    /// Asked every few thousand steps with the length of the text so far:
    /// `true` stops the writer, leaving the text incomplete, and the caller
    /// raises (Ctrl-C, a time limit, text past the memory left). A term
    /// that shares its subterms writes text exponential in its size, and
    /// writing it was one uninterruptible step of many seconds.
    pub stop: Option<StopCheck<'a>>,
}

/// See [`WriteOptions::stop`].
#[derive(Clone, Copy)]
pub struct StopCheck<'a>(pub &'a dyn Fn(usize) -> bool);

impl std::fmt::Debug for StopCheck<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("StopCheck")
    }
}

impl Default for WriteOptions<'_> {
    /// The options of `write_term(T, [])`.
    fn default() -> Self {
        WriteOptions {
            quoted: false,
            ignore_ops: false,
            numbervars: false,
            max_depth: 0,
            var_names: None,
            spacing_next_argument: false,
            brace_terms: true,
            dotlists: false,
            priority: 1200,
            canonical_vars: false,
            quote_non_ascii: false,
            iso: false,
            stop: None,
        }
    }
}

impl WriteOptions<'_> {
    /// The options of `write/1`: unquoted, `numbervars(true)`.
    pub fn write() -> Self {
        WriteOptions {
            numbervars: true,
            ..Default::default()
        }
    }

    /// The options of `writeq/1`: quoted, `numbervars(true)`.
    pub fn writeq() -> Self {
        WriteOptions {
            quoted: true,
            numbervars: true,
            ..Default::default()
        }
    }

    /// The options of `print/1` (portray hooks aside, which are the engine's
    /// business): the same as `writeq/1`.
    pub fn print() -> Self {
        Self::writeq()
    }

    /// The options of `write_canonical/1`: quoted, operators ignored, no
    /// numbervars, `{}(X)` written canonically, variables named `A`/`_`.
    pub fn canonical() -> Self {
        WriteOptions {
            quoted: true,
            ignore_ops: true,
            brace_terms: false,
            canonical_vars: true,
            quote_non_ascii: true,
            ..Default::default()
        }
    }
}

/// Write `t` (a cell of `store`) to `out` as `write_term/2` would with `opts`,
/// consulting `ops` for operators. A cyclic term, written without a depth
/// limit, is written as SWI-Prolog writes it: `@(Template, [S_1=Def, ...])`
/// (`term/cycles.rs`).
pub fn write_term<S: Store>(
    store: &S,
    t: Cell,
    opts: &WriteOptions,
    ops: &OpTable,
    out: &mut String,
) {
    if opts.max_depth == 0 {
        let points = cycle_points(store, t);
        if !points.is_empty() {
            write_factored(store, t, &points, opts, ops, out);
            return;
        }
    }
    write_plain(store, t, opts, ops, out);
}

/// `@(Template, [S_1=Def1, ...])` for a term cut at its cycle points.
fn write_factored<S: Store>(
    store: &S,
    t: Cell,
    points: &[Cell],
    opts: &WriteOptions,
    ops: &OpTable,
    out: &mut String,
) {
    let mut view = Factored::new(store, points);
    let mut names: Vec<(String, Cell)> = opts.var_names.map(<[_]>::to_vec).unwrap_or_default();
    for i in 0..points.len() {
        names.push((format!("S_{}", i + 1), cycle_var(i)));
    }
    let part = WriteOptions {
        var_names: Some(&names),
        priority: 999,
        ..*opts
    };
    out.push_str("@(");
    write_plain(&view, t, &part, ops, out);
    out.push_str(",[");
    for (i, &c) in points.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str(&format!("S_{}=", i + 1));
        let root = view.definition(c);
        let mut def = String::new();
        let def_opts = WriteOptions {
            priority: 699,
            ..part
        };
        write_plain(&view, root, &def_opts, ops, &mut def);
        // `S_1= -S_1`: a symbol char after `=` would make one token.
        if def.chars().next().is_some_and(is_symbol_char) {
            out.push(' ');
        }
        out.push_str(&def);
    }
    out.push_str("])");
}

/// [`write_term`] of a term known to be finite (or with a depth limit).
fn write_plain<S: Store>(store: &S, t: Cell, opts: &WriteOptions, ops: &OpTable, out: &mut String) {
    let mut w = Writer {
        store,
        opts,
        ops,
        out: Out {
            buf: out,
            last: None,
            flags: 0,
        },
        names: FxHashMap::default(),
        check_now: false,
    };
    w.collect_names(t);
    w.run(t);
}

// ---------------------------------------------------------------------------
// Character classes (SWI-Prolog's pl-ctype table, extended to Unicode).

/// Letters, digits and `_`: what may follow the first character of a name.
fn is_id_continue(c: char) -> bool {
    c == '_' || c.is_alphanumeric()
}

/// May `c` start an unquoted name atom? Lowercase letters, and letters that
/// have no case (CJK) or are titlecase, as SWI-Prolog allows.
fn is_atom_start(c: char) -> bool {
    if c.is_ascii() {
        c.is_ascii_lowercase()
    } else {
        c.is_alphabetic() && !c.is_uppercase()
    }
}

/// Must `c` be written as an escape sequence inside quotes?
fn needs_escape(c: char) -> bool {
    c.is_control() || (c.is_whitespace() && c != ' ') || is_format_char(c)
}

/// Punctuation after which an opening parenthesis needs no space (a space
/// is layout too: never double it).
fn is_punct(c: char) -> bool {
    matches!(c, '(' | ')' | ',' | '|' | '[' | ']' | '{' | '}') || c.is_whitespace()
}

/// Does the atom text `s` need quotes to read back as the same atom?
pub fn atom_needs_quotes(s: &str) -> bool {
    needs_quotes(s, false)
}

/// [`atom_needs_quotes`], where `non_ascii` (the `quote_non_ascii` option of
/// `write_canonical/1`) also quotes atoms with characters beyond ASCII. Like
/// SWI-Prolog, that spares the first character of a Latin-1 name (`é`).
fn needs_quotes(s: &str, non_ascii: bool) -> bool {
    let mut chars = s.chars();
    let Some(first) = chars.next() else {
        return true;
    };
    if non_ascii && !s.is_ascii() {
        let latin1 = s.chars().all(|c| (c as u32) < 0x100);
        if !(latin1 && is_atom_start(first) && chars.clone().all(|c| c.is_ascii())) {
            return true;
        }
    }
    if is_atom_start(first) {
        return !chars.all(is_id_continue);
    }
    if is_symbol_char(first) {
        // `.` alone ends a clause; `/*` opens a comment.
        if s == "." || s.starts_with("/*") {
            return true;
        }
        return !chars.all(is_symbol_char);
    }
    // Solo atoms (`%` starts a comment, so it is quoted).
    if s == "!" || s == ";" || s == "[]" || s == "{}" {
        return false;
    }
    true
}

/// Append the characters of `s` escaped for a text between `quote`s.
fn push_escaped(s: &str, quote: char, out: &mut String) {
    for c in s.chars() {
        if c == quote || c == '\\' {
            out.push('\\');
            out.push(c);
        } else if needs_escape(c) {
            match c {
                '\u{7}' => out.push_str("\\a"),
                '\u{8}' => out.push_str("\\b"),
                '\t' => out.push_str("\\t"),
                '\n' => out.push_str("\\n"),
                '\u{b}' => out.push_str("\\v"),
                '\u{c}' => out.push_str("\\f"),
                '\r' => out.push_str("\\r"),
                _ => {
                    out.push_str(&format!("\\x{:X}\\", c as u32));
                }
            }
        } else {
            out.push(c);
        }
    }
}

/// The atom `s` as `writeq` writes it: quoted only where it must be.
pub fn quoted_name(s: &str) -> String {
    let mut out = String::new();
    if atom_needs_quotes(s) {
        quote_atom(s, &mut out);
    } else {
        out.push_str(s);
    }
    out
}

/// Append `s` as a quoted atom: `'it\'s'`, `'a\nb'`, as SWI-Prolog writes it.
pub fn quote_atom(s: &str, out: &mut String) {
    out.push('\'');
    push_escaped(s, '\'', out);
    out.push('\'');
}

/// Append the text of a float the way SWI-Prolog writes it: the shortest
/// digits that read back to the same float, always with a dot or an exponent
/// (`1.0`, `0.1`, `1.0e-5`, `1.0e+15`, `123456789012345.0`), and `1.0Inf`,
/// `-1.0Inf`, `1.5NaN` for the special values.
pub fn format_float(f: f64, out: &mut String) {
    if f.is_nan() {
        // SWI prints the mantissa of the NaN as a float in [1,2), then "NaN".
        let bits = f.to_bits();
        let m = f64::from_bits((bits & !(0x7ffu64 << 52)) | (0x3ffu64 << 52));
        format_float(m, out);
        out.push_str("NaN");
        return;
    }
    if f.is_infinite() {
        out.push_str(if f < 0.0 { "-1.0Inf" } else { "1.0Inf" });
        return;
    }
    // Rust's `{:e}` gives the shortest round-trip digits, like dtoa mode 0.
    let sci = format!("{:e}", f);
    let (mant, exp) = sci.split_once('e').unwrap_or((sci.as_str(), "0"));
    let (neg, mant) = match mant.strip_prefix('-') {
        Some(m) => (true, m),
        None => (false, mant),
    };
    let digits: String = mant.chars().filter(|c| *c != '.').collect();
    let exp: i64 = exp.parse().unwrap_or(0);
    let decpt = exp + 1;
    let len = digits.len() as i64;
    if neg {
        out.push('-');
    }
    let (d0, rest) = digits.split_at(1);
    if decpt <= 0 {
        if decpt <= -4 {
            out.push_str(d0);
            out.push('.');
            out.push_str(if rest.is_empty() { "0" } else { rest });
            out.push_str(&format!("e{}", decpt - 1));
        } else {
            out.push_str("0.");
            for _ in 0..-decpt {
                out.push('0');
            }
            out.push_str(&digits);
        }
    } else if len > decpt {
        let (int, frac) = digits.split_at(decpt as usize);
        out.push_str(int);
        out.push('.');
        out.push_str(frac);
    } else if decpt > 15 {
        out.push_str(d0);
        out.push('.');
        out.push_str(if rest.is_empty() { "0" } else { rest });
        out.push_str(&format!("e+{}", decpt - 1));
    } else {
        out.push_str(&digits);
        for _ in len..decpt {
            out.push('0');
        }
        out.push_str(".0");
    }
}

/// The name `numbervars` gives to `'$VAR'(n)`: `A`..`Z`, `A1`.., `S_n` for
/// negative `n`.
fn numbervar_name(n: i64) -> String {
    if n < 0 {
        return format!("S_{}", n.unsigned_abs());
    }
    let letter = (b'A' + (n % 26) as u8) as char;
    let j = n / 26;
    if j == 0 {
        letter.to_string()
    } else {
        format!("{letter}{j}")
    }
}

/// Is `s` a variable name (`'$VAR'('Foo')` prints as `Foo`)?
fn is_var_name(s: &str) -> bool {
    let mut chars = s.chars();
    match chars.next() {
        Some(c) if c == '_' || c.is_uppercase() => chars.all(is_id_continue),
        _ => false,
    }
}

// ---------------------------------------------------------------------------
// Output with SWI-Prolog's token separation.

/// The last token was a `-` prefix operator: a digit or symbol must not glue
/// to it (`- 1` is `-(1)`, `-1` a number).
const PREFIX_SIGN: u8 = 1;
/// The last token was a prefix operator: `(` must not follow directly
/// (`- (a,b)` is `-((a,b))`, `-(a,b)` a binary term).
const PREFIX_OP: u8 = 2;
/// The last token was an infix operator: `(` may follow directly.
const INFIX_OP: u8 = 4;

/// The output buffer plus what SWI-Prolog's stream remembers for spacing.
struct Out<'o> {
    buf: &'o mut String,
    /// Last character written by this write; `None` at the start.
    last: Option<char>,
    /// `PREFIX_SIGN | PREFIX_OP | INFIX_OP` about the last token.
    flags: u8,
}

impl Out<'_> {
    fn put_char(&mut self, c: char) {
        self.buf.push(c);
        self.last = Some(c);
        self.flags = 0;
    }

    fn put_str(&mut self, s: &str) {
        if let Some(c) = s.chars().next_back() {
            self.buf.push_str(s);
            self.last = Some(c);
            self.flags = 0;
        }
    }

    /// Would `c` glue to what was written last, so that a space is needed?
    fn need_space(&mut self, c: char) -> bool {
        let Some(last) = self.last else {
            return false;
        };
        if self.flags & PREFIX_SIGN != 0 && (c.is_ascii_digit() || is_symbol_char(c)) {
            return true;
        }
        if self.flags & PREFIX_OP != 0 && (c == '(' || c == '{') {
            return true;
        }
        if self.flags & INFIX_OP != 0 && c == '(' {
            return false;
        }
        self.flags = 0;
        (is_id_continue(last) && is_id_continue(c))
            || (is_symbol_char(last) && is_symbol_char(c))
            || (c == '(' && !is_punct(last))
            || (c == '\'' && last.is_ascii_digit())
            || ((c == '\'' || c == '"') && last == c)
    }

    /// Write a space if a token starting with `c` needs one; say whether it
    /// did.
    fn open_token(&mut self, c: char) -> bool {
        if self.need_space(c) {
            self.put_char(' ');
            true
        } else {
            false
        }
    }

    /// Write a token, separated from the previous one if needed; say whether a
    /// space went before it.
    fn put_token(&mut self, s: &str) -> bool {
        match s.chars().next() {
            Some(c) => {
                let spaced = self.open_token(c);
                self.put_str(s);
                spaced
            }
            None => false,
        }
    }

    /// An opening parenthesis that embraces an operand.
    fn open_brace(&mut self) {
        self.open_token('(');
        self.put_char('(');
    }
}

// ---------------------------------------------------------------------------
// The writer.

/// One step of writing, kept on an explicit stack so that deep terms do not
/// recurse in Rust.
enum Task {
    /// Write a term in a context of priority `prec` at depth `depth` (1 for
    /// the whole term). `op_arg`: it is an operand of an operator, where an
    /// atom that is an operator must be embraced (`- (-)`, `(-)=a`).
    Term {
        cell: Cell,
        prec: u32,
        depth: usize,
        op_arg: bool,
    },
    /// Write one character as is.
    Char(char),
    /// An opening parenthesis that embraces an operand (spaced after a
    /// prefix operator so that it does not read as functional notation).
    OpenBrace,
    /// The argument separator.
    Comma,
    /// Write an infix operator between its operands.
    Infix(Atom),
    /// Write a postfix operator after its operand.
    Postfix(Atom),
    /// Arguments `next..end` (heap addresses) of a canonical compound remain;
    /// `comma`: a separator goes before the next one.
    Args {
        next: u32,
        end: u32,
        depth: usize,
        comma: bool,
    },
    /// The element just written was at list depth `depth`; `tail` follows.
    ListTail { tail: Cell, depth: usize },
}

impl Task {
    /// Write `cell`, a subterm one level below `depth`, as an argument or a
    /// list element (priority 999: a comma in it is bracketed).
    fn arg(cell: Cell, depth: usize) -> Task {
        Task::Term {
            cell,
            prec: 999,
            depth: depth + 1,
            op_arg: false,
        }
    }

    /// Write `cell`, a subterm one level below `depth`, between brackets
    /// of its own (priority 1200).
    fn bracketed(cell: Cell, depth: usize) -> Task {
        Task::Term {
            cell,
            prec: 1200,
            depth: depth + 1,
            op_arg: false,
        }
    }

    /// Write `cell`, an operand one level below `depth`, in a context of
    /// priority `prec`.
    fn operand(cell: Cell, prec: u32, depth: usize) -> Task {
        Task::Term {
            cell,
            prec,
            depth: depth + 1,
            op_arg: true,
        }
    }
}

struct Writer<'w, 'o, S: Store> {
    store: &'w S,
    opts: &'w WriteOptions<'w>,
    ops: &'w OpTable,
    out: Out<'o>,
    /// Names of variables (by address) from `variable_names` or
    /// `canonical_vars`.
    names: FxHashMap<u32, String>,
    /// The last step was long (a big integer's digits): ask `opts.stop` at
    /// once rather than thousands of steps later.
    check_now: bool,
}

/// A big integer of more bits than this takes long enough to write (a
/// million bits: 85 ms) that the writer asks its stop check right after
/// it: a failure-driven loop writing one each round ran 24 s past a
/// 0.1 s time limit (found by the run_program fuzz target).
const BIG_WRITE_CHECK_BITS: u64 = 1 << 16;

impl<S: Store> Writer<'_, '_, S> {
    /// Fill `names` from the options before writing.
    fn collect_names(&mut self, t: Cell) {
        if let Some(vn) = self.opts.var_names {
            for (name, v) in vn {
                if let Cell::Ref(a) = self.store.deref(*v) {
                    self.names.entry(a).or_insert_with(|| name.clone());
                }
            }
        }
        if self.opts.canonical_vars {
            self.name_canonical_vars(t);
        }
    }

    /// Count variable occurrences in `t` (depth first, left to right, without
    /// recursion) and name them as `write_canonical/1` does.
    fn name_canonical_vars(&mut self, t: Cell) {
        let mut order: Vec<u32> = Vec::new();
        let mut count: FxHashMap<u32, u32> = FxHashMap::default();
        let mut stack = vec![t];
        while let Some(c) = stack.pop() {
            match self.store.deref(c) {
                Cell::Ref(a) => {
                    let n = count.entry(a).or_insert(0);
                    if *n == 0 {
                        order.push(a);
                    }
                    *n += 1;
                }
                c @ (Cell::Cmp(_) | Cell::Lst(_)) => {
                    if let Some((_, n, first)) = self.store.functor_of(c) {
                        for i in (0..n).rev() {
                            stack.push(self.store.cell(first + i));
                        }
                    }
                }
                _ => {}
            }
        }
        let mut next = 0i64;
        for a in order {
            if self.names.contains_key(&a) {
                continue;
            }
            let name = if count.get(&a).copied().unwrap_or(0) > 1 {
                let s = numbervar_name(next);
                next += 1;
                s
            } else {
                "_".to_string()
            };
            self.names.insert(a, name);
        }
    }

    fn run(&mut self, t: Cell) {
        let mut stack = vec![Task::Term {
            cell: t,
            prec: self.opts.priority,
            depth: 1,
            op_arg: false,
        }];
        let mut steps: u32 = 0;
        while let Some(task) = stack.pop() {
            steps = steps.wrapping_add(1);
            if steps & 0xfff == 0 || std::mem::take(&mut self.check_now) {
                if let Some(stop) = self.opts.stop {
                    if (stop.0)(self.out.buf.len()) {
                        return;
                    }
                }
            }
            match task {
                Task::Term {
                    cell,
                    prec,
                    depth,
                    op_arg,
                } => self.term(cell, prec, depth, op_arg, &mut stack),
                Task::Char(c) => self.out.put_char(c),
                Task::OpenBrace => self.out.open_brace(),
                Task::Comma => self.comma(),
                Task::Infix(f) => self.infix(f),
                Task::Postfix(f) => {
                    self.atom(f);
                }
                Task::Args {
                    next,
                    end,
                    depth,
                    comma,
                } => {
                    if comma {
                        self.comma();
                    }
                    if next + 1 < end {
                        stack.push(Task::Args {
                            next: next + 1,
                            end,
                            depth,
                            comma: true,
                        });
                    } else {
                        stack.push(Task::Char(')'));
                    }
                    stack.push(Task::Term {
                        cell: self.store.cell(next),
                        prec: 999,
                        depth,
                        op_arg: false,
                    });
                }
                Task::ListTail { tail, depth } => self.list_tail(tail, depth, &mut stack),
            }
        }
        // A long last step (the term is one big integer) is checked too:
        // the stop records why, and the caller raises.
        if std::mem::take(&mut self.check_now) {
            if let Some(stop) = self.opts.stop {
                (stop.0)(self.out.buf.len());
            }
        }
    }

    fn comma(&mut self) {
        if self.opts.spacing_next_argument {
            self.out.put_str(", ");
        } else {
            self.out.put_char(',');
        }
    }

    /// Write an atom, quoted if the options say so and it needs it; say
    /// whether a space was put before it.
    fn atom(&mut self, a: Atom) -> bool {
        let s = a.name();
        if self.opts.quoted && needs_quotes(s, self.opts.quote_non_ascii) {
            let spaced = self.out.open_token('\'');
            let mut q = String::with_capacity(s.len() + 2);
            quote_atom(s, &mut q);
            self.out.put_str(&q);
            spaced
        } else {
            self.out.put_token(s)
        }
    }

    fn infix(&mut self, f: Atom) {
        if f == atoms::COMMA {
            self.comma();
        } else if f == atoms::BAR {
            if self.opts.spacing_next_argument {
                self.out.put_str("| ");
            } else {
                self.out.put_char('|');
            }
        } else if self.atom(f) {
            // A space went before an alphanumeric operator: balance it.
            self.out.put_char(' ');
        }
        self.out.flags |= INFIX_OP;
    }

    fn var(&mut self, a: u32) {
        let name = match self.names.get(&a) {
            Some(n) => n.clone(),
            None => format!("_{a}"),
        };
        self.out.put_token(&name);
    }

    fn string(&mut self, s: &str) {
        if self.opts.quoted {
            let mut q = String::with_capacity(s.len() + 2);
            q.push('"');
            push_escaped(s, '"', &mut q);
            q.push('"');
            self.out.put_str(&q);
        } else {
            self.out.put_str(s);
        }
    }

    /// The head and tail of a list pair (`Lst`, or a `'.'/2` compound).
    fn as_pair(&self, c: Cell) -> Option<(Cell, Cell)> {
        match c {
            Cell::Lst(a) => Some((self.store.cell(a), self.store.cell(a + 1))),
            Cell::Cmp(a) => match self.store.cell(a) {
                Cell::Fun(f, 2) if f == atoms::DOT => {
                    Some((self.store.cell(a + 1), self.store.cell(a + 2)))
                }
                _ => None,
            },
            _ => None,
        }
    }

    fn term(&mut self, cell: Cell, prec: u32, depth: usize, op_arg: bool, stack: &mut Vec<Task>) {
        if self.opts.max_depth > 0 && depth > self.opts.max_depth {
            self.out.open_token('.');
            self.out.put_str("...");
            return;
        }
        let c = self.store.deref(cell);
        match c {
            Cell::Ref(a) => self.var(a),
            Cell::Atom(a) => {
                // ISO gives an operator atom priority 1201: only an argument
                // or list element (context 999, not an operand) goes bare.
                let iso_bare = !self.opts.iso || (!op_arg && prec == 999);
                if (op_arg || !iso_bare) && self.ops.is_op(a) {
                    self.out.open_brace();
                    self.atom(a);
                    self.out.put_char(')');
                } else {
                    self.atom(a);
                }
            }
            Cell::Int(i) => {
                self.out.put_token(&i.to_string());
            }
            Cell::Big(i) => {
                let b = self.store.big(i);
                self.check_now = b.bits() > BIG_WRITE_CHECK_BITS;
                let s = b.to_string();
                self.out.put_token(&s);
            }
            Cell::Flt(f) => {
                let mut s = String::new();
                format_float(f, &mut s);
                self.out.put_token(&s);
            }
            Cell::Str(i) => {
                let s = self.store.string(i);
                self.string(s);
            }
            // A header is not a term; write its name rather than fail.
            Cell::Fun(f, _) => {
                self.atom(f);
            }
            Cell::Cmp(_) | Cell::Lst(_) => self.compound(c, prec, depth, stack),
        }
    }

    fn compound(&mut self, c: Cell, prec: u32, depth: usize, stack: &mut Vec<Task>) {
        let Some((f, n, first)) = self.store.functor_of(c) else {
            return;
        };
        let store = self.store;
        let arg = |i: u32| store.cell(first + i);

        if self.opts.numbervars && f == atoms::VAR && n == 1 {
            match self.store.deref(arg(0)) {
                Cell::Int(k) if k >= 0 || !self.opts.iso => {
                    self.out.put_token(&numbervar_name(k));
                    return;
                }
                Cell::Atom(a) if !self.opts.iso && is_var_name(a.name()) => {
                    self.out.put_token(a.name());
                    return;
                }
                _ => {}
            }
        }

        if self.opts.brace_terms && f == atoms::CURLY && n == 1 {
            self.out.put_token("{");
            stack.push(Task::Char('}'));
            stack.push(Task::bracketed(arg(0), depth));
            return;
        }

        if let Some((head, tail)) = self.as_pair(c) {
            if self.opts.dotlists {
                if self.opts.quoted {
                    self.out.put_token("'.'");
                } else {
                    self.out.put_token(".");
                }
                self.out.put_char('(');
                stack.push(Task::Char(')'));
                stack.push(Task::arg(tail, depth));
                stack.push(Task::Comma);
                stack.push(Task::arg(head, depth));
            } else {
                self.out.put_char('[');
                stack.push(Task::ListTail {
                    tail,
                    depth: depth + 1,
                });
                stack.push(Task::arg(head, depth));
            }
            return;
        }

        if !self.opts.ignore_ops {
            if n == 1 {
                if let Some(def) = self.ops.prefix(f) {
                    if def.priority > prec {
                        self.embrace(stack);
                    }
                    self.atom(f);
                    self.out.flags |= PREFIX_OP;
                    if f == atoms::MINUS {
                        self.out.flags |= PREFIX_SIGN;
                    }
                    let argp = if def.typ == OpType::Fx {
                        def.priority - 1
                    } else {
                        def.priority
                    };
                    if self.opts.iso
                        && (f == atoms::MINUS || f == atoms::PLUS)
                        && self.sign_operand_needs_brackets(arg(0))
                    {
                        // `- (1)`, `- (1^2)`, `- (a^2)` (conformity #135,
                        // #183, #260).
                        self.embrace(stack);
                        stack.push(Task::bracketed(arg(0), depth));
                        return;
                    }
                    stack.push(Task::operand(arg(0), argp, depth));
                    return;
                }
                if let Some(def) = self.ops.postfix(f) {
                    if def.priority > prec {
                        self.embrace(stack);
                    }
                    stack.push(Task::Postfix(f));
                    let (left, _) = def.typ.arg_priorities(def.priority);
                    self.push_left_operand(arg(0), left, def.priority, depth, stack);
                    return;
                }
            } else if n == 2 && (f != atoms::BAR || self.opts.iso || !self.opts.quoted) {
                // The default reader takes an infix bar for `;`: there
                // `writeq` writes `'|'(a, b)` canonically so that it reads
                // back (SWI-Prolog, which reads `'|'/2`, writes `a|b`).
                if let Some(def) = self.ops.infix(f) {
                    if def.priority > prec {
                        self.embrace(stack);
                    }
                    let (left, right) = def.typ.arg_priorities(def.priority);
                    stack.push(Task::operand(arg(1), right, depth));
                    stack.push(Task::Infix(f));
                    self.push_left_operand(arg(0), left, def.priority, depth, stack);
                    return;
                }
            }
        }

        // Canonical form f(A1,...,An).
        self.atom(f);
        self.out.put_char('(');
        if n == 0 {
            // SWI-Prolog's f() syntax for compounds without arguments.
            self.out.put_char(')');
            return;
        }
        stack.push(Task::Args {
            next: first,
            end: first + n,
            depth: depth + 1,
            comma: false,
        });
    }

    /// Open a bracket now and push its closing one, to come after the tasks
    /// pushed next: around an operator term whose priority is above its
    /// context's, or a sign's operand that `iso` brackets.
    fn embrace(&mut self, stack: &mut Vec<Task>) {
        self.out.open_brace();
        stack.push(Task::Char(')'));
    }

    /// Push the left operand `l` of an infix or postfix operator of priority
    /// `p` (context priority `left`). It is bracketed when, written bare, the
    /// operator would be read into it: when an operator term on its right
    /// spine leaves a right operand of priority `p` or more open (`(fy 1)yf`,
    /// `(1 xfy 2)yf`, conformity #150, #156).
    fn push_left_operand(
        &mut self,
        l: Cell,
        left: u32,
        p: u32,
        depth: usize,
        stack: &mut Vec<Task>,
    ) {
        if self.right_spine_open(l, left, p) {
            stack.push(Task::Char(')'));
            stack.push(Task::bracketed(l, depth));
            stack.push(Task::OpenBrace);
            return;
        }
        stack.push(Task::operand(l, left, depth));
    }

    /// Does some operator term on the right spine of `t` (written in a
    /// context of priority `ctx`) take a right operand of priority `p` or
    /// more, unbracketed? A loop down the spine, not a recursion.
    fn right_spine_open(&self, t: Cell, mut ctx: u32, p: u32) -> bool {
        if self.opts.ignore_ops {
            return false;
        }
        let mut t = self.store.deref(t);
        loop {
            let Some((f, n, first)) = self.store.functor_of(t) else {
                return false;
            };
            if self.as_pair(t).is_some() || (f == atoms::CURLY && n == 1 && self.opts.brace_terms) {
                return false;
            }
            let def = match n {
                1 => self.ops.prefix(f),
                2 if f != atoms::BAR || self.opts.iso || !self.opts.quoted => self.ops.infix(f),
                _ => None,
            };
            let Some(def) = def else {
                return false;
            };
            if def.priority > ctx {
                // Bracketed when written: closed on the right.
                return false;
            }
            let right = match def.typ {
                OpType::Fy | OpType::Xfy => def.priority,
                _ => def.priority.saturating_sub(1),
            };
            if right >= p {
                return true;
            }
            ctx = right;
            t = self.store.deref(self.store.cell(first + n - 1));
        }
    }

    /// Under `iso`, must the operand of a prefix `-` or `+` be bracketed? A
    /// number must (`- 1` reads as the integer), and so must an infix or
    /// postfix operator term, which would start with its own left operand.
    fn sign_operand_needs_brackets(&self, t: Cell) -> bool {
        let t = self.store.deref(t);
        match t {
            // `- -1` reads back as `-(-1)`.
            Cell::Int(i) => i >= 0,
            Cell::Flt(f) => !f.is_sign_negative(),
            Cell::Big(i) => self.store.big(i).sign() != num_bigint::Sign::Minus,
            Cell::Cmp(_) => match self.store.functor_of(t) {
                Some((f, 1, _)) => self.ops.postfix(f).is_some() && self.ops.prefix(f).is_none(),
                Some((f, 2, _)) => {
                    self.ops.infix(f).is_some() && !(f == atoms::CURLY && self.opts.brace_terms)
                }
                _ => false,
            },
            _ => false,
        }
    }

    /// After a list element at `depth` (counted as SWI-Prolog does: each
    /// further element is one level deeper), write the rest of the list.
    fn list_tail(&mut self, tail: Cell, depth: usize, stack: &mut Vec<Task>) {
        let t = self.store.deref(tail);
        if t == Cell::Atom(atoms::NIL) {
            self.out.put_char(']');
            return;
        }
        if self.opts.max_depth > 0 && depth >= self.opts.max_depth {
            self.out.put_str("|...]");
            return;
        }
        match self.as_pair(t) {
            Some((head, rest)) => {
                self.comma();
                stack.push(Task::ListTail {
                    tail: rest,
                    depth: depth + 1,
                });
                stack.push(Task::arg(head, depth));
            }
            None => {
                self.out.put_char('|');
                stack.push(Task::Char(']'));
                stack.push(Task::arg(t, depth));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    //! Expected texts are SWI-Prolog 9.0.4's output for the same terms.

    use super::*;
    use crate::term::test_terms::{flat, l, lt, nested, T, T::*};
    use crate::term::FlatTerm;

    fn c(f: &'static str, args: Vec<T>) -> T {
        C(f, args)
    }
    fn op2(f: &'static str, a: T, b: T) -> T {
        C(f, vec![a, b])
    }
    fn op1(f: &'static str, a: T) -> T {
        C(f, vec![a])
    }

    /// `ft` written with `opts` under the default operators.
    fn written(ft: &FlatTerm, opts: &WriteOptions) -> String {
        let ops = OpTable::with_defaults();
        let mut s = String::new();
        write_term(ft, ft.root(), opts, &ops, &mut s);
        s
    }

    fn with(t: &T, opts: &WriteOptions) -> String {
        written(&flat(t), opts)
    }
    fn wq(t: &T) -> String {
        with(t, &WriteOptions::writeq())
    }
    fn w(t: &T) -> String {
        with(t, &WriteOptions::write())
    }
    fn canon(t: &T) -> String {
        with(t, &WriteOptions::canonical())
    }

    #[track_caller]
    fn q(t: T, expected: &str) {
        assert_eq!(wq(&t), expected);
    }

    #[test]
    fn operators_and_signs() {
        q(op2("-", A("a"), I(-1)), "a- -1");
        q(op1("-", I(1)), "- 1");
        q(op1("-", A("a")), "-a");
        q(op1("-", op1("-", A("a"))), "- -a");
        q(op1("-", op1("-", I(1))), "- - 1");
        q(op2("-", I(1), I(-1)), "1- -1");
        q(op2("+", I(1), op2("*", I(2), I(3))), "1+2*3");
        q(op2("*", op2("+", I(1), I(2)), I(3)), "(1+2)*3");
        q(op2("-", I(2), op2("-", I(3), I(4))), "2-(3-4)");
        q(op2("-", op2("-", I(2), I(3)), I(4)), "2-3-4");
        q(op1("-", I(-1)), "- -1");
        q(op1("-", F(1.0)), "- 1.0");
        q(op1("+", I(1)), "+1");
        q(op1("+", op1("-", I(1))), "+ - 1");
        q(op1("+", I(-1)), "+ -1");
        q(op2("^", I(2), I(-1)), "2^ -1");
        q(op2("+", I(-1), I(2)), "-1+2");
        q(op2("+", op1("-", I(1)), I(2)), "- 1+2");
        q(op2("^", op1("-", I(2)), I(2)), "(- 2)^2");
        q(op2("^", I(-2), I(2)), "-2^2");
        q(op1("-", op2("^", I(2), I(2))), "- 2^2");
        q(op2("^", op1("-", A("a")), I(2)), "(-a)^2");
        q(op1("-", op2("^", A("a"), I(2))), "-a^2");
        q(op2("*", I(1), I(-2)), "1* -2");
        q(op2("*", I(1), op1("-", I(2))), "1* - 2");
        q(op2("^", I(1), op1("-", I(2))), "1^ - 2");
        q(op2("-", I(1), op1("-", op1("-", I(1)))), "1- - - 1");
        q(op2("-", I(1), F(-1.5)), "1- -1.5");
        q(op1("-", F(f64::INFINITY)), "- 1.0Inf");
        q(op2("-", I(1), F(f64::INFINITY)), "1-1.0Inf");
        q(op1("$", A("a")), "$a");
        q(op1("$", I(-1)), "$ -1");
        q(op1("\\", A("a")), "\\a");
        q(op1("\\", op1("\\", A("a"))), "\\ \\a");
        q(op1("\\", I(1)), "\\1");
        q(op2("-", op1("-", I(1)), I(1)), "- 1-1");
        q(op1("-", V(0)), "-_0");
        q(op1("-", A("A")), "-'A'");
        q(op1("-", S("s")), "-\"s\"");
    }

    #[test]
    fn operator_spacing_and_embracing() {
        let abc = op2(
            ":-",
            A("a"),
            op2(";", op2(",", A("b"), A("c")), op2("->", A("d"), A("e"))),
        );
        q(abc, "a:-b,c;d->e");
        q(c("f", vec![op2(";", A("a"), A("b"))]), "f((a;b))");
        q(c("f", vec![op2(",", A("a"), A("b"))]), "f((a,b))");
        q(c("f", vec![op2(":-", A("a"), A("b"))]), "f((a:-b))");
        q(l(vec![op1(":-", A("a"))]), "[(:-a)]");
        q(c("f", vec![op1(":-", A("a"))]), "f((:-a))");
        q(op2(":-", op2(":-", A("a"), A("b")), A("c")), "(a:-b):-c");
        q(op1("\\+", A("a")), "\\+a");
        q(op1("\\+", op2(",", A("a"), A("b"))), "\\+ (a,b)");
        q(op1("-", op2(",", A("a"), A("b"))), "- (a,b)");
        q(op2("-", A("a"), A("b")), "a-b");
        q(op1("\\+", op1("\\+", A("a"))), "\\+ \\+a");
        q(op2("mod", A("a"), A("b")), "a mod b");
        q(op2("is", A("x"), op2("+", I(1), I(2))), "x is 1+2");
        q(op2("rem", A("a"), A("b")), "a rem b");
        q(op2("rdiv", I(1), I(2)), "1 rdiv 2");
        q(op2("=", A("a"), A("b")), "a=b");
        q(op2(",", A("a"), A("b")), "a,b");
        q(op2("->", A("a"), A("b")), "a->b");
        // The default reader takes `a|b` for `a;b`: `'|'/2` is written
        // canonically so that it reads back (SWI-Prolog writes `a|b`).
        q(op2("|", A("a"), A("b")), "'|'(a,b)");
        q(op2(":", A("a"), op2(":", A("b"), A("c"))), "a:b:c");
        q(op2(":", op2(":", A("a"), A("b")), A("c")), "(a:b):c");
        q(op2("**", I(2), I(3)), "2**3");
        q(op2("^", I(2), op2("^", I(3), I(4))), "2^3^4");
        q(op2("^", op2("^", I(2), I(3)), I(4)), "(2^3)^4");
        q(op2("*", A("a"), op2("*", A("b"), A("c"))), "a*(b*c)");
        q(op2("mod", op2(",", A("a"), A("b")), A("c")), "(a,b)mod c");
        q(
            op2("mod", A("a"), op2("mod", A("b"), A("c"))),
            "a mod (b mod c)",
        );
        q(op1("dynamic", l(vec![A("a")])), "dynamic[a]");
        q(op1("dynamic", op2(",", A("a"), A("b"))), "dynamic a,b");
        q(op1("dynamic", A("a")), "dynamic a");
        q(op1("-", c("{}", vec![A("a")])), "- {a}");
        q(op1("-", l(vec![I(1)])), "-[1]");
        q(op2("-", op1("-", A("a")), A("b")), "-a-b");
        q(op1(":-", A("a")), ":-a");
        q(op1("?-", A("a")), "?-a");
        q(op2("=", op2("=", A("a"), A("b")), A("c")), "(a=b)=c");
        q(op2("=", A("a"), op2("=", A("b"), A("c"))), "a=(b=c)");
        q(op1("-", op2("=", A("a"), A("b"))), "- (a=b)");
        q(op1("-", op2("+", I(1), I(2))), "- (1+2)");
        q(op2("xor", I(1), I(2)), "1 xor 2");
        q(op2("*->", A("a"), A("b")), "a*->b");
        q(
            op2(",", A("a"), op2(";", A("b"), op2("->", A("c"), A("d")))),
            "a,(b;c->d)",
        );
        q(
            op2(";", op2(",", A("a"), A("b")), op2("->", A("c"), A("d"))),
            "a,b;c->d",
        );
        q(op2("-", F(1e10), I(1)), "10000000000.0-1");
        q(op2("=", A("[]"), A("[]")), "[]=[]");
        q(op2("=", I(1), A("A")), "1='A'");
        q(op2("-", A("A"), A("B")), "'A'-'B'");
        q(
            op2("-->", A("a"), op2(",", A("b"), c("{}", vec![A("c")]))),
            "a-->b,{c}",
        );
        q(c("{}", vec![op2(":-", A("a"), A("b"))]), "{a:-b}");
        q(c("{}", vec![op2(",", A("a"), A("b"))]), "{a,b}");
        q(op2(":-", A("p"), op2(";", A("a"), A("b"))), "p:-a;b");
    }

    #[test]
    fn operator_atoms_as_operands() {
        q(A("-"), "-");
        q(op2("=", A("-"), A("-")), "(-)=(-)");
        q(lt(vec![A("a")], A("-")), "[a|-]");
        q(c("{}", vec![A("-")]), "{-}");
        q(c("f", vec![A("a"), A("-")]), "f(a,-)");
        q(c("f", vec![A("+")]), "f(+)");
        q(c("f", vec![A(":-")]), "f(:-)");
        q(l(vec![A("-")]), "[-]");
        q(l(vec![A(":-")]), "[:-]");
        q(op1("-", A("-")), "- (-)");
        q(op1("-", A(":-")), "- (:-)");
        q(op1("-", op1("-", A("-"))), "- - (-)");
        q(op1("\\+", A("-")), "\\+ (-)");
        q(op2("=", A("a"), A("\\+")), "a=(\\+)");
        q(op1("-", A("+")), "- (+)");
        q(op1("+", A("-")), "+ (-)");
        q(lt(vec![A("-")], A("-")), "[-|-]");
        q(
            c("f", vec![A(";"), A("|"), A("[]"), A("{}")]),
            "f(;,'|',[],{})",
        );
    }

    #[test]
    fn atoms_and_quoting() {
        q(A("[]"), "[]");
        q(A("{}"), "{}");
        q(A("hello world"), "'hello world'");
        q(A("A"), "'A'");
        q(A(";"), ";");
        q(A("!"), "!");
        q(A(","), "','");
        q(A("|"), "'|'");
        q(A("=.."), "=..");
        q(A("it's"), "'it\\'s'");
        q(A("a\nb"), "'a\\nb'");
        q(A("\t"), "'\\t'");
        q(A(""), "''");
        q(A("a\\b"), "'a\\\\b'");
        q(A("."), "'.'");
        q(A("/*"), "'/*'");
        q(A("#"), "#");
        q(A("%"), "'%'");
        q(A("\\"), "\\");
        q(A("'"), "'\\''");
        q(A("hello\u{1}"), "'hello\\x1\\'");
        q(A("\u{1b}"), "'\\x1B\\'");
        q(A("\u{0}"), "'\\x0\\'");
        q(A("a\u{7f}b"), "'a\\x7F\\b'");
        q(A(" "), "' '");
        q(A("héllo"), "héllo");
        q(A("Été"), "'Été'");
        q(A("日本"), "日本");
        q(A("αβ"), "αβ");
        q(A("Δ"), "'Δ'");
        q(A("\u{80}"), "'\\x80\\'");
        q(A("\u{a0}"), "'\\xA0\\'");
        q(A("\u{2028}"), "'\\x2028\\'");
        q(A("\u{200b}"), "'\\x200B\\'");
        q(A("∀"), "∀");
        q(A("+→"), "+→");
        q(A("a∀"), "'a∀'");
        q(A("_a"), "'_a'");
        q(A("aB"), "aB");
        q(A("a_b"), "a_b");
        q(A("a-b"), "'a-b'");
        q(A("1a"), "'1a'");
        q(c("hello", vec![A("world")]), "hello(world)");
        q(c("Hello", vec![A("world")]), "'Hello'(world)");
        q(c("[]", vec![A("a")]), "[](a)");
        q(c("{}", vec![A("a"), A("b")]), "{}(a,b)");
        q(c("a b", vec![A("c")]), "'a b'(c)");
        q(c(",", vec![A("a"), A("b"), A("c")]), "','(a,b,c)");
        q(S("str\"ing\n"), "\"str\\\"ing\\n\"");
        q(S("it's"), "\"it's\"");
        q(S("a\\b"), "\"a\\\\b\"");
        q(S(""), "\"\"");
        assert!(atom_needs_quotes("hello world"));
        assert!(!atom_needs_quotes("hello"));
        assert!(!atom_needs_quotes("[]"));
        let mut s = String::new();
        quote_atom("it's", &mut s);
        assert_eq!(s, "'it\\'s'");
    }

    #[test]
    fn lists_and_curly() {
        q(lt(vec![A("a"), A("b")], A("c")), "[a,b|c]");
        q(lt(vec![A("a")], A("b")), "[a|b]");
        q(l(vec![A("a"), A("b"), A("c")]), "[a,b,c]");
        q(l(vec![A("a"), I(-1)]), "[a,-1]");
        q(l(vec![op1("-", I(1))]), "[- 1]");
        q(c("f", vec![op1("-", A("a"))]), "f(-a)");
        q(c("f", vec![I(-1)]), "f(-1)");
        q(c("f", vec![op1("-", I(1))]), "f(- 1)");
        q(lt(vec![op2(":-", A("a"), A("b"))], A("c")), "[(a:-b)|c]");
        q(c("{}", vec![A("x")]), "{x}");
        // A '.'/2 compound is a list pair here (the heap builds lists so).
        q(c(".", vec![A("a"), A("[]")]), "[a]");
        q(lt(vec![A("a"), A("B")], V(3)), "[a,'B'|_3]");
    }

    #[test]
    fn numbers() {
        let cases: &[(f64, &str)] = &[
            (1.0, "1.0"),
            (1.0e10, "10000000000.0"),
            (1.5e-7, "1.5e-7"),
            (0.1, "0.1"),
            (1e15, "1.0e+15"),
            (1e16, "1.0e+16"),
            (123456789012345.0, "123456789012345.0"),
            (1234567890123456.0, "1.234567890123456e+15"),
            (1e-4, "0.0001"),
            (1e-5, "1.0e-5"),
            (0.001, "0.001"),
            (-0.0, "-0.0"),
            (0.0, "0.0"),
            (1e100, "1.0e+100"),
            (std::f64::consts::PI, "3.141592653589793"),
            (f64::INFINITY, "1.0Inf"),
            (f64::NEG_INFINITY, "-1.0Inf"),
            (f64::NAN, "1.5NaN"),
            (100000.0, "100000.0"),
            (-2.5, "-2.5"),
            (5e-324, "5.0e-324"),
        ];
        for (f, s) in cases {
            let mut out = String::new();
            format_float(*f, &mut out);
            assert_eq!(&out, s, "format_float({f:e})");
        }
        q(B("12345678901234567890"), "12345678901234567890");
        q(B("-12345678901234567890"), "-12345678901234567890");
        q(
            op2("-", I(1), B("-12345678901234567890")),
            "1- -12345678901234567890",
        );
        q(I(97), "97");
    }

    #[test]
    fn numbervars_and_variables() {
        q(c("$VAR", vec![I(1)]), "B");
        q(c("$VAR", vec![I(27)]), "B1");
        q(c("$VAR", vec![A("Foo")]), "Foo");
        q(c("$VAR", vec![I(-3)]), "S_3");
        q(c("$VAR", vec![A("x")]), "'$VAR'(x)");
        q(c("$VAR", vec![S("Foo")]), "'$VAR'(\"Foo\")");
        q(c("$VAR", vec![A("_")]), "_");
        q(c("$VAR", vec![A("_G1")]), "_G1");
        q(c("$VAR", vec![A("a b")]), "'$VAR'('a b')");
        q(c("$VAR", vec![F(1.0)]), "'$VAR'(1.0)");
        q(op1("-", c("$VAR", vec![I(1)])), "-B");
        q(op2("-", I(1), c("$VAR", vec![I(1)])), "1-B");
        let t = c("$VAR", vec![I(1)]);
        assert_eq!(with(&t, &WriteOptions::default()), "$VAR(1)");
        assert_eq!(canon(&t), "'$VAR'(1)");
        q(c("f", vec![V(0), V(1), V(0)]), "f(_0,_1,_0)");
        // variable_names.
        let ft = flat(&c("f", vec![V(0), V(1), V(2)]));
        let names = vec![
            ("X".to_string(), Cell::Ref(0)),
            ("Y".to_string(), Cell::Ref(1)),
        ];
        let opts = WriteOptions {
            var_names: Some(&names),
            ..WriteOptions::default()
        };
        let mut s = String::new();
        write_term(&ft, ft.root(), &opts, &OpTable::with_defaults(), &mut s);
        assert_eq!(s, "f(X,Y,_2)");
        let names = vec![("_".to_string(), Cell::Ref(1))];
        let opts = WriteOptions {
            var_names: Some(&names),
            ..WriteOptions::default()
        };
        let mut s = String::new();
        let ft = flat(&c("f", vec![A("x"), V(1)]));
        write_term(&ft, ft.root(), &opts, &OpTable::with_defaults(), &mut s);
        assert_eq!(s, "f(x,_)");
    }

    #[test]
    fn write_canonical_and_ignore_ops() {
        let t = c("f", vec![V(0), V(1), V(0), V(2)]);
        assert_eq!(canon(&t), "f(A,_,A,_)");
        let t = c("f", vec![V(0), V(1), V(0), V(1), V(2)]);
        assert_eq!(canon(&t), "f(A,B,A,B,_)");
        assert_eq!(canon(&V(0)), "_");
        assert_eq!(canon(&c("{}", vec![A("a")])), "{}(a)");
        assert_eq!(canon(&l(vec![A("a"), A("b")])), "[a,b]");
        assert_eq!(canon(&S("str")), "\"str\"");
        assert_eq!(canon(&op2("+", I(1), I(2))), "+(1,2)");
        assert_eq!(canon(&op1("-", I(1))), "-(1)");
        assert_eq!(canon(&op1("-", op1("-", I(1)))), "-(-(1))");
        assert_eq!(canon(&op2("-", I(1), I(-1))), "-(1,-1)");
        let t = op2(":-", A("a"), op2(",", A("b"), A("c")));
        assert_eq!(canon(&t), ":-(a,','(b,c))");
        assert_eq!(canon(&op2("=", A("-"), A("-"))), "=(-,-)");
        assert_eq!(canon(&op1("-", A("-"))), "-(-)");
        assert_eq!(canon(&op2("^", op1("-", I(2)), I(2))), "^(-(2),2)");
        assert_eq!(canon(&op1("\\+", A("a"))), "\\+(a)");
        assert_eq!(canon(&op2("+", A("a"), A("B"))), "+(a,'B')");
        let io = WriteOptions {
            ignore_ops: true,
            ..WriteOptions::default()
        };
        assert_eq!(with(&t, &io), ":-(a,,(b,c))");
        assert_eq!(with(&c("{}", vec![A("a")]), &io), "{a}");
        assert_eq!(with(&op1("-", I(1)), &io), "-(1)");
        let sp = WriteOptions {
            ignore_ops: true,
            spacing_next_argument: true,
            ..WriteOptions::default()
        };
        assert_eq!(with(&op2("+", I(1), I(2)), &sp), "+(1, 2)");
        let bt = WriteOptions {
            brace_terms: false,
            ..WriteOptions::default()
        };
        assert_eq!(with(&c("{}", vec![A("a")]), &bt), "{}(a)");
        let dl = WriteOptions {
            dotlists: true,
            ..WriteOptions::default()
        };
        assert_eq!(with(&l(vec![I(1), I(2)]), &dl), ".(1,.(2,[]))");
    }

    #[test]
    fn write_and_print() {
        let t = c("f", vec![A("A"), A("b c"), S("s")]);
        assert_eq!(w(&t), "f(A,b c,s)");
        assert_eq!(with(&t, &WriteOptions::print()), "f('A','b c',\"s\")");
        assert_eq!(w(&S("a\nb")), "a\nb");
        assert_eq!(w(&A("it's")), "it's");
        assert_eq!(w(&c("$VAR", vec![I(1)])), "B");
        assert_eq!(w(&op2("=", A("-"), A("-"))), "(-)=(-)");
        assert_eq!(w(&op1("-", A("-"))), "- (-)");
        assert_eq!(w(&op2("rem", I(1), I(2))), "1 rem 2");
        assert_eq!(w(&A("")), "");
        let sp = WriteOptions {
            spacing_next_argument: true,
            ..WriteOptions::default()
        };
        assert_eq!(w(&A("x")), "x");
        assert_eq!(with(&lt(vec![A("a"), A("b")], A("c")), &sp), "[a, b|c]");
        let t = c(
            "f",
            vec![A("a"), op2(",", A("b"), A("c")), op2("|", A("d"), A("e"))],
        );
        assert_eq!(with(&t, &sp), "f(a, (b, c), (d| e))");
        let iso = WriteOptions {
            quoted: true,
            iso: true,
            ..WriteOptions::default()
        };
        assert_eq!(with(&op2("|", A("a"), A("b")), &iso), "a|b");
        let p999 = WriteOptions {
            priority: 999,
            ..WriteOptions::default()
        };
        assert_eq!(with(&op2(":-", A("a"), A("b")), &p999), "(a:-b)");
        assert_eq!(with(&A("-"), &p999), "-");
    }

    #[test]
    fn max_depth() {
        let list = l((1..=9).map(I).collect());
        let g = c("f", vec![c("g", vec![c("h", vec![c("i", vec![A("j")])])])]);
        let f4 = c("f", vec![A("a"), A("b"), A("c"), A("d")]);
        let sum = op2(
            "+",
            op2("+", op2("+", op2("+", I(1), I(2)), I(3)), I(4)),
            I(5),
        );
        let nested = l(vec![
            A("a"),
            l(vec![A("b"), l(vec![A("c"), l(vec![A("d")])])]),
        ]);
        let hello = c("hello", vec![A("world"), l(vec![I(1), I(2)])]);
        let fs = l(vec![
            c("f", vec![A("x")]),
            c("g", vec![A("y")]),
            c("h", vec![A("z")]),
        ]);
        let expected: [[&str; 7]; 4] = [
            [
                "[...|...]",
                "f(...)",
                "f(...,...,...,...)",
                "... + ...",
                "[...|...]",
                "hello(...,...)",
                "[...|...]",
            ],
            [
                "[1|...]",
                "f(g(...))",
                "f(a,b,c,d)",
                "... + ... + 5",
                "[a|...]",
                "hello(world,[...|...])",
                "[f(...)|...]",
            ],
            [
                "[1,2|...]",
                "f(g(h(...)))",
                "f(a,b,c,d)",
                "... + ... + 4+5",
                "[a,[...|...]]",
                "hello(world,[1|...])",
                "[f(x),g(...)|...]",
            ],
            [
                "[1,2,3|...]",
                "f(g(h(i(...))))",
                "f(a,b,c,d)",
                "... + ... + 3+4+5",
                "[a,[b|...]]",
                "hello(world,[1,2])",
                "[f(x),g(y),h(...)]",
            ],
        ];
        let terms = [list, g, f4, sum, nested, hello, fs];
        for (d, row) in expected.iter().enumerate() {
            let opts = WriteOptions {
                max_depth: d + 1,
                ..WriteOptions::default()
            };
            for (t, e) in terms.iter().zip(row.iter()) {
                assert_eq!(&with(t, &opts), e, "max_depth({})", d + 1);
            }
        }
    }

    /// Run `f` on a thread with a 2 MB stack, the default for spawned threads,
    /// to show that the writer does not recurse over the term's depth.
    fn on_small_stack<F: FnOnce() + Send + 'static>(f: F) {
        std::thread::Builder::new()
            .stack_size(2 * 1024 * 1024)
            .spawn(f)
            .expect("spawn")
            .join()
            .expect("no stack overflow");
    }

    const BIG: u32 = 1_000_000;

    #[test]
    fn long_list_does_not_overflow() {
        on_small_stack(|| {
            let ft = nested(BIG, Cell::Atom(atoms::NIL), |k, tail| {
                vec![Cell::Int(k as i64 % 10), tail]
            });
            let s = written(&ft, &WriteOptions::writeq());
            assert_eq!(s.len(), 2 * BIG as usize + 1);
            assert!(s.starts_with("[0,1,2,"));
            assert!(s.ends_with(",8,9]"));
        });
    }

    #[test]
    fn deep_compound_does_not_overflow() {
        on_small_stack(|| {
            let f = Atom::new("f");
            let a = Cell::Atom(Atom::new("a"));
            let ft = nested(BIG, a, |_, arg| vec![Cell::Fun(f, 1), arg]);
            let s = written(&ft, &WriteOptions::writeq());
            assert_eq!(s.len(), 3 * BIG as usize + 1);
            assert!(s.starts_with("f(f(f("));
            assert_eq!(&s[2 * BIG as usize - 2..2 * BIG as usize + 3], "f(a))");
            assert!(s.ends_with(")))"));
            // Canonical naming scans the term too.
            let s = written(&ft, &WriteOptions::canonical());
            assert_eq!(s.len(), 3 * BIG as usize + 1);
            // And a deep prefix-operator chain.
            let ft = nested(BIG, a, |_, arg| vec![Cell::Fun(atoms::MINUS, 1), arg]);
            let s = written(&ft, &WriteOptions::writeq());
            assert!(s.starts_with("- - -"));
            assert!(s.ends_with("- -a"));
        });
    }

    #[test]
    fn long_operator_chain_does_not_overflow() {
        on_small_stack(|| {
            // a :- b0, b1, ..., right-nested, and a left-nested sum.
            let b = Cell::Atom(Atom::new("b"));
            let mut ft = nested(BIG, b, |_, rest| vec![Cell::Fun(atoms::COMMA, 2), b, rest]);
            let at = ft.cells.len() as u32;
            let body = ft.cells[0];
            ft.cells.push(Cell::Fun(atoms::NECK, 2));
            ft.cells.push(Cell::Atom(Atom::new("a")));
            ft.cells.push(body);
            ft.cells[0] = Cell::Cmp(at);
            let s = written(&ft, &WriteOptions::writeq());
            assert_eq!(s.len(), 3 + 2 * BIG as usize + 1);
            assert!(s.starts_with("a:-b,b,b"));

            let one = Cell::Int(1);
            let ft = nested(BIG, one, |_, sum| vec![Cell::Fun(atoms::PLUS, 2), sum, one]);
            let s = written(&ft, &WriteOptions::writeq());
            assert_eq!(s.len(), 2 * BIG as usize + 1);
            assert!(s.starts_with("1+1+1"));
        });
    }
}
