//! Can the S&CM learn *when* to switch from a demonstration of switching, and which OA teacher
//! can carry the whole hierarchy?
//!
//! The paper builds the S&CM's training set by concatenating the two primitive demonstrations
//! (Fig. 7), so no row shows red and an obstacle together. Here the S&CM's own teacher,
//! [`RedSwitch`], drives the robot instead. With red in view and nothing close ahead it follows
//! the GS teacher, otherwise the OA teacher. With no red in view it adds a share of the GS
//! teacher's search turn (the paper's "OA + the searching turn of GS"; 0.1 by default, 0 in one
//! row here).
//!
//! It is recorded for 20 000 steps in `scm-train`, the OA training room with red periods, and
//! the S&CM is trained on it by the demonstrated construction (`modrc_tools::scm`,
//! `Construction::Demonstrated`): each row holds the 20 inputs of Fig. 6, with the trained OA and
//! GS modules' own outputs on that row's senses as speed inputs, and the switch teacher's command
//! as target.
//!
//! For each first layer it drives, over 20 perturbed seeds:
//! - the red period of Fig. 8: runs with a catch while red is shown;
//! - scenarios 1 and 2 of Table I: targets reached, mean time;
//! - the risky configuration of Fig. 10b: caught, stalled runs;
//! - collisions over all of those runs.
//!
//! It does so for the switch teacher itself, the demonstrated S&CM, the shipped red-gated S&CM
//! on the same first layer, and the vector method over that OA teacher. The first layers are
//! the default (the paper's recipe, Braitenberg teacher) and the exploring recipe on
//! `SmoothAvoidance` and on `WallFollower`. `docs/oa-teacher.md` discusses the table.
//!
//! ```text
//! cargo run --release -p modrc-tools --example demonstrated_switch [-- [--paper] [--seed N]]
//! ```
//! Quick sizes by default (about 30 s on two cores); `--paper` uses the paper's sizes (about
//! 25 min). `--seed` (default 1, as `reproduce`) seeds the demonstrations and the reservoirs.

use modrc_core::teacher::{RedSeeker, RedSwitch, RedSwitchParams};
use modrc_core::vector_method::VectorMethod;
use modrc_core::{Controller, ModuleKind};
use modrc_sim::metrics::{catches, collision_count, motion_summary};
use modrc_sim::{builtin, Arena, SimConfig, Simulation, Trace};
use modrc_tools::experiments::closed_loop::perturbed_start;
use modrc_tools::experiments::pipeline::{
    record_demonstrations, train_exploring_oa, train_first_layer, train_scm_variant, ScmVariant, Sizes,
};
use modrc_tools::experiments::reproduce::PERTURBATION;
use modrc_tools::progress::Progress;
use modrc_tools::record::{record_with, OaTeacher, RecordOptions};
use modrc_tools::scm::{train_scm, Construction, FirstLayer, ScmData, ScmOptions, SpeedSource};
use modrc_tools::train::{ReservoirOverrides, Scheme, TrainOptions};
use modrc_tools::{DynEsn, DynHierarchy};
use rayon::prelude::*;

const SEEDS: u64 = 20;
const DEMONSTRATION_STEPS: usize = 20_000;
/// Step limits: red-period run (Fig. 8), Table I run, risky run.
const RED_PERIOD_STEPS: usize = 2600;
const REACH_STEPS: usize = 5000;
const RISKY_STEPS: usize = 3000;
/// Control step, seconds.
const STEP_S: f64 = 0.064;

/// One first layer to test, with the OA teacher it imitates and the switch teacher's setting.
struct Candidate {
    name: &'static str,
    teacher: OaTeacher,
    switch: RedSwitchParams,
    oa: DynEsn,
    gs: DynEsn,
}

/// Outcome over the seeds of one controller.
#[derive(Default)]
struct Score {
    red_period_catches: usize,
    s1_reached: usize,
    s1_time_s: f64,
    s2_reached: usize,
    s2_time_s: f64,
    risky_caught: usize,
    risky_stalled: usize,
    collisions: usize,
}

