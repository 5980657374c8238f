//! The tokenizer: Prolog text to ISO 13211-1 tokens (section 6.4), one at a
//! time.
//!
//! The parser pulls tokens on demand from a [`Lexer`] that walks a `&str` by
//! byte offset, so reading a clause is one pass over its text and no token
//! list is ever built. The small recognizers (names, digits, layout) are nom 8
//! parsers; quoted items are scanned chunk by chunk so that an atom without
//! escapes is borrowed from the text rather than copied. Every token records
//! whether layout came before it, because ISO distinguishes `foo(` (functional
//! notation, 6.3.3) from `foo (`, and SWI-Prolog distinguishes `-1` from `- 1`.
//! Errors carry a resume offset so that the reader can skip to the end of a bad
//! clause; text that ends inside a quoted item or a block comment is
//! [`LexError::Incomplete`], so that the REPL can ask for another line.

use crate::term::chars::is_symbol_char;
use crate::term::{atoms, Atom};
use nom::branch::alt;
use nom::bytes::complete::{tag, take_till, take_until, take_while, take_while1};
use nom::character::complete::{char, digit1, hex_digit1, oct_digit1, one_of, satisfy};
use nom::combinator::{opt, recognize};
use nom::multi::many0_count;
use nom::{IResult, Parser};
use num_bigint::BigInt;
use std::borrow::Cow;

/// What a token is.
#[derive(Clone, Debug, PartialEq)]
pub enum TokenKind<'a> {
    /// A name (ISO 6.4.2): letter-digit (`foo`), symbol-char (`=..`), solo
    /// (`!`, `;`) or quoted (`'hello world'`). `quoted` is true for the last
    /// kind: a quoted `'-'` does not start a negative number.
    Name {
        /// The atom the name denotes.
        atom: Atom,
        /// Whether it was written between single quotes.
        quoted: bool,
    },
    /// A variable (6.4.3), as written (`_` is the anonymous one).
    Var(&'a str),
    /// An integer that fits `i64` (always non-negative: the sign is the
    /// parser's business).
    Int(i64),
    /// An integer that does not fit `i64`.
    BigInt(BigInt),
    /// A float (non-negative).
    Float(f64),
    /// A double-quoted list (6.4.6), escapes already processed.
    DoubleQuoted(Cow<'a, str>),
    /// A back-quoted string (6.4.7), escapes already processed.
    BackQuoted(Cow<'a, str>),
    /// `(`; whether it is ISO's `open ct` is told by `layout_before`.
    Open,
    /// `)`
    Close,
    /// `[`
    OpenList,
    /// `]`
    CloseList,
    /// `{`
    OpenCurly,
    /// `}`
    CloseCurly,
    /// `,` (unquoted: the quoted `','` is a [`TokenKind::Name`]).
    Comma,
    /// `|` (unquoted).
    Bar,
    /// The end token (6.4.8): `.` followed by layout, `%` or the end of text.
    End,
    /// The end of the text.
    Eof,
}

/// A token and where it lies in the text.
#[derive(Clone, Debug, PartialEq)]
pub struct Token<'a> {
    /// What it is.
    pub kind: TokenKind<'a>,
    /// Byte offset of its first character.
    pub start: usize,
    /// Byte offset just past it.
    pub end: usize,
    /// Whether layout or a comment came right before it.
    pub layout_before: bool,
}

/// Why no token could be read.
#[derive(Clone, Debug, PartialEq)]
pub enum LexError {
    /// The text ends inside a quoted item, a `0'` literal or a block comment.
    Incomplete,
    /// The text at `at` is not a token.
    Syntax {
        /// Byte offset of the bad token's start.
        at: usize,
        /// Byte offset where tokenizing can go on (past the bad token).
        resume: usize,
        /// What was wrong, SWI-style.
        message: &'static str,
    },
}

/// A tokenizer positioned in a text.
#[derive(Clone, Debug)]
pub struct Lexer<'a> {
    text: &'a str,
    pos: usize,
    /// Tokenize ISO 13211-1 to the letter (the `iso` flag): no SWI escapes,
    /// no literal layout but the space in quoted items, octal and hex escapes
    /// closed by `\`, no digit groups, no exponent without a fraction, no
    /// `1.0Inf`, no back-quoted strings, `0''` only as `0'''`.
    iso: bool,
}

