//! Stopping a render early (issue #19): Ctrl-C (SIGINT), SIGTERM and `--time-limit` ask the
//! render to stop after the pass in flight; a second signal stops the process at once.
//!
//! The handler only stores into atomics (async-signal-safe); the render polls
//! [`STOP`] between passes. The exit status is the shell's for the signal: 128 + its number
//! (130 for SIGINT, 143 for SIGTERM); a time limit exits 0, since the image it writes is the
//! one asked for.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::time::Duration;

/// Set when the render should stop after the pass in flight.
pub static STOP: AtomicBool = AtomicBool::new(false);

/// The signal that set [`STOP`] (0: none, or the time limit).
static SIGNAL: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(signal: libc::c_int) {
    if STOP.swap(true, Ordering::SeqCst) && SIGNAL.load(Ordering::SeqCst) != 0 {
        // a second signal: stop now. `_exit` is async-signal-safe (POSIX), and skips the
        // destructors a handler must not run.
        // SAFETY: _exit takes no pointers and never returns.
        unsafe { libc::_exit(128 + signal) };
    }
    SIGNAL.store(signal, Ordering::SeqCst);
}

/// Installs the handler for SIGINT and SIGTERM.
pub fn install() {
    for signal in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: `on_signal` is an `extern "C" fn(c_int)` that only touches atomics and
        // calls `_exit`, which are async-signal-safe; `signal` is a valid signal number.
        unsafe {
            libc::signal(signal, on_signal as *const () as libc::sighandler_t);
        }
    }
}

/// Sets [`STOP`] after `limit`, from a thread of its own.
pub fn stop_after(limit: Duration) {
    std::thread::spawn(move || {
        std::thread::sleep(limit);
        STOP.store(true, Ordering::SeqCst);
    });
}

/// The exit status for a render that stopped early: 128 + the signal's number, or `None`
/// for a time limit (or no stop).
pub fn signal_status() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(128 + s),
    }
}
