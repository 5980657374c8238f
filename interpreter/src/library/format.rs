//! The engine of `format/2,3`: SWI-Prolog's format directives, turned into
//! text.
//!
//! The builtin hands over the format text, the argument list already turned
//! into a slice, and the output column at entry; this module produces the text
//! or a [`FormatError`] that the builtin turns into the ISO error term SWI-Prolog
//! throws. Column handling follows SWI-Prolog: the text since the last column
//! stop is held back as a pending segment together with its `~t` fill points,
//! and a column stop (`~N|`, `~N+`) distributes the padding over those points
//! the way SWI does (evenly, the remainder from the middle out), so that
//! tables line up byte for byte with SWI's output.

use crate::library::args::single_char;
use crate::reader::OpTable;
use crate::term::write::{format_float, write_term, StopCheck, WriteOptions};
use crate::term::{atoms, Cell, Store};
use num_bigint::BigInt;
use num_traits::{Signed, ToPrimitive};

/// Why `format/2` failed. Each maps to the error SWI-Prolog throws.
#[derive(Clone, Debug, PartialEq)]
pub enum FormatError {
    /// A directive needs an argument and none is left:
    /// `format('not enough arguments')`.
    NotEnoughArguments,
    /// Arguments remain after the format text: `format('too many arguments')`.
    TooManyArguments,
    /// `~*c` without a non-negative integer argument:
    /// ``format('no or negative integer for `*\' argument')``.
    StarArgument,
    /// An argument is unbound where a value is needed: `instantiation_error`.
    Instantiation,
    /// The argument does not suit the directive:
    /// `format_argument_type(Directive, Culprit)`.
    ArgumentType(char, Cell),
    /// `type_error(Expected, Culprit)`. `~d`, `~e`, `~f`, `~g` and `~r`
    /// evaluate an argument that is not a number, as SWI-Prolog does; without
    /// an evaluator this is `Type("evaluable", Culprit)`, which the caller
    /// reports as `type_error(evaluable, Name/Arity)`.
    Type(&'static str, Cell),
    /// `domain_error(Domain, Culprit)`, e.g. a radix outside 2..36.
    Domain(&'static str, Cell),
    /// No such directive: `existence_error(format_character, C)`. `None`: the
    /// text ended inside a directive.
    UnknownDirective(Option<char>),
    /// A count, column or precision so large that the output could not be
    /// held (`resource_error(memory)`).
    TooLarge(i64),
}

impl std::fmt::Display for FormatError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FormatError::NotEnoughArguments => f.write_str("not enough arguments"),
            FormatError::TooManyArguments => f.write_str("too many arguments"),
            FormatError::StarArgument => f.write_str("no or negative integer for `*' argument"),
            FormatError::Instantiation => {
                f.write_str("arguments are not sufficiently instantiated")
            }
            FormatError::ArgumentType(c, _) => {
                write!(f, "illegal argument to format sequence ~{c}")
            }
            FormatError::Type(t, _) => write!(f, "type error: {t} expected"),
            FormatError::Domain(d, _) => write!(f, "domain error: {d} expected"),
            FormatError::UnknownDirective(Some(c)) => {
                write!(f, "format_character `{c}' does not exist")
            }
            FormatError::UnknownDirective(None) => {
                f.write_str("format text ends inside a directive")
            }
            FormatError::TooLarge(n) => write!(f, "format argument {n} is too large"),
        }
    }
}

/// A number an evaluator returns for `~d`, `~e`, `~f`, `~g`, `~r`.
#[derive(Clone, Debug, PartialEq)]
pub enum FormatNumber {
    /// A small integer.
    Int(i64),
    /// A big integer.
    Big(BigInt),
    /// A float.
    Flt(f64),
}

/// Evaluates an argument that is not a number (`format("~d", [1+2])` prints
/// `3` in SWI-Prolog); the engine supplies its arithmetic.
pub type Evaluator<'e> = dyn FnMut(Cell) -> Result<FormatNumber, FormatError> + 'e;

/// Largest count, column or precision honoured; beyond it the output would
/// not fit in memory anyway.
const LIMIT: i64 = 1 << 24;

/// Format `args` according to `fmt`, appending to `out`. `column_start` is the
/// output column at entry, so that `~t~20|` lines up after earlier output on
/// the line. On error, `out` holds the text produced before the error (SWI
/// prints it too). `eval` evaluates the argument of a numeric directive that
/// is not a number; without one, such an argument is a type error. `stop`
/// is the writers' stop check for `~w` and its kin (`WriteOptions::stop`).
#[allow(clippy::too_many_arguments)]
pub fn format_with<S: Store>(
    store: &S,
    fmt: &str,
    args: &[Cell],
    ops: &OpTable,
    out: &mut String,
    column_start: usize,
    eval: Option<&mut Evaluator>,
    stop: Option<StopCheck<'_>>,
) -> Result<(), FormatError> {
    let mut st = State {
        stop,
        store,
        ops,
        out,
        seg: String::new(),
        fills: Vec::new(),
        column: column_start,
        tab_stop: 0,
        args,
        next_arg: 0,
        eval,
    };
    let r = st.run(fmt);
    st.flush();
    r
}

