//! Which OA teacher and sensor model can a 300-neuron reservoir imitate in closed loop?
//!
//! For each OA teacher (`BraitenbergAvoidance`, the default, which remembers its turn direction;
//! `SmoothAvoidance`, memoryless and smooth) and each sensor model (the paper's single rays; a
//! 7-ray ±10° cone) this records the teacher for 20 000 steps in `oa-train`, trains the paper's
//! 300-neuron OA reservoir (no bias) and one with a bias of 1.0 on half its neurons over several
//! reservoir seeds, and drives every module — and the teacher itself — for 4000 steps from
//! several perturbed starts in five arenas. It prints, per row, the runs, the collisions, the runs
//! with a stall (< 1 cm and < 0.1 rad in 10 s) and the 10 cm cells visited per run (how much of
//! the arena it explores). `docs/oa-teacher.md` discusses the numbers.
//!
//! ```text
//! cargo run --release -p modrc-tools --example learnable_oa [-- SEEDS [STARTS]]
//! ```
//! (defaults: 10 reservoir seeds, 4 starts per arena; about 5 minutes on two cores).

use std::collections::HashSet;

use modrc_core::teacher::{BraitenbergAvoidance, SmoothAvoidance};
use modrc_core::{Controller, ModuleKind};
use modrc_sim::metrics::{collision_count, motion_summary};
use modrc_sim::sensors::DistanceSensorSpec;
use modrc_sim::{builtin, Arena, SimConfig, Simulation};
use modrc_tools::dataset::Dataset;
use modrc_tools::experiments::closed_loop::{perturbed_start, Perturbation};
use modrc_tools::experiments::reproduce::PERTURBATION;
use modrc_tools::progress::Progress;
use modrc_tools::record::sample_of;
use modrc_tools::train::{train_module, ReservoirOverrides, TrainOptions};
use modrc_tools::DynModuleController;
use rayon::prelude::*;

const DEMONSTRATION_STEPS: usize = 20_000;
const RUN_STEPS: usize = 4000;
const ARENAS: [&str; 4] = ["oa-train", "scenario2", "risky", "hierarchy"];

/// Builds a fresh controller for one run.
type MakeController = fn() -> Box<dyn Controller>;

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
    let trace = Simulation::with_config(&arena, start, config).run(controller, RUN_STEPS).expect("finite senses");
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
    let boards = Arena::from_toml_str(include_str!("oa-test-boards.toml")).expect("valid arena");
    let mut arenas = vec![boards];
    arenas.extend(ARENAS.iter().map(|n| builtin::arena(n).expect("built-in arena")));
    let train_arena = builtin::arena("oa-train").expect("built-in arena");
    let teachers: [(&str, MakeController); 2] = [
        ("BraitenbergAvoidance (memory)", || Box::new(BraitenbergAvoidance::default())),
        ("SmoothAvoidance", || Box::new(SmoothAvoidance::default())),
    ];
    let sensor_models = [("single ray", DistanceSensorSpec::PAPER), ("cone 7 × ±10°", DistanceSensorSpec::CONE)];
    let recipes = [("paper: no bias", 0.0), ("bias 1.0 on half", 0.5)];

    println!("| OA teacher | sensors | driven by | runs | collisions | stalled runs | cells per run |");
    println!("|---|---|---|---|---|---|---|");
    for (teacher_name, make_teacher) in teachers {
        for (sensor_name, sensors) in sensor_models {
            let config = SimConfig { sensors, ..SimConfig::default() };
            let mut sim = Simulation::with_config(&train_arena, 1, config);
            let mut teacher = make_teacher();
            let samples = (0..DEMONSTRATION_STEPS)
                .map(|_| {
                    let speeds = teacher.control(&sim.observe()).expect("finite senses");
                    sample_of(&sim.step(speeds))
                })
                .collect();
            let data = Dataset { samples };
            row(teacher_name, sensor_name, "the teacher", &evaluate(&arenas, config, starts, &make_teacher));
            for (recipe, bias_fraction) in recipes {
                let outcomes: Vec<Outcome> = (1..=seeds)
                    .flat_map(|seed| {
                        let reservoir = ReservoirOverrides {
                            bias: Some(1.0),
                            bias_fraction: Some(bias_fraction),
                            seed,
                            ..ReservoirOverrides::default()
                        };
                        let options = TrainOptions { noise_seed: seed, ..TrainOptions::default() };
                        let trained = train_module(
                            ModuleKind::ObstacleAvoidance,
                            &data,
                            &reservoir,
                            &options,
                            &Progress::hidden(),
                        )
                        .expect("trainable demonstration");
                        let module = DynModuleController::new(trained.esn).expect("an OA module");
                        evaluate(&arenas, config, starts, &move || -> Box<dyn Controller> { Box::new(module.clone()) })
                    })
                    .collect();
                row(teacher_name, sensor_name, &format!("learned, {recipe}"), &outcomes);
            }
        }
    }
}
