//! Timelines as files: JSON for programs (`timeline_json/2`) and an SVG
//! picture for people (`timeline_svg/2,3`): a time axis in seconds; tasks
//! as bars from their start to their end, a child below its parent and
//! overlapping siblings (par branches) in rows of their own, coloured and
//! labelled with goal and status; flaws (terms `flaw(Name, Severity,
//! Bindings)` that the flaw rules of `kb/` found) as red marks at the
//! times their bindings name, each with a line of text; and one row per
//! event time saying what happened then, its marker at that time.
//! Everything is labelled in place, so the picture is read without a
//! legend.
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
        task_top: 80.0,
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

/// The row of each task's bar: a task goes below its parent, in the first
/// row free from its start on, so overlapping siblings (the branches of a
/// `par/1`) get rows of their own and the picture reads as the tree.
pub fn lanes(tl: &Timeline) -> Vec<usize> {
    let mut lane = vec![0usize; tl.tasks.len()];
    // The end time of the last bar in each row.
    let mut busy: Vec<f64> = Vec::new();
    for (i, t) in tl.tasks.iter().enumerate() {
        let from = match t.parent {
            Some(p) if p < i => lane[p] + 1,
            _ => 0,
        };
        let end = t.end.unwrap_or(t.start);
        let mut r = from;
        while r < busy.len() && busy[r] > t.start + 1e-9 {
            r += 1;
        }
        if r == busy.len() {
            busy.push(f64::NEG_INFINITY);
        }
        busy[r] = busy[r].max(end);
        lane[i] = r;
    }
    lane
}