/// The formatter's state.
struct State<'s, 'o, 'e, 'f, S: Store> {
    /// Stops the writer of `~w` and its kin (`WriteOptions::stop`).
    stop: Option<StopCheck<'s>>,
    store: &'s S,
    ops: &'s OpTable,
    out: &'o mut String,
    /// Text since the last column stop, held back until the stop says how to
    /// pad it.
    seg: String,
    /// Fill points in `seg`: byte offset and fill character.
    fills: Vec<(usize, char)>,
    /// Current output column, pending text included.
    column: usize,
    /// Column of the last column stop (what `~+` counts from).
    tab_stop: usize,
    args: &'s [Cell],
    next_arg: usize,
    eval: Option<&'e mut Evaluator<'f>>,
}

/// The column after writing `c` at `col`, as SWI-Prolog's format counts.
fn update_column(col: usize, c: char) -> usize {
    match c {
        '\n' => 0,
        '\t' => (col + 1) | 7,
        '\u{8}' => col.saturating_sub(1),
        _ => col + 1,
    }
}

/// Padding sizes for `n` fill points sharing `space` columns: equal shares,
/// and the remainder handed out from the middle point outwards, alternating
/// right and left. Like SWI-Prolog, a remainder that would fall outside the
/// points is dropped (only possible with five or more points).
fn distribute(n: usize, space: usize) -> Vec<usize> {
    let share = space / n;
    let mut sizes = vec![share; n];
    let mid = (n / 2) as i64;
    for k in 0..(space - share * n) as i64 {
        let idx = if k % 2 == 1 { mid + k } else { mid - k };
        if let Some(s) = usize::try_from(idx).ok().and_then(|i| sizes.get_mut(i)) {
            *s += 1;
        }
    }
    sizes
}

/// Insert `,` between groups of three digits.
fn group3(digits: &str) -> String {
    let mut s = String::with_capacity(digits.len() + digits.len() / 3);
    let lead = digits.len() % 3;
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (i + 3 - lead).is_multiple_of(3) {
            s.push(',');
        }
        s.push(c);
    }
    s
}

/// `~Nd` / `~ND`: the integer with a decimal point `frac` digits from the
/// right, digit groups for `~D`.
fn format_decimal(v: &BigInt, frac: usize, group: bool) -> String {
    let mut digits = v.abs().to_string();
    let mut s = String::new();
    if v.is_negative() {
        s.push('-');
    }
    if frac > 0 && digits.len() <= frac {
        digits = format!("{}{}", "0".repeat(frac + 1 - digits.len()), digits);
    }
    let (int, rest) = digits.split_at(digits.len() - frac);
    if group {
        s.push_str(&group3(int));
    } else {
        s.push_str(int);
    }
    if frac > 0 {
        s.push('.');
        s.push_str(rest);
    }
    s
}

/// C's text for a NaN or infinity, or `None` for a finite float.
fn c_special(x: f64, upper: bool) -> Option<String> {
    let s = if x.is_nan() {
        if x.is_sign_negative() {
            "-nan"
        } else {
            "nan"
        }
    } else if x.is_infinite() {
        if x < 0.0 {
            "-inf"
        } else {
            "inf"
        }
    } else {
        return None;
    };
    Some(if upper {
        s.to_uppercase()
    } else {
        s.to_string()
    })
}

/// C's `%.Nf`.
fn c_fixed(x: f64, prec: usize) -> String {
    c_special(x, false).unwrap_or_else(|| format!("{x:.prec$}"))
}

/// Split Rust's `1.5e3` into mantissa and exponent.
fn split_exp(s: &str) -> (&str, i64) {
    match s.split_once('e') {
        Some((m, e)) => (m, e.parse().unwrap_or(0)),
        None => (s, 0),
    }
}

/// C's `%.Ne` / `%.NE`.
fn c_exp(x: f64, prec: usize, upper: bool) -> String {
    if let Some(s) = c_special(x, upper) {
        return s;
    }
    let s = format!("{x:.prec$e}");
    let (m, e) = split_exp(&s);
    let sign = if e < 0 { '-' } else { '+' };
    let e_char = if upper { 'E' } else { 'e' };
    format!("{m}{e_char}{sign}{:02}", e.unsigned_abs())
}

