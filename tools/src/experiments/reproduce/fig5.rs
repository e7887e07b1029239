//! Step 2 of a reproduction, Fig. 5: the learned OA network for 4000 steps in the unseen
//! `oa-test` room from 4 starts, for the paper's recipe and the exploring one (also with other
//! inputs: readings mapped at the follow gate, small input weights, both; and over
//! [`FIG5A_RECIPE_SEEDS`] other seeds), all of it again with lobe sensors; and the learned GS
//! network in `gs-test`, the target at 1 → 2 → 3 → 4.

use std::collections::BTreeMap;

use modrc_core::normalise::InputMap;
use modrc_sim::world::Shape;
use modrc_sim::SimConfig;
use serde::Serialize;

use super::{arena, Reproduction};
use crate::dyn_esn::DynEsn;
use crate::error::ToolError;
use crate::experiments::closed_loop::{Episode, Perturbation, Stop};
use crate::experiments::evaluate::{run_seeded_with, Conditions};
use crate::experiments::figures::{arena_scene, collision_points, trajectory};
use crate::experiments::metrics::{collisions_by_solid, RunMetrics};
use crate::experiments::parallel::map_ordered;
use crate::experiments::pipeline::{
    exploring_recipe_seeds, module_agent, record_exploring_oa, record_paper_oa, train_exploring_oa, train_paper_oa,
    Demonstrations, ExploringOa, OaInputs, TrainedModule,
};
use crate::plot::Shade;
use crate::progress::Progress;
use crate::record::SensorModel;
use crate::train::Scheme;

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

/// Fig. 5a with other distance sensors than the reproduction's: both OA recipes recorded,
/// trained and run with them, the exploring one with its other seeds too.
#[derive(Clone, Debug, Serialize)]
pub struct Fig5aWithSensors {
    /// The sensors of these recordings and runs.
    pub sensors: SensorModel,
    /// The paper's recipe (the Braitenberg teacher), one run per start pose.
    pub paper: Vec<RunMetrics>,
    /// Its collisions over the starts by what was touched.
    pub paper_touched: BTreeMap<String, usize>,
    /// The exploring recipe, one run per start pose.
    pub exploring: Vec<RunMetrics>,
    /// Its collisions over the starts by what was touched.
    pub exploring_touched: BTreeMap<String, usize>,
    /// The exploring recipe recorded and trained again with the [`FIG5A_RECIPE_SEEDS`] other seeds.
    pub exploring_over_seeds: Vec<RecipeSeedFig5a>,
}

/// Fig. 5a for the exploring recipe on the same demonstrations with other [`OaInputs`]: each raw
/// reading mapped at the follow gate of the sensors' wall follower before eq. (5), smaller input
/// weights, or both.
#[derive(Clone, Debug, Serialize)]
pub struct Fig5aInputs {
    /// The map of each raw distance reading.
    pub input_map: InputMap,
    /// The magnitude of the nonzero input weights.
    pub input_magnitude: f32,
    /// One run per start pose.
    pub exploring: Vec<RunMetrics>,
    /// Its collisions over the starts by what was touched.
    pub exploring_touched: BTreeMap<String, usize>,
    /// The recipe with these inputs on the demonstrations of
    /// [`Results::fig5a_exploring_over_seeds`](super::Results::fig5a_exploring_over_seeds).
    pub exploring_over_seeds: Vec<RecipeSeedFig5a>,
}

impl Fig5aInputs {
    /// Collisions over the starts.
    pub fn collisions(&self) -> usize {
        self.exploring.iter().map(|m| m.collisions).sum()
    }
}

/// The plot of [`Fig5aInputs`]' last row, the follow-gate map with small input weights.
pub const FOLLOW_GATE_SMALL_WEIGHTS_PLOT: &str = "fig5a_oa_follow_gate_small_weights";

