//! Where does the shipped first layer's OA module collide in the unseen room, and could any
//! teacher on the paper's sensors avoid it there?
//!
//! For each pipeline seed this records and trains the exploring OA module exactly as `reproduce`
//! does at the paper's size (`record_exploring_oa`, `train_exploring_oa`, 300 neurons), drives it
//! for 4000 steps in `oa-test` from Fig. 5a's 4 starts and 12 more drawn the same way, and counts
//! the collisions by the obstacle touched and the runs with a stall (collisions alone hide a
//! module that stands still). Then it drives each OA teacher straight at the tip of
//! the 2 cm board `board-west`, from 15 cm away, at several offsets from the tip's axis: within
//! about 1–2 cm of it no ray of the octagon sees the tip (the forward ray passes beside it and reads
//! the far wall), so every teacher touches it. `docs/oa-teacher.md` discusses the numbers.
//!
//! With `lobe`, `cone` or `front-strip` as the second argument the same runs use those sensors
//! instead of the paper's single rays, for the demonstration, the DAgger rounds and the test runs
//! alike. A third argument drives the modules and teachers in another arena instead of
//! `oa-test`: a built-in name, `room-<seed>` or an arena TOML file (`modrc arena oa-test -o
//! room.toml` writes one to edit); the teachers' tip runs need a box named `board-west` there.
//!
//! With `--follow-gate` anywhere among the arguments the modules map their raw readings at the
//! follow gate of the sensors' wall follower before the normalisation ([`OaInputs::follow_gate`],
//! as `modrc train oa --input-map follow-gate` and `reproduce`; [`InputMap::WALL_FOLLOWER_GATE`]
//! for single rays); with `--small-weights` their input weights are ±0.02 instead of the paper's
//! ±0.1 ([`OaInputs::SMALL_WEIGHTS`]; both flags together: [`OaInputs::follow_gate_small_weights`]);
//! and `--from N` starts the pipeline seeds at `N` instead of 1.
//!
//! ```text
//! cargo run --release -p modrc-tools --example oa_collisions [-- [--follow-gate] [--small-weights] [--from N] SEEDS [single-ray|cone|lobe|front-strip [ARENA]]]
//! ```
//! (default: pipeline seeds 1–6 with single rays; about 10 s on two cores).

use std::collections::BTreeMap;
use std::f64::consts::PI;

use clap::ValueEnum;
use modrc_core::normalise::InputMap;
use modrc_sim::geometry::Vec2;
use modrc_sim::world::Shape;
use modrc_sim::Pose;
use modrc_tools::experiments::closed_loop::{teacher_oa, Perturbation, Stop};
use modrc_tools::experiments::evaluate::{run_seeded_with, Conditions};
use modrc_tools::experiments::metrics::{collisions_by_solid, RunMetrics};
use modrc_tools::experiments::pipeline::{
    module_agent, record_exploring_oa, train_exploring_oa, ExploringOa, OaInputs, Sizes, EXPLORING_OA_TEACHER,
};
use modrc_tools::experiments::reproduce::FIG5A_STARTS;
use modrc_tools::progress::Progress;
use modrc_tools::record::{resolve_arena, OaTeacher, SensorModel};
use modrc_tools::train::Scheme;
use rayon::prelude::*;

