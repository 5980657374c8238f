//! The fuzz targets' checks (`fuzz/checks.rs`) on a few thousand seeded
//! inputs each, on stable Rust in the ordinary `cargo test`, so that CI
//! exercises them without libFuzzer: the reader on random bytes and on
//! random token soup, `writeq`-then-read round trips over random operator
//! tables, and random small programs consulted and run under an inference
//! limit. A panic anywhere, even one the engine turns into a
//! `system_error` that the program catches, fails the test (a panic hook
//! counts them). A failure names its seed and input; README.md ("Fuzzing") says
//! how to replay one.

#[allow(dead_code)]
#[path = "../../fuzz/checks.rs"]
mod checks;

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Once;

static PANICS: AtomicUsize = AtomicUsize::new(0);

/// Count every panic, caught or not, then report it as usual.
fn count_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            PANICS.fetch_add(1, Ordering::SeqCst);
            default(info);
        }));
    });
}

/// xorshift64*: the inputs are the same on every run.
struct Gen(u64);

impl Gen {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn bytes(&mut self, max: usize) -> Vec<u8> {
        let n = self.below(max + 1);
        (0..n).map(|_| self.next() as u8).collect()
    }
}

/// Pieces of Prolog text, so that random inputs reach past the lexer.
const TOKENS: &[&str] = &[
    "foo",
    "X",
    "_",
    "_A",
    "(",
    ")",
    ",",
    "'",
    "\"",
    "`",
    "0'",
    "\\",
    ".",
    " ",
    "\n",
    "-",
    "+",
    "[",
    "]",
    "{",
    "}",
    "|",
    "||",
    "1",
    "1.0e",
    "1.5",
    "0x",
    "0b1",
    "0o7",
    "1_000",
    "%",
    "/*",
    "*/",
    ":-",
    "->",
    ";",
    "!",
    "f(",
    "a",
    "'\\x41\\'",
    "\\e",
    "\\u00e9",
    "é",
    "0'\\n",
    "- 1",
    "-(1)",
    "- (1)",
    "op",
    "'$VAR'(1)",
    "\t",
    "..",
    "#!",
    "0.0Inf",
    "1.5NaN",
    "e",
    "'\\",
    "9999999999999999999999",
    "\"\\",
    "0'''",
];

fn token_soup(g: &mut Gen, max: usize) -> Vec<u8> {
    let mut s = String::new();
    for _ in 0..g.below(max + 1) {
        s.push_str(TOKENS[g.below(TOKENS.len())]);
    }
    s.into_bytes()
}

fn check_all(seed: u64, rounds: usize, make: fn(&mut Gen) -> Vec<u8>, check: fn(&[u8])) {
    count_panics();
    let mut g = Gen(seed);
    for round in 0..rounds {
        let input = make(&mut g);
        let r = std::panic::catch_unwind(|| check(&input));
        assert!(
            r.is_ok(),
            "seed {seed} round {round}: the check panicked on {:?}",
            String::from_utf8_lossy(&input)
        );
    }
    assert_eq!(PANICS.load(Ordering::SeqCst), 0, "a panic (see above)");
}

#[test]
fn the_reader_takes_random_bytes() {
    check_all(1, 5000, |g| g.bytes(200), checks::read_bytes);
}

#[test]
fn the_reader_takes_token_soup() {
    check_all(2, 5000, |g| token_soup(g, 40), checks::read_bytes);
}

#[test]
fn writeq_reads_back_on_token_soup() {
    check_all(
        3,
        5000,
        |g| {
            let mut v = g.bytes(10);
            v.extend(token_soup(g, 30));
            v
        },
        checks::writeq_read,
    );
}

#[test]
fn writeq_reads_back_generated_programs() {
    // Valid clauses, so that every term is written and read back: the
    // generator's programs, after a byte of flags and operators.
    check_all(
        5,
        3000,
        |g| {
            let mut v = g.bytes(7);
            v.extend(checks::program_text(&g.bytes(300)).into_bytes());
            v
        },
        checks::writeq_read,
    );
}

#[test]
fn random_programs_run_under_an_inference_limit() {
    check_all(4, 2000, |g| g.bytes(300), checks::run_program);
}

#[test]
fn exponential_backtracking_between_calls_ends() {
    // Found by the run_program target, which hung on it: the nested
    // disjunctions give exponentially many answers between two calls of
    // p/1. The inference limit now counts each disjunction retry and ends
    // it (machine/tests.rs, backtracking_through_disjunctions_counts_
    // inferences); the target's query deadline is the backstop.
    count_panics();
    let start = std::time::Instant::now();
    checks::run_text(
        ":- dynamic(d/1).\n\
         p(Z) :-\n\
         (findall(0'a, nb_getval(k, W), X) ; ((true ; true) ; p(\u{e9}))),\n\
         (((true ; true) ; (true ; true)) ; ((true ; fail) ; (fail ; fail))).\n\
         main :-\n\
         term_to_atom(mod(mod(2, 2), atan2(2, abc)), Y),\n\
         p(0),\n\
         p(0).\n",
    );
    assert!(start.elapsed() < std::time::Duration::from_secs(20));
    assert_eq!(PANICS.load(Ordering::SeqCst), 0, "a panic (see above)");
}
