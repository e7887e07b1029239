//! `modrc reproduce`: the paper end to end from nothing, on built-in defaults.
//!
//! 1. record both demonstrations (§IV, Fig. 4) and train OA and GS at the paper's sizes;
//! 2. Fig. 5a: the OA network for 4000 steps in the unseen `oa-test` room from several starts,
//!    and the same for an OA module trained by the exploring recipe (`train_exploring_oa`), and
//!    for that recipe recorded and trained again with [`FIG5A_RECIPE_SEEDS`] other seeds; the
//!    exploring recipe again with other inputs ([`OaInputs`](super::pipeline::OaInputs): readings
//!    mapped at the wall follower's follow gate, small input weights, both); all of it again
//!    with lobe sensors, which see a 2 cm board's tip;
//!    Fig. 5b: the GS network in `gs-test`, the target shown at 1 → 2 → 3 → 4;
//! 3. the S&CM trained by the paper's Fig. 7 protocol as written, run in the red-period arena;
//! 4. an ablation over the choices Fig. 7 leaves open, ≥ 20 seeds per variant
//!    ([`super::ablation`]); the best variant becomes the default hierarchy (retrained at the
//!    paper's size);
//! 5. Fig. 8/9 with the default hierarchy, and its red period over seeds, starting where the
//!    paper's does and at other times ([`super::red_period::spread_starts`]);
//! 6. Table I (scenario 1 and 2, RC vs vector method, ≥ 20 seeds), scenario 1 again with the red
//!    object at each of [`SCENARIO1_PLACEMENTS`], and the Fig. 10a plots;
//! 7. Fig. 10b: the risky configuration over seeds;
//! 8. the firmware's hierarchy: the best constructions retrained with the uniform Q15 weights the
//!    firmware regenerates, measured like finalists, the best one's blobs in `firmware/`;
//! 9. unseen rooms: the shipped and the firmware's hierarchy, the switch teacher and the vector
//!    method, and the first layer's OA module alone, in seeded random rooms (`modrc_sim::rooms`)
//!    that no choice saw;
//!
//! then `report.md`, `results.json` and the PNG + SVG plots, all written atomically into `--out`.
//! [`reproduce`] reads as that list: one method of its private `Reproduction` per step (step 2's,
//! with Fig. 5's results, in the submodule `fig5`).
//!
//! Every choice (steps 4 and 8) is made on selection runs, seeds from [`SELECTION_SEEDS_FROM`]
//! (start poses and sensor noise in the paper's arenas, and rooms `room-<seed>`); every result
//! reported for a shipped hierarchy runs on seeds `0..`, which no choice saw.
//!
//! `--quick` runs the same with small reservoirs, short demonstrations and the ablation at quick
//! size. Independent runs use both cores (rayon).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use modrc_sim::geometry::{wrap_angle, Vec2};
use modrc_sim::{builtin, Pose, SimConfig};
use serde::Serialize;

use super::ablation::{
    ablation_variants, evaluate_variant, finalists, keep_first_best, Ablation, AblationRow, FINALISTS,
};
use super::closed_loop::{teacher_oa, teacher_switch, vector_teachers, Agent, Episode, Perturbation, Stop};
use super::evaluate::{
    paired_times, run_seeded_with, sweep, sweep_map, sweep_red_period_starts, sweep_rooms, Conditions, ReachSummary,
};
use super::figures::{arena_scene, behaviour_trajectories, collision_points, fig9_series, trajectory};
use super::metrics::RunMetrics;
use super::parallel::map_ordered;
use super::pipeline::{
    hierarchy_agent, module_agent, record_demonstrations, train_first_layer, train_scm_variant, vector_modules_agent,
    Demonstrations, Modules, ScmVariant, Sizes, TrainedHierarchy, TrainedScm,
};
use super::red_period::{red_period, spread_starts, PhaseMetrics, RedPeriodStarts};
use super::stats::{PairedTimes, Summary};
use crate::dyn_esn::DynEsn;
use crate::error::ToolError;
use crate::plot::{write_scene, write_time_series, Shade};
use crate::progress::Progress;
use crate::record::{OaTeacher, SearchTurn, SensorModel};
use crate::report::{minutes_seconds, write_json};
use crate::scm::FirstLayer;
use crate::train::{Scheme, TrainReport};

mod fig5;

