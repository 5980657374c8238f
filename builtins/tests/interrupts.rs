//! Long native work stops when the engine is interrupted (Ctrl-C sets the
//! engine's interrupt flag): a big picture is rendered in bands and the
//! flag is looked at between them, so `render_png/2,3` and
//! `render_ids_png/2,3` throw `'$aborted'` and write no file, instead of
//! finishing the whole picture first; `visibility/3` and its kin look at
//! the flag between the bodies they enumerate.

mod common;

use envision_builtins::embed::{engine, holds};
use envision_interpreter::{Atom, Cell, Machine, PrologError};
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::time::Duration;

fn kitchen() -> Machine {
    let mut m = engine().expect("engine");
    let kb = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/kitchen.pl");
    common::assert_holds(&mut m, &format!("consult('{}')", kb.display()));
    common::assert_holds(&mut m, "set_physics_flag(renderer, cpu)");
    // 16.7 million pixels: seconds of ray casting on a few cores.
    common::assert_holds(
        &mut m,
        "set_physics_flag(camera, camera(4096, 4096, 0.8726646259971648, 0.1, 10))",
    );
    m
}

/// Run `goal`, interrupting the engine 200 ms after it starts.
fn interrupted(m: &mut Machine, goal: &str) -> Result<bool, PrologError> {
    let flag = m.interrupt.clone();
    let t = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(200));
        flag.store(true, Ordering::Relaxed);
    });
    let r = holds(m, goal);
    t.join().expect("the interrupter");
    r
}

fn is_abort(r: &Result<bool, PrologError>) -> bool {
    matches!(r, Err(PrologError::Thrown(t)) if t.cells.first() == Some(&Cell::Atom(Atom::new("$aborted"))))
}

#[test]
fn an_interrupted_picture_throws_aborted_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("envision-interrupts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let mut m = kitchen();
    for (k, goal) in ["render_png(pr2, '{f}')", "render_ids_png(_, pr2, '{f}')"]
        .iter()
        .enumerate()
    {
        let f = dir.join(format!("picture{k}.png"));
        let goal = goal.replace("{f}", &f.display().to_string());
        let r = interrupted(&mut m, &goal);
        assert!(is_abort(&r), "{goal}: {r:?}");
        assert!(!f.exists(), "{goal}: the picture was written");
        // The flag was taken, as the engine takes it: the next goal runs.
        assert!(!m.interrupt.load(Ordering::Relaxed));
        assert!(holds(&mut m, "true").expect("true"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_interrupted_enumeration_of_what_is_seen_throws_aborted() {
    let mut m = kitchen();
    // Four million pixels: one full render is quick, every body's solo
    // render after it adds up (about 0.6 s here in all, against the
    // interrupt's 0.2 s; at a million pixels the whole enumeration took
    // 0.18 s once the seeing questions got faster).
    common::assert_holds(
        &mut m,
        "set_physics_flag(camera, camera(2048, 2048, 0.8726646259971648, 0.1, 10))",
    );
    // Every answer, not the first: one body's answer can come within the
    // 200 ms before the interrupt (it did once the seeing questions got
    // faster), the whole enumeration does not.
    let r = interrupted(&mut m, "forall(visibility(pr2, _, _), true)");
    assert!(is_abort(&r), "{r:?}");
    assert!(!m.interrupt.load(Ordering::Relaxed));
}
