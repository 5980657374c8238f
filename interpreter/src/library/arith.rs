//! Arithmetic evaluation: the evaluable functors of ISO 13211-1 section 9 plus
//! SWI-Prolog's extensions, with SWI-Prolog 9's results (value and type).
//!
//! `is/2`, the comparisons (ISO 8.7) and `succ/2`, `plus/3` all come down to
//! [`eval`], which turns a heap term into a [`Num`]. Integers are unbounded: an
//! `i64` fast path with checked operations that falls back to `BigInt`, and
//! every result is normalised so that `Num::Big` only holds what does not fit
//! `i64`. Evaluation never recurses in Rust: it walks the term with an explicit
//! stack of pending operations (post-order, last argument first as SWI does),
//! so `X is 1+1+...+1` a million levels deep needs no more than heap memory.
//!
//! Where SWI-Prolog 9 and ISO disagree, SWI wins (the flag `iso` only changes
//! `/`, as in SWI): `7/2` is `3.5` and `6/2` is `3`; `**` on integers is exact;
//! `X**0` is the integer 1 for every `X`. Float results that are infinite or
//! NaN raise `evaluation_error(float_overflow)` / `evaluation_error(undefined)`
//! (SWI's default `float_overflow=error`, `float_undefined=error`), but the
//! constants `inf` and `nan` evaluate, and `abs`, `sign`, `-`, `min`, `max`
//! and `copysign` pass them through unchecked, as SWI does.
//!
//! Deliberate departures from SWI-Prolog 9.0.4: integer/float comparison is
//! exact (9.0.4 rounds the integer to a float first, so it finds
//! `2**60+1 =:= float(2**60)`); `integer/1`, `round/1` and friends raise the
//! float error on an infinity or NaN instead of returning it; `-1 >> N` is -1
//! for every large `N`; `integer(2.0**63)` is 2^63, not `max_integer`; and
//! `log2/1`, `log/2`, `cot/1`, `acot/1`, `max_tagged_integer`, `realtime`
//! and a few more are provided although 9.0.4 lacks them.

use crate::library::args::{only_char, single_char};
use crate::machine::error::{Culprit, PResult, PrologError};
use crate::machine::heap::Heap;
use crate::term::{atoms, Atom, Cell, FlatTerm, Store};
use num_bigint::{BigInt, BigUint};
use num_integer::Integer;
use num_traits::{FromPrimitive, Signed, ToPrimitive, Zero};
use rustc_hash::FxHashMap;
use std::cmp::Ordering;
use std::sync::{Arc, LazyLock};

/// A number: the value of an arithmetic expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Num {
    /// An integer that fits `i64`.
    Int(i64),
    /// An integer that does not fit `i64` (never anything smaller: see
    /// [`Num::from_big`]).
    Big(BigInt),
    /// A float.
    Flt(f64),
}

use Num::{Big, Flt, Int};

impl Num {
    /// The integer `b`, as `Int` when it fits `i64` (the normal form).
    pub fn from_big(b: BigInt) -> Num {
        match b.to_i64() {
            Some(i) => Int(i),
            None => {
                BIG_BITS.set(BIG_BITS.get().saturating_add(b.bits()));
                Big(b)
            }
        }
    }

    /// Is this an integer (`Int` or `Big`)?
    pub fn is_integer(&self) -> bool {
        !matches!(self, Flt(_))
    }

    /// The value as a float, rounded to nearest (ISO 9.1.6 `float/1`). A big
    /// integer beyond the float range raises `evaluation_error(float_overflow)`,
    /// as SWI does for `X is 2**2000 * 1.0`.
    pub fn to_f64(&self) -> PResult<f64> {
        match self {
            Int(i) => Ok(*i as f64),
            Flt(f) => Ok(*f),
            // num-bigint rounds to nearest, ties to even (it rounds to odd
            // before the final conversion), like GMP's conversion SWI uses.
            Big(b) => match b.to_f64() {
                Some(f) if f.is_finite() => Ok(f),
                _ => Err(overflow()),
            },
        }
    }
}

impl From<i64> for Num {
    fn from(i: i64) -> Num {
        Int(i)
    }
}

impl From<f64> for Num {
    fn from(f: f64) -> Num {
        Flt(f)
    }
}

impl From<BigInt> for Num {
    fn from(b: BigInt) -> Num {
        Num::from_big(b)
    }
}

// ---------------------------------------------------------------------------
// Context: flags, clocks and the random generator.

/// A small seedable random generator (xoshiro256**, seeded by splitmix64), for
/// `random/1` and `random_float`. SWI uses GMP's Mersenne twister, so the
/// numbers differ from SWI's; only their distribution matches.
#[derive(Clone, Debug)]
pub struct Rng {
    s: [u64; 4],
}

impl Default for Rng {
    /// The engine's generator at start-up: a fixed seed, so that a run is
    /// reproducible unless `set_random/1` says otherwise.
    fn default() -> Rng {
        Rng::seeded(DEFAULT_SEED)
    }
}

impl Rng {
    /// A uniform float in (0.0, 1.0), like SWI's `random/1` (library).
    pub fn float(&mut self) -> f64 {
        self.next_f64()
    }

    /// A generator whose sequence is fixed by `seed`.
    pub fn seeded(seed: u64) -> Rng {
        let mut z = seed;
        let mut s = [0u64; 4];
        for w in &mut s {
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut v = z;
            v = (v ^ (v >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            v = (v ^ (v >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            *w = v ^ (v >> 31);
        }
        Rng { s }
    }

    /// A generator seeded from the process's hash randomness and the clock.
    pub fn from_entropy() -> Rng {
        use std::hash::{BuildHasher, Hasher};
        let mut h = std::collections::hash_map::RandomState::new().build_hasher();
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos() as u64)
            .unwrap_or(0);
        h.write_u64(nanos);
        Rng::seeded(h.finish())
    }

    /// The generator's whole state, so that a library can save it in a
    /// term and put it back (`from_state`): how `holds/3` proves an
    /// occasion on a generator of its own and gives the caller's back.
    pub fn state(&self) -> [u64; 4] {
        self.s
    }

    /// A generator in the state `state` gave.
    pub fn from_state(s: [u64; 4]) -> Rng {
        Rng { s }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// A float uniformly drawn from the open interval (0, 1), as SWI's
    /// `random_float` (never 0.0 nor 1.0).
    pub fn next_f64(&mut self) -> f64 {
        // (k + 0.5) / 2^52 for k < 2^52: exact, and strictly inside (0, 1).
        ((self.next_u64() >> 12) as f64 + 0.5) * (1.0 / (1u64 << 52) as f64)
    }

    /// A uniform integer in `0..n`; `n` must be positive.
    pub fn below(&mut self, n: u64) -> u64 {
        if n <= 1 {
            return 0;
        }
        // Lemire's multiply-and-reject: unbiased without a division per draw.
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = u128::from(self.next_u64()) * u128::from(n);
            if (m as u64) >= threshold {
                return (m >> 64) as u64;
            }
        }
    }

    /// A uniform integer in `0..n` for a positive big `n` (rejection sampling
    /// over `n.bits()` random bits).
    pub fn below_big(&mut self, n: &BigInt) -> BigInt {
        let bits = n.bits();
        if bits == 0 {
            return BigInt::zero();
        }
        let words = bits.div_ceil(32) as usize;
        let top = (bits % 32) as u32;
        loop {
            let mut digits = Vec::with_capacity(words);
            for _ in 0..words {
                digits.push(self.next_u64() as u32);
            }
            if top != 0 {
                if let Some(last) = digits.last_mut() {
                    *last &= (1u32 << top) - 1;
                }
            }
            let r = BigInt::from(BigUint::new(digits));
            if &r < n {
                return r;
            }
        }
    }
}

/// What evaluation needs from the engine: flags, clocks, the random generator,
/// and scratch stacks reused from one evaluation to the next. An engine keeps
/// one and passes it to every call.
#[derive(Clone, Debug)]
pub struct ArithCtx {
    /// The generator behind `random/1` and `random_float`.
    pub rng: Rng,
    /// The flag `prefer_rationals` (ignored: there are no rationals; SWI's
    /// default `false` is what this module implements).
    pub prefer_rationals: bool,
    /// The flag `iso`: when true, `/` on two integers always gives a float
    /// (ISO 9.1.7), as in SWI; nothing else changes, as in SWI 9.
    pub iso: bool,
    /// CPU time in seconds, for `cputime`.
    pub cputime: fn() -> f64,
    /// Wall time in whole seconds since the Unix epoch, for `realtime`.
    pub realtime: fn() -> i64,
    /// The engine's Ctrl-C flag and deadline, which a long evaluation reads
    /// every million steps: an expression that shares its subterms
    /// (`X = Y-Y` nested forty times) is small but evaluates in 2^40 steps.
    pub interrupt: Option<Arc<std::sync::atomic::AtomicBool>>,
    /// See `interrupt`.
    pub deadline: Option<std::time::Instant>,
    /// Why the last evaluation stopped early, if it did (its error is then
    /// a placeholder: the caller raises what the engine raises for it).
    pub stopped: Option<Stop>,
    tasks: Vec<Task>,
    vals: Vec<Num>,
}

/// Why an evaluation stopped before its end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// Ctrl-C.
    Interrupt,
    /// The deadline of `call_with_time_limit/2` passed.
    Deadline,
}

impl ArithCtx {
    /// Has Ctrl-C been pressed or the deadline passed?
    fn stop_now(&self) -> Option<Stop> {
        if self
            .interrupt
            .as_ref()
            .is_some_and(|i| i.load(std::sync::atomic::Ordering::Relaxed))
        {
            return Some(Stop::Interrupt);
        }
        match self.deadline {
            Some(d) if std::time::Instant::now() >= d => Some(Stop::Deadline),
            _ => None,
        }
    }
}

impl Default for ArithCtx {
    /// An engine's context: the generator starts from a fixed seed so that
    /// a run is reproducible (`set_random(seed(N))` reseeds it).
    /// Cheap (no clock, no hash randomness): it is also what an
    /// evaluation leaves in the engine's place while it holds the engine's
    /// own context.
    fn default() -> ArithCtx {
        ArithCtx {
            rng: Rng::seeded(DEFAULT_SEED),
            prefer_rationals: false,
            iso: false,
            cputime: process_cputime,
            realtime: unix_seconds,
            interrupt: None,
            deadline: None,
            stopped: None,
            tasks: Vec::new(),
            vals: Vec::new(),
        }
    }
}

/// The seed every engine's generator starts from.
pub const DEFAULT_SEED: u64 = 0x5EED_E7A1_0000_0001;

impl ArithCtx {
    /// A context with SWI's default flags, the process clocks and a randomly
    /// seeded generator.
    pub fn new() -> ArithCtx {
        ArithCtx {
            rng: Rng::from_entropy(),
            ..ArithCtx::default()
        }
    }
}

/// CPU time used by the process, in seconds (C `clock()`).
pub fn process_cputime() -> f64 {
    let c = libm::clock();
    if c < 0 {
        0.0
    } else {
        c as f64 / libm::CLOCKS_PER_SEC
    }
}

/// Wall time in whole seconds since the Unix epoch.
pub fn unix_seconds() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0)
}

/// The C library functions Rust's `f64` does not offer, or computes in Rust
/// where SWI calls the C library (`asinh`, `acosh`, `atanh`): calling the same
/// libm as SWI gives the same bits.
#[allow(unsafe_code)]
mod libm {
    use std::os::raw::{c_double, c_long};

    extern "C" {
        fn erf(x: c_double) -> c_double;
        fn asinh(x: c_double) -> c_double;
        fn acosh(x: c_double) -> c_double;
        fn atanh(x: c_double) -> c_double;
        #[cfg(unix)]
        fn lgamma_r(x: c_double, sign: *mut std::os::raw::c_int) -> c_double;
        #[cfg(not(unix))]
        fn lgamma(x: c_double) -> c_double;
        #[link_name = "clock"]
        fn c_clock() -> c_long;
    }

