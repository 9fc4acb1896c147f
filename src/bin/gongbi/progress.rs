//! Progress on a terminal while a model loads and prepares, and Ctrl-C.
//!
//! A load or preparation that is still running after [`DELAY`] shows a line on stderr (a
//! terminal only): the stage and the share done, as the library reports them
//! ([`gongbi::Preparation`]). The first Ctrl-C asks the work to stop: the preparation
//! returns within a conjugate-gradient iteration or a mesh, and the command ends with no
//! file written ([`cancelled`], exit status 130); a second one ends the process at once.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

use gongbi::Stage;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long a load or preparation runs before its progress is shown.
pub const DELAY: Duration = Duration::from_secs(1);

/// Set by Ctrl-C (SIGINT).
pub static CANCEL: AtomicBool = AtomicBool::new(false);

/// Whether Ctrl-C asked the command to stop.
pub fn cancelled() -> bool {
    CANCEL.load(Ordering::Relaxed)
}

/// `Err` once Ctrl-C asked the command to stop: what it says.
pub fn check() -> Result<(), String> {
    match cancelled() {
        true => Err(CANCELLED.into()),
        false => Ok(()),
    }
}

/// What a cancelled command says.
pub const CANCELLED: &str = "cancelled (Ctrl-C): no file written";

/// Makes Ctrl-C set [`CANCEL`] (the second one exits at once, status 130).
pub fn install_interrupt() {
    #[cfg(unix)]
    {
        extern "C" fn on_interrupt(_: libc::c_int) {
            // Async-signal-safe: an atomic swap, and _exit.
            if CANCEL.swap(true, Ordering::Relaxed) {
                // SAFETY: _exit may be called from a signal handler.
                unsafe { libc::_exit(130) };
            }
        }
        let handler = on_interrupt as extern "C" fn(libc::c_int);
        // SAFETY: installs a handler that only touches an atomic and calls _exit.
        unsafe { libc::signal(libc::SIGINT, handler as libc::sighandler_t) };
    }
}

/// A progress line for one piece of work, hidden until it has run for [`DELAY`] (or for
/// good, off a terminal).
pub struct Shown {
    bar: ProgressBar,
    /// Each stage's share so far (`None`: not reported).
    shares: Mutex<[Option<f32>; Stage::ALL.len()]>,
    what: String,
}

impl Shown {
    /// A line for `what` (e.g. the model's file name), shown after [`DELAY`] on a terminal.
    pub fn new(what: impl Into<String>) -> Shown {
        let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
        if let Ok(style) = ProgressStyle::with_template("gongbi: {msg} [{bar:24}] {elapsed}") {
            bar.set_style(style.progress_chars("=> "));
        }
        let what = what.into();
        bar.set_message(what.clone());
        if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            let late = bar.clone();
            std::thread::spawn(move || {
                std::thread::sleep(DELAY);
                if !late.is_finished() {
                    late.set_draw_target(ProgressDrawTarget::stderr());
                    late.enable_steady_tick(Duration::from_millis(200));
                }
            });
        }
        Shown { bar, shares: Mutex::new([None; Stage::ALL.len()]), what }
    }

    /// The library's report: `share` of `stage` done. The line lists the stages reported so
    /// far, and its bar their mean share.
    pub fn report(&self, stage: Stage, share: f32) {
        let mut shares = self.shares.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(k) = Stage::ALL.iter().position(|&s| s == stage) {
            shares[k] = Some(share);
        }
        let reported: Vec<_> =
            Stage::ALL.iter().zip(shares.iter()).filter_map(|(s, v)| v.map(|v| (s, v))).collect();
        let parts: Vec<_> =
            reported.iter().map(|(s, v)| format!("{} {:.0}%", s.name(), v * 100.0)).collect();
        let mean = reported.iter().map(|(_, v)| v).sum::<f32>() / reported.len().max(1) as f32;
        let cancelling = if cancelled() { " (cancelling)" } else { "" };
        self.bar.set_message(format!("{}: {}{cancelling}", self.what, parts.join(", ")));
        self.bar.set_position((mean * 1000.0) as u64);
    }

    /// Done: the line goes.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Drop for Shown {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
