//! The files a scene load reads, recorded where they are opened, so that a render farm part
//! can name its job by them (issue #20: a part's header holds a hash of the scene and of every
//! file it reads, and parts of different jobs do not merge).
//!
//! The record is the process's: the command line loads one scene and takes the list after
//! it ([`take`]). Recording costs a lock per file opened, nothing per ray.

use std::hash::Hasher;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

static READ: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Records that the scene being loaded reads `path` (once: a process that loads scenes
/// without taking the list, a fuzzer or a library's user, would otherwise grow it without
/// bound: some 100 bytes an input, a gigabyte over a fuzzer's ten million).
pub fn record(path: &Path) {
    if let Ok(mut read) = READ.lock() {
        if !read.iter().any(|p| p == path) {
            read.push(path.to_owned());
        }
    }
}

/// The files recorded since the last call, each once, in the order first read.
pub fn take() -> Vec<PathBuf> {
    let mut read = READ
        .lock()
        .map(|mut r| std::mem::take(&mut *r))
        .unwrap_or_default();
    let mut seen = std::collections::HashSet::new();
    read.retain(|p| seen.insert(p.clone()));
    read
}

/// A 64-bit FNV-1a hash of the contents of `files` (which must still be readable), as 16
/// hex digits: the hashes of the files' contents, sorted, hashed again. It does not depend
/// on where the files are (a farm's machines mount them at different paths) nor on the order
/// they were read in.
pub fn hash_files(files: &[PathBuf]) -> Result<String, String> {
    let mut hashes = Vec::with_capacity(files.len());
    for path in files {
        let mut file = crate::params::limits::open_regular(path).map_err(|e| {
            format!(
                "{}: cannot read it to identify the job: {e}",
                path.display()
            )
        })?;
        let mut h = fnv::FnvHasher::default();
        let mut buffer = vec![0u8; 1 << 16];
        loop {
            use std::io::Read;
            let n = file.read(&mut buffer).map_err(|e| {
                format!(
                    "{}: cannot read it to identify the job: {e}",
                    path.display()
                )
            })?;
            if n == 0 {
                break;
            }
            h.write(&buffer[..n]);
        }
        hashes.push(h.finish());
    }
    hashes.sort_unstable();
    let mut h = fnv::FnvHasher::default();
    for v in hashes {
        h.write_u64(v);
    }
    Ok(format!("{:016x}", h.finish()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file read again and again is recorded once (the list stays bounded without `take`).
    #[test]
    fn a_file_is_recorded_once() {
        let path = Path::new("/nowhere/snell-recorded-once");
        for _ in 0..1000 {
            record(path);
        }
        let count = READ.lock().unwrap().iter().filter(|p| *p == path).count();
        assert_eq!(count, 1);
    }

    /// The hash follows the contents, not the names or the order.
    #[test]
    fn hash_of_contents() {
        let d = std::env::temp_dir().join(format!("snell-inputs-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let (a, b, c) = (d.join("a"), d.join("b"), d.join("c"));
        std::fs::write(&a, b"one").unwrap();
        std::fs::write(&b, b"two").unwrap();
        std::fs::write(&c, b"one").unwrap();
        let ab = hash_files(&[a.clone(), b.clone()]).unwrap();
        assert_eq!(ab, hash_files(&[b.clone(), a.clone()]).unwrap());
        assert_eq!(ab, hash_files(&[c.clone(), b.clone()]).unwrap());
        assert_ne!(ab, hash_files(&[a.clone(), a.clone()]).unwrap());
        assert_eq!(ab.len(), 16);
        assert!(hash_files(&[d.join("missing")]).is_err());
        let _ = std::fs::remove_dir_all(&d);
    }
}
