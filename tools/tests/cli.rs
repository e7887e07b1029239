//! The `modrc` binary end to end: record → train → inspect → predict → export, and every error
//! path a user can hit (specific message, non-zero exit).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn modrc(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_modrc")).args(args).current_dir(dir).output().expect("run modrc")
}

fn ok(args: &[&str], dir: &Path) -> String {
    let out = modrc(args, dir);
    assert!(out.status.success(), "modrc {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs a command that must fail; returns its stderr.
fn fails(args: &[&str], dir: &Path) -> String {
    let out = modrc(args, dir);
    assert!(!out.status.success(), "modrc {args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(err.contains("error"), "{err}");
    err
}

struct Fixture {
    dir: tempfile::TempDir,
}

impl Fixture {
    fn new() -> Self {
        Self { dir: tempfile::tempdir().unwrap() }
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    fn file(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// Records both datasets and trains small OA and GS modules.
    fn trained(&self) {
        let p = self.path();
        ok(&["record", "oa", "--steps", "1500", "--seed", "3", "--out", "oa.csv", "-q"], p);
        ok(&["record", "gs", "--steps", "1500", "--seed", "4", "--out", "gs.csv", "-q"], p);
        for m in ["oa", "gs"] {
            let (data, blob) = (format!("{m}.csv"), format!("{m}.blob"));
            ok(&["train", m, "--data", &data, "--out", &blob, "--neurons", "40", "--washout", "50", "-q"], p);
        }
    }
}

#[test]
fn help_on_every_command() {
    let f = Fixture::new();
    for cmd in [
        vec!["--help"],
        vec!["record", "--help"],
        vec!["train", "--help"],
        vec!["train", "oa", "--help"],
        vec!["train", "gs", "--help"],
        vec!["train", "scm", "--help"],
        vec!["predict", "--help"],
        vec!["export", "--help"],
        vec!["inspect", "--help"],
    ] {
        let text = ok(&cmd, f.path());
        assert!(text.contains("Usage"), "{cmd:?}: {text}");
    }
    assert!(ok(&["train", "scm", "--help"], f.path()).contains("--speed-source"));
}

#[test]
fn record_train_inspect_predict_and_scm() {
    let f = Fixture::new();
    f.trained();
    let p = f.path();
    let csv = std::fs::read_to_string(f.file("oa.csv")).unwrap();
    assert!(csv.starts_with("time_s,x_m,y_m,heading_rad,d0,d1,d2,d3,d4,d5,d6,d7,c0,"));
    assert_eq!(csv.lines().count(), 1501);
    let text = ok(&["inspect", "oa.blob"], p);
    assert!(
        text.contains("module            oa") && text.contains("40 neurons") && text.contains("washout=50"),
        "{text}"
    );
    let out = ok(&["predict", "--blob", "gs.blob", "--data", "gs.csv", "--out", "pred.csv"], p);
    assert!(out.contains("teacher-forced"), "{out}");
    let pred = std::fs::read_to_string(f.file("pred.csv")).unwrap();
    assert!(pred.starts_with("time_s,left_steps_s,right_steps_s,left_unit,right_unit"));
    assert_eq!(pred.lines().count(), 1501);
    ok(&["predict", "--blob", "oa.blob", "--data", "oa.csv", "--out", "free.csv", "--free-run", "-q"], p);

    let scm = ok(
        &[
            "train",
            "scm",
            "--oa-data",
            "oa.csv",
            "--gs-data",
            "gs.csv",
            "--neurons",
            "60",
            "--washout",
            "50",
            "--out",
            "scm.blob",
        ],
        p,
    );
    assert!(scm.contains("speed_inputs alone"), "{scm}");
    let text = ok(&["inspect", "scm.blob"], p);
    assert!(
        text.contains("fill=1") && text.contains("speed_source=teachers") && text.contains("degenerate="),
        "{text}"
    );
    let args = [
        "train",
        "scm",
        "--oa-data",
        "oa.csv",
        "--gs-data",
        "gs.csv",
        "--neurons",
        "60",
        "--washout",
        "50",
        "--speed-source",
        "modules",
        "--oa-blob",
        "oa.blob",
        "--gs-blob",
        "gs.blob",
        "--fill",
        "0",
        "--feedback-noise",
        "0.05",
        "--out",
        "scm2.blob",
        "-q",
    ];
    ok(&args, p);
    let text = ok(&["inspect", "scm2.blob"], p);
    assert!(text.contains("speed_source=modules") && text.contains("feedback_noise=0.05"), "{text}");
    ok(
        &[
            "predict",
            "--blob",
            "scm2.blob",
            "--oa-blob",
            "oa.blob",
            "--gs-blob",
            "gs.blob",
            "--data",
            "gs.csv",
            "--out",
            "s.csv",
            "-q",
        ],
        p,
    );
    // The shipped construction from the command line, then the hierarchy it makes in closed loop.
    let red_gated = [&args[..args.len() - 3], &["--construction", "red-gated", "--out", "scm3.blob"]].concat();
    ok(&red_gated, p);
    assert!(ok(&["inspect", "scm3.blob"], p).contains("construction=red-gated"));
    let run = [
        "run",
        "--arena",
        "hierarchy",
        "--controller",
        "hierarchy",
        "--oa-blob",
        "oa.blob",
        "--gs-blob",
        "gs.blob",
        "--scm-blob",
        "scm3.blob",
        "--steps",
        "200",
    ];
    assert!(ok(&run, p).contains("200 steps"));

    // The demonstrated construction: record the switch teacher, train on it alone.
    ok(&["record", "scm", "--steps", "1500", "--seed", "5", "--out", "switch.csv", "-q"], p);
    for flag in [&["--search-share", "0.2"], &["--search", "wall-gated"], &["--escape-turn", "0"]] {
        let e = fails(&[&["record", "oa", "--steps", "10", "-q"][..], flag].concat(), p);
        assert!(e.contains("--search, --search-share and --escape-turn set the switch teacher of `record scm`"), "{e}");
    }
    let e = fails(&["record", "scm", "--search-share=-0.1", "--steps", "10", "-q"], p);
    assert!(e.contains("--search-share must lie in 0..1"), "{e}");
    let modules = ["--speed-source", "modules", "--oa-blob", "oa.blob", "--gs-blob", "gs.blob"];
    let demonstrated = [
        &["train", "scm", "--construction", "demonstrated", "--demo", "switch.csv", "--neurons", "60"][..],
        &["--washout", "50", "--out", "scm4.blob", "-q"],
        &modules,
    ]
    .concat();
    ok(&demonstrated, p);
    assert!(ok(&["inspect", "scm4.blob"], p).contains("construction=demonstrated"));
    // DAgger: the hierarchy drives in scm-train, the switch teacher labels; its runs are episodes.
    let dagger = ["--dagger", "1", "--dagger-steps", "800", "--teacher", "braitenberg", "--search", "wall-gated"];
    let with_dagger: Vec<&str> = [&demonstrated[..], &dagger]
        .concat()
        .into_iter()
        .map(|a| if a == "scm4.blob" { "scm5.blob" } else { a })
        .collect();
    ok(&with_dagger, p);
    assert!(ok(&["inspect", "scm5.blob"], p).contains("rows=1500+800"));
    let e = fails(&[&demonstrated[..], &["--dagger", "1"]].concat(), p);
    assert!(e.contains("--dagger needs --teacher"), "{e}");
    let e = fails(&[&demonstrated[..], &["--teacher", "braitenberg"]].concat(), p);
    assert!(e.contains("go with --dagger N"), "{e}");
    let e = fails(&[&demonstrated[..], &dagger[..6], &["--search-share", "2"]].concat(), p);
    assert!(e.contains("--search-share must lie in 0..1"), "{e}");
    let e = fails(&[&red_gated[..], &dagger[..4]].concat(), p);
    assert!(e.contains("--dagger is for --construction demonstrated"), "{e}");
    // A first layer trained with other sensors hands them on to the S&CM and its DAgger runs.
    let lobe_oa =
        ["train", "oa", "--data", "oa.csv", "--teacher", "braitenberg", "--dagger", "1", "--dagger-steps", "100"];
    ok(&[&lobe_oa[..], &["--neurons", "30", "--sensors", "lobe", "-o", "lobe-oa.blob", "-q"]].concat(), p);
    assert!(ok(&["inspect", "lobe-oa.blob"], p).contains("sensors=lobe"));
    // Without DAgger `--sensors` says how the data was recorded, and the blob keeps it.
    ok(&["train", "oa", "--data", "oa.csv", "--neurons", "30", "--sensors", "lobe", "-o", "plain-lobe.blob", "-q"], p);
    assert!(ok(&["inspect", "plain-lobe.blob"], p).contains("sensors=lobe"));
    ok(&["train", "oa", "--data", "oa.csv", "--neurons", "30", "-o", "plain.blob", "-q"], p);
    assert!(!ok(&["inspect", "plain.blob"], p).contains("sensors="), "the paper's sensors are not recorded");
    let plain = ok(&["inspect", "plain.blob"], p);
    assert!(plain.contains("format 1,") && !plain.contains("input map"), "{plain}");
    // An input map is trained in, kept in the blob (format 2) and shown; it is for distances only.
    ok(
        &["train", "oa", "--data", "oa.csv", "--neurons", "30", "--input-map", "follow-gate", "-o", "gate.blob", "-q"],
        p,
    );
    let gate = ok(&["inspect", "gate.blob"], p);
    assert!(
        gate.contains("format 2,") && gate.contains("input map         raw ← 0.5·255·σ((raw − 205) / 8)"),
        "{gate}"
    );
    assert!(gate.contains("input_map=near-band:205:8:0.5"), "{gate}");
    // The gate is that of the sensors' wall follower: a forward strip's follows from farther off.
    ok(&["record", "oa", "--steps", "400", "--sensors", "front-strip", "--out", "strip-oa.csv", "-q"], p);
    let strip = ["train", "oa", "--data", "strip-oa.csv", "--neurons", "30", "--input-map", "follow-gate"];
    ok(&[&strip[..], &["-o", "strip-gate.blob", "-q"]].concat(), p);
    let strip_gate = ok(&["inspect", "strip-gate.blob"], p);
    assert!(strip_gate.contains("input_map=near-band:190:8:0.5"), "{strip_gate}");
    ok(&["predict", "--blob", "gate.blob", "--data", "oa.csv", "--out", "gate.csv", "-q"], p);
    let e = fails(&["train", "gs", "--data", "gs.csv", "--neurons", "30", "--input-map", "follow-gate", "-q"], p);
    assert!(e.contains("--input-map maps distance readings; module gs reads other inputs"), "{e}");
    // A dataset recorded with other sensors names them, so `train` needs no `--sensors` and
    // refuses other ones, and `predict` refuses a module trained on others.
    ok(&["record", "oa", "--steps", "400", "--sensors", "lobe", "--out", "lobe-oa.csv", "-q"], p);
    let head = std::fs::read_to_string(p.join("lobe-oa.csv")).unwrap();
    assert!(head.starts_with("time_s,x_m,y_m,heading_rad,d0[lobe],d1[lobe],"), "{}", &head[..80]);
    ok(
        &["train", "oa", "--data", "lobe-oa.csv", "--neurons", "30", "--washout", "50", "-o", "from-lobe.blob", "-q"],
        p,
    );
    assert!(ok(&["inspect", "from-lobe.blob"], p).contains("sensors=lobe"));
    let e = fails(&["train", "oa", "--data", "lobe-oa.csv", "--neurons", "30", "--sensors", "cone", "-q"], p);
    assert!(e.contains("lobe-oa.csv was recorded with --sensors lobe, but --sensors says cone"), "{e}");
    ok(&["predict", "--blob", "plain-lobe.blob", "--data", "lobe-oa.csv", "--out", "lobe-pred.csv", "-q"], p);
    let cone_csv = head.replace("[lobe]", "[cone]");
    std::fs::write(p.join("cone-oa.csv"), cone_csv).unwrap();
    let e = fails(&["predict", "--blob", "from-lobe.blob", "--data", "cone-oa.csv", "--out", "x.csv", "-q"], p);
    assert!(e.contains("cone-oa.csv was recorded with --sensors cone, but from-lobe.blob says lobe"), "{e}");
    let over_lobe: Vec<&str> = demonstrated
        .iter()
        .map(|&a| match a {
            "oa.blob" => "lobe-oa.blob",
            "scm4.blob" => "scm6.blob",
            a => a,
        })
        .collect();
    ok(&over_lobe, p);
    assert!(ok(&["inspect", "scm6.blob"], p).contains("sensors=lobe"), "the S&CM records its first layer's sensors");
    let e = fails(&[&over_lobe[..], &dagger[..6], &["--sensors", "single-ray"]].concat(), p);
    assert!(e.contains("lobe-oa.blob was trained with --sensors lobe, but --sensors says single-ray"), "{e}");
    let without_modules: Vec<&str> = demonstrated[..demonstrated.len() - modules.len()].to_vec();
    assert!(fails(&without_modules, p).contains("add --speed-source modules"));
    let with_primitives = [&demonstrated[..], &["--oa-data", "oa.csv"]].concat();
    assert!(fails(&with_primitives, p).contains("trains on --demo alone"));
    let without_demo: Vec<&str> =
        demonstrated.iter().copied().filter(|a| *a != "--demo" && *a != "switch.csv").collect();
    assert!(fails(&without_demo, p).contains("--construction demonstrated needs --demo"));
    let demo_with_fig7 = [&args[..args.len() - 3], &["--demo", "switch.csv"]].concat();
    assert!(fails(&demo_with_fig7, p).contains("--demo is the switch demonstration"));
}

#[test]
fn export_loads_in_numpy_and_recomputes_steps() {
    let f = Fixture::new();
    let p = f.path();
    ok(&["record", "oa", "--steps", "400", "--seed", "5", "--out", "oa.csv", "-q"], p);
    ok(&["train", "oa", "--data", "oa.csv", "--neurons", "30", "--washout", "20", "--out", "oa.blob", "-q"], p);
    ok(&["predict", "--blob", "oa.blob", "--data", "oa.csv", "--out", "pred.csv", "--free-run", "-q"], p);
    ok(&["export", "oa.blob", "--out", "oa.npz", "-q"], p);
    assert!(f.file("oa.npz").exists());
    let numpy = Command::new("python3").args(["-c", "import numpy"]).output();
    if !numpy.map(|o| o.status.success()).unwrap_or(false) {
        println!("notice: python3 with numpy not found; skipping the numpy cross-check of the .npz export");
        return;
    }
    let script = r#"
import csv, numpy as np
z = np.load("oa.npz")
conv = bytes(z["conventions"]).decode()
assert "W_out @ concat" in conv, conv
W, W_in, b, W_out = z["W"].astype(np.float64), z["W_in"].astype(np.float64), z["bias"].astype(np.float64), z["W_out"].astype(np.float64)
assert np.allclose(W, z["scale"] * z["W_raw"])
rho = max(abs(np.linalg.eigvals(W)))
assert abs(rho - float(z["spectral_radius"])) < 1e-4, rho
lr, clip = float(z["leak_rate"]), float(z["clip"])
rows = list(csv.DictReader(open("oa.csv")))
pred = list(csv.DictReader(open("pred.csv")))
x = np.zeros(W.shape[0]); y = np.zeros(2)
for k in range(5):
    raw = np.array([float(rows[k][f"d{i}"]) for i in range(8)])
    u = np.clip((raw - z["mean"]) / z["deviation"], -clip, clip)
    x = np.clip((1 - lr) * x + lr * np.tanh(W @ x + W_in @ u + b), -1, 1)
    y = W_out @ np.concatenate([u, x, y, [1.0]])
    want = np.array([float(pred[k]["left_unit"]), float(pred[k]["right_unit"])])
    assert np.allclose(y, want, atol=1e-5), (k, y, want)
print("numpy ok")
"#;
    let out = Command::new("python3").args(["-c", script]).current_dir(p).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("numpy ok"));
}

#[test]
fn every_error_path_is_specific_and_non_zero() {
    let f = Fixture::new();
    let p = f.path();
    // Missing dataset.
    let e = fails(&["train", "oa", "--data", "missing.csv", "-q"], p);
    assert!(e.contains("missing.csv") && e.contains("No such file"), "{e}");
    // Malformed dataset: line and column.
    ok(&["record", "oa", "--steps", "300", "--out", "oa.csv", "-q"], p);
    let text = std::fs::read_to_string(f.file("oa.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut cells: Vec<String> = lines[2].split(',').map(String::from).collect();
    cells[5] = "abc".into();
    lines[2] = cells.join(",");
    std::fs::write(f.file("bad.csv"), lines.join("\n")).unwrap();
    let e = fails(&["train", "oa", "--data", "bad.csv", "-q"], p);
    assert!(e.contains("bad.csv: line 3, column d1") && e.contains("\"abc\" is not a number"), "{e}");
    // Too short for the washout.
    let e = fails(&["train", "oa", "--data", "oa.csv", "--washout", "290", "-q"], p);
    assert!(e.contains("too few"), "{e}");
    // Unknown arena.
    let e = fails(&["record", "gs", "--arena", "atlantis", "--steps", "10", "-q"], p);
    assert!(e.contains("unknown arena \"atlantis\"") && e.contains("gs-train"), "{e}");
    // An arena file works like a built-in name; a broken one is reported as such.
    std::fs::write(f.file("room.toml"), modrc_sim::builtin::source("oa-train").unwrap()).unwrap();
    ok(&["record", "oa", "--arena", "room.toml", "--steps", "50", "--out", "room.csv", "-q"], p);
    std::fs::write(f.file("broken.toml"), "name = 3\n").unwrap();
    let e = fails(&["record", "oa", "--arena", "broken.toml", "--steps", "50", "-q"], p);
    assert!(e.contains("broken.toml"), "{e}");
    // The wall follower with action noise records; a negative σ is refused.
    ok(
        &[
            "record",
            "oa",
            "--teacher",
            "wall-follower",
            "--action-noise",
            "60",
            "--steps",
            "400",
            "--out",
            "w.csv",
            "-q",
        ],
        p,
    );
    let e = fails(&["record", "oa", "--action-noise=-5", "--steps", "50", "--out", "neg.csv", "-q"], p);
    assert!(e.contains("action noise needs a finite σ ≥ 0"), "{e}");
    assert!(!f.file("neg.csv").exists(), "nothing written on a refused flag");
    // DAgger rounds after the fit: OA only, and only with the teacher named.
    let dagger = ["--dagger", "1", "--dagger-steps", "100", "--neurons", "30"];
    ok(
        &[&["train", "oa", "--data", "w.csv", "--teacher", "wall-follower", "-o", "w.blob", "-q"], &dagger[..]]
            .concat(),
        p,
    );
    assert!(f.file("w.blob").exists());
    let e = fails(&[&["train", "oa", "--data", "w.csv", "-q"], &dagger[..]].concat(), p);
    assert!(e.contains("--dagger needs --teacher"), "{e}");
    let e = fails(&[&["train", "gs", "--data", "w.csv", "--teacher", "smooth", "-q"], &dagger[..]].concat(), p);
    assert!(e.contains("--dagger is for `train oa`"), "{e}");
    let e = fails(&["train", "oa", "--data", "w.csv", "--teacher", "smooth", "-q"], p);
    assert!(e.contains("--teacher goes with --dagger"), "{e}");
    // The other DAgger flags are refused without --dagger N too, for both commands.
    for flags in [["--dagger-share", "0.7"], ["--dagger-steps", "5"], ["--dagger-arena", "nowhere"]] {
        for cmd in
            [&["train", "oa", "--data", "w.csv"][..], &["train", "scm", "--oa-data", "w.csv", "--gs-data", "w.csv"]]
        {
            let out = modrc(&[cmd, &flags[..], &["-q"]].concat(), p);
            let e = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{cmd:?} {flags:?}: {e}");
            assert!(e.contains("--dagger <DAGGER>"), "{cmd:?} {flags:?}: {e}");
        }
    }
    // A missing flag is reported before a missing file.
    let args = ["train", "scm", "--construction", "demonstrated", "--demo", "missing.csv", "--speed-source", "modules"];
    let e = fails(&[&args[..], &["-q"]].concat(), p);
    assert!(e.contains("needs --oa-blob and --gs-blob") && !e.contains("missing.csv"), "{e}");
    let e = fails(&["record", "gs", "--teacher", "smooth", "--steps", "50", "-q"], p);
    assert!(e.contains("--teacher chooses the OA teacher"), "{e}");
    // Contradictory flags.
    let e =
        fails(&["train", "oa", "--data", "oa.csv", "--scheme", "uniform-q15", "--connection-fraction", "0.5", "-q"], p);
    assert!(e.contains("fully connected"), "{e}");
    let e = fails(&["train", "scm", "--oa-data", "oa.csv", "--gs-data", "oa.csv", "--fill", "module", "-q"], p);
    assert!(e.contains("--fill module needs --speed-source modules"), "{e}");
    let e =
        fails(&["train", "scm", "--oa-data", "oa.csv", "--gs-data", "oa.csv", "--speed-source", "modules", "-q"], p);
    assert!(e.contains("needs --oa-blob and --gs-blob"), "{e}");
    let e = fails(&["train", "scm", "--oa-data", "oa.csv", "--gs-data", "oa.csv", "--oa-blob", "x.blob", "-q"], p);
    assert!(e.contains("only used with --speed-source modules"), "{e}");
    let e = fails(&["train", "oa", "--data", "oa.csv", "--validation", "1.5", "-q"], p);
    assert!(e.contains("--validation 1.5"), "{e}");
    let e = fails(&["train", "oa", "--data", "oa.csv", "--bias", "1", "--bias-fraction", "1.5", "-q"], p);
    assert!(e.contains("--bias-fraction 1.5 is out of range: it must be 0 to 1"), "{e}");
    let e = fails(&["train", "oa", "--data", "oa.csv", "--neurons", "100000", "-q"], p);
    assert!(e.contains("--neurons 100000 is out of range: it must be 1 to 8192"), "{e}");
    // A washout that would overflow a row count is too long, not a crash.
    let out = modrc(&["train", "oa", "--data", "oa.csv", "--washout", "18446744073709551610", "-q"], p);
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{e}");
    assert!(e.contains("too few for a washout of 18446744073709551610") && !e.contains("panicked"), "{e}");
    // No connections: a spectral radius of 0 is an error (it used to hang the eigensolver).
    let e = fails(&["train", "oa", "--data", "oa.csv", "--neurons", "50", "--connection-fraction", "0", "-q"], p);
    assert!(e.contains("spectral radius 0"), "{e}");
    // The bias override reaches the blob's definition.
    let args = ["train", "oa", "--data", "oa.csv", "--neurons", "20", "--washout", "20", "--out", "biased.blob"];
    ok(&[&args[..], &["--bias", "1", "--bias-fraction", "0.5", "-q"]].concat(), p);
    assert!(ok(&["inspect", "biased.blob"], p).contains("bias              1 on a fraction 0.5 of the neurons"));
    // A blob for the wrong module.
    ok(&["train", "oa", "--data", "oa.csv", "--neurons", "20", "--washout", "20", "--out", "oa.blob", "-q"], p);
    let args = ["train", "scm", "--oa-data", "oa.csv", "--gs-data", "oa.csv", "--speed-source", "modules"];
    let e = fails(&[&args[..], &["--oa-blob", "oa.blob", "--gs-blob", "oa.blob", "-q"]].concat(), p);
    assert!(e.contains("oa.blob: blob holds module oa, but gs is needed here"), "{e}");
    let e = fails(&["predict", "--blob", "oa.blob", "--data", "oa.csv", "--out", "o.csv", "--oa-blob", "oa.blob"], p);
    assert!(e.contains("only apply to an S&CM"), "{e}");
    // Corrupt and truncated blobs.
    let blob = std::fs::read(f.file("oa.blob")).unwrap();
    let mut corrupt = blob.clone();
    corrupt[40] ^= 0x10;
    std::fs::write(f.file("corrupt.blob"), &corrupt).unwrap();
    let e = fails(&["inspect", "corrupt.blob"], p);
    assert!(e.contains("corrupt.blob: blob is corrupt: CRC"), "{e}");
    std::fs::write(f.file("short.blob"), &blob[..blob.len() / 2]).unwrap();
    let e = fails(&["export", "short.blob"], p);
    assert!(e.contains("short.blob: blob truncated"), "{e}");
    std::fs::write(f.file("text.blob"), b"hello, world").unwrap();
    let e = fails(&["predict", "--blob", "text.blob", "--data", "oa.csv", "--out", "o.csv"], p);
    assert!(e.contains("bad magic"), "{e}");
    // Nothing half-written was left behind by the failures.
    assert!(!f.file("o.csv").exists());
    // Usage errors exit with 2, others with 1.
    assert_eq!(modrc(&["record", "gs", "--arena", "atlantis", "-q"], p).status.code(), Some(2));
    assert_eq!(modrc(&["inspect", "corrupt.blob"], p).status.code(), Some(1));
}

#[test]
fn predict_splits_where_training_did_and_refuses_a_dataset_the_washout_swallows() {
    let f = Fixture::new();
    let p = f.path();
    ok(&["record", "oa", "--steps", "400", "--seed", "2", "--out", "oa.csv", "-q"], p);
    let train = ["train", "oa", "--data", "oa.csv", "--neurons", "20", "--washout", "50", "--out", "oa.blob"];
    let trained = ok(&[&train[..], &["--validation", "0.5"]].concat(), p);
    assert!(trained.contains("(150 training rows, 200 held out)"), "{trained}");
    let out = ok(&["predict", "--blob", "oa.blob", "--data", "oa.csv", "--out", "pred.csv"], p);
    // Teacher-forced over the training data, predict's two figures are training's.
    let figure = |text: &str, after: &str| text.split(after).nth(1).unwrap()[..6].to_string();
    let (fit, held_out) = (figure(&trained, "NRMSE: train "), figure(&trained, ", validation "));
    assert!(out.contains(&format!("rows 50..200 {fit}, 200.. {held_out}")), "{out}\n{trained}");
    // A header-only dataset and one no longer than the washout leave nothing to predict.
    let csv = std::fs::read_to_string(f.file("oa.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    std::fs::write(f.file("empty.csv"), format!("{}\n", lines[0])).unwrap();
    std::fs::write(f.file("short.csv"), lines[..51].join("\n") + "\n").unwrap();
    for (data, rows) in [("empty.csv", 0), ("short.csv", 50)] {
        let e = fails(&["predict", "--blob", "oa.blob", "--data", data, "--out", "o.csv"], p);
        assert!(e.contains(&format!("{rows} rows leave none after the blob's washout of 50")), "{e}");
    }
    assert!(!f.file("o.csv").exists());
}
