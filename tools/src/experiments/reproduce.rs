//! `modrc reproduce`: the paper end to end from nothing, on built-in defaults.
//!
//! 1. record both demonstrations (§IV, Fig. 4) and train OA and GS at the paper's sizes;
//! 2. Fig. 5a: the OA network for 4000 steps in the unseen `oa-test` room from several starts,
//!    and the same for an OA module trained by the exploring recipe (`train_exploring_oa`), and
//!    for that recipe recorded and trained again with [`FIG5A_RECIPE_SEEDS`] other seeds;
//!    Fig. 5b: the GS network in `gs-test`, the target shown at 1 → 2 → 3 → 4;
//! 3. the S&CM trained by the paper's Fig. 7 protocol as written, run in the red-period arena;
//! 4. an ablation over the choices Fig. 7 leaves open, ≥ 20 seeds per variant; the best variant
//!    becomes the default hierarchy (retrained at the paper's size);
//! 5. Fig. 8/9 with the default hierarchy; Table I (scenario 1 and 2, RC vs vector method, ≥ 20
//!    seeds), and scenario 1 again with the red object at each of [`SCENARIO1_PLACEMENTS`];
//!    Fig. 10a/b plots; the risky configuration over seeds;
//! 6. the firmware's hierarchy: the best constructions retrained with the uniform Q15 weights the
//!    firmware regenerates, measured like finalists, the best one's blobs in `firmware/`;
//! 7. unseen rooms: the shipped and the firmware's hierarchy, the switch teacher and the vector
//!    method, and the first layer's OA module alone, in seeded random rooms (`modrc_sim::rooms`)
//!    that no choice saw;
//! 8. `report.md`, `results.json`, PNG + SVG plots, all written atomically into `--out`.
//!
//! Every choice (steps 4 and 6) is made on selection runs, seeds from [`SELECTION_SEEDS_FROM`]
//! (start poses and sensor noise in the paper's arenas, and rooms `room-<seed>`); every result
//! reported for a shipped hierarchy runs on seeds `0..`, which no choice saw.
//!
//! `--quick` runs the same with small reservoirs, short demonstrations and the ablation at quick
//! size. Independent runs use both cores (rayon).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use modrc_core::teacher::RedSwitchParams;
use modrc_sim::geometry::{wrap_angle, Vec2};
use modrc_sim::world::Shape;
use modrc_sim::{builtin, Pose};
use serde::Serialize;

use super::closed_loop::{teacher_oa, teacher_switch, vector_teachers, Agent, Episode, Perturbation, Stop};
use super::evaluate::{paired_times, run_seeded, sweep, sweep_map, sweep_rooms, ReachSummary};
use super::figures::{arena_scene, behaviour_trajectories, collision_points, fig9_series, trajectory};
use super::metrics::{collisions_by_solid, RunMetrics};
use super::parallel::map_ordered;
use super::pipeline::{
    exploring_recipe_seeds, hierarchy_agent, module_agent, record_demonstrations, record_exploring_oa,
    train_exploring_oa, train_first_layer, train_hierarchy, train_scm_variant, vector_modules_agent, OaRecipe,
    ScmVariant, Sizes, TrainedHierarchy, TrainedScm, EXPLORING_OA_TEACHER,
};
use super::red_period::{red_period, PhaseMetrics};
use super::stats::{PairedTimes, SuccessRate, Summary};
use crate::dyn_esn::DynEsn;
use crate::error::ToolError;
use crate::plot::{write_scene, write_time_series, Shade};
use crate::progress::Progress;
use crate::record::OaTeacher;
use crate::report::{minutes_seconds, write_json};
use crate::scm::Construction;
use crate::train::{Scheme, TrainReport};

/// What `reproduce` is asked to do.
#[derive(Clone, Debug)]
pub struct ReproduceOptions {
    /// Small reservoirs and short runs.
    pub quick: bool,
    /// Output directory (created if missing).
    pub out: PathBuf,
    /// Seeds per repeated experiment (Table I, ablation, risky): at least 20 (fewer count as 20),
    /// at most [`SELECTION_SEEDS_FROM`].
    pub seeds: usize,
    /// Seed of the demonstrations and the reservoirs.
    pub seed: u64,
    /// Which ablation list to run.
    pub ablation: Ablation,
}

/// The ablation list of a reproduction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Serialize)]
pub enum Ablation {
    /// The paper's protocol, Fig. 7 with fill 0, the red-gated variants and the demonstrated
    /// switch, and over the exploring first layer the demonstrated switch with 0, 2 and 4 DAgger
    /// rounds and the red-gated construction (9 variants).
    Short,
    /// Also fill, speed source and y_prev noise one at a time, input noise, no direct inputs,
    /// half the data, half the neurons, the Q15 weight scheme and the demonstrated switch without
    /// y_prev noise, and the demonstrated switch with 2 DAgger rounds on the paper's first layer
    /// (21 variants; the paper-size reproduction then takes about 27 min on 2 cores).
    Full,
}

/// The paper's own numbers the report compares with.
pub mod paper {
    /// Table I, RC method, scenario 1: 4 min 11 s, 7.28 m.
    pub const RC_S1: (f64, f64) = (251.0, 7.28);
    /// Table I, RC method, scenario 2: 4 min 47 s, 7.82 m.
    pub const RC_S2: (f64, f64) = (287.0, 7.82);
    /// Table I, vector method, scenario 1: 2 min 3 s, 3.18 m.
    pub const VECTOR_S1: (f64, f64) = (123.0, 3.18);
    /// Table I, vector method, scenario 2: 9 min 38 s, 11.04 m.
    pub const VECTOR_S2: (f64, f64) = (578.0, 11.04);
}

/// The scale of one reproduction.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Scale {
    /// Module sizes and demonstration lengths of the main results.
    pub sizes: Sizes,
    /// S&CM neurons of the ablation.
    pub ablation_neurons: u32,
    /// Step limit of a Table I run.
    pub reach_limit_steps: usize,
    /// Step limit of an ablation run in scenario 1 or 2.
    pub ablation_limit_steps: usize,
    /// Steps of the red-period runs.
    pub red_period_steps: usize,
    /// Steps of Fig. 5 runs.
    pub fig5_steps: usize,
    /// Steps of a risky-configuration run.
    pub risky_steps: usize,
}

impl Scale {
    fn new(quick: bool) -> Self {
        if quick {
            Self {
                sizes: Sizes::QUICK,
                ablation_neurons: Sizes::QUICK.scm_neurons,
                reach_limit_steps: 5000,
                ablation_limit_steps: 4000,
                red_period_steps: 2600,
                fig5_steps: 4000,
                risky_steps: 2500,
            }
        } else {
            Self {
                sizes: Sizes::PAPER,
                ablation_neurons: 300,
                reach_limit_steps: 10_000,
                ablation_limit_steps: 4000,
                red_period_steps: 2600,
                fig5_steps: 4000,
                risky_steps: 3000,
            }
        }
    }

    /// A Table I run and a room's: to the first catch, at most [`Self::reach_limit_steps`].
    pub fn reach_stop(&self) -> Stop {
        Stop::first_catch(self.reach_limit_steps)
    }

    /// An ablation run in scenario 1 or 2: to the first catch, at most
    /// [`Self::ablation_limit_steps`].
    pub fn ablation_reach_stop(&self) -> Stop {
        Stop::first_catch(self.ablation_limit_steps)
    }
}

/// Training figures of one module.
#[derive(Clone, Debug, Serialize)]
pub struct TrainingSummary {
    /// Module name.
    pub module: String,
    /// Neurons.
    pub neurons: usize,
    /// Teacher-forced NRMSE on the training rows.
    pub nrmse_train: f64,
    /// Teacher-forced NRMSE on held-out rows.
    pub nrmse_validation: f64,
    /// Free-run NRMSE on held-out rows.
    pub nrmse_free_run: f64,
    /// Chosen ridge (per sample).
    pub ridge: f64,
    /// For the S&CM: validation NRMSE of a linear fit on the speed inputs alone.
    pub speed_inputs_nrmse: Option<f64>,
    /// For the S&CM: whether the fit is degenerate (copies its inputs).
    pub degenerate: Option<bool>,
}

