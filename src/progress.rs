//! Progress of a long run: an indicatif bar (simulated time, steps per second, ETA) on a
//! terminal, a plain line every few seconds otherwise, nothing with `--quiet`.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// Reports simulated time against the end time.
pub struct Progress {
    bar: Option<ProgressBar>,
    plain: bool,
    end_time: f64,
    started: Instant,
    last_line: Instant,
    start_time: f64,
    start_step: u64,
}

/// Ticks on the bar per simulated end time.
const TICKS: u64 = 10_000;

impl Progress {
    /// Progress towards `end_time` from `start_time` (a resumed run starts later).
    pub fn new(end_time: f64, start_time: f64, start_step: u64, quiet: bool) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (!quiet && terminal).then(|| {
            let bar = ProgressBar::new(TICKS);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:30} t = {msg} [{elapsed_precise} elapsed, ETA {eta}]",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar
        });
        Self {
            bar,
            plain: !quiet && !terminal,
            end_time,
            started: Instant::now(),
            last_line: Instant::now(),
            start_time,
            start_step,
        }
    }

    /// After a step: time reached and steps taken so far.
    pub fn update(&mut self, time: f64, step: u64) {
        if self.bar.is_none() && !self.plain {
            return;
        }
        let elapsed = self.started.elapsed().as_secs_f64().max(1e-9);
        let rate = (step - self.start_step) as f64 / elapsed;
        let message = format!("{time:.4e} / {:.4e} s, {rate:.0} steps/s", self.end_time);
        if let Some(bar) = &self.bar {
            if step.is_multiple_of(20) {
                bar.set_position((time / self.end_time * TICKS as f64) as u64);
                bar.set_message(message);
            }
        } else if self.last_line.elapsed() >= Duration::from_secs(5) {
            self.last_line = Instant::now();
            let done = (time - self.start_time) / (self.end_time - self.start_time).max(1e-300);
            let eta = if done > 0.0 {
                elapsed * (1.0 - done) / done
            } else {
                f64::NAN
            };
            eprintln!(
                "progress: t = {message}, {:.0} % , ETA {eta:.0} s",
                100.0 * done
            );
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