/// nom's plain error: recognizers fail softly through it, except for an
/// unclosed block comment, which is a hard failure.
type NomErr<'a> = nom::error::Error<&'a str>;

/// A failure inside one token.
enum TokErr<'a> {
    Incomplete,
    Bad {
        message: &'static str,
        resume: &'a str,
    },
}

type TokResult<'a> = Result<(&'a str, TokenKind<'a>), TokErr<'a>>;

impl<'a> Lexer<'a> {
    /// A lexer at byte offset `pos` of `text` (moved forward to a character
    /// boundary if it is inside one, and clamped to the text).
    pub fn new(text: &'a str, pos: usize) -> Lexer<'a> {
        let mut pos = pos.min(text.len());
        while !text.is_char_boundary(pos) {
            pos += 1;
        }
        Lexer {
            text,
            pos,
            iso: false,
        }
    }

    /// The same lexer, strict ISO or SWI-lenient.
    pub fn with_iso(mut self, iso: bool) -> Lexer<'a> {
        self.iso = iso;
        self
    }

    /// Byte offset of the next character not consumed.
    pub fn pos(&self) -> usize {
        self.pos
    }

    fn offset(&self, rest: &str) -> usize {
        // Every `rest` is a suffix of `text`.
        self.text.len() - rest.len()
    }

    /// The next token, skipping layout and comments before it. At the end of
    /// the text this is [`TokenKind::Eof`], again and again. After an error the
    /// lexer stands past the bad token, so that tokenizing can go on.
    pub fn next_token(&mut self) -> Result<Token<'a>, LexError> {
        let input = self.text.get(self.pos..).unwrap_or("");
        let (rest, skipped) = match layout(input) {
            Ok((rest, n)) => (rest, n > 0),
            Err(_) => {
                // The only hard failure in layout is an unclosed `/*`.
                self.pos = self.text.len();
                return Err(LexError::Incomplete);
            }
        };
        let start = self.offset(rest);
        match token(rest, self.iso) {
            Ok((after, kind)) => {
                self.pos = self.offset(after);
                Ok(Token {
                    kind,
                    start,
                    end: self.pos,
                    layout_before: skipped,
                })
            }
            Err(TokErr::Incomplete) => {
                self.pos = self.text.len();
                Err(LexError::Incomplete)
            }
            Err(TokErr::Bad { message, resume }) => {
                // Always make progress, even if a recognizer resumed in place.
                self.pos = self.offset(resume).max(start + 1).min(self.text.len());
                while !self.text.is_char_boundary(self.pos) {
                    self.pos += 1;
                }
                Err(LexError::Syntax {
                    at: start,
                    resume: self.pos,
                    message,
                })
            }
        }
    }
}

/// Byte offset just past the next end token at or after `from`, skipping
/// quoted items and comments as tokens do and stepping over bad tokens. `None`
/// if the text ends first. The reader uses it to resynchronize after a syntax
/// error, as SWI-Prolog does when consulting.
pub fn skip_to_end(text: &str, from: usize) -> Option<usize> {
    let mut lexer = Lexer::new(text, from);
    loop {
        match lexer.next_token() {
            Ok(Token {
                kind: TokenKind::End,
                end,
                ..
            }) => return Some(end),
            Ok(Token {
                kind: TokenKind::Eof,
                ..
            })
            | Err(LexError::Incomplete) => return None,
            Ok(_) | Err(LexError::Syntax { .. }) => {}
        }
    }
}

/// Layout characters (6.4.1); a byte-order mark counts as layout too.
fn is_layout(c: char) -> bool {
    c.is_whitespace() || c == '\u{feff}'
}

/// Characters that go on a letter-digit name or a variable (6.4.2, 6.4.3).
fn is_alnum(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Characters that start a variable: capital letters and `_`.
fn is_var_start(c: char) -> bool {
    c == '_' || c.is_uppercase()
}

/// Characters that start a letter-digit name: small letters, and letters
/// without case (as SWI-Prolog reads CJK text).
fn is_name_start(c: char) -> bool {
    c.is_alphabetic() && !c.is_uppercase()
}

fn line_comment(i: &str) -> IResult<&str, &str, NomErr<'_>> {
    recognize((char('%'), take_till(|c| c == '\n'))).parse(i)
}

