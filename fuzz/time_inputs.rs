//! `cargo run --release --example time_inputs -- DIR...`: run `run_program`
//! (uninstrumented) on every input in the folders (a corpus), each once in
//! the one reused engine as the target does, and print the mean time per
//! input, the median, and the slowest inputs (ten, or `TOP` of them) with
//! the programs they make: where a slow fuzzing run spends its time.

#[allow(dead_code)]
#[path = "checks.rs"]
mod checks;

fn main() {
    let mut inputs: Vec<(String, Vec<u8>)> = Vec::new();
    for dir in std::env::args().skip(1) {
        let entries = match std::fs::read_dir(&dir) {
            Ok(e) => e,
            Err(e) => {
                eprintln!("{dir}: {e}");
                continue;
            }
        };
        for e in entries.flatten() {
            let p = e.path();
            if let Ok(data) = std::fs::read(&p) {
                inputs.push((p.display().to_string(), data));
            }
        }
    }
    if inputs.is_empty() {
        eprintln!("no inputs");
        return;
    }
    inputs.sort();
    let mut times: Vec<(f64, usize)> = Vec::with_capacity(inputs.len());
    let start = std::time::Instant::now();
    for (k, (_, data)) in inputs.iter().enumerate() {
        let t = std::time::Instant::now();
        checks::run_program(data);
        times.push((t.elapsed().as_secs_f64(), k));
    }
    let total = start.elapsed().as_secs_f64();
    times.sort_by(|a, b| b.0.total_cmp(&a.0));
    let n = times.len();
    println!(
        "%% {n} inputs in {total:.3} s: mean {:.3} ms, median {:.3} ms, 90th percentile {:.3} ms",
        total * 1e3 / n as f64,
        times[n / 2].0 * 1e3,
        times[n / 10].0 * 1e3,
    );
    let top = std::env::var("TOP")
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(10);
    for &(t, k) in times.iter().take(top) {
        let (name, data) = &inputs[k];
        println!(
            "%% {:.3} ms ({:.1} %) {name}\n{}",
            t * 1e3,
            t / total * 100.0,
            checks::program_text(data)
        );
    }
}
