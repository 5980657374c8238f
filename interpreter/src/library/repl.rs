//! The interactive REPL on a terminal: rustyline with history kept in a
//! file, completion of atoms and predicate names, multi-line input until the
//! closing `.`, single-key replies between answers, and Ctrl-C that stops
//! the running query and returns to the prompt.

use crate::machine::Machine;
use crate::reader::{ReadError, Reader};
use crate::toplevel::run_query_interactive;
use rustyline::completion::{Completer, Pair};
use rustyline::error::ReadlineError;
use rustyline::highlight::Highlighter;
use rustyline::hint::Hinter;
use rustyline::history::DefaultHistory;
use rustyline::validate::Validator;
use rustyline::{Context, Editor, Helper};
use std::sync::atomic::Ordering;

/// Completes the word before the cursor with known atoms (which include
/// every predicate name).
struct PrologHelper;

impl Completer for PrologHelper {
    type Candidate = Pair;
    fn complete(
        &self,
        line: &str,
        pos: usize,
        _ctx: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<Pair>)> {
        let start = line[..pos]
            .char_indices()
            .rev()
            .find(|(_, c)| !(c.is_alphanumeric() || *c == '_'))
            .map_or(0, |(i, c)| i + c.len_utf8());
        let word = &line[start..pos];
        if word.is_empty() {
            return Ok((start, Vec::new()));
        }
        let mut out: Vec<Pair> = Vec::new();
        for i in 0..crate::term::Atom::count() {
            let name = crate::term::Atom(i as u32).name();
            if name.starts_with(word) && !name.starts_with('$') {
                out.push(Pair {
                    display: name.to_string(),
                    replacement: name.to_string(),
                });
            }
        }
        out.sort_by(|a, b| a.display.cmp(&b.display));
        out.dedup_by(|a, b| a.display == b.display);
        Ok((start, out))
    }
}
impl Hinter for PrologHelper {
    type Hint = String;
}
impl Highlighter for PrologHelper {}
impl Validator for PrologHelper {}
impl Helper for PrologHelper {}

fn history_path() -> Option<std::path::PathBuf> {
    std::env::var_os("HOME").map(|h| std::path::PathBuf::from(h).join(".envision_history"))
}

/// Read one key from the terminal without waiting for Enter.
fn read_key() -> Option<u8> {
    use std::io::Read;
    // SAFETY: plain termios calls on standard input's descriptor, restored
    // before returning.
    unsafe {
        let fd = 0;
        let mut old: libc::termios = std::mem::zeroed();
        if libc::tcgetattr(fd, &mut old) != 0 {
            let mut b = [0u8; 1];
            return std::io::stdin().read(&mut b).ok().map(|_| b[0]);
        }
        let mut raw = old;
        raw.c_lflag &= !(libc::ICANON | libc::ECHO);
        raw.c_cc[libc::VMIN] = 1;
        raw.c_cc[libc::VTIME] = 0;
        libc::tcsetattr(fd, libc::TCSANOW, &raw);
        let mut b = [0u8; 1];
        let r = std::io::stdin().read(&mut b);
        libc::tcsetattr(fd, libc::TCSANOW, &old);
        r.ok().map(|_| b[0])
    }
}

/// The interactive loop.
pub fn run_interactive(m: &mut Machine) -> i32 {
    let interrupt = m.interrupt.clone();
    let _ = ctrlc::set_handler(move || interrupt.store(true, Ordering::Relaxed));
    let mut ed: Editor<PrologHelper, DefaultHistory> = match Editor::new() {
        Ok(e) => e,
        Err(_) => {
            return crate::toplevel::run_batch(m, Box::new(std::io::stdin().lock()));
        }
    };
    ed.set_helper(Some(PrologHelper));
    let hist = history_path();
    if let Some(h) = &hist {
        let _ = ed.load_history(h);
    }
    let mut buf = String::new();
    loop {
        crate::library::flush_user_output(m);
        let prompt = if buf.is_empty() { "?- " } else { "|    " };
        match ed.readline(prompt) {
            Ok(line) => {
                buf.push_str(&line);
                buf.push('\n');
            }
            Err(ReadlineError::Interrupted) => {
                buf.clear();
                continue;
            }
            Err(_) => {
                println!();
                if let Some(h) = &hist {
                    let _ = ed.save_history(h);
                }
                return 0;
            }
        }
        loop {
            let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner()).clone();
            let flags = m.db.read_flags();
            let mut rd = Reader::new(&buf);
            match rd.next_term(&ops, &flags) {
                Ok(Some(rt)) => {
                    let used = rd.position();
                    let text: String = buf[..used].trim().to_string();
                    let _ = ed.add_history_entry(text.as_str());
                    buf.drain(..used);
                    m.interrupt.store(false, Ordering::Relaxed);
                    let halt = run_query_interactive(m, &rt, &mut |_m| loop {
                        match read_key() {
                            Some(b';') | Some(b'n') | Some(b'r') | Some(b' ') | Some(b'\t') => {
                                return true
                            }
                            Some(b'\n') | Some(b'\r') | Some(b'.') | Some(b'c') | Some(b'a')
                            | None => return false,
                            _ => {}
                        }
                    });
                    if let Some(n) = halt {
                        if let Some(h) = &hist {
                            let _ = ed.save_history(h);
                        }
                        return n;
                    }
                    if buf.trim().is_empty() {
                        buf.clear();
                        break;
                    }
                }
                Ok(None) => {
                    buf.clear();
                    break;
                }
                Err(ReadError::Incomplete) => break,
                Err(ReadError::Syntax {
                    line,
                    column,
                    message,
                }) => {
                    eprintln!("ERROR: user://1:{line}:{column}: Syntax error: {message}");
                    buf.clear();
                    break;
                }
            }
        }
    }
}