use fig5::thin_boards;
pub use fig5::{
    Fig5aInputs, Fig5aWithSensors, RecipeSeedFig5a, FIG5A_RECIPE_SEEDS, FIG5A_STARTS, FOLLOW_GATE_SMALL_WEIGHTS_PLOT,
};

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
    /// The distance sensors of every recording and run.
    pub sensors: SensorModel,
    /// The switch teacher's search turn (its demonstrations, DAgger labels and own runs).
    pub search: SearchTurn,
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

    pub(super) fn of_scm(t: &TrainedScm, neurons: usize) -> Self {
        Self {
            speed_inputs_nrmse: Some(t.speed_inputs_nrmse),
            degenerate: Some(t.degenerate.is_some()),
            ..Self::of("scm", neurons, &t.report)
        }
    }
}

/// Everything `results.json` holds.
#[derive(Clone, Debug, Serialize)]
pub struct Results {
    /// Quick or paper size.
    pub quick: bool,
    /// The pipeline seed (`--seed`): the demonstrations and the reservoirs.
    pub pipeline_seed: u64,
    /// Seeds per repeated experiment: `0..seeds` for the reported results.
    pub seeds: usize,
    /// The selection runs (ablation, final round, firmware's round) use seeds
    /// `selection_seeds_from..selection_seeds_from + seeds` instead ([`SELECTION_SEEDS_FROM`]).
    pub selection_seeds_from: u64,
    /// The scale used.
    pub scale: Scale,
    /// The distance sensors of every recording and run (`--sensors`).
    pub sensors: SensorModel,
    /// The switch teacher's search turn (`--search`).
    pub search: SearchTurn,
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
    /// seeds ([`exploring_recipe_seeds`](super::pipeline::exploring_recipe_seeds)): how much the one
    /// module above owes to its seed.
    pub fig5a_exploring_over_seeds: Vec<RecipeSeedFig5a>,
    /// Fig. 5a for the exploring recipe with other inputs: readings mapped at the follow gate,
    /// small input weights, and both, in that order.
    pub fig5a_inputs: Vec<Fig5aInputs>,
    /// `oa-test`'s boxes thinner than `modrc_sim::rooms::MIN_BOX_SIDE`: boards whose tips, seen
    /// head-on, fall between the eight single rays.
    pub fig5a_thin_boards: Vec<String>,
    /// Fig. 5a with lobe sensors, which see such a tip (`null` when `--sensors lobe` ran it above).
    pub fig5a_lobe: Option<Fig5aWithSensors>,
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
    /// The red period over the same seeds, each starting at its own time (the paper's among
    /// them): from every point of a loop round the room, not only the paper's one.
    pub red_period_starts: RedPeriodStarts,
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
    wrap_angle(libm::atan2(offset.y, offset.x) - pose.heading).to_degrees()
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

/// The plots written so far, relative to the output directory.
struct Plots<'a> {
    out: &'a Path,
    written: Vec<String>,
}

impl Plots<'_> {
    fn scene(&mut self, scene: &crate::plot::Scene, name: &str) -> Result<(), ToolError> {
        let [png, svg] = write_scene(scene, &self.out.join(name))?;
        self.push(&png);
        self.push(&svg);
        Ok(())
    }

    fn series(&mut self, ts: &crate::plot::TimeSeries, name: &str) -> Result<(), ToolError> {
        let [png, svg] = write_time_series(ts, &self.out.join(name))?;
        self.push(&png);
        self.push(&svg);
        Ok(())
    }

    fn push(&mut self, p: &Path) {
        let rel = p.strip_prefix(self.out).unwrap_or(p);
        self.written.push(rel.to_string_lossy().into_owned());
    }
}

fn arena(name: &str) -> Result<modrc_sim::Arena, ToolError> {
    builtin::arena(name).map_err(|e| ToolError::Arena { name: name.to_owned(), message: e.to_string() })
}

/// What the ablation and the final round chose.
struct Choice {
    /// The ablation's variants, as listed.
    variants: Vec<ScmVariant>,
    ablation: Vec<AblationRow>,
    final_round: Vec<AblationRow>,
    /// The shipped construction at the shipped size, and its S&CM.
    variant: ScmVariant,
    scm: TrainedScm,
}

/// The controllers compared in Table I, Fig. 10 and the rooms.
struct Contestants {
    /// The default hierarchy (the RC method).
    rc: Agent,
    /// The vector method over the teachers (the paper's baseline).
    vector: Agent,
    /// The vector method over the default hierarchy's first layer.
    vector_modules: Agent,
    /// The hierarchy of the paper's Fig. 7 protocol as written.
    paper_protocol: Agent,
    /// The switch teacher over the default's OA teacher (the demonstrator).
    switch_teacher: Agent,
}