fn run(arena: &Arena, seed: u64, steps: usize, controller: &mut dyn Controller) -> Trace {
    let arena = perturbed_start(arena, seed, &PERTURBATION);
    let mut config = SimConfig::default();
    config.sensors.noise_std = PERTURBATION.sensor_noise;
    Simulation::with_config(&arena, seed, config).run(controller, steps).expect("finite senses")
}

/// Time to the first catch (s) and the collisions before it.
fn reach(trace: &Trace) -> (Option<f64>, usize) {
    let first = catches(trace).first().map(|c| c.step);
    let until = first.unwrap_or(u64::MAX);
    let collisions = trace.steps.iter().filter(|r| r.step <= until && r.collision.is_some()).count();
    (first.map(|s| (s + 1) as f64 * STEP_S), collisions)
}

fn score(make: &(dyn Fn() -> Box<dyn Controller> + Sync)) -> Score {
    let arena = |name| builtin::arena(name).expect("built-in arena");
    let (red, s1, s2, risky) = (arena("hierarchy"), arena("scenario1"), arena("scenario2"), arena("risky"));
    let period = red.routes[0].appear_step..red.routes[0].disappear_step.unwrap_or(u64::MAX);
    let per_seed: Vec<Score> = (0..SEEDS)
        .into_par_iter()
        .map(|seed| {
            let mut s = Score::default();
            let t = run(&red, seed, RED_PERIOD_STEPS, make().as_mut());
            s.red_period_catches = catches(&t).iter().any(|c| period.contains(&c.step)).into();
            s.collisions += collision_count(&t);
            for (arena, reached, time) in
                [(&s1, &mut s.s1_reached, &mut s.s1_time_s), (&s2, &mut s.s2_reached, &mut s.s2_time_s)]
            {
                let (t, collisions) = reach(&run(arena, seed, REACH_STEPS, make().as_mut()));
                *reached = t.is_some().into();
                *time = t.unwrap_or(0.0);
                s.collisions += collisions;
            }
            let t = run(&risky, seed, RISKY_STEPS, make().as_mut());
            s.risky_caught = (!catches(&t).is_empty()).into();
            s.risky_stalled = motion_summary(&t, STEP_S).first_stall.is_some().into();
            s.collisions += collision_count(&t);
            s
        })
        .collect();
    per_seed.iter().fold(Score::default(), |a, s| Score {
        red_period_catches: a.red_period_catches + s.red_period_catches,
        s1_reached: a.s1_reached + s.s1_reached,
        s1_time_s: a.s1_time_s + s.s1_time_s,
        s2_reached: a.s2_reached + s.s2_reached,
        s2_time_s: a.s2_time_s + s.s2_time_s,
        risky_caught: a.risky_caught + s.risky_caught,
        risky_stalled: a.risky_stalled + s.risky_stalled,
        collisions: a.collisions + s.collisions,
    })
}

fn print_row(layer: &str, controller: &str, s: &Score) {
    let mean = |total: f64, n: usize| if n == 0 { "—".to_string() } else { format!("{:.0} s", total / n as f64) };
    println!(
        "| {layer} | {controller} | {}/{SEEDS} | {}/{SEEDS}, {} | {}/{SEEDS}, {} | {}/{SEEDS} | {} | {} |",
        s.red_period_catches,
        s.s1_reached,
        mean(s.s1_time_s, s.s1_reached),
        s.s2_reached,
        mean(s.s2_time_s, s.s2_reached),
        s.risky_caught,
        s.risky_stalled,
        s.collisions
    );
}

fn switch_teacher(layer: &Candidate) -> RedSwitch<impl Controller, RedSeeker> {
    RedSwitch::new(layer.teacher.controller(), RedSeeker::default(), layer.switch)
}