impl TrainingSummary {
    fn of(module: &str, neurons: usize, r: &TrainReport) -> Self {
        Self {
            module: module.into(),
            neurons,
            nrmse_train: r.nrmse_train,
            nrmse_validation: r.nrmse_validation,
            nrmse_free_run: r.nrmse_free_run,
            ridge: r.ridge,
            speed_inputs_nrmse: None,
            degenerate: None,
        }
    }

    fn of_scm(t: &TrainedScm, neurons: usize) -> Self {
        Self {
            speed_inputs_nrmse: Some(t.speed_inputs_nrmse),
            degenerate: Some(t.degenerate.is_some()),
            ..Self::of("scm", neurons, &t.report)
        }
    }
}

/// Fig. 5a's 4 runs of one exploring OA module recorded and trained with `seed`, summed.
#[derive(Clone, Debug, Serialize)]
pub struct RecipeSeedFig5a {
    /// The seed of the demonstration, the reservoir, the `y_prev` noise and the DAgger runs.
    pub seed: u64,
    /// Collisions over the 4 starts.
    pub collisions: usize,
    /// Stalled steps over the 4 starts.
    pub stalled_steps: usize,
    /// Distance travelled over the 4 starts, metres.
    pub distance_m: f64,
}

impl RecipeSeedFig5a {
    fn of(seed: u64, runs: &[Episode]) -> Self {
        let metrics: Vec<RunMetrics> = runs.iter().map(|e| RunMetrics::of(e, EXPLORING_OA_LABEL)).collect();
        Self {
            seed,
            collisions: metrics.iter().map(|m| m.collisions).sum(),
            stalled_steps: metrics.iter().map(|m| m.stalled_steps).sum(),
            distance_m: metrics.iter().map(|m| m.distance_m).sum(),
        }
    }
}

/// The controller name of the exploring OA module's Fig. 5a runs.
const EXPLORING_OA_LABEL: &str = "learned OA, exploring";

/// Other seeds the exploring OA recipe is recorded and trained with for Fig. 5a's spread.
pub const FIG5A_RECIPE_SEEDS: usize = 8;

/// One ablation variant's closed-loop results.
#[derive(Clone, Debug, Serialize)]
pub struct AblationRow {
    /// The variant.
    pub variant: ScmVariant,
    /// Its training figures.
    pub training: TrainingSummary,
    /// Red-period arena: catches per run.
    pub catches: Summary,
    /// Red-period arena: runs with at least one catch.
    pub caught: SuccessRate,
    /// Red-period arena: steps from the object's appearance to the first catch.
    pub steps_to_first_catch: Summary,
    /// Collisions per run over the scored runs (red period, scenario 1, 2).
    pub collisions: Summary,
    /// Runs with a stall over all its runs.
    pub stalled_runs: usize,
    /// Red-period arena: spinning steps per run.
    pub spinning_steps: Summary,
    /// Red-period arena: runs that keep moving before and after the red period.
    pub keeps_moving: SuccessRate,
    /// Red-period arena: fraction of GS-like steps during / outside the red period.
    pub gs_fraction_during: Summary,
    /// Fraction of GS-like steps before the red period.
    pub gs_fraction_before: Summary,
    /// Scenario 1 reach.
    pub scenario1: ReachSummary,
    /// Scenario 2 reach.
    pub scenario2: ReachSummary,
    /// The risky configuration (Fig. 10b), run on after the catch: its stalled runs are scored,
    /// its catches are not (see `report.md`).
    pub risky: ReachSummary,
    /// Seeded random rooms, `room-<seed>` for each run seed, to the first catch: reaching the red
    /// object is scored, and so is not stalling.
    pub rooms: ReachSummary,
    /// Score used to pick the default (higher is better).
    pub score: f64,
}

/// Everything `results.json` holds.
#[derive(Clone, Debug, Serialize)]
pub struct Results {
    /// Quick or paper size.
    pub quick: bool,
    /// Seeds per repeated experiment: `0..seeds` for the reported results.
    pub seeds: usize,
    /// The selection runs (ablation, final round, firmware's round) use seeds
    /// `selection_seeds_from..selection_seeds_from + seeds` instead ([`SELECTION_SEEDS_FROM`]).
    pub selection_seeds_from: u64,
    /// The scale used.
    pub scale: Scale,
    /// How runs vary with the seed.
    pub perturbation: PerturbationJson,
    /// Training figures: OA, GS, the paper's S&CM, the default S&CM.
    pub training: Vec<TrainingSummary>,
    /// Fig. 5a: the OA network in the unseen room, one run per start pose.
    pub fig5a: Vec<RunMetrics>,
    /// Fig. 5a again with the exploring OA recipe (`train_exploring_oa`), for comparison.
    pub fig5a_exploring: Vec<RunMetrics>,
    /// Fig. 5a's collisions over the starts by what was touched (object name or `wall`).
    pub fig5a_touched: BTreeMap<String, usize>,
    /// The same for the exploring recipe.
    pub fig5a_exploring_touched: BTreeMap<String, usize>,
    /// Fig. 5a for the exploring recipe recorded and trained again with [`FIG5A_RECIPE_SEEDS`] other
    /// seeds ([`exploring_recipe_seeds`]): how much the one module above owes to its seed.
    pub fig5a_exploring_over_seeds: Vec<RecipeSeedFig5a>,
    /// `oa-test`'s boxes thinner than `modrc_sim::rooms::MIN_BOX_SIDE`: boards whose tips, seen
    /// head-on, fall between the eight single rays.
    pub fig5a_thin_boards: Vec<String>,
    /// Fig. 5b: the GS network in the test room.
    pub fig5b: RunMetrics,
    /// The paper's Fig. 7 protocol in the red-period arena (seed 0).
    pub paper_protocol: PhaseMetrics,
    /// Which ablation list was run.
    pub ablation_list: Ablation,
    /// The ablation, one row per variant.
    pub ablation: Vec<AblationRow>,
    /// The ablation's best constructions rerun at the shipped S&CM size (empty when the ablation
    /// ran at that size).
    pub final_round: Vec<AblationRow>,
    /// The default variant: the final round's best, else the ablation's.
    pub default_variant: ScmVariant,
    /// Fig. 8/9: the default hierarchy in the red-period arena (seed 0).
    pub fig8: PhaseMetrics,
    /// The default hierarchy in the red-period arena over seeds.
    pub red_period_over_seeds: Vec<PhaseMetrics>,
    /// The same runs driven by the switch teacher over the default's OA teacher (`RedSwitch`, what
    /// the demonstrated construction imitates): what its sensors let a hand-written controller do.
    pub switch_teacher_red_period: Vec<PhaseMetrics>,
    /// Table I.
    pub table1: Table1,
    /// Scenario 1 with the red object at each of [`SCENARIO1_PLACEMENTS`].
    pub scenario1_placements: Vec<Scenario1Placement>,
    /// Fig. 10b over seeds.
    pub risky: Risky,
    /// Seeded random rooms, one run per room.
    pub unseen_rooms: UnseenRooms,
    /// Every plot written (relative to the output directory).
    pub plots: Vec<String>,
    /// The default hierarchy's weight blobs, OA, GS and S&CM (relative to the output directory),
    /// for `modrc run --controller hierarchy` (N(0, 1) weights; the firmware's are
    /// [`Results::firmware_blobs`]).
    pub blobs: Vec<String>,
    /// The firmware's round: the [`FIRMWARE_CANDIDATES`] best constructions (of the final round,
    /// else of the ablation) retrained at the shipped sizes with uniform Q15 recurrent weights
    /// (which the firmware regenerates on the robot, `SeededQ15`), run and scored like finalists.
    pub firmware_round: Vec<AblationRow>,
    /// The best of them (of equal scores the first), the firmware's hierarchy, run and scored again
    /// on the reported seeds.
    pub firmware: AblationRow,
    /// Its blobs (relative to the output directory), for `firmware_vectors --blobs`.
    pub firmware_blobs: Vec<String>,
    /// Wall-clock seconds of the whole reproduction.
    pub wall_clock_s: f64,
}