/// `/* ... */` (not nested, 6.4.1); a missing `*/` is a hard failure.
fn block_comment(i: &str) -> IResult<&str, &str, NomErr<'_>> {
    let (body, _) = tag("/*").parse(i)?;
    match take_until::<_, _, NomErr<'_>>("*/").parse(body) {
        Ok((rest, _)) => {
            let (rest, _) = tag("*/").parse(rest)?;
            Ok((rest, i))
        }
        Err(_) => Err(nom::Err::Failure(NomErr::new(
            i,
            nom::error::ErrorKind::TakeUntil,
        ))),
    }
}

/// Layout text: blanks and comments, counted.
fn layout(i: &str) -> IResult<&str, usize, NomErr<'_>> {
    many0_count(alt((take_while1(is_layout), line_comment, block_comment))).parse(i)
}

/// One token from `i`, which starts right after layout.
fn token(i: &str, iso: bool) -> TokResult<'_> {
    let mut chars = i.chars();
    let Some(c) = chars.next() else {
        return Ok((i, TokenKind::Eof));
    };
    let after = chars.as_str();
    let kind = match c {
        '(' => TokenKind::Open,
        ')' => TokenKind::Close,
        '[' => TokenKind::OpenList,
        ']' => TokenKind::CloseList,
        '{' => TokenKind::OpenCurly,
        '}' => TokenKind::CloseCurly,
        ',' => TokenKind::Comma,
        '|' => TokenKind::Bar,
        '!' => plain(atoms::CUT),
        ';' => plain(atoms::SEMI),
        '\'' => {
            let (rest, text) = quoted(after, '\'', iso)?;
            return Ok((
                rest,
                TokenKind::Name {
                    atom: Atom::new(&text),
                    quoted: true,
                },
            ));
        }
        '"' => {
            let (rest, text) = quoted(after, '"', iso)?;
            return Ok((rest, TokenKind::DoubleQuoted(text)));
        }
        // ISO has the back-quoted string token but no term for it (6.4.7).
        '`' if iso => {
            return Err(TokErr::Bad {
                message: "back-quoted strings are not ISO",
                resume: skip_quoted(after, '`', iso).unwrap_or(""),
            })
        }
        '`' => {
            let (rest, text) = quoted(after, '`', iso)?;
            return Ok((rest, TokenKind::BackQuoted(text)));
        }
        '0'..='9' => return number(i, iso),
        '.' if after.is_empty() || after.starts_with(|c: char| is_layout(c) || c == '%') => {
            TokenKind::End
        }
        c if is_var_start(c) => {
            let (rest, name) = word(i, is_var_start);
            return Ok((rest, TokenKind::Var(name)));
        }
        c if is_name_start(c) => {
            let (rest, name) = word(i, is_name_start);
            return Ok((rest, plain(Atom::new(name))));
        }
        c if is_symbol_char(c) => {
            let (rest, name) = take_while1::<_, _, NomErr<'_>>(is_symbol_char)
                .parse(i)
                .unwrap_or((after, i.get(..c.len_utf8()).unwrap_or("")));
            return Ok((rest, plain(Atom::new(name))));
        }
        _ => {
            return Err(TokErr::Bad {
                message: "illegal character",
                resume: after,
            })
        }
    };
    Ok((after, kind))
}

fn plain(atom: Atom) -> TokenKind<'static> {
    TokenKind::Name {
        atom,
        quoted: false,
    }
}

/// A letter-digit name or a variable: a first character then alphanumerics.
fn word(i: &str, first: fn(char) -> bool) -> (&str, &str) {
    let r: IResult<&str, &str, NomErr<'_>> =
        recognize((satisfy(first), take_while(is_alnum))).parse(i);
    r.unwrap_or(("", i))
}

