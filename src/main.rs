//! The `envision` command: thin glue that builds a program database, lets
//! the interpreter and the world library register their predicates, loads
//! the prelude and the user's files, and runs goals or the toplevel with
//! SWI-Prolog's command-line conventions.

use envision_builtins::embed;
use envision_interpreter::library::load::{self, LoadState};
use envision_interpreter::library::messages;
use envision_interpreter::machine::copy;
use envision_interpreter::toplevel;
use envision_interpreter::{Database, Machine, PrologError};
use std::sync::Arc;

const HELP: &str = "\
envision: a Prolog in which a robot's knowledge base asks a 3D physics world what would happen.

Usage: envision [options] [file.pl ...]

Options:
  -g Goal      run Goal after loading the files (repeatable); a failure
               exits with status 1, an error with status 2
  -t Goal      run Goal instead of the interactive toplevel (e.g. -t halt)
  -q           quiet: no banner
  --version    print the version and exit
  --help       print this help and exit

With no -t the toplevel starts: interactive on a terminal, and when standard
input is not a terminal it reads queries one after another and prints every
answer.";

struct Args {
    files: Vec<String>,
    goals: Vec<String>,
    toplevel: Option<String>,
    quiet: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        files: Vec::new(),
        goals: Vec::new(),
        toplevel: None,
        quiet: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(s) = it.next() {
        match s.as_str() {
            "-g" => a.goals.push(it.next().ok_or("-g needs a goal")?),
            "-t" => a.toplevel = Some(it.next().ok_or("-t needs a goal")?),
            "-q" => a.quiet = true,
            "--version" => {
                println!("envision {}", envision_interpreter::VERSION);
                std::process::exit(0);
            }
            "--help" | "-h" => {
                println!("{HELP}");
                std::process::exit(0);
            }
            "--" => a.files.extend(it.by_ref()),
            f if f.starts_with('-') && f.len() > 1 => return Err(format!("unknown option {f}")),
            f => a.files.push(f.to_string()),
        }
    }
    Ok(a)
}

/// Run a goal given as text; `Ok(true)` on success.
fn run_goal_text(m: &mut Machine, text: &str) -> Result<bool, PrologError> {
    let (g, _) = embed::read_goal(m, text)?;
    m.solve_once(g)
}

fn exit_with(m: &mut Machine, code: i32) -> ! {
    envision_interpreter::library::flush_all(m);
    std::process::exit(code)
}

fn main() {
    // Here, while the process has a single thread.
    envision_builtins::seeing::gpu::quiet_mesa_loaders();
    // A panic is a bug of envision, which the engine reports as
    // error(system_error(Message), Context); the default hook's "thread
    // panicked at" lines would come on top. RUST_BACKTRACE=1 keeps them.
    if std::env::var_os("RUST_BACKTRACE").is_none() {
        std::panic::set_hook(Box::new(|_| {}));
    }
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("envision: {e}\n\n{HELP}");
            std::process::exit(2);
        }
    };
    let db = embed::database();
    // Deep recursion lives on the machine's own stacks, but give the main
    // thread room for the library's native code.
    let child = std::thread::Builder::new()
        .stack_size(64 << 20)
        .spawn(move || run(db, args));
    match child.map(|h| h.join()) {
        Ok(Ok(())) => {}
        _ => std::process::exit(70),
    }
}

fn run(db: Arc<Database>, args: Args) {
    let mut m = Machine::new(db);
    if let Err(e) = toplevel::guarded(&mut m, embed::load_preludes) {
        toplevel::print_error(&mut m, &e);
        exit_with(&mut m, 70);
    }
    for f in &args.files {
        // Found as consult/1 finds a file: as given, else with `.pl`.
        let path = load::resolve(&mut m, f);
        if !path.is_file() {
            eprintln!("ERROR: source_sink `{f}' does not exist");
            exit_with(&mut m, 1);
        }
        let abs = std::fs::canonicalize(&path).unwrap_or(path);
        if let Ok(mut lf) = m.db.loaded_files.lock() {
            lf.push(abs.display().to_string());
        }
        match toplevel::guarded(&mut m, |m| load::consult_file(m, &abs)) {
            Ok(()) => {}
            Err(PrologError::Halt(n)) => exit_with(&mut m, n),
            Err(e) => {
                toplevel::print_error(&mut m, &e);
                exit_with(&mut m, 1);
            }
        }
        m.reset();
    }
    if let Some(g) = m.ext::<LoadState>().main_goal.take() {
        // SWI-Prolog's words and statuses: 1 when main fails, 2 when it
        // raises an error.
        let at = match m.ext::<LoadState>().main_origin.take() {
            Some((file, line)) => format!("{}: ", load::location(&file, line)),
            None => String::new(),
        };
        let mut vars = Vec::new();
        let goal = copy::materialize(&mut m.heap, &g, &mut vars);
        let code = match toplevel::guarded(&mut m, |m| m.solve_once(goal)) {
            Ok(true) => 0,
            Ok(false) => {
                envision_interpreter::library::flush_all(&mut m);
                let text = messages::flat_text(&m, &g, true);
                eprintln!("ERROR: {at}user:{text}: false");
                1
            }
            Err(PrologError::Halt(n)) => n,
            Err(e) => {
                let msg = messages::error_message(&mut m, &e);
                envision_interpreter::library::flush_all(&mut m);
                let text = messages::flat_text(&m, &g, true);
                eprintln!("ERROR: {at}user:{text}: {msg}");
                2
            }
        };
        exit_with(&mut m, code);
    }
    // A -g goal that fails stops with status 1, one that raises an error
    // with status 2, as in SWI-Prolog.
    for g in &args.goals {
        match toplevel::guarded(&mut m, |m| run_goal_text(m, g)) {
            Ok(true) => {}
            Ok(false) => {
                envision_interpreter::library::flush_all(&mut m);
                eprintln!("ERROR: -g {g}: false");
                exit_with(&mut m, 1);
            }
            Err(PrologError::Halt(n)) => exit_with(&mut m, n),
            Err(e) => {
                let msg = messages::error_message(&mut m, &e);
                envision_interpreter::library::flush_all(&mut m);
                eprintln!("ERROR: -g {g}: {msg}");
                exit_with(&mut m, 2);
            }
        }
        m.reset();
    }
    if let Some(t) = &args.toplevel {
        let code = match toplevel::guarded(&mut m, |m| run_goal_text(m, t)) {
            Ok(true) => 0,
            Ok(false) => 1,
            Err(PrologError::Halt(n)) => n,
            Err(e) => {
                toplevel::print_error(&mut m, &e);
                1
            }
        };
        exit_with(&mut m, code);
    }
    if !args.quiet && std::io::IsTerminal::is_terminal(&std::io::stdin()) {
        println!(
            "envision {} (a Prolog for robots that imagine). Ctrl-D leaves; help(Name) explains a predicate.",
            envision_interpreter::VERSION
        );
    }
    let n = toplevel::run(&mut m);
    exit_with(&mut m, n);
}