/// The inputs [`Fig5aInputs`] tries for `sensors`, with each one's plot name and title.
fn other_inputs(sensors: SensorModel) -> [(OaInputs, &'static str, &'static str); 3] {
    [
        (OaInputs::follow_gate(sensors), "fig5a_oa_follow_gate", "on readings mapped at the follow gate"),
        (OaInputs::SMALL_WEIGHTS, "fig5a_oa_small_weights", "with small input weights"),
        (
            OaInputs::follow_gate_small_weights(sensors),
            FOLLOW_GATE_SMALL_WEIGHTS_PLOT,
            "on readings mapped at the follow gate, with small input weights",
        ),
    ]
}

/// The controller name of the exploring OA module's Fig. 5a runs.
const EXPLORING_OA_LABEL: &str = "learned OA, exploring";

/// Other seeds the exploring OA recipe is recorded and trained with for Fig. 5a's spread.
pub const FIG5A_RECIPE_SEEDS: usize = 8;

/// Names of `arena`'s boxes with a side below [`modrc_sim::rooms::MIN_BOX_SIDE`].
pub(super) fn thin_boards(arena: &modrc_sim::Arena) -> Vec<String> {
    arena
        .objects
        .iter()
        .filter(|o| matches!(o.shape, Shape::Box { size, .. } if size.x.min(size.y) < modrc_sim::rooms::MIN_BOX_SIDE))
        .map(|o| o.name.clone())
        .collect()
}

/// Fig. 5a's start poses after the arena's own: ±45 cm about it, any heading, no sensor noise.
pub const FIG5A_STARTS: Perturbation =
    Perturbation { position_m: 0.45, heading_rad: std::f64::consts::PI, sensor_noise: 0.0 };

/// Fig. 5a's 4 runs of the OA module `oa` for `steps` in `oa_test` with `sim`: from the arena's
/// start (seed 0), then from 3 drawn from [`FIG5A_STARTS`] (seeds 1–3).
fn fig5a_runs(
    oa_test: &modrc_sim::Arena,
    oa: &DynEsn,
    sim: SimConfig,
    steps: usize,
) -> Result<Vec<Episode>, ToolError> {
    let agent = module_agent(oa)?;
    (0..4u64)
        .map(|s| {
            let perturbation = if s == 0 { Perturbation::NONE } else { FIG5A_STARTS };
            run_seeded_with(&Conditions { sim, perturbation }, oa_test, &agent, s, Stop::steps(steps))
        })
        .collect()
}

/// Fig. 5a's plot: each start's trajectory in its own shade, its collisions crossed.
fn fig5a_scene(oa_test: &modrc_sim::Arena, runs: &[Episode], title: &str) -> crate::plot::Scene {
    let mut scene = arena_scene(oa_test, title);
    let shades = [Shade::Black, Shade::Gray, Shade::Blue, Shade::Green];
    for (i, e) in runs.iter().enumerate() {
        scene.trajectories.push(trajectory(e, shades[i % 4], &format!("start {}", i + 1)));
        scene.crosses.extend(collision_points(e));
    }
    scene
}

/// Fig. 5's results.
pub(super) struct Fig5 {
    pub(super) fig5a: Vec<RunMetrics>,
    pub(super) fig5a_touched: BTreeMap<String, usize>,
    pub(super) fig5a_exploring: Vec<RunMetrics>,
    pub(super) fig5a_exploring_touched: BTreeMap<String, usize>,
    pub(super) fig5a_exploring_over_seeds: Vec<RecipeSeedFig5a>,
    pub(super) fig5a_inputs: Vec<Fig5aInputs>,
    pub(super) fig5a_lobe: Option<Fig5aWithSensors>,
    pub(super) fig5b: RunMetrics,
}

