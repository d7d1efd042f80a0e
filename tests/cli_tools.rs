//! `snell compare`, `--aov` and the overrides of `snell render` (issue #4, items 4-6).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SNELL: &str = env!("CARGO_BIN_EXE_snell");

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-tools-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn snell(args: &[&str]) -> Output {
    Command::new(SNELL).args(args).output().unwrap()
}

fn point_light() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/scenes/mitsuba/point_light.xml")
        .display()
        .to_string()
}

#[test]
fn compare_reports_and_fails_past_thresholds() {
    let d = dir("compare");
    let ours = d.join("ours.exr");
    let render = snell(&[
        "render",
        "--quiet",
        &point_light(),
        "-o",
        ours.to_str().unwrap(),
        "--integrator",
        "whitted",
        "--spp",
        "4",
        "--width",
        "64",
        "--height",
        "64",
    ]);
    assert_eq!(
        render.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&render.stderr)
    );
    // against itself: zero error, passes any threshold
    let same = snell(&[
        "compare",
        ours.to_str().unwrap(),
        ours.to_str().unwrap(),
        "--max-relmse",
        "0",
    ]);
    assert_eq!(same.status.code(), Some(0));
    let text = String::from_utf8_lossy(&same.stdout);
    assert!(text.contains("relative MSE        0.000000e0"), "{text}");
    // a different render (4 spp, other seed) against it: a positive error, over a tiny bound
    let other = d.join("other.exr");
    snell(&[
        "render",
        "--quiet",
        &point_light(),
        "-o",
        other.to_str().unwrap(),
        "--integrator",
        "whitted",
        "--spp",
        "4",
        "--width",
        "64",
        "--height",
        "64",
        "--seed",
        "9",
    ]);
    let diff = d.join("diff.png");
    let out = snell(&[
        "compare",
        other.to_str().unwrap(),
        ours.to_str().unwrap(),
        "--max-relmse",
        "1e-9",
        "--out",
        diff.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("FAIL: relative MSE"));
    assert!(diff.exists());
    // images of different sizes are bad input
    let small = d.join("small.exr");
    snell(&[
        "render",
        "--quiet",
        &point_light(),
        "-o",
        small.to_str().unwrap(),
        "--integrator",
        "whitted",
        "--spp",
        "1",
        "--width",
        "8",
        "--height",
        "8",
    ]);
    let out = snell(&["compare", small.to_str().unwrap(), ours.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn aov_distance_of_a_plane() {
    // camera 5 above a plane looking straight down: the centre pixel reads distance 5
    let d = dir("aov");
    let scene = d.join("s.toml");
    std::fs::write(
        &scene,
        "[camera]\neye = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 0, -1]\nfov = 30\n[image]\nwidth = 3\nheight = 3\n[[shapes]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 1, 0]\n",
    )
    .unwrap();
    let out_path = d.join("dist.exr");
    let out = snell(&[
        "render",
        scene.to_str().unwrap(),
        "--aov",
        "distance",
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = snell::film::read_exr(&out_path).unwrap();
    assert_eq!(img.get(1, 1), snell::Vec3::splat(5.0));
    let bad = snell(&[
        "render",
        scene.to_str().unwrap(),
        "--aov",
        "colour",
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("unknown AOV `colour`"));
}

#[test]
fn integrator_and_depth_overrides() {
    // point_light.xml asks for the path tracer; --integrator and --max-depth override it
    let d = dir("override");
    let out_path = d.join("x.exr");
    let out = snell(&[
        "render",
        &point_light(),
        "-o",
        out_path.to_str().unwrap(),
        "--integrator",
        "whitted",
        "--max-depth",
        "3",
        "--spp",
        "1",
        "--width",
        "16",
        "--height",
        "16",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("16x16 at 1 spp (whitted)"), "{stderr}");
    let bad = snell(&[
        "render",
        &point_light(),
        "-o",
        out_path.to_str().unwrap(),
        "--integrator",
        "bdpt",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr)
        .contains("unknown integrator `bdpt` (expected one of: whitted, path, direct, ptracer)"));
}
