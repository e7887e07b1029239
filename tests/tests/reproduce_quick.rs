//! End to end: `modrc reproduce --quick` through the command line's parser and dispatcher, then
//! what the paper shows, asserted on its `results.json`, and every plot decoded.
//!
//! The reproduction runs once per test binary (a `OnceLock`); each test reads its results. It
//! writes into `target/tmp/reproduce-quick/` (Cargo's `CARGO_TARGET_TMPDIR`), replaced on every
//! run, so the last run's report and plots stay there to look at and nothing is left in `/tmp`.
//!
//! The checks hold for pipeline seed 1, the default. `MODRC_E2E_SEED=N` runs them on another
//! pipeline seed; at quick size some fail there (`docs/placements.md` lists which on seeds 1–10).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use clap::Parser;
use modrc_core::recurrent::SeededQ15;
use modrc_core::{Esn, Hierarchy, ModuleKind};
use modrc_sim::{builtin, Simulation};
use modrc_tools::{DynEsn, DynHierarchy};
use serde_json::Value;

struct Run {
    dir: PathBuf,
    results: Value,
}

fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("reproduce-quick");
        let _ = std::fs::remove_dir_all(&dir);
        let mut args = vec!["modrc", "--quiet", "reproduce", "--quick", "--out", dir.to_str().expect("utf-8 temp dir")];
        // Unset, the command line's default seed runs.
        let seed = std::env::var("MODRC_E2E_SEED").ok();
        args.extend(seed.iter().flat_map(|s| ["--seed", s.as_str()]));
        let cli = modrc_tools::cli::Cli::parse_from(args);
        modrc_tools::cli::run(&cli).expect("reproduce --quick succeeds");
        let text = std::fs::read_to_string(dir.join("results.json")).expect("results.json written");
        let results = serde_json::from_str(&text).expect("results.json is JSON");
        Run { dir, results }
    })
}

fn f(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for p in path {
        x = &x[*p];
    }
    x.as_f64().unwrap_or_else(|| panic!("{path:?} is not a number: {x}"))
}

fn png_decodes(path: &Path) {
    let file = std::fs::File::open(path).unwrap();
    let mut reader = png::Decoder::new(file).read_info().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(info.width >= 400 && info.height >= 300, "{}: {}×{}", path.display(), info.width, info.height);
    // Not a blank image: some pixels are dark (lines, text).
    assert!(buf.iter().any(|&b| b < 100), "{} is blank", path.display());
}

fn svg_is_well_formed(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.trim_start().starts_with("<svg") || text.trim_start().starts_with("<?xml"), "{}", path.display());
    assert!(text.trim_end().ends_with("</svg>"), "{} is truncated", path.display());
    assert!(
        text.contains("<path") || text.contains("<polyline") || text.contains("<line"),
        "{} draws nothing",
        path.display()
    );
}

#[test]
fn writes_results_report_and_valid_plots() {
    let r = run();
    let plots = r.results["plots"].as_array().expect("plot list");
    assert!(plots.len() >= 20, "every figure as PNG and SVG: {plots:?}");
    for p in plots {
        let path = r.dir.join(p.as_str().unwrap());
        match path.extension().and_then(|e| e.to_str()) {
            Some("png") => png_decodes(&path),
            Some("svg") => svg_is_well_formed(&path),
            other => panic!("unexpected plot type {other:?}"),
        }
    }
    let blobs: Vec<&str> =
        r.results["blobs"].as_array().expect("blob list").iter().filter_map(|b| b.as_str()).collect();
    assert_eq!(blobs, ["oa.blob", "gs.blob", "scm.blob"]);
    for (blob, kind) in
        blobs.iter().zip([ModuleKind::ObstacleAvoidance, ModuleKind::GoalSeeking, ModuleKind::SwitchCombination])
    {
        let bytes = std::fs::read(r.dir.join(blob)).unwrap();
        DynEsn::from_blob_kind(&bytes, kind).unwrap_or_else(|e| panic!("{blob}: {e}"));
    }
    let report = std::fs::read_to_string(r.dir.join("report.md")).unwrap();
    for heading in [
        "Fig. 5a",
        "exploring OA recipe",
        "Fig. 5b",
        "Fig. 7 protocol",
        "Ablation",
        "Fig. 8",
        "Table I",
        "Fig. 10b",
        "firmware's hierarchy",
        "Unseen rooms",
    ] {
        assert!(report.contains(heading), "report.md lacks {heading}");
    }
    assert!(report.contains("4m 11s") && report.contains("9m 38s"), "the paper's Table I is quoted");
    assert!(r.results["seeds"].as_u64().unwrap() >= 20);
    let seed = std::env::var("MODRC_E2E_SEED").map_or(Some(1), |s| s.parse().ok());
    assert_eq!(r.results["pipeline_seed"].as_u64(), seed, "the command line's default `--seed`, or the one given");
    let seed = seed.expect("MODRC_E2E_SEED is a seed");
    assert!(report.contains(&format!("from pipeline seed {seed} ")), "report.md names its pipeline seed");
    assert_eq!(
        (&r.results["sensors"], &r.results["search"]),
        (&"single-ray".into(), &"constant".into()),
        "the defaults"
    );
    assert!(!report.contains("**Search turn**"), "the default search turn needs no paragraph");
    // No temporary files left behind.
    for entry in std::fs::read_dir(&r.dir).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        assert!(!name.starts_with('.'), "temporary file left: {name}");
    }
}