/// [`Perturbation`] as JSON.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PerturbationJson {
    /// Start position offset bound, metres.
    pub position_m: f64,
    /// Start heading offset bound, radians.
    pub heading_rad: f64,
    /// Distance sensor noise σ, 0..255 units.
    pub sensor_noise: f64,
}

/// Table I over seeds.
#[derive(Clone, Debug, Serialize)]
pub struct Table1 {
    /// RC (default hierarchy), scenario 1.
    pub rc_s1: ReachSummary,
    /// RC, scenario 2.
    pub rc_s2: ReachSummary,
    /// Vector method over the teachers, scenario 1.
    pub vector_s1: ReachSummary,
    /// Vector method over the teachers, scenario 2.
    pub vector_s2: ReachSummary,
    /// Vector method over the default hierarchy's first layer, scenario 1.
    pub vector_modules_s1: ReachSummary,
    /// Vector method over the default hierarchy's first layer, scenario 2.
    pub vector_modules_s2: ReachSummary,
    /// The paper's hierarchy protocol, scenario 1.
    pub paper_protocol_s1: ReachSummary,
    /// The paper's hierarchy protocol, scenario 2.
    pub paper_protocol_s2: ReachSummary,
    /// The switch teacher over the default's OA teacher (the demonstrator), scenario 1.
    pub switch_teacher_s1: ReachSummary,
    /// The switch teacher, scenario 2.
    pub switch_teacher_s2: ReachSummary,
    /// The vector method (over the teachers) against the RC method, seed by seed, scenario 1.
    pub vector_vs_rc_s1: PairedTimes,
    /// Likewise, scenario 2.
    pub vector_vs_rc_s2: PairedTimes,
}

/// Table I's scenario 1 with the red object elsewhere in the same room, from the same start.
#[derive(Clone, Debug, Serialize)]
pub struct Scenario1Placement {
    /// Where the object stands, metres.
    pub object_m: [f64; 2],
    /// Its bearing from the robot's heading at the unperturbed start, seen from the robot's centre,
    /// degrees (positive = left; the camera sees ±49.75°).
    pub bearing_deg: f64,
    /// The RC method (default hierarchy).
    pub rc: ReachSummary,
    /// The vector method over the teachers.
    pub vector: ReachSummary,
    /// The switch teacher (the S&CM's demonstrator).
    pub switch_teacher: ReachSummary,
    /// The vector method against the RC method, seed by seed.
    pub vector_vs_rc: PairedTimes,
}

/// Where [`Scenario1Placement`] puts the red object in `scenario1`'s room, metres: ahead of,
/// beside and behind the start; the third is `scenario1`'s own.
pub const SCENARIO1_PLACEMENTS: [[f64; 2]; 6] =
    [[-0.6, 0.35], [0.0, 0.35], [0.6, 0.3], [0.6, 0.0], [0.6, -0.35], [0.0, -0.35]];

/// Bearing of `point` from the heading of `pose`, degrees in (−180, 180], positive = left.
fn bearing_deg(pose: Pose, point: Vec2) -> f64 {
    let offset = point - pose.position;
    wrap_angle(offset.y.atan2(offset.x) - pose.heading).to_degrees()
}

/// Fig. 10b over seeds.
#[derive(Clone, Debug, Serialize)]
pub struct Risky {
    /// Default hierarchy.
    pub rc: Vec<RunMetrics>,
    /// Vector method over the teachers (the paper's baseline).
    pub vector: Vec<RunMetrics>,
    /// Vector method over the default hierarchy's own first layer.
    pub vector_modules: Vec<RunMetrics>,
}

/// The seeded random rooms `room-0..room-<rooms>` (`modrc_sim::rooms`): arenas that neither the
/// training nor any choice saw, one run per room, with the distance sensors' noise of Table I.
#[derive(Clone, Debug, Serialize)]
pub struct UnseenRooms {
    /// Rooms, `room-0` onwards.
    pub rooms: usize,
    /// The default hierarchy to the red object (runs stop at the first catch, Table I's limit).
    pub rc: RoomReach,
    /// The firmware's hierarchy, likewise.
    pub firmware: RoomReach,
    /// The switch teacher over the default's OA teacher, likewise.
    pub switch_teacher: RoomReach,
    /// The vector method over the teachers, likewise.
    pub vector: RoomReach,
    /// The default hierarchy's OA module alone, Fig. 5a's steps per room.
    pub oa_module: Vec<RunMetrics>,
    /// Its teacher alone, likewise.
    pub oa_teacher: Vec<RunMetrics>,
}

/// One controller's runs to the red object in the unseen rooms, and their summary.
#[derive(Clone, Debug, Serialize)]
pub struct RoomReach {
    /// Over all rooms.
    pub summary: ReachSummary,
    /// One run per room, in room order.
    pub runs: Vec<RunMetrics>,
}

/// The ablation's variants around the paper's protocol: the short list, or the full one (fill,
/// speed source, noises, direct inputs, size, data length, weight scheme).
pub fn ablation_variants(neurons: u32, list: Ablation) -> Vec<ScmVariant> {
    let paper = ScmVariant::paper(neurons);
    let v = |name: &str, f: &dyn Fn(&mut ScmVariant)| {
        let mut x = ScmVariant { name: name.into(), ..paper.clone() };
        f(&mut x);
        x
    };
    let best_guess = |x: &mut ScmVariant| {
        x.fill = 0.0;
        x.speeds_from_modules = true;
        x.feedback_noise = 0.1;
        x.construction = Construction::RedGated;
    };
    let demonstrated = |x: &mut ScmVariant| {
        x.construction = Construction::Demonstrated;
        x.speeds_from_modules = true;
        x.feedback_noise = 0.1;
    };
    // The same two constructions over the exploring first layer.
    let exploring = [
        v(EXPLORING_DEMONSTRATED, &|x| {
            demonstrated(x);
            x.oa_recipe = OaRecipe::Exploring;
        }),
        v("exploring OA, demonstrated switch + 2 DAgger rounds", &|x| {
            demonstrated(x);
            x.oa_recipe = OaRecipe::Exploring;
            x.dagger_rounds = 2;
        }),
        v("exploring OA, demonstrated switch + 4 DAgger rounds", &|x| {
            demonstrated(x);
            x.oa_recipe = OaRecipe::Exploring;
            x.dagger_rounds = 4;
        }),
        v("exploring OA, red-gated, fill 0, module speeds, y_prev noise 0.1", &|x| {
            best_guess(x);
            x.oa_recipe = OaRecipe::Exploring;
        }),
    ];
    if list == Ablation::Short {
        return vec![
            paper.clone(),
            v("fill 0, module speeds, y_prev noise 0.1 (Fig. 7)", &|x| {
                best_guess(x);
                x.construction = Construction::Fig7;
            }),
            v("red-gated, fill 0, module speeds, y_prev noise 0.1", &best_guess),
            v("red-gated, fill 1, teacher speeds", &|x| x.construction = Construction::RedGated),
            v(DEMONSTRATED, &demonstrated),
        ]
        .into_iter()
        .chain(exploring)
        .collect();
    }
    vec![
        paper.clone(),
        v("fill 0", &|x| x.fill = 0.0),
        v("fill 0, y_prev noise 0.1", &|x| {
            x.fill = 0.0;
            x.feedback_noise = 0.1;
        }),
        v("fill 1, module speeds", &|x| x.speeds_from_modules = true),
        v("fill 0, module speeds", &|x| {
            x.fill = 0.0;
            x.speeds_from_modules = true;
        }),
        v("fill 0, module speeds, y_prev noise 0.1 (Fig. 7)", &|x| {
            best_guess(x);
            x.construction = Construction::Fig7;
        }),
        v("red-gated, fill 1, teacher speeds", &|x| x.construction = Construction::RedGated),
        v("red-gated, fill 0, teacher speeds", &|x| {
            x.construction = Construction::RedGated;
            x.fill = 0.0;
        }),
        v("red-gated, fill 0, module speeds, y_prev noise 0.1", &best_guess),
        v("red-gated best + input noise 0.3", &|x| {
            best_guess(x);
            x.input_noise = 0.3;
        }),
        v("red-gated best, no direct inputs", &|x| {
            best_guess(x);
            x.direct_inputs = false;
        }),
        v("red-gated best, half the data", &|x| {
            best_guess(x);
            x.data_fraction = 0.5;
        }),
        v(&format!("red-gated best, {} neurons", (neurons / 2).max(20)), &|x| {
            best_guess(x);
            x.neurons = (neurons / 2).max(20);
        }),
        v("red-gated best, uniform Q15 weights", &|x| {
            best_guess(x);
            x.q15 = true;
        }),
        v(DEMONSTRATED, &demonstrated),
        v("demonstrated switch, no y_prev noise", &|x| {
            demonstrated(x);
            x.feedback_noise = 0.0;
        }),
        v("demonstrated switch + 2 DAgger rounds", &|x| {
            demonstrated(x);
            x.dagger_rounds = 2;
        }),
    ]
    .into_iter()
    .chain(exploring)
    .collect()
}

