//! The corpus of malformed inputs (issue #19, item 4): every scene file under `tests/corpus/`
//! whose first line is an expectation is rendered by `snell render`, and must be refused
//! cleanly: exit status 2, a message that names the file, line and column the first line says
//! (the scene's own, or the mesh, included scene or texture file's) with that line quoted and
//! a part of the message, no panic, no output written (a new output path stays absent, a file
//! already at the output path is untouched, no temporary file is left), all within a deadline
//! (a hang is killed and is a failure).
//!
//! An expectation is the scene's first line:
//!
//! ```text
//! # expect: FILE:LINE:COL: MESSAGE          (TOML)
//! <!-- expect: FILE:LINE:COL: MESSAGE -->   (XML)
//! ```
//!
//! with FILE relative to the scene's folder. `tests/corpus/make_corpus.py` wrote the cases (it
//! computes each line and column from a marker at the place of the error).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const SNELL: &str = env!("CARGO_BIN_EXE_snell");

/// The folders of cases, under `tests/corpus/`.
const FOLDERS: [&str; 5] = ["toml", "xml", "obj", "ply", "image"];

/// How long one refusal may take: each case is refused while it is read, in milliseconds;
/// this only separates a hang from a slow, shared machine.
const DEADLINE: Duration = Duration::from_secs(20);

#[derive(Debug)]
struct Case {
    /// The scene file, relative to the crate's root.
    scene: PathBuf,
    /// `FILE:LINE:COL` with FILE as Snell names it (relative to the crate's root).
    at: String,
    line: usize,
    message: String,
}

fn corpus_root() -> PathBuf {
    Path::new("tests").join("corpus")
}

/// The expectation on the first line of `text`, if it has one.
fn expectation(text: &[u8]) -> Option<(String, usize, usize, String)> {
    let first = text.split(|&b| b == b'\n').next()?;
    let first = std::str::from_utf8(first).ok()?;
    let rest = first
        .strip_prefix("# expect: ")
        .or_else(|| first.strip_prefix("<!-- expect: ")?.strip_suffix(" -->"))?;
    let mut parts = rest.splitn(4, ':');
    let file = parts.next()?.to_owned();
    let line = parts.next()?.parse().ok()?;
    let column = parts.next()?.parse().ok()?;
    let message = parts.next()?.trim().to_owned();
    Some((file, line, column, message))
}

fn cases() -> Vec<Case> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cases = Vec::new();
    for folder in FOLDERS {
        let dir = corpus_root().join(folder);
        let mut names: Vec<PathBuf> = std::fs::read_dir(root.join(&dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("toml" | "xml")))
            .collect();
        names.sort();
        for path in names {
            let text = std::fs::read(&path).unwrap();
            let Some((file, line, column, message)) = expectation(&text) else {
                // an included scene, named by a case
                continue;
            };
            assert!(
                !message.is_empty(),
                "{}: the expectation has no message",
                path.display()
            );
            cases.push(Case {
                scene: dir.join(path.file_name().unwrap()),
                at: format!("{}:{line}:{column}", dir.join(file).display()),
                line,
                message,
            });
        }
    }
    cases
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Every file under `dir`, with its size, for seeing that nothing was written there.
fn tree(dir: &Path) -> Vec<(PathBuf, u64)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let meta = e.metadata().unwrap();
        if meta.is_dir() {
            out.extend(tree(&e.path()));
        } else {
            out.push((e.path(), meta.len()));
        }
    }
    out.sort();
    out
}

/// Runs `snell render --quiet scene -o output`, from the crate's root, killing it at the
/// deadline; the exit status (None if killed or signalled) and what it wrote to stderr.
fn render(scene: &Path, output: &Path) -> (Option<i32>, String, bool) {
    let mut child = Command::new(SNELL)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["render", "--quiet"])
        .arg(scene)
        .arg("-o")
        .arg(output)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = stderr.read_to_end(&mut s);
        String::from_utf8_lossy(&s).into_owned()
    });
    let start = Instant::now();
    let (status, hung) = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break (status.code(), false);
        }
        if start.elapsed() > DEADLINE {
            let _ = child.kill();
            let _ = child.wait();
            break (None, true);
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    (status, reader.join().unwrap(), hung)
}

