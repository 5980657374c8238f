//! Scenes shared by the criterion benches (`mod common;` in each bench
//! that needs one; a folder, so that cargo does not take it for a bench).

use crate::support::assert_holds as run;
use envision_builtins::embed::engine;
use envision_interpreter::Machine;

/// The IAI kitchen, the PR2 and 20 objects on the kitchen island.
pub fn kitchen_scene(d: &std::path::Path) -> Machine {
    std::env::set_var("ENVISION_PACKAGE_PATH", d.join("packages"));
    let mut m = engine().expect("engine");
    run(
        &mut m,
        &format!(
            "load_urdf('{}', kitchen, pose([0,0,0],[0,0,0,1]))",
            d.join("worlds/kitchen.urdf").display()
        ),
    );
    run(
        &mut m,
        &format!(
            "load_urdf('{}', pr2, pose([0.5,1.5,0],[0,0,1,0]))",
            d.join("robots/pr2.urdf").display()
        ),
    );
    let mug = d.join("objects/cram/mug.stl");
    for k in 0..20 {
        let (x, y) = (-1.35 + 0.15 * (k % 4) as f64, 0.7 + 0.2 * (k / 4) as f64);
        let g = if k % 2 == 0 {
            format!(
                "spawn(o{k}, mug, mesh('{}'), pose([{x},{y},0.9202],[0,0,0,1]))",
                mug.display()
            )
        } else {
            format!("spawn(o{k}, box, box(0.06, 0.06, 0.1), pose([{x},{y},0.9115],[0,0,0,1]))")
        };
        run(&mut m, &g);
    }
    m
}