/// How many of the ablation's best constructions are rerun at the shipped S&CM size when the
/// ablation ran below it. At paper size the 300-neuron ranking did not carry over to 1200
/// neurons (seed 1: the best row caught in 17/20 red periods at 300 neurons, in 6/20 at 1200).
pub const FINALISTS: usize = 4;

/// The row that ships: the highest score, of equal scores the first listed (as `finalists`
/// ranks them and the final round keeps them).
pub fn best_row(rows: &[AblationRow]) -> Option<&AblationRow> {
    rows.iter().rev().max_by(|a, b| a.score.total_cmp(&b.score))
}

/// Keeps `item` in `best` if its score is higher than the kept one's: of equal scores the first
/// offered stays, as [`best_row`] ranks rows.
fn keep_first_best<T>(best: &mut Option<(f64, T)>, score: f64, item: T) {
    if best.as_ref().is_none_or(|(kept, _)| score > *kept) {
        *best = Some((score, item));
    }
}

/// The shipped forms (`at_shipped_size`) of the `count` best-scoring variants, best first, each
/// once; of equal scores the first listed ranks first.
fn finalists<'a>(
    scored: impl Iterator<Item = (f64, &'a ScmVariant)>,
    count: usize,
    at_shipped_size: impl Fn(&ScmVariant) -> ScmVariant,
) -> Vec<ScmVariant> {
    let mut ranked: Vec<(f64, &ScmVariant)> = scored.collect();
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut chosen: Vec<ScmVariant> = Vec::new();
    for (_, v) in ranked {
        let shipped = at_shipped_size(v);
        if chosen.len() < count && !chosen.contains(&shipped) {
            chosen.push(shipped);
        }
    }
    chosen
}

/// The ablation's demonstrated-switch variant (`RedSwitch` in `scm-train`, module speeds).
const DEMONSTRATED: &str = "demonstrated switch, module speeds, y_prev noise 0.1";

/// The demonstrated switch over the exploring first layer (`RedSwitch` over the wall follower).
const EXPLORING_DEMONSTRATED: &str = "exploring OA, demonstrated switch, module speeds, y_prev noise 0.1";

/// Constructions retrained with the firmware's weights: all of the final round's, best first.
/// Uniform Q15 weights are other random weights than the shipped N(0, 1) ones, on which the best
/// construction can do worse: with only the best 2, paper seed 2's firmware caught nothing in the
/// red period (0/20), while its third finalist passes everything.
pub const FIRMWARE_CANDIDATES: usize = FINALISTS;

/// Where `reproduce` writes the firmware's blobs, under its output directory.
pub const FIRMWARE_DIR: &str = "firmware";

/// The first seed of the selection runs. The ablation, the final round and the firmware's round
/// choose on seeds `SELECTION_SEEDS_FROM..`; every reported result of the shipped hierarchies (Fig. 8/9
/// over seeds, Table I, Fig. 10b, the firmware's row) runs on seeds `0..`, whose start poses and
/// sensor noise no choice saw.
pub const SELECTION_SEEDS_FROM: u64 = 1000;

fn seeds(from: u64, count: usize) -> Vec<u64> {
    (from..from + count as u64).collect()
}

/// The perturbation of repeated runs: ±5 cm, ±0.25 rad, σ = 2 on the distance values.
pub const PERTURBATION: Perturbation = Perturbation { position_m: 0.05, heading_rad: 0.25, sensor_noise: 2.0 };

struct Ctx<'a> {
    out: &'a Path,
    plots: Vec<String>,
}

impl Ctx<'_> {
    fn scene(&mut self, scene: &crate::plot::Scene, name: &str) -> Result<(), ToolError> {
        let [png, svg] = write_scene(scene, &self.out.join(name)).map_err(|e| ToolError::Simulation(e.to_string()))?;
        self.push(&png);
        self.push(&svg);
        Ok(())
    }

    fn series(&mut self, ts: &crate::plot::TimeSeries, name: &str) -> Result<(), ToolError> {
        let [png, svg] =
            write_time_series(ts, &self.out.join(name)).map_err(|e| ToolError::Simulation(e.to_string()))?;
        self.push(&png);
        self.push(&svg);
        Ok(())
    }

    fn push(&mut self, p: &Path) {
        let rel = p.strip_prefix(self.out).unwrap_or(p);
        self.plots.push(rel.to_string_lossy().into_owned());
    }
}

fn arena(name: &str) -> Result<modrc_sim::Arena, ToolError> {
    builtin::arena(name).map_err(|e| ToolError::Simulation(e.to_string()))
}

/// Names of `arena`'s boxes with a side below [`modrc_sim::rooms::MIN_BOX_SIDE`].
fn thin_boards(arena: &modrc_sim::Arena) -> Vec<String> {
    arena
        .objects
        .iter()
        .filter(|o| matches!(o.shape, Shape::Box { size, .. } if size.x.min(size.y) < modrc_sim::rooms::MIN_BOX_SIDE))
        .map(|o| o.name.clone())
        .collect()
}

fn finite_or(v: f64, fallback: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        fallback
    }
}

fn score(row: &AblationRow) -> f64 {
    let runs = (row.caught.trials + row.scenario1.success.trials + row.scenario2.success.trials).max(1) as f64;
    let collision_rate = row.collisions.mean.max(0.0);
    row.caught.fraction() + row.scenario1.success.fraction() + row.scenario2.success.fraction() + row.keeps_moving.fraction()
        - 0.5 * collision_rate
        - row.stalled_runs as f64 / runs
        // The hierarchy must not stall in the risky configuration (its catches there are not scored).
        - row.risky.stalled_runs as f64 / row.risky.success.trials.max(1) as f64
        // Rooms no built-in arena resembles: reach the red object, do not stall.
        + row.rooms.success.fraction()
        - row.rooms.stalled_runs as f64 / row.rooms.success.trials.max(1) as f64
        // Faster is better, a small tie-breaker (at most 0.1).
        - 0.1 * ((finite_or(row.scenario1.time_s.mean, 1000.0) + finite_or(row.scenario2.time_s.mean, 1000.0)) / 2000.0)
            .clamp(0.0, 1.0)
}