/// The timeline as an SVG picture: a title, the time axis, the task bars
/// (one row per lane, see [`lanes`]), the flaws' marks and then one row per
/// event time listing what happened then, each row's marker at its time.
/// Each task's bar is a `<rect>` with `id="task-N"` spanning `left + start
/// * scale` to `left + end * scale`, so a test can check where it lands.
pub fn svg(tl: &Timeline, ops: &OpTable, flaws: &[Flaw]) -> String {
    let l = layout(tl);
    let end = tl.end.max(tl.end_time());
    let lane = lanes(tl);
    let rows = lane.iter().max().map_or(0, |d| d + 1);
    let x = |t: f64| l.left + t * l.scale;
    // Events grouped by time, in time order.
    let mut groups: Vec<(f64, Vec<String>)> = Vec::new();
    for e in &tl.events {
        let text = term_text(&e.term, ops);
        match groups.last_mut() {
            Some((t, v)) if (*t - e.time).abs() < 1e-9 => v.push(text),
            _ => groups.push((e.time, vec![text])),
        }
    }
    let axis_y = 50.0;
    let task_top = l.task_top;
    let flaw_top = task_top + rows as f64 * l.row + 24.0;
    let events_top = flaw_top + 10.0 + flaws.len() as f64 * 16.0 + 24.0;
    let ev_row = 15.0;
    let height = events_top + groups.len() as f64 * ev_row + 20.0;
    let width = l.left + 900.0 + 60.0;
    let mut o = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\" font-size=\"11\">\n"
    );
    o.push_str(&format!(
        "<rect x=\"0\" y=\"0\" width=\"{width:.0}\" height=\"{height:.0}\" fill=\"white\"/>\n"
    ));
    o.push_str(&format!(
        "<text x=\"{:.1}\" y=\"18\" font-size=\"14\" font-weight=\"bold\">Timeline: {} events, {} tasks, {} s \
         (bars: tasks, green succeeded, red failed, grey evaporated)</text>\n",
        l.left,
        tl.events.len(),
        tl.tasks.len(),
        trim(end)
    ));
    // The time axis with ticks every round number of seconds; faint
    // guides down through the picture.
    o.push_str(&format!(
        "<line id=\"axis\" x1=\"{:.2}\" y1=\"{axis_y}\" x2=\"{:.2}\" y2=\"{axis_y}\" stroke=\"black\"/>\n",
        x(0.0),
        x(end.max(1e-9))
    ));
    let step = nice_step(end);
    let mut k = 0;
    loop {
        let t = k as f64 * step;
        if t > end + 1e-9 || k > 1000 {
            break;
        }
        o.push_str(&format!(
            "<line x1=\"{0:.2}\" y1=\"{1}\" x2=\"{0:.2}\" y2=\"{2:.1}\" stroke=\"#e4e4e4\"/>\
             <line x1=\"{0:.2}\" y1=\"{1}\" x2=\"{0:.2}\" y2=\"{3}\" stroke=\"black\"/>\
             <text x=\"{0:.2}\" y=\"{4}\" text-anchor=\"middle\">{5} s</text>\n",
            x(t),
            axis_y,
            height - 10.0,
            axis_y - 5.0,
            axis_y - 9.0,
            trim(t)
        ));
        k += 1;
    }
    // Tasks: bars, labelled inside with their goal and status.
    for (i, t) in tl.tasks.iter().enumerate() {
        let y = task_top + lane[i] as f64 * l.row;
        let x0 = x(t.start);
        let te = t.end.unwrap_or(t.start);
        let w = (x(te) - x0).max(0.0);
        let goal = term_text(&t.goal, ops);
        // A bar too narrow for its label has it beside the bar.
        let full = format!("{} ({})", goal, t.status.name());
        let (label, lx, anchor) = if w >= 60.0 {
            (esc(&short(&full, (w / 6.0) as usize)), x0 + 2.0, "start")
        } else if x0 > l.left + 600.0 {
            (esc(&short(&full, 50)), x0 - 6.0, "end")
        } else {
            (esc(&short(&full, 50)), x0 + w + 6.0, "start")
        };
        let zero = if w < 1.0 {
            format!(
                "<path d=\"M {x0:.2} {:.1} l 4 5 l -4 5 l -4 -5 z\" fill=\"{}\"/>",
                y + 5.0,
                status_colour(t.status)
            )
        } else {
            String::new()
        };
        o.push_str(&format!(
            "<g><title>{} {}: {} s to {} s</title>\
             <rect id=\"task-{i}\" x=\"{x0:.3}\" y=\"{y:.1}\" width=\"{w:.3}\" height=\"{:.1}\" \
             fill=\"{}\" fill-opacity=\"0.8\" stroke=\"black\" stroke-width=\"0.5\"/>{zero}\
             <text x=\"{lx:.2}\" y=\"{:.1}\" text-anchor=\"{anchor}\" fill=\"black\">{label}</text></g>\n",
            esc(&goal),
            t.status.name(),
            trim(t.start),
            trim(te),
            l.row - 6.0,
            status_colour(t.status),
            y + l.row - 11.0,
        ));
    }
    // Flaws: red marks at their times, down through the tasks, and a line
    // of text each.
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
        let at: Vec<String> = times.iter().map(|&t| format!("{} s", trim(t))).collect();
        o.push_str(&format!(
            "<text id=\"flaw-{i}\" x=\"{:.1}\" y=\"{:.1}\" fill=\"#e02020\">flaw {} (severity {}) at {}: {}</text>\n",
            l.left,
            flaw_top + 14.0 + i as f64 * 16.0,
            esc(&f.name),
            esc(&f.severity),
            at.join(", "),
            esc(&short(&f.bindings, 110)),
        ));
    }
    // Events: one row per event time, the marker at the time and what
    // happened then beside it (to the left near the right edge).
    o.push_str(&format!(
        "<text x=\"{:.1}\" y=\"{:.1}\" font-weight=\"bold\">Events</text>\n",
        l.left,
        events_top - 8.0
    ));
    for (r, (t, texts)) in groups.iter().enumerate() {
        let ex = x(*t);
        let y = events_top + r as f64 * ev_row;
        let label = esc(&short(
            &format!("{} s: {}", trim(*t), texts.join(", ")),
            110,
        ));
        let (tx, anchor) = if ex > l.left + 500.0 {
            (ex - 6.0, "end")
        } else {
            (ex + 6.0, "start")
        };
        o.push_str(&format!(
            "<g id=\"events-{r}\"><title>{}</title>\
             <line x1=\"{ex:.2}\" y1=\"{axis_y}\" x2=\"{ex:.2}\" y2=\"{:.1}\" stroke=\"#3b6fb6\" stroke-opacity=\"0.25\"/>\
             <circle cx=\"{ex:.2}\" cy=\"{:.1}\" r=\"3\" fill=\"#3b6fb6\"/>\
             <circle cx=\"{ex:.2}\" cy=\"{axis_y}\" r=\"2\" fill=\"#3b6fb6\"/>\
             <text x=\"{tx:.2}\" y=\"{:.1}\" text-anchor=\"{anchor}\" fill=\"#1d3d6e\">{label}</text></g>\n",
            esc(&texts.join(", ")),
            y - 4.0,
            y - 4.0,
            y,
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

/// Where a flaw's bindings point on the timeline: the number in every
/// `time(T)` or `at(T)` (or `time-T`, `at-T`) it holds, and the end of every
/// task `'$task'(N)` it names. Other numbers (a distance, a severity) are
/// not times.
pub fn times_in(t: &FlatTerm, tl: &Timeline) -> Vec<f64> {
    let number = |c: Cell| match t.deref(c) {
        Cell::Flt(f) => Some(f),
        Cell::Int(i) => Some(i as f64),
        _ => None,
    };
    let is_time_key =
        |c: Cell| matches!(t.deref(c), Cell::Atom(a) if a.name() == "time" || a.name() == "at");
    let mut out = Vec::new();
    let mut work = vec![t.root()];
    while let Some(c) = work.pop() {
        let c = t.deref(c);
        let Some((f, n, a)) = t.functor_of(c) else {
            continue;
        };
        match (f.name(), n) {
            ("$task", 1) => {
                if let Cell::Int(k) = t.cell(a) {
                    if let Some(task) = tl.tasks.get(k as usize) {
                        out.push(task.end.unwrap_or(task.start));
                    }
                }
            }
            ("time", 1) | ("at", 1) => out.extend(number(t.cell(a))),
            ("-", 2) if is_time_key(t.cell(a)) => out.extend(number(t.cell(a + 1))),
            _ => {
                for k in 0..n {
                    work.push(t.cell(a + k));
                }
            }
        }
    }
    out.retain(|x| x.is_finite());
    out
}