/// The body of a quoted item after its opening quote `q` (6.4.2.1): `qq`
/// stands for `q`, `\` starts an escape. Borrowed when there is neither.
fn quoted(i: &str, q: char, iso: bool) -> Result<(&str, Cow<'_, str>), TokErr<'_>> {
    // ISO: a layout character other than the space is no quoted character
    // (6.4.2.1); it must be written as an escape.
    let stop = |c: char| c == q || c == '\\' || (iso && is_layout(c) && c != ' ');
    let (mut rest, chunk) = take_till::<_, _, NomErr<'_>>(stop)
        .parse(i)
        .unwrap_or(("", i));
    if let Some(after) = rest.strip_prefix(q) {
        if !after.starts_with(q) {
            return Ok((after, Cow::Borrowed(chunk)));
        }
    }
    let mut out = String::from(chunk);
    loop {
        let mut chars = rest.chars();
        match chars.next() {
            None => return Err(TokErr::Incomplete),
            Some(c) if c != q && c != '\\' => {
                return match skip_quoted(chars.as_str(), q, iso) {
                    Some(resume) => Err(TokErr::Bad {
                        message: "layout in a quoted item",
                        resume,
                    }),
                    None => Err(TokErr::Incomplete),
                };
            }
            Some('\\') => match escape(chars.as_str(), iso) {
                Ok((after, Some(c))) => {
                    out.push(c);
                    rest = after;
                }
                Ok((after, None)) => rest = after,
                Err(EscErr::Incomplete) => return Err(TokErr::Incomplete),
                Err(EscErr::Bad(message, after)) => {
                    return match skip_quoted(after, q, iso) {
                        Some(resume) => Err(TokErr::Bad { message, resume }),
                        None => Err(TokErr::Incomplete),
                    }
                }
            },
            Some(c) => {
                // `c` is the quote: doubled, it stands for itself.
                let after = chars.as_str();
                match after.strip_prefix(q) {
                    Some(after2) => {
                        out.push(c);
                        rest = after2;
                    }
                    None => return Ok((after, Cow::Owned(out))),
                }
            }
        }
        let (after, chunk) = take_till::<_, _, NomErr<'_>>(stop)
            .parse(rest)
            .unwrap_or(("", rest));
        out.push_str(chunk);
        rest = after;
    }
}

/// Past the closing quote of a quoted item whose body (or what is left of it)
/// is `i`, stepping over escapes (valid or not) and doubled quotes; `None` if
/// the text ends first.
fn skip_quoted(i: &str, q: char, iso: bool) -> Option<&str> {
    let mut rest = i;
    loop {
        let mut chars = rest.chars();
        match chars.next()? {
            '\\' => {
                let after = chars.as_str();
                rest = match escape(after, iso) {
                    Ok((after, _)) => after,
                    Err(EscErr::Incomplete) => return None,
                    Err(EscErr::Bad(_, after)) => after,
                };
            }
            c if c == q => {
                let after = chars.as_str();
                match after.strip_prefix(q) {
                    Some(after2) => rest = after2,
                    None => return Some(after),
                }
            }
            _ => rest = chars.as_str(),
        }
    }
}

/// A bad escape sequence: why, and the text after it.
enum EscErr<'a> {
    Incomplete,
    Bad(&'static str, &'a str),
}

/// An escape sequence after its `\` (6.4.2.1, plus SWI's `\e`, `\s`, `\c`,
/// `\uXXXX` and `\UXXXXXXXX`). `None` for a line continuation (`\` newline,
/// or `\c` and the layout after it).
fn escape(i: &str, iso: bool) -> Result<(&str, Option<char>), EscErr<'_>> {
    let mut chars = i.chars();
    let c = chars.next().ok_or(EscErr::Incomplete)?;
    let rest = chars.as_str();
    if iso && matches!(c, 'e' | 's' | 'c' | 'u' | 'U' | '\r' | 'z') {
        return Err(EscErr::Bad(BAD_ESCAPE, rest));
    }
    let simple = match c {
        'n' => '\n',
        't' => '\t',
        'r' => '\r',
        'a' => '\x07',
        'b' => '\x08',
        'f' => '\x0c',
        'v' => '\x0b',
        'e' => '\x1b',
        's' => ' ',
        '\\' | '\'' | '"' | '`' => c,
        '\n' => return Ok((rest, None)),
        // SWI-Prolog's `\c`: skip the layout that follows.
        'c' => return Ok((rest.trim_start_matches(is_layout), None)),
        '\r' => return Ok((rest.strip_prefix('\n').unwrap_or(rest), None)),
        '0'..='7' => {
            let (after, digits) =
                oct_digit1::<_, NomErr<'_>>(i).map_err(|_| EscErr::Bad(BAD_ESCAPE, rest))?;
            return code_escape(after, digits, 8, true, iso);
        }
        'x' => {
            let (after, digits) = hex_digit1::<_, NomErr<'_>>(rest).map_err(|_| {
                if rest.is_empty() {
                    EscErr::Incomplete
                } else {
                    EscErr::Bad(BAD_ESCAPE, rest)
                }
            })?;
            return code_escape(after, digits, 16, true, iso);
        }
        'u' | 'U' => {
            let n = if c == 'u' { 4 } else { 8 };
            let digits = rest
                .get(..n)
                .filter(|d| d.chars().all(|c| c.is_ascii_hexdigit()));
            return match digits {
                Some(d) => code_escape(rest.get(n..).unwrap_or(""), d, 16, false, iso),
                None if rest.len() < n => Err(EscErr::Incomplete),
                None => Err(EscErr::Bad(BAD_ESCAPE, rest)),
            };
        }
        _ => return Err(EscErr::Bad(BAD_ESCAPE, rest)),
    };
    Ok((rest, Some(simple)))
}

