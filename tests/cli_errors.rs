//! Bad input on the command line (issue #2, item 7): every class of bad scene file is an error
//! naming the file, line and column with a caret under the value, exit status 2, and no output.

use std::path::{Path, PathBuf};
use std::process::Command;

const SNELL: &str = env!("CARGO_BIN_EXE_snell");

/// A valid scene; each case below breaks one line of it.
const GOOD: &str = r#"[camera]
eye = [0, 1, 5]
look_at = [0, 0, 0]
up = [0, 1, 0]
fov = 40

[image]
width = 8
height = 6

[materials.red]
type = "diffuse"
reflectance = [0.8, 0.1, 0.1]

[materials.glass]
type = "dielectric"
ior = 1.5

[[shapes]]
type = "sphere"
center = [0, 0, 0]
radius = 1
material = "red"

[[shapes]]
type = "triangle"
vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
material = "glass"

[[lights]]
type = "point"
position = [0, 5, 5]
intensity = [10, 10, 10]
"#;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

struct Run {
    status: Option<i32>,
    stderr: String,
    dir: PathBuf,
}

fn render(name: &str, scene: &str, output: &str) -> Run {
    let dir = temp_dir(name);
    let scene_path = dir.join("scene.toml");
    std::fs::write(&scene_path, scene).unwrap();
    let out = Command::new(SNELL)
        .args(["render", "--quiet"])
        .arg(&scene_path)
        .arg("-o")
        .arg(dir.join(output))
        .output()
        .unwrap();
    Run {
        status: out.status.code(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
        dir,
    }
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Replaces `from` by `to` in the good scene, renders, and checks the error.
fn check(name: &str, from: &str, to: &str, line: usize, col: usize, message: &str) {
    assert!(
        GOOD.contains(from),
        "{name}: the good scene has no `{from}`"
    );
    let bad = GOOD.replacen(from, to, 1);
    let run = render(name, &bad, "out.png");
    assert_eq!(run.status, Some(2), "{name}: exit status\n{}", run.stderr);
    let location = format!("scene.toml:{line}:{col}: ");
    assert!(
        run.stderr.contains(&location),
        "{name}: expected `{location}` in\n{}",
        run.stderr
    );
    assert!(
        run.stderr.contains(message),
        "{name}: expected `{message}` in\n{}",
        run.stderr
    );
    // the caret line sits under the quoted line, at the column
    let lines: Vec<&str> = run.stderr.lines().collect();
    let caret = lines
        .iter()
        .find(|l| l.contains('^'))
        .expect("a caret line");
    let quoted = lines
        .iter()
        .find(|l| l.starts_with(&format!("{line} | ")))
        .expect("the quoted line");
    assert_eq!(
        caret.find('^').unwrap(),
        quoted.find(" | ").unwrap() + 3 + col - 1,
        "{name}: caret column\n{}",
        run.stderr
    );
    assert!(!run.stderr.contains("panicked"), "{name}: panicked");
    assert_eq!(
        files_in(&run.dir),
        vec!["scene.toml"],
        "{name}: an output file appeared"
    );
}

#[test]
fn good_scene_renders() {
    let run = render("good", GOOD, "out.png");
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert_eq!(files_in(&run.dir), vec!["out.png", "scene.toml"]);
}

#[test]
fn unknown_key() {
    check(
        "unknown-key",
        "radius = 1\n",
        "radius = 1\nradus = 2\n",
        23,
        1,
        "unsupported parameter `radus` of the shape type `sphere` (supported: center, radius,",
    );
}

#[test]
fn key_of_another_shape_type() {
    check(
        "foreign-key",
        "radius = 1\n",
        "radius = 1\nnormal = [0, 1, 0]\n",
        23,
        1,
        "unsupported parameter `normal` of the shape type `sphere`",
    );
}

#[test]
fn wrong_type() {
    check(
        "wrong-type",
        "radius = 1",
        "radius = \"big\"",
        22,
        10,
        "`radius` must be a number, not a string",
    );
}

#[test]
fn missing_field() {
    // a sphere's radius has a default (1, as in Mitsuba); a triangle's vertices have none
    check(
        "missing-field",
        "vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\n",
        "",
        26,
        8,
        "a triangle needs the parameter `vertices`",
    );
}

#[test]
fn missing_camera_field() {
    check(
        "missing-fov",
        "fov = 40\n",
        "",
        1,
        1,
        "a perspective camera needs `fov`",
    );
}

#[test]
fn negative_radius() {
    check(
        "negative-radius",
        "radius = 1",
        "radius = -0.5",
        22,
        10,
        "radius must be greater than 0, not -0.5",
    );
}

#[test]
fn zero_ior() {
    check(
        "zero-ior",
        "ior = 1.5",
        "ior = 0",
        17,
        7,
        "ior must be greater than 0, not 0",
    );
}

#[test]
fn non_finite_numbers() {
    check(
        "nan",
        "center = [0, 0, 0]",
        "center = [0, nan, 0]",
        21,
        10,
        "center must have 3 finite numbers",
    );
    check(
        "inf",
        "radius = 1",
        "radius = inf",
        22,
        10,
        "radius must be a finite number, not inf",
    );
}

#[test]
fn degenerate_triangle() {
    check(
        "degenerate",
        "vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]",
        "vertices = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]",
        27,
        12,
        "degenerate triangle",
    );
}

#[test]
fn unknown_material_name() {
    check(
        "unknown-material",
        "material = \"red\"",
        "material = \"rde\"",
        23,
        12,
        "unknown material `rde` (the file defines: glass, red)",
    );
}

#[test]
fn zero_up_vector() {
    check(
        "zero-up",
        "up = [0, 1, 0]",
        "up = [0, 0, 0]",
        4,
        6,
        "up must not be the zero vector",
    );
}

#[test]
fn unknown_sampler() {
    check(
        "unknown-sampler",
        "height = 6\n",
        "height = 6\nsampler = \"halton\"\n",
        10,
        11,
        "unknown sampler `halton` (expected one of stratified, independent, sobol)",
    );
}

#[test]
fn unknown_shape_type() {
    check(
        "unknown-shape",
        "type = \"sphere\"",
        "type = \"torus\"",
        20,
        8,
        "unknown shape type `torus`",
    );
}

#[test]
fn toml_syntax_error() {
    check(
        "syntax",
        "fov = 40",
        "fov = 40 40",
        5,
        10,
        "expected newline",
    );
}

#[test]
fn wrong_vector_length() {
    check(
        "short-vector",
        "center = [0, 0, 0]",
        "center = [0, 0]",
        21,
        10,
        "`center` must be three numbers [x, y, z], not 2",
    );
}

#[test]
fn missing_output_folder_fails_before_rendering() {
    let run = render("no-folder", GOOD, "no/such/folder/out.png");
    assert_eq!(run.status, Some(2));
    assert!(
        run.stderr.contains("cannot write the output file"),
        "{}",
        run.stderr
    );
    assert_eq!(files_in(&run.dir), vec!["scene.toml"]);
}

#[test]
fn unknown_output_format() {
    let run = render("bad-format", GOOD, "out.jpg");
    assert_eq!(run.status, Some(2));
    assert!(
        run.stderr
            .contains("expected a file name ending in .png or .exr"),
        "{}",
        run.stderr
    );
    assert_eq!(files_in(&run.dir), vec!["scene.toml"]);
}

#[test]
fn missing_scene_file() {
    let dir = temp_dir("missing-scene");
    let out = Command::new(SNELL)
        .args(["render", "--quiet"])
        .arg(dir.join("nope.toml"))
        .arg("-o")
        .arg(dir.join("out.png"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("nope.toml: cannot read the scene file"),
        "{stderr}"
    );
    assert!(files_in(&dir).is_empty());
}

#[test]
fn exr_output_and_overrides() {
    let dir = temp_dir("exr");
    let scene_path = dir.join("scene.toml");
    std::fs::write(&scene_path, GOOD).unwrap();
    let out = Command::new(SNELL)
        .args(["render"])
        .arg(&scene_path)
        .args(["-o"])
        .arg(dir.join("out.exr"))
        .args([
            "--width",
            "5",
            "--height",
            "4",
            "--spp",
            "2",
            "--threads",
            "1",
            "--seed",
            "3",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("5x4 at 2 spp"), "summary line: {stderr}");
    assert!(stderr.contains("rays/s"), "summary line: {stderr}");
    let meta = exr::meta::MetaData::read_from_file(dir.join("out.exr"), false).unwrap();
    assert_eq!(meta.headers[0].layer_size.width(), 5);
    assert_eq!(meta.headers[0].layer_size.height(), 4);
}