/// Evaluates one trained variant on `seed_list`: its ablation row, and its runs in the rooms
/// `room-<seed>` of `seed_list` (the row keeps only their summary).
#[allow(clippy::too_many_arguments)]
fn evaluate_variant(
    variant: &ScmVariant,
    scm: &TrainedScm,
    oa: &crate::dyn_esn::DynEsn,
    gs: &crate::dyn_esn::DynEsn,
    scale: &Scale,
    seed_list: &[u64],
    progress: &Progress,
) -> Result<(AblationRow, Vec<RunMetrics>), ToolError> {
    let agent = hierarchy_agent(oa, gs, &scm.esn, 0)?;
    let red = arena("hierarchy")?;
    let period = red_period(&red).unwrap_or((0, u64::MAX));
    let phases = sweep_map(
        &red,
        &agent,
        seed_list,
        &PERTURBATION,
        Stop::steps(scale.red_period_steps),
        progress,
        &format!("ablation {}: red period", variant.name),
        |e| (PhaseMetrics::of(e, period), RunMetrics::of(e, "hierarchy")),
    )?;
    let reach = |name: &str, stop: Stop| -> Result<(Vec<RunMetrics>, ReachSummary), ToolError> {
        let label = format!("ablation {}: {name}", variant.name);
        let runs = sweep(&arena(name)?, &agent, seed_list, &PERTURBATION, stop, progress, &label)?;
        let summary = ReachSummary::of(&runs, stop);
        Ok((runs, summary))
    };
    let (s1_runs, s1) = reach("scenario1", scale.ablation_reach_stop())?;
    let (s2_runs, s2) = reach("scenario2", scale.ablation_reach_stop())?;
    let (_, risky) = reach("risky", Stop::steps(scale.risky_steps))?;
    // The rooms run as long as the reported ones (step 9), so that the two sets compare.
    let room_label = format!("ablation {}: rooms", variant.name);
    let room_runs =
        sweep_rooms(seed_list, &agent, PERTURBATION.sensor_noise, scale.reach_stop(), progress, &room_label)?;
    let rooms = ReachSummary::of(&room_runs, scale.reach_stop());
    let all: Vec<&RunMetrics> = phases.iter().map(|(_, r)| r).chain(&s1_runs).chain(&s2_runs).collect();
    let mut row = AblationRow {
        variant: variant.clone(),
        training: TrainingSummary::of_scm(scm, variant.neurons as usize),
        catches: Summary::of(phases.iter().map(|(p, _)| p.catches as f64)),
        caught: SuccessRate::of(phases.iter().map(|(p, _)| p.catches > 0)),
        steps_to_first_catch: Summary::of(phases.iter().filter_map(|(p, _)| p.steps_to_first_catch.map(|s| s as f64))),
        collisions: Summary::of(all.iter().map(|r| r.collisions as f64)),
        stalled_runs: all.iter().filter(|r| r.stalled).count(),
        spinning_steps: Summary::of(phases.iter().map(|(_, r)| r.spinning_steps as f64)),
        keeps_moving: SuccessRate::of(phases.iter().map(|(p, _)| p.keeps_moving())),
        gs_fraction_during: Summary::of(phases.iter().map(|(p, _)| p.during.gs_fraction)),
        gs_fraction_before: Summary::of(phases.iter().map(|(p, _)| p.before.gs_fraction)),
        scenario1: s1,
        scenario2: s2,
        risky,
        rooms,
        score: 0.0,
    };
    row.score = score(&row);
    Ok((row, room_runs))
}