const BAD_ESCAPE: &str = "unknown character escape";

/// The character with code `digits` in `radix`; ISO closes octal and hex
/// escapes with `\`, which we take when present (SWI-Prolog is as lenient)
/// and require under `iso`.
fn code_escape<'a>(
    after: &'a str,
    digits: &str,
    radix: u32,
    closing: bool,
    iso: bool,
) -> Result<(&'a str, Option<char>), EscErr<'a>> {
    let after = if closing {
        match after.strip_prefix('\\') {
            Some(a) => a,
            None if iso => return Err(EscErr::Bad("unclosed character code escape", after)),
            None => after,
        }
    } else {
        after
    };
    u32::from_str_radix(digits, radix)
        .ok()
        .and_then(char::from_u32)
        .map(|c| (after, Some(c)))
        .ok_or(EscErr::Bad("illegal character code", after))
}

/// Decimal digits, with SWI-Prolog's `_` digit groups (`1_000_000`).
fn decimal(i: &str) -> IResult<&str, &str, NomErr<'_>> {
    recognize((digit1, many0_count((char('_'), digit1)))).parse(i)
}

/// `.digits` and an optional exponent: a fraction needs a digit after the
/// dot, so `1.` is `1` and an end token.
fn fraction(i: &str) -> IResult<&str, &str, NomErr<'_>> {
    recognize((char('.'), digit1, opt(exponent))).parse(i)
}

/// `e`, an optional sign, digits. Alone after an integer (`1e10`) it makes a
/// float, as in SWI-Prolog.
fn exponent(i: &str) -> IResult<&str, &str, NomErr<'_>> {
    recognize((one_of("eE"), opt(one_of("+-")), digit1)).parse(i)
}

/// A number token (6.4.4): integer, `0'c`, `0x`/`0o`/`0b`, or float.
fn number(i: &str, iso: bool) -> TokResult<'_> {
    let digits = if iso {
        digit1::<_, NomErr<'_>>(i)
    } else {
        decimal(i)
    };
    let Ok((rest, digits)) = digits else {
        return Err(TokErr::Bad {
            message: "illegal number",
            resume: i.get(1..).unwrap_or(""),
        });
    };
    if digits == "0" {
        if let Some(r) = rest.strip_prefix('\'') {
            // ISO: `0'` is a character code only before a single quoted
            // character: a quote is `''`, and `\` newline (a continuation)
            // is none, so `0''1` and `0'\` newline `+'1` are `0` followed
            // by a quoted name (conformity #120, #213).
            if iso && (r.starts_with("\\\n") || (r.starts_with('\'') && !r.starts_with("''"))) {
                return Ok((rest, TokenKind::Int(0)));
            }
            return char_code(r, iso);
        }
        let radix = match rest.as_bytes().first() {
            Some(b'x') => 16,
            Some(b'o') => 8,
            Some(b'b') => 2,
            _ => 0,
        };
        if radix != 0 {
            let body = rest.get(1..).unwrap_or("");
            if let Ok((after, ds)) =
                take_while1::<_, _, NomErr<'_>>(|c: char| c.is_digit(radix)).parse(body)
            {
                return Ok((after, integer(ds, radix)));
            }
        }
    }
    // ISO: a float has a fraction (`1e10` is `1` and the name `e10`).
    let float_tail = if iso {
        fraction(rest)
    } else {
        alt((fraction, exponent)).parse(rest)
    };
    let Ok((mut after, tail)) = float_tail else {
        return Ok((rest, integer(digits, 10)));
    };
    let mut text = String::with_capacity(digits.len() + tail.len());
    text.extend(digits.chars().filter(|&c| c != '_'));
    text.push_str(tail);
    let mut value = text.parse::<f64>().unwrap_or(f64::INFINITY);
    // SWI-Prolog writes infinities and NaNs as `1.0Inf`, `1.5NaN`.
    let special = tag::<_, _, NomErr<'_>>("Inf")
        .parse(after)
        .map(|(r, _)| (r, f64::INFINITY))
        .or_else(|_| {
            tag::<_, _, NomErr<'_>>("NaN")
                .parse(after)
                .map(|(r, _)| (r, f64::NAN))
        });
    match special {
        Ok((r, v)) if !iso && !r.starts_with(is_alnum) => {
            after = r;
            value = v;
        }
        _ if value.is_infinite() => {
            return Err(TokErr::Bad {
                message: "float overflow",
                resume: after,
            });
        }
        _ => {}
    }
    Ok((after, TokenKind::Float(value)))
}

