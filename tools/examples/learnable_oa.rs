//! Which OA teacher and sensor model can a 300-neuron reservoir imitate in closed loop?
//!
//! For each OA teacher (`BraitenbergAvoidance`, the default, which remembers its turn direction;
//! `SmoothAvoidance`, memoryless and smooth; `WallFollower`, memoryless and exploring) and each
//! sensor model (the paper's single rays; a 7-ray ±10° cone; for the memory teacher and the wall
//! follower also the lobe of `--sensors lobe`, the nearest surface among 9 rays over ±30°) this
//! records the teacher for 20 000 steps in `oa-train`, trains the paper's 300-neuron OA reservoir
//! (no bias) and one with a bias of 1.0 on half its neurons over several reservoir seeds, and
//! drives every module — and the teacher itself — for 4000 steps from several perturbed starts in
//! five arenas. The wall follower gets a third recipe on single rays and on lobes: recorded with
//! action noise (`ActionNoise::RECOVERY`) and trained with noise 0.6 on `y_prev`, plus the bias;
//! and a fourth, that plus two rounds of DAgger in `oa-train` (`modrc_tools::dagger`, half the
//! steps driven by the teacher). It prints, per row, the runs, the collisions, the runs with a
//! stall (< 1 cm and < 0.1 rad in 10 s) and the 10 cm cells visited per run (how much of the arena
//! it explores). `docs/oa-teacher.md` discusses the numbers.
//!
//! ```text
//! cargo run --release -p modrc-tools --example learnable_oa [-- SEEDS [STARTS]]
//! ```
//! (defaults: 10 reservoir seeds, 4 starts per arena; about 8 minutes on two cores).

use std::collections::HashSet;

use modrc_core::{Controller, ModuleKind};
use modrc_sim::metrics::{collision_count, motion_summary};
use modrc_sim::sensors::DistanceSensorSpec;
use modrc_sim::{builtin, Arena, SimConfig, Simulation};
use modrc_tools::dagger::{train_with_dagger, DaggerOptions, TEACHER_SHARE};
use modrc_tools::experiments::closed_loop::{perturbed_start, Perturbation};
use modrc_tools::experiments::pipeline::{EXPLORING_OA_DAGGER_ROUNDS, EXPLORING_OA_FEEDBACK_NOISE};
use modrc_tools::experiments::reproduce::PERTURBATION;
use modrc_tools::progress::Progress;
use modrc_tools::record::{record_with, ActionNoise, OaTeacher, RecordOptions, SensorModel};
use modrc_tools::train::{ReservoirOverrides, TrainOptions};
use modrc_tools::DynModuleController;
use rayon::prelude::*;

const DEMONSTRATION_STEPS: usize = 20_000;
const RUN_STEPS: usize = 4000;
const ARENAS: [&str; 5] = ["oa-test", "oa-train", "scenario2", "risky", "hierarchy"];

