//! Render farms and interrupted renders (issues #19 and #20), through the command line as
//! their users run it: the shards (`--shard K/N`) and crops (`--crop`) of a render merged by
//! `snell merge` are the same bytes as the render on one machine, for N = 1, 2, 3, 7, the box,
//! tent and Gaussian filters, the path tracer and Whitted, 1 and 2 threads; a resumed render
//! is the same bytes as an uninterrupted one; a merge that does not add up is refused with
//! its error and writes nothing; Ctrl-C, SIGTERM and `--time-limit` write the finished passes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SNELL: &str = env!("CARGO_BIN_EXE_snell");

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-farm-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small Cornell-box-like scene with an area light and a point light (which Whitted
/// sees), a glass sphere and the filter `filter`.
fn scene(dir: &Path, filter: &str) -> PathBuf {
    let text = format!(
        r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="6"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="14"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="40"/><integer name="height" value="30"/>
            <rfilter type="{filter}"/>
        </film>
    </sensor>
    <bsdf type="diffuse" id="white"><rgb name="reflectance" value="0.8, 0.7, 0.6"/></bsdf>
    <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.6, 0.05, 0.05"/></bsdf>
    <bsdf type="dielectric" id="glass"/>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.3"/><rotate x="1" angle="90"/><translate y="0.99"/></transform>
        <emitter type="area"><rgb name="radiance" value="15, 15, 15"/></emitter>
    </shape>
    <emitter type="point"><point name="position" x="0.3" y="0.8" z="1"/><rgb name="intensity" value="2, 2, 2"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="-90"/><translate y="-1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><translate z="-1"/></transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate y="1" angle="90"/><translate x="-1"/></transform>
        <ref id="red"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.3" y="-0.6" z="0.2"/><float name="radius" value="0.4"/>
        <ref id="glass"/>
    </shape>
</scene>
"#
    );
    let path = dir.join(format!("scene_{filter}.xml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn snell(args: &[&str]) -> Output {
    Command::new(SNELL).args(args).output().unwrap()
}

fn ok(args: &[&str]) {
    let out = snell(args);
    assert!(
        out.status.success(),
        "snell {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Shards merged = the one-machine render, byte for byte, EXR and PNG.
#[test]
fn merged_shards_equal_the_one_machine_render() {
    let dir = temp_dir("shards");
    for filter in ["box", "tent", "gaussian"] {
        let scene = scene(&dir, filter);
        for integrator in ["path", "whitted"] {
            let full = dir.join(format!("full_{filter}_{integrator}.exr"));
            let common = ["-q", "--integrator", integrator];
            let mut args = vec!["render", s(&scene), "-o", s(&full), "--threads", "2"];
            args.extend(common);
            ok(&args);
            for n in [1u32, 2, 3, 7] {
                let mut parts = Vec::new();
                for k in 0..n {
                    let part = dir.join(format!("part_{filter}_{integrator}_{k}_of_{n}.exr"));
                    let shard = format!("{k}/{n}");
                    // shards on one thread and on two
                    let threads = if k % 2 == 0 { "1" } else { "2" };
                    let mut args = vec![
                        "render",
                        s(&scene),
                        "--shard",
                        &shard,
                        "-o",
                        s(&part),
                        "--threads",
                        threads,
                    ];
                    args.extend(common);
                    ok(&args);
                    parts.push(part);
                }
                let merged = dir.join(format!("merged_{filter}_{integrator}_{n}.exr"));
                let mut args = vec!["merge", "-q", "-o", s(&merged)];
                args.extend(parts.iter().map(|p| s(p)));
                ok(&args);
                assert!(
                    bytes(&merged) == bytes(&full),
                    "{filter} {integrator} N={n}: the merged image differs"
                );
            }
        }
    }
    // a PNG, and crops that cut the filter's footprint, with shards inside one crop
    let scene = scene(&dir, "gaussian");
    let full = dir.join("full.png");
    ok(&["render", s(&scene), "-q", "-o", s(&full)]);
    let crops = [
        ("0,0,17,30", "0/1"),
        ("17,0,40,11", "0/2"),
        ("17,0,40,11", "1/2"),
        ("17,11,40,30", "0/1"),
    ];
    let mut parts = Vec::new();
    for (i, (crop, shard)) in crops.iter().enumerate() {
        let part = dir.join(format!("crop_{i}.exr"));
        ok(&[
            "render",
            s(&scene),
            "-q",
            "--crop",
            crop,
            "--shard",
            shard,
            "-o",
            s(&part),
        ]);
        parts.push(part);
    }
    let merged = dir.join("merged.png");
    let mut args = vec!["merge", "-q", "-o", s(&merged)];
    args.extend(parts.iter().map(|p| s(p)));
    ok(&args);
    assert!(
        bytes(&merged) == bytes(&full),
        "crops: the merged PNG differs"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The particle tracer and the `aov` integrator's channels merge exactly too.
#[test]
fn particle_tracer_and_aov_shards_merge_exactly() {
    let dir = temp_dir("integrators");
    let refs = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/refs");
    for (name, extra) in [
        ("ptracer.xml", vec!["--spp", "16"]),
        ("aov.xml", vec!["--spp", "5"]),
    ] {
        let scene = refs.join(name);
        let size = ["--width", "24", "--height", "18", "-q"];
        let full = dir.join(format!("full_{name}.exr"));
        let mut args = vec!["render", s(&scene), "-o", s(&full)];
        args.extend(size);
        args.extend(&extra);
        ok(&args);
        let mut parts = Vec::new();
        for k in 0..3 {
            let part = dir.join(format!("part_{name}_{k}.exr"));
            let shard = format!("{k}/3");
            let mut args = vec!["render", s(&scene), "--shard", &shard, "-o", s(&part)];
            args.extend(size);
            args.extend(&extra);
            ok(&args);
            parts.push(part);
        }
        let merged = dir.join(format!("merged_{name}.exr"));
        let mut args = vec!["merge", "-q", "-o", s(&merged)];
        args.extend(parts.iter().map(|p| s(p)));
        ok(&args);
        assert!(
            bytes(&merged) == bytes(&full),
            "{name}: the merged image differs"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A render resumed from a part (a checkpoint of fewer samples, or a shard's part continued
/// to the whole range) is the same bytes as the render at once.
#[test]
fn resumed_renders_equal_the_render_at_once() {
    let dir = temp_dir("resume");
    let scene = scene(&dir, "gaussian");
    let full = dir.join("full.exr");
    ok(&["render", s(&scene), "-q", "--spp", "12", "-o", s(&full)]);
    // in passes of 1, 5 and 12 samples: the same bytes
    for pass in ["1", "5", "12"] {
        let passes = dir.join(format!("passes_{pass}.exr"));
        ok(&[
            "render",
            s(&scene),
            "-q",
            "--spp",
            "12",
            "--pass-samples",
            pass,
            "-o",
            s(&passes),
        ]);
        assert!(bytes(&passes) == bytes(&full), "passes of {pass}: differs");
    }
    // grow 4 -> 12 samples per pixel (the scene's sampler is independent)
    let checkpoint = dir.join("checkpoint.exr");
    let small = dir.join("small.png");
    ok(&[
        "render",
        s(&scene),
        "-q",
        "--spp",
        "4",
        "--checkpoint",
        s(&checkpoint),
        "-o",
        s(&small),
    ]);
    let grown = dir.join("grown.exr");
    ok(&[
        "render",
        s(&scene),
        "-q",
        "--spp",
        "12",
        "--resume",
        s(&checkpoint),
        "-o",
        s(&grown),
    ]);
    assert!(
        bytes(&grown) == bytes(&full),
        "grown from 4 to 12 spp: differs"
    );
    // the first shard of two, finished as the whole render
    let half = dir.join("half.exr");
    ok(&[
        "render",
        s(&scene),
        "-q",
        "--spp",
        "12",
        "--shard",
        "0/2",
        "-o",
        s(&half),
    ]);
    let finished = dir.join("finished.exr");
    ok(&[
        "render",
        s(&scene),
        "-q",
        "--spp",
        "12",
        "--resume",
        s(&half),
        "-o",
        s(&finished),
    ]);
    assert!(
        bytes(&finished) == bytes(&full),
        "a shard resumed to the whole: differs"
    );
    // the stratified sampler cannot grow: its strata are 1/spp of the pixel
    let out = snell(&[
        "render",
        s(&scene),
        "-q",
        "--sampler",
        "stratified",
        "--spp",
        "12",
        "--resume",
        s(&checkpoint),
        "-o",
        s(&dir.join("no.exr")),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("another render") || err.contains("stratified"),
        "{err}"
    );
    // another seed is another render
    let out = snell(&[
        "render",
        s(&scene),
        "-q",
        "--seed",
        "5",
        "--spp",
        "12",
        "--resume",
        s(&checkpoint),
        "-o",
        s(&dir.join("no.exr")),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("seed: 0 against 5"));
    assert!(!dir.join("no.exr").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every merge that does not add up to one render is refused, naming what is wrong, with
/// exit status 2 and no output (and a file already at the output path untouched).
#[test]
fn merges_that_do_not_add_up_are_refused() {
    let dir = temp_dir("refused");
    let scene = scene(&dir, "tent");
    let part = |name: &str, extra: &[&str]| {
        let p = dir.join(name);
        let mut args = vec!["render", s(&scene), "-q", "-o", s(&p)];
        args.extend(extra);
        ok(&args);
        p
    };
    let a = part("a.exr", &["--shard", "0/2"]);
    let b = part("b.exr", &["--shard", "1/2"]);
    let b3 = part("b3.exr", &["--shard", "1/3"]);
    let other_seed = part("seed.exr", &["--shard", "1/2", "--seed", "9"]);
    let other_spp = part("spp.exr", &["--shard", "1/2", "--spp", "16"]);
    let crop = part("crop.exr", &["--crop", "0,0,20,30", "--shard", "0/1"]);
    // the same scene with another reflectance: another job
    let changed = dir.join("changed.xml");
    std::fs::write(
        &changed,
        std::fs::read_to_string(&scene)
            .unwrap()
            .replace("0.8, 0.7, 0.6", "0.8, 0.7, 0.5"),
    )
    .unwrap();
    let other_scene = dir.join("other_scene.exr");
    ok(&[
        "render",
        s(&changed),
        "-q",
        "--shard",
        "1/2",
        "-o",
        s(&other_scene),
    ]);
    let bytes_of_a = bytes(&a);
    let truncated = dir.join("truncated.exr");
    std::fs::write(&truncated, &bytes_of_a[..bytes_of_a.len() * 2 / 3]).unwrap();
    let not_exr = dir.join("not.exr");
    std::fs::write(&not_exr, b"hello").unwrap();
    let out = dir.join("out.png");
    std::fs::write(&out, b"an older image").unwrap();
    let missing = dir.join("missing.exr");
    let cases: Vec<(Vec<&Path>, &str)> = vec![
        (
            vec![&a],
            "samples 7..14 of window [0, 0, 40, 30] are in no part",
        ),
        (vec![&a, &b, &b], "both hold samples 7..14"),
        (vec![&a, &b3], "both hold samples 4..7"),
        (vec![&a, &other_seed], "different jobs (seed: 0 against 9)"),
        (
            vec![&a, &other_spp],
            "different jobs (samples per pixel: 14 against 16)",
        ),
        (vec![&a, &other_scene], "different jobs (scene files (hash)"),
        (vec![&crop], "a crop is missing"),
        (vec![&a, &truncated], "truncated.exr"),
        (vec![&a, &not_exr], "not.exr"),
        (vec![&a, &missing], "missing.exr"),
    ];
    for (parts, expected) in cases {
        let mut args = vec!["merge", "-o", s(&out)];
        args.extend(parts.iter().map(|p| s(p)));
        let o = snell(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(expected),
            "{args:?}: expected `{expected}` in: {err}"
        );
        assert_eq!(
            bytes(&out),
            b"an older image",
            "{args:?} touched the output"
        );
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(".snell-"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    // a shard must go to a part file, and K < N
    let o = snell(&[
        "render",
        s(&scene),
        "--shard",
        "0/2",
        "-o",
        s(&dir.join("x.png")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = snell(&[
        "render",
        s(&scene),
        "--shard",
        "2/2",
        "-o",
        s(&dir.join("x.exr")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("0 <= K < N"));
    let o = snell(&[
        "render",
        s(&scene),
        "--crop",
        "0,0,41,30",
        "-o",
        s(&dir.join("x.exr")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("outside the rendered window"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The number of samples per pixel an EXR written by `snell render` says it has.
fn exr_spp(path: &Path) -> u32 {
    let b = bytes(path);
    let text = String::from_utf8_lossy(&b);
    let at = text.find("spp=").expect("a snell.render attribute") + 4;
    text[at..].split(' ').next().unwrap().parse().unwrap()
}

/// Starts a render too long to finish, and waits until its first pass is done (its checkpoint
/// exists).
fn long_render(dir: &Path, output: &Path, checkpoint: &Path) -> std::process::Child {
    let scene = scene(dir, "gaussian");
    let child = Command::new(SNELL)
        .args([
            "render",
            s(&scene),
            "-q",
            "--spp",
            "1000000",
            "--width",
            "64",
            "--height",
            "48",
            "--checkpoint",
            s(checkpoint),
            "--checkpoint-every",
            "0.001",
            "-o",
            s(output),
        ])
        .spawn()
        .unwrap();
    for _ in 0..600 {
        if checkpoint.exists() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert!(checkpoint.exists(), "no pass finished in 30 s");
    child
}

fn signal(child: &std::process::Child, sig: &str) {
    let status = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

/// Ctrl-C and SIGTERM write the passes finished so far (exit 130, 143), a second Ctrl-C stops
/// at once with nothing written, `--time-limit` stops on a timer (exit 0), and no temporary
/// file is left behind.
#[test]
fn interrupted_renders_keep_their_finished_passes() {
    let dir = temp_dir("interrupt");
    for (sig, code) in [("-INT", 130), ("-TERM", 143)] {
        let out = dir.join(format!("out{sig}.exr"));
        let checkpoint = dir.join(format!("checkpoint{sig}.exr"));
        let mut child = long_render(&dir, &out, &checkpoint);
        signal(&child, sig);
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(code), "{sig}");
        let spp = exr_spp(&out);
        assert!((1..1_000_000).contains(&spp), "{sig}: {spp} spp");
        // the checkpoint holds the same passes: resuming it for as many samples gives the same
        // image (the stop came between passes)
        let again = dir.join(format!("again{sig}.exr"));
        let o = snell(&[
            "render",
            s(&dir.join("scene_gaussian.xml")),
            "-q",
            "--width",
            "64",
            "--height",
            "48",
            "--spp",
            &spp.to_string(),
            "-o",
            s(&again),
        ]);
        assert!(o.status.success());
        // the stop wrote the image of `spp` samples; the one-go render of `spp` is the same
        // bits but for the header's sample range, which both give as 0..spp
        assert!(
            bytes(&again) == bytes(&out),
            "{sig}: the stopped image is not the {spp} spp one"
        );
    }
    // a second Ctrl-C: at once, nothing written
    let out = dir.join("twice.exr");
    let checkpoint = dir.join("checkpoint_twice.exr");
    let mut child = long_render(&dir, &out, &checkpoint);
    signal(&child, "-INT");
    signal(&child, "-INT");
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    // the first signal's pass may have ended before the second arrived
    if out.exists() {
        assert!(exr_spp(&out) >= 1);
    }
    // the time limit
    let out = dir.join("timed.exr");
    let scene = dir.join("scene_gaussian.xml");
    let o = snell(&[
        "render",
        s(&scene),
        "-q",
        "--spp",
        "1000000",
        "--width",
        "32",
        "--height",
        "24",
        "--time-limit",
        "1",
        "-o",
        s(&out),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(exr_spp(&out) >= 1);
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(".snell-"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
