//! `modrc run` through the binary: metrics, trace and plot files, and its error paths.

use std::process::Command;

fn modrc(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_modrc")).args(args).output().expect("modrc runs")
}

#[test]
fn run_writes_metrics_trace_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = modrc(&[
        "run",
        "--arena",
        "gs-test",
        "--controller",
        "teacher-gs",
        "--steps",
        "1500",
        "--out",
        out,
        "--trace",
        "--plot",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("catches"), "{stdout}");
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("metrics.json")).unwrap()).unwrap();
    assert!(m["catches"].as_u64().unwrap() >= 1, "{m}");
    assert_eq!(m["steps"].as_u64(), Some(1500));
    let trace = std::fs::read_to_string(dir.path().join("trace.csv")).unwrap();
    assert_eq!(trace.lines().count(), 1501);
    assert_eq!(&std::fs::read(dir.path().join("plot.png")).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    assert!(std::fs::read_to_string(dir.path().join("plot.svg")).unwrap().trim_end().ends_with("</svg>"));
}

#[test]
fn run_drives_in_a_seeded_random_room() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["-q", "run", "--arena", "room-3", "--controller", "teacher-oa", "--steps", "300"];
    let o = modrc(&[&args[..], &["--out", dir.path().to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["arena"], "room-3");
    assert!(m["distance_m"].as_f64().unwrap() > 0.3, "{m}");

    // `modrc arena` writes its source; run from that file, the room gives the same metrics.
    let file = dir.path().join("room-3.toml");
    let o = modrc(&["-q", "arena", "room-3", "--out", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let again = dir.path().join("again");
    let o = modrc(&[&args[..3], &[file.to_str().unwrap()], &args[4..], &["--out", again.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m2: serde_json::Value = serde_json::from_slice(&std::fs::read(again.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m, m2);

    let listed = String::from_utf8(modrc(&["arena"]).stdout).unwrap();
    assert!(listed.contains("oa-test") && listed.contains("room-<seed>"), "{listed}");
    let builtin = String::from_utf8(modrc(&["arena", "risky"]).stdout).unwrap();
    assert!(builtin.contains("name = \"risky\""), "{builtin}");
    let o = modrc(&["arena", "room-"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("unknown arena"));
}

#[test]
fn vector_method_stalls_in_the_risky_configuration() {
    let dir = tempfile::tempdir().unwrap();
    let o = modrc(&[
        "-q",
        "run",
        "--arena",
        "risky",
        "--controller",
        "vector-teachers",
        "--steps",
        "1500",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["stalled"].as_bool(), Some(true), "{m}");
    assert_eq!(m["catches"].as_u64(), Some(0));
}

#[test]
fn over_the_wall_follower_the_vector_method_reaches_the_pocket() {
    // docs/oa-teacher.md: a teacher that slips through the pocket's gap takes the vector method with it.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let args = ["-q", "run", "--arena", "risky", "--controller", "vector-teachers", "--teacher", "wall-follower"];
    let o = modrc(&[&args[..], &["--steps", "1500", "--out", out]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("metrics.json")).unwrap()).unwrap();
    assert!(m["catches"].as_u64().unwrap() >= 1, "{m}");
}

#[test]
fn the_switch_teacher_wanders_then_catches_in_the_red_period() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let args = ["-q", "run", "--arena", "hierarchy", "--controller", "teacher-switch", "--steps", "2600"];
    let o = modrc(&[&args[..], &["--out", out]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["controller"].as_str(), Some("teacher-switch"), "{m}");
    let first_catch = m["catch_steps"][0].as_u64().expect("a catch");
    assert!((1164..1880).contains(&first_catch), "caught while red is shown: {m}");
    assert_eq!(m["collisions"].as_u64(), Some(0), "{m}");
    assert_eq!(m["stalled"].as_bool(), Some(false), "{m}");
    // The search share is the switch teacher's own flag, checked before anything runs.
    for (extra, message) in [
        (&["--search-share", "1.5"][..], "--search-share must lie in 0..1"),
        (&["--search-share", "NaN"][..], "--search-share must lie in 0..1"),
        (&["--escape-turn", "301"][..], "--escape-turn must lie in 0..300 steps/s"),
        (&["--escape-turn=-1"][..], "--escape-turn must lie in 0..300 steps/s"),
    ] {
        let o = modrc(&[&args[..], extra].concat());
        assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains(message));
    }
    let o = modrc(&["-q", "run", "--controller", "teacher-oa", "--search-share", "0.2", "--steps", "10"]);
    assert!(String::from_utf8_lossy(&o.stderr)
        .contains("--search, --search-share and --escape-turn go with --controller teacher-switch"));
    // The wall-gated search turn drives another path.
    let gated = dir.path().join("gated");
    let o = modrc(&[&args[..], &["--search", "wall-gated", "--out", gated.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let g: serde_json::Value = serde_json::from_slice(&std::fs::read(gated.join("metrics.json")).unwrap()).unwrap();
    assert_ne!(g["distance_m"], m["distance_m"], "{g}");
}

/// With lobe sensors the switch teacher heads for the red object past obstacle A's corner, which
/// the lobes see; without its escape turn seeking and avoiding cancel to a standstill there.
#[test]
fn the_switch_teachers_escape_turn_is_a_flag() {
    let dir = tempfile::tempdir().unwrap();
    let run = |escape: &str| {
        let out = dir.path().join(format!("escape-{escape}"));
        let o = modrc(&[
            "-q",
            "run",
            "--arena",
            "scenario2",
            "--controller",
            "teacher-switch",
            "--teacher",
            "wall-follower",
            "--sensors",
            "lobe",
            "--search-share",
            "0",
            "--escape-turn",
            escape,
            "--steps",
            "4000",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&std::fs::read(out.join("metrics.json")).unwrap()).unwrap()
    };
    let (with, without) = (run("250"), run("0"));
    assert_eq!(with["stalled"].as_bool(), Some(false), "{with}");
    assert_eq!(without["stalled"].as_bool(), Some(true), "{without}");
}

/// An arena with one 2 cm board seen end-on, its tip 15 cm ahead of the robot and
/// `offset_m` off the robot's axis.
fn board_tip_arena(offset_m: f64) -> String {
    format!(
        "name = \"board-tip\"\n\
         [robot]\nposition = [0.025, {}]\nheading = 3.14159\n\
         [border]\nmin = [-0.8, -0.5]\nmax = [0.8, 0.5]\n\
         [[obstacle]]\nname = \"board\"\ncenter = [-0.3, 0.0]\nsize = [0.35, 0.02]\n",
        -offset_m
    )
}

/// A thin board's tip 1–2 cm off the robot's axis falls between the paper's single rays, so the
/// teachers touch it; the lobe sensors and the forward strip see it, and the same teachers turn
/// away in time.
#[test]
fn lobes_and_a_forward_strip_see_a_boards_tip_that_single_rays_miss() {
    let dir = tempfile::tempdir().unwrap();
    for offset in [0.011, 0.016] {
        let arena = dir.path().join(format!("tip-{offset}.toml"));
        std::fs::write(&arena, board_tip_arena(offset)).unwrap();
        for teacher in ["braitenberg", "wall-follower"] {
            for (sensors, touches) in [("single-ray", true), ("lobe", false), ("front-strip", false)] {
                let out = dir.path().join(format!("{offset}-{teacher}-{sensors}"));
                let o = modrc(&[
                    "-q",
                    "run",
                    "--arena",
                    arena.to_str().unwrap(),
                    "--teacher",
                    teacher,
                    "--steps",
                    "400",
                    "--sensors",
                    sensors,
                    "--out",
                    out.to_str().unwrap(),
                ]);
                assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
                let m: serde_json::Value =
                    serde_json::from_slice(&std::fs::read(out.join("metrics.json")).unwrap()).unwrap();
                let collisions = m["collisions"].as_u64().unwrap();
                assert_eq!(collisions > 0, touches, "{teacher} with {sensors} sensors, offset {offset} m: {m}");
            }
        }
    }
}

#[test]
fn run_rejects_bad_input_with_specific_errors() {
    let cases: [(&[&str], &str); 11] = [
        (&["run", "--controller", "teacher-gs", "--teacher", "smooth"], "--teacher goes with"),
        (&["run", "--sensors", "sonar"], "single-ray, cone, lobe, front-strip"),
        (&["run", "--controller", "teacher-oa", "--blob", "oa.blob"], "--blob goes with --controller module"),
        (&["run", "--controller", "module", "--blob", "oa.blob", "--scm-blob", "s.blob"], "--scm-blob goes with"),
        (&["run", "--controller", "teacher-oa", "--oa-blob", "gs.blob"], "--oa-blob goes with --controller hierarchy"),
        (&["run", "--arena", "nowhere"], "nowhere"),
        (&["run", "--arena", "room-x"], "room-<seed>"),
        (&["run", "--controller", "module"], "--blob"),
        (
            &[
                "run",
                "--controller",
                "hierarchy",
                "--oa-blob",
                "/nonexistent/oa.blob",
                "--gs-blob",
                "x",
                "--scm-blob",
                "y",
            ],
            "oa.blob",
        ),
        (&["run", "--trace"], "--out"),
        (&["reproduce", "--search", "sideways"], "constant, wall-gated"),
    ];
    for (args, needle) in cases {
        let o = modrc(args);
        assert!(!o.status.success(), "{args:?} should fail");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // At least 20 seeds; at most 1000, below the selection runs' seeds.
    for seeds in ["5", "1001"] {
        let o = modrc(&["reproduce", "--seeds", seeds]);
        assert!(!o.status.success());
        assert!(String::from_utf8_lossy(&o.stderr).contains("20..=1000"), "--seeds {seeds}");
    }
}

#[test]
fn arena_and_plot_failures_are_named_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "name = \"bad\"\nwalls = [[\n").unwrap();
    let o = modrc(&["-q", "run", "--arena", bad.to_str().unwrap(), "--steps", "10"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains(&format!("error: arena {}: ", bad.display())) && !err.contains("simulation"), "{err}");
    // A directory where the plot goes: the plot cannot be written, and says so.
    let out = dir.path().join("out");
    std::fs::create_dir_all(out.join("plot.svg")).unwrap();
    let o = modrc(&["-q", "run", "--steps", "20", "--out", out.to_str().unwrap(), "--plot"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains(&format!("error: plot: cannot write {}", out.join("plot.svg").display())), "{err}");
}

#[test]
fn an_output_directory_that_is_a_file_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("afile");
    std::fs::write(&file, "x").unwrap();
    let f = file.to_str().unwrap();
    for args in [&["-q", "run", "--steps", "10", "--out", f][..], &["-q", "reproduce", "--quick", "--out", f]] {
        let o = modrc(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(&format!("--out must be a directory: {f} is a file")), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
}