    /// `CLOCKS_PER_SEC`: POSIX fixes it at one million; Windows uses 1000.
    #[cfg(not(windows))]
    pub const CLOCKS_PER_SEC: f64 = 1_000_000.0;
    /// `CLOCKS_PER_SEC` on Windows.
    #[cfg(windows)]
    pub const CLOCKS_PER_SEC: f64 = 1000.0;

    // SAFETY (all below): pure C math functions of one double, no pointers
    // except lgamma_r's out-parameter, which points at a live local.
    pub fn erf_(x: f64) -> f64 {
        unsafe { erf(x) }
    }
    pub fn asinh_(x: f64) -> f64 {
        unsafe { asinh(x) }
    }
    pub fn acosh_(x: f64) -> f64 {
        unsafe { acosh(x) }
    }
    pub fn atanh_(x: f64) -> f64 {
        unsafe { atanh(x) }
    }
    /// `lgamma`, through the reentrant variant where there is one: engines
    /// run on several threads and plain `lgamma` writes the global `signgam`.
    #[cfg(unix)]
    pub fn lgamma_(x: f64) -> f64 {
        let mut sign: std::os::raw::c_int = 0;
        unsafe { lgamma_r(x, &mut sign) }
    }
    /// `lgamma`.
    #[cfg(not(unix))]
    pub fn lgamma_(x: f64) -> f64 {
        unsafe { lgamma(x) }
    }
    /// C `clock()`: processor time of the process.
    pub fn clock() -> i64 {
        // SAFETY: no arguments, no shared state we touch.
        unsafe { c_clock() as i64 }
    }
}

// ---------------------------------------------------------------------------
// Errors.

fn undefined() -> PrologError {
    PrologError::evaluation_err("undefined")
}

fn overflow() -> PrologError {
    PrologError::evaluation_err("float_overflow")
}

fn zero_div() -> PrologError {
    PrologError::evaluation_err("zero_divisor")
}