/// Holds on quick seed 1; on 9 of the quick seeds 1–10 the module collides (`docs/placements.md`),
/// and the paper-size module collides on seed 1 (README: Fig. 5a still collides).
#[test]
fn learned_oa_drives_4000_steps_in_the_unseen_room_without_collisions() {
    let runs = run().results["fig5a"].as_array().unwrap();
    assert!(runs.len() >= 3, "several start poses");
    for m in runs {
        assert_eq!(f(m, &["steps"]), 4000.0);
        assert_eq!(f(m, &["collisions"]), 0.0, "{m}");
    }
}

/// The distance clause holds on quick seed 1 and fails on 8 of the quick seeds 1–10: there the
/// paper's recipe does not stall either (19–21 m against 24 m on seeds 2–4; `docs/placements.md`).
#[test]
fn exploring_oa_recipe_keeps_moving_in_the_unseen_room() {
    let r = &run().results;
    let runs = r["fig5a_exploring"].as_array().unwrap();
    assert_eq!(runs.len(), r["fig5a"].as_array().unwrap().len(), "the same starts as Fig. 5a");
    for m in runs {
        assert_eq!(f(m, &["steps"]), 4000.0);
        assert_eq!(f(m, &["stalled_steps"]), 0.0, "{m}");
    }
    let distance = |k: &str| r[k].as_array().unwrap().iter().map(|m| f(m, &["distance_m"])).sum::<f64>();
    assert!(distance("fig5a_exploring") > 2.0 * distance("fig5a"), "explores more than the paper's recipe");
}

#[test]
fn fig5a_collisions_are_counted_by_the_unseen_rooms_obstacles() {
    let r = &run().results;
    let oa_test = builtin::arena("oa-test").unwrap();
    let named_in_oa_test = |name: &str| oa_test.objects.iter().any(|o| o.name == name);
    let thin_boards = r["fig5a_thin_boards"].as_array().unwrap();
    assert_eq!(thin_boards.len(), 2, "oa-test's two 2 cm boards: {thin_boards:?}");
    assert!(thin_boards.iter().all(|b| named_in_oa_test(b.as_str().unwrap())), "{thin_boards:?}");
    for (runs, touched) in [("fig5a", "fig5a_touched"), ("fig5a_exploring", "fig5a_exploring_touched")] {
        let total: f64 = r[runs].as_array().unwrap().iter().map(|m| f(m, &["collisions"])).sum();
        let by_obstacle = r[touched].as_object().unwrap();
        assert_eq!(by_obstacle.values().map(|v| v.as_f64().unwrap()).sum::<f64>(), total, "{touched}");
        for name in by_obstacle.keys() {
            assert!(name == "wall" || named_in_oa_test(name), "{touched}: {name}");
        }
    }
}

