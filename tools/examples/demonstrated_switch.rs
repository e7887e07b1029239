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

use modrc_core::teacher::RedSwitchParams;
use modrc_core::ModuleKind;
use modrc_sim::{builtin, Arena, SimConfig};
use modrc_tools::experiments::closed_loop::{teacher_switch, vector_teachers, Agent, Stop};
use modrc_tools::experiments::evaluate::{sweep, sweep_map, Conditions, ReachSummary};
use modrc_tools::experiments::pipeline::{
    hierarchy_agent, record_demonstrations, record_exploring_oa, train_exploring_oa, train_first_layer,
    train_scm_variant, ExploringOa, ScmVariant, Sizes,
};
use modrc_tools::experiments::red_period::{red_period, PhaseMetrics};
use modrc_tools::experiments::reproduce::PERTURBATION;
use modrc_tools::progress::Progress;
use modrc_tools::record::{record_with, OaTeacher, RecordOptions, SensorModel};
use modrc_tools::scm::{train_scm, Construction, FirstLayer, ScmData, ScmOptions, SpeedSource};
use modrc_tools::train::{ReservoirOverrides, Scheme, TrainOptions};
use modrc_tools::DynEsn;

/// Perturbed runs per cell.
const SEEDS: u64 = 20;
const DEMONSTRATION_STEPS: usize = 20_000;
/// Step limits: red-period run (Fig. 8), Table I run, risky run.
const RED_PERIOD_STEPS: usize = 2600;
const REACH_STEPS: usize = 5000;
const RISKY_STEPS: usize = 3000;

/// One first layer to test, with the OA teacher it imitates and the switch teacher's setting.
struct Candidate {
    name: &'static str,
    teacher: OaTeacher,
    switch: RedSwitchParams,
    oa: DynEsn,
    gs: DynEsn,
}

/// What one controller did over the perturbed runs.
struct Score {
    red_period_catches: usize,
    scenario1: ReachSummary,
    scenario2: ReachSummary,
    risky: ReachSummary,
    collisions: usize,
}

fn arena(name: &str) -> Arena {
    builtin::arena(name).expect("built-in arena")
}

/// Runs `agent` in the red period, scenarios 1 and 2 (to the first catch) and the risky pocket.
fn score(agent: &Agent) -> Score {
    let (seeds, quiet): (Vec<u64>, _) = ((0..SEEDS).collect(), Progress::hidden());
    let red = arena("hierarchy");
    let period = red_period(&red).expect("a red period");
    let hidden = quiet.bar(0, "");
    let perturbed = Conditions::new(PERTURBATION);
    let phases = sweep_map(&perturbed, &red, agent, &seeds, Stop::steps(RED_PERIOD_STEPS), &hidden, |e| {
        PhaseMetrics::of(e, period)
    })
    .expect("finite senses");
    // Each experiment's summary and its collisions.
    let reach = |name, stop: Stop| {
        let runs = sweep(&perturbed, &arena(name), agent, &seeds, stop, &quiet, "").expect("finite senses");
        (ReachSummary::of(&runs, stop), runs.iter().map(|r| r.collisions).sum::<usize>())
    };
    let to_first_catch = Stop::first_catch(REACH_STEPS);
    let (scenario1, c1) = reach("scenario1", to_first_catch);
    let (scenario2, c2) = reach("scenario2", to_first_catch);
    let (risky, c3) = reach("risky", Stop::steps(RISKY_STEPS));
    Score {
        red_period_catches: phases.iter().filter(|p| p.catches > 0).count(),
        collisions: phases.iter().map(|p| p.collisions).sum::<usize>() + c1 + c2 + c3,
        scenario1,
        scenario2,
        risky,
    }
}

fn print_row(layer: &str, controller: &str, s: &Score) {
    let reached = |r: &ReachSummary| match r.time_s.count {
        0 => format!("{}/{SEEDS}, —", r.success.successes),
        _ => format!("{}/{SEEDS}, {:.0} s", r.success.successes, r.time_s.mean),
    };
    println!(
        "| {layer} | {controller} | {}/{SEEDS} | {} | {} | {}/{SEEDS} | {} | {} |",
        s.red_period_catches,
        reached(&s.scenario1),
        reached(&s.scenario2),
        s.risky.success.successes,
        s.risky.stalled_runs,
        s.collisions
    );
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
    train_scm(ScmData::Switch(std::slice::from_ref(&demo)), &reservoir, &fit, &scm, Some(modules), quiet)
        .expect("trainable")
        .trained
        .esn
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
    let demos = record_demonstrations(&sizes, &SimConfig::default(), RedSwitchParams::DEFAULT, seed, &quiet)
        .expect("recordable demonstrations");
    let (default_oa, gs) = train_first_layer(&demos, &sizes, Scheme::NormalF32, seed, &quiet).expect("trainable");
    let exploring = |teacher| {
        let data = record_exploring_oa(teacher, &sizes, &SimConfig::default(), seed, &quiet)
            .expect("recordable demonstration");
        let recipe = ExploringOa { teacher, ..ExploringOa::SHIPPED };
        train_exploring_oa(recipe, &data, &sizes, &SimConfig::default(), Scheme::NormalF32, seed, &quiet)
            .expect("trainable")
            .esn
    };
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
        let hierarchy = |scm: &DynEsn| hierarchy_agent(&layer.oa, &layer.gs, scm, 0).expect("a hierarchy");
        print_row(
            layer.name,
            "the switch teacher",
            &score(&teacher_switch(layer.teacher, layer.switch, SensorModel::SingleRay)),
        );
        print_row(layer.name, "hierarchy, demonstrated S&CM", &score(&hierarchy(&demonstrated)));
        print_row(layer.name, "hierarchy, red-gated S&CM (shipped)", &score(&hierarchy(&shipped)));
        print_row(
            layer.name,
            "vector method over the teachers",
            &score(&vector_teachers(layer.teacher, SensorModel::SingleRay)),
        );
    }
}