/// What is wrong with how `case` was refused, if anything.
fn check(case: &Case, work: &Path) -> Result<(), String> {
    let dir = work.join(case.scene.to_string_lossy().replace('/', "_"));
    std::fs::create_dir_all(&dir).unwrap();
    let old = dir.join("old.png");
    std::fs::write(&old, b"old").unwrap();
    let fresh = dir.join("new.exr");
    let mut problems = Vec::new();
    for output in [&old, &fresh] {
        let (status, stderr, hung) = render(&case.scene, output);
        if hung {
            problems.push(format!("did not finish within {DEADLINE:?}"));
            break;
        }
        if status != Some(2) {
            problems.push(format!("exit status {status:?}, not 2"));
        }
        if !stderr.contains(&format!("{}: ", case.at)) {
            problems.push(format!("does not name {}", case.at));
        }
        if !stderr.contains(&case.message) {
            problems.push(format!("does not say `{}`", case.message));
        }
        if !stderr.contains(&format!("\n{} | ", case.line)) {
            problems.push(format!("does not quote line {}", case.line));
        }
        if stderr.contains("panicked") || stderr.contains("RUST_BACKTRACE") {
            problems.push("panicked".to_owned());
        }
        if !problems.is_empty() {
            problems.push(format!("stderr:\n{stderr}"));
            break;
        }
    }
    if std::fs::read(&old).unwrap() != b"old" {
        problems.push("the file at the output path was changed".to_owned());
    }
    if fresh.exists() {
        problems.push("an output was written".to_owned());
    }
    let left = listing(&dir);
    if left != ["old.png"] {
        problems.push(format!("files left in the output folder: {left:?}"));
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!("{}: {}", case.scene.display(), problems.join("; ")))
    }
}

/// Every case of the corpus is refused cleanly, at its place.
#[test]
fn every_malformed_input_is_refused_at_its_place() {
    let cases = cases();
    assert!(cases.len() >= 150, "only {} cases", cases.len());
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(corpus_root());
    let before = tree(&root);
    let work = std::env::temp_dir().join(format!("snell-corpus-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).unwrap();
    // a few processes at a time: each case is a process that is refused in milliseconds
    let workers = 4;
    let failures: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                let (cases, work) = (&cases, &work);
                s.spawn(move || {
                    cases
                        .iter()
                        .skip(w)
                        .step_by(workers)
                        .filter_map(|c| check(c, work).err())
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert_eq!(tree(&root), before, "files under tests/corpus changed");
    std::fs::remove_dir_all(&work).unwrap();
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n\n")
    );
}

/// The expectations are read as written (a malformed expectation would drop its case).
#[test]
fn expectations_are_parsed() {
    assert_eq!(
        expectation(b"# expect: a.toml:3:7: must be 3 numbers\nrest"),
        Some(("a.toml".into(), 3, 7, "must be 3 numbers".into()))
    );
    assert_eq!(
        expectation(b"<!-- expect: m.obj:12:1: index: 5 -->\n<scene/>"),
        Some(("m.obj".into(), 12, 1, "index: 5".into()))
    );
    assert_eq!(expectation(b"<scene version=\"3.0.0\">"), None);
    // every scene file of the corpus either has an expectation or is included by one
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(corpus_root());
    for folder in FOLDERS {
        for name in listing(&root.join(folder)) {
            let is_scene = name.ends_with(".toml") || name.ends_with(".xml");
            if is_scene && !name.ends_with(".inc.xml") {
                let text = std::fs::read(root.join(folder).join(&name)).unwrap();
                assert!(
                    expectation(&text).is_some(),
                    "{folder}/{name}: no expectation on its first line"
                );
            }
        }
    }
}