/// Remove trailing zeros of a fraction, and the dot if nothing is left.
fn trim_fraction(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// C's `%.Ng` / `%.NG`.
fn c_general(x: f64, prec: usize, upper: bool) -> String {
    if let Some(s) = c_special(x, upper) {
        return s;
    }
    let p = prec.max(1);
    let exp = if x == 0.0 {
        0
    } else {
        let s = format!("{:.*e}", p - 1, x);
        split_exp(&s).1
    };
    if exp < p as i64 && exp >= -4 {
        let s = c_fixed(x, (p as i64 - 1 - exp) as usize);
        trim_fraction(&s).to_string()
    } else {
        let s = c_exp(x, p - 1, upper);
        let at = s.find(['e', 'E']).unwrap_or(s.len());
        let (m, e) = s.split_at(at);
        format!("{}{}", trim_fraction(m), e)
    }
}

impl<S: Store> State<'_, '_, '_, '_, S> {
    /// Append text to the pending segment, keeping track of the column.
    fn emit(&mut self, s: &str) {
        for c in s.chars() {
            self.column = update_column(self.column, c);
        }
        self.seg.push_str(s);
    }

    fn emit_char(&mut self, c: char) {
        self.column = update_column(self.column, c);
        self.seg.push(c);
    }

    /// Write out the pending segment unpadded.
    fn flush(&mut self) {
        self.out.push_str(&self.seg);
        self.seg.clear();
        self.fills.clear();
    }

    /// A column stop at `stop`: pad the pending segment at its fill points
    /// (at its end if it has none) to reach the column, then write it out.
    fn column_stop(&mut self, stop: usize) {
        if stop > self.column {
            if self.fills.is_empty() {
                self.fills.push((self.seg.len(), ' '));
            }
            let sizes = distribute(self.fills.len(), stop - self.column);
            let mut from = 0;
            for (&(at, fill), &n) in self.fills.iter().zip(sizes.iter()) {
                self.out.push_str(&self.seg[from..at]);
                self.out.extend(std::iter::repeat_n(fill, n));
                from = at;
            }
            self.out.push_str(&self.seg[from..]);
            self.seg.clear();
            self.fills.clear();
            self.column = stop;
        } else {
            self.flush();
        }
        self.tab_stop = self.column;
    }

    fn next(&mut self) -> Result<Cell, FormatError> {
        let c = self
            .args
            .get(self.next_arg)
            .copied()
            .ok_or(FormatError::NotEnoughArguments)?;
        self.next_arg += 1;
        Ok(self.store.deref(c))
    }

    /// The next argument as a number, evaluating it if need be.
    fn number(&mut self, directive: char) -> Result<(FormatNumber, Cell), FormatError> {
        let c = self.next()?;
        let n = match c {
            Cell::Int(i) => FormatNumber::Int(i),
            Cell::Big(i) => FormatNumber::Big(self.store.big(i).clone()),
            Cell::Flt(f) => FormatNumber::Flt(f),
            Cell::Ref(_) => return Err(FormatError::Instantiation),
            Cell::Str(_) => return Err(FormatError::ArgumentType(directive, c)),
            _ => match self.eval.as_mut() {
                Some(eval) => eval(c)?,
                None => return Err(FormatError::Type("evaluable", c)),
            },
        };
        Ok((n, c))
    }

    /// The next argument as an integer (`~d`, `~D`, `~r`, `~R`).
    fn integer(&mut self, directive: char) -> Result<BigInt, FormatError> {
        match self.number(directive)? {
            (FormatNumber::Int(i), _) => Ok(BigInt::from(i)),
            (FormatNumber::Big(b), _) => Ok(b),
            (FormatNumber::Flt(_), c) => Err(FormatError::ArgumentType(directive, c)),
        }
    }

    /// The text of the next argument for `~s`: a code or char list, a string
    /// or an atom.
    fn text(&mut self) -> Result<String, FormatError> {
        let c = self.next()?;
        match c {
            Cell::Str(i) => return Ok(self.store.string(i).to_string()),
            Cell::Atom(a) if a == atoms::NIL => return Ok(String::new()),
            Cell::Atom(a) => return Ok(a.name().to_string()),
            Cell::Lst(_) => {}
            _ => return Err(FormatError::ArgumentType('s', c)),
        }
        let mut s = String::new();
        let mut l = c;
        loop {
            match l {
                Cell::Atom(a) if a == atoms::NIL => return Ok(s),
                Cell::Lst(at) => {
                    let ch = match self.store.deref(self.store.cell(at)) {
                        Cell::Int(code) => u32::try_from(code).ok().and_then(char::from_u32),
                        e => single_char(e),
                    };
                    match ch {
                        Some(ch) => s.push(ch),
                        None => return Err(FormatError::ArgumentType('s', c)),
                    }
                    l = self.store.deref(self.store.cell(at + 1));
                }
                _ => return Err(FormatError::ArgumentType('s', c)),
            }
        }
    }

    /// The text of the next argument for `~a`: any atomic term.
    fn atomic(&mut self) -> Result<String, FormatError> {
        let c = self.next()?;
        Ok(match c {
            Cell::Atom(a) => a.name().to_string(),
            Cell::Str(i) => self.store.string(i).to_string(),
            Cell::Int(i) => i.to_string(),
            Cell::Big(i) => self.store.big(i).to_string(),
            Cell::Flt(f) => {
                let mut s = String::new();
                format_float(f, &mut s);
                s
            }
            _ => return Err(FormatError::ArgumentType('a', c)),
        })
    }

    fn write(&mut self, opts: &WriteOptions) -> Result<(), FormatError> {
        let c = self.next()?;
        let mut s = String::new();
        let opts = WriteOptions {
            stop: self.stop,
            ..*opts
        };
        write_term(self.store, c, &opts, self.ops, &mut s);
        self.emit(&s);
        Ok(())
    }

    fn run(&mut self, fmt: &str) -> Result<(), FormatError> {
        let mut chars = fmt.chars().peekable();
        while let Some(c) = chars.next() {
            if c != '~' {
                self.emit_char(c);
                continue;
            }
            // The numeric argument: digits, `*` (from the arguments) or a
            // backquoted character.
            let mut arg: Option<i64> = None;
            match chars.peek().copied() {
                Some('*') => {
                    chars.next();
                    match self.next()? {
                        Cell::Int(n) if n >= 0 => arg = Some(n),
                        _ => return Err(FormatError::StarArgument),
                    }
                }
                Some('`') => {
                    chars.next();
                    match chars.next() {
                        Some(fill) => arg = Some(fill as i64),
                        None => return Err(FormatError::UnknownDirective(None)),
                    }
                }
                Some(d) if d.is_ascii_digit() => {
                    let mut n: i64 = 0;
                    while let Some(d) = chars.peek().and_then(|d| d.to_digit(10)) {
                        n = n.saturating_mul(10).saturating_add(d as i64);
                        chars.next();
                    }
                    arg = Some(n);
                }
                _ => {}
            }
            if let Some(n) = arg {
                if n > LIMIT {
                    return Err(FormatError::TooLarge(n));
                }
            }
            // SWI-Prolog 9's `:` modifier (locale-specific grouping); the
            // default locale groups nothing, so it changes nothing here.
            if chars.peek() == Some(&':') {
                chars.next();
            }
            let Some(d) = chars.next() else {
                return Err(FormatError::UnknownDirective(None));
            };
            let count = arg.map(|n| n as usize);
            self.directive(d, arg, count)?;
        }
        if self.next_arg < self.args.len() {
            return Err(FormatError::TooManyArguments);
        }
        Ok(())
    }

    fn directive(
        &mut self,
        d: char,
        arg: Option<i64>,
        count: Option<usize>,
    ) -> Result<(), FormatError> {
        match d {
            'w' => self.write(&WriteOptions::write())?,
            'p' => self.write(&WriteOptions::print())?,
            'q' => self.write(&WriteOptions::writeq())?,
            'k' => self.write(&WriteOptions::canonical())?,
            'a' => {
                let s = self.atomic()?;
                self.emit(&s);
            }
            'c' => {
                let c = self.next()?;
                let ch = match c {
                    Cell::Int(code) => u32::try_from(code).ok().and_then(char::from_u32),
                    _ => None,
                };
                let ch = ch.ok_or(FormatError::ArgumentType('c', c))?;
                for _ in 0..count.unwrap_or(1) {
                    self.emit_char(ch);
                }
            }
            'd' | 'D' => {
                let v = self.integer(d)?;
                let s = format_decimal(&v, count.unwrap_or(0), d == 'D');
                self.emit(&s);
            }
            'r' | 'R' => {
                let radix = arg.unwrap_or(8);
                let v = self.integer(d)?;
                if !(2..=36).contains(&radix) {
                    return Err(FormatError::Domain("radix", Cell::Int(radix)));
                }
                let mut s = v.to_str_radix(radix as u32);
                if d == 'R' {
                    s.make_ascii_uppercase();
                }
                self.emit(&s);
            }
            'e' | 'E' | 'f' | 'g' | 'G' => {
                let prec = count.unwrap_or(6);
                let (n, _) = self.number(d)?;
                let s = match (d, n) {
                    // SWI prints big integers exactly under ~f.
                    ('f', FormatNumber::Big(b)) => {
                        let mut s = b.to_string();
                        if prec > 0 {
                            s.push('.');
                            s.extend(std::iter::repeat_n('0', prec));
                        }
                        s
                    }
                    (d, n) => {
                        let x = match n {
                            FormatNumber::Int(i) => i as f64,
                            FormatNumber::Big(b) => b.to_f64().unwrap_or(f64::NAN),
                            FormatNumber::Flt(f) => f,
                        };
                        match d {
                            'f' => c_fixed(x, prec),
                            'e' => c_exp(x, prec, false),
                            'E' => c_exp(x, prec, true),
                            'g' => c_general(x, prec, false),
                            _ => c_general(x, prec, true),
                        }
                    }
                };
                self.emit(&s);
            }
            's' => {
                let s = self.text()?;
                self.emit(&s);
            }
            'i' => {
                self.next()?;
            }
            '~' => self.emit_char('~'),
            'n' | 'N' => {
                let mut n = count.unwrap_or(1);
                if d == 'N' && self.column == 0 {
                    n = n.saturating_sub(1);
                }
                for _ in 0..n {
                    self.emit_char('\n');
                }
            }
            't' => {
                let fill = arg
                    .and_then(|n| u32::try_from(n).ok())
                    .and_then(char::from_u32)
                    .unwrap_or(' ');
                self.fills.push((self.seg.len(), fill));
            }
            '|' => {
                let stop = count.unwrap_or(self.column);
                self.column_stop(stop);
            }
            '+' => {
                let stop = self.tab_stop + count.unwrap_or(8);
                self.column_stop(stop);
            }
            _ => return Err(FormatError::UnknownDirective(Some(d))),
        }
        Ok(())
    }
}

#[cfg(test)]
// 3.14159 is the number the SWI transcripts used, not an attempt at PI.
#[allow(clippy::approx_constant)]
mod tests {
    //! Expected texts are SWI-Prolog 9.0.4's output for the same calls.

    use super::*;
    use crate::term::test_terms::{build, l, lt, T, T::*};
    use crate::term::{Atom, FlatTerm};

    fn run_at(fmt: &str, args: &[T], col: usize) -> (String, Result<(), FormatError>) {
        let mut ft = FlatTerm::default();
        let cells: Vec<Cell> = args.iter().map(|a| build(&mut ft, a)).collect();
        let ops = OpTable::with_defaults();
        let mut out = String::new();
        let r = format_with(&ft, fmt, &cells, &ops, &mut out, col, None, None);
        (out, r)
    }

    #[track_caller]
    fn ok(fmt: &str, args: &[T], expected: &str) {
        let (out, r) = run_at(fmt, args, 0);
        assert_eq!(r, Ok(()), "format({fmt:?})");
        assert_eq!(out, expected, "format({fmt:?})");
    }

    #[track_caller]
    fn err(fmt: &str, args: &[T]) -> FormatError {
        match run_at(fmt, args, 0).1 {
            Err(e) => e,
            Ok(()) => panic!("format({fmt:?}) should fail"),
        }
    }

    #[test]
    fn writing_directives() {
        ok(
            "~w ~q ~a ~p~n",
            &[
                C("-", vec![A("a"), A("B")]),
                C("-", vec![A("B"), S("s")]),
                A("x y"),
                A("C"),
            ],
            "a-B 'B'-\"s\" x y 'C'\n",
        );
        ok("~~ ~k", &[C("+", vec![I(1), I(2)])], "~ +(1,2)");
        ok("~p", &[C("$VAR", vec![I(1)])], "B");
        ok("~q", &[lt(vec![A("a"), A("B")], V(0))], "[a,'B'|_0]");
        ok("~p", &[S("str")], "\"str\"");
        ok("~q", &[S("str")], "\"str\"");
        ok("~w", &[C("f", vec![C("$VAR", vec![I(3)])])], "f(D)");
        ok(
            "~p",
            &[C("f", vec![C("$VAR", vec![I(3)]), S("s"), A("A b")])],
            "f(D,\"s\",'A b')",
        );
        ok(
            "~k",
            &[C(
                "f",
                vec![
                    A("A"),
                    C("$VAR", vec![I(1)]),
                    l(vec![A("a")]),
                    C("{}", vec![A("b")]),
                    S("s"),
                ],
            )],
            "f('A','$VAR'(1),[a],{}(b),\"s\")",
        );
        ok("~w", &[C("-", vec![I(1)])], "- 1");
        ok("~q", &[C("-", vec![A("A"), A("[]")])], "'A'-[]");
        ok("~w", &[A("[]")], "[]");
        ok("~i~w", &[A("skipped"), A("shown")], "shown");
        ok("~ic~w", &[A("a"), A("b")], "cb");
    }

    #[test]
    fn atomic_and_text() {
        ok("~a", &[I(1)], "1");
        ok("~a", &[F(1.5)], "1.5");
        ok("~a", &[I(-1)], "-1");
        ok("~a", &[S("string")], "string");
        ok("~a~a", &[A("abc"), A("d")], "abcd");
        ok(
            "~s and ~s",
            &[l(vec![I(104), I(105)]), S("str")],
            "hi and str",
        );
        ok("~s", &[l(vec![A("a"), A("b")])], "ab");
        ok("~s", &[A("abc")], "abc");
        ok("~s", &[A("[]")], "");
        ok("~s", &[S("a\tb")], "a\tb");
        ok("~c~3c", &[I(65), I(66)], "ABBB");
        ok("~*c", &[I(4), I(120)], "xxxx");
        ok("~c", &[I(128512)], "😀");
    }

    #[test]
    fn integers() {
        ok(
            "~d ~2d ~3d ~1d ~3d",
            &[I(1234), I(1234), I(5), I(-17), I(-5)],
            "1234 12.34 0.005 -1.7 -0.005",
        );
        ok(
            "~D ~2D ~D",
            &[I(1234567), I(1234567), I(-1234)],
            "1,234,567 12,345.67 -1,234",
        );
        ok(
            "~d",
            &[B("123456789012345678901234567890")],
            "123456789012345678901234567890",
        );
        ok(
            "~D",
            &[B("123456789012345678901234567890")],
            "123,456,789,012,345,678,901,234,567,890",
        );
        ok(
            "~3d",
            &[B("1234567890123456789012")],
            "1234567890123456789.012",
        );
        ok("~D ~3D", &[I(123), I(1234567)], "123 1,234.567");
        ok("~0d ~0D", &[I(42), I(4200)], "42 4,200");
        ok("~2d ~2d ~5d", &[I(-5), I(5), I(123)], "-0.05 0.05 0.00123");
        ok("~2D", &[I(-1234567)], "-12,345.67");
        ok("~1d ~3d", &[I(0), I(-1234)], "0.0 -1.234");
        ok("~d", &[I(0)], "0");
        ok("~:d", &[I(1234567)], "1234567");
        ok(
            "~8r ~16r ~16R ~2r ~36r",
            &[I(255), I(255), I(255), I(5), I(123456)],
            "377 ff FF 101 2n9c",
        );
        ok("~r", &[I(10)], "12");
        ok("~2r ~16r", &[I(-5), I(-255)], "-101 -ff");
        ok(
            "~8r",
            &[B("123456789012345678901234567890")],
            "143564417755415637016711617605322",
        );
    }

    #[test]
    fn floats() {
        ok(
            "~2f ~0f ~4f ~f",
            &[F(3.14159), F(2.5), I(1), I(10)],
            "3.14 2 1.0000 10.000000",
        );
        ok(
            "~2f",
            &[B("12345678901234567890")],
            "12345678901234567890.00",
        );
        ok(
            "~0f",
            &[B("123456789012345678901234567890")],
            "123456789012345678901234567890",
        );
        ok(
            "~2f",
            &[B("-123456789012345678901234567890")],
            "-123456789012345678901234567890.00",
        );
        // Small integers go through a float, as in SWI.
        ok(
            "~2f ~0f",
            &[I(9007199254740993), I(9007199254740993)],
            "9007199254740992.00 9007199254740992",
        );
        ok(
            "~e ~3e ~0e",
            &[F(3.14159), I(1000), F(1.5)],
            "3.141590e+00 1.000e+03 2e+00",
        );
        ok("~g ~g ~g", &[F(0.1), F(100000000.0), I(1)], "0.1 1e+08 1");
        ok(
            "~g ~g ~g ~g ~g",
            &[F(1.0e-5), F(0.0001), F(123456.0), F(1234567.0), F(0.5)],
            "1e-05 0.0001 123456 1.23457e+06 0.5",
        );
        ok("~e", &[B("12345678901234567890")], "1.234568e+19");
        ok("~e", &[B("123456789012345678901234567890")], "1.234568e+29");
        ok(
            "~e ~g",
            &[I(9007199254740993), I(9007199254740993)],
            "9.007199e+15 9.0072e+15",
        );
        ok(
            "~2e|~3g|~10f",
            &[F(1.0), F(2.0), F(3.0)],
            "1.00e+00|2|3.0000000000",
        );
        ok(
            "~0e ~1e ~15e",
            &[F(123.456), F(123.456), F(0.1)],
            "1e+02 1.2e+02 1.000000000000000e-01",
        );
        ok(
            "~e ~f ~2f",
            &[F(f64::INFINITY), F(f64::INFINITY), F(f64::NAN)],
            "inf inf nan",
        );
        ok("~f ~2f", &[F(-0.0), F(-1.005)], "-0.000000 -1.00");
        ok(
            "~2f ~2f ~2f",
            &[F(0.125), F(0.375), F(2.675)],
            "0.12 0.38 2.67",
        );
        ok("~20f", &[F(0.1)], "0.10000000000000000555");
        ok("~2f ~1f", &[I(-7), F(0.05)], "-7.00 0.1");
        ok("~f", &[F(1.0e20)], "100000000000000000000.000000");
        ok("~e ~4g", &[F(0.0), F(3.14159)], "0.000000e+00 3.142");
        ok("~G ~E", &[F(1.0e-10), F(12.5)], "1E-10 1.250000E+01");
        ok("~2e", &[I(100)], "1.00e+02");
        ok("~g", &[I(100000)], "100000");
        ok(
            "~e ~3e",
            &[F(1.0e100), F(-0.00012345)],
            "1.000000e+100 -1.234e-04",
        );
        ok("~g ~g", &[F(1.0e100), F(0.0)], "1e+100 0");
        ok(
            "~10g ~g ~15g ~20g",
            &[F(1.0 / 3.0), F(0.1), F(0.1), F(0.1)],
            "0.3333333333 0.1 0.1 0.10000000000000000555",
        );
        ok(
            "~0g ~1g ~0e ~0f ~0f ~0f ~0f",
            &[F(2.5), F(2.5), F(2.5), F(2.5), F(3.5), F(0.5), F(-0.5)],
            "2 2 2e+00 2 4 0 -0",
        );
    }

    #[test]
    fn columns() {
        ok("[~t~w~10|]", &[A("abc")], "[      abc]");
        ok("[~w~t~10|]", &[A("abc")], "[abc      ]");
        ok("[~t~w~t~10|]", &[A("abc")], "[   abc   ]");
        ok("[~t~w~t~11|]", &[A("abc")], "[   abc    ]");
        ok("[~w~t~3|]", &[A("abcdef")], "[abcdef]");
        ok("[~t~w~3|]", &[A("abcdef")], "[abcdef]");
        ok(
            "~w~t~8+~w~t~8+~w",
            &[A("a"), A("b"), A("c")],
            "a       b       c",
        );
        ok(
            "~w~t~8+~w~t~8+~w",
            &[A("abcdefghij"), A("b"), A("c")],
            "abcdefghijb       c",
        );
        ok("~w~8+~w", &[A("abcdefghij"), A("b")], "abcdefghijb");
        ok("~w~8|~w", &[A("abcdefghij"), A("b")], "abcdefghijb");
        ok("~w~8|~w", &[A("ab"), A("b")], "ab      b");
        ok("~t~w~8+~t~w~8+", &[A("ab"), A("b")], "      ab       b");
        ok("~`-t~30|", &[], &"-".repeat(30));
        ok("~`*t~w~`*t~20|", &[A("hello")], "*******hello********");
        ok(
            "~a~t~15|~w~n",
            &[A("name"), A("value")],
            "name           value\n",
        );
        ok("~t~d~6|~t~d~6+", &[I(12), I(345)], "    12   345");
        ok("~t~2f~10|", &[F(3.14159)], "      3.14");
        ok("col~t~20|end", &[], "col                 end");
        ok("~`xt~t~20|", &[], "xxxxxxxxxx          ");
        ok("~t~t~20|", &[], &" ".repeat(20));
        ok("a~tb~tc~20|", &[], "a        b         c");
        ok("a~tb~tc~tdd~21|", &[], "a     b      c     dd");
        ok("~+~w", &[A("x")], "        x");
        ok(
            "~w~30|~w",
            &[A("a"), A("b")],
            &format!("a{}b", " ".repeat(29)),
        );
        ok(
            "~w~t~4|~w~t~4+~w",
            &[A("abcdef"), A("gh"), A("i")],
            "abcdefgh  i",
        );
        ok(
            "~w~t~4|~w~t~4+~w",
            &[A("abcdef"), A("ghijk"), A("i")],
            "abcdefghijki",
        );
        ok("~w~4|~w~4|~w", &[A("abcdef"), A("gh"), A("i")], "abcdefghi");
        ok(
            "~w~t~10|~w~t~5|~w",
            &[A("ab"), A("cd"), A("e")],
            "ab        cde",
        );
        ok(
            "~w~t~10|~w~t~5+~w",
            &[A("ab"), A("cd"), A("e")],
            "ab        cd   e",
        );
        ok("~w~|~w~t~5+~w", &[A("ab"), A("cd"), A("e")], "abcd   e");
        ok("ab~tcd~2|ef", &[], "abcdef");
        ok("ab~t~10|~nxy~t~5|z", &[], "ab        \nxy   z");
        ok("a\tb~t~12|c", &[], "a\tb    c");
        ok("~t~a~10|", &[A("xy\nz")], "         xy\nz");
        ok("~t~w~10|~t~w~5+", &[I(12), I(3)], "        12    3");
        ok(
            "~w~t~w~20|~w",
            &[A("a"), A("b"), A("c")],
            &format!("a{}bc", " ".repeat(18)),
        );
        ok(
            "~`-t~t~`=t~30|",
            &[],
            &format!("{}{}{}", "-".repeat(10), " ".repeat(10), "=".repeat(10)),
        );
        ok(
            "~a~t~a~20|~a",
            &[A("left"), A("right"), A("!")],
            "left           right!",
        );
        ok("~8|abc", &[], "        abc");
        ok("~8|~t~w~5+", &[A("x")], "            x");
        ok("~t~8|", &[], "        ");
        ok("~ta~t~8|", &[], "   a    ");
        ok("~ta~t~t~9|", &[], "  a      ");
        ok("~ta~t~t~t~10|", &[], "  a       ");
        ok("~t~w~t~w~10|", &[A("a"), A("b")], "    a    b");
        ok("~3|~a~t~3+~a", &[A("ab"), A("c")], "   ab c");
        ok(
            "~w~t~5+~w~t~5+~w~t~5+",
            &[A("a"), A("b"), A("c")],
            "a    b    c    ",
        );
        ok(
            "~20|~w~t~5+~w",
            &[A("a"), A("b")],
            &format!("{}a    b", " ".repeat(20)),
        );
        ok("~w~t~w~5|", &[A("a\tb"), A("c")], "a\tbc");
        ok("~t", &[], "");
        ok("~ta~t", &[], "a");
        ok("~w~t", &[A("abc")], "abc");
    }

    #[test]
    fn fill_distribution_matches_swi() {
        // Five and more fill points: SWI drops part of the remainder.
        ok("~`at~`bt~`ct~`dt~`et~17|", &[], "aaabbbccccddddeee");
        ok("~`at~`bt~`ct~`dt~`et~18|", &[], "aaaabbbccccddddeee");
        ok("~`at~`bt~`ct~`dt~`et~19|", &[], "aaaabbbccccddddeee");
        ok("~`at~`bt~`ct~`dt~21|", &[], "aaaaabbbbbccccccddddd");
        ok("~`at~`bt~`ct~`dt~22|", &[], "aaaaabbbbbccccccdddddd");
        ok("~`at~`bt~`ct~`dt~`et~`ft~22|", &[], "aaabbbbcccddddeeeefff");
        ok("~`at~`bt~`ct~`dt~`et~`ft~23|", &[], "aaabbbbcccddddeeeefff");
        ok(
            "~`at~`bt~`ct~`dt~`et~`ft~`gt~25|",
            &[],
            "aaabbbbcccddddeeeefffgggg",
        );
        ok(
            "~`at~`bt~`ct~`dt~`et~`ft~`gt~27|",
            &[],
            "aaabbbbcccddddeeeefffgggg",
        );
        ok(
            "~`at~`bt~`ct~`dt~`et~`ft~`gt~30|",
            &[],
            "aaaabbbbccccdddddeeeeeffffgggg",
        );
    }

    #[test]
    fn column_at_entry_and_newlines() {
        assert_eq!(run_at("~t~w~10|", &[A("x")], 3).0, "      x");
        assert_eq!(run_at("~w~t~5+|", &[A("x")], 3).0, "x |");
        assert_eq!(run_at("~w~5+|", &[A("x")], 3).0, "x |");
        assert_eq!(run_at("~w~5+|", &[A("x")], 8).0, "x|");
        assert_eq!(run_at("~t~5|~w", &[A("x")], 3).0, "  x");
        assert_eq!(run_at("~N~w", &[A("x")], 3).0, "\nx");
        ok("abc~Ndef~N~Nx", &[], "abc\ndef\nx");
        ok("~3n", &[], "\n\n\n");
        ok("~w~N~w~N", &[A("a"), A("b")], "a\nb\n");
        ok("~2n", &[], "\n\n");
    }

    #[test]
    fn errors() {
        assert_eq!(
            err("~d", &[A("a")]),
            FormatError::Type("evaluable", Cell::Atom(Atom::new("a")))
        );
        assert_eq!(
            err("~d", &[F(1.0)]),
            FormatError::ArgumentType('d', Cell::Flt(1.0))
        );
        assert!(matches!(
            err("~a", &[C("f", vec![A("x")])]),
            FormatError::ArgumentType('a', _)
        ));
        assert!(matches!(
            err("~a", &[V(0)]),
            FormatError::ArgumentType('a', Cell::Ref(_))
        ));
        assert_eq!(err("~w ~w", &[A("a")]), FormatError::NotEnoughArguments);
        assert_eq!(run_at("~w ~w", &[A("a")], 0).0, "a ");
        assert_eq!(err("~w", &[A("a"), A("b")]), FormatError::TooManyArguments);
        assert_eq!(run_at("~w", &[A("a"), A("b")], 0).0, "a");
        assert_eq!(
            err("~z", &[A("a")]),
            FormatError::UnknownDirective(Some('z'))
        );
        assert_eq!(err("abc~", &[]), FormatError::UnknownDirective(None));
        assert_eq!(err("~`", &[]), FormatError::UnknownDirective(None));
        assert!(matches!(
            err("~s", &[I(12)]),
            FormatError::ArgumentType('s', _)
        ));
        assert!(matches!(
            err("~s", &[lt(vec![I(97)], V(0))]),
            FormatError::ArgumentType('s', _)
        ));
        assert!(matches!(
            err("~s", &[l(vec![I(-1)])]),
            FormatError::ArgumentType('s', _)
        ));
        assert!(matches!(
            err("~s", &[V(0)]),
            FormatError::ArgumentType('s', _)
        ));
        assert!(matches!(
            err("~c", &[A("a")]),
            FormatError::ArgumentType('c', _)
        ));
        assert!(matches!(
            err("~c", &[I(-1)]),
            FormatError::ArgumentType('c', _)
        ));
        assert!(matches!(
            err("~c", &[V(0)]),
            FormatError::ArgumentType('c', _)
        ));
        assert_eq!(
            err("~1r", &[I(5)]),
            FormatError::Domain("radix", Cell::Int(1))
        );
        assert_eq!(
            err("~37r", &[I(5)]),
            FormatError::Domain("radix", Cell::Int(37))
        );
        assert!(matches!(
            err("~8r", &[F(1.0)]),
            FormatError::ArgumentType('r', _)
        ));
        assert_eq!(err("~d", &[V(0)]), FormatError::Instantiation);
        assert_eq!(err("~e", &[V(0)]), FormatError::Instantiation);
        assert!(matches!(
            err("~e", &[A("a")]),
            FormatError::Type("evaluable", _)
        ));
        assert_eq!(err("~*c", &[A("a"), I(120)]), FormatError::StarArgument);
        assert_eq!(err("~*c", &[I(-1), I(120)]), FormatError::StarArgument);
        assert_eq!(err("~*c", &[V(0), I(120)]), FormatError::StarArgument);
        assert_eq!(err("~i", &[]), FormatError::NotEnoughArguments);
        assert!(matches!(
            err("~99999999999999999999c", &[I(65)]),
            FormatError::TooLarge(_)
        ));
    }

    #[test]
    fn evaluator() {
        let mut ft = FlatTerm::default();
        let sum = build(&mut ft, &C("+", vec![I(1), I(2)]));
        let ops = OpTable::with_defaults();
        let mut out = String::new();
        let mut eval = |_c: Cell| Ok(FormatNumber::Int(3));
        let r = format_with(
            &ft,
            "~d ~2f",
            &[sum, sum],
            &ops,
            &mut out,
            0,
            Some(&mut eval),
            None,
        );
        assert_eq!(r, Ok(()));
        assert_eq!(out, "3 3.00");
        let mut out = String::new();
        let mut eval = |_c: Cell| Ok(FormatNumber::Flt(2.0));
        let r = format_with(&ft, "~d", &[sum], &ops, &mut out, 0, Some(&mut eval), None);
        assert_eq!(r, Err(FormatError::ArgumentType('d', sum)));
    }

    #[test]
    fn helpers() {
        assert_eq!(group3("1"), "1");
        assert_eq!(group3("123"), "123");
        assert_eq!(group3("1234"), "1,234");
        assert_eq!(group3("123456"), "123,456");
        assert_eq!(distribute(2, 17), vec![8, 9]);
        assert_eq!(distribute(3, 16), vec![5, 6, 5]);
        assert_eq!(distribute(1, 0), vec![0]);
        assert!(FormatError::TooManyArguments
            .to_string()
            .contains("too many"));
    }
}