const RUNS: u64 = 16;
const STEPS: usize = 4000;

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut flag = |name: &str| match args.iter().position(|a| a == name) {
        Some(at) => {
            args.remove(at);
            true
        }
        None => false,
    };
    let (follow_gate, small_weights) = (flag("--follow-gate"), flag("--small-weights"));
    let first_seed: u64 = match args.iter().position(|a| a == "--from") {
        Some(at) if at + 1 < args.len() => {
            let value = args.remove(at + 1);
            args.remove(at);
            value.parse().unwrap_or_else(|_| {
                eprintln!("oa_collisions: --from {value} is not a seed");
                std::process::exit(2);
            })
        }
        Some(_) => {
            eprintln!("oa_collisions: --from needs a seed");
            std::process::exit(2);
        }
        None => 1,
    };
    let usage = || -> ! {
        eprintln!(
            "usage: oa_collisions [--follow-gate] [--small-weights] [--from N] [SEEDS [single-ray|cone|lobe|front-strip [ARENA]]] (SEEDS a positive integer; default 6 single-ray oa-test)"
        );
        std::process::exit(2);
    };
    let seeds: u64 = match args.first().map(|s| s.parse::<u64>()) {
        None => 6,
        Some(Ok(n)) if n > 0 => n,
        _ => usage(),
    };
    let sensors = match args.get(1).map(|s| SensorModel::from_str(s, false)) {
        None => SensorModel::SingleRay,
        Some(Ok(m)) if args.len() <= 3 => m,
        _ => usage(),
    };
    let arena_name = args.get(2).map_or("oa-test", String::as_str);
    let room = resolve_arena(arena_name).unwrap_or_else(|e| {
        eprintln!("oa_collisions: {e}");
        std::process::exit(2);
    });
    let sim = sensors.sim();
    let inputs = match (follow_gate, small_weights) {
        (false, false) => OaInputs::PAPER,
        (true, false) => OaInputs::follow_gate(sensors),
        (false, true) => OaInputs::SMALL_WEIGHTS,
        (true, true) => OaInputs::follow_gate_small_weights(sensors),
    };
    let recipe = ExploringOa::with_inputs(inputs);
    let pipeline_seeds = first_seed..first_seed.saturating_add(seeds);
    let per_seed: Vec<(BTreeMap<String, usize>, usize)> = pipeline_seeds
        .clone()
        .into_par_iter()
        .map(|seed| {
            let p = Progress::hidden();
            let data = record_exploring_oa(EXPLORING_OA_TEACHER, &Sizes::PAPER, &sim, seed, &p).expect("recorded");
            let oa =
                train_exploring_oa(recipe, &data, &Sizes::PAPER, &sim, Scheme::NormalF32, seed, &p).expect("trained");
            let agent = module_agent(&oa.esn).expect("an OA module");
            let runs: Vec<_> = (0..RUNS)
                .map(|start| {
                    let spread = if start == 0 { Perturbation::NONE } else { FIG5A_STARTS };
                    run_seeded_with(&Conditions { sim, perturbation: spread }, &room, &agent, start, Stop::steps(STEPS))
                        .expect("finite senses")
                })
                .collect();
            let stalled = runs.iter().filter(|run| RunMetrics::of(run, "learned OA").stalled).count();
            (collisions_by_solid(&room, &runs), stalled)
        })
        .collect();
    let map = if inputs.map == InputMap::Linear { "" } else { ", inputs mapped at the follow gate" };
    let weights = inputs.magnitude.map_or(String::new(), |m| format!(", input weights ±{m}"));
    println!(
        "Exploring OA module (300 neurons{map}{weights}), {RUNS} runs of {STEPS} steps in {arena_name} per pipeline seed, {} sensors:\n",
        sensors.to_possible_value().expect("no skipped values").get_name()
    );
    println!("| pipeline seed | collisions | by obstacle | runs with a stall |");
    println!("|---|---|---|---|");
    for (seed, (by, stalled)) in pipeline_seeds.zip(&per_seed) {
        let list: Vec<String> = by.iter().map(|(k, v)| format!("{k} {v}")).collect();
        println!("| {seed} | {} | {} | {stalled} |", by.values().sum::<usize>(), list.join(", "));
    }
    let (collisions, stalled): (usize, usize) =
        per_seed.iter().fold((0, 0), |(c, s), (by, st)| (c + by.values().sum::<usize>(), s + st));
    println!("| all | {collisions} | | {stalled} of {} |", RUNS * seeds);

    let board = room.objects.iter().find(|o| o.name == "board-west");
    let Some((tip, axis_y, half_thickness)) = board.and_then(|b| match b.shape {
        Shape::Box { size, angle: 0.0 } => Some((b.center.x + size.x / 2.0, b.center.y, size.y / 2.0)),
        _ => None,
    }) else {
        println!("\n{arena_name} has no unrotated box named board-west: no tip runs.");
        return;
    };
    println!(
        "\nCollisions of each OA teacher driven west at board-west's tip (x = {tip:.3} m, {:.0} cm thick) from 15 cm, 400 steps:\n",
        200.0 * half_thickness
    );
    let offsets_cm = [0.0, 0.5, 1.1, 1.6, 2.0, 2.5, 3.0];
    println!("| teacher | {} |", offsets_cm.iter().map(|o| format!("offset {o} cm")).collect::<Vec<_>>().join(" | "));
    println!("|---|{}", "---|".repeat(offsets_cm.len()));
    for teacher in [OaTeacher::Braitenberg, OaTeacher::Smooth, OaTeacher::WallFollower] {
        let cells: Vec<String> = offsets_cm
            .iter()
            .map(|o| {
                let mut arena = room.clone();
                arena.start = Pose { position: Vec2::new(tip + 0.15, axis_y - o / 100.0), heading: PI };
                let run = run_seeded_with(
                    &Conditions { sim, perturbation: Perturbation::NONE },
                    &arena,
                    &teacher_oa(teacher, sensors),
                    0,
                    Stop::steps(400),
                )
                .expect("finite senses");
                run.trace.collisions().count().to_string()
            })
            .collect();
        println!("| {teacher:?} | {} |", cells.join(" | "));
    }
}
