//! Ctrl-C (SIGINT) and SIGTERM during a render (issue #19).
//!
//! The first signal asks the render to stop: the pass in flight finishes, the image of the
//! passes done so far is written (an unbiased image at fewer samples per pixel), and the
//! process exits with the shell's status for the signal, 128 + its number (130, 143). A
//! second signal stops at once: the temporary files are removed and the process exits with
//! that status, leaving neither a half-written image nor a temporary file, and a file already
//! at the output path untouched.
//!
//! The handler only stores into an atomic, or calls `unlink` and `_exit`, which POSIX lists as
//! async-signal-safe, on paths stored before the handler is installed.

use std::ffi::CString;
use std::path::Path;
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::OnceLock;

/// The temporary files to remove on a second signal.
static TEMPORARY: OnceLock<Vec<CString>> = OnceLock::new();

/// The first signal received, 0 before any.
static STOP: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(signal: libc::c_int) {
    if STOP
        .compare_exchange(0, signal, Ordering::SeqCst, Ordering::SeqCst)
        .is_ok()
    {
        return;
    }
    if let Some(paths) = TEMPORARY.get() {
        for path in paths {
            // SAFETY: `path` is a NUL-terminated string that lives as long as the program;
            // unlink is async-signal-safe and its failure (no file yet) is harmless.
            unsafe { libc::unlink(path.as_ptr()) };
        }
    }
    // SAFETY: _exit is async-signal-safe, takes no pointers and does not return.
    unsafe { libc::_exit(128 + signal) };
}

/// From now on, a first SIGINT or SIGTERM asks to stop ([`requested`]), and a second ends the
/// process at once (removing the files given to [`remove_on_second_signal`] by then).
/// Installed before anything is loaded or reserved: a signal that came between the
/// temporary file's creation and the handler killed the process and left the file behind.
pub fn install() {
    for signal in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: `on_signal` is an `extern "C" fn(c_int)` that calls only async-signal-safe
        // functions on data set before it reads them; `signal` is a valid signal number.
        unsafe {
            libc::signal(signal, on_signal as *const () as libc::sighandler_t);
        }
    }
}

/// The temporary files a second signal removes (set once, right after they are created).
pub fn remove_on_second_signal(temporaries: &[&Path]) {
    use std::os::unix::ffi::OsStrExt;
    let paths = temporaries
        .iter()
        .filter_map(|p| CString::new(p.as_os_str().as_bytes()).ok())
        .collect();
    let _ = TEMPORARY.set(paths);
}

/// The signal that asked the render to stop, if one did.
pub fn requested() -> Option<i32> {
    match STOP.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}