/// `arena`'s plan with one run of the vector method (black) and one of the RC method (gray),
/// seed 0 under `conditions`, to `stop`; and the RC method's run.
fn versus_scene(
    conditions: &Conditions,
    arena: &modrc_sim::Arena,
    c: &Contestants,
    stop: Stop,
    title: &str,
) -> Result<(crate::plot::Scene, Episode), ToolError> {
    let mut scene = arena_scene(arena, title);
    let rc = run_seeded_with(conditions, arena, &c.rc, 0, stop)?;
    let vector = run_seeded_with(conditions, arena, &c.vector, 0, stop)?;
    scene.trajectories.push(trajectory(&vector, Shade::Black, "vector method"));
    scene.trajectories.push(trajectory(&rc, Shade::Gray, "RC hierarchy"));
    Ok((scene, rc))
}

/// The firmware's round and its chosen hierarchy.
struct Firmware {
    round: Vec<AblationRow>,
    /// The chosen one, run and scored again on the reported seeds.
    row: AblationRow,
    /// Its runs in the reported rooms.
    room_runs: Vec<RunMetrics>,
    blobs: Vec<String>,
}

/// The S&CM construction of `v` as it ships: at the paper's size (`sizes`), on all of the data,
/// with the N(0, 1) weights, whichever size, data share or weights the ablation varied.
fn shipped_construction(v: &ScmVariant, sizes: &Sizes) -> ScmVariant {
    ScmVariant { name: String::new(), neurons: sizes.scm_neurons, data_fraction: 1.0, q15: false, ..v.clone() }
}

/// What every step of one reproduction shares.
struct Reproduction<'a> {
    options: &'a ReproduceOptions,
    progress: &'a Progress,
    scale: Scale,
    /// The simulator of every recording and run (`--sensors`).
    sim: SimConfig,
    /// Seeds of the reported runs, `0..`.
    reported: Vec<u64>,
    /// Seeds of the selection runs, from [`SELECTION_SEEDS_FROM`].
    selection: Vec<u64>,
    plots: Plots<'a>,
}

