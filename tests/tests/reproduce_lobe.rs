//! End to end: `modrc reproduce --quick --sensors lobe --search wall-gated`, the whole pipeline
//! with lobe sensors instead of the paper's single rays (demonstrations, DAgger rounds and every
//! run) and the switch teacher's search turn gated on a wall (it does not enter the OA modules).
//!
//! With single rays a 2 cm board's tip ahead of the robot, 1–2 cm off its axis, falls between
//! the rays, and the exploring OA recipe's modules collide in Fig. 5a's unseen room on every quick
//! seed (`reproduce_quick.rs`, `docs/oa-teacher.md`). The lobes see such a tip. Like
//! `reproduce_quick.rs` this writes under `CARGO_TARGET_TMPDIR` and holds for pipeline seed 1.

use std::path::{Path, PathBuf};

use clap::Parser;
use serde_json::Value;

fn out_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join("reproduce-quick-lobe")
}

fn results() -> (Value, String) {
    let dir = out_dir();
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.to_str().expect("utf-8 temp dir");
    let cli = modrc_tools::cli::Cli::parse_from([
        "modrc",
        "-q",
        "reproduce",
        "--quick",
        "--sensors",
        "lobe",
        "--search",
        "wall-gated",
        "--out",
        out,
    ]);
    modrc_tools::cli::run(&cli).expect("reproduce --quick --sensors lobe --search wall-gated succeeds");
    let text = std::fs::read_to_string(dir.join("results.json")).expect("results.json written");
    let report = std::fs::read_to_string(dir.join("report.md")).expect("report.md written");
    (serde_json::from_str(&text).expect("results.json is JSON"), report)
}

#[test]
fn with_lobe_sensors_the_exploring_oa_recipe_drives_the_unseen_room_without_collisions() {
    let (r, report) = results();
    assert_eq!(r["sensors"], "lobe");
    assert!(report.contains("not the paper's single rays but lobes"), "report.md names the sensors");
    assert!(!report.contains("falls between the eight single rays"), "no single-ray explanation with lobes");
    assert_eq!(r["search"], "wall-gated");
    assert!(r["fig5a_lobe"].is_null(), "Fig. 5a ran with lobes already");
    assert!(report.contains("`--search wall-gated`"), "report.md names the search turn");
    let rows = r["fig5a_exploring_over_seeds"].as_array().expect("Fig. 5a over recipe seeds");
    let collisions: Vec<u64> = rows.iter().map(|x| x["collisions"].as_u64().expect("a count")).collect();
    let clean = collisions.iter().filter(|&&c| c == 0).count();
    // With single rays none of the 8 quick modules of seed 1 drives without a collision.
    assert!(clean >= 6, "modules without a collision: {clean} of {} ({collisions:?})", rows.len());
    let moved: Vec<f64> = rows.iter().map(|x| x["distance_m"].as_f64().expect("metres")).collect();
    assert!(moved.iter().all(|&d| d > 1.0), "and every module drives: {moved:?}");

    // The blobs record their sensors: `run` takes them from the blobs and refuses others.
    let dir = out_dir();
    let blob = |name: &str| dir.join(name).to_str().expect("utf-8 temp dir").to_owned();
    let (oa, gs, scm) = (blob("oa.blob"), blob("gs.blob"), blob("scm.blob"));
    let run = |extra: &[&str]| {
        let args = ["modrc", "-q", "run", "--controller", "hierarchy", "--oa-blob", &oa, "--gs-blob", &gs];
        let cli =
            modrc_tools::cli::Cli::parse_from([&args[..], &["--scm-blob", &scm, "--steps", "50"], extra].concat());
        modrc_tools::cli::run(&cli)
    };
    run(&[]).expect("the blobs' own sensors");
    run(&["--sensors", "lobe"]).expect("the same, given");
    let e = run(&["--sensors", "single-ray"]).expect_err("other sensors than the blobs'").to_string();
    assert!(e.contains("was trained with --sensors lobe, but --sensors says single-ray"), "{e}");
}