/// The S&CM trained on the switch teacher's demonstration in `scm-train`.
fn demonstrated_scm(layer: &Candidate, neurons: u32, seed: u64, quiet: &Progress) -> DynEsn {
    let options = RecordOptions { oa_teacher: layer.teacher, switch: layer.switch, ..RecordOptions::default() };
    let demo = record_with(ModuleKind::SwitchCombination, "scm-train", DEMONSTRATION_STEPS, seed, &options, quiet)
        .expect("recordable demonstration");
    let scm = ScmOptions {
        speed_source: SpeedSource::Modules,
        construction: Construction::Demonstrated,
        ..ScmOptions::default()
    };
    let reservoir = ReservoirOverrides { neurons: Some(neurons), seed, ..ReservoirOverrides::default() };
    let fit = TrainOptions { feedback_noise: 0.1, noise_seed: seed, ..TrainOptions::default() };
    let modules = FirstLayer { oa: &layer.oa, gs: &layer.gs };
    train_scm(ScmData::Switch(&demo), &reservoir, &fit, &scm, Some(modules), quiet).expect("trainable").trained.esn
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (mut paper, mut seed) = (false, 1);
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        match (arg.as_str(), rest.clone().next().map(|v| v.parse::<u64>())) {
            ("--paper", _) => paper = true,
            ("--seed", Some(Ok(value))) => {
                seed = value;
                rest.next();
            }
            _ => {
                eprintln!("usage: demonstrated_switch [--paper] [--seed N] (unexpected {arg:?})");
                std::process::exit(2);
            }
        }
    }
    let sizes = if paper { Sizes::PAPER } else { Sizes::QUICK };
    let quiet = Progress::hidden();
    let demos = record_demonstrations(&sizes, seed, &quiet).expect("recordable demonstrations");
    let (default_oa, gs) = train_first_layer(&demos, &sizes, Scheme::NormalF32, seed, &quiet).expect("trainable");
    let exploring =
        |teacher| train_exploring_oa(teacher, &sizes, Scheme::NormalF32, seed, &quiet).expect("trainable").esn;
    let wall_follower = exploring(OaTeacher::WallFollower);
    let switch = |search_share| RedSwitchParams { search_share, ..RedSwitchParams::DEFAULT };
    let layer = |name, teacher, search_share, oa: &DynEsn| Candidate {
        name,
        teacher,
        switch: switch(search_share),
        oa: oa.clone(),
        gs: gs.esn.clone(),
    };
    let layers = [
        layer("default (Braitenberg, paper recipe)", OaTeacher::Braitenberg, 0.0, &default_oa.esn),
        layer("SmoothAvoidance, exploring recipe", OaTeacher::Smooth, 0.0, &exploring(OaTeacher::Smooth)),
        layer("WallFollower, exploring recipe", OaTeacher::WallFollower, 0.0, &wall_follower),
        layer("WallFollower, exploring recipe, search share 0.1", OaTeacher::WallFollower, 0.1, &wall_follower),
    ];
    let red_gated = ScmVariant {
        name: "red-gated".into(),
        fill: 0.0,
        speeds_from_modules: true,
        feedback_noise: 0.1,
        construction: Construction::RedGated,
        ..ScmVariant::paper(sizes.scm_neurons)
    };

    let size = if paper { "paper" } else { "quick" };
    println!("{size} sizes, demonstrations and reservoirs from seed {seed}, {SEEDS} perturbed runs per cell");
    println!();
    println!("| first layer | driven by | red period: caught | scenario 1 | scenario 2 | risky: caught | risky: stalled | collisions |");
    println!("|---|---|---|---|---|---|---|---|");
    for layer in &layers {
        let demonstrated = demonstrated_scm(layer, sizes.scm_neurons, seed, &quiet);
        let shipped = train_scm_variant(&demos, &layer.oa, &layer.gs, &red_gated, seed, &quiet).expect("trainable").esn;
        let hierarchy = |scm: &DynEsn| {
            let net = DynHierarchy::new(layer.oa.clone(), layer.gs.clone(), scm.clone()).expect("a hierarchy");
            move || -> Box<dyn Controller> { Box::new(net.clone()) }
        };
        let teacher = layer.teacher;
        print_row(layer.name, "the switch teacher", &score(&|| Box::new(switch_teacher(layer))));
        print_row(layer.name, "hierarchy, demonstrated S&CM", &score(&hierarchy(&demonstrated)));
        print_row(layer.name, "hierarchy, red-gated S&CM (shipped)", &score(&hierarchy(&shipped)));
        print_row(
            layer.name,
            "vector method over the teachers",
            &score(&move || Box::new(VectorMethod::new(teacher.controller(), RedSeeker::default()))),
        );
    }
}