impl Reproduction<'_> {
    /// Step 2: Fig. 5a for both OA recipes (and the exploring one over more seeds), Fig. 5b.
    pub(super) fn fig5(
        &mut self,
        demos: &Demonstrations,
        paper_oa: &TrainedModule,
        gs: &TrainedModule,
    ) -> Result<(Fig5, TrainedModule), ToolError> {
        let (sizes, seed, steps, sim) = (self.scale.sizes, self.options.seed, self.scale.fig5_steps, self.sim);
        self.note("Fig. 5a/5b");
        let oa_test = arena("oa-test")?;
        let runs = fig5a_runs(&oa_test, &paper_oa.esn, sim, steps)?;
        let fig5a = runs.iter().map(|e| RunMetrics::of(e, "learned OA")).collect();
        let fig5a_touched = collisions_by_solid(&oa_test, &runs);
        let title = "Fig. 5a: learned OA network, unseen room, 4000 steps from 4 starts";
        self.plots.scene(&fig5a_scene(&oa_test, &runs, title), "fig5a_oa")?;

        self.note("Fig. 5a with the exploring OA recipe (wall follower, action and y_prev noise, DAgger)");
        let progress = self.progress;
        let train_exploring =
            |recipe| train_exploring_oa(recipe, &demos.exploring.oa, &sizes, &sim, Scheme::NormalF32, seed, progress);
        let exploring = train_exploring(ExploringOa::SHIPPED)?;
        let runs = fig5a_runs(&oa_test, &exploring.esn, sim, steps)?;
        let fig5a_exploring = runs.iter().map(|e| RunMetrics::of(e, EXPLORING_OA_LABEL)).collect();
        let fig5a_exploring_touched = collisions_by_solid(&oa_test, &runs);
        let title = "Fig. 5a, exploring OA recipe (wall-follower teacher)";
        self.plots.scene(&fig5a_scene(&oa_test, &runs, title), "fig5a_oa_exploring")?;

        self.note("Fig. 5a with the exploring recipe on other inputs (the follow-gate map, small input weights)");
        let others = other_inputs(self.options.sensors);
        let mut runs_with = Vec::with_capacity(others.len());
        for (inputs, plot, title) in others {
            let module = train_exploring(ExploringOa::with_inputs(inputs))?;
            let runs = fig5a_runs(&oa_test, &module.esn, sim, steps)?;
            let title = format!("Fig. 5a, exploring OA recipe {title}");
            self.plots.scene(&fig5a_scene(&oa_test, &runs, &title), plot)?;
            runs_with.push(runs);
        }
        let [fig5a_exploring_over_seeds, over_seeds @ ..] = self.exploring_over_seeds(
            &oa_test,
            sim,
            [ExploringOa::SHIPPED.inputs, others[0].0, others[1].0, others[2].0],
            "Fig. 5a, exploring recipe over more seeds (the paper's and other inputs)",
        )?;
        let fig5a_inputs = others
            .iter()
            .zip(runs_with)
            .zip(over_seeds)
            .map(|(((inputs, _, _), runs), exploring_over_seeds)| Fig5aInputs {
                input_map: inputs.map,
                input_magnitude: inputs.magnitude_or_paper(),
                exploring: runs.iter().map(|e| RunMetrics::of(e, EXPLORING_OA_LABEL)).collect(),
                exploring_touched: collisions_by_solid(&oa_test, &runs),
                exploring_over_seeds,
            })
            .collect();
        let fig5a_lobe = self.fig5a_with(&oa_test, SensorModel::Lobe)?;

        let gs_test = arena("gs-test")?;
        let fig5b_run = run_seeded_with(&self.unperturbed(), &gs_test, &module_agent(&gs.esn)?, 0, Stop::steps(steps))?;
        let mut scene = arena_scene(&gs_test, "Fig. 5b: learned GS network, target at 1 → 2 → 3 → 4");
        scene.trajectories.push(trajectory(&fig5b_run, Shade::Black, "learned GS"));
        self.plots.scene(&scene, "fig5b_gs")?;
        let fig5 = Fig5 {
            fig5a,
            fig5a_touched,
            fig5a_exploring,
            fig5a_exploring_touched,
            fig5a_exploring_over_seeds,
            fig5a_inputs,
            fig5a_lobe,
            fig5b: RunMetrics::of(&fig5b_run, "learned GS"),
        };
        Ok((fig5, exploring))
    }

    /// The exploring OA recipe's demonstration recorded in `sim` with each of the
    /// [`FIG5A_RECIPE_SEEDS`] other seeds, a module trained on it by the recipe with each of
    /// `inputs`, and each module's Fig. 5a runs summed: one list per inputs, in order.
    fn exploring_over_seeds<const N: usize>(
        &self,
        oa_test: &modrc_sim::Arena,
        sim: SimConfig,
        inputs: [OaInputs; N],
        label: &str,
    ) -> Result<[Vec<RecipeSeedFig5a>; N], ToolError> {
        let (sizes, steps) = (self.scale.sizes, self.scale.fig5_steps);
        let bar = self.progress.bar(FIG5A_RECIPE_SEEDS as u64, label);
        let per_seed = map_ordered(&exploring_recipe_seeds(self.options.seed, FIG5A_RECIPE_SEEDS), &bar, |&s| {
            let quiet = Progress::hidden();
            let data = record_exploring_oa(ExploringOa::SHIPPED.teacher, &sizes, &sim, s, &quiet)?;
            inputs
                .iter()
                .map(|&inputs| {
                    let recipe = ExploringOa::with_inputs(inputs);
                    let module = train_exploring_oa(recipe, &data, &sizes, &sim, Scheme::NormalF32, s, &quiet)?;
                    Ok(RecipeSeedFig5a::of(s, &fig5a_runs(oa_test, &module.esn, sim, steps)?))
                })
                .collect::<Result<Vec<_>, ToolError>>()
        })
        .into_iter()
        .collect::<Result<Vec<_>, ToolError>>()?;
        Ok(std::array::from_fn(|k| per_seed.iter().filter_map(|rows| rows.get(k).cloned()).collect()))
    }

    /// Fig. 5a again with `sensors`: both OA recipes recorded, trained and run with them (the
    /// paper's recipe plotted), the exploring one over its other seeds too; `None` when they are
    /// this reproduction's own.
    fn fig5a_with(
        &mut self,
        oa_test: &modrc_sim::Arena,
        sensors: SensorModel,
    ) -> Result<Option<Fig5aWithSensors>, ToolError> {
        if sensors == self.options.sensors {
            return Ok(None);
        }
        let name = sensors.name();
        self.note(&format!("Fig. 5a with {name} sensors (both OA recipes recorded, trained and run with them)"));
        let (sizes, seed, steps) = (self.scale.sizes, self.options.seed, self.scale.fig5_steps);
        let sim = SimConfig { sensors: sensors.spec(), ..self.sim };
        let data = record_paper_oa(&sizes, &sim, seed, self.progress)?;
        let paper = train_paper_oa(&data, &sizes, Scheme::NormalF32, seed, self.progress)?;
        let paper_runs = fig5a_runs(oa_test, &paper.esn, sim, steps)?;
        let title = format!("Fig. 5a with {name} sensors: learned OA network (the paper's recipe)");
        self.plots.scene(&fig5a_scene(oa_test, &paper_runs, &title), &format!("fig5a_oa_{name}"))?;
        let data = record_exploring_oa(ExploringOa::SHIPPED.teacher, &sizes, &sim, seed, self.progress)?;
        let exploring =
            train_exploring_oa(ExploringOa::SHIPPED, &data, &sizes, &sim, Scheme::NormalF32, seed, self.progress)?;
        let exploring_runs = fig5a_runs(oa_test, &exploring.esn, sim, steps)?;
        let label = format!("Fig. 5a with {name} sensors, exploring recipe over more seeds");
        let [exploring_over_seeds] = self.exploring_over_seeds(oa_test, sim, [ExploringOa::SHIPPED.inputs], &label)?;
        Ok(Some(Fig5aWithSensors {
            sensors,
            paper: paper_runs.iter().map(|e| RunMetrics::of(e, "learned OA")).collect(),
            paper_touched: collisions_by_solid(oa_test, &paper_runs),
            exploring: exploring_runs.iter().map(|e| RunMetrics::of(e, EXPLORING_OA_LABEL)).collect(),
            exploring_touched: collisions_by_solid(oa_test, &exploring_runs),
            exploring_over_seeds,
        }))
    }
}
