//! Timelines as files: JSON for programs (`timeline_json/2`) and an SVG
//! picture for people (`timeline_svg/2,3`): events as ticks on a time
//! axis, labelled; tasks as bars from their start to their end, one row per
//! depth of the task tree, coloured and labelled by status; flaws (terms
//! `flaw(Name, Severity, Bindings)` that the flaw rules of `kb/` found)
//! marked in red at the times their bindings name, and listed. Everything
//! is labelled in place, so the picture is read without a legend.
//!
//! Both writers are deterministic: the same timeline gives the same bytes
//! (numbers are written with Rust's shortest round-trip form), which is
//! what the determinism test of `project_all` compares.

use super::store::{Status, Timeline};
use envision_interpreter::reader::OpTable;
use envision_interpreter::term::write::{write_term, WriteOptions};
use envision_interpreter::{Cell, FlatTerm, Store};

/// A term as `writeq/1` writes it.
pub fn term_text(t: &FlatTerm, ops: &OpTable) -> String {
    let mut s = String::new();
    write_term(t, t.root(), &WriteOptions::writeq(), ops, &mut s);
    s
}

fn json_str(s: &str, out: &mut String) {
    out.push('"');
    for ch in s.chars() {
        match ch {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
}

fn json_num(x: f64, out: &mut String) {
    if x.is_finite() {
        out.push_str(&format!("{x:?}"));
    } else {
        out.push_str("null");
    }
}

/// The timeline as JSON: `{"end": T, "events": [{"time", "event"}],
/// "tasks": [{"id", "goal", "parent", "start", "end", "status", "error"}],
/// "designators": [{"designator", "solution"}]}`, terms written as
/// `writeq/1` writes them.
pub fn json(tl: &Timeline, ops: &OpTable) -> String {
    let mut o = String::from("{\"end\": ");
    json_num(tl.end.max(tl.end_time()), &mut o);
    o.push_str(",\n \"events\": [");
    for (i, e) in tl.events.iter().enumerate() {
        o.push_str(if i == 0 { "\n  " } else { ",\n  " });
        o.push_str("{\"time\": ");
        json_num(e.time, &mut o);
        o.push_str(", \"event\": ");
        json_str(&term_text(&e.term, ops), &mut o);
        o.push('}');
    }
    o.push_str("],\n \"tasks\": [");
    for (i, t) in tl.tasks.iter().enumerate() {
        o.push_str(if i == 0 { "\n  " } else { ",\n  " });
        o.push_str(&format!("{{\"id\": {i}, \"goal\": "));
        json_str(&term_text(&t.goal, ops), &mut o);
        o.push_str(", \"parent\": ");
        match t.parent {
            Some(p) => o.push_str(&p.to_string()),
            None => o.push_str("null"),
        }
        o.push_str(", \"start\": ");
        json_num(t.start, &mut o);
        o.push_str(", \"end\": ");
        json_num(t.end.unwrap_or(t.start), &mut o);
        o.push_str(", \"status\": ");
        json_str(t.status.name(), &mut o);
        o.push_str(", \"error\": ");
        match &t.error {
            Some(e) => json_str(&term_text(e, ops), &mut o),
            None => o.push_str("null"),
        }
        o.push('}');
    }
    o.push_str("],\n \"designators\": [");
    for (i, (d, s)) in tl.designators.iter().enumerate() {
        o.push_str(if i == 0 { "\n  " } else { ",\n  " });
        o.push_str("{\"designator\": ");
        json_str(&term_text(d, ops), &mut o);
        o.push_str(", \"solution\": ");
        json_str(&term_text(s, ops), &mut o);
        o.push('}');
    }
    o.push_str("]}\n");
    o
}

/// A flaw to mark: its name, severity and the times its bindings name.
pub struct Flaw {
    /// The flaw's name (`object_occluded`, ...).
    pub name: String,
    /// Its severity (a number, written as given).
    pub severity: String,
    /// Its bindings, as text.
    pub bindings: String,
    /// Projection times found in its bindings (a task's span, an event's
    /// time): where the mark goes. Empty: marked at the end.
    pub times: Vec<f64>,
}

/// Layout of the SVG picture (pixels).
pub struct Layout {
    /// Left margin before time 0.
    pub left: f64,
    /// Pixels per second.
    pub scale: f64,
    /// Top of the task rows.
    pub task_top: f64,
    /// Height of a task row.
    pub row: f64,
}

/// The layout for a timeline: the time axis fills 900 pixels.
pub fn layout(tl: &Timeline) -> Layout {
    let end = tl.end.max(tl.end_time()).max(1e-9);
    Layout {
        left: 60.0,
        scale: 900.0 / end,
        task_top: 150.0,
        row: 26.0,
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn short(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        let t: String = s.chars().take(n.saturating_sub(1)).collect();
        format!("{t}…")
    }
}

fn status_colour(s: Status) -> &'static str {
    match s {
        Status::Succeeded => "#4c9a5a",
        Status::Failed => "#c0392b",
        Status::Evaporated => "#9e9e9e",
        Status::Running => "#3b6fb6",
    }
}

/// The depth of each task in the tree (iteratively: parents come first).
pub fn depths(tl: &Timeline) -> Vec<usize> {
    let mut d = vec![0usize; tl.tasks.len()];
    for (i, t) in tl.tasks.iter().enumerate() {
        if let Some(p) = t.parent {
            if p < i {
                d[i] = d[p] + 1;
            }
        }
    }
    d
}

/// The timeline as an SVG picture. Each task's bar is a `<rect>` with
/// `id="task-N"` spanning `left + start * scale` to `left + end * scale`,
/// so a test can check where it lands.
pub fn svg(tl: &Timeline, ops: &OpTable, flaws: &[Flaw]) -> String {
    let l = layout(tl);
    let end = tl.end.max(tl.end_time());
    let depth = depths(tl);
    let rows = depth.iter().max().map_or(0, |d| d + 1);
    let flaw_top = l.task_top + rows as f64 * l.row + 30.0;
    let height = flaw_top + 20.0 + flaws.len() as f64 * 18.0 + 20.0;
    let width = l.left + 900.0 + 60.0;
    let x = |t: f64| l.left + t * l.scale;
    let mut o = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\" font-size=\"11\">\n"
    );
    o.push_str(&format!(
        "<rect x=\"0\" y=\"0\" width=\"{width:.0}\" height=\"{height:.0}\" fill=\"white\"/>\n"
    ));
    o.push_str(&format!(
        "<text x=\"{:.1}\" y=\"18\" font-size=\"14\" font-weight=\"bold\">Timeline: {} events, {} tasks, {:.2} s</text>\n",
        l.left,
        tl.events.len(),
        tl.tasks.len(),
        end
    ));
    // The time axis with ticks every round number of seconds.
    let axis_y = 120.0;
    o.push_str(&format!(
        "<line id=\"axis\" x1=\"{:.2}\" y1=\"{axis_y}\" x2=\"{:.2}\" y2=\"{axis_y}\" stroke=\"black\"/>\n",
        x(0.0),
        x(end.max(1e-9))
    ));
    let step = nice_step(end);
    let mut t = 0.0;
    let mut k = 0;
    while t <= end + 1e-9 && k < 1000 {
        o.push_str(&format!(
            "<line x1=\"{0:.2}\" y1=\"{1}\" x2=\"{0:.2}\" y2=\"{2}\" stroke=\"black\"/>\
             <text x=\"{0:.2}\" y=\"{3}\" text-anchor=\"middle\">{4} s</text>\n",
            x(t),
            axis_y,
            axis_y + 5.0,
            axis_y + 17.0,
            trim(t)
        ));
        k += 1;
        t = k as f64 * step;
    }
    // Events: a tick and a slanted label above the axis.
    for (i, e) in tl.events.iter().enumerate() {
        let ex = x(e.time);
        let label = esc(&short(&term_text(&e.term, ops), 40));
        o.push_str(&format!(
            "<g id=\"event-{i}\"><title>{} at {} s</title>\
             <line x1=\"{ex:.2}\" y1=\"{:.1}\" x2=\"{ex:.2}\" y2=\"{axis_y}\" stroke=\"#3b6fb6\"/>\
             <circle cx=\"{ex:.2}\" cy=\"{axis_y}\" r=\"2.5\" fill=\"#3b6fb6\"/>\
             <text x=\"{ex:.2}\" y=\"{:.1}\" transform=\"rotate(-35 {ex:.2} {:.1})\" fill=\"#3b6fb6\">{label}</text></g>\n",
            esc(&term_text(&e.term, ops)),
            trim(e.time),
            axis_y - 12.0,
            axis_y - 15.0,
            axis_y - 15.0,
        ));
    }
    // Tasks: bars, one row per depth of the tree.
    for (i, t) in tl.tasks.iter().enumerate() {
        let y = l.task_top + depth[i] as f64 * l.row;
        let x0 = x(t.start);
        let w = (x(t.end.unwrap_or(t.start)) - x0).max(0.0);
        let goal = term_text(&t.goal, ops);
        let label = esc(&short(
            &format!("{} ({})", goal, t.status.name()),
            (w / 6.0) as usize + 1,
        ));
        o.push_str(&format!(
            "<g><title>{} {}: {} s to {} s</title>\
             <rect id=\"task-{i}\" x=\"{x0:.3}\" y=\"{y:.1}\" width=\"{w:.3}\" height=\"{:.1}\" \
             fill=\"{}\" fill-opacity=\"0.8\" stroke=\"black\" stroke-width=\"0.5\"/>\
             <text x=\"{:.2}\" y=\"{:.1}\" fill=\"black\">{label}</text></g>\n",
            esc(&goal),
            t.status.name(),
            trim(t.start),
            trim(t.end.unwrap_or(t.start)),
            l.row - 6.0,
            status_colour(t.status),
            x0 + 2.0,
            y + l.row - 11.0,
        ));
    }
    // Flaws: red marks on the axis and a list.
    for (i, f) in flaws.iter().enumerate() {
        let times: Vec<f64> = if f.times.is_empty() {
            vec![end]
        } else {
            f.times.clone()
        };
        for &t in &times {
            let fx = x(t);
            o.push_str(&format!(
                "<path class=\"flaw\" d=\"M {fx:.2} {0:.1} l -6 -10 l 12 0 z\" fill=\"#e02020\"/>\
                 <line x1=\"{fx:.2}\" y1=\"{1:.1}\" x2=\"{fx:.2}\" y2=\"{0:.1}\" stroke=\"#e02020\" stroke-dasharray=\"3 2\"/>\n",
                flaw_top,
                axis_y
            ));
        }
        o.push_str(&format!(
            "<text id=\"flaw-{i}\" x=\"{:.1}\" y=\"{:.1}\" fill=\"#e02020\">flaw {} (severity {}): {}</text>\n",
            l.left,
            flaw_top + 20.0 + i as f64 * 18.0,
            esc(&f.name),
            esc(&f.severity),
            esc(&short(&f.bindings, 120)),
        ));
    }
    o.push_str("</svg>\n");
    o
}

/// A tick spacing of 1, 2 or 5 times a power of ten giving 5 to 12 ticks.
fn nice_step(end: f64) -> f64 {
    if end <= 0.0 {
        return 1.0;
    }
    let raw = end / 8.0;
    let p = 10f64.powf(raw.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * p >= raw {
            return m * p;
        }
    }
    10.0 * p
}

/// A time as text without float noise.
fn trim(t: f64) -> String {
    let r = (t * 1000.0).round() / 1000.0;
    let s = format!("{r}");
    s
}

/// Where a flaw's bindings point on the timeline: every float in the term
/// that lies in [0, end] (the contract's times are floats) and the end of
/// every task `'$task'(N)` it names.
pub fn times_in(t: &FlatTerm, tl: &Timeline) -> Vec<f64> {
    let end = tl.end.max(tl.end_time());
    let mut out = Vec::new();
    let mut work = vec![t.root()];
    while let Some(c) = work.pop() {
        match t.deref(c) {
            Cell::Flt(f) if (0.0..=end).contains(&f) => out.push(f),
            c @ (Cell::Cmp(_) | Cell::Lst(_)) => {
                if let Some((f, n, a)) = t.functor_of(c) {
                    if f.name() == "$task" && n == 1 {
                        if let Cell::Int(k) = t.cell(a) {
                            if let Some(task) = tl.tasks.get(k as usize) {
                                out.push(task.end.unwrap_or(task.start));
                            }
                        }
                        continue;
                    }
                    for k in 0..n {
                        work.push(t.cell(a + k));
                    }
                }
            }
            _ => {}
        }
    }
    out
}
