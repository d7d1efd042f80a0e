//! Hostile input (issue #19): each class of input that crashed Snell, hung it or made it
//! allocate without bound is now a clear error (exit 2, no output, an existing file at the
//! output path untouched) or, where the input is valid, a render that finishes. Each case is
//! the one the issue found and a neighbour of it.

use std::path::{Path, PathBuf};
use std::process::Command;

const SNELL: &str = env!("CARGO_BIN_EXE_snell");

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

struct Run {
    status: Option<i32>,
    stderr: String,
}

/// Renders `dir/scene` to `dir/out.png` with `extra` arguments; a file is at the output path
/// beforehand, so that a failed render can be seen to leave it alone.
fn render_in(dir: &Path, scene: &str, extra: &[&str]) -> Run {
    std::fs::write(dir.join("out.png"), b"old").unwrap();
    let out = Command::new(SNELL)
        .args(["render", "--quiet"])
        .arg(dir.join(scene))
        .arg("-o")
        .arg(dir.join("out.png"))
        .args(extra)
        .output()
        .unwrap();
    Run {
        status: out.status.code(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// `scene` (bytes) as the file `name` in a fresh folder, rendered with `extra`.
fn render_bytes(case: &str, name: &str, scene: &[u8], extra: &[&str]) -> (Run, PathBuf) {
    let dir = temp_dir(case);
    std::fs::write(dir.join(name), scene).unwrap();
    (render_in(&dir, name, extra), dir)
}

/// An error: exit 2, `expect` in the message (and `at`, the file:line:col it names, if
/// given), the old file at the output path untouched, no temporary file left.
fn assert_refused(run: &Run, dir: &Path, at: Option<&str>, expect: &str) {
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains(expect), "{}", run.stderr);
    if let Some(at) = at {
        assert!(run.stderr.contains(at), "expected {at} in {}", run.stderr);
    }
    assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
    assert_eq!(std::fs::read(dir.join("out.png")).unwrap(), b"old");
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.') || n.contains("tmp"))
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

const SPHERE: &str = r#"<shape type="sphere"><bsdf type="diffuse"/></shape>"#;

fn xml(body: &str) -> String {
    format!("<scene version=\"3.0.0\">\n{body}\n</scene>\n")
}

fn film(width: &str, height: &str) -> String {
    format!(
        r#"<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="{width}"/><integer name="height" value="{height}"/></film></sensor>"#
    )
}

/// 18 bytes whose syntax error lies at a two-byte character: the caret used to land inside
/// it and panic. Also a character of four bytes and one at the very end.
#[test]
fn syntax_error_at_a_multibyte_character() {
    for (case, text) in [
        ("e-acute", "<scen v=\"\"><e e=\u{e9}"),
        ("emoji", "<scene version=\"3.0.0\"><a b=\u{1f600}/></scene>"),
        ("end", "<scene version=\"3.0.0\">\u{20ac}"),
    ] {
        let (run, dir) = render_bytes(case, "s.xml", text.as_bytes(), &[]);
        assert_refused(&run, &dir, Some("s.xml:1:"), "malformed XML");
    }
}

/// Elements nested 10,000 deep overflowed the stack; 128 is the limit, 100 still loads.
#[test]
fn deep_nesting() {
    let nest = |n: usize| {
        xml(&format!(
            "<shape type=\"sphere\">{}{}</shape>",
            "<bsdf type=\"twosided\">".repeat(n),
            "</bsdf>".repeat(n)
        ))
    };
    let (run, dir) = render_bytes("deep", "s.xml", nest(10_000).as_bytes(), &[]);
    assert_refused(&run, &dir, Some("s.xml:2:"), "nested more than 128 deep");
    // a long line is quoted around the caret, not whole
    assert!(
        run.stderr.len() < 2000,
        "{} bytes of message",
        run.stderr.len()
    );
    // 100 levels are read (and refused further on, for a twosided with no BSDF inside)
    let (run, _) = render_bytes("deep100", "s.xml", nest(100).as_bytes(), &[]);
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(!run.stderr.contains("nested more than"), "{}", run.stderr);
}

/// Nesting that overflowed the stack inside the XML parser itself (roxmltree recurses once an
/// element: 100,000 levels of `<shape>`, a million of an unknown tag) is refused before it
/// is parsed, at the element past the limit.
#[test]
fn nesting_deeper_than_the_parser_can_go() {
    for (case, open, n) in [
        ("shapes", "<shape type=\"sphere\">", 100_000),
        ("unknown", "<a>", 1_000_000),
    ] {
        let text = format!("<scene version=\"3.0.0\">\n{}", open.repeat(n));
        let (run, dir) = render_bytes(case, "s.xml", text.as_bytes(), &[]);
        // the scene is 1 deep: the 128th element of line 2 is the 129th level
        let col = 127 * open.chars().count() + 1;
        assert_refused(
            &run,
            &dir,
            Some(&format!("s.xml:2:{col}:")),
            "nested more than 128 deep",
        );
    }
}

/// `<ref>`s that make a cycle (an object containing itself, directly or through others,
/// used or not) overflowed the stack while the scene was built; a chain of refs deeper than
/// the nesting limit too. Both are refused at the `<ref>` that closes them.
#[test]
fn ref_cycles_and_chains() {
    let cases = [
        (
            "self",
            r#"<bsdf type="twosided" id="a"><ref id="a"/></bsdf>"#.to_owned(),
            "s.xml:3:",
            "a -> a",
        ),
        (
            "three",
            r#"<bsdf type="twosided" id="a"><ref id="b"/></bsdf>
<bsdf type="twosided" id="b"><ref id="c"/></bsdf>
<bsdf type="twosided" id="c"><ref id="a"/></bsdf>"#
                .to_owned(),
            "s.xml:5:",
            "a -> b -> c -> a",
        ),
        (
            "chain",
            (0..300)
                .map(|i| {
                    format!(
                        "<bsdf type=\"twosided\" id=\"b{i}\"><ref id=\"b{}\"/></bsdf>\n",
                        i + 1
                    )
                })
                .collect::<String>()
                + "<bsdf type=\"diffuse\" id=\"b300\"/>",
            // counted from the innermost object (b300, 1 level): b172 .. b300 are 129
            // levels, and the ref that names b172 (in b171, line 3 + 171) is refused
            "s.xml:174:",
            "objects nested more than 128 deep through <ref>s",
        ),
    ];
    for (case, body, at, expect) in cases {
        let text = xml(&format!("{}\n{body}\n{SPHERE}", film("8", "6")));
        let (run, dir) = render_bytes(case, "s.xml", text.as_bytes(), &[]);
        assert_refused(&run, &dir, Some(at), expect);
    }
    // a shared object, referred to from many places, is no cycle
    let shared = xml(&format!(
        "{}\n<bsdf type=\"diffuse\" id=\"m\"/>\n<bsdf type=\"twosided\" id=\"t\"><ref id=\"m\"/></bsdf>\n{}",
        film("8", "6"),
        "<shape type=\"sphere\"><ref id=\"t\"/></shape>\n".repeat(3)
    ));
    let (run, dir) = render_bytes("shared", "s.xml", shared.as_bytes(), &[]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert_ne!(std::fs::read(dir.join("out.png")).unwrap(), b"old");
}

/// Reconstruction filters wider than 16 pixels are refused before the film is allocated (a
/// tent of radius 1e9 asked for an impossible allocation and panicked, one of 3,000 took
/// 7.8 GB for 64 pixels, a Gaussian of stddev 1e6 aborted); 16 still renders.
#[test]
fn filters_wider_than_the_limit() {
    for (case, filter, expect) in [
        (
            "tent",
            r#"<rfilter type="tent"><float name="radius" value="1e9"/></rfilter>"#,
            "radius must be at most 16",
        ),
        (
            "tent17",
            r#"<rfilter type="tent"><float name="radius" value="16.5"/></rfilter>"#,
            "radius must be at most 16",
        ),
        (
            "gaussian",
            r#"<rfilter type="gaussian"><float name="stddev" value="1e6"/></rfilter>"#,
            "stddev must be at most 4",
        ),
    ] {
        let text = xml(&format!(
            r#"<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>{filter}</film></sensor>
{SPHERE}"#
        ));
        let (run, dir) = render_bytes(case, "s.xml", text.as_bytes(), &[]);
        assert_refused(&run, &dir, Some("s.xml:2:"), expect);
    }
    let widest = xml(&format!(
        r#"<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="tent"><float name="radius" value="16"/></rfilter></film></sensor>
{SPHERE}"#
    ));
    let (run, _) = render_bytes("tent16", "s.xml", widest.as_bytes(), &[]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
}

/// A named pipe (FIFO) as the scene, an included file, a mesh or a texture: opening one
/// waits for a writer, without end; each is refused at once as not a regular file.
#[test]
fn named_pipes_are_refused() {
    let dir = temp_dir("fifos");
    let fifo = |name: &str| {
        let status = Command::new("mkfifo").arg(dir.join(name)).status();
        status.is_ok_and(|s| s.success())
    };
    // coreutils' mkfifo is on every Linux machine CI runs on: a skip would hide the case
    assert!(fifo("scene.xml"), "mkfifo failed");
    for name in ["inc.xml", "mesh.obj", "mesh.ply", "tex.png"] {
        assert!(fifo(name));
    }
    let cases = [
        ("scene.xml", None),
        ("include.xml", Some("<include filename=\"inc.xml\"/>")),
        ("obj.xml", Some("<shape type=\"obj\"><string name=\"filename\" value=\"mesh.obj\"/></shape>")),
        ("ply.xml", Some("<shape type=\"ply\"><string name=\"filename\" value=\"mesh.ply\"/></shape>")),
        (
            "texture.xml",
            Some("<shape type=\"sphere\"><bsdf type=\"diffuse\"><texture type=\"bitmap\" name=\"reflectance\"><string name=\"filename\" value=\"tex.png\"/></texture></bsdf></shape>"),
        ),
    ];
    for (scene, body) in cases {
        if let Some(body) = body {
            std::fs::write(dir.join(scene), xml(&format!("{}\n{body}", film("8", "6")))).unwrap();
        }
        let started = std::time::Instant::now();
        let run = render_in(&dir, scene, &[]);
        assert!(started.elapsed().as_secs() < 20, "{scene} waited");
        assert_eq!(run.status, Some(2), "{scene}: {}", run.stderr);
        assert!(
            run.stderr.contains("not a regular file"),
            "{scene}: {}",
            run.stderr
        );
        assert_eq!(std::fs::read(dir.join("out.png")).unwrap(), b"old");
    }
}

/// A tree of includes, each file including the next level ten times, would expand to
/// millions of shapes: the number of files read is limited.
#[test]
fn include_trees_are_limited() {
    let dir = temp_dir("includes");
    let levels = 6;
    for level in 0..levels {
        let body = if level + 1 == levels {
            SPHERE.to_owned()
        } else {
            format!("<include filename=\"l{}.xml\"/>\n", level + 1).repeat(10)
        };
        std::fs::write(dir.join(format!("l{level}.xml")), xml(&body)).unwrap();
    }
    let run = render_in(&dir, "l0.xml", &[]);
    assert_refused(&run, &dir, None, "more than 4096 files included");
}

/// Integers beyond what a setting can hold are errors in the XML as in TOML, not cut to 32
/// bits (2^32 samples rendered 0, a film 4294967328 wide rendered 32 wide).
#[test]
fn integers_out_of_range() {
    let sampler = |spp: &str| {
        xml(&format!(
            r#"<sensor type="perspective"><sampler type="independent"><integer name="sample_count" value="{spp}"/></sampler><film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film></sensor>{SPHERE}"#
        ))
    };
    for (case, scene, message) in [
        (
            "spp2_32",
            sampler("4294967296"),
            "sample_count must lie between 1 and",
        ),
        ("spp0", sampler("0"), "sample_count must lie between 1 and"),
        (
            "wide",
            xml(&format!("{}{SPHERE}", film("4294967328", "8"))),
            "width must lie between",
        ),
        (
            "depth",
            xml(&format!(
                r#"<integrator type="path"><integer name="max_depth" value="4294967297"/></integrator>{SPHERE}"#
            )),
            "max_depth must lie between -1 and",
        ),
        (
            "seed",
            xml(&format!(
                r#"<sensor type="perspective"><sampler type="independent"><integer name="seed" value="-1"/></sampler></sensor>{SPHERE}"#
            )),
            "seed must lie between 0 and",
        ),
    ] {
        let (run, dir) = render_bytes(case, "s.xml", scene.as_bytes(), &[]);
        assert_refused(&run, &dir, Some("s.xml:2:"), message);
    }
}

/// Images too large to allocate are refused before anything is allocated, from the scene
/// (both formats) and from the command line.
#[test]
fn images_too_large() {
    let huge = xml(&format!("{}{SPHERE}", film("100000", "100000")));
    let (run, dir) = render_bytes("xml_huge", "s.xml", huge.as_bytes(), &[]);
    assert_refused(
        &run,
        &dir,
        Some("s.xml:2:"),
        "must lie between 1 and 65536 pixels",
    );
    let big = xml(&format!("{}{SPHERE}", film("60000", "60000")));
    let (run, dir) = render_bytes("xml_big", "s.xml", big.as_bytes(), &[]);
    assert_refused(
        &run,
        &dir,
        Some("s.xml:2:"),
        "render it in pieces with a crop window",
    );
    let toml = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n[image]\nwidth = 8\nheight = 1000000000\n";
    let (run, dir) = render_bytes("toml_huge", "s.toml", toml.as_bytes(), &[]);
    assert_refused(
        &run,
        &dir,
        Some("s.toml:7:10"),
        "height must lie between 1 and 65536",
    );
    let small = xml(&format!("{}{SPHERE}", film("8", "8")));
    let (run, dir) = render_bytes("cli_huge", "s.xml", small.as_bytes(), &["--width", "65537"]);
    assert_refused(&run, &dir, None, "width must lie between 1 and 65536");
}

/// `--threads 100000` failed after 15 s of trying to make the threads.
#[test]
fn too_many_threads() {
    let small = xml(&format!("{}{SPHERE}", film("8", "8")));
    let (run, dir) = render_bytes(
        "threads",
        "s.xml",
        small.as_bytes(),
        &["--threads", "100000"],
    );
    assert_eq!(run.status, Some(2), "{}", run.stderr);
    assert!(run.stderr.contains("not in 1..=1024"), "{}", run.stderr);
    assert_eq!(std::fs::read(dir.join("out.png")).unwrap(), b"old");
}

/// A scene file that is not UTF-8 is an error at its first invalid byte.
#[test]
fn invalid_utf8() {
    let (run, dir) = render_bytes("utf8_toml", "s.toml", b"[camera]\neye = \xff\n", &[]);
    assert_refused(&run, &dir, Some("s.toml:2:7"), "invalid UTF-8");
    let (run, dir) = render_bytes(
        "utf8_xml",
        "s.xml",
        b"<scene version=\"3.0.0\">\n  \xc3(\n</scene>",
        &[],
    );
    assert_refused(&run, &dir, Some("s.xml:2:3"), "invalid UTF-8");
}

fn mesh_scene(kind: &str, file: &str) -> String {
    xml(&format!(
        r#"<shape type="{kind}"><string name="filename" value="{file}"/></shape>"#
    ))
}

/// Meshes that are devices (`/dev/zero`, `/dev/urandom`, through a link with the mesh's
/// extension) were read until memory ran out.
#[test]
fn mesh_files_that_never_end() {
    for (kind, device) in [
        ("ply", "/dev/zero"),
        ("obj", "/dev/urandom"),
        ("serialized", "/dev/zero"),
    ] {
        let dir = temp_dir(&format!("dev_{kind}"));
        let link = format!("device.{kind}");
        std::os::unix::fs::symlink(device, dir.join(&link)).unwrap();
        std::fs::write(dir.join("s.xml"), mesh_scene(kind, &link)).unwrap();
        let run = render_in(&dir, "s.xml", &[]);
        assert_refused(&run, &dir, Some("s.xml:2:"), "not a regular file");
    }
}

/// A PLY header that declares more elements than the file can hold is refused before they
/// are allocated; a header without `end_header` is refused after 1 MiB, not read forever.
#[test]
fn ply_headers_that_lie() {
    let dir = temp_dir("ply_lies");
    let header = |count: &str, format: &str| {
        format!("ply\nformat {format} 1.0\nelement vertex {count}\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n")
    };
    let mut binary = header("4000000000", "binary_little_endian").into_bytes();
    binary.extend_from_slice(&[0u8; 64]);
    std::fs::write(dir.join("huge_bin.ply"), binary).unwrap();
    std::fs::write(
        dir.join("huge_ascii.ply"),
        header("18446744073709551615", "ascii") + "0 0 0\n3 0 0 0\n",
    )
    .unwrap();
    let mut endless = b"ply\nformat ascii 1.0\ncomment ".to_vec();
    endless.extend(std::iter::repeat_n(b'x', 3 << 20));
    std::fs::write(dir.join("endless.ply"), endless).unwrap();
    for (file, message) in [
        ("huge_bin.ply", "declares 4000000000 vertex elements"),
        ("huge_ascii.ply", "vertex"),
        ("endless.ply", "no `end_header` in the first 1048576 bytes"),
    ] {
        std::fs::write(dir.join("s.xml"), mesh_scene("ply", file)).unwrap();
        let run = render_in(&dir, "s.xml", &[]);
        assert_refused(&run, &dir, Some("s.xml:2:"), message);
    }
}

/// Two facing mirrors, a Whitted scene of `max_depth`, and `more` of it.
fn mirrors(max_depth: u32, more: &str) -> String {
    format!(
        r#"[camera]
eye = [0.0, 0.0, 0.5]
look_at = [0.0, 0.0, -1.0]
fov = 30
[image]
width = 4
height = 4
[integrator]
type = "whitted"
max_depth = {max_depth}
[materials.mirror]
type = "mirror"
reflectance = [0.99, 0.99, 0.99]
[[shapes]]
type = "plane"
point = [0, 0, -1]
normal = [0, 0, 1]
material = "mirror"
[[shapes]]
type = "plane"
point = [0, 0, 1]
normal = [0, 0, -1]
material = "mirror"
{more}"#
    )
}

/// Two facing mirrors with `max_depth` 2000 overflowed the Whitted integrator's stack; the
/// recursion now runs on stacks sized for it, up to 10,000, and beyond that is an error.
#[test]
fn deep_whitted_recursion() {
    let scene = mirrors(5000, "");
    let (run, dir) = render_bytes("mirrors", "s.toml", scene.as_bytes(), &["--threads", "2"]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert_ne!(std::fs::read(dir.join("out.png")).unwrap(), b"old");
    let run = render_in(&dir, "s.toml", &["--max-depth", "10001"]);
    assert_refused(&run, &dir, None, "max_depth must lie between 0 and 10000");
    let deeper = scene.replace("max_depth = 5000", "max_depth = 20000");
    std::fs::write(dir.join("s.toml"), deeper).unwrap();
    let run = render_in(&dir, "s.toml", &[]);
    assert_refused(
        &run,
        &dir,
        Some("s.toml:10:13"),
        "max_depth must lie between 0 and 10000",
    );
}

/// Glass between two mirrors splits every ray in two at each of its faces: at max_depth 60
/// that is 2^60 rays a pixel, a render that never ends. Each camera ray's tree is cut at
/// the budget, and the render says so.
#[test]
fn branching_glass_is_cut_at_the_budget() {
    let glass = "[materials.glass]\ntype = \"dielectric\"\nior = 1.5\n[[shapes]]\ntype = \"sphere\"\ncenter = [0, 0, 0]\nradius = 0.3\nmaterial = \"glass\"\n";
    let scene = mirrors(60, glass);
    let (run, _) = render_bytes("glass", "s.toml", scene.as_bytes(), &[]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("reached the Whitted integrator's budget of 16384 rays"),
        "{}",
        run.stderr
    );
}

fn scene_with_mesh(dir: &Path, file: &str, contents: &[u8]) -> Run {
    std::fs::write(dir.join(file), contents).unwrap();
    let kind = file.rsplit('.').next().unwrap();
    let scene = xml(&format!(
        "{}<shape type=\"{kind}\"><string name=\"filename\" value=\"{file}\"/></shape>",
        film("4", "4")
    ));
    std::fs::write(dir.join("s.xml"), scene).unwrap();
    render_in(dir, "s.xml", &[])
}

/// OBJ lines that `tobj` accepted silently or misread: an index of a texture coordinate or
/// normal that does not exist, NaN and infinite numbers, too many or too few numbers, a word
/// that is not a number; each is an error at the mesh file's line and column, quoted.
#[test]
fn obj_lines_that_were_accepted() {
    let dir = temp_dir("obj_lines");
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    for (body, at, message) in [
        (
            "f 1/5 2/5 3/5\n",
            "m.obj:4:5",
            "texture coordinate index 5 does not exist",
        ),
        (
            "vn 0 0 1\nf 1//1 2//2 3//1\n",
            "m.obj:5:11",
            "normal index 2 does not exist",
        ),
        (
            "vn nan 0 1\nf 1//1 2//1 3//1\n",
            "m.obj:4:4",
            "`nan` is not a finite number",
        ),
        ("vt 0 inf\n", "m.obj:4:6", "`inf` is not a finite number"),
        ("v 1 2\n", "m.obj:4:1", "`v` needs 3 numbers"),
        ("v 1 2 3 4 5\n", "m.obj:4:1", "not 5"),
        ("v 1 x 3\n", "m.obj:4:5", "`x` is not a number"),
        (
            "f 1 2\n",
            "m.obj:4:1",
            "a face needs at least 3 vertices, not 2",
        ),
        (
            "f 1 2 9\n",
            "m.obj:4:7",
            "position index 9 does not exist: 3 positions",
        ),
        ("f 1/1/1/1 2 3\n", "m.obj:4:3", "more than three indices"),
    ] {
        let run = scene_with_mesh(&dir, "m.obj", format!("{tri}{body}").as_bytes());
        assert_refused(&run, &dir, Some(at), message);
        assert!(
            run.stderr.contains(" | "),
            "the line is quoted: {}",
            run.stderr
        );
    }
    // vertex colours and negative indices are valid
    let valid =
        "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nvt 0 0\nvn 0 0 1\nf -3/-1/-1 -2/1/1 -1//1\n";
    let run = scene_with_mesh(&dir, "m.obj", valid.as_bytes());
    assert_eq!(run.status, Some(0), "{}", run.stderr);
}

/// PLY input that was accepted (values beyond an element's properties) or reported as a
/// truncated file with a dump of the parser's state (a word that is not a number, `nan`,
/// `inf`, a wrong first line, a bad header line): each is an error at its line and column.
#[test]
fn ply_lines_with_clear_errors() {
    let dir = temp_dir("ply_lines");
    let header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (body, at, message) in [
        (
            "0 0 0 7\n1 0 0\n0 1 0\n3 0 1 2\n",
            "m.ply:10:7",
            "a value after the element's 3 properties",
        ),
        (
            "0 abc 0\n1 0 0\n0 1 0\n3 0 1 2\n",
            "m.ply:10:3",
            "property `y` `abc` is not a finite number",
        ),
        (
            "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
            "m.ply:11:3",
            "`nan` is not a finite number",
        ),
        (
            "0 0 0\n1 0 0\n0 1 -inf\n3 0 1 2\n",
            "m.ply:12:5",
            "`-inf` is not a finite number",
        ),
        (
            "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n",
            "m.ply:13:5",
            "is not an integer",
        ),
        (
            "0 0 0\n1 0 0\n0 1 0\n3 0 1\n",
            "m.ply:13:6",
            "the line ends before",
        ),
        ("0 0 0\n1 0 0\n", "m.ply", "truncated"),
    ] {
        let run = scene_with_mesh(&dir, "m.ply", format!("{header}{body}").as_bytes());
        assert_refused(&run, &dir, Some(at), message);
        assert!(!run.stderr.contains("ParseError"), "{}", run.stderr);
    }
    for (text, at, message) in [
        (
            "plyx\nformat ascii 1.0\nend_header\n",
            "m.ply:1:1",
            "a PLY file starts with the line `ply`",
        ),
        (
            "ply\nformat ascii 1.0\nelement vertex x3\nend_header\n",
            "m.ply:3:1",
            "not a PLY header line",
        ),
    ] {
        let run = scene_with_mesh(&dir, "m.ply", text.as_bytes());
        assert_refused(&run, &dir, Some(at), message);
        assert!(!run.stderr.contains("ParseError"), "{}", run.stderr);
    }
}

/// `-D` on a TOML scene was ignored silently.
#[test]
fn defines_on_a_toml_scene() {
    let toml = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n[image]\nwidth = 4\nheight = 4\n";
    let (run, dir) = render_bytes("define_toml", "s.toml", toml.as_bytes(), &["-D", "spp=4"]);
    assert_refused(&run, &dir, None, "a TOML scene has no $parameters to set");
}

/// An output path that is a folder is refused before rendering; an output name of 251
/// characters (a valid name) is written, which failed when the temporary name was longer.
#[test]
fn output_paths() {
    let toml = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n[image]\nwidth = 4\nheight = 4\n";
    let dir = temp_dir("outputs");
    std::fs::write(dir.join("s.toml"), toml).unwrap();
    std::fs::create_dir(dir.join("folder.png")).unwrap();
    let out = Command::new(SNELL)
        .args(["render", "--quiet"])
        .arg(dir.join("s.toml"))
        .arg("-o")
        .arg(dir.join("folder.png"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("a folder is at that path"));
    let long = format!("{}.png", "a".repeat(251));
    let out = Command::new(SNELL)
        .args(["render", "--quiet"])
        .arg(dir.join("s.toml"))
        .arg("-o")
        .arg(dir.join(&long))
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join(&long).is_file());
}

/// A render of `scene` into `dir/out.png` that takes minutes, started.
fn spawn_long_render(scene: &Path, dir: &Path) -> std::process::Child {
    Command::new(SNELL)
        .args(["render", "--quiet", "--spp", "4096"])
        .arg(scene)
        .arg("-o")
        .arg(dir.join("out.png"))
        .spawn()
        .unwrap()
}

/// Whether process `pid` catches `signal` (Linux: the `SigCgt` mask of /proc/PID/status).
fn catches(pid: u32, signal: i32) -> bool {
    let Ok(status) = std::fs::read_to_string(format!("/proc/{pid}/status")) else {
        return false;
    };
    status
        .lines()
        .find_map(|l| l.strip_prefix("SigCgt:"))
        .and_then(|m| u64::from_str_radix(m.trim(), 16).ok())
        .is_some_and(|mask| mask & (1 << (signal - 1)) != 0)
}

/// Ctrl-C (SIGINT) and SIGTERM during a render exit 130 and 143, leaving the file at the
/// output path as it was or replaced by the complete image of the finished passes
/// (tests/farm.rs checks that image), and no temporary file; SIGKILL leaves nothing at all
/// (the temporary file exists only while the image is written).
#[test]
fn signals_leave_nothing_behind() {
    let dir = temp_dir("killed");
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/lecture.toml");
    // SIGKILL cannot be caught: what a killed render leaves is only what it had written
    let mut child = spawn_long_render(&scene, &dir);
    std::thread::sleep(std::time::Duration::from_millis(700));
    child.kill().unwrap();
    child.wait().unwrap();
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "a killed render left {left:?}");

    let dir = temp_dir("signals");
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/lecture.toml");
    for (signal, status) in [(libc::SIGINT, 130), (libc::SIGTERM, 143)] {
        std::fs::write(dir.join("out.png"), b"old").unwrap();
        let mut child = spawn_long_render(&scene, &dir);
        // wait until Snell catches the signal (its handler is installed first thing: the
        // kernel's mask of caught signals says so), then a little into the render
        let temporary = || {
            std::fs::read_dir(&dir)
                .unwrap()
                .any(|e| e.unwrap().file_name().to_string_lossy().ends_with(".tmp"))
        };
        let start = std::time::Instant::now();
        while !catches(child.id(), signal) && start.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        assert!(catches(child.id(), signal), "no signal handler");
        std::thread::sleep(std::time::Duration::from_millis(300));
        // while it renders, no file is in the output's folder but the old one
        assert!(!temporary(), "a temporary file while rendering");
        // SAFETY: kill with a valid signal to the child this test spawned.
        assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, signal) }, 0);
        assert_eq!(child.wait().unwrap().code(), Some(status));
        assert!(!temporary(), "a temporary file is left");
        // the passes finished before the signal are written as a whole image (issue #19);
        // before the first one, the old file stays
        let now = std::fs::read(dir.join("out.png")).unwrap();
        if now != b"old" {
            assert!(
                image::load_from_memory(&now).is_ok(),
                "the output is neither the old file nor a complete image"
            );
        }
    }
}

/// `--checkpoint` paths that could never be resumed are refused before the scene is read: a
/// name that is not `.exr` (a part file was written under `.png`), the output's own path (the
/// image replaced the checkpoint), and a missing folder (the error named Snell's temporary
/// file, not the path given).
#[test]
fn checkpoint_paths_that_cannot_be_resumed() {
    let dir = temp_dir("checkpoint-paths");
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/lecture.toml");
    let out = dir.join("out.exr");
    let missing = dir.join("no/such/folder/c.exr");
    for (checkpoint, expect) in [
        (dir.join("c.png"), "use an .exr name"),
        (dir.join("c"), "use an .exr name"),
        (out.clone(), "it is the output's path"),
        (missing.clone(), "cannot write there"),
    ] {
        let run = Command::new(SNELL)
            .args(["render", "--quiet", "--spp", "1"])
            .arg(&scene)
            .arg("-o")
            .arg(&out)
            .arg("--checkpoint")
            .arg(&checkpoint)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{stderr}");
        let named = format!("--checkpoint {}: ", checkpoint.display());
        assert!(
            stderr.contains(&named) && stderr.contains(expect),
            "{stderr}"
        );
        assert!(!stderr.contains(".snell-"), "{stderr}");
        assert!(!out.exists() && !checkpoint.exists());
    }
}

/// `snell compare` with NaN or infinite pixels fails its thresholds (NaN measures compared
/// false and passed, at "0% deviation"); a NaN threshold is refused.
#[test]
fn compare_fails_on_non_finite_pixels() {
    let dir = temp_dir("compare-nan");
    let write = |name: &str, bad: f32| {
        let path = dir.join(name);
        exr::prelude::write_rgb_file(&path, 4, 4, |x, y| {
            let r = if (x, y) == (2, 1) { bad } else { 0.5 };
            (r, 0.5f32, 0.5f32)
        })
        .unwrap();
        path
    };
    let reference = write("ref.exr", 0.5);
    let compare = |image: &Path, extra: &[&str]| {
        let out = Command::new(SNELL)
            .arg("compare")
            .arg(image)
            .arg(&reference)
            .args(extra)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
        )
    };
    let gates = ["--max-relmse", "0.01", "--max-mean-deviation", "0.01"];
    assert_eq!(compare(&reference, &gates).0, Some(0));
    for (name, bad) in [("nan.exr", f32::NAN), ("inf.exr", f32::INFINITY)] {
        let (status, stdout) = compare(&write(name, bad), &gates);
        assert_eq!(status, Some(1), "{stdout}");
        assert!(
            stdout.contains("non-finite pixels   1 in the image"),
            "{stdout}"
        );
    }
    let (status, _) = compare(&reference, &["--max-relmse", "nan"]);
    assert_eq!(status, Some(2));
}

/// Valid Mitsuba input that was refused: a scene with two sensors renders the first (Mitsuba
/// renders sensor 0 by default) with a warning at the second, which is still checked.
#[test]
fn a_second_sensor_is_set_aside() {
    let sensor = |w: u32, extra: &str| {
        format!(
            r#"<sensor type="perspective">{extra}<film type="hdrfilm"><integer name="width" value="{w}"/><integer name="height" value="6"/></film></sensor>"#
        )
    };
    let two = xml(&format!("{}\n{}\n{SPHERE}", sensor(8, ""), sensor(12, "")));
    let (run, dir) = render_bytes("two-sensors", "s.xml", two.as_bytes(), &[]);
    assert_eq!(run.status, Some(0), "{}", run.stderr);
    assert!(
        run.stderr.contains("s.xml:3:1: a second <sensor>"),
        "{}",
        run.stderr
    );
    let image = image::open(dir.join("out.png")).unwrap();
    assert_eq!((image.width(), image.height()), (8, 6));
    // the second is read as the first would be: its errors are errors
    let bad = xml(&format!(
        "{}\n{}\n{SPHERE}",
        sensor(8, ""),
        sensor(12, r#"<float name="fov" value="nan"/>"#)
    ));
    let (run, dir) = render_bytes("bad-second-sensor", "s.xml", bad.as_bytes(), &[]);
    assert_refused(&run, &dir, Some("s.xml:3:"), "fov");
}

/// `-D` names that no `$name` could use (empty, with a space) are refused.
#[test]
fn defines_need_parameter_names() {
    let scene =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/bench/near_light.xml");
    for define in ["=1", "a b=1", "$spp=4"] {
        let dir = temp_dir("defines-names");
        let out = Command::new(SNELL)
            .args(["render", "--quiet", "-D", define])
            .arg(&scene)
            .arg("-o")
            .arg(dir.join("out.png"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("is not a parameter name"), "{stderr}");
        assert!(!dir.join("out.png").exists());
    }
}