#[test]
fn fig5a_exploring_recipe_is_run_again_with_other_seeds_and_reported() {
    use modrc_tools::experiments::pipeline::EXPLORING_RECIPE_SEEDS_FROM;
    use modrc_tools::experiments::reproduce::FIG5A_RECIPE_SEEDS;
    let r = &run().results;
    let rows = r["fig5a_exploring_over_seeds"].as_array().unwrap();
    assert_eq!(rows.len(), FIG5A_RECIPE_SEEDS);
    let seeds: std::collections::BTreeSet<u64> = rows.iter().map(|x| x["seed"].as_u64().unwrap()).collect();
    assert_eq!(seeds.len(), rows.len(), "distinct seeds: {seeds:?}");
    assert!(seeds.iter().all(|&s| s > EXPLORING_RECIPE_SEEDS_FROM), "away from the pipeline seeds: {seeds:?}");
    let distances: Vec<f64> = rows.iter().map(|x| f(x, &["distance_m"])).collect();
    assert!(distances.iter().all(|&d| d > 1.0), "every module drives: {distances:?}");
    assert!(distances.windows(2).any(|w| w[0] != w[1]), "different seeds, different modules: {distances:?}");
    let listed: Vec<String> = rows.iter().map(|x| f(x, &["collisions"]).to_string()).collect();
    let report = std::fs::read_to_string(run().dir.join("report.md")).unwrap();
    assert!(report.contains(&format!("collide {} times", listed.join(", "))), "report.md lists {listed:?}");
}

/// Fig. 5a again with lobe sensors, which see a 2 cm board's tip: both recipes recorded, trained
/// and run with them. On quick seed 1 the two modules still touch a board or the small box (6 and
/// 5 times; 0 and 0 at paper size, README), but the exploring recipe's modules of the other seeds
/// drive clean in 7 of 8 (0 of 8 with single rays).
#[test]
fn fig5a_runs_again_with_lobe_sensors_that_see_a_boards_tip() {
    let r = &run().results;
    let lobe = &r["fig5a_lobe"];
    assert_eq!(lobe["sensors"], "lobe");
    let oa_test = builtin::arena("oa-test").unwrap();
    for (runs, touched) in [("paper", "paper_touched"), ("exploring", "exploring_touched")] {
        let runs = lobe[runs].as_array().unwrap();
        assert_eq!(runs.len(), r["fig5a"].as_array().unwrap().len(), "Fig. 5a's starts");
        assert!(runs.iter().all(|m| f(m, &["steps"]) == 4000.0 && f(m, &["distance_m"]) > 1.0), "{runs:?}");
        let total: f64 = runs.iter().map(|m| f(m, &["collisions"])).sum();
        let by_obstacle = lobe[touched].as_object().unwrap();
        assert_eq!(by_obstacle.values().map(|v| v.as_f64().unwrap()).sum::<f64>(), total, "{touched}");
        assert!(by_obstacle.keys().all(|n| n == "wall" || oa_test.objects.iter().any(|o| &o.name == n)));
    }
    let clean = |rows: &Value| rows.as_array().unwrap().iter().filter(|x| f(x, &["collisions"]) == 0.0).count();
    let (with_lobes, own) = (clean(&lobe["exploring_over_seeds"]), clean(&r["fig5a_exploring_over_seeds"]));
    assert!(with_lobes >= 6 && with_lobes > own, "modules without a collision: {with_lobes} with lobes, {own} without");
    let report = std::fs::read_to_string(run().dir.join("report.md")).unwrap();
    assert!(report.contains("The same with lobe sensors") && report.contains("fig5a_oa_lobe.png"));
}

