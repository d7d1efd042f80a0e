//! `snell bench rays` (issue #3, item 5) on a mesh and rays small enough to check by hand:
//! the unit square z = 0 as two triangles, rays straight down onto it and beside it.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const SNELL: &str = env!("CARGO_BIN_EXE_snell");

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-bench-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The square [0, 1]^2 at z = 0 (faces 0 and 1), four rays from z = 2 going down: two onto
/// the square (at distance 2), two beside it. Returns (mesh, rays, hits) paths.
fn files(d: &std::path::Path) -> (PathBuf, PathBuf, PathBuf) {
    let mesh = d.join("square.ply");
    std::fs::write(
        &mesh,
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
         property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n\
         0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
    )
    .unwrap();
    let rays: [[f32; 6]; 4] = [
        [0.75, 0.25, 2.0, 0.0, 0.0, -1.0], // face 0 (below the diagonal y = x)
        [0.25, 0.75, 2.0, 0.0, 0.0, -1.0], // face 1
        [2.0, 2.0, 2.0, 0.0, 0.0, -1.0],   // beside
        [0.5, 0.5, 2.0, 0.0, 0.0, 1.0],    // away from it
    ];
    let path = d.join("four.rays");
    let mut f = std::fs::File::create(&path).unwrap();
    for r in rays {
        for x in r {
            f.write_all(&x.to_le_bytes()).unwrap();
        }
    }
    // reference hits: face 0 and face 1 at t = 2, then two misses
    let hits = d.join("four.hits");
    let mut h = std::fs::File::create(&hits).unwrap();
    for (id, t) in [(0u32, 2.0f32), (1, 2.0), (u32::MAX, 0.0), (u32::MAX, 0.0)] {
        h.write_all(&id.to_le_bytes()).unwrap();
        h.write_all(&t.to_le_bytes()).unwrap();
    }
    (mesh, path, hits)
}

/// `snell bench rays --mesh M --rays R [--hits H] EXTRA...`.
fn bench(mesh: &Path, rays: &Path, hits: Option<&Path>, extra: &[&str]) -> Command {
    let mut c = Command::new(SNELL);
    c.args(["bench", "rays", "--mesh"])
        .arg(mesh)
        .arg("--rays")
        .arg(rays);
    if let Some(h) = hits {
        c.arg("--hits").arg(h);
    }
    c.args(extra);
    c
}

fn field<'a>(line: &'a str, key: &str) -> &'a str {
    let at = line
        .find(&format!("\"{key}\":"))
        .unwrap_or_else(|| panic!("{key} in {line}"));
    let rest = &line[at + key.len() + 3..];
    rest[..rest.find([',', '}']).unwrap()].trim_matches('"')
}

#[test]
fn json_reports_both_queries_per_thread_count() {
    let d = dir("json");
    let (mesh, rays, hits) = files(&d);
    let extra = [
        "--threads",
        "1,2",
        "--passes",
        "1",
        "--builds",
        "1",
        "--json",
    ];
    let out = bench(&mesh, &rays, Some(&hits), &extra).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4, "{text}");
    let seen: Vec<(&str, &str)> = lines
        .iter()
        .map(|l| (field(l, "query"), field(l, "threads")))
        .collect();
    assert_eq!(
        seen,
        [
            ("closest", "1"),
            ("any", "1"),
            ("closest", "2"),
            ("any", "2")
        ]
    );
    for l in &lines {
        assert_eq!(field(l, "rays"), "four.rays");
        // two of the four rays hit, both as the reference says
        assert_eq!(field(l, "hit_fraction").parse::<f64>().unwrap(), 0.5);
        assert_eq!(field(l, "mismatches"), "0");
        assert!(field(l, "mrays_per_s").parse::<f64>().unwrap() > 0.0);
        assert!(field(l, "bvh_bytes_per_triangle").parse::<f64>().unwrap() > 0.0);
        // where /proc lets the peak be measured (Linux) it is a size (a mesh this small may
        // fit in pages the process already had: 0)
        let peak = field(l, "build_peak_bytes_per_triangle");
        if peak != "null" {
            assert!(peak.parse::<f64>().unwrap() >= 0.0, "{l}");
        }
    }
}

