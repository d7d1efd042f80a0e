//! The limits on what a scene may ask for, in one place: each is checked before anything of
//! that size is allocated, and an error that hits one names it (issue #19: hostile files made
//! Snell allocate until the machine ran out of memory, or overflow its stack).
//!
//! The numbers are far above what real scenes use (the largest public Mitsuba 3 scenes have
//! films of a few thousand pixels a side, a few levels of nesting, and meshes of a few
//! gigabytes), so none of them needs to be raised to render a real scene. The ones whose size
//! a user chooses on purpose (the image, the samples) say so in their message.

use std::io::Read;
use std::path::Path;

/// The largest scene file (TOML or Mitsuba XML, each included file too): 64 MiB of text (a
/// TOML parser holds a value of some 40 bytes for each number of an inline array, so a file
/// of numbers takes some 20 times its size in memory).
pub const MAX_SCENE_FILE_BYTES: u64 = 64 << 20;

/// The largest mesh file (OBJ, PLY, Mitsuba's serialized): 8 GiB (the largest public scanned
/// meshes are about 1 GiB).
pub const MAX_MESH_FILE_BYTES: u64 = 8 << 30;

/// The largest image side, in pixels (pbrt-v4 and Mitsuba have no limit; 65,536 is the
/// largest side a PNG viewer or an EXR tool commonly opens).
pub const MAX_IMAGE_SIDE: u32 = 65_536;

/// The most pixels an image may have: 2^28 (a 16k x 16k render). A render's exact sums take
/// some 250 bytes a pixel, 66 GiB at this size: [`check_memory`] (through `render::check`)
/// refuses, before rendering, a frame the machine cannot hold, which `--crop` or `--shard`
/// then render in pieces.
pub const MAX_IMAGE_PIXELS: u64 = 1 << 28;

/// The widest reconstruction filter, in pixels from the centre to the edge: 16, Lanczos' most
/// lobes (Mitsuba's filters are 0.5 to 2 wide by default). A sample splats into
/// (2 radius + 1)^2 pixels, and each tile keeps a border of `radius` pixels: a tent of radius
/// 1e9 asked for an impossible allocation, one of 3,000 for 7.8 GB for an 8 x 8 film.
pub const MAX_FILTER_RADIUS: f32 = 16.0;

/// The most worker threads (`--threads`): more than any machine has cores; asking the
/// operating system for 100,000 threads fails after seconds of trying.
pub const MAX_THREADS: usize = 1024;

/// The memory this process may still take, in bytes, if the system says: the kernel's
/// estimate of what can be allocated without swapping (`MemAvailable` of `/proc/meminfo`),
/// or less where a control group (a container, a Slurm job, a Kubernetes pod) sets a lower
/// limit (`memory.max` less `memory.current`, cgroup v2). None elsewhere: nothing is checked.
pub fn available_memory() -> Option<u64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kib: u64 = meminfo
        .lines()
        .find_map(|l| l.strip_prefix("MemAvailable:"))?
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    let mut available = kib.saturating_mul(1024);
    let read = |name: &str| -> Option<u64> {
        std::fs::read_to_string(Path::new("/sys/fs/cgroup").join(name))
            .ok()?
            .trim()
            .parse()
            .ok()
    };
    if let (Some(max), Some(current)) = (read("memory.max"), read("memory.current")) {
        available = available.min(max.saturating_sub(current));
    }
    Some(available)
}

/// Fails if `bytes` (what `what` needs) is more than [`available_memory`]: a clear error
/// before the allocation, where the allocation would abort the process or make the machine
/// swap. `remedy` says how to need less.
pub fn check_memory(bytes: u64, what: &str, remedy: &str) -> Result<(), String> {
    match available_memory() {
        Some(available) if bytes > available => Err(format!(
            "{what} needs about {} of memory, more than the {} this machine has available: {remedy}",
            gib(bytes),
            gib(available)
        )),
        _ => Ok(()),
    }
}

/// `bytes` in GiB, for messages.
pub fn gib(bytes: u64) -> String {
    format!("{:.1} GiB", bytes as f64 / (1u64 << 30) as f64)
}