/// Runs the whole reproduction and writes its outputs; returns the results.
pub fn reproduce(options: &ReproduceOptions, progress: &Progress) -> Result<Results, ToolError> {
    let started = Instant::now();
    let scale = Scale::new(options.quick);
    let sizes = scale.sizes;
    if options.seeds as u64 > SELECTION_SEEDS_FROM {
        return Err(ToolError::Options(format!(
            "{} seeds would reach the selection runs' seeds (from {SELECTION_SEEDS_FROM})",
            options.seeds
        )));
    }
    let seed_list = seeds(0, options.seeds.max(20));
    let selection_seeds = seeds(SELECTION_SEEDS_FROM, seed_list.len());
    std::fs::create_dir_all(&options.out).map_err(|e| ToolError::io(&options.out, e))?;
    let mut ctx = Ctx { out: &options.out, plots: Vec::new() };
    let note = |s: &str| progress.note(s);

    // 1. Demonstrations and the first layer.
    note(&format!("recording demonstrations ({} + {} steps)", sizes.oa_rows, sizes.gs_rows));
    let demos = record_demonstrations(&sizes, options.seed, progress)?;
    note(&format!("training OA ({}) and GS ({})", sizes.oa_neurons, sizes.gs_neurons));
    let (oa, gs) = train_first_layer(&demos, &sizes, Scheme::NormalF32, options.seed, progress)?;
    let mut training = vec![
        TrainingSummary::of("oa", sizes.oa_neurons as usize, &oa.report),
        TrainingSummary::of("gs", sizes.gs_neurons as usize, &gs.report),
    ];

    // 2. Fig. 5.
    note("Fig. 5a/5b");
    let oa_test = arena("oa-test")?;
    let starts = Perturbation { position_m: 0.45, heading_rad: std::f64::consts::PI, sensor_noise: 0.0 };
    let fig5a_runs = |oa: &DynEsn| -> Result<Vec<Episode>, ToolError> {
        let agent = module_agent(oa)?;
        (0..4u64)
            .map(|s| {
                let p = if s == 0 { Perturbation::NONE } else { starts };
                run_seeded(&oa_test, &agent, s, &p, Stop::steps(scale.fig5_steps))
            })
            .collect()
    };
    let fig5a_scene = |ctx: &mut Ctx<'_>, runs: &[Episode], title: &str, stem: &str| -> Result<(), ToolError> {
        let mut scene = arena_scene(&oa_test, title);
        let shades = [Shade::Black, Shade::Gray, Shade::Blue, Shade::Green];
        for (i, e) in runs.iter().enumerate() {
            scene.trajectories.push(trajectory(e, shades[i % 4], &format!("start {}", i + 1)));
            scene.crosses.extend(collision_points(e));
        }
        ctx.scene(&scene, stem)
    };
    let runs = fig5a_runs(&oa.esn)?;
    let fig5a: Vec<RunMetrics> = runs.iter().map(|e| RunMetrics::of(e, "learned OA")).collect();
    let fig5a_touched = collisions_by_solid(&oa_test, &runs);
    fig5a_scene(&mut ctx, &runs, "Fig. 5a: learned OA network, unseen room, 4000 steps from 4 starts", "fig5a_oa")?;
    note("Fig. 5a with the exploring OA recipe (wall follower, action and y_prev noise, DAgger)");
    let exploring = train_exploring_oa(
        EXPLORING_OA_TEACHER,
        &demos.exploring.oa,
        &sizes,
        Scheme::NormalF32,
        options.seed,
        progress,
    )?;
    let oa_of = |recipe: OaRecipe| match recipe {
        OaRecipe::Paper => &oa.esn,
        OaRecipe::Exploring => &exploring.esn,
    };
    training.push(TrainingSummary::of("oa (exploring recipe)", sizes.oa_neurons as usize, &exploring.report));
    let runs = fig5a_runs(&exploring.esn)?;
    let fig5a_exploring: Vec<RunMetrics> = runs.iter().map(|e| RunMetrics::of(e, EXPLORING_OA_LABEL)).collect();
    let fig5a_exploring_touched = collisions_by_solid(&oa_test, &runs);
    fig5a_scene(&mut ctx, &runs, "Fig. 5a, exploring OA recipe (wall-follower teacher)", "fig5a_oa_exploring")?;
    let bar = progress.bar(FIG5A_RECIPE_SEEDS as u64, "Fig. 5a, exploring recipe over more seeds");
    let fig5a_exploring_over_seeds =
        map_ordered(&exploring_recipe_seeds(options.seed, FIG5A_RECIPE_SEEDS), &bar, |&s| {
            let quiet = Progress::hidden();
            let data = record_exploring_oa(EXPLORING_OA_TEACHER, &sizes, s, &quiet)?;
            let module = train_exploring_oa(EXPLORING_OA_TEACHER, &data, &sizes, Scheme::NormalF32, s, &quiet)?;
            Ok(RecipeSeedFig5a::of(s, &fig5a_runs(&module.esn)?))
        })
        .into_iter()
        .collect::<Result<Vec<_>, ToolError>>()?;

    let gs_test = arena("gs-test")?;
    let fig5b_run =
        run_seeded(&gs_test, &module_agent(&gs.esn)?, 0, &Perturbation::NONE, Stop::steps(scale.fig5_steps))?;
    let fig5b = RunMetrics::of(&fig5b_run, "learned GS");
    let mut scene = arena_scene(&gs_test, "Fig. 5b: learned GS network, target at 1 → 2 → 3 → 4");
    scene.trajectories.push(trajectory(&fig5b_run, Shade::Black, "learned GS"));
    ctx.scene(&scene, "fig5b_gs")?;

    // 3. The paper's protocol.
    let red = arena("hierarchy")?;
    let period = red_period(&red).unwrap_or((0, u64::MAX));
    note(&format!("S&CM by the paper's Fig. 7 protocol ({} neurons)", sizes.scm_neurons));
    let paper_variant = ScmVariant::paper(sizes.scm_neurons);
    let paper_scm = train_scm_variant(&demos, &oa.esn, &gs.esn, &paper_variant, options.seed, progress)?;
    training.push(TrainingSummary {
        module: "scm (paper protocol)".into(),
        ..TrainingSummary::of_scm(&paper_scm, sizes.scm_neurons as usize)
    });
    let paper_agent = hierarchy_agent(&oa.esn, &gs.esn, &paper_scm.esn, options.seed)?;
    let paper_run = run_seeded(&red, &paper_agent, 0, &Perturbation::NONE, Stop::steps(scale.red_period_steps))?;
    let paper_protocol = PhaseMetrics::of(&paper_run, period);
    let mut scene = arena_scene(&red, "Fig. 8, paper's Fig. 7 protocol (fill 1, teacher speeds)");
    scene.trajectories = behaviour_trajectories(&paper_run);
    ctx.scene(&scene, "fig8_paper_protocol")?;

    // 4. Ablation.
    let variants = ablation_variants(scale.ablation_neurons, options.ablation);
    let mut ablation = Vec::new();
    for v in &variants {
        note(&format!("ablation: {} ({})", v.name, v.describe()));
        let layer_oa = oa_of(v.oa_recipe);
        let scm = train_scm_variant(&demos, layer_oa, &gs.esn, v, options.seed, &Progress::hidden())?;
        ablation.push(evaluate_variant(v, &scm, layer_oa, &gs.esn, &scale, &selection_seeds, progress)?.0);
    }
    // The ablation chooses how the S&CM is trained; the shipped hierarchy keeps the paper's size,
    // all of the data and the paper's N(0, 1) weights, whichever of those variants scored best.
    let construction = |v: &ScmVariant| ScmVariant {
        name: String::new(),
        neurons: sizes.scm_neurons,
        data_fraction: 1.0,
        q15: false,
        ..v.clone()
    };
    // Named after the listed variant with this construction at the ablation's own size and data.
    let shipped_name = |v: &ScmVariant| {
        variants
            .iter()
            .find(|w| {
                w.neurons == scale.ablation_neurons
                    && w.data_fraction == 1.0
                    && !w.q15
                    && construction(w) == construction(v)
            })
            .map_or_else(|| v.name.clone(), |w| w.name.clone())
    };
    // Below the shipped size the ablation ranks the constructions but does not predict them, so
    // the best few are rerun at the shipped size; at quick size its best row is already final.
    let rerun = scale.ablation_neurons != sizes.scm_neurons;
    let contenders =
        finalists(ablation.iter().map(|r| (r.score, &r.variant)), if rerun { FINALISTS } else { 1 }, |v| ScmVariant {
            name: shipped_name(v),
            ..construction(v)
        });
    let mut final_round = Vec::new();
    let mut shipped: Option<(f64, (ScmVariant, TrainedScm))> = None;
    for v in contenders {
        note(&format!("final round: {} at {} neurons", v.name, v.neurons));
        let layer_oa = oa_of(v.oa_recipe);
        let scm = train_scm_variant(&demos, layer_oa, &gs.esn, &v, options.seed, progress)?;
        let score = if rerun {
            let (row, _) = evaluate_variant(&v, &scm, layer_oa, &gs.esn, &scale, &selection_seeds, progress)?;
            final_round.push(row.clone());
            row.score
        } else {
            0.0
        };
        keep_first_best(&mut shipped, score, (v, scm));
    }
    let (default_variant, default_scm) = match shipped {
        Some((_, shipped)) => shipped,
        None => {
            let v = ScmVariant { name: paper_variant.name.clone(), ..construction(&paper_variant) };
            let scm = train_scm_variant(&demos, &oa.esn, &gs.esn, &v, options.seed, progress)?;
            (v, scm)
        }
    };
    note(&format!("default hierarchy: {} at {} neurons", default_variant.name, default_variant.neurons));
    let shipped_oa = oa_of(default_variant.oa_recipe);
    training.push(TrainingSummary {
        module: "scm (default)".into(),
        ..TrainingSummary::of_scm(&default_scm, default_variant.neurons as usize)
    });
    let rc = hierarchy_agent(shipped_oa, &gs.esn, &default_scm.esn, options.seed)?;
    let mut blobs = Vec::new();
    for (name, esn) in [("oa.blob", shipped_oa), ("gs.blob", &gs.esn), ("scm.blob", &default_scm.esn)] {
        crate::atomic::write_bytes(&options.out.join(name), &esn.to_blob())?;
        blobs.push(name.to_string());
    }

    // 5. Fig. 8/9.
    note("Fig. 8/9");
    let fig8_run = run_seeded(&red, &rc, 0, &Perturbation::NONE, Stop::steps(scale.red_period_steps))?;
    let fig8 = PhaseMetrics::of(&fig8_run, period);
    let mut scene = arena_scene(&red, "Fig. 8: default hierarchy with a red period (black OA, gray GS)");
    scene.trajectories = behaviour_trajectories(&fig8_run);
    scene.crosses = collision_points(&fig8_run);
    ctx.scene(&scene, "fig8_hierarchy")?;
    ctx.series(
        &fig9_series(&fig8_run, "Fig. 9: S&CM states (a) and coordinates (b); lines: red appears, caught, removed"),
        "fig9_states",
    )?;
    let red_period_runs = |agent: &Agent, label: &str| {
        let stop = Stop::steps(scale.red_period_steps);
        sweep_map(&red, agent, &seed_list, &PERTURBATION, stop, progress, label, |e| PhaseMetrics::of(e, period))
    };
    let red_period_over_seeds = red_period_runs(&rc, "red period over seeds")?;
    let switch_teacher = teacher_switch(default_variant.oa_recipe.teacher(), RedSwitchParams::DEFAULT);
    let switch_teacher_red_period = red_period_runs(&switch_teacher, "red period: switch teacher")?;

    // 6. Table I.
    note("Table I");
    let stop = scale.reach_stop();
    let vector = vector_teachers(OaTeacher::default());
    let vector_mod = vector_modules_agent(shipped_oa, &gs.esn)?;
    let s1 = arena("scenario1")?;
    let s2 = arena("scenario2")?;
    let runs = |a: &modrc_sim::Arena, agent: &Agent, label: &str| -> Result<Vec<RunMetrics>, ToolError> {
        sweep(a, agent, &seed_list, &PERTURBATION, stop, progress, label)
    };
    let reach = |a: &modrc_sim::Arena, agent: &Agent, label: &str| -> Result<ReachSummary, ToolError> {
        Ok(ReachSummary::of(&runs(a, agent, label)?, stop))
    };
    let rc_s1 = runs(&s1, &rc, "Table I: RC, scenario 1")?;
    let rc_s2 = runs(&s2, &rc, "Table I: RC, scenario 2")?;
    let vector_s1 = runs(&s1, &vector, "Table I: vector, scenario 1")?;
    let vector_s2 = runs(&s2, &vector, "Table I: vector, scenario 2")?;
    let table1 = Table1 {
        rc_s1: ReachSummary::of(&rc_s1, stop),
        rc_s2: ReachSummary::of(&rc_s2, stop),
        vector_s1: ReachSummary::of(&vector_s1, stop),
        vector_s2: ReachSummary::of(&vector_s2, stop),
        vector_modules_s1: reach(&s1, &vector_mod, "Table I: vector (modules), s1")?,
        vector_modules_s2: reach(&s2, &vector_mod, "Table I: vector (modules), s2")?,
        paper_protocol_s1: reach(&s1, &paper_agent, "Table I: paper protocol, s1")?,
        paper_protocol_s2: reach(&s2, &paper_agent, "Table I: paper protocol, s2")?,
        switch_teacher_s1: reach(&s1, &switch_teacher, "Table I: switch teacher, s1")?,
        switch_teacher_s2: reach(&s2, &switch_teacher, "Table I: switch teacher, s2")?,
        vector_vs_rc_s1: paired_times(&vector_s1, &rc_s1)?,
        vector_vs_rc_s2: paired_times(&vector_s2, &rc_s2)?,
    };
    let scenario1_placements = SCENARIO1_PLACEMENTS
        .iter()
        .map(|&[x, y]| {
            let at = Vec2::new(x, y);
            let moved = s1
                .with_target_at(at)
                .ok_or_else(|| ToolError::Simulation("scenario1 must hold exactly one target".into()))?;
            let label = |who: &str| format!("scenario 1, object at ({x}, {y}): {who}");
            let rc_runs = runs(&moved, &rc, &label("RC"))?;
            let vector_runs = runs(&moved, &vector, &label("vector"))?;
            Ok(Scenario1Placement {
                object_m: [x, y],
                bearing_deg: bearing_deg(s1.start, at),
                rc: ReachSummary::of(&rc_runs, stop),
                vector: ReachSummary::of(&vector_runs, stop),
                switch_teacher: reach(&moved, &switch_teacher, &label("switch teacher"))?,
                vector_vs_rc: paired_times(&vector_runs, &rc_runs)?,
            })
        })
        .collect::<Result<Vec<_>, ToolError>>()?;
    for (a, name, title) in [
        (&s1, "fig10a_scenario1", "Fig. 10a, scenario 1: RC (gray) vs vector method (black)"),
        (&s2, "fig10a_scenario2", "Fig. 10a, scenario 2 (obstacle A): RC (gray) vs vector method (black)"),
    ] {
        let mut scene = arena_scene(a, title);
        let e_rc = run_seeded(a, &rc, 0, &Perturbation::NONE, stop)?;
        let e_v = run_seeded(a, &vector, 0, &Perturbation::NONE, stop)?;
        scene.trajectories.push(trajectory(&e_v, Shade::Black, "vector method"));
        scene.trajectories.push(trajectory(&e_rc, Shade::Gray, "RC hierarchy"));
        ctx.scene(&scene, name)?;
    }

    // 7. Fig. 10b.
    note("Fig. 10b");
    let risky_arena = arena("risky")?;
    let risky_stop = Stop::steps(scale.risky_steps);
    let risky = Risky {
        rc: sweep(&risky_arena, &rc, &seed_list, &PERTURBATION, risky_stop, progress, "risky: RC")?,
        vector: sweep(&risky_arena, &vector, &seed_list, &PERTURBATION, risky_stop, progress, "risky: vector")?,
        vector_modules: sweep(
            &risky_arena,
            &vector_mod,
            &seed_list,
            &PERTURBATION,
            risky_stop,
            progress,
            "risky: vector (modules)",
        )?,
    };
    let mut scene = arena_scene(&risky_arena, "Fig. 10b: risky configuration, RC (gray) vs vector method (black)");
    let e_rc = run_seeded(&risky_arena, &rc, 0, &Perturbation::NONE, risky_stop)?;
    let e_v = run_seeded(&risky_arena, &vector, 0, &Perturbation::NONE, risky_stop)?;
    scene.trajectories.push(trajectory(&e_v, Shade::Black, "vector method"));
    scene.trajectories.push(trajectory(&e_rc, Shade::Gray, "RC hierarchy"));
    ctx.scene(&scene, "fig10b_risky")?;

    // 8. The firmware's hierarchy: the best constructions again, with uniform Q15 weights.
    let ranked = if final_round.is_empty() { &ablation } else { &final_round };
    let candidates = finalists(ranked.iter().map(|r| (r.score, &r.variant)), FIRMWARE_CANDIDATES, |v| ScmVariant {
        name: format!("{} (uniform Q15)", shipped_name(v)),
        q15: true,
        ..construction(v)
    });
    let mut firmware_round = Vec::new();
    let mut firmware: Option<(f64, (AblationRow, TrainedHierarchy))> = None;
    for v in candidates {
        note(&format!("the firmware's hierarchy: {} at {} neurons", v.name, v.neurons));
        let net = train_hierarchy(&demos, &sizes, &v, options.seed, progress)?;
        let (row, _) = evaluate_variant(&v, &net.scm, &net.oa.esn, &net.gs.esn, &scale, &selection_seeds, progress)?;
        firmware_round.push(row.clone());
        keep_first_best(&mut firmware, row.score, (row, net));
    }
    let (_, (chosen, net)) =
        firmware.ok_or_else(|| ToolError::Options("no construction for the firmware's hierarchy".into()))?;
    note(&format!("the firmware's hierarchy on the reported seeds: {}", chosen.variant.name));
    // Its rooms are the reported ones (step 9's): `seed_list` is `room-0` onwards.
    let (firmware, firmware_room_runs) =
        evaluate_variant(&chosen.variant, &net.scm, &net.oa.esn, &net.gs.esn, &scale, &seed_list, progress)?;
    std::fs::create_dir_all(options.out.join(FIRMWARE_DIR))
        .map_err(|e| ToolError::io(options.out.join(FIRMWARE_DIR), e))?;
    let mut firmware_blobs = Vec::new();
    for (name, esn) in [("oa.blob", &net.oa.esn), ("gs.blob", &net.gs.esn), ("scm.blob", &net.scm.esn)] {
        let file = format!("{FIRMWARE_DIR}/{name}");
        crate::atomic::write_bytes(&options.out.join(&file), &esn.to_blob())?;
        firmware_blobs.push(file);
    }

    // 9. Unseen rooms.
    note("unseen rooms");
    // `room-0` onwards, as many as seeds: the firmware's evaluation above ran the same rooms.
    let rooms = &seed_list;
    let noise = PERTURBATION.sensor_noise;
    let room_reach = |agent: &Agent, label: &str| -> Result<RoomReach, ToolError> {
        let runs = sweep_rooms(rooms, agent, noise, stop, progress, label)?;
        Ok(RoomReach { summary: ReachSummary::of(&runs, stop), runs })
    };
    let oa_alone =
        |agent: &Agent, label: &str| sweep_rooms(rooms, agent, noise, Stop::steps(scale.fig5_steps), progress, label);
    let unseen_rooms = UnseenRooms {
        rooms: rooms.len(),
        rc: room_reach(&rc, "unseen rooms: RC")?,
        firmware: RoomReach { summary: firmware.rooms.clone(), runs: firmware_room_runs },
        switch_teacher: room_reach(&switch_teacher, "unseen rooms: switch teacher")?,
        vector: room_reach(&vector, "unseen rooms: vector")?,
        oa_module: oa_alone(&module_agent(shipped_oa)?, "unseen rooms: OA module")?,
        oa_teacher: oa_alone(&teacher_oa(default_variant.oa_recipe.teacher()), "unseen rooms: OA teacher")?,
    };
    let room0 = crate::record::room(0)?;
    let mut scene = arena_scene(&room0, "An unseen room (room-0): RC (gray) vs vector method (black)");
    let room_noise = Perturbation { sensor_noise: noise, ..Perturbation::NONE };
    let e_rc = run_seeded(&room0, &rc, 0, &room_noise, stop)?;
    let e_v = run_seeded(&room0, &vector, 0, &room_noise, stop)?;
    scene.trajectories.push(trajectory(&e_v, Shade::Black, "vector method"));
    scene.trajectories.push(trajectory(&e_rc, Shade::Gray, "RC hierarchy"));
    scene.crosses.extend(collision_points(&e_rc));
    ctx.scene(&scene, "unseen_room0")?;

    let results = Results {
        quick: options.quick,
        seeds: seed_list.len(),
        selection_seeds_from: SELECTION_SEEDS_FROM,
        scale,
        perturbation: PerturbationJson {
            position_m: PERTURBATION.position_m,
            heading_rad: PERTURBATION.heading_rad,
            sensor_noise: PERTURBATION.sensor_noise,
        },
        training,
        fig5a,
        fig5a_exploring,
        fig5a_touched,
        fig5a_exploring_touched,
        fig5a_exploring_over_seeds,
        fig5a_thin_boards: thin_boards(&oa_test),
        fig5b,
        paper_protocol,
        ablation_list: options.ablation,
        ablation,
        final_round,
        default_variant,
        fig8,
        red_period_over_seeds,
        switch_teacher_red_period,
        table1,
        scenario1_placements,
        risky,
        unseen_rooms,
        plots: ctx.plots.clone(),
        blobs,
        firmware_round,
        firmware,
        firmware_blobs,
        wall_clock_s: started.elapsed().as_secs_f64(),
    };
    write_json(&options.out.join("results.json"), &results)
        .map_err(|e| ToolError::io(options.out.join("results.json"), e))?;
    super::report_md::write_report(&results, &options.out.join("report.md"))
        .map_err(|e| ToolError::io(options.out.join("report.md"), e))?;
    Ok(results)
}

