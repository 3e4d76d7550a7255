//! Feedback on long runs: a progress bar or a spinner on a terminal, and a heartbeat line
//! every few seconds on standard error when it is not a terminal (a log file, a cluster
//! job), where the bar draws nothing.

use indicatif::{ProgressBar, ProgressStyle, WeakProgressBar};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Seconds between heartbeat lines when standard error is not a terminal; the variable
/// `WHEELRAIL_HEARTBEAT_S` overrides it (a positive number of seconds).
pub const HEARTBEAT_S: f64 = 5.0;

fn heartbeat_interval() -> Duration {
    let s = std::env::var("WHEELRAIL_HEARTBEAT_S")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .unwrap_or(HEARTBEAT_S);
    Duration::from_secs_f64(s)
}

/// Starts the heartbeat of `bar` when standard error is not a terminal: a line
/// "`label`: running for 12 s (k of n unit)" every [`HEARTBEAT_S`] seconds until the bar is
/// finished or dropped. On a terminal the bar draws itself and nothing else is printed.
pub fn heartbeat(bar: &ProgressBar, label: &str, unit: &str) {
    if std::io::stderr().is_terminal() {
        return;
    }
    let weak: WeakProgressBar = bar.downgrade();
    let (label, unit) = (label.to_string(), unit.to_string());
    let every = heartbeat_interval();
    let started = Instant::now();
    std::thread::spawn(move || {
        let tick = every.min(Duration::from_millis(100));
        let mut next = every;
        loop {
            std::thread::sleep(tick);
            let Some(bar) = weak.upgrade() else { break };
            if bar.is_finished() {
                break;
            }
            let elapsed = started.elapsed();
            if elapsed < next {
                continue;
            }
            next = elapsed + every;
            let counts = match bar.length() {
                Some(n) => format!(" ({} of {n} {unit})", bar.position()),
                None => String::new(),
            };
            eprintln!(
                "{label}: running for {:.1} s{counts}",
                elapsed.as_secs_f64()
            );
        }
    });
}

/// A spinner for a run whose length in steps is not known ahead (simulate, orbit,
/// continue), with its heartbeat: on a terminal it shows the elapsed time and `label`; off
/// one, the heartbeat lines. Call `finish_and_clear` before printing the results.
pub fn activity(label: &str) -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {elapsed_precise} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.set_message(label.to_string());
    bar.enable_steady_tick(Duration::from_millis(200));
    heartbeat(&bar, label, "");
    bar
}