/// Fig. 5a again for the exploring recipe with other inputs, on the same demonstrations as the
/// exploring recipe's rows: readings mapped at the wall follower's follow gate, input weights of
/// ±0.02 instead of ±0.1, and both. On quick seed 1 the module with both drives its 4 starts clean
/// (3 collisions with the paper's inputs), and so do 5 of its 8 modules of other seeds (0 of 8;
/// the map alone 3 of 8, the small weights alone 0 of 8).
#[test]
fn fig5a_runs_again_with_other_inputs() {
    use modrc_core::normalise::InputMap;
    let r = &run().results;
    let rows = r["fig5a_inputs"].as_array().unwrap();
    let inputs: Vec<(Value, f64)> = rows.iter().map(|x| (x["input_map"].clone(), f(x, &["input_magnitude"]))).collect();
    let (gate, linear) =
        (serde_json::to_value(InputMap::WALL_FOLLOWER_GATE).unwrap(), serde_json::to_value(InputMap::Linear).unwrap());
    let (paper, small) = (0.1, 0.02);
    assert_eq!(inputs, [(gate.clone(), paper), (linear, small), (gate, small)]);

    let collisions = |runs: &Value| runs.as_array().unwrap().iter().map(|m| f(m, &["collisions"])).sum::<f64>();
    let raw_rows = r["fig5a_exploring_over_seeds"].as_array().unwrap();
    for x in rows {
        let runs = x["exploring"].as_array().unwrap();
        assert_eq!(runs.len(), r["fig5a_exploring"].as_array().unwrap().len(), "Fig. 5a's starts");
        assert!(runs.iter().all(|m| f(m, &["steps"]) == 4000.0 && f(m, &["distance_m"]) > 1.0), "{runs:?}");
        let by_obstacle = x["exploring_touched"].as_object().unwrap();
        assert_eq!(by_obstacle.values().map(|v| v.as_f64().unwrap()).sum::<f64>(), collisions(&x["exploring"]));
        let over = x["exploring_over_seeds"].as_array().unwrap();
        assert_eq!(over.len(), raw_rows.len());
        for (m, raw) in over.iter().zip(raw_rows) {
            assert_eq!(m["seed"], raw["seed"], "the same demonstrations");
            assert_ne!(f(m, &["distance_m"]), f(raw, &["distance_m"]), "other inputs, another module: {m}");
        }
    }

    let both = &rows[2];
    assert_eq!(collisions(&both["exploring"]), 0.0, "{}", both["exploring"]);
    assert!(collisions(&r["fig5a_exploring"]) > 0.0, "the paper's inputs collide on quick seed 1");
    let clean = |rows: &Value| rows.as_array().unwrap().iter().filter(|x| f(x, &["collisions"]) == 0.0).count();
    let clean_with = |k: usize| clean(&rows[k]["exploring_over_seeds"]);
    let raw = clean(&r["fig5a_exploring_over_seeds"]);
    assert!(
        clean_with(2) > clean_with(0).max(clean_with(1)).max(raw),
        "clean: {:?}",
        [raw, clean_with(0), clean_with(1), clean_with(2)]
    );

    let report = std::fs::read_to_string(run().dir.join("report.md")).unwrap();
    assert!(report.contains("### The same with other inputs"), "the report's section");
    assert!(report.contains("As in the paper's Fig. 5a: with both changes"), "and its verdict");
    for plot in ["fig5a_oa_follow_gate", "fig5a_oa_small_weights", "fig5a_oa_follow_gate_small_weights"] {
        assert!(run().dir.join(format!("{plot}.png")).exists(), "{plot}.png");
    }
    assert!(report.contains("fig5a_oa_follow_gate_small_weights.png"));
}

#[test]
fn learned_gs_catches_the_four_successive_targets() {
    let m = &run().results["fig5b"];
    assert!(f(m, &["catches"]) >= 4.0, "{m}");
}

#[test]
fn default_hierarchy_catches_avoids_keeps_moving_and_switches() {
    let r = &run().results;
    let fig8 = &r["fig8"];
    assert!(f(fig8, &["catches"]) >= 1.0, "catches in the red period: {fig8}");
    assert_eq!(f(fig8, &["collisions"]), 0.0);
    let seeds = r["red_period_over_seeds"].as_array().unwrap();
    let n = seeds.len() as f64;
    let caught = seeds.iter().filter(|p| f(p, &["catches"]) >= 1.0).count() as f64;
    let collisions: f64 = seeds.iter().map(|p| f(p, &["collisions"])).sum();
    // Keeps moving outside the red period: no stall, travels.
    let moving = seeds
        .iter()
        .filter(|p| {
            ["before", "after"].iter().all(|ph| f(p, &[ph, "stalled_steps"]) == 0.0 && f(p, &[ph, "distance_m"]) > 0.3)
        })
        .count() as f64;
    assert!(caught / n >= 0.9, "caught in {caught}/{n} red periods");
    assert!(moving / n >= 0.9, "kept moving in {moving}/{n}");
    // Avoids obstacles: contacts begun (a brushed corner counts) over the red-period runs and
    // both Table I scenarios. Over quick pipeline seeds 0–4 the default has 0.00–0.33 per run; the
    // switch teacher it imitates brushes 0.15 per run in the same runs (a corner between two rays).
    // The red-gated default before it had 5.3 per run in scenario 2.
    let t = &r["table1"];
    let scenario_collisions: f64 =
        ["rc_s1", "rc_s2"].iter().map(|s| f(t, &[s, "collisions", "mean"]) * f(t, &[s, "success", "trials"])).sum();
    let runs = n + ["rc_s1", "rc_s2"].iter().map(|s| f(t, &[s, "success", "trials"])).sum::<f64>();
    let per_run = (collisions + scenario_collisions) / runs;
    assert!(per_run <= 0.4, "{per_run:.2} collisions per run ({collisions} in {n} red-period runs)");
    // Switches: the S&CM follows GS more while the red object is there than before it appears.
    let during = seeds.iter().map(|p| f(p, &["during", "gs_fraction"])).sum::<f64>() / n;
    let before = seeds.iter().map(|p| f(p, &["before", "gs_fraction"])).sum::<f64>() / n;
    assert!(during > before, "GS-like fraction before {before:.2}, during {during:.2}");
}