/// One training recipe: name, bias fraction (bias 1.0), action noise while recording, `y_prev`
/// noise, DAgger rounds.
type Recipe = (&'static str, f32, ActionNoise, f32, usize);

/// A sensor model with its name.
type Sensors = (&'static str, DistanceSensorSpec);

/// One block of rows: teacher name, teacher, sensors, recipes.
type Block = (&'static str, OaTeacher, Sensors, &'static [Recipe]);

const PAPER: Recipe = ("paper: no bias", 0.0, ActionNoise::NONE, 0.0, 0);
const BIAS: Recipe = ("bias 1.0 on half", 0.5, ActionNoise::NONE, 0.0, 0);
/// The exploring recipe of `reproduce` (`train_exploring_oa`), without and with its DAgger rounds.
const RECOVERY: Recipe =
    ("bias, action noise 60, y_prev noise 0.6", 0.5, ActionNoise::RECOVERY, EXPLORING_OA_FEEDBACK_NOISE, 0);
const DAGGER: Recipe =
    ("the same + 2 DAgger rounds", 0.5, ActionNoise::RECOVERY, EXPLORING_OA_FEEDBACK_NOISE, EXPLORING_OA_DAGGER_ROUNDS);

/// Collisions, stall and 10 cm cells visited of one run.
#[derive(Clone, Copy)]
struct Outcome {
    collisions: usize,
    stalled: bool,
    cells: usize,
}

fn run(arena: &Arena, config: SimConfig, start: u64, controller: &mut dyn Controller) -> Outcome {
    let arena = perturbed_start(arena, start, if start == 0 { &Perturbation::NONE } else { &PERTURBATION });
    let mut config = config;
    if start > 0 {
        config.sensors.noise_std = PERTURBATION.sensor_noise;
    }
    controller.reset();
    let trace = Simulation::with_config(&arena, start, config)
        .expect("a valid config")
        .run(controller, RUN_STEPS)
        .expect("finite senses");
    let cells: HashSet<(i64, i64)> =
        trace.poses().map(|p| ((p.position.x / 0.1).floor() as i64, (p.position.y / 0.1).floor() as i64)).collect();
    Outcome {
        collisions: collision_count(&trace),
        stalled: motion_summary(&trace, config.robot.control_step).first_stall.is_some(),
        cells: cells.len(),
    }
}

/// Every arena × start for one controller (built fresh per run by `make`).
fn evaluate(
    arenas: &[Arena],
    config: SimConfig,
    starts: u64,
    make: &(dyn Fn() -> Box<dyn Controller> + Sync),
) -> Vec<Outcome> {
    let jobs: Vec<(usize, u64)> = (0..arenas.len()).flat_map(|a| (0..starts).map(move |s| (a, s))).collect();
    jobs.par_iter().map(|&(a, s)| run(&arenas[a], config, s, make().as_mut())).collect()
}

fn row(teacher: &str, sensors: &str, who: &str, outcomes: &[Outcome]) {
    let n = outcomes.len();
    let collisions: usize = outcomes.iter().map(|o| o.collisions).sum();
    let stalled = outcomes.iter().filter(|o| o.stalled).count();
    let cells = outcomes.iter().map(|o| o.cells).sum::<usize>() as f64 / n.max(1) as f64;
    println!("| {teacher} | {sensors} | {who} | {n} | {collisions} | {stalled} | {cells:.1} |");
}

fn main() {
    let args: Result<Vec<u64>, _> = std::env::args().skip(1).map(|a| a.parse::<u64>()).collect();
    let (seeds, starts) = match args.as_deref() {
        Ok([]) => (10, 4),
        Ok([seeds]) => (*seeds, 4),
        Ok([seeds, starts]) => (*seeds, *starts),
        _ => {
            eprintln!("usage: learnable_oa [SEEDS [STARTS]] (positive integers; defaults 10 and 4)");
            std::process::exit(2);
        }
    };
    let arenas: Vec<Arena> = ARENAS.iter().map(|n| builtin::arena(n).expect("built-in arena")).collect();
    let single: Sensors = ("single ray", DistanceSensorSpec::PAPER);
    let cone: Sensors = ("cone 7 × ±10°", DistanceSensorSpec::CONE);
    let lobe: Sensors = ("lobe 9 × ±30°", DistanceSensorSpec::LOBE);
    let rows: [Block; 8] = [
        ("BraitenbergAvoidance (memory)", OaTeacher::Braitenberg, single, &[PAPER, BIAS]),
        ("BraitenbergAvoidance (memory)", OaTeacher::Braitenberg, cone, &[PAPER, BIAS]),
        ("SmoothAvoidance", OaTeacher::Smooth, single, &[PAPER, BIAS]),
        ("SmoothAvoidance", OaTeacher::Smooth, cone, &[PAPER, BIAS]),
        ("WallFollower", OaTeacher::WallFollower, single, &[PAPER, BIAS, RECOVERY, DAGGER]),
        ("WallFollower", OaTeacher::WallFollower, cone, &[PAPER, BIAS]),
        ("BraitenbergAvoidance (memory)", OaTeacher::Braitenberg, lobe, &[PAPER, BIAS]),
        ("WallFollower", OaTeacher::WallFollower, lobe, &[PAPER, BIAS, RECOVERY, DAGGER]),
    ];

    println!("| OA teacher | sensors | driven by | runs | collisions | stalled runs | cells per run |");
    println!("|---|---|---|---|---|---|---|");
    for (teacher_name, teacher, (sensor_name, sensors), recipes) in rows {
        let config = SimConfig { sensors, ..SimConfig::default() };
        let make_teacher = move || -> Box<dyn Controller> { Box::new(teacher.controller(SensorModel::of(&config))) };
        row(teacher_name, sensor_name, "the teacher", &evaluate(&arenas, config, starts, &make_teacher));
        for &(recipe, bias_fraction, action_noise, feedback_noise, rounds) in recipes {
            let options = RecordOptions { oa_teacher: teacher, action_noise, sim: config, ..RecordOptions::default() };
            let data = record_with(
                ModuleKind::ObstacleAvoidance,
                "oa-train",
                DEMONSTRATION_STEPS,
                1,
                &options,
                &Progress::hidden(),
            )
            .expect("a recordable demonstration");
            let outcomes: Vec<Outcome> = (1..=seeds)
                .flat_map(|seed| {
                    let reservoir = ReservoirOverrides {
                        bias: Some(1.0),
                        bias_fraction: Some(bias_fraction),
                        seed,
                        ..ReservoirOverrides::default()
                    };
                    let options = TrainOptions { noise_seed: seed, feedback_noise, ..TrainOptions::default() };
                    let dagger = DaggerOptions {
                        iterations: rounds,
                        steps: DEMONSTRATION_STEPS,
                        arena: "oa-train".into(),
                        teacher,
                        switch: modrc_core::teacher::RedSwitchParams::DEFAULT,
                        teacher_share: TEACHER_SHARE,
                        sim: config,
                        seed: 1,
                    };
                    let (trained, _) = train_with_dagger(&data, &reservoir, &options, &dagger, &Progress::hidden())
                        .expect("trainable demonstration");
                    let module = DynModuleController::new(trained.esn).expect("an OA module");
                    evaluate(&arenas, config, starts, &move || -> Box<dyn Controller> { Box::new(module.clone()) })
                })
                .collect();
            row(teacher_name, sensor_name, &format!("learned, {recipe}"), &outcomes);
        }
    }
}