/// An integer from its digits (`_` groups allowed), big when it must be.
fn integer(digits: &str, radix: u32) -> TokenKind<'static> {
    let clean: Cow<'_, str> = if digits.contains('_') {
        Cow::Owned(digits.chars().filter(|&c| c != '_').collect())
    } else {
        Cow::Borrowed(digits)
    };
    match i64::from_str_radix(&clean, radix) {
        Ok(v) => TokenKind::Int(v),
        Err(_) => match big_from_digits(clean.as_bytes(), radix) {
            Some(b) => TokenKind::BigInt(b),
            None => TokenKind::Int(0),
        },
    }
}

/// Digits below this many are read by `num-bigint` itself.
const BIG_DIGITS_DIRECT: usize = 2_000;

/// The integer that unsigned `digits` in `radix` write, by halves: the
/// high half times `radix` to the low half's length, plus the low half.
/// `num-bigint` reads digits one machine word at a time into the whole
/// number, which is quadratic: a 2,200,000-digit integer (`X is (-96) ^
/// 1114112` written and read back by `term_to_atom/2`) took 13 s to read,
/// uninterruptible (found by the `run_program` fuzz target). By halves the
/// multiplications are `num-bigint`'s sub-quadratic ones: 0.5 s. The
/// recursion is as deep as the number of halvings (a dozen for the
/// longest integer arithmetic makes), not as the term.
fn big_from_digits(digits: &[u8], radix: u32) -> Option<BigInt> {
    if digits.len() <= BIG_DIGITS_DIRECT {
        return BigInt::parse_bytes(digits, radix);
    }
    let low = digits.len() / 2;
    let (hi, lo) = digits.split_at(digits.len() - low);
    let hi = big_from_digits(hi, radix)?;
    let lo = big_from_digits(lo, radix)?;
    if lo.sign() == num_bigint::Sign::Minus {
        return None;
    }
    Some(hi * BigInt::from(radix).pow(low as u32) + lo)
}