#[test]
fn the_red_period_is_run_again_from_other_start_times() {
    let r = run();
    let s = &r.results["red_period_starts"];
    let starts: Vec<f64> = s["starts"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let paper = &r.results["red_period_over_seeds"].as_array().unwrap();
    assert_eq!(starts.len(), paper.len());
    assert!(starts.windows(2).all(|w| w[1] > w[0]), "{starts:?}");
    assert!(starts.last().unwrap() - starts[0] >= 1800.0, "one loop of the room: {starts:?}");
    let at_paper = starts.iter().position(|&s| s == 1164.0).expect("the paper's start is one of them");
    for who in ["rc", "switch_teacher"] {
        let runs = s[who].as_array().unwrap();
        assert_eq!(runs.len(), starts.len());
        for (p, start) in runs.iter().zip(&starts) {
            // Each run's red period began at its start, lasted the paper's 716 steps, and was followed
            // by as many steps as the paper's.
            assert_eq!(f(p, &["before", "steps"]), *start, "{who}: {p}");
            assert_eq!(f(p, &["during", "steps"]), 716.0, "{who}: {p}");
            assert_eq!(f(p, &["after", "steps"]), f(&paper[0], &["after", "steps"]), "{who}: {p}");
        }
    }
    // The run that starts where the paper's does is the paper's run of that seed, bit for bit.
    assert_eq!(s["rc"][at_paper], paper[at_paper]);
    assert_eq!(s["switch_teacher"][at_paper], r.results["switch_teacher_red_period"][at_paper]);
    let report = std::fs::read_to_string(r.dir.join("report.md")).unwrap();
    assert!(report.contains("**When the red period starts elsewhere.**"), "the report says it");
}

#[test]
fn hierarchy_does_not_stall_in_the_risky_configuration_where_the_vector_method_does() {
    let risky = &run().results["risky"];
    let stalled = |k: &str| risky[k].as_array().unwrap().iter().filter(|m| m["stalled"].as_bool().unwrap()).count();
    let n = risky["rc"].as_array().unwrap().len();
    assert!(stalled("vector") * 10 >= n * 9, "vector method stalls: {}/{n}", stalled("vector"));
    let short = |k: &str| {
        risky[k].as_array().unwrap().iter().filter(|m| m["stalled_before_first_catch"].as_bool().unwrap()).count()
    };
    assert!(short("vector") * 10 >= n * 9, "the vector method stalls short of the target: {}/{n}", short("vector"));
    assert!(stalled("rc") * 10 <= n, "hierarchy stalls in {}/{n}", stalled("rc"));
}

#[test]
fn in_unseen_rooms_the_hierarchy_finds_the_red_object_where_the_vector_method_stalls() {
    let u = &run().results["unseen_rooms"];
    let rooms = f(u, &["rooms"]);
    assert!(rooms >= 20.0);
    let s = |k: &str| &u[k]["summary"];
    let rate = |k: &str| f(s(k), &["success", "successes"]) / f(s(k), &["success", "trials"]);
    assert_eq!(f(s("rc"), &["success", "trials"]), rooms);
    assert_eq!(u["rc"]["runs"].as_array().unwrap().len() as f64, rooms);
    assert!(rate("rc") >= 0.9, "the hierarchy reached the red object in {} rooms", s("rc")["success"]);
    assert_eq!(f(s("rc"), &["stalled_runs"]), 0.0, "{}", s("rc"));
    assert!(f(s("rc"), &["collisions", "mean"]) <= 0.5, "{}", s("rc")["collisions"]);
    assert!(rate("vector") < rate("rc"), "vector method {} vs hierarchy", s("vector")["success"]);
    assert!(f(s("vector"), &["stalled_runs"]) >= 0.25 * rooms, "{}", s("vector"));
    // Fig. 5a's test in every room: the shipped OA module keeps moving.
    let oa = u["oa_module"].as_array().unwrap();
    assert_eq!(oa.len() as f64, rooms);
    for m in oa {
        assert_eq!(f(m, &["steps"]), 4000.0);
        assert!(!m["stalled"].as_bool().unwrap(), "{m}");
    }
}

#[test]
fn table_1_rc_reaches_the_target_in_both_scenarios() {
    let t = &run().results["table1"];
    for s in ["rc_s1", "rc_s2"] {
        let rate = f(t, &[s, "success", "successes"]) / f(t, &[s, "success", "trials"]);
        assert!(rate >= 0.95, "{s}: {rate}");
    }
}

#[test]
fn table_1_vector_method_much_slower_or_failing_in_scenario_2() {
    let t = &run().results["table1"];
    let v = f(t, &["vector_s2", "success", "successes"]);
    let rc = f(t, &["rc_s2", "success", "successes"]);
    let slower =
        t["vector_s2"]["time_s"]["mean"].as_f64().is_none_or(|tv| tv > 1.5 * f(t, &["rc_s2", "time_s", "mean"]));
    assert!(v < rc || slower, "vector {v} vs RC {rc} successes");
}

#[test]
fn table_1_vector_method_faster_in_scenario_1() {
    // Quick seed 1: 30.1 s against 34.1 s (quick seeds 0–4: faster on 4, a tie at 30.1 / 29.7 s on
    // seed 3). At paper size (seed 1) the vector method leads here by 1.1 s, 95% interval 0.4 to
    // 1.8 s: beyond chance but far below the paper's factor of two. Over the room the vector method
    // is the faster, as table_1_vector_method_faster_over_scenario_1s_room checks.
    let t = &run().results["table1"];
    let (vector, rc) = (f(t, &["vector_s1", "time_s", "mean"]), f(t, &["rc_s1", "time_s", "mean"]));
    assert!(vector < rc, "scenario 1: the vector method in {vector:.1} s, the RC method in {rc:.1} s");
    // Beyond chance, pairing the runs that share a seed: quick seed 1's difference is −4.0 s, its
    // 95% interval −6.8 to −1.2 s (though the RC method is the faster on 11 of the 20 seeds).
    let high = t["vector_vs_rc_s1"]["difference_ci95_s"][1].as_f64().expect("an interval over 20 seeds");
    assert!(high < 0.0, "the vector method's lead, seed by seed, may be chance: its interval reaches {high:+.1} s");
}

#[test]
fn scenario_1_runs_again_with_the_object_around_the_room_and_its_own_row_is_table_1s() {
    let r = &run().results;
    let rows = r["scenario1_placements"].as_array().expect("a list of placements");
    assert_eq!(rows.len(), 6);
    let t = &r["table1"];
    let own = &rows[2];
    for (row, table) in [
        ("rc", "rc_s1"),
        ("vector", "vector_s1"),
        ("switch_teacher", "switch_teacher_s1"),
        ("vector_vs_rc", "vector_vs_rc_s1"),
    ] {
        assert_eq!(own[row], t[table], "scenario 1's own placement reruns Table I's {table}");
    }
    let seeds = f(r, &["seeds"]);
    let mut places = Vec::new();
    for p in rows {
        for who in ["rc", "vector", "switch_teacher"] {
            assert_eq!(f(p, &[who, "success", "trials"]), seeds, "{p}");
        }
        // The seed-by-seed comparison pairs the same runs the two summaries count.
        let paired = &p["vector_vs_rc"];
        assert_eq!(f(paired, &["seeds"]), seeds, "{p}");
        assert!(f(paired, &["a_faster"]) + f(paired, &["b_faster"]) <= seeds, "{p}");
        let both = f(paired, &["difference_s", "count"]);
        assert!(both <= f(p, &["rc", "success", "successes"]).min(f(p, &["vector", "success", "successes"])), "{p}");
        assert!((0.0..=1.0).contains(&f(paired, &["sign_test_p"])), "{p}");
        if both >= 2.0 {
            let ci = paired["difference_ci95_s"].as_array().expect("low, high");
            let (low, high) = (ci[0].as_f64().expect("low"), ci[1].as_f64().expect("high"));
            assert!(low <= f(paired, &["difference_s", "mean"]) && f(paired, &["difference_s", "mean"]) <= high, "{p}");
        }
        let at = p["object_m"].as_array().expect("x, y");
        places.push((at[0].as_f64().expect("x"), at[1].as_f64().expect("y")));
        assert!(f(p, &["bearing_deg"]).abs() <= 180.0);
    }
    places.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    places.dedup();
    assert_eq!(places.len(), 6, "six different places");
    assert!(rows.iter().any(|p| f(p, &["bearing_deg"]).abs() > 90.0), "some placement lies behind the start");
    assert!(rows.iter().any(|p| f(p, &["bearing_deg"]).abs() < 49.75), "and some in view");
    let report = std::fs::read_to_string(run().dir.join("report.md")).expect("report.md");
    assert!(report.contains("Scenario 1 with the object elsewhere"));
    assert!(report.contains("placements and the RC method in"));
}

/// A reach summary's mean time, seconds; infinite if no run reached the object (JSON `null`).
fn mean_time(summary: &Value) -> f64 {
    summary["time_s"]["mean"].as_f64().unwrap_or(f64::INFINITY)
}

#[test]
fn table_1_vector_method_faster_over_scenario_1s_room() {
    // report.md's rules: faster by a tenth or more of the mean time, and reaching the object as often.
    let rows = run().results["scenario1_placements"].as_array().expect("a list of placements").clone();
    let wins = |p: &Value, a: &str, b: &str| {
        f(p, &[a, "success", "successes"]) >= f(p, &[b, "success", "successes"])
            && mean_time(&p[a]) < 0.9 * mean_time(&p[b])
    };
    let vector = rows.iter().filter(|p| wins(p, "vector", "rc")).count();
    let rc = rows.iter().filter(|p| wins(p, "rc", "vector")).count();
    assert!(vector > rc, "the vector method is the faster in {vector} placements, the RC method in {rc}");
    // And seed by seed: the paired 95% interval of (vector − RC) wholly below or above 0. At quick
    // seed 1 the vector method leads so in 5 placements, the RC method in 1 (ahead, by 0.3 s).
    let interval = |p: &Value, end: usize| p["vector_vs_rc"]["difference_ci95_s"][end].as_f64().unwrap_or(f64::NAN);
    let as_often =
        |p: &Value, a: &str, b: &str| f(p, &[a, "success", "successes"]) >= f(p, &[b, "success", "successes"]);
    let vector = rows.iter().filter(|p| as_often(p, "vector", "rc") && interval(p, 1) < 0.0).count();
    let rc = rows.iter().filter(|p| as_often(p, "rc", "vector") && interval(p, 0) > 0.0).count();
    assert!(
        vector > rc,
        "beyond chance, the vector method is the faster in {vector} placements, the RC method in {rc}"
    );
    let report = std::fs::read_to_string(run().dir.join("report.md")).expect("report.md");
    assert!(
        report.contains(&format!("the vector method in {vector} and the RC method in {rc};")),
        "report.md counts them"
    );
}

/// The row `reproduce` ships: the highest score, of equal scores the first (`max_by` keeps the
/// last, hence `rev`).
fn best_row(rows: &[Value]) -> &Value {
    rows.iter().rev().max_by(|a, b| f(a, &["score"]).total_cmp(&f(b, &["score"]))).expect("some rows")
}

/// The quick sizes, as the firmware's statically sized types (`firmware-template/src/blobs.rs` at
/// the paper's sizes).
const QUICK_NEURONS: [usize; 3] = [100, 80, 150];
type QuickFirmware = Hierarchy<100, 80, 150, SeededQ15<100>, SeededQ15<80>, SeededQ15<150>>;

/// A blob decoded as the firmware decodes it, into a statically sized module.
fn robot_module<const I: usize, const N: usize>(bytes: &[u8], kind: ModuleKind) -> Esn<I, N, 2, SeededQ15<N>> {
    Esn::from_blob(bytes, kind).unwrap_or_else(|e| panic!("{kind}: {e}"))
}

#[test]
fn the_firmware_hierarchy_works_and_runs_bit_for_bit_as_on_the_host() {
    let r = run();
    let sizes = &r.results["scale"]["sizes"];
    let neurons = ["oa_neurons", "gs_neurons", "scm_neurons"].map(|k| f(sizes, &[k]) as usize);
    assert_eq!(neurons, QUICK_NEURONS, "the quick sizes changed: update QuickFirmware");
    let blobs: Vec<Vec<u8>> = r.results["firmware_blobs"]
        .as_array()
        .expect("firmware blob list")
        .iter()
        .map(|b| std::fs::read(r.dir.join(b.as_str().unwrap())).unwrap())
        .collect();
    let [oa, gs, scm] = &blobs[..] else { panic!("three firmware blobs") };
    let mut robot: QuickFirmware = Hierarchy::new(
        robot_module(oa, ModuleKind::ObstacleAvoidance),
        robot_module(gs, ModuleKind::GoalSeeking),
        robot_module(scm, ModuleKind::SwitchCombination),
    );
    let dyn_of = |bytes: &[u8], kind| DynEsn::from_blob_kind(bytes, kind).unwrap();
    let mut host = DynHierarchy::new(
        dyn_of(oa, ModuleKind::ObstacleAvoidance),
        dyn_of(gs, ModuleKind::GoalSeeking),
        dyn_of(scm, ModuleKind::SwitchCombination),
    )
    .unwrap();
    // The host drives scenario 1 (red in view, then a catch); the robot's types see every reading.
    let mut sim = Simulation::new(&builtin::arena("scenario1").unwrap(), 0);
    for step in 0..600 {
        let observation = sim.observe();
        let (h, c) = (host.step(&observation).unwrap(), robot.step(&observation).unwrap());
        for (a, b) in [(h.oa, c.oa), (h.gs, c.gs), (h.scm, c.scm)] {
            assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits), "step {step}: host {a:?}, robot {b:?}");
        }
        sim.step(h.wheel_speeds());
    }
    // It is the best of the firmware's round (of equal scores the first), and it works on the
    // reported seeds, which the round did not see.
    let round = r.results["firmware_round"].as_array().expect("firmware round");
    let best = best_row(round);
    let row = &r.results["firmware"];
    assert_eq!(row["variant"], best["variant"]);
    assert_ne!(row, best, "run again on other seeds");
    assert!(round.iter().all(|x| x["variant"]["q15"] == true), "every candidate has the firmware's weights");
    let rate = |k: &[&str]| f(row, &[k, &["successes"]].concat()) / f(row, &[k, &["trials"]].concat());
    assert!(rate(&["caught"]) >= 0.9, "red period: {}", row["caught"]);
    for s in ["scenario1", "scenario2"] {
        assert!(rate(&[s, "success"]) >= 0.95, "{s}: {}", row[s]["success"]);
    }
    assert!(f(row, &["risky", "stalled_runs"]) * 10.0 <= f(row, &["risky", "success", "trials"]), "{}", row["risky"]);
}

