//! Ctrl-C (SIGINT) and SIGTERM during a render (issue #19): the temporary output file is
//! removed and the process exits with the shell's status for the signal, 128 + its number
//! (130, 143), so an interrupted render leaves neither a half-written image nor a temporary
//! file, and a file already at the output path is untouched.
//!
//! Not yet: writing the passes completed so far (the render has no passes to stop between).
//!
//! The handler calls only `unlink` and `_exit`, which POSIX lists as async-signal-safe, on a
//! path stored before the handler is installed.

use std::ffi::CString;
use std::path::Path;
use std::sync::OnceLock;

/// The temporary file to remove on a signal.
static TEMPORARY: OnceLock<CString> = OnceLock::new();

extern "C" fn on_signal(signal: libc::c_int) {
    if let Some(path) = TEMPORARY.get() {
        // SAFETY: `path` is a NUL-terminated string that lives as long as the program;
        // unlink is async-signal-safe and its failure (no file yet) is harmless.
        unsafe { libc::unlink(path.as_ptr()) };
    }
    // SAFETY: _exit is async-signal-safe, takes no pointers and does not return.
    unsafe { libc::_exit(128 + signal) };
}

/// From now on, SIGINT and SIGTERM remove `temporary` and end the process.
pub fn remove_on_signal(temporary: &Path) {
    use std::os::unix::ffi::OsStrExt;
    let Ok(path) = CString::new(temporary.as_os_str().as_bytes()) else {
        return;
    };
    if TEMPORARY.set(path).is_err() {
        return;
    }
    for signal in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: `on_signal` is an `extern "C" fn(c_int)` that calls only async-signal-safe
        // functions on data set before this call; `signal` is a valid signal number.
        unsafe {
            libc::signal(signal, on_signal as *const () as libc::sighandler_t);
        }
    }
}
