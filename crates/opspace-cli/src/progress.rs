//! Progress on stderr for the long runs (optimize, sweeps, large maps, capability maps):
//! indicatif's bars and spinners, drawn only when stderr is a terminal, so that a script,
//! a pipe or a test sees nothing of them.

use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressFinish, ProgressStyle};

/// Where the bars draw: stderr when it is a terminal, nowhere otherwise (indicatif's
/// stderr target hides itself then), at most 10 times a second.
fn target() -> ProgressDrawTarget {
    ProgressDrawTarget::stderr_with_hz(10)
}

/// A bar of `len` steps of what `unit` counts, labelled `what`.
pub fn bar(len: u64, what: &str, unit: &str) -> ProgressBar {
    let style = ProgressStyle::with_template(&format!(
        "{{msg}} [{{bar:30}}] {{human_pos}}/{{human_len}} {unit}, {{elapsed}} (about {{eta}} left)"
    ))
    .unwrap_or_else(|_| ProgressStyle::default_bar())
    .progress_chars("=> ");
    // Cleared when dropped too: after an error only its line stays.
    let b = ProgressBar::with_draw_target(Some(len), target())
        .with_style(style)
        .with_finish(ProgressFinish::AndClear);
    b.set_message(what.to_owned());
    b
}

/// A spinner with the elapsed time, for a run that does not count its steps.
pub fn spinner(what: &str) -> ProgressBar {
    let style = ProgressStyle::with_template("{spinner} {msg}, {elapsed}")
        .unwrap_or_else(|_| ProgressStyle::default_spinner());
    let s = ProgressBar::with_draw_target(None, target())
        .with_style(style)
        .with_finish(ProgressFinish::AndClear);
    s.set_message(what.to_owned());
    s.enable_steady_tick(Duration::from_millis(120));
    s
}
