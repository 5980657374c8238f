//! Engines in parallel threads (what `project_all/3` will do): each with its
//! own world, flags, render cache and generator, sharing only the process's
//! locked mesh cache and GPU renderer. Four threads that load the kitchen
//! and ask the same seeded questions of seeing and reaching must give the
//! answers one engine gives alone, whichever renderer `auto` picks.

mod common;

use envision_builtins::embed::{engine, query};
use envision_interpreter::Machine;
use std::path::PathBuf;

/// The kitchen KB loaded into a fresh engine.
fn kitchen() -> Machine {
    let mut m = engine().expect("engine");
    let kb = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/kitchen.pl");
    common::assert_holds(&mut m, &format!("consult('{}')", kb.display()));
    m
}

/// The answers, as numbers, of a fixed seeded session: visibility of the
/// cup with the head pointed at it, a sampled base pose for reaching it,
/// reachability from there, the count of what blocks the arm, and the
/// counts of occluders with the camera at the robot's start.
fn session(m: &mut Machine, renderer: &str) -> Vec<Option<f64>> {
    let goals: [(&str, &[&str]); 4] = [
        (
            "look_at(pr2, cup), visibility(pr2, cup, F), F1 is round(F * 1000)",
            &["F1"],
        ),
        (
            "set_random(seed(7)), once(poses_for_reaching(pr2, cup, P)), \
             P = pose([X, Y, _], _), X1 is round(X * 1e6), Y1 is round(Y * 1e6), \
             set_pose(pr2, P), (reachable(pr2, cup) -> R = 1 ; R = 0), \
             (blocking(pr2, cup, B) -> length(B, N) ; N = -1)",
            &["X1", "Y1", "R", "N"],
        ),
        (
            "findall(O, (look_at(pr2, cup), occluding(pr2, plate, O)), Os), length(Os, K)",
            &["K"],
        ),
        (
            "findall(O, (look_at(pr2, cup), visible(pr2, O)), Vs), length(Vs, V)",
            &["V"],
        ),
    ];
    common::assert_holds(m, &format!("set_physics_flag(renderer, {renderer})"));
    let mut out = Vec::new();
    for (g, want) in goals {
        match query(m, g, want) {
            Ok(Some(v)) => out.extend(v),
            other => panic!("{g}: {:?}", other.map(|o| o.is_some())),
        }
    }
    out
}

#[test]
fn four_engines_in_threads_answer_as_one_alone() {
    // Mesa's loaders want a runtime folder when `auto` opens the GPU.
    envision_builtins::seeing::gpu::quiet_mesa_loaders();
    for renderer in ["cpu", "auto"] {
        let alone = session(&mut kitchen(), renderer);
        assert!(alone.iter().all(|v| v.is_some()), "{alone:?}");
        let handles: Vec<_> = (0..4)
            .map(|_| {
                let r = renderer.to_string();
                std::thread::Builder::new()
                    .stack_size(64 << 20)
                    .spawn(move || session(&mut kitchen(), &r))
                    .expect("thread")
            })
            .collect();
        for h in handles {
            let got = h.join().expect("engine thread");
            assert_eq!(got, alone, "renderer {renderer}");
        }
    }
}