thread_local! {
    /// The bits of the big integers this thread's evaluations have made
    /// since they last passed [`big_bits_past`]'s limit: a measure of the
    /// work the evaluations did, which may be seconds for one call.
    static BIG_BITS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// The bits of big integers made since the last time they passed
/// `limit` (see [`BIG_BITS`]): whether they pass it now, and if so they are
/// counted from 0 again.
pub fn big_bits_past(limit: u64) -> bool {
    let passed = BIG_BITS.get() > limit;
    if passed {
        BIG_BITS.set(0);
    }
    passed
}

/// Results too large to build (SWI raises a resource error on its stacks).
fn memory() -> PrologError {
    PrologError::Resource(Atom::new("memory"))
}

fn not_evaluable(name: Atom, arity: u32) -> PrologError {
    PrologError::Type(Atom::new("evaluable"), Culprit::Indicator(name, arity))
}

/// The culprit for an error about a computed value (not a heap cell).
fn culprit(n: &Num) -> Culprit {
    match n {
        Int(i) => Culprit::Cell(Cell::Int(*i)),
        Flt(f) => Culprit::Cell(Cell::Flt(*f)),
        Big(b) => Culprit::Flat(FlatTerm {
            cells: vec![Cell::Big(0)],
            nvars: 0,
            bigs: vec![Arc::new(b.clone())],
            strs: Vec::new(),
        }),
    }
}

/// `type_error(integer, X)` for a float where an integer is needed; SWI
/// reports an infinite or NaN float as the float error instead (`\ inf` is
/// `float_overflow`).
fn type_int(n: &Num) -> PrologError {
    match n {
        Flt(f) if f.is_nan() => undefined(),
        Flt(f) if f.is_infinite() => overflow(),
        _ => PrologError::Type(Atom::new("integer"), culprit(n)),
    }
}

fn domain(d: &str, n: &Num) -> PrologError {
    PrologError::Domain(Atom::new(d), culprit(n))
}

/// SWI's `check_float`: an infinite result is `float_overflow`, a NaN is
/// `undefined` (ISO 9.1.4.2 and 7.12.2 h).
#[inline]
fn chk(f: f64) -> PResult<f64> {
    if f.is_finite() {
        Ok(f)
    } else if f.is_nan() {
        Err(undefined())
    } else {
        Err(overflow())
    }
}

/// Results of shifts larger than this many bits are refused with
/// `resource_error(memory)` before they are computed (32 MiB per integer).
const MAX_RESULT_BITS: u64 = 1 << 28;

/// Products larger than this many bits (2 MiB) are refused with
/// `resource_error(memory)` before they are computed: num-bigint's
/// multiplication (Toom-3, no FFT) of two 2^26-bit factors takes minutes,
/// in one native call that neither Ctrl-C nor a time limit can stop, so
/// that `Y is X*X` in a loop would hang. At this size a product takes well
/// under a second. Powers are bounded by the same size: their last steps
/// are such products (`9223372036854775807 ** 266000`, 2^24 bits, takes
/// 1.5 s; at the shifts' bound, 2^28 bits, a power ran for minutes, found by
/// the `run_program` fuzz target).
const MAX_PRODUCT_BITS: u64 = 1 << 24;

// ---------------------------------------------------------------------------
// Functor table.

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Op {
    // Constants.
    Pi,
    E,
    Inf,
    Nan,
    Epsilon,
    MaxTagged,
    MinTagged,
    MaxInt,
    MinInt,
    RandomFloat,
    Cputime,
    Realtime,
    // One argument.
    Neg,
    Pos,
    Eval,
    Abs,
    Sign,
    Sqrt,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Exp,
    Log,
    Log2,
    Log10,
    Sinh,
    Cosh,
    Tanh,
    Asinh,
    Acosh,
    Atanh,
    Erf,
    Erfc,
    Lgamma,
    Cot,
    Acot,
    Float,
    Integer,
    Truncate,
    Round,
    Ceiling,
    Floor,
    FloatIntPart,
    FloatFracPart,
    BitNot,
    Msb,
    Lsb,
    Popcount,
    Random,
    Numerator,
    Denominator,
    // Two arguments.
    Add,
    Sub,
    Mul,
    Div,
    IntDiv,
    Mod,
    Rem,
    FloorDiv,
    Min,
    Max,
    Pow,
    Atan2,
    CopySign,
    NextToward,
    Shr,
    Shl,
    And,
    Or,
    Xor,
    Gcd,
    Lcm,
    LogBase,
    GetBit,
    // Three arguments.
    Powm,
    /// Not evaluable: reported after its arguments are evaluated, as SWI does
    /// (`X is foo(_)` is an instantiation error).
    Unknown(Atom, u32),
}

static OPS: LazyLock<FxHashMap<(Atom, u32), Op>> = LazyLock::new(|| {
    use Op::*;
    let table: &[(&str, u32, Op)] = &[
        ("pi", 0, Pi),
        ("e", 0, E),
        ("inf", 0, Inf),
        ("infinite", 0, Inf),
        ("nan", 0, Nan),
        ("epsilon", 0, Epsilon),
        ("max_tagged_integer", 0, MaxTagged),
        ("min_tagged_integer", 0, MinTagged),
        ("max_integer", 0, MaxInt),
        ("min_integer", 0, MinInt),
        ("random_float", 0, RandomFloat),
        ("cputime", 0, Cputime),
        ("realtime", 0, Realtime),
        ("-", 1, Neg),
        ("+", 1, Pos),
        ("eval", 1, Eval),
        ("abs", 1, Abs),
        ("sign", 1, Sign),
        ("sqrt", 1, Sqrt),
        ("sin", 1, Sin),
        ("cos", 1, Cos),
        ("tan", 1, Tan),
        ("asin", 1, Asin),
        ("acos", 1, Acos),
        ("atan", 1, Atan),
        ("exp", 1, Exp),
        ("log", 1, Log),
        ("log2", 1, Log2),
        ("log10", 1, Log10),
        ("sinh", 1, Sinh),
        ("cosh", 1, Cosh),
        ("tanh", 1, Tanh),
        ("asinh", 1, Asinh),
        ("acosh", 1, Acosh),
        ("atanh", 1, Atanh),
        ("erf", 1, Erf),
        ("erfc", 1, Erfc),
        ("lgamma", 1, Lgamma),
        ("cot", 1, Cot),
        ("acot", 1, Acot),
        ("float", 1, Float),
        ("integer", 1, Integer),
        ("truncate", 1, Truncate),
        ("round", 1, Round),
        ("ceiling", 1, Ceiling),
        ("ceil", 1, Ceiling),
        ("floor", 1, Floor),
        ("float_integer_part", 1, FloatIntPart),
        ("float_fractional_part", 1, FloatFracPart),
        ("\\", 1, BitNot),
        ("msb", 1, Msb),
        ("lsb", 1, Lsb),
        ("popcount", 1, Popcount),
        ("random", 1, Random),
        ("numerator", 1, Numerator),
        ("denominator", 1, Denominator),
        ("+", 2, Add),
        ("-", 2, Sub),
        ("*", 2, Mul),
        ("/", 2, Div),
        ("//", 2, IntDiv),
        ("mod", 2, Mod),
        ("rem", 2, Rem),
        ("div", 2, FloorDiv),
        ("min", 2, Min),
        ("max", 2, Max),
        ("**", 2, Pow),
        // SWI 9 (prefer_rationals=false) gives `^` the same results as `**`,
        // `iso` flag or not: `2^(-1)` is 0.5, `2^3` is 8.
        ("^", 2, Pow),
        ("atan2", 2, Atan2),
        ("atan", 2, Atan2),
        ("copysign", 2, CopySign),
        ("nexttoward", 2, NextToward),
        (">>", 2, Shr),
        ("<<", 2, Shl),
        ("/\\", 2, And),
        ("\\/", 2, Or),
        ("xor", 2, Xor),
        ("gcd", 2, Gcd),
        ("lcm", 2, Lcm),
        ("log", 2, LogBase),
        ("getbit", 2, GetBit),
        ("powm", 3, Powm),
    ];
    table
        .iter()
        .map(|&(name, arity, op)| ((Atom::new(name), arity), op))
        .collect()
});

impl Op {
    fn arity(self) -> u32 {
        use Op::*;
        match self {
            Pi | E | Inf | Nan | Epsilon | MaxTagged | MinTagged | MaxInt | MinInt
            | RandomFloat | Cputime | Realtime => 0,
            Add | Sub | Mul | Div | IntDiv | Mod | Rem | FloorDiv | Min | Max | Pow | Atan2
            | CopySign | NextToward | Shr | Shl | And | Or | Xor | Gcd | Lcm | LogBase | GetBit => {
                2
            }
            Powm => 3,
            Unknown(_, n) => n,
            _ => 1,
        }
    }
}

#[inline]
fn lookup(name: Atom, arity: u32) -> Op {
    // The four operations of nearly every expression skip the hash table.
    match (name, arity) {
        (atoms::PLUS, 2) => Op::Add,
        (atoms::MINUS, 2) => Op::Sub,
        (atoms::STAR, 2) => Op::Mul,
        (atoms::MINUS, 1) => Op::Neg,
        _ => OPS
            .get(&(name, arity))
            .copied()
            .unwrap_or(Op::Unknown(name, arity)),
    }
}

// ---------------------------------------------------------------------------
// The evaluator.

#[derive(Clone, Copy, Debug)]
enum Task {
    /// Evaluate this term and push its value.
    Eval(Cell),
    /// Pop the operation's arguments (first argument on top), push its result.
    Apply(Op),
}

/// Evaluate the arithmetic expression `t` (ISO 9.1, `is/2`'s right side).
///
/// Errors: `instantiation_error` for a variable anywhere in it;
/// `type_error(evaluable, Name/Arity)` for an atom or compound that is not a
/// function; `type_error(integer, X)` where an integer is needed;
/// `evaluation_error(zero_divisor | undefined | float_overflow)`;
/// `type_error([], S)` for a string that is not one character, and
/// `type_error(character, X)` for a list `[X]` whose element is not a code or
/// one-character atom (SWI's evaluation of `"a"` and `[X]` as codes).
pub fn eval(heap: &Heap, t: Cell, ctx: &mut ArithCtx) -> PResult<Num> {
    match heap.deref(t) {
        Cell::Int(i) => return Ok(Int(i)),
        Cell::Flt(f) => return Ok(Flt(f)),
        Cell::Big(i) => return Ok(Big(heap.big(i).clone())),
        // Fast path for the commonest goal, `N1 is N + 1` and the like.
        Cell::Cmp(a) => {
            if let Cell::Fun(name, 2) = heap.cell(a) {
                let x = heap.deref(heap.cell(a + 1));
                let y = heap.deref(heap.cell(a + 2));
                if let (Cell::Int(x), Cell::Int(y)) = (x, y) {
                    let r = match name {
                        atoms::PLUS => x.checked_add(y),
                        atoms::MINUS => x.checked_sub(y),
                        atoms::STAR => x.checked_mul(y),
                        _ => None,
                    };
                    if let Some(r) = r {
                        return Ok(Int(r));
                    }
                }
            }
        }
        _ => {}
    }
    let mut tasks = std::mem::take(&mut ctx.tasks);
    let mut vals = std::mem::take(&mut ctx.vals);
    let r = run(heap, t, ctx, &mut tasks, &mut vals);
    tasks.clear();
    vals.clear();
    // Keep small scratch stacks for the next call, but do not pin the memory
    // of one huge expression for the life of the engine.
    if tasks.capacity() <= 1024 {
        ctx.tasks = tasks;
    }
    if vals.capacity() <= 1024 {
        ctx.vals = vals;
    }
    r
}

fn run(
    heap: &Heap,
    root: Cell,
    ctx: &mut ArithCtx,
    tasks: &mut Vec<Task>,
    vals: &mut Vec<Num>,
) -> PResult<Num> {
    tasks.push(Task::Eval(root));
    let mut steps = 0u32;
    while let Some(task) = tasks.pop() {
        steps = steps.wrapping_add(1);
        if steps & 0xfffff == 0 {
            if let Some(s) = ctx.stop_now() {
                ctx.stopped = Some(s);
                return Err(PrologError::Instantiation);
            }
        }
        match task {
            Task::Eval(c) => match heap.deref(c) {
                Cell::Int(i) => vals.push(Int(i)),
                Cell::Flt(f) => vals.push(Flt(f)),
                Cell::Big(i) => vals.push(Big(heap.big(i).clone())),
                Cell::Ref(_) => return Err(PrologError::Instantiation),
                // SWI names `[]` itself, not `[]/0`, as the culprit.
                Cell::Atom(atoms::NIL) => {
                    return Err(PrologError::Type(
                        Atom::new("evaluable"),
                        Culprit::Atom(atoms::NIL),
                    ))
                }
                Cell::Atom(a) => match lookup(a, 0) {
                    Op::Unknown(..) => return Err(not_evaluable(a, 0)),
                    op => vals.push(nullary(op, ctx)?),
                },
                c @ Cell::Str(i) => vals.push(string_code(heap.string(i), c)?),
                c @ Cell::Lst(a) => vals.push(list_code(heap, c, a)?),
                c @ Cell::Cmp(a) => {
                    let Cell::Fun(name, n) = heap.cell(a) else {
                        return Err(PrologError::type_err("evaluable", c));
                    };
                    match lookup(name, n) {
                        // Identities: evaluate the argument in place.
                        Op::Pos | Op::Eval => tasks.push(Task::Eval(heap.cell(a + 1))),
                        op => {
                            tasks.push(Task::Apply(op));
                            // Pushed first to last, so the last argument is
                            // evaluated first: SWI's order, which decides
                            // which error `a + b` reports (b/0).
                            for k in 1..=n {
                                tasks.push(Task::Eval(heap.cell(a + k)));
                            }
                        }
                    }
                }
                c @ Cell::Fun(..) => return Err(PrologError::type_err("evaluable", c)),
            },
            Task::Apply(op) => {
                let r = apply(op, vals, ctx)?;
                vals.push(r);
            }
        }
    }
    // Every task leaves exactly one value for its parent; the root's is last.
    vals.pop().ok_or_else(undefined)
}

/// A string in arithmetic: its character code when it has exactly one
/// character (SWI: `X is "a" + 0` gives 97), else SWI's
/// `type_error([], S)` ("\"x\" must hold one character").
fn string_code(s: &str, c: Cell) -> PResult<Num> {
    match only_char(s) {
        Some(ch) => Ok(Int(ch as i64)),
        None => Err(PrologError::Type(atoms::NIL, Culprit::Cell(c))),
    }
}

/// `[X]` in arithmetic (ISO 9.1 note, SWI): the code `X`, or the code of the
/// one-character atom `X`. The element is not evaluated (`[1+1]` is a type
/// error in SWI).
fn list_code(heap: &Heap, c: Cell, a: u32) -> PResult<Num> {
    let head = heap.deref(heap.cell(a));
    let code = match head {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Int(i) if (0..=0x10FFFF).contains(&i) => i,
        _ => match single_char(head) {
            Some(ch) => ch as i64,
            None => return Err(PrologError::type_err("character", head)),
        },
    };
    match heap.deref(heap.cell(a + 1)) {
        Cell::Atom(atoms::NIL) => Ok(Int(code)),
        _ => Err(PrologError::Type(atoms::NIL, Culprit::Cell(c))),
    }
}

#[inline]
fn pop(vals: &mut Vec<Num>) -> PResult<Num> {
    vals.pop().ok_or_else(undefined)
}

fn apply(op: Op, vals: &mut Vec<Num>, ctx: &mut ArithCtx) -> PResult<Num> {
    if let Op::Unknown(name, n) = op {
        return Err(not_evaluable(name, n));
    }
    match op.arity() {
        0 => nullary(op, ctx),
        1 => {
            let x = pop(vals)?;
            unary(op, x, ctx)
        }
        2 => {
            let x = pop(vals)?;
            let y = pop(vals)?;
            binary(op, x, y, ctx)
        }
        _ => {
            let x = pop(vals)?;
            let y = pop(vals)?;
            let z = pop(vals)?;
            powm(x, y, z)
        }
    }
}

fn nullary(op: Op, ctx: &mut ArithCtx) -> PResult<Num> {
    Ok(match op {
        Op::Pi => Flt(std::f64::consts::PI),
        Op::E => Flt(std::f64::consts::E),
        Op::Inf => Flt(f64::INFINITY),
        Op::Nan => Flt(f64::NAN),
        Op::Epsilon => Flt(f64::EPSILON),
        // SWI 9 on 64-bit machines tags integers of 61 bits.
        Op::MaxTagged => Int((1i64 << 60) - 1),
        Op::MinTagged => Int(-(1i64 << 60)),
        Op::MaxInt => Int(i64::MAX),
        Op::MinInt => Int(i64::MIN),
        Op::RandomFloat => Flt(ctx.rng.next_f64()),
        Op::Cputime => Flt((ctx.cputime)()),
        Op::Realtime => Int((ctx.realtime)()),
        other => return Err(not_evaluable_op(other)),
    })
}

/// An operation applied with the wrong number of arguments cannot happen (the
/// table fixes arities); report it as not evaluable rather than panic.
fn not_evaluable_op(op: Op) -> PrologError {
    PrologError::Type(
        Atom::new("evaluable"),
        Culprit::Atom(Atom::new(&format!("{op:?}"))),
    )
}

fn unary(op: Op, x: Num, ctx: &mut ArithCtx) -> PResult<Num> {
    match op {
        Op::Neg => Ok(neg(x)),
        Op::Pos | Op::Eval => Ok(x),
        Op::Abs => Ok(abs(x)),
        Op::Sign => Ok(sign(x)),
        Op::Sqrt => float_fn(&x, f64::sqrt),
        Op::Sin => float_fn(&x, f64::sin),
        Op::Cos => float_fn(&x, f64::cos),
        Op::Tan => float_fn(&x, f64::tan),
        Op::Asin => float_fn(&x, f64::asin),
        Op::Acos => float_fn(&x, f64::acos),
        Op::Atan => float_fn(&x, f64::atan),
        Op::Exp => float_fn(&x, f64::exp),
        // SWI 9: log(0) is -inf, hence float_overflow; log(-1) is undefined.
        Op::Log => float_fn(&x, f64::ln),
        Op::Log2 => float_fn(&x, f64::log2),
        Op::Log10 => float_fn(&x, f64::log10),
        Op::Sinh => float_fn(&x, f64::sinh),
        Op::Cosh => float_fn(&x, f64::cosh),
        Op::Tanh => float_fn(&x, f64::tanh),
        Op::Asinh => float_fn(&x, libm::asinh_),
        Op::Acosh => float_fn(&x, libm::acosh_),
        Op::Atanh => float_fn(&x, libm::atanh_),
        Op::Erf => float_fn(&x, libm::erf_),
        // SWI 9.0.4 computes erfc(X) as 1 - erf(X) (erfc(7) is 0.0) and
        // raises float_overflow for lgamma of every X =< 0; reproduced here.
        Op::Erfc => float_fn(&x, |v| 1.0 - libm::erf_(v)),
        Op::Lgamma => float_fn(&x, |v| {
            if v <= 0.0 {
                f64::INFINITY
            } else {
                libm::lgamma_(v)
            }
        }),
        Op::Cot => float_fn(&x, |v| 1.0 / v.tan()),
        Op::Acot => float_fn(&x, |v| (1.0 / v).atan()),
        // ISO 9.1.6.1: float/1 checks its result (float(nan) is undefined).
        Op::Float => Ok(Flt(chk(x.to_f64()?)?)),
        // ISO 9.1.6.1 rounding functions; SWI's integer/1 rounds half away
        // from zero, like round/1.
        Op::Integer | Op::Round => round_with(x, f64::round),
        Op::Truncate => round_with(x, f64::trunc),
        Op::Ceiling => round_with(x, f64::ceil),
        Op::Floor => round_with(x, f64::floor),
        // SWI: on an integer these return an integer (the integer, or 0).
        Op::FloatIntPart => match x {
            Flt(f) => Ok(Flt(chk(f.trunc())?)),
            n => Ok(n),
        },
        Op::FloatFracPart => match x {
            Flt(f) if f.is_nan() => Err(undefined()),
            // C modf: the fraction keeps the sign (frac(-2.0) is -0.0) and
            // the fraction of an infinity is zero.
            Flt(f) if f.is_infinite() => Ok(Flt(0.0f64.copysign(f))),
            Flt(f) => Ok(Flt((f - f.trunc()).copysign(f))),
            _ => Ok(Int(0)),
        },
        Op::BitNot => match x {
            Int(i) => Ok(Int(!i)),
            Big(b) => Ok(Num::from_big(!b)),
            Flt(_) => Err(type_int(&x)),
        },
        Op::Msb => match &x {
            Int(i) if *i > 0 => Ok(Int(63 - i.leading_zeros() as i64)),
            Big(b) if b.is_positive() => Ok(Int(b.bits() as i64 - 1)),
            Flt(_) => Err(type_int(&x)),
            _ => Err(domain("not_less_than_one", &x)),
        },
        Op::Lsb => match &x {
            Int(i) if *i > 0 => Ok(Int(i.trailing_zeros() as i64)),
            Big(b) if b.is_positive() => Ok(Int(b.trailing_zeros().unwrap_or(0) as i64)),
            Flt(_) => Err(type_int(&x)),
            _ => Err(domain("not_less_than_one", &x)),
        },
        Op::Popcount => match &x {
            Int(i) if *i >= 0 => Ok(Int(i.count_ones() as i64)),
            Big(b) if b.is_positive() => Ok(Int(b.magnitude().count_ones() as i64)),
            Flt(_) => Err(type_int(&x)),
            _ => Err(domain("not_less_than_zero", &x)),
        },
        Op::Random => random(x, ctx),
        Op::Numerator => match x {
            Flt(_) => Err(PrologError::Type(Atom::new("rational"), culprit(&x))),
            n => Ok(n),
        },
        Op::Denominator => match x {
            Flt(_) => Err(PrologError::Type(Atom::new("rational"), culprit(&x))),
            _ => Ok(Int(1)),
        },
        other => Err(not_evaluable_op(other)),
    }
}

fn binary(op: Op, x: Num, y: Num, ctx: &mut ArithCtx) -> PResult<Num> {
    match op {
        Op::Add => add(x, y),
        Op::Sub => sub(x, y),
        Op::Mul => mul(x, y),
        Op::Div => divide(x, y, ctx.iso),
        Op::IntDiv => int_div(x, y),
        Op::Mod => modulo(x, y),
        Op::Rem => rem(x, y),
        Op::FloorDiv => floor_div(x, y),
        Op::Min => min_max(x, y, false),
        Op::Max => min_max(x, y, true),
        Op::Pow => power(x, y),
        Op::Atan2 => {
            let (a, b) = checked_floats(&x, &y)?;
            Ok(Flt(chk(a.atan2(b))?))
        }
        // log(Base, X) = log(X) / log(Base).
        Op::LogBase => {
            let (b, a) = checked_floats(&x, &y)?;
            Ok(Flt(chk(a.ln() / b.ln())?))
        }
        Op::CopySign => Ok(copysign(x, &y)),
        Op::NextToward => {
            let (a, b) = checked_floats(&x, &y)?;
            Ok(Flt(chk(next_after(a, b))?))
        }
        Op::Shr => shift(x, y, false),
        Op::Shl => shift(x, y, true),
        Op::And => bitwise(x, y, |a, b| a & b, |a, b| a & b),
        Op::Or => bitwise(x, y, |a, b| a | b, |a, b| a | b),
        Op::Xor => bitwise(x, y, |a, b| a ^ b, |a, b| a ^ b),
        Op::Gcd => gcd(x, y, ctx),
        Op::Lcm => lcm(x, y, ctx),
        Op::GetBit => getbit(x, y),
        other => Err(not_evaluable_op(other)),
    }
}

// ---------------------------------------------------------------------------
// Helpers over numbers.

fn into_big(n: Num) -> BigInt {
    match n {
        Int(i) => BigInt::from(i),
        Big(b) => b,
        // Callers only pass integers; truncation keeps this total.
        Flt(f) => BigInt::from_f64(f).unwrap_or_default(),
    }
}

/// Both arguments as floats, each checked as SWI's float functions check their
/// inputs (`sin(inf)` and `atan(inf)` are `float_overflow`, a NaN input is
/// `undefined`), the first argument first.
fn checked_floats(x: &Num, y: &Num) -> PResult<(f64, f64)> {
    let a = chk(x.to_f64()?)?;
    let b = chk(y.to_f64()?)?;
    Ok((a, b))
}

/// A float function of one argument (ISO 9.3): convert, check the input, apply,
/// check the result.
fn float_fn(x: &Num, f: fn(f64) -> f64) -> PResult<Num> {
    let v = chk(x.to_f64()?)?;
    Ok(Flt(chk(f(v))?))
}

/// An integral float as an integer (exact, big when needed).
fn float_to_integer(f: f64) -> PResult<Num> {
    if !f.is_finite() {
        // SWI 9.0.4 returns the infinity or NaN itself, which its next
        // operation reports as float_overflow or undefined; an integer
        // function returning a float would break callers, so raise that now.
        chk(f)?;
    }
    // ±2^63 are exact floats; every float in [-2^63, 2^63) converts exactly.
    if (-9_223_372_036_854_775_808.0..9_223_372_036_854_775_808.0).contains(&f) {
        Ok(Int(f as i64))
    } else {
        BigInt::from_f64(f).map(Num::Big).ok_or_else(undefined)
    }
}

fn round_with(x: Num, r: fn(f64) -> f64) -> PResult<Num> {
    match x {
        Flt(f) => float_to_integer(r(f)),
        n => Ok(n),
    }
}

fn neg(x: Num) -> Num {
    match x {
        Int(i) => match i.checked_neg() {
            Some(r) => Int(r),
            None => Num::from_big(-BigInt::from(i)),
        },
        Big(b) => Num::from_big(-b),
        Flt(f) => Flt(-f),
    }
}

fn abs(x: Num) -> Num {
    match x {
        Int(i) => match i.checked_abs() {
            Some(r) => Int(r),
            None => Num::from_big(BigInt::from(i).abs()),
        },
        Big(b) => Num::from_big(b.abs()),
        Flt(f) => Flt(f.abs()),
    }
}

fn sign(x: Num) -> Num {
    match x {
        Int(i) => Int(i.signum()),
        Big(b) => Num::from_big(b.signum()),
        // SWI: sign(-0.0) is 0.0 and sign(nan) is nan.
        Flt(f) if f.is_nan() => Flt(f),
        Flt(f) if f > 0.0 => Flt(1.0),
        Flt(f) if f < 0.0 => Flt(-1.0),
        Flt(_) => Flt(0.0),
    }
}

fn add(x: Num, y: Num) -> PResult<Num> {
    match (x, y) {
        (Int(a), Int(b)) => Ok(match a.checked_add(b) {
            Some(r) => Int(r),
            None => Num::from_big(BigInt::from(a) + b),
        }),
        (x @ Flt(_), y) | (x, y @ Flt(_)) => {
            let (a, b) = (x.to_f64()?, y.to_f64()?);
            Ok(Flt(chk(a + b)?))
        }
        (x, y) => Ok(Num::from_big(into_big(x) + into_big(y))),
    }
}

fn sub(x: Num, y: Num) -> PResult<Num> {
    match (x, y) {
        (Int(a), Int(b)) => Ok(match a.checked_sub(b) {
            Some(r) => Int(r),
            None => Num::from_big(BigInt::from(a) - b),
        }),
        (x @ Flt(_), y) | (x, y @ Flt(_)) => {
            let (a, b) = (x.to_f64()?, y.to_f64()?);
            Ok(Flt(chk(a - b)?))
        }
        (x, y) => Ok(Num::from_big(into_big(x) - into_big(y))),
    }
}

fn mul(x: Num, y: Num) -> PResult<Num> {
    match (x, y) {
        (Int(a), Int(b)) => Ok(match a.checked_mul(b) {
            Some(r) => Int(r),
            None => Num::from_big(BigInt::from(a) * b),
        }),
        (x @ Flt(_), y) | (x, y @ Flt(_)) => {
            let (a, b) = (x.to_f64()?, y.to_f64()?);
            Ok(Flt(chk(a * b)?))
        }
        (x, y) => {
            let (a, b) = (into_big(x), into_big(y));
            // The product has about as many bits as its factors together:
            // refused before it is computed, as a power is (repeated
            // squaring would otherwise run for ever in one call).
            if a.bits() + b.bits() > MAX_PRODUCT_BITS {
                return Err(memory());
            }
            Ok(Num::from_big(a * b))
        }
    }
}

fn is_zero(n: &Num) -> bool {
    match n {
        Int(i) => *i == 0,
        Big(b) => b.is_zero(),
        Flt(f) => *f == 0.0,
    }
}

fn is_negative(n: &Num) -> bool {
    match n {
        Int(i) => *i < 0,
        Big(b) => b.is_negative(),
        Flt(f) => *f < 0.0,
    }
}

/// `/` (ISO 9.1.7, SWI with `prefer_rationals=false`): integers divide to an
/// integer when the division is exact (unless `iso`), else to a float.
fn divide(x: Num, y: Num, iso: bool) -> PResult<Num> {
    // ISO 9.1.7: with the flag `iso`, `/` on integers is float division too
    // (SWI converts first, so `0/0` is then undefined, not a zero divisor).
    if iso || !(x.is_integer() && y.is_integer()) {
        return float_divide(&x, &y);
    }
    if is_zero(&y) {
        return Err(zero_div());
    }
    match (&x, &y) {
        (_, Int(-1)) => return Ok(neg(x)),
        (Int(a), Int(b)) => {
            if a % b == 0 {
                return Ok(Int(a / b));
            }
        }
        _ => {
            let (q, r) = into_big(x.clone()).div_rem(&into_big(y.clone()));
            if r.is_zero() {
                return Ok(Num::from_big(q));
            }
        }
    }
    // Inexact: SWI divides the two floats (so `(2**1100+1)/2**1099`
    // overflows converting the dividend).
    float_divide(&x, &y)
}

/// `/` with a float operand, reproducing SWI 9's special cases: an infinite
/// dividend overflows (`inf/inf` is undefined), `0/0.0` is undefined, `X/0.0`
/// is a zero divisor, and a finite number over an infinity is zero (the
/// integer 0 when the dividend is an integer).
fn float_divide(x: &Num, y: &Num) -> PResult<Num> {
    let a = x.to_f64()?;
    let b = y.to_f64()?;
    if a.is_infinite() {
        return Err(if b.is_infinite() {
            undefined()
        } else {
            overflow()
        });
    }
    if a.is_nan() {
        return Err(undefined());
    }
    if b == 0.0 {
        return Err(if a == 0.0 { undefined() } else { zero_div() });
    }
    if b.is_nan() {
        return Err(undefined());
    }
    if b.is_infinite() {
        if x.is_integer() {
            return Ok(Int(0));
        }
        // sign(a) * sign(b) * 0.0, where SWI's sign(-0.0) is 0.0.
        let sa = if a > 0.0 {
            1.0
        } else if a < 0.0 {
            -1.0
        } else {
            0.0
        };
        return Ok(Flt(sa * b.signum() * 0.0));
    }
    Ok(Flt(chk(a / b)?))
}

/// Two integer arguments, checked first to last (`type_error(integer, X)`,
/// ISO 9.1.3), as a pair of `i64` or a pair of `BigInt`.
enum Ints {
    Small(i64, i64),
    Large(BigInt, BigInt),
}

fn ints(x: Num, y: Num) -> PResult<Ints> {
    if let Flt(_) = x {
        return Err(type_int(&x));
    }
    if let Flt(_) = y {
        return Err(type_int(&y));
    }
    Ok(match (x, y) {
        (Int(a), Int(b)) => Ints::Small(a, b),
        (x, y) => Ints::Large(into_big(x), into_big(y)),
    })
}

/// `//` (ISO 9.1.7): truncating division (SWI's `integer_rounding_function`
/// is `toward_zero`).
fn int_div(x: Num, y: Num) -> PResult<Num> {
    match ints(x, y)? {
        Ints::Small(_, 0) => Err(zero_div()),
        Ints::Small(a, b) => Ok(match a.checked_div(b) {
            Some(q) => Int(q),
            None => Num::from_big(BigInt::from(a) / b),
        }),
        Ints::Large(_, b) if b.is_zero() => Err(zero_div()),
        Ints::Large(a, b) => Ok(Num::from_big(a / b)),
    }
}

/// `rem` (ISO 9.1.7): the remainder of `//`, with the sign of the dividend.
fn rem(x: Num, y: Num) -> PResult<Num> {
    match ints(x, y)? {
        Ints::Small(_, 0) => Err(zero_div()),
        Ints::Small(_, -1) => Ok(Int(0)),
        Ints::Small(a, b) => Ok(Int(a % b)),
        Ints::Large(_, b) if b.is_zero() => Err(zero_div()),
        Ints::Large(a, b) => Ok(Num::from_big(a % b)),
    }
}

/// `mod` (ISO 9.1.7): the remainder of floored division, with the sign of the
/// divisor.
fn modulo(x: Num, y: Num) -> PResult<Num> {
    match ints(x, y)? {
        Ints::Small(_, 0) => Err(zero_div()),
        Ints::Small(_, -1) => Ok(Int(0)),
        Ints::Small(a, b) => Ok(Int(Integer::mod_floor(&a, &b))),
        Ints::Large(_, b) if b.is_zero() => Err(zero_div()),
        Ints::Large(a, b) => Ok(Num::from_big(a.mod_floor(&b))),
    }
}

/// `div` (ISO Cor.1 9.1.7): floored integer division.
fn floor_div(x: Num, y: Num) -> PResult<Num> {
    match ints(x, y)? {
        Ints::Small(_, 0) => Err(zero_div()),
        Ints::Small(a, -1) => Ok(neg(Int(a))),
        Ints::Small(a, b) => Ok(Int(Integer::div_floor(&a, &b))),
        Ints::Large(_, b) if b.is_zero() => Err(zero_div()),
        Ints::Large(a, b) => Ok(Num::from_big(a.div_floor(&b))),
    }
}

/// `min/2`, `max/2` as SWI 9 computes them: a NaN loses to a number; -0.0 is
/// below 0 and 0.0; when the values are equal and one is a float, the float
/// is the result (and is checked, so `max(inf, inf)` overflows).
fn min_max(x: Num, y: Num, want_max: bool) -> PResult<Num> {
    if let (Int(a), Int(b)) = (&x, &y) {
        let pick_y = if want_max { b > a } else { b < a };
        return Ok(if pick_y { y } else { x });
    }
    let x_nan = matches!(x, Flt(f) if f.is_nan());
    let y_nan = matches!(y, Flt(f) if f.is_nan());
    if x_nan {
        return Ok(y);
    }
    if y_nan {
        return Ok(x);
    }
    let mut ord = partial_cmp_num(&x, &y).unwrap_or(Ordering::Equal);
    if ord == Ordering::Equal && is_zero(&x) {
        let neg_zero = |n: &Num| matches!(n, Flt(f) if f.is_sign_negative());
        ord = neg_zero(&y).cmp(&neg_zero(&x));
    }
    match ord {
        Ordering::Less => Ok(if want_max { y } else { x }),
        Ordering::Greater => Ok(if want_max { x } else { y }),
        Ordering::Equal => match (x, y) {
            (Flt(f), _) | (_, Flt(f)) => Ok(Flt(chk(f)?)),
            (x, _) => Ok(x),
        },
    }
}

/// `**` and `^` (ISO 9.3.1, 9.3.10, SWI 9 with `prefer_rationals=false`):
/// integers raise exactly; a negative integer exponent gives a float (except
/// for the bases 1, -1 and 0); `X**0` and `X**0.0` are the integer 1 and `1**X`
/// is 1 for every `X`; `0**X` is 0, a zero divisor for negative `X`.
fn power(x: Num, y: Num) -> PResult<Num> {
    if is_zero(&y) || matches!(x, Int(1)) {
        return Ok(Int(1));
    }
    if let Int(0) = x {
        return match &y {
            Flt(f) if f.is_nan() => Err(undefined()),
            y if is_negative(y) => Err(zero_div()),
            _ => Ok(Int(0)),
        };
    }
    if !(x.is_integer() && y.is_integer()) {
        return float_power(&x, &y);
    }
    if let Int(-1) = x {
        let odd = match &y {
            Int(e) => e & 1 == 1,
            Big(e) => e.is_odd(),
            Flt(_) => false,
        };
        return Ok(Int(if odd { -1 } else { 1 }));
    }
    match y {
        // SWI computes the exact power first when the exponent does not fit
        // 64 bits, and runs out of memory.
        Big(_) if is_negative(&y) => return Err(memory()),
        _ if is_negative(&y) => return float_power(&x, &y),
        _ => {}
    }
    // |x| >= 2 and y >= 1: the result has at least (bits(x) - 1) * y bits.
    let e = match y {
        Int(e) if e <= i64::from(u32::MAX) => e as u32,
        _ => return Err(memory()),
    };
    let xbits = match &x {
        Int(i) => 64 - u64::from(i.unsigned_abs().leading_zeros()),
        Big(b) => b.bits(),
        Flt(_) => 0,
    };
    if (xbits - 1).saturating_mul(u64::from(e)) > MAX_PRODUCT_BITS {
        return Err(memory());
    }
    Ok(match x {
        Int(i) => match i.checked_pow(e) {
            Some(r) => Int(r),
            None => Num::from_big(BigInt::from(i).pow(e)),
        },
        x => Num::from_big(into_big(x).pow(e)),
    })
}

fn float_power(x: &Num, y: &Num) -> PResult<Num> {
    let (a, b) = checked_floats(x, y)?;
    if a == 0.0 && b < 0.0 {
        return Err(zero_div());
    }
    Ok(Flt(chk(a.powf(b))?))
}

/// `copysign/2`: the magnitude of `x` with the sign of `y`; an integer stays
/// an integer (SWI), and nothing is checked (`copysign(inf, -1)` is `-inf`).
fn copysign(x: Num, y: &Num) -> Num {
    let negative = match y {
        Int(i) => *i < 0,
        Big(b) => b.is_negative(),
        Flt(f) => f.is_sign_negative(),
    };
    match x {
        Flt(f) => Flt(f.copysign(if negative { -1.0 } else { 1.0 })),
        n => {
            let m = abs(n);
            if negative {
                neg(m)
            } else {
                m
            }
        }
    }
}

/// C `nextafter`: the float next to `x` in the direction of `y`.
fn next_after(x: f64, y: f64) -> f64 {
    if x == y {
        return y;
    }
    if x == 0.0 {
        return f64::from_bits(1).copysign(y);
    }
    let bits = x.to_bits();
    // Moving away from zero increases the magnitude bits.
    if (y > x) == (x > 0.0) {
        f64::from_bits(bits + 1)
    } else {
        f64::from_bits(bits - 1)
    }
}

/// `>>` and `<<` (ISO 9.4.1, 9.4.2): arithmetic shifts; a negative count
/// shifts the other way (SWI: `1 << -1` is 0, `16 >> -2` is 64).
fn shift(x: Num, s: Num, left: bool) -> PResult<Num> {
    if let Flt(_) = x {
        return Err(type_int(&x));
    }
    let (left, k) = match &s {
        Int(k) if *k >= 0 => (left, *k as u64),
        Int(k) => (!left, k.unsigned_abs()),
        Big(b) => (left != b.is_negative(), u64::MAX),
        Flt(_) => return Err(type_int(&s)),
    };
    if left {
        shift_left(x, k)
    } else {
        Ok(shift_right(x, k))
    }
}

fn shift_left(x: Num, k: u64) -> PResult<Num> {
    if let Int(v) = x {
        if v == 0 {
            return Ok(Int(0));
        }
        if k < 63 {
            let r = v << k;
            if r >> k == v {
                return Ok(Int(r));
            }
        }
    }
    let b = into_big(x);
    if b.is_zero() {
        return Ok(Int(0));
    }
    if k > MAX_RESULT_BITS || b.bits() + k > MAX_RESULT_BITS {
        return Err(memory());
    }
    Ok(Num::from_big(b << k as usize))
}

fn shift_right(x: Num, k: u64) -> Num {
    match x {
        Int(v) if k >= 64 => Int(if v < 0 { -1 } else { 0 }),
        Int(v) => Int(v >> k),
        Big(b) if k >= b.bits() => Int(if b.is_negative() { -1 } else { 0 }),
        // num-bigint rounds a negative shift toward -inf, like `>>` on i64.
        Big(b) => Num::from_big(b >> k as usize),
        Flt(f) => Flt(f),
    }
}

/// `/\`, `\/`, `xor` (ISO 9.4.3-9.4.5): two's complement on unbounded
/// integers (num-bigint's bit operations on negatives are two's complement).
fn bitwise(
    x: Num,
    y: Num,
    small: fn(i64, i64) -> i64,
    large: fn(&BigInt, &BigInt) -> BigInt,
) -> PResult<Num> {
    Ok(match ints(x, y)? {
        Ints::Small(a, b) => Int(small(a, b)),
        Ints::Large(a, b) => Num::from_big(large(&a, &b)),
    })
}

fn gcd_u64(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

fn from_u128(v: u128) -> Num {
    match i64::try_from(v) {
        Ok(i) => Int(i),
        Err(_) => Big(BigInt::from(v)),
    }
}

/// `gcd/2` (SWI): never negative; `gcd(0, 0)` is 0.
fn gcd(x: Num, y: Num, ctx: &mut ArithCtx) -> PResult<Num> {
    Ok(match ints(x, y)? {
        Ints::Small(a, b) => from_u128(u128::from(gcd_u64(a.unsigned_abs(), b.unsigned_abs()))),
        Ints::Large(a, b) => Num::from_big(big_gcd(a.abs(), b.abs(), ctx)?),
    })
}

/// The gcd of two non-negative big integers. `num-integer`'s binary gcd
/// takes a step per bit of the larger, each over all its words: quadratic
/// in the larger even when the other is 1 (`gcd(-1, 255 ^ 100000)` took
/// 0.7 s, found by the `run_program` fuzz target). One Euclid step first
/// brings the larger below the smaller when their sizes differ by half or
/// more (one division, linear in the larger for a small divisor). Two
/// operands of about the same size take the binary gcd, here written out
/// so that it reads Ctrl-C and the deadline of `call_with_time_limit/2`
/// every 1,024 steps: two of a million bits each took 5.5 s in one
/// uninterruptible call. (Euclid's steps throughout were no answer: each
/// division of two operands of a size cost so much that the same gcd took
/// 198 s.)
fn big_gcd(a: BigInt, b: BigInt, ctx: &mut ArithCtx) -> PResult<BigInt> {
    let (small, large) = if a.bits() <= b.bits() { (a, b) } else { (b, a) };
    if small.is_zero() {
        return Ok(large);
    }
    let (mut m, mut n) = if small.bits() * 2 <= large.bits() {
        let rest = &large % &small;
        (rest.into_parts().1, small.into_parts().1)
    } else {
        (large.into_parts().1, small.into_parts().1)
    };
    if m.is_zero() {
        return Ok(BigInt::from(n));
    }
    // Stein's algorithm: strip the common power of two, then subtract the
    // smaller odd number from the larger and strip the twos again.
    let shift = m
        .trailing_zeros()
        .unwrap_or(0)
        .min(n.trailing_zeros().unwrap_or(0));
    n >>= n.trailing_zeros().unwrap_or(0);
    let mut steps = 0u32;
    while !m.is_zero() {
        m >>= m.trailing_zeros().unwrap_or(0);
        if n > m {
            std::mem::swap(&mut n, &mut m);
        }
        m -= &n;
        steps = steps.wrapping_add(1);
        if steps & 1023 == 0 {
            if let Some(s) = ctx.stop_now() {
                ctx.stopped = Some(s);
                return Err(PrologError::Instantiation);
            }
        }
    }
    Ok(BigInt::from(n << shift))
}

/// `lcm/2` (SWI): never negative; 0 when either argument is 0.
fn lcm(x: Num, y: Num, ctx: &mut ArithCtx) -> PResult<Num> {
    Ok(match ints(x, y)? {
        Ints::Small(0, _) | Ints::Small(_, 0) => Int(0),
        Ints::Small(a, b) => {
            let (a, b) = (a.unsigned_abs(), b.unsigned_abs());
            from_u128(u128::from(a / gcd_u64(a, b)) * u128::from(b))
        }
        Ints::Large(a, b) if a.is_zero() || b.is_zero() => Int(0),
        Ints::Large(a, b) => {
            let (a, b) = (a.abs(), b.abs());
            let g = big_gcd(a.clone(), b.clone(), ctx)?;
            Num::from_big(a / g * b)
        }
    })
}

/// `getbit(V, K)` (SWI): bit `K` of the non-negative `V`.
fn getbit(x: Num, k: Num) -> PResult<Num> {
    if let Flt(_) = x {
        return Err(type_int(&x));
    }
    if let Flt(_) = k {
        return Err(type_int(&k));
    }
    // SWI checks the bit index before the value, and a bit index too big
    // for 64 bits is 0 whatever the value.
    if is_negative(&k) {
        return Err(domain("not_less_than_zero", &k));
    }
    if let Big(_) = k {
        return Ok(Int(0));
    }
    if is_negative(&x) {
        return Err(domain("not_less_than_zero", &x));
    }
    let k = match k {
        Int(k) => k as u64,
        _ => 0,
    };
    Ok(Int(match x {
        Int(_) if k >= 64 => 0,
        Int(v) => (v >> k) & 1,
        x => i64::from(into_big(x).bit(k)),
    }))
}

/// `powm(B, E, M)` (SWI): `B^E mod M` for `B >= 0`, `E >= 0`, `M >= 1`.
fn powm(b: Num, e: Num, m: Num) -> PResult<Num> {
    for n in [&b, &e, &m] {
        if let Flt(_) = n {
            return Err(type_int(n));
        }
    }
    if is_negative(&b) {
        return Err(domain("not_less_than_zero", &b));
    }
    if is_negative(&e) {
        return Err(domain("not_less_than_zero", &e));
    }
    if is_negative(&m) || is_zero(&m) {
        return Err(domain("not_less_than_one", &m));
    }
    let (b, e, m) = (into_big(b), into_big(e), into_big(m));
    Ok(Num::from_big(b.modpow(&e, &m)))
}

/// `random(N)` (SWI): a uniform integer in `0..N`. SWI accepts an integral
/// float for `N`.
fn random(x: Num, ctx: &mut ArithCtx) -> PResult<Num> {
    let n = match x {
        Flt(f) if f.is_finite() && f.fract() == 0.0 => float_to_integer(f)?,
        Flt(_) => return Err(type_int(&x)),
        n => n,
    };
    if is_negative(&n) || is_zero(&n) {
        return Err(domain("not_less_than_one", &n));
    }
    Ok(match n {
        Int(k) => Int(ctx.rng.below(k as u64) as i64),
        n => Num::from_big(ctx.rng.below_big(&into_big(n))),
    })
}

// ---------------------------------------------------------------------------
// Comparison.

fn cmp_i64_f64(i: i64, f: f64) -> Option<Ordering> {
    if f.is_nan() {
        return None;
    }
    if f >= 9_223_372_036_854_775_808.0 {
        return Some(Ordering::Less);
    }
    if f < -9_223_372_036_854_775_808.0 {
        return Some(Ordering::Greater);
    }
    let t = f.trunc();
    // Exact: t is integral and within [-2^63, 2^63).
    match i.cmp(&(t as i64)) {
        Ordering::Equal => Some(frac_order(f, t)),
        o => Some(o),
    }
}

fn cmp_big_f64(b: &BigInt, f: f64) -> Option<Ordering> {
    if f.is_nan() {
        return None;
    }
    if f.is_infinite() {
        return Some(if f > 0.0 {
            Ordering::Less
        } else {
            Ordering::Greater
        });
    }
    let t = f.trunc();
    let bt = BigInt::from_f64(t)?;
    match b.cmp(&bt) {
        Ordering::Equal => Some(frac_order(f, t)),
        o => Some(o),
    }
}

/// An integer equal to `t = trunc(f)` compared with `f` itself.
fn frac_order(f: f64, t: f64) -> Ordering {
    if f > t {
        Ordering::Less
    } else if f < t {
        Ordering::Greater
    } else {
        Ordering::Equal
    }
}

/// Compare two numbers by value, exactly: an integer and a float are compared
/// as the mathematical values they denote (no rounding of the integer), so
/// `2**60+1 > float(2**60)`. `None` when either is NaN (every comparison
/// with NaN is false, `=\=` true). `0.0` and `-0.0` are equal.
pub fn partial_cmp_num(a: &Num, b: &Num) -> Option<Ordering> {
    match (a, b) {
        (Int(x), Int(y)) => Some(x.cmp(y)),
        (Flt(x), Flt(y)) => x.partial_cmp(y),
        (Int(x), Flt(y)) => cmp_i64_f64(*x, *y),
        (Flt(x), Int(y)) => cmp_i64_f64(*y, *x).map(Ordering::reverse),
        (Big(x), Flt(y)) => cmp_big_f64(x, *y),
        (Flt(x), Big(y)) => cmp_big_f64(y, *x).map(Ordering::reverse),
        (Big(x), Big(y)) => Some(x.cmp(y)),
        (Big(x), Int(y)) => Some(x.cmp(&BigInt::from(*y))),
        (Int(x), Big(y)) => Some(BigInt::from(*x).cmp(y)),
    }
}

/// An arithmetic comparison predicate (ISO 8.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    /// `</2`
    Lt,
    /// `>/2`
    Gt,
    /// `=</2`
    Le,
    /// `>=/2`
    Ge,
    /// `=:=/2`
    Eq,
    /// `=\=/2`
    Ne,
}

impl CmpOp {
    /// The comparison a predicate name denotes (`"<"`, `"=:="`, ...).
    pub fn from_name(name: &str) -> Option<CmpOp> {
        Some(match name {
            "<" => CmpOp::Lt,
            ">" => CmpOp::Gt,
            "=<" => CmpOp::Le,
            ">=" => CmpOp::Ge,
            "=:=" => CmpOp::Eq,
            "=\\=" => CmpOp::Ne,
            _ => return None,
        })
    }
}

/// Does `a op b` hold? Exact for mixed integer/float; with a NaN only `=\=`
/// holds (IEEE, as SWI).
pub fn compare_op(op: CmpOp, a: &Num, b: &Num) -> bool {
    match partial_cmp_num(a, b) {
        None => op == CmpOp::Ne,
        Some(o) => match op {
            CmpOp::Lt => o == Ordering::Less,
            CmpOp::Gt => o == Ordering::Greater,
            CmpOp::Le => o != Ordering::Greater,
            CmpOp::Ge => o != Ordering::Less,
            CmpOp::Eq => o == Ordering::Equal,
            CmpOp::Ne => o != Ordering::Equal,
        },
    }
}

/// The body of `</2`, `=:=/2`, ...: evaluate both sides, left first (ISO
/// 8.7.1), and compare.
pub fn arith_compare(
    heap: &Heap,
    a: Cell,
    b: Cell,
    op: CmpOp,
    ctx: &mut ArithCtx,
) -> PResult<bool> {
    let x = eval(heap, a, ctx)?;
    let y = eval(heap, b, ctx)?;
    Ok(compare_op(op, &x, &y))
}

// ---------------------------------------------------------------------------
// Cells.

/// Build a number on the heap: `Int` and `Flt` are immediate, `Big` goes to
/// the heap's big-integer table (or becomes `Int` if it fits).
pub fn num_to_cell(heap: &mut Heap, n: Num) -> Cell {
    match n {
        Int(i) => Cell::Int(i),
        Flt(f) => Cell::Flt(f),
        Big(b) => heap.int(b),
    }
}

/// The number a cell holds (after dereferencing), or `None` when it is not a
/// number.
pub fn cell_to_num(heap: &Heap, c: Cell) -> Option<Num> {
    match heap.deref(c) {
        Cell::Int(i) => Some(Int(i)),
        Cell::Flt(f) => Some(Flt(f)),
        Cell::Big(i) => Some(Num::from_big(heap.big(i).clone())),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Build a term written in canonical syntax (`+(1,*(2,3))`, `[a]`, `"s"`,
    /// `_`, quoted atoms) on the heap; enough for arithmetic test cases.
    struct Builder<'a> {
        s: &'a [u8],
        i: usize,
    }

    impl Builder<'_> {
        fn peek(&self) -> u8 {
            self.s.get(self.i).copied().unwrap_or(0)
        }

        fn take_while(&mut self, f: impl Fn(u8) -> bool) -> String {
            let st = self.i;
            while self.i < self.s.len() && f(self.s[self.i]) {
                self.i += 1;
            }
            String::from_utf8(self.s[st..self.i].to_vec()).unwrap()
        }

        fn term(&mut self, h: &mut Heap) -> Cell {
            let c = self.peek();
            if c == b'[' {
                self.i += 1;
                if self.peek() == b']' {
                    self.i += 1;
                    return Cell::Atom(atoms::NIL);
                }
                let mut items = vec![self.term(h)];
                loop {
                    let sep = self.peek();
                    self.i += 1;
                    match sep {
                        b',' => items.push(self.term(h)),
                        b'|' => {
                            let t = self.term(h);
                            self.i += 1;
                            return h.list_with_tail(&items, t);
                        }
                        _ => return h.list(&items),
                    }
                }
            }
            if c == b'"' {
                self.i += 1;
                let s = self.take_while(|b| b != b'"');
                self.i += 1;
                return h.string(&s);
            }
            if c == b'\'' {
                self.i += 1;
                let s = self.take_while(|b| b != b'\'');
                self.i += 1;
                return self.args(h, s);
            }
            let neg = c == b'-' && self.s.get(self.i + 1).is_some_and(u8::is_ascii_digit);
            if c.is_ascii_digit() || neg {
                let txt = self.take_while(|b| b.is_ascii_alphanumeric() || b"-+.".contains(&b));
                return match txt.parse::<i64>() {
                    Ok(i) => Cell::Int(i),
                    Err(_) => match txt.parse::<BigInt>() {
                        Ok(b) => h.int(b),
                        Err(_) => Cell::Flt(txt.parse().unwrap()),
                    },
                };
            }
            if c == b'_' || c.is_ascii_uppercase() {
                self.take_while(|b| b.is_ascii_alphanumeric() || b == b'_');
                return h.new_var();
            }
            let name = if c.is_ascii_lowercase() {
                self.take_while(|b| b.is_ascii_alphanumeric() || b == b'_')
            } else {
                self.take_while(|b| b"+-*/\\^<>=~:.?@#&$".contains(&b))
            };
            self.args(h, name)
        }

        fn args(&mut self, h: &mut Heap, name: String) -> Cell {
            if self.peek() != b'(' {
                return Cell::Atom(Atom::new(&name));
            }
            let mut args = Vec::new();
            while self.peek() != b')' {
                self.i += 1;
                args.push(self.term(h));
            }
            self.i += 1;
            h.compound(Atom::new(&name), &args)
        }
    }

    fn build(h: &mut Heap, src: &str) -> Cell {
        Builder {
            s: src.as_bytes(),
            i: 0,
        }
        .term(h)
    }

    fn ctx() -> ArithCtx {
        let mut c = ArithCtx::new();
        c.rng = Rng::seeded(42);
        c
    }

    fn ev_with(src: &str, c: &mut ArithCtx) -> PResult<Num> {
        let mut h = Heap::default();
        let t = build(&mut h, src);
        eval(&h, t, c)
    }

    fn ev(src: &str) -> PResult<Num> {
        ev_with(src, &mut ctx())
    }

    fn big(s: &str) -> Num {
        Num::from_big(s.parse().unwrap())
    }

    /// Same value and type; floats compared bit for bit (NaN equals NaN).
    fn same(a: &Num, b: &Num) -> bool {
        match (a, b) {
            (Flt(x), Flt(y)) => x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
            _ => a == b,
        }
    }

    #[track_caller]
    fn is(src: &str, want: Num) {
        match ev(src) {
            Ok(got) => assert!(same(&got, &want), "{src}: got {got:?}, want {want:?}"),
            Err(e) => panic!("{src}: error {e:?}, want {want:?}"),
        }
    }

    /// The error, written as its formal term.
    fn formal(e: &PrologError) -> String {
        let culprit = |c: &Culprit| match c {
            Culprit::Cell(Cell::Int(i)) => i.to_string(),
            Culprit::Cell(Cell::Flt(f)) => format!("{f:?}"),
            Culprit::Cell(Cell::Atom(a)) | Culprit::Atom(a) => a.name().to_string(),
            Culprit::Cell(c) => format!("{c:?}"),
            Culprit::Flat(f) => f.bigs.first().map_or("?".into(), |b| b.to_string()),
            Culprit::Indicator(n, a) => format!("{}/{a}", n.name()),
        };
        match e {
            PrologError::Instantiation => "instantiation_error".into(),
            PrologError::Type(t, c) => format!("type_error({},{})", t.name(), culprit(c)),
            PrologError::Domain(d, c) => format!("domain_error({},{})", d.name(), culprit(c)),
            PrologError::Evaluation(a) => format!("evaluation_error({})", a.name()),
            PrologError::Resource(a) => format!("resource_error({})", a.name()),
            other => format!("{other:?}"),
        }
    }

    #[track_caller]
    fn fails(src: &str, want: &str) {
        match ev(src) {
            Ok(got) => panic!("{src}: got {got:?}, want error {want}"),
            Err(e) => assert_eq!(formal(&e), want, "{src}"),
        }
    }

    #[test]
    fn division_family() {
        is("/(7,2)", Flt(3.5));
        is("/(6,2)", Int(3));
        is("/(-6,2)", Int(-3));
        is("/(7,7.0)", Flt(1.0));
        is("/(1,3)", Flt(1.0 / 3.0));
        is(
            "/(**(2,200),**(2,100))",
            big("1267650600228229401496703205376"),
        );
        is("/(+(**(2,64),1),2)", Flt(9.223372036854776e18));
        is("/(-9223372036854775808,-1)", big("9223372036854775808"));
        is("/(1,inf)", Int(0));
        is("/(-0.0,inf)", Flt(0.0));
        is("/(1.0,-(inf))", Flt(-0.0));
        fails("/(0,0)", "evaluation_error(zero_divisor)");
        fails("/(1,0.0)", "evaluation_error(zero_divisor)");
        fails("/(0.0,0)", "evaluation_error(undefined)");
        fails("/(inf,inf)", "evaluation_error(undefined)");
        fails("/(inf,nan)", "evaluation_error(float_overflow)");
        fails(
            "/(+(**(2,1100),1),**(2,1099))",
            "evaluation_error(float_overflow)",
        );
        is("//(7,-2)", Int(-3));
        is("//(-7,2)", Int(-3));
        is("//(-9223372036854775808,-1)", big("9223372036854775808"));
        is("mod(-7,2)", Int(1));
        is("mod(7,-2)", Int(-1));
        is("mod(-9223372036854775808,-1)", Int(0));
        is("mod(-7,**(2,64))", big("18446744073709551609"));
        is("rem(-7,2)", Int(-1));
        is("rem(7,-2)", Int(1));
        is("rem(-7,**(2,64))", Int(-7));
        is("div(-7,2)", Int(-4));
        is("div(7,-2)", Int(-4));
        is("div(-9223372036854775808,-1)", big("9223372036854775808"));
        is("div(-(**(2,64)),7)", big("-2635249153387078803"));
        fails("//(1,0)", "evaluation_error(zero_divisor)");
        fails("mod(1,0)", "evaluation_error(zero_divisor)");
        fails("rem(1,0)", "evaluation_error(zero_divisor)");
        fails("div(1,0)", "evaluation_error(zero_divisor)");
        fails("//(5,2.0)", "type_error(integer,2.0)");
        fails("mod(2.0,3.0)", "type_error(integer,2.0)");
        fails("//(1,inf)", "evaluation_error(float_overflow)");
    }

    #[test]
    fn iso_flag_changes_only_slash() {
        let mut c = ctx();
        c.iso = true;
        assert!(same(&ev_with("/(6,2)", &mut c).unwrap(), &Flt(3.0)));
        assert!(same(&ev_with("**(2,3)", &mut c).unwrap(), &Int(8)));
        assert!(same(&ev_with("^(2,-1)", &mut c).unwrap(), &Flt(0.5)));
        let e = ev_with("/(0,0)", &mut c).unwrap_err();
        assert_eq!(formal(&e), "evaluation_error(undefined)");
    }

    #[test]
    fn overflow_promotes_to_big() {
        is("+(9223372036854775807,1)", big("9223372036854775808"));
        is("-(-9223372036854775808,1)", big("-9223372036854775809"));
        is("-(-9223372036854775808)", big("9223372036854775808"));
        is("abs(-9223372036854775808)", big("9223372036854775808"));
        is("*(3037000500,3037000500)", big("9223372037000250000"));
        is("*(-4611686018427387904,2)", Int(i64::MIN));
        is("-(**(2,64),**(2,64))", Int(0));
        is("+(-(**(2,63)),0)", Int(i64::MIN));
        is("<<(1,63)", big("9223372036854775808"));
        is("<<(-1,63)", Int(i64::MIN));
        is(
            "**(2,200)",
            big("1606938044258990275541962092341162602522202993782792835301376"),
        );
        is("**(-3,41)", big("-36472996377170786403"));
        is("^(2,200)", ev("**(2,200)").unwrap());
    }

    #[test]
    fn powers() {
        is("**(2,3)", Int(8));
        is("**(2,-1)", Flt(0.5));
        is("**(2.0,3)", Flt(8.0));
        is("**(2,-1.0)", Flt(0.5));
        is("**(0,0)", Int(1));
        is("**(0.0,0)", Int(1));
        is("**(2,0.0)", Int(1));
        is("**(nan,0)", Int(1));
        is("**(1,nan)", Int(1));
        is("**(0,0.5)", Int(0));
        is("**(0,inf)", Int(0));
        is("**(-1,-5)", Int(-1));
        is("**(-1,-4)", Int(1));
        is("**(-1,+(**(2,70),1))", Int(-1));
        is("**(3,-2)", Flt(1.0 / 9.0));
        is("**(4,0.5)", Flt(2.0));
        is("**(-8.0,3)", Flt(-512.0));
        is("^(1,-5)", Int(1));
        is("^(0.5,2)", Flt(0.25));
        fails("**(0,-1)", "evaluation_error(zero_divisor)");
        fails("**(0.0,-1)", "evaluation_error(zero_divisor)");
        fails("**(0,nan)", "evaluation_error(undefined)");
        fails("**(-8,/(1,3))", "evaluation_error(undefined)");
        fails("**(2,nan)", "evaluation_error(undefined)");
        fails("**(1.0,inf)", "evaluation_error(float_overflow)");
        fails("**(2.0,1024)", "evaluation_error(float_overflow)");
        fails("**(2,**(2,70))", "resource_error(memory)");
        fails("**(2,-(-9223372036854775808,1))", "resource_error(memory)");
        // A product over MAX_PRODUCT_BITS is refused before it is computed;
        // one just under it is made.
        fails("*(<<(1,8388608),<<(1,8388608))", "resource_error(memory)");
        is("msb(*(<<(1,8388000),<<(1,8388000)))", Int(16776000));
    }

    #[test]
    fn float_checks() {
        is("inf", Flt(f64::INFINITY));
        is("nan", Flt(f64::NAN));
        is("-(inf)", Flt(f64::NEG_INFINITY));
        is("abs(-(inf))", Flt(f64::INFINITY));
        is("epsilon", Flt(f64::EPSILON));
        is("pi", Flt(std::f64::consts::PI));
        is("e", Flt(std::f64::consts::E));
        fails("+(inf,1)", "evaluation_error(float_overflow)");
        fails("+(nan,1)", "evaluation_error(undefined)");
        fails("-(inf,inf)", "evaluation_error(undefined)");
        fails("*(inf,0)", "evaluation_error(undefined)");
        fails("*(1.0e308,10)", "evaluation_error(float_overflow)");
        fails("*(**(2,2000),1.0)", "evaluation_error(float_overflow)");
        fails("float(**(2,2000))", "evaluation_error(float_overflow)");
        fails("float(nan)", "evaluation_error(undefined)");
        fails("log(0)", "evaluation_error(float_overflow)");
        fails("log(-1)", "evaluation_error(undefined)");
        fails("sqrt(-1)", "evaluation_error(undefined)");
        fails("asin(2)", "evaluation_error(undefined)");
        fails("exp(1000)", "evaluation_error(float_overflow)");
        fails("sin(inf)", "evaluation_error(float_overflow)");
        fails("atan(inf)", "evaluation_error(float_overflow)");
        fails("sqrt(nan)", "evaluation_error(undefined)");
        fails("lgamma(-0.5)", "evaluation_error(float_overflow)");
        fails("integer(inf)", "evaluation_error(float_overflow)");
        fails("round(nan)", "evaluation_error(undefined)");
        is("float(**(2,80))", Flt(1.2089258196146292e24));
        is("float(+(**(2,53),1))", Flt(9007199254740992.0));
        is("float(+(**(2,54),3))", Flt(18014398509481988.0));
        is("float(-(-(**(2,1024),**(2,970)),1))", Flt(f64::MAX));
        fails(
            "float(-(**(2,1024),**(2,970)))",
            "evaluation_error(float_overflow)",
        );
        is("/(1.0e-308,1.0e100)", Flt(0.0));
    }

    #[test]
    fn float_functions() {
        is("sqrt(4)", Flt(2.0));
        is("sqrt(-0.0)", Flt(-0.0));
        is("sin(1)", Flt(1f64.sin()));
        is("atan(1,2)", Flt(0.4636476090008061));
        is("atan2(0,0)", Flt(0.0));
        is("atan2(0.0,-0.0)", Flt(std::f64::consts::PI));
        is("asinh(1)", Flt(0.881373587019543));
        is("acosh(2)", Flt(1.3169578969248166));
        is("atanh(0.5)", Flt(0.5493061443340548));
        is("erf(0.5)", Flt(0.5204998778130465));
        is("erfc(1)", Flt(0.1572992070502851));
        is("lgamma(5)", Flt(3.1780538303479458));
        is("log10(1000)", Flt(3.0));
        is("log2(8)", Flt(3.0));
        is("log(2,8)", Flt(8f64.ln() / 2f64.ln()));
        is("cot(1.0)", Flt(1.0 / 1f64.tan()));
        is("acot(0)", Flt(std::f64::consts::FRAC_PI_2));
        is("tan(/(pi,2))", Flt(1.633123935319537e16));
        is("copysign(2,-0.0)", Int(-2));
        is("copysign(-0.0,1)", Flt(0.0));
        is("copysign(inf,-1)", Flt(f64::NEG_INFINITY));
        is("nexttoward(1,2)", Flt(1.0000000000000002));
        is("nexttoward(1.0,0)", Flt(0.9999999999999999));
        is("nexttoward(0,-1)", Flt(-5.0e-324));
        is("nexttoward(-0.0,0)", Flt(0.0));
    }

    #[test]
    fn rounding() {
        is("integer(2.5)", Int(3));
        is("integer(-2.5)", Int(-3));
        is("round(-0.5)", Int(-1));
        is("round(0.49999999999999994)", Int(0));
        is("truncate(-2.5)", Int(-2));
        is("ceiling(2.1)", Int(3));
        is("ceil(-0.5)", Int(0));
        is("floor(-2.1)", Int(-3));
        is("floor(2)", Int(2));
        is("truncate(1.0e30)", big("1000000000000000019884624838656"));
        is("truncate(-9.223372036854775808e18)", Int(i64::MIN));
        is(
            "ceiling(9.223372036854775807e18)",
            big("9223372036854775808"),
        );
        is("integer(1.0e19)", big("10000000000000000000"));
        is("float_integer_part(-2.5)", Flt(-2.0));
        is("float_integer_part(3)", Int(3));
        is("float_fractional_part(-2.5)", Flt(-0.5));
        is("float_fractional_part(-2.0)", Flt(-0.0));
        is("float_fractional_part(inf)", Flt(0.0));
        is("float_fractional_part(3)", Int(0));
        is("float(1)", Flt(1.0));
    }

    #[test]
    fn sign_abs_min_max() {
        is("sign(-3)", Int(-1));
        is("sign(-3.0)", Flt(-1.0));
        is("sign(-0.0)", Flt(0.0));
        is("sign(nan)", Flt(f64::NAN));
        is("sign(-(**(2,70)))", Int(-1));
        is("abs(-3.0)", Flt(3.0));
        is("min(1,1.0)", Flt(1.0));
        is("max(1.0,1)", Flt(1.0));
        is("min(2,3.0)", Int(2));
        is("max(2,3.0)", Flt(3.0));
        is("max(nan,1)", Int(1));
        is("min(1,nan)", Int(1));
        is("max(nan,nan)", Flt(f64::NAN));
        is("max(-0.0,0)", Int(0));
        is("min(-0.0,0)", Flt(-0.0));
        is("max(1,inf)", Flt(f64::INFINITY));
        is("min(**(2,70),1.0)", Flt(1.0));
        fails("max(inf,inf)", "evaluation_error(float_overflow)");
    }

    #[test]
    fn bits() {
        is(">>(-16,2)", Int(-4));
        is(">>(-1,70)", Int(-1));
        is(">>(-(**(2,64)),1)", Int(i64::MIN));
        is(">>(-(**(2,64)),100)", Int(-1));
        is("<<(1,70)", big("1180591620717411303424"));
        is("<<(1,-1)", Int(0));
        is(">>(16,-2)", Int(64));
        is("<<(0,**(2,70))", Int(0));
        is(">>(1,**(2,70))", Int(0));
        is("/\\(5,3)", Int(1));
        is("\\/(5,3)", Int(7));
        is("xor(5,3)", Int(6));
        is("\\(5)", Int(-6));
        is("\\(**(2,70))", big("-1180591620717411303425"));
        is("/\\(5,-(**(2,70)))", Int(0));
        is("\\/(-(**(2,70)),3)", big("-1180591620717411303421"));
        is("msb(1000)", Int(9));
        is("msb(**(2,70))", Int(70));
        is("lsb(1000)", Int(3));
        is("popcount(255)", Int(8));
        is("popcount(**(2,70))", Int(1));
        is("getbit(5,0)", Int(1));
        is("getbit(5,100)", Int(0));
        is("getbit(**(2,100),100)", Int(1));
        is("gcd(-12,18)", Int(6));
        is("gcd(-1,^(255,100000))", Int(1));
        // Past GCD_DIRECT_BITS: Euclid's steps, then the binary gcd.
        let p3 = BigInt::from(3).pow(50000);
        is(
            "gcd(*(^(3,50000),^(5,30)),*(^(3,50000),^(7,30)))",
            Num::from_big(p3.clone()),
        );
        is(
            "lcm(*(^(3,50000),5),*(^(3,50000),-7))",
            Num::from_big(p3 * 35),
        );
        is("gcd(-(^(2,70000),1),-(^(2,69999),1))", Int(1));
        is("gcd(^(3,100),*(^(3,30),^(2,300)))", Int(205891132094649));
        is(
            "gcd(^(6,300),^(-4,101))",
            Num::from_big(BigInt::from(2).pow(202)),
        );
        is("gcd(0,^(-5,91))", Num::from_big(BigInt::from(5).pow(91)));
        is(
            "gcd(^(-5,91),^(-5,90))",
            Num::from_big(BigInt::from(5).pow(90)),
        );
        is("gcd(0,0)", Int(0));
        is("gcd(-9223372036854775808,0)", big("9223372036854775808"));
        is("lcm(-4,6)", Int(12));
        is("lcm(0,5)", Int(0));
        is("lcm(3,-9223372036854775808)", big("27670116110564327424"));
        is("powm(2,10,1000)", Int(24));
        is("powm(2,0,1)", Int(0));
        fails(">>(1.0,2)", "type_error(integer,1.0)");
        fails("<<(1,2.0)", "type_error(integer,2.0)");
        fails("\\(inf)", "evaluation_error(float_overflow)");
        fails("msb(0)", "domain_error(not_less_than_one,0)");
        fails(
            "msb(-(**(2,70)))",
            "domain_error(not_less_than_one,-1180591620717411303424)",
        );
        fails("popcount(-1)", "domain_error(not_less_than_zero,-1)");
        fails("getbit(-5,1)", "domain_error(not_less_than_zero,-5)");
        fails("powm(2,-1,7)", "domain_error(not_less_than_zero,-1)");
        fails("powm(2,3,0)", "domain_error(not_less_than_one,0)");
        fails("<<(1,**(2,70))", "resource_error(memory)");
    }

    #[test]
    fn atoms_strings_lists() {
        is("+(\"a\",0)", Int(97));
        is("[97]", Int(97));
        is("[a]", Int(97));
        is("+([1],[2])", Int(3));
        is("-(\"a\")", Int(-97));
        fails("\"ab\"", "type_error([],Str(0))");
        fails("[1,2]", "type_error([],Lst(0))");
        fails("[abc]", "type_error(character,abc)");
        fails("[-1]", "type_error(character,-1)");
        fails("[X]", "instantiation_error");
        fails("a", "type_error(evaluable,a/0)");
        fails("[]", "type_error(evaluable,[])");
        fails("foo(1)", "type_error(evaluable,foo/1)");
        fails("e(1)", "type_error(evaluable,e/1)");
        fails("succ(1)", "type_error(evaluable,succ/1)");
        fails("+(1,_)", "instantiation_error");
    }

    #[test]
    fn evaluation_order_is_last_argument_first() {
        // SWI: `a + b` names b, and a bad functor is reported after its
        // arguments are evaluated.
        fails("+(a,b)", "type_error(evaluable,b/0)");
        fails("+(_,a)", "type_error(evaluable,a/0)");
        fails("+(a,_)", "instantiation_error");
        fails("foo(_)", "instantiation_error");
        fails("+(1,foo(a))", "type_error(evaluable,a/0)");
        fails("+(/(1,0),a)", "type_error(evaluable,a/0)");
    }

    #[test]
    fn constants_and_random() {
        is("max_tagged_integer", Int((1 << 60) - 1));
        is("min_integer", Int(i64::MIN));
        is("eval(+(1,2))", Int(3));
        let mut c = ctx();
        for _ in 0..200 {
            match ev_with("random(10)", &mut c).unwrap() {
                Int(k) => assert!((0..10).contains(&k)),
                other => panic!("{other:?}"),
            }
            match ev_with("random_float", &mut c).unwrap() {
                Flt(f) => assert!(f > 0.0 && f < 1.0),
                other => panic!("{other:?}"),
            }
            let n = ev_with("random(**(2,70))", &mut c).unwrap();
            let limit = big("1180591620717411303424");
            assert_eq!(partial_cmp_num(&n, &limit), Some(Ordering::Less));
            assert!(!is_negative(&n));
        }
        let draw = |seed| {
            let mut c = ctx();
            c.rng = Rng::seeded(seed);
            (0..5)
                .map(|_| ev_with("random(1000000)", &mut c).unwrap())
                .collect::<Vec<_>>()
        };
        assert_eq!(draw(7), draw(7));
        assert_ne!(draw(7), draw(8));
        is("random(1)", Int(0));
        fails("random(0)", "domain_error(not_less_than_one,0)");
        fails("random(1.5)", "type_error(integer,1.5)");
        assert!(matches!(ev("cputime"), Ok(Flt(t)) if t >= 0.0));
        assert!(matches!(ev("realtime"), Ok(Int(t)) if t > 1_600_000_000));
    }

    #[test]
    fn comparison_is_exact() {
        let two60p1 = ev("+(**(2,60),1)").unwrap();
        let f = Flt(2f64.powi(60));
        assert!(compare_op(CmpOp::Gt, &two60p1, &f));
        assert!(!compare_op(CmpOp::Eq, &two60p1, &f));
        assert!(compare_op(CmpOp::Eq, &Int(1), &Flt(1.0)));
        assert!(compare_op(
            CmpOp::Lt,
            &Int(i64::MAX),
            &Flt(9_223_372_036_854_775_808.0)
        ));
        assert!(compare_op(
            CmpOp::Eq,
            &Int(i64::MIN),
            &Flt(-9_223_372_036_854_775_808.0)
        ));
        assert!(compare_op(CmpOp::Lt, &Int(2), &Flt(2.5)));
        assert!(compare_op(CmpOp::Gt, &Int(-2), &Flt(-2.5)));
        assert!(compare_op(
            CmpOp::Lt,
            &big("-9223372036854775809"),
            &Flt(-0.5)
        ));
        let huge = ev("**(2,2000)").unwrap();
        assert!(compare_op(CmpOp::Lt, &huge, &Flt(f64::INFINITY)));
        assert!(compare_op(CmpOp::Gt, &huge, &Flt(f64::MAX)));
        assert!(compare_op(CmpOp::Eq, &Flt(0.0), &Flt(-0.0)));
        let nan = Flt(f64::NAN);
        for op in [CmpOp::Lt, CmpOp::Gt, CmpOp::Le, CmpOp::Ge, CmpOp::Eq] {
            assert!(!compare_op(op, &nan, &nan));
            assert!(!compare_op(op, &nan, &Int(1)));
        }
        assert!(compare_op(CmpOp::Ne, &nan, &nan));
        assert_eq!(CmpOp::from_name("=\\="), Some(CmpOp::Ne));

        let mut h = Heap::default();
        let a = build(&mut h, "+(1,2)");
        let b = build(&mut h, "3.0");
        let mut c = ctx();
        assert_eq!(arith_compare(&h, a, b, CmpOp::Eq, &mut c).ok(), Some(true));
        let v = h.new_var();
        assert!(matches!(
            arith_compare(&h, v, b, CmpOp::Lt, &mut c),
            Err(PrologError::Instantiation)
        ));
    }

    #[test]
    fn cells_round_trip() {
        let mut h = Heap::default();
        for n in [Int(5), Flt(-0.5), big("-1180591620717411303424")] {
            let c = num_to_cell(&mut h, n.clone());
            assert!(same(&cell_to_num(&h, c).unwrap(), &n));
        }
        // A Big that fits is normalised.
        let c = num_to_cell(&mut h, Big(BigInt::from(7)));
        assert_eq!(c, Cell::Int(7));
        assert!(cell_to_num(&h, Cell::Atom(atoms::NIL)).is_none());
        let v = h.new_var();
        let n = h.push(Cell::Int(3));
        h.cells[v_addr(v)] = Cell::Ref(n);
        assert_eq!(cell_to_num(&h, v), Some(Int(3)));
        let t = build(&mut h, "**(2,100)");
        let mut c = ctx();
        let n = eval(&h, t, &mut c).unwrap();
        assert!(matches!(num_to_cell(&mut h, n), Cell::Big(_)));
    }

    fn v_addr(c: Cell) -> usize {
        match c {
            Cell::Ref(a) => a as usize,
            _ => unreachable!(),
        }
    }

    /// Build `((1+1)+1)+...` (or `1+(1+(...))`) `depth` levels deep.
    fn chain(h: &mut Heap, depth: usize, left: bool) -> Cell {
        let mut t = Cell::Int(1);
        for _ in 0..depth {
            t = if left {
                h.compound(atoms::PLUS, &[t, Cell::Int(1)])
            } else {
                h.compound(atoms::PLUS, &[Cell::Int(1), t])
            };
        }
        t
    }

    #[test]
    fn deep_expressions_need_no_rust_stack() {
        // Run on a thread with the default 2 MiB stack: a recursive evaluator
        // would overflow long before a million levels.
        let worker = std::thread::Builder::new()
            .stack_size(2 << 20)
            .spawn(|| {
                let mut c = ctx();
                for left in [true, false] {
                    let mut h = Heap::default();
                    let t = chain(&mut h, 1_000_000, left);
                    assert_eq!(eval(&h, t, &mut c).unwrap(), Int(1_000_001));
                }
                let mut h = Heap::default();
                let mut t = Cell::Int(5);
                for _ in 0..1_000_000 {
                    t = h.compound(atoms::MINUS, &[t]);
                }
                assert_eq!(eval(&h, t, &mut c).unwrap(), Int(5));
                // An error deep inside still unwinds cleanly, and the
                // context stays usable.
                let mut h = Heap::default();
                let mut t = Cell::Atom(Atom::new("foo"));
                for _ in 0..1_000_000 {
                    t = h.compound(atoms::PLUS, &[Cell::Int(1), t]);
                }
                let e = eval(&h, t, &mut c).unwrap_err();
                assert_eq!(formal(&e), "type_error(evaluable,foo/0)");
                let t = h.compound(atoms::STAR, &[Cell::Int(6), Cell::Int(7)]);
                assert_eq!(eval(&h, t, &mut c).unwrap(), Int(42));
            })
            .unwrap();
        worker.join().unwrap();
    }
}