#[test]
fn a_wrong_reference_counts_as_mismatches() {
    let d = dir("wrong");
    let (mesh, rays, _) = files(&d);
    // the reference claims every ray hits face 1 at t = 2: ray 0 hits face 0 there (a tie
    // by distance, not a mismatch), rays 2 and 3 miss (two mismatches)
    let hits = d.join("wrong.hits");
    let mut h = std::fs::File::create(&hits).unwrap();
    for _ in 0..4 {
        h.write_all(&1u32.to_le_bytes()).unwrap();
        h.write_all(&2.0f32.to_le_bytes()).unwrap();
    }
    drop(h);
    let extra = ["--passes", "1", "--builds", "1", "--json"];
    let out = bench(&mesh, &rays, Some(&hits), &extra).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for l in text.lines() {
        assert_eq!(field(l, "mismatches"), "2", "{l}");
        // in f64 the reference's claimed hits do not exist, and ours (misses) are right
        assert_eq!(field(l, "mismatch_reference_wrong"), "2", "{l}");
        assert_eq!(field(l, "mismatch_unexplained"), "0", "{l}");
        assert_eq!(field(l, "mismatch_ties"), "0", "{l}");
    }
}

#[test]
fn a_closed_standard_output_ends_quietly() {
    let d = dir("pipe");
    let (mesh, rays, _) = files(&d);
    let extra = ["--threads", "1,2,1,2", "--passes", "1", "--builds", "1"];
    let mut child = bench(&mesh, &rays, None, &extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // close the reading end before anything is written, as `| head -0` would
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.status.success(), "{:?}: {err}", out.status);
}

/// `--packets` adds the same queries traced eight rays at a time, reported beside the file
/// order with the same answers.
#[test]
fn packets_are_reported_beside_the_file_order() {
    let d = dir("packets");
    let (mesh, rays, hits) = files(&d);
    let extra = ["--passes", "1", "--builds", "1", "--packets", "--json"];
    let out = bench(&mesh, &rays, Some(&hits), &extra).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let seen: Vec<(&str, &str)> = text
        .lines()
        .map(|l| (field(l, "order"), field(l, "query")))
        .collect();
    assert_eq!(
        seen,
        [
            ("file", "closest"),
            ("file", "any"),
            ("file+packets", "closest"),
            ("file+packets", "any")
        ]
    );
    for l in text.lines() {
        assert_eq!(field(l, "hit_fraction").parse::<f64>().unwrap(), 0.5);
        assert_eq!(field(l, "mismatches"), "0");
    }
}

/// `snell bench render` (issue #5, item 8) without Mitsuba, on the Cornell box at 4 spp: one
/// RENDER line naming the scene, the sample count and the sampler, with a samples-per-second
/// figure and the relative MSE against Mitsuba's reference: at 4 spp about 16 times the
/// 64-spp figure (0.0023), 0.053 here, and far below a black image's (r^2 / (r^2 + 0.01) per
/// pixel, about 0.5 for r = 0.1 and more for brighter ones).
#[test]
fn bench_render_reports_speed_and_error() {
    let cbox = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/scenes/mitsuba/cbox.xml");
    let out = Command::new(SNELL)
        .args(["bench", "render"])
        .arg(&cbox)
        .args(["--spp", "4", "--repeats", "1", "--threads", "2"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let line = stdout
        .lines()
        .find(|l| {
            l.starts_with(
                "RENDER snell cbox 256x256 4 spp sobol sampler path max_depth 8 threads 2:",
            )
        })
        .unwrap_or_else(|| panic!("no RENDER line in\n{stdout}"));
    let number_before = |unit: &str| -> f64 {
        let head = &line[..line
            .find(unit)
            .unwrap_or_else(|| panic!("no `{unit}` in {line}"))];
        head.rsplit(' ').nth(1).unwrap().parse().unwrap()
    };
    assert!(number_before("M samples/s") > 0.0, "{line}");
    let relmse: f64 = line.rsplit(' ').next().unwrap().parse().unwrap();
    assert!(relmse > 0.02 && relmse < 0.12, "{line}");
}