#[test]
fn the_ablation_runs_every_variant_everywhere_and_ships_the_best_construction() {
    let r = &run().results;
    let seeds = r["seeds"].as_u64().unwrap();
    let rows = r["ablation"].as_array().expect("ablation rows");
    for row in rows {
        for experiment in [
            &row["caught"],
            &row["caught_from_starts"],
            &row["scenario1"]["success"],
            &row["scenario2"]["success"],
            &row["risky"]["success"],
            &row["rooms"]["success"],
        ] {
            assert_eq!(experiment["trials"].as_u64(), Some(seeds), "{}: {experiment}", row["variant"]["name"]);
        }
    }
    let constructions: Vec<&str> = rows.iter().filter_map(|x| x["variant"]["construction"].as_str()).collect();
    for c in ["fig7", "red-gated", "demonstrated"] {
        assert!(constructions.contains(&c), "the ablation tries the {c} construction: {constructions:?}");
    }
    let layers: Vec<&str> = rows.iter().filter_map(|x| x["variant"]["oa_recipe"].as_str()).collect();
    for l in ["paper", "exploring"] {
        assert!(layers.contains(&l), "the ablation tries the {l} first layer: {layers:?}");
    }
    let best = best_row(rows);
    let shipped = &r["default_variant"];
    for choice in [
        "oa_recipe",
        "dagger_rounds",
        "construction",
        "fill",
        "speeds_from_modules",
        "feedback_noise",
        "input_noise",
        "direct_inputs",
    ] {
        assert_eq!(shipped[choice], best["variant"][choice], "the default takes the best row's {choice}");
    }
    // At quick size the ablation runs at the shipped size, so the shipped S&CM is the best row's
    // own trained network (reused, not trained again): the same training figures, bit for bit.
    let trainings = r["training"].as_array().expect("training summaries");
    let default = trainings.iter().find(|t| t["module"] == "scm (default)").expect("the default S&CM's training");
    for figure in ["neurons", "nrmse_train", "nrmse_validation", "nrmse_free_run", "ridge", "speed_inputs_nrmse"] {
        assert_eq!(default[figure], best["training"][figure], "the shipped S&CM is the best row's: {figure}");
    }
}