impl Reproduction<'_> {
    /// A line on the progress display.
    fn note(&self, s: &str) {
        self.progress.note(s);
    }

    /// The runs of `agent` on the reported seeds, perturbed by [`PERTURBATION`], to `stop`.
    fn sweep(
        &self,
        arena: &modrc_sim::Arena,
        agent: &Agent,
        stop: Stop,
        label: &str,
    ) -> Result<Vec<RunMetrics>, ToolError> {
        sweep(&self.perturbed(), arena, agent, &self.reported, stop, self.progress, label)
    }

    /// The reported and selection runs' conditions: [`PERTURBATION`] in this reproduction's simulator.
    fn perturbed(&self) -> Conditions {
        Conditions { sim: self.sim, perturbation: PERTURBATION }
    }

    /// The single figure runs' conditions: this reproduction's simulator, unperturbed.
    fn unperturbed(&self) -> Conditions {
        Conditions { sim: self.sim, perturbation: Perturbation::NONE }
    }

    /// Step 3: the S&CM trained by the paper's Fig. 7 protocol as written, and its red-period run.
    fn paper_protocol(
        &mut self,
        demos: &Demonstrations,
        modules: &Modules,
        red: &modrc_sim::Arena,
    ) -> Result<(TrainedScm, Agent, PhaseMetrics), ToolError> {
        let neurons = self.scale.sizes.scm_neurons;
        self.note(&format!("S&CM by the paper's Fig. 7 protocol ({neurons} neurons)"));
        let (oa, gs, seed) = (&modules.paper_oa.esn, &modules.gs.esn, self.options.seed);
        let scm = train_scm_variant(demos, oa, gs, &ScmVariant::paper(neurons), seed, self.progress)?;
        let agent = hierarchy_agent(oa, gs, &scm.esn, seed)?;
        let run = run_seeded_with(&self.unperturbed(), red, &agent, 0, Stop::steps(self.scale.red_period_steps))?;
        let mut scene = arena_scene(red, "Fig. 8, paper's Fig. 7 protocol (fill 1, teacher speeds)");
        scene.trajectories = behaviour_trajectories(&run);
        self.plots.scene(&scene, "fig8_paper_protocol")?;
        let metrics = PhaseMetrics::of(&run, red_period(red).unwrap_or((0, u64::MAX)));
        Ok((scm, agent, metrics))
    }

    /// The name a shipped construction is reported under: that of the listed variant with this
    /// construction at the ablation's own size and data, else its own.
    fn shipped_name(&self, variants: &[ScmVariant], v: &ScmVariant) -> String {
        let sizes = &self.scale.sizes;
        variants
            .iter()
            .find(|w| {
                w.neurons == self.scale.ablation_neurons
                    && w.data_fraction == 1.0
                    && !w.q15
                    && shipped_construction(w, sizes) == shipped_construction(v, sizes)
            })
            .map_or_else(|| v.name.clone(), |w| w.name.clone())
    }

    /// Runs `train_and_score` on every variant in parallel, behind one progress bar, and returns
    /// the results in the variants' order. Each variant's training and runs are deterministic on
    /// their own, so the bits do not depend on the schedule; running two at a time keeps both cores
    /// busy while a DAgger round drives its one robot.
    fn for_each_variant<T: Send>(
        &self,
        label: &str,
        variants: &[ScmVariant],
        train_and_score: impl Fn(&ScmVariant) -> Result<T, ToolError> + Sync + Send,
    ) -> Result<Vec<T>, ToolError> {
        for v in variants {
            self.note(&format!("{label}: {} at {} neurons ({})", v.name, v.neurons, v.describe()));
        }
        let bar = self.progress.bar(variants.len() as u64, label);
        map_ordered(variants, &bar, train_and_score).into_iter().collect()
    }

    /// Step 4: the ablation on the selection seeds, the final round at the shipped size when the
    /// ablation ran below it, and the construction that ships (of equal scores the first).
    fn choose_hierarchy(&mut self, demos: &Demonstrations, modules: &Modules) -> Result<Choice, ToolError> {
        let (scale, seed, gs, selection, sim) =
            (self.scale, self.options.seed, &modules.gs.esn, &self.selection, self.sim);
        let quiet = Progress::hidden();
        let variants = ablation_variants(scale.ablation_neurons, self.options.ablation);
        let trained = self.for_each_variant("ablation", &variants, |v| {
            let oa = &modules.oa(v.oa_recipe).esn;
            let scm = train_scm_variant(demos, oa, gs, v, seed, &quiet)?;
            Ok((evaluate_variant(&sim, v, &scm, FirstLayer { oa, gs }, &scale, selection, &quiet)?.0, scm))
        })?;
        let (ablation, ablation_scms): (Vec<AblationRow>, Vec<TrainedScm>) = trained.into_iter().unzip();
        // Below the shipped size the ablation ranks the constructions but does not predict them, so
        // the best few are rerun at the shipped size; at quick size its best row is already final.
        let rerun = scale.ablation_neurons != scale.sizes.scm_neurons;
        let contenders =
            finalists(ablation.iter().map(|r| (r.score, &r.variant)), if rerun { FINALISTS } else { 1 }, |v| {
                ScmVariant { name: self.shipped_name(&variants, v), ..shipped_construction(v, &scale.sizes) }
            });
        let unnamed = |v: &ScmVariant| ScmVariant { name: String::new(), ..v.clone() };
        let finals = self.for_each_variant("final round", &contenders, |v| {
            let oa = &modules.oa(v.oa_recipe).esn;
            // A construction the ablation trained already (at quick size, all of them) is reused.
            let scm = match variants.iter().position(|w| unnamed(w) == unnamed(v)) {
                Some(i) => ablation_scms[i].clone(),
                None => train_scm_variant(demos, oa, gs, v, seed, &quiet)?,
            };
            let row = if rerun {
                Some(evaluate_variant(&sim, v, &scm, FirstLayer { oa, gs }, &scale, selection, &quiet)?.0)
            } else {
                None
            };
            Ok((row, scm))
        })?;
        let mut final_round = Vec::new();
        let mut shipped: Option<(f64, (ScmVariant, TrainedScm))> = None;
        for (v, (row, scm)) in contenders.into_iter().zip(finals) {
            let score = row.as_ref().map_or(0.0, |r| r.score);
            final_round.extend(row);
            keep_first_best(&mut shipped, score, (v, scm));
        }
        let (variant, scm) = match shipped {
            Some((_, shipped)) => shipped,
            None => {
                let paper = ScmVariant::paper(scale.sizes.scm_neurons);
                let v = ScmVariant { name: paper.name.clone(), ..shipped_construction(&paper, &scale.sizes) };
                let scm = train_scm_variant(demos, &modules.paper_oa.esn, gs, &v, seed, self.progress)?;
                (v, scm)
            }
        };
        self.note(&format!("default hierarchy: {} at {} neurons", variant.name, variant.neurons));
        Ok(Choice { variants, ablation, final_round, variant, scm })
    }

    /// Writes the blobs of `modules` (OA, GS, S&CM) atomically as `oa.blob`, `gs.blob` and
    /// `scm.blob` under `dir` of the output directory; their paths relative to it.
    fn write_blobs(&self, dir: &str, modules: [&DynEsn; 3]) -> Result<Vec<String>, ToolError> {
        let mut written = Vec::new();
        for (name, esn) in ["oa.blob", "gs.blob", "scm.blob"].into_iter().zip(modules) {
            let file = if dir.is_empty() { name.to_owned() } else { format!("{dir}/{name}") };
            let blob = self.options.sensors.recorded_in(esn.clone()).to_blob();
            crate::atomic::write_bytes(&self.options.out.join(&file), &blob)?;
            written.push(file);
        }
        Ok(written)
    }

    /// Step 5: Fig. 8/9 (seed 0) and the red period over the reported seeds, for the default
    /// hierarchy and the switch teacher.
    fn red_periods(
        &mut self,
        red: &modrc_sim::Arena,
        c: &Contestants,
    ) -> Result<(PhaseMetrics, Vec<PhaseMetrics>, Vec<PhaseMetrics>), ToolError> {
        self.note("Fig. 8/9");
        let period = red_period(red).unwrap_or((0, u64::MAX));
        let stop = Stop::steps(self.scale.red_period_steps);
        let fig8_run = run_seeded_with(&self.unperturbed(), red, &c.rc, 0, stop)?;
        let mut scene = arena_scene(red, "Fig. 8: default hierarchy with a red period (black OA, gray GS)");
        scene.trajectories = behaviour_trajectories(&fig8_run);
        scene.crosses = collision_points(&fig8_run);
        self.plots.scene(&scene, "fig8_hierarchy")?;
        let title = "Fig. 9: S&CM states (a) and coordinates (b); lines: red appears, caught, removed";
        self.plots.series(&fig9_series(&fig8_run, title), "fig9_states")?;
        let over_seeds = |agent: &Agent, label: &str| {
            let bar = self.progress.bar(self.reported.len() as u64, label);
            sweep_map(&self.perturbed(), red, agent, &self.reported, stop, &bar, |e| PhaseMetrics::of(e, period))
        };
        let rc = over_seeds(&c.rc, "red period over seeds")?;
        let switch_teacher = over_seeds(&c.switch_teacher, "red period: switch teacher")?;
        Ok((PhaseMetrics::of(&fig8_run, period), rc, switch_teacher))
    }

    /// Step 5, continued: the red period over the reported seeds, the `k`-th starting at
    /// `spread_starts(…)[k]` ([`sweep_red_period_starts`]).
    fn red_period_starts(&self, red: &modrc_sim::Arena, c: &Contestants) -> Result<RedPeriodStarts, ToolError> {
        let over_starts = |agent: &Agent, label: &str| {
            let bar = self.progress.bar(self.reported.len() as u64, label);
            let steps = self.scale.red_period_steps;
            sweep_red_period_starts(&self.perturbed(), red, agent, &self.reported, steps, &bar, PhaseMetrics::of)
        };
        Ok(RedPeriodStarts {
            starts: spread_starts(self.reported.len()),
            rc: over_starts(&c.rc, "red period at other starts")?,
            switch_teacher: over_starts(&c.switch_teacher, "red period at other starts: switch teacher")?,
        })
    }

    /// Step 6: Table I, scenario 1 with the object at each of [`SCENARIO1_PLACEMENTS`], and the
    /// Fig. 10a plots.
    fn table_1(&mut self, c: &Contestants) -> Result<(Table1, Vec<Scenario1Placement>), ToolError> {
        self.note("Table I");
        let stop = self.scale.reach_stop();
        let s1 = arena("scenario1")?;
        let s2 = arena("scenario2")?;
        let reach = |a: &modrc_sim::Arena, agent: &Agent, label: &str| -> Result<ReachSummary, ToolError> {
            Ok(ReachSummary::of(&self.sweep(a, agent, stop, label)?, stop))
        };
        let rc_s1 = self.sweep(&s1, &c.rc, stop, "Table I: RC, scenario 1")?;
        let rc_s2 = self.sweep(&s2, &c.rc, stop, "Table I: RC, scenario 2")?;
        let vector_s1 = self.sweep(&s1, &c.vector, stop, "Table I: vector, scenario 1")?;
        let vector_s2 = self.sweep(&s2, &c.vector, stop, "Table I: vector, scenario 2")?;
        let table1 = Table1 {
            rc_s1: ReachSummary::of(&rc_s1, stop),
            rc_s2: ReachSummary::of(&rc_s2, stop),
            vector_s1: ReachSummary::of(&vector_s1, stop),
            vector_s2: ReachSummary::of(&vector_s2, stop),
            vector_modules_s1: reach(&s1, &c.vector_modules, "Table I: vector (modules), s1")?,
            vector_modules_s2: reach(&s2, &c.vector_modules, "Table I: vector (modules), s2")?,
            paper_protocol_s1: reach(&s1, &c.paper_protocol, "Table I: paper protocol, s1")?,
            paper_protocol_s2: reach(&s2, &c.paper_protocol, "Table I: paper protocol, s2")?,
            switch_teacher_s1: reach(&s1, &c.switch_teacher, "Table I: switch teacher, s1")?,
            switch_teacher_s2: reach(&s2, &c.switch_teacher, "Table I: switch teacher, s2")?,
            vector_vs_rc_s1: paired_times(&vector_s1, &rc_s1)?,
            vector_vs_rc_s2: paired_times(&vector_s2, &rc_s2)?,
        };
        let placements = SCENARIO1_PLACEMENTS
            .iter()
            .map(|&[x, y]| {
                let at = Vec2::new(x, y);
                let moved = s1
                    .with_target_at(at)
                    .ok_or_else(|| ToolError::Simulation("scenario1 must hold exactly one target".into()))?;
                let label = |who: &str| format!("scenario 1, object at ({x}, {y}): {who}");
                let rc_runs = self.sweep(&moved, &c.rc, stop, &label("RC"))?;
                let vector_runs = self.sweep(&moved, &c.vector, stop, &label("vector"))?;
                Ok(Scenario1Placement {
                    object_m: [x, y],
                    bearing_deg: bearing_deg(s1.start, at),
                    rc: ReachSummary::of(&rc_runs, stop),
                    vector: ReachSummary::of(&vector_runs, stop),
                    switch_teacher: reach(&moved, &c.switch_teacher, &label("switch teacher"))?,
                    vector_vs_rc: paired_times(&vector_runs, &rc_runs)?,
                })
            })
            .collect::<Result<Vec<_>, ToolError>>()?;
        for (a, name, title) in [
            (&s1, "fig10a_scenario1", "Fig. 10a, scenario 1: RC (gray) vs vector method (black)"),
            (&s2, "fig10a_scenario2", "Fig. 10a, scenario 2 (obstacle A): RC (gray) vs vector method (black)"),
        ] {
            self.plots.scene(&versus_scene(&self.unperturbed(), a, c, stop, title)?.0, name)?;
        }
        Ok((table1, placements))
    }

    /// Step 7: Fig. 10b, the risky configuration over the reported seeds, and its plot.
    fn fig10b(&mut self, c: &Contestants) -> Result<Risky, ToolError> {
        self.note("Fig. 10b");
        let risky_arena = arena("risky")?;
        let stop = Stop::steps(self.scale.risky_steps);
        let risky = Risky {
            rc: self.sweep(&risky_arena, &c.rc, stop, "risky: RC")?,
            vector: self.sweep(&risky_arena, &c.vector, stop, "risky: vector")?,
            vector_modules: self.sweep(&risky_arena, &c.vector_modules, stop, "risky: vector (modules)")?,
        };
        let title = "Fig. 10b: risky configuration, RC (gray) vs vector method (black)";
        self.plots.scene(&versus_scene(&self.unperturbed(), &risky_arena, c, stop, title)?.0, "fig10b_risky")?;
        Ok(risky)
    }

    /// Step 8: the best constructions again with the uniform Q15 weights the firmware regenerates,
    /// scored on the selection seeds; the best one run again on the reported seeds (and rooms)
    /// and its blobs written to [`FIRMWARE_DIR`].
    fn firmware(&mut self, demos: &Demonstrations, choice: &Choice) -> Result<Firmware, ToolError> {
        let ranked = if choice.final_round.is_empty() { &choice.ablation } else { &choice.final_round };
        let candidates = finalists(ranked.iter().map(|r| (r.score, &r.variant)), FIRMWARE_CANDIDATES, |v| ScmVariant {
            name: format!("{} (uniform Q15)", self.shipped_name(&choice.variants, v)),
            q15: true,
            ..shipped_construction(v, &self.scale.sizes)
        });
        let (scale, seed, selection, quiet, sim) =
            (self.scale, self.options.seed, &self.selection, Progress::hidden(), self.sim);
        self.note("the firmware's first layer (uniform Q15)");
        let modules = Modules::train(demos, &scale.sizes, Scheme::UniformQ15, seed, &quiet)?;
        let trained = self.for_each_variant("the firmware's hierarchy", &candidates, |v| {
            let net = modules.hierarchy(demos, v, seed, &quiet)?;
            Ok((evaluate_variant(&sim, v, &net.scm, net.first_layer(), &scale, selection, &quiet)?.0, net))
        })?;
        let mut round = Vec::new();
        let mut best: Option<(f64, (AblationRow, TrainedHierarchy))> = None;
        for (row, net) in trained {
            round.push(row.clone());
            keep_first_best(&mut best, row.score, (row, net));
        }
        let (_, (chosen, net)) =
            best.ok_or_else(|| ToolError::Options("no construction for the firmware's hierarchy".into()))?;
        self.note(&format!("the firmware's hierarchy on the reported seeds: {}", chosen.variant.name));
        // Its rooms are the reported ones (step 9's): the reported seeds are `room-0` onwards.
        let (row, room_runs) = evaluate_variant(
            &sim,
            &chosen.variant,
            &net.scm,
            net.first_layer(),
            &scale,
            &self.reported,
            self.progress,
        )?;
        let dir = self.options.out.join(FIRMWARE_DIR);
        std::fs::create_dir_all(&dir).map_err(|e| ToolError::io(&dir, e))?;
        let blobs = self.write_blobs(FIRMWARE_DIR, [&net.oa.esn, &net.gs.esn, &net.scm.esn])?;
        Ok(Firmware { round, row, room_runs, blobs })
    }

    /// Step 9: the seeded random rooms `room-0` onwards, as many as the reported seeds.
    fn unseen_rooms(
        &mut self,
        c: &Contestants,
        firmware: &Firmware,
        oa_module: &Agent,
        oa_teacher: &Agent,
    ) -> Result<UnseenRooms, ToolError> {
        self.note("unseen rooms");
        let rooms = &self.reported;
        let (noise, stop) = (PERTURBATION.sensor_noise, self.scale.reach_stop());
        let room_reach = |agent: &Agent, label: &str| -> Result<RoomReach, ToolError> {
            let runs = sweep_rooms(&self.sim, rooms, agent, noise, stop, self.progress, label)?;
            Ok(RoomReach { summary: ReachSummary::of(&runs, stop), runs })
        };
        let alone = Stop::steps(self.scale.fig5_steps);
        let unseen = UnseenRooms {
            rooms: rooms.len(),
            rc: room_reach(&c.rc, "unseen rooms: RC")?,
            firmware: RoomReach { summary: firmware.row.rooms.clone(), runs: firmware.room_runs.clone() },
            switch_teacher: room_reach(&c.switch_teacher, "unseen rooms: switch teacher")?,
            vector: room_reach(&c.vector, "unseen rooms: vector")?,
            oa_module: sweep_rooms(
                &self.sim,
                rooms,
                oa_module,
                noise,
                alone,
                self.progress,
                "unseen rooms: OA module",
            )?,
            oa_teacher: sweep_rooms(
                &self.sim,
                rooms,
                oa_teacher,
                noise,
                alone,
                self.progress,
                "unseen rooms: OA teacher",
            )?,
        };
        let room0 = crate::record::room(0)?;
        let title = "An unseen room (room-0): RC (gray) vs vector method (black)";
        let room_noise =
            Conditions { sim: self.sim, perturbation: Perturbation { sensor_noise: noise, ..Perturbation::NONE } };
        let (mut scene, rc_run) = versus_scene(&room_noise, &room0, c, stop, title)?;
        scene.crosses.extend(collision_points(&rc_run));
        self.plots.scene(&scene, "unseen_room0")?;
        Ok(unseen)
    }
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
    let reported = seeds(0, options.seeds.max(20));
    let selection = seeds(SELECTION_SEEDS_FROM, reported.len());
    crate::atomic::create_out_dir(&options.out)?;
    let plots = Plots { out: &options.out, written: Vec::new() };
    let sim = options.sensors.sim();
    let mut run = Reproduction { options, progress, scale, sim, reported, selection, plots };

    // 1. Demonstrations and the first layer.
    run.note(&format!("recording demonstrations ({} + {} steps)", sizes.oa_rows, sizes.gs_rows));
    let demos = record_demonstrations(&sizes, &sim, options.search.switch(), options.seed, progress)?;
    run.note(&format!("training OA ({}) and GS ({})", sizes.oa_neurons, sizes.gs_neurons));
    let (paper_oa, gs) = train_first_layer(&demos, &sizes, Scheme::NormalF32, options.seed, progress)?;
    // 2. Fig. 5 (and the exploring OA recipe's module).
    let (fig5, exploring_oa) = run.fig5(&demos, &paper_oa, &gs)?;
    let modules = Modules { scheme: Scheme::NormalF32, paper_oa, exploring_oa, gs };
    let mut training = vec![
        TrainingSummary::of("oa", sizes.oa_neurons as usize, &modules.paper_oa.report),
        TrainingSummary::of("gs", sizes.gs_neurons as usize, &modules.gs.report),
        TrainingSummary::of("oa (exploring recipe)", sizes.oa_neurons as usize, &modules.exploring_oa.report),
    ];
    // 3. The paper's protocol.
    let red = arena("hierarchy")?;
    let (paper_scm, paper_agent, paper_protocol) = run.paper_protocol(&demos, &modules, &red)?;
    training.push(TrainingSummary {
        module: "scm (paper protocol)".into(),
        ..TrainingSummary::of_scm(&paper_scm, sizes.scm_neurons as usize)
    });
    // 4. Ablation, final round, the default hierarchy.
    let choice = run.choose_hierarchy(&demos, &modules)?;
    training.push(TrainingSummary {
        module: "scm (default)".into(),
        ..TrainingSummary::of_scm(&choice.scm, choice.variant.neurons as usize)
    });
    let shipped_oa = &modules.oa(choice.variant.oa_recipe).esn;
    let blobs = run.write_blobs("", [shipped_oa, &modules.gs.esn, &choice.scm.esn])?;
    let contestants = Contestants {
        rc: hierarchy_agent(shipped_oa, &modules.gs.esn, &choice.scm.esn, options.seed)?,
        vector: vector_teachers(OaTeacher::default(), options.sensors),
        vector_modules: vector_modules_agent(shipped_oa, &modules.gs.esn)?,
        paper_protocol: paper_agent,
        switch_teacher: teacher_switch(choice.variant.oa_recipe.teacher(), demos.switch, options.sensors),
    };
    // 5. Fig. 8/9.
    let (fig8, red_period_over_seeds, switch_teacher_red_period) = run.red_periods(&red, &contestants)?;
    let red_period_starts = run.red_period_starts(&red, &contestants)?;
    // 6. Table I.
    let (table1, scenario1_placements) = run.table_1(&contestants)?;
    // 7. Fig. 10b.
    let risky = run.fig10b(&contestants)?;
    // 8. The firmware's hierarchy.
    let firmware = run.firmware(&demos, &choice)?;
    // 9. Unseen rooms.
    let oa_teacher = teacher_oa(choice.variant.oa_recipe.teacher(), options.sensors);
    let unseen_rooms = run.unseen_rooms(&contestants, &firmware, &module_agent(shipped_oa)?, &oa_teacher)?;

    let results = Results {
        quick: options.quick,
        pipeline_seed: options.seed,
        seeds: run.reported.len(),
        selection_seeds_from: SELECTION_SEEDS_FROM,
        scale,
        sensors: options.sensors,
        search: options.search,
        perturbation: PerturbationJson {
            position_m: PERTURBATION.position_m,
            heading_rad: PERTURBATION.heading_rad,
            sensor_noise: PERTURBATION.sensor_noise,
        },
        training,
        fig5a: fig5.fig5a,
        fig5a_exploring: fig5.fig5a_exploring,
        fig5a_touched: fig5.fig5a_touched,
        fig5a_exploring_touched: fig5.fig5a_exploring_touched,
        fig5a_exploring_over_seeds: fig5.fig5a_exploring_over_seeds,
        fig5a_inputs: fig5.fig5a_inputs,
        fig5a_thin_boards: thin_boards(&arena("oa-test")?),
        fig5a_lobe: fig5.fig5a_lobe,
        fig5b: fig5.fig5b,
        paper_protocol,
        ablation_list: options.ablation,
        ablation: choice.ablation,
        final_round: choice.final_round,
        default_variant: choice.variant,
        fig8,
        red_period_over_seeds,
        switch_teacher_red_period,
        red_period_starts,
        table1,
        scenario1_placements,
        risky,
        unseen_rooms,
        plots: run.plots.written,
        blobs,
        firmware_round: firmware.round,
        firmware: firmware.row,
        firmware_blobs: firmware.blobs,
        wall_clock_s: started.elapsed().as_secs_f64(),
    };
    write_json(&options.out.join("results.json"), &results)?;
    super::report_md::write_report(&results, &options.out.join("report.md"))?;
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
    fn more_seeds_than_the_selection_runs_leave_free_is_an_error_before_anything_is_written() {
        let out = std::env::temp_dir().join(format!("modrc-too-many-seeds-{}", std::process::id()));
        let options = ReproduceOptions {
            quick: true,
            out: out.clone(),
            seeds: 1001,
            seed: 1,
            ablation: Ablation::Short,
            sensors: SensorModel::SingleRay,
            search: SearchTurn::Constant,
        };
        let err = reproduce(&options, &Progress::hidden()).expect_err("too many seeds");
        assert!(matches!(err, ToolError::Options(_)), "{err}");
        assert!(!out.exists(), "nothing written");
    }
}