/// The character after `0'` (6.4.4): one character, an escape, or a quote
/// written `''` (SWI-Prolog also takes a single `'`).
fn char_code(i: &str, iso: bool) -> TokResult<'_> {
    let mut chars = i.chars();
    let c = chars.next().ok_or(TokErr::Incomplete)?;
    let rest = chars.as_str();
    let (after, code) = match c {
        '\\' => match escape(rest, iso) {
            Ok((after, Some(c))) => (after, c),
            Ok((after, None)) => {
                return Err(TokErr::Bad {
                    message: "illegal character code",
                    resume: after,
                })
            }
            Err(EscErr::Incomplete) => return Err(TokErr::Incomplete),
            Err(EscErr::Bad(message, after)) => {
                return Err(TokErr::Bad {
                    message,
                    resume: after,
                })
            }
        },
        '\'' => (rest.strip_prefix('\'').unwrap_or(rest), '\''),
        c if c.is_control() || (iso && is_layout(c) && c != ' ') => {
            return Err(TokErr::Bad {
                message: "illegal character code",
                resume: rest,
            })
        }
        c => (rest, c),
    };
    Ok((after, TokenKind::Int(i64::from(u32::from(code)))))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<TokenKind<'_>> {
        let mut lx = Lexer::new(text, 0);
        let mut out = Vec::new();
        loop {
            match lx.next_token() {
                Ok(Token {
                    kind: TokenKind::Eof,
                    ..
                }) => return out,
                Ok(t) => out.push(t.kind),
                Err(e) => panic!("lex error {e:?} in {text:?}"),
            }
        }
    }

    fn name(s: &str) -> TokenKind<'static> {
        plain(Atom::new(s))
    }

    fn qname(s: &str) -> TokenKind<'static> {
        TokenKind::Name {
            atom: Atom::new(s),
            quoted: true,
        }
    }

    fn first_err(text: &str) -> LexError {
        let mut lx = Lexer::new(text, 0);
        loop {
            match lx.next_token() {
                Ok(Token {
                    kind: TokenKind::Eof,
                    ..
                }) => panic!("no error in {text:?}"),
                Ok(_) => {}
                Err(e) => return e,
            }
        }
    }

    #[test]
    fn names_and_punctuation() {
        use TokenKind::*;
        assert_eq!(
            kinds("foo(X, _y) :- \\+ a =.. b; !, [c|d]{}."),
            vec![
                name("foo"),
                Open,
                Var("X"),
                Comma,
                Var("_y"),
                Close,
                name(":-"),
                name("\\+"),
                name("a"),
                name("=.."),
                name("b"),
                name(";"),
                name("!"),
                Comma,
                OpenList,
                name("c"),
                Bar,
                name("d"),
                CloseList,
                OpenCurly,
                CloseCurly,
                End
            ]
        );
    }

    #[test]
    fn end_token_needs_layout() {
        use TokenKind::*;
        assert_eq!(kinds("a.b"), vec![name("a"), name("."), name("b")]);
        assert_eq!(kinds("a.%c"), vec![name("a"), End]);
        assert_eq!(kinds("a."), vec![name("a"), End]);
        assert_eq!(
            kinds("'.'(a). "),
            vec![qname("."), Open, name("a"), Close, End]
        );
        assert_eq!(
            kinds("X = '.'."),
            vec![Var("X"), name("="), qname("."), End]
        );
        assert_eq!(kinds("+. "), vec![name("+.")]);
    }

    #[test]
    fn layout_flag() {
        let mut lx = Lexer::new("f(a) - (b) /* c */ x", 0);
        let mut flags = Vec::new();
        while let Ok(t) = lx.next_token() {
            if t.kind == TokenKind::Eof {
                break;
            }
            flags.push(t.layout_before);
        }
        assert_eq!(
            flags,
            vec![false, false, false, false, true, true, false, false, true]
        );
    }

    #[test]
    fn quoted_escapes() {
        assert_eq!(kinds("'a\\nb'"), vec![qname("a\nb")]);
        assert_eq!(kinds("'it''s'"), vec![qname("it's")]);
        assert_eq!(kinds("'\\x41\\\\101\\'"), vec![qname("AA")]);
        assert_eq!(kinds("'\\x41\\'"), vec![qname("A")]);
        assert_eq!(
            kinds("'\\a\\b\\f\\v\\r\\t\\0\\\\e\\s\\'\\\"\\`\\\\'"),
            vec![qname("\x07\x08\x0c\x0b\r\t\0\x1b \'\"`\\")]
        );
        assert_eq!(kinds("'ab\\\ncd'"), vec![qname("abcd")]);
        assert_eq!(kinds("'ab \\c\n   cd'"), vec![qname("ab cd")]);
        assert_eq!(kinds("'\\u00e9\\U0001F600'"), vec![qname("é😀")]);
        assert_eq!(kinds("''"), vec![qname("")]);
        assert_eq!(
            kinds("\"a\"\"b\" `c\\n`"),
            vec![
                TokenKind::DoubleQuoted(Cow::Borrowed("a\"b")),
                TokenKind::BackQuoted(Cow::Borrowed("c\n"))
            ]
        );
    }

    #[test]
    fn numbers() {
        use TokenKind::*;
        assert_eq!(
            kinds("0 42 1_000_000"),
            vec![Int(0), Int(42), Int(1_000_000)]
        );
        assert_eq!(kinds("0x1F 0o17 0b101"), vec![Int(31), Int(15), Int(5)]);
        assert_eq!(
            kinds("0'a 0'\\n 0''' 0'' 0' "),
            vec![Int(97), Int(10), Int(39), Int(39), Int(32)]
        );
        assert_eq!(kinds("0'\\\\ 0'\\' 0'é"), vec![Int(92), Int(39), Int(233)]);
        assert_eq!(
            kinds("1.5 1.0e10 1.5E-3 2e3"),
            vec![Float(1.5), Float(1.0e10), Float(1.5e-3), Float(2000.0)]
        );
        assert_eq!(kinds("1.0Inf"), vec![Float(f64::INFINITY)]);
        assert!(matches!(kinds("1.5NaN")[..], [Float(f)] if f.is_nan()));
        assert_eq!(kinds("1.e"), vec![Int(1), name("."), name("e")]);
        assert_eq!(kinds("1.0e"), vec![Float(1.0), name("e")]);
        assert_eq!(kinds("1. "), vec![Int(1), End]);
        assert_eq!(kinds("0x"), vec![Int(0), name("x")]);
        assert_eq!(
            kinds("123456789012345678901234567890"),
            vec![BigInt("123456789012345678901234567890".parse().unwrap())]
        );
        assert_eq!(kinds("9223372036854775807"), vec![Int(i64::MAX)]);
    }

    #[test]
    fn comments() {
        assert_eq!(
            kinds("a % c\n b /* x \n y */ c"),
            vec![name("a"), name("b"), name("c")]
        );
        assert_eq!(first_err("a /* open"), LexError::Incomplete);
        assert_eq!(kinds("a %"), vec![name("a")]);
    }

    #[test]
    fn errors() {
        assert_eq!(first_err("'abc"), LexError::Incomplete);
        assert_eq!(first_err("\"abc\\"), LexError::Incomplete);
        assert_eq!(first_err("0'"), LexError::Incomplete);
        assert!(matches!(
            first_err("x 'a\\qb' y"),
            LexError::Syntax {
                at: 2,
                resume: 8,
                message: BAD_ESCAPE
            }
        ));
        assert!(matches!(first_err("1.0e999"), LexError::Syntax { .. }));
        assert!(matches!(
            first_err("a \u{1} b"),
            LexError::Syntax {
                at: 2,
                resume: 3,
                ..
            }
        ));
        assert!(matches!(
            first_err("'\\x110000\\'"),
            LexError::Syntax { .. }
        ));
    }

    #[test]
    fn skipping() {
        assert_eq!(skip_to_end("a 'x. y' \"z. \" b. c.", 0), Some(17));
        assert_eq!(skip_to_end("a '\\q. ' b. c.", 0), Some(11));
        assert_eq!(skip_to_end("a /* . */ b", 0), None);
        assert_eq!(skip_to_end("a 'open. ", 0), None);
        assert_eq!(skip_to_end("0'. b. ", 0), Some(6));
    }

    #[test]
    fn unicode() {
        use TokenKind::*;
        assert_eq!(
            kinds("été Été → 日本"),
            vec![name("été"), Var("Été"), name("→"), name("日本")]
        );
    }

    /// Reading long integers by halves gives what `num-bigint` reads in one
    /// piece, at lengths either side of the threshold and of a power of
    /// two, in every radix the reader has, with leading zeros (a low half
    /// that starts with zeros) and a bad digit anywhere.
    #[test]
    fn long_integers_read_by_halves_as_in_one_piece() {
        let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let alphabet = b"0123456789abcdefghijklmnopqrstuvwxyz";
        for radix in [2u32, 8, 10, 16, 36] {
            for len in [1999, 2000, 2001, 4000, 4096, 4097, 10_001, 33_333] {
                let mut d: Vec<u8> = (0..len)
                    .map(|_| alphabet[(next() % radix as u64) as usize])
                    .collect();
                d[0] = b'1';
                // A run of zeros where the low half starts.
                d[len / 2 - 3..len / 2 + 3].fill(b'0');
                assert_eq!(
                    big_from_digits(&d, radix),
                    BigInt::parse_bytes(&d, radix),
                    "radix {radix}, {len} digits"
                );
                let bad = (next() % len as u64) as usize;
                d[bad] = b'!';
                assert_eq!(big_from_digits(&d, radix), None, "a bad digit at {bad}");
            }
        }
    }
}