/// Opens `path` for reading if it is a regular file (through links), refusing anything else
/// before opening it: a device such as `/dev/zero` has no end, and opening a named pipe
/// (FIFO) waits, without end, for a writer. Every reader of scene, mesh, image and part
/// files opens its file so (or calls [`check_regular`] before a library opens it).
pub fn open_regular(path: &Path) -> std::io::Result<std::fs::File> {
    check_regular(path)?;
    std::fs::File::open(path)
}

/// Fails unless `path` is a regular file (through links): see [`open_regular`].
pub fn check_regular(path: &Path) -> std::io::Result<()> {
    if std::fs::metadata(path)?.is_file() {
        Ok(())
    } else {
        Err(not_regular())
    }
}

fn not_regular() -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a regular file")
}

/// Reads the regular file `path` whole, refusing one larger than `max_bytes` (before reading
/// it) and anything that is not a regular file (a device such as `/dev/zero` has no end).
pub fn read_bounded(path: &Path, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    super::inputs::record(path);
    let file = open_regular(path)?;
    let len = regular_file_len(&file, max_bytes)?;
    let mut bytes = Vec::with_capacity(len as usize);
    // the file may grow while it is read: never read past the limit
    file.take(max_bytes + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_large(bytes.len() as u64, max_bytes));
    }
    Ok(bytes)
}

/// The length of `file`, which must be a regular file (a device such as `/dev/zero` has no
/// end) of at most `max_bytes`.
pub fn regular_file_len(file: &std::fs::File, max_bytes: u64) -> std::io::Result<u64> {
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(not_regular());
    }
    if meta.len() > max_bytes {
        return Err(too_large(meta.len(), max_bytes));
    }
    Ok(meta.len())
}

/// Why a text file could not be read.
#[derive(Debug)]
pub enum TextError {
    Io(std::io::Error),
    /// Not UTF-8: the text with invalid bytes replaced, and the byte offset of the first.
    InvalidUtf8 {
        text: String,
        at: usize,
    },
}

/// As [`read_bounded`], for a text file that must be UTF-8.
pub fn read_text_bounded(path: &Path, max_bytes: u64) -> Result<String, TextError> {
    let bytes = read_bounded(path, max_bytes).map_err(TextError::Io)?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        // the text up to `at` is the same in the lossy copy, so `at` stays a position in it
        let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
        TextError::InvalidUtf8 { text, at }
    })
}

fn too_large(len: u64, max: u64) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!("the file has {len} bytes, more than the {max} a file of this kind may have"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_are_not_read() {
        let e = read_bounded(Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
    }

    /// A render needing more than the machine has is refused, one needing little is not.
    #[test]
    fn memory_checks() {
        // Linux always says; elsewhere nothing is checked
        let said = available_memory();
        assert_eq!(said.is_some(), cfg!(target_os = "linux"));
        if let Some(available) = said {
            assert!(available > 0);
            let e =
                check_memory(available.saturating_mul(4).max(1 << 50), "it", "less").unwrap_err();
            assert!(
                e.starts_with("it needs about ") && e.ends_with(": less"),
                "{e}"
            );
            assert!(check_memory(1 << 20, "it", "less").is_ok());
        }
        assert_eq!(gib(3 << 29), "1.5 GiB");
    }

    /// A named pipe with no writer is refused at once: opening it would wait for ever.
    #[test]
    fn named_pipes_are_not_opened() {
        let dir = std::env::temp_dir().join(format!("snell_fifo_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("pipe.obj");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        // coreutils' mkfifo is on every Linux machine CI runs on: a skip would hide the case
        assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
        let e = read_bounded(&fifo, 1 << 20).unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
        assert!(open_regular(&fifo).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_file_over_the_limit_is_refused() {
        let dir = std::env::temp_dir().join(format!("snell_limits_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("big.txt");
        std::fs::write(&path, vec![b'a'; 100]).unwrap();
        assert_eq!(read_bounded(&path, 100).unwrap().len(), 100);
        let e = read_bounded(&path, 99).unwrap_err();
        assert!(e.to_string().contains("100 bytes, more than the 99"), "{e}");
        std::fs::write(&path, b"ab\n c\xff").unwrap();
        match read_text_bounded(&path, 100) {
            Err(TextError::InvalidUtf8 { at, .. }) => assert_eq!(at, 5),
            other => panic!("{other:?}"),
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