/// `mean ± sd` of a time summary in the paper's `4m 11s` style.
pub fn time_pm(s: &Summary) -> String {
    if s.count == 0 {
        "—".into()
    } else {
        format!("{} ± {}", minutes_seconds(s.mean), minutes_seconds(s.sd))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bearings_are_from_the_heading_positive_left_and_wrapped_into_a_half_open_turn() {
        let facing_up = Pose::new(-0.5, -0.2, std::f64::consts::FRAC_PI_2);
        let at = |x: f64, y: f64| bearing_deg(facing_up, Vec2::new(x, y));
        assert!(at(-0.5, 1.0).abs() < 1e-9, "straight ahead");
        assert!((at(-1.0, -0.2) - 90.0).abs() < 1e-9, "left");
        assert!((at(0.5, -0.2) + 90.0).abs() < 1e-9, "right");
        assert!((at(-0.5, -1.0) - 180.0).abs() < 1e-9, "behind is +180, not -180");
    }

    #[test]
    fn the_third_placement_is_scenario_1s_own_and_out_of_view_at_the_start() {
        let scenario1 = builtin::arena("scenario1").unwrap();
        let [x, y] = SCENARIO1_PLACEMENTS[2];
        assert_eq!(scenario1.routes[0].positions, vec![Vec2::new(x, y)], "the third placement is scenario 1's own");
        assert!(
            bearing_deg(scenario1.start, Vec2::new(x, y)) < -49.75,
            "scenario 1 starts with the object out of view"
        );
    }

    #[test]
    fn the_full_ablation_covers_every_choice_the_issue_names_and_contains_the_short_list() {
        let short = ablation_variants(300, Ablation::Short);
        let full = ablation_variants(300, Ablation::Full);
        assert!(short.iter().all(|v| full.contains(v)), "the short list is part of the full one");
        let paper = ScmVariant::paper(300);
        assert_eq!(full[0], paper);
        let differs = |f: &dyn Fn(&ScmVariant) -> bool| full.iter().any(f);
        assert!(differs(&|v| v.fill != paper.fill));
        assert!(differs(&|v| v.speeds_from_modules != paper.speeds_from_modules));
        assert!(differs(&|v| v.feedback_noise != paper.feedback_noise));
        assert!(differs(&|v| v.input_noise != paper.input_noise));
        assert!(differs(&|v| v.direct_inputs != paper.direct_inputs));
        assert!(differs(&|v| v.neurons != paper.neurons));
        assert!(differs(&|v| v.data_fraction != paper.data_fraction));
        assert!(differs(&|v| v.q15 != paper.q15));
        assert!(differs(&|v| v.oa_recipe != paper.oa_recipe));
        assert!(differs(&|v| v.dagger_rounds != paper.dagger_rounds));
        let mut names: Vec<_> = full.iter().map(|v| v.name.as_str()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), full.len(), "variant names are unique");
    }

    #[test]
    fn the_final_round_takes_the_best_distinct_constructions_first_of_equals_first() {
        let full = ablation_variants(300, Ablation::Full);
        // A size or data-length variant ships as the construction it varies.
        let shipped = |v: &ScmVariant| ScmVariant {
            name: String::new(),
            neurons: 1200,
            data_fraction: 1.0,
            q15: false,
            ..v.clone()
        };
        let score = |name: &str| match name {
            "red-gated best, half the data" => 3.0,
            "red-gated, fill 0, module speeds, y_prev noise 0.1" => 3.0,
            DEMONSTRATED => 2.0,
            EXPLORING_DEMONSTRATED => 2.0,
            _ => 1.0,
        };
        let pick = |count| finalists(full.iter().map(|v| (score(&v.name), v)), count, shipped);
        let by_name = |name: &str| shipped(full.iter().find(|v| v.name == name).unwrap());
        let chosen = pick(3);
        assert_eq!(chosen.len(), 3);
        // Half the data and the red-gated best share one shipped construction: it runs once.
        assert_eq!(chosen[0], by_name("red-gated, fill 0, module speeds, y_prev noise 0.1"));
        assert_eq!(chosen[1], by_name(DEMONSTRATED), "of equal scores the first listed");
        assert_eq!(chosen[2], by_name(EXPLORING_DEMONSTRATED));
        assert_eq!(pick(1), chosen[..1]);
        assert!(pick(0).is_empty());
        assert!(chosen.iter().all(|v| v.neurons == 1200 && v.data_fraction == 1.0 && !v.q15));
    }

    #[test]
    fn more_seeds_than_the_selection_runs_leave_free_is_an_error_before_anything_is_written() {
        let out = std::env::temp_dir().join(format!("modrc-too-many-seeds-{}", std::process::id()));
        let options =
            ReproduceOptions { quick: true, out: out.clone(), seeds: 1001, seed: 1, ablation: Ablation::Short };
        let err = reproduce(&options, &Progress::hidden()).expect_err("too many seeds");
        assert!(matches!(err, ToolError::Options(_)), "{err}");
        assert!(!out.exists(), "nothing written");
    }

    #[test]
    fn the_kept_best_is_the_first_of_the_highest_scores() {
        let mut best = None;
        for (score, name) in [(1.0, "a"), (3.0, "b"), (2.0, "c"), (3.0, "d")] {
            keep_first_best(&mut best, score, name);
        }
        assert_eq!(best, Some((3.0, "b")));
    }
}
