//! From nothing to trained modules: record the demonstrations, train OA (by the paper's recipe
//! or the exploring one, [`OaRecipe`]) and GS, then train the S&CM with one [`ScmVariant`] (the
//! paper's Fig. 7 protocol or a variant of it). Calls the library behind `modrc record` and
//! `modrc train`, never the binary.

use modrc_core::normalise::InputMap;
use modrc_core::teacher::RedSwitchParams;
use modrc_core::ModuleKind;
use modrc_sim::SimConfig;
use serde::Serialize;

use crate::dataset::Dataset;
use crate::dyn_esn::{DynEsn, DynHierarchy, DynModuleController};
use crate::error::ToolError;
use crate::progress::Progress;

use crate::dagger::{train_scm_with_dagger, train_with_dagger, DaggerOptions, TEACHER_SHARE};
use crate::record::{ActionNoise, OaTeacher, RecordOptions, SensorModel};
use crate::scm::{train_scm, Construction, Fill, FirstLayer, ScmData, ScmOptions, SpeedSource};
use crate::train::{train_module, ReservoirOverrides, Scheme, TrainOptions, TrainReport};

use super::closed_loop::Agent;

/// Reservoir sizes and demonstration lengths.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sizes {
    /// OA neurons (paper: 300).
    pub oa_neurons: u32,
    /// GS neurons (paper: 800).
    pub gs_neurons: u32,
    /// S&CM neurons (paper: 1200).
    pub scm_neurons: u32,
    /// OA demonstration, control steps.
    pub oa_rows: usize,
    /// GS demonstration, control steps.
    pub gs_rows: usize,
}

impl Sizes {
    /// The paper's reservoirs (§IV–V) on 20 000-step demonstrations (≈ 21 min each).
    pub const PAPER: Self =
        Self { oa_neurons: 300, gs_neurons: 800, scm_neurons: 1200, oa_rows: 20_000, gs_rows: 20_000 };
    /// Small reservoirs and short demonstrations for `--quick` and the tests.
    pub const QUICK: Self = Self { oa_neurons: 100, gs_neurons: 80, scm_neurons: 150, oa_rows: 20_000, gs_rows: 8_000 };
}

/// How the first layer's OA module is made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OaRecipe {
    /// §IV-A: the `BraitenbergAvoidance` teacher, no bias, the paper's readout ([`train_first_layer`]).
    #[default]
    Paper,
    /// The exploring recipe of `docs/oa-teacher.md` on [`EXPLORING_OA_TEACHER`]
    /// ([`train_exploring_oa`]).
    Exploring,
}

impl OaRecipe {
    /// The name used in tables and `results.json`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Exploring => "exploring",
        }
    }

    /// The OA teacher the recipe imitates.
    pub fn teacher(self) -> OaTeacher {
        match self {
            Self::Paper => OaTeacher::default(),
            Self::Exploring => EXPLORING_OA_TEACHER,
        }
    }
}

impl Serialize for OaRecipe {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

/// The demonstrations of one OA teacher: its own and the switch teacher's over it.
#[derive(Clone, Debug)]
pub struct OaDemonstrations {
    /// The OA teacher in `oa-train`.
    pub oa: Dataset,
    /// The S&CM's own teacher ([`RedSwitch`](modrc_core::teacher::RedSwitch) over this OA teacher
    /// and the red seeker) in `scm-train`, as long as the OA demonstration; only the demonstrated
    /// construction uses it.
    pub switch: Dataset,
}

/// The demonstrations.
#[derive(Clone, Debug)]
pub struct Demonstrations {
    /// For [`OaRecipe::Paper`]: the default OA teacher, recorded as it drives.
    pub paper: OaDemonstrations,
    /// For [`OaRecipe::Exploring`]: [`EXPLORING_OA_TEACHER`] recorded with
    /// [`ActionNoise::RECOVERY`] (the switch teacher over it without action noise).
    pub exploring: OaDemonstrations,
    /// GS teacher in `gs-train`.
    pub gs: Dataset,
    /// The simulator they were recorded in, which their DAgger rounds run in too.
    pub sim: SimConfig,
    /// The switch teacher's parameters they were recorded with, which labels their DAgger rounds.
    pub switch: RedSwitchParams,
}

impl Demonstrations {
    /// The demonstrations behind `recipe`.
    pub fn of(&self, recipe: OaRecipe) -> &OaDemonstrations {
        match recipe {
            OaRecipe::Paper => &self.paper,
            OaRecipe::Exploring => &self.exploring,
        }
    }
}

/// Records the teachers in their training arenas (§IV, Fig. 4; `scm-train` is ours), for both
/// OA recipes, in the simulator `sim` (`reproduce`: [`SimConfig::default`] unless `--sensors`),
/// the switch teacher with `switch` (`reproduce`: [`RedSwitchParams::DEFAULT`] unless `--search`).
pub fn record_demonstrations(
    sizes: &Sizes,
    sim: &SimConfig,
    switch: RedSwitchParams,
    seed: u64,
    progress: &Progress,
) -> Result<Demonstrations, ToolError> {
    let in_sim = RecordOptions { sim: *sim, switch, ..RecordOptions::default() };
    let oa = record_paper_oa(sizes, sim, seed, progress)?;
    let gs = crate::record::record_with(ModuleKind::GoalSeeking, "gs-train", sizes.gs_rows, seed, &in_sim, progress)?;
    let switched_over = |teacher| {
        let options = RecordOptions { oa_teacher: teacher, ..in_sim };
        crate::record::record_with(ModuleKind::SwitchCombination, "scm-train", sizes.oa_rows, seed, &options, progress)
    };
    let paper = OaDemonstrations { oa, switch: switched_over(OaRecipe::Paper.teacher())? };
    let exploring = OaDemonstrations {
        oa: record_exploring_oa(EXPLORING_OA_TEACHER, sizes, sim, seed, progress)?,
        switch: switched_over(EXPLORING_OA_TEACHER)?,
    };
    Ok(Demonstrations { paper, exploring, gs, sim: *sim, switch })
}

/// The paper's OA demonstration (§IV-A): the Braitenberg teacher in `oa-train` for
/// `sizes.oa_rows` steps, simulated with `sim`.
pub fn record_paper_oa(sizes: &Sizes, sim: &SimConfig, seed: u64, progress: &Progress) -> Result<Dataset, ToolError> {
    let options = RecordOptions { sim: *sim, ..RecordOptions::default() };
    crate::record::record_with(ModuleKind::ObstacleAvoidance, "oa-train", sizes.oa_rows, seed, &options, progress)
}

/// The exploring OA recipe's demonstration: `teacher` in `oa-train` with
/// [`ActionNoise::RECOVERY`], labelled with the teacher's own commands, simulated with `sim`
/// (`reproduce`: [`SimConfig::default`]).
pub fn record_exploring_oa(
    teacher: OaTeacher,
    sizes: &Sizes,
    sim: &SimConfig,
    seed: u64,
    progress: &Progress,
) -> Result<Dataset, ToolError> {
    let options = RecordOptions {
        oa_teacher: teacher,
        action_noise: ActionNoise::RECOVERY,
        sim: *sim,
        ..RecordOptions::default()
    };
    crate::record::record_with(ModuleKind::ObstacleAvoidance, "oa-train", sizes.oa_rows, seed, &options, progress)
}

/// `count` seeds for recording and training the exploring OA recipe again besides `seed`:
/// `EXPLORING_RECIPE_SEEDS_FROM + 1000·seed + 1..=count`, far from the small pipeline seeds the
/// recipe's constants were chosen on and distinct for different `seed`s while `count` < 1000.
pub fn exploring_recipe_seeds(seed: u64, count: usize) -> Vec<u64> {
    let base = EXPLORING_RECIPE_SEEDS_FROM.wrapping_add(seed.wrapping_mul(1000));
    (1..=count as u64).map(|k| base.wrapping_add(k)).collect()
}

/// Start of [`exploring_recipe_seeds`].
pub const EXPLORING_RECIPE_SEEDS_FROM: u64 = 1_000_000;

/// How an OA module takes its raw distance readings: the map of each reading before the
/// normalisation of eq. (5), and the magnitude of the input weights `W_i^r` after it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OaInputs {
    /// The map of each raw reading before eq. (5).
    pub map: InputMap,
    /// The magnitude of the nonzero input weights; `None`: the paper's (0.1,
    /// [`ReservoirDef::paper_oa`](modrc_core::definition::ReservoirDef::paper_oa)).
    pub magnitude: Option<f32>,
}

impl OaInputs {
    /// The paper's: raw readings, input weights ±0.1.
    pub const PAPER: Self = Self { map: InputMap::Linear, magnitude: None };

    /// Raw readings, input weights ±[`SMALL_OA_INPUT_MAGNITUDE`].
    pub const SMALL_WEIGHTS: Self = Self { map: InputMap::Linear, magnitude: Some(SMALL_OA_INPUT_MAGNITUDE) };

    /// Readings mapped at the follow gate of `sensors`' wall follower ([`InputMap::follow_gate_of`];
    /// `modrc train oa --input-map follow-gate`), the paper's input weights.
    pub const fn follow_gate(sensors: SensorModel) -> Self {
        Self { map: InputMap::follow_gate_of(&sensors.wall_follower()), magnitude: None }
    }

    /// [`follow_gate`](Self::follow_gate) with input weights ±[`SMALL_OA_INPUT_MAGNITUDE`].
    pub const fn follow_gate_small_weights(sensors: SensorModel) -> Self {
        Self { magnitude: Some(SMALL_OA_INPUT_MAGNITUDE), ..Self::follow_gate(sensors) }
    }

    /// The input weights' magnitude these inputs give an OA reservoir.
    pub fn magnitude_or_paper(&self) -> f32 {
        self.magnitude.unwrap_or(modrc_core::definition::ReservoirDef::paper_oa(0).input_magnitude)
    }
}

/// The small input-weight magnitude of [`OaInputs::SMALL_WEIGHTS`], a fifth of the paper's 0.1.
/// With it the reservoir stays close to linear in its inputs, and the readout's imitation of the
/// wall follower collides far less in rooms no choice saw, with the follow-gate map most of all
/// (`docs/oa-teacher.md`, "Small input weights").
pub const SMALL_OA_INPUT_MAGNITUDE: f32 = 0.02;

/// An exploring OA recipe's choices beside its fixed constants: the teacher, and how the module
/// takes its readings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExploringOa {
    /// The memoryless teacher.
    pub teacher: OaTeacher,
    /// The module's inputs.
    pub inputs: OaInputs,
}

impl ExploringOa {
    /// What `reproduce` trains for the hierarchy's first layer: [`EXPLORING_OA_TEACHER`] on the
    /// paper's inputs. `docs/oa-teacher.md` also measures the other [`OaInputs`].
    pub const SHIPPED: Self = Self { teacher: EXPLORING_OA_TEACHER, inputs: OaInputs::PAPER };

    /// [`SHIPPED`](Self::SHIPPED) with other `inputs`.
    pub const fn with_inputs(inputs: OaInputs) -> Self {
        Self { inputs, ..Self::SHIPPED }
    }
}

/// The exploring OA recipe of `docs/oa-teacher.md`: the memoryless teacher of `recipe` (`reproduce`:
/// [`ExploringOa::SHIPPED`]), whose demonstration `data` was recorded by [`record_exploring_oa`],
/// trained on its inputs (the readings' map and the input weights), with a bias of
/// [`EXPLORING_OA_BIAS`] on half the neurons and noise [`EXPLORING_OA_FEEDBACK_NOISE`] on
/// `y_prev`, then [`EXPLORING_OA_DAGGER_ROUNDS`] rounds of DAgger in `oa-train`
/// ([`crate::dagger`]), each as long as the demonstration, half of the steps driven by the
/// teacher, simulated with `sim` (as the demonstration was).
pub fn train_exploring_oa(
    recipe: ExploringOa,
    data: &Dataset,
    sizes: &Sizes,
    sim: &SimConfig,
    scheme: Scheme,
    seed: u64,
    progress: &Progress,
) -> Result<TrainedModule, ToolError> {
    let over = ReservoirOverrides {
        neurons: Some(sizes.oa_neurons),
        bias: Some(EXPLORING_OA_BIAS),
        bias_fraction: Some(0.5),
        input_magnitude: recipe.inputs.magnitude,
        scheme,
        seed,
        ..ReservoirOverrides::default()
    };
    let fit = TrainOptions {
        noise_seed: seed,
        feedback_noise: EXPLORING_OA_FEEDBACK_NOISE,
        input_map: recipe.inputs.map,
        ..TrainOptions::default()
    };
    let dagger = DaggerOptions {
        iterations: EXPLORING_OA_DAGGER_ROUNDS,
        steps: sizes.oa_rows,
        arena: "oa-train".into(),
        teacher: recipe.teacher,
        switch: modrc_core::teacher::RedSwitchParams::DEFAULT,
        teacher_share: TEACHER_SHARE,
        sim: *sim,
        seed,
    };
    let (trained, _) = train_with_dagger(data, &over, &fit, &dagger, progress)?;
    Ok(TrainedModule { esn: trained.esn, report: trained.report })
}

/// The teacher of the exploring OA recipe in `reproduce`: the wall follower.
pub const EXPLORING_OA_TEACHER: OaTeacher = OaTeacher::WallFollower;

/// DAgger rounds of the exploring OA recipe.
pub const EXPLORING_OA_DAGGER_ROUNDS: usize = 2;

/// Bias weight on half the neurons of the exploring OA recipe.
pub const EXPLORING_OA_BIAS: f32 = 1.0;

/// Noise on the teacher-forced `y_prev` of the exploring OA recipe (normalised unit).
pub const EXPLORING_OA_FEEDBACK_NOISE: f32 = 0.6;

/// A trained module with its training figures.
#[derive(Clone, Debug)]
pub struct TrainedModule {
    /// The module.
    pub esn: DynEsn,
    /// Its training report.
    pub report: TrainReport,
}

/// Trains the OA and GS modules (§IV) at `sizes` with the weight `scheme`.
pub fn train_first_layer(
    demos: &Demonstrations,
    sizes: &Sizes,
    scheme: Scheme,
    seed: u64,
    progress: &Progress,
) -> Result<(TrainedModule, TrainedModule), ToolError> {
    Ok((
        train_paper_oa(&demos.paper.oa, sizes, scheme, seed, progress)?,
        train_gs(demos, sizes, scheme, seed, progress)?,
    ))
}

/// The paper's OA module (§IV-A) on its demonstration `data` ([`record_paper_oa`]):
/// `sizes.oa_neurons`, `scheme`.
pub fn train_paper_oa(
    data: &Dataset,
    sizes: &Sizes,
    scheme: Scheme,
    seed: u64,
    progress: &Progress,
) -> Result<TrainedModule, ToolError> {
    train_plain(ModuleKind::ObstacleAvoidance, data, sizes.oa_neurons, scheme, seed, progress)
}

/// The GS module (§IV-B): the red seeker's demonstration, `sizes.gs_neurons`, `scheme`.
fn train_gs(
    demos: &Demonstrations,
    sizes: &Sizes,
    scheme: Scheme,
    seed: u64,
    progress: &Progress,
) -> Result<TrainedModule, ToolError> {
    train_plain(ModuleKind::GoalSeeking, &demos.gs, sizes.gs_neurons, scheme, seed, progress)
}

/// Trains one first-layer module on `data` as §IV does: the readout alone, no DAgger.
fn train_plain(
    kind: ModuleKind,
    data: &Dataset,
    neurons: u32,
    scheme: Scheme,
    seed: u64,
    progress: &Progress,
) -> Result<TrainedModule, ToolError> {
    let options = TrainOptions { noise_seed: seed, ..TrainOptions::default() };
    let overrides = ReservoirOverrides { neurons: Some(neurons), scheme, seed, ..ReservoirOverrides::default() };
    let m = train_module(kind, data, &overrides, &options, progress)?;
    Ok(TrainedModule { esn: m.esn, report: m.report })
}

/// One way to train the S&CM: every choice Fig. 7 leaves open, plus size and data length.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScmVariant {
    /// Short name for tables.
    pub name: String,
    /// Constant for the absent module's speed inputs (paper: 1).
    pub fill: f32,
    /// Speed inputs from the teachers (paper) or from the trained modules.
    pub speeds_from_modules: bool,
    /// Noise on the teacher-forced `y_prev`, normalised unit.
    pub feedback_noise: f32,
    /// Noise on the normalised inputs, z units.
    pub input_noise: f32,
    /// Whether the readout sees the 20 inputs directly.
    pub direct_inputs: bool,
    /// The first layer's OA module (paper: [`OaRecipe::Paper`]).
    pub oa_recipe: OaRecipe,
    /// Rounds of DAgger in `scm-train` after training (demonstrated construction only; each as
    /// long as the switch demonstration, half the steps driven by the switch teacher).
    pub dagger_rounds: usize,
    /// S&CM neurons.
    pub neurons: u32,
    /// Fraction of each demonstration used (dataset length).
    pub data_fraction: f64,
    /// Recurrent weight scheme: `false` N(0,1) f32 (paper), `true` uniform Q15 (firmware).
    pub q15: bool,
    /// How the training set is built: Fig. 7 as written; red-gated (ours: the OA part's camera
    /// shows no red and the GS part keeps only the rows where red is in view, so "no red" means
    /// "follow OA" and the S&CM learns to switch instead of to combine); or demonstrated (ours:
    /// a demonstration of the [`RedSwitch`](modrc_core::teacher::RedSwitch) teacher itself).
    pub construction: Construction,
}

impl ScmVariant {
    /// The paper's Fig. 7 protocol as written: fill 1, teachers' speeds, no noise, direct inputs.
    pub fn paper(neurons: u32) -> Self {
        Self {
            name: "paper (fill 1, teacher speeds)".into(),
            fill: 1.0,
            speeds_from_modules: false,
            feedback_noise: 0.0,
            input_noise: 0.0,
            direct_inputs: true,
            oa_recipe: OaRecipe::Paper,
            dagger_rounds: 0,
            neurons,
            data_fraction: 1.0,
            q15: false,
            construction: Construction::Fig7,
        }
    }

    /// The `key=value` description of the options.
    pub fn describe(&self) -> String {
        // The demonstrated construction has no absent module to fill.
        let fill =
            if self.construction == Construction::Demonstrated { "none".to_string() } else { self.fill.to_string() };
        format!(
            "oa={} fill={fill} speed_source={} feedback_noise={} input_noise={} direct_inputs={} neurons={} data={:.2} scheme={} construction={} dagger={}",
            self.oa_recipe.name(),
            if self.speeds_from_modules { "modules" } else { "teachers" },
            self.feedback_noise,
            self.input_noise,
            self.direct_inputs,
            self.neurons,
            self.data_fraction,
            self.scheme().name(),
            self.construction.name(),
            self.dagger_rounds
        )
    }

    /// The recurrent weights' scheme: uniform Q15 (the firmware's) or the paper's N(0, 1).
    pub fn scheme(&self) -> Scheme {
        if self.q15 {
            Scheme::UniformQ15
        } else {
            Scheme::NormalF32
        }
    }
}

/// A trained S&CM with what its training said.
#[derive(Clone, Debug)]
pub struct TrainedScm {
    /// The module.
    pub esn: DynEsn,
    /// Its training report.
    pub report: TrainReport,
    /// Validation NRMSE of a linear fit on the four speed inputs alone.
    pub speed_inputs_nrmse: f64,
    /// The degenerate-solution warning, if any.
    pub degenerate: Option<String>,
}

fn head(data: &Dataset, fraction: f64) -> Dataset {
    let n = ((data.len() as f64 * fraction).round() as usize).clamp(1, data.len().max(1));
    Dataset { samples: data.samples[..n.min(data.len())].to_vec(), sensors: data.sensors }
}

/// Trains the S&CM with `variant` on the demonstrations of its OA recipe; `oa` must be that
/// recipe's module.
pub fn train_scm_variant(
    demos: &Demonstrations,
    oa: &DynEsn,
    gs: &DynEsn,
    variant: &ScmVariant,
    seed: u64,
    progress: &Progress,
) -> Result<TrainedScm, ToolError> {
    let part =
        |data: &Dataset| if variant.data_fraction < 1.0 { head(data, variant.data_fraction) } else { data.clone() };
    let own = demos.of(variant.oa_recipe);
    let (oa_data, gs_data, switch_data) = (part(&own.oa), part(&demos.gs), part(&own.switch));
    let over = ReservoirOverrides {
        neurons: Some(variant.neurons),
        scheme: variant.scheme(),
        seed,
        ..ReservoirOverrides::default()
    };
    let options = TrainOptions {
        direct_inputs: variant.direct_inputs,
        feedback_noise: variant.feedback_noise,
        input_noise: variant.input_noise,
        noise_seed: seed,
        ..TrainOptions::default()
    };
    let scm = ScmOptions {
        fill: Fill::Constant(variant.fill),
        speed_source: if variant.speeds_from_modules { SpeedSource::Modules } else { SpeedSource::Teachers },
        construction: variant.construction,
    };
    let layer = variant.speeds_from_modules.then_some(FirstLayer { oa, gs });
    let t = match (variant.construction, variant.dagger_rounds, layer) {
        (Construction::Demonstrated, 1.., Some(layer)) => {
            let dagger = DaggerOptions {
                iterations: variant.dagger_rounds,
                steps: switch_data.len(),
                arena: "scm-train".into(),
                teacher: variant.oa_recipe.teacher(),
                switch: demos.switch,
                teacher_share: TEACHER_SHARE,
                sim: demos.sim,
                seed,
            };
            train_scm_with_dagger(&switch_data, &over, &options, &scm, layer, &dagger, progress)?.0
        }
        (_, 1.., _) => {
            return Err(ToolError::Options(format!(
                "S&CM variant {:?}: DAgger needs the demonstrated construction with module speeds",
                variant.name
            )))
        }
        (Construction::Demonstrated, 0, _) => {
            train_scm(ScmData::Switch(std::slice::from_ref(&switch_data)), &over, &options, &scm, layer, progress)?
        }
        (Construction::Fig7 | Construction::RedGated, 0, _) => {
            train_scm(ScmData::Primitives { oa: &oa_data, gs: &gs_data }, &over, &options, &scm, layer, progress)?
        }
    };
    Ok(TrainedScm {
        esn: t.trained.esn,
        report: t.trained.report,
        speed_inputs_nrmse: t.speed_inputs_nrmse,
        degenerate: t.degenerate,
    })
}

/// A whole hierarchy, each module with its training figures.
#[derive(Clone, Debug)]
pub struct TrainedHierarchy {
    /// The first layer's OA module, of the variant's recipe.
    pub oa: TrainedModule,
    /// The first layer's GS module.
    pub gs: TrainedModule,
    /// The second layer.
    pub scm: TrainedScm,
}

impl TrainedHierarchy {
    /// Its first layer's two modules.
    pub fn first_layer(&self) -> FirstLayer<'_> {
        FirstLayer { oa: &self.oa.esn, gs: &self.gs.esn }
    }
}

/// The first layer of every recipe at one size and weight scheme: both OA recipes' modules and
/// the GS module, each trained once for all the S&CM variants built over them.
#[derive(Clone, Debug)]
pub struct Modules {
    /// The weight scheme of all three.
    pub scheme: Scheme,
    /// [`OaRecipe::Paper`]'s OA module.
    pub paper_oa: TrainedModule,
    /// [`OaRecipe::Exploring`]'s OA module.
    pub exploring_oa: TrainedModule,
    /// The GS module.
    pub gs: TrainedModule,
}

impl Modules {
    /// Trains the three modules at `sizes` with the weight `scheme`, side by side.
    pub fn train(
        demos: &Demonstrations,
        sizes: &Sizes,
        scheme: Scheme,
        seed: u64,
        progress: &Progress,
    ) -> Result<Self, ToolError> {
        let exploring =
            || train_exploring_oa(ExploringOa::SHIPPED, &demos.exploring.oa, sizes, &demos.sim, scheme, seed, progress);
        let paper_and_gs = || train_first_layer(demos, sizes, scheme, seed, progress);
        let (exploring_oa, paper_and_gs) = rayon::join(exploring, paper_and_gs);
        let (paper_oa, gs) = paper_and_gs?;
        Ok(Self { scheme, paper_oa, exploring_oa: exploring_oa?, gs })
    }

    /// The OA module of `recipe`.
    pub fn oa(&self, recipe: OaRecipe) -> &TrainedModule {
        match recipe {
            OaRecipe::Paper => &self.paper_oa,
            OaRecipe::Exploring => &self.exploring_oa,
        }
    }

    /// The whole hierarchy of `variant` over these modules: its S&CM trained over its recipe's OA
    /// module and the GS module, which must be of `variant`'s [`ScmVariant::scheme`].
    pub fn hierarchy(
        &self,
        demos: &Demonstrations,
        variant: &ScmVariant,
        seed: u64,
        progress: &Progress,
    ) -> Result<TrainedHierarchy, ToolError> {
        if variant.scheme() != self.scheme {
            return Err(ToolError::Options(format!(
                "S&CM variant {:?} is {}, its first layer {}",
                variant.name,
                variant.scheme().name(),
                self.scheme.name()
            )));
        }
        let oa = self.oa(variant.oa_recipe);
        let scm = train_scm_variant(demos, &oa.esn, &self.gs.esn, variant, seed, progress)?;
        Ok(TrainedHierarchy { oa: oa.clone(), gs: self.gs.clone(), scm })
    }
}

/// Three S&CM neurons to plot (Fig. 9a: "3 randomly chosen states"), chosen from `seed`.
pub fn probe_neurons(neurons: usize, seed: u64) -> Vec<usize> {
    let mut chosen = Vec::new();
    let mut state = seed ^ 0x0050_524F_4245;
    while chosen.len() < 3.min(neurons) {
        state = modrc_core::rng::mix64(state.wrapping_add(1));
        let i = (state % neurons as u64) as usize;
        if !chosen.contains(&i) {
            chosen.push(i);
        }
    }
    chosen
}

/// The learned hierarchy as an agent, recording three S&CM states.
pub fn hierarchy_agent(oa: &DynEsn, gs: &DynEsn, scm: &DynEsn, seed: u64) -> Result<Agent, ToolError> {
    let probe = probe_neurons(scm.reservoir().state().len(), seed);
    let net = DynHierarchy::new(oa.clone(), gs.clone(), scm.clone())?;
    Ok(Agent::Hierarchy { net: Box::new(net), probe })
}

/// A learned OA or GS module alone as an agent.
pub fn module_agent(esn: &DynEsn) -> Result<Agent, ToolError> {
    Ok(Agent::Module(Box::new(DynModuleController::new(esn.clone())?)))
}

/// The vector method over the two learned modules.
pub fn vector_modules_agent(oa: &DynEsn, gs: &DynEsn) -> Result<Agent, ToolError> {
    Ok(Agent::VectorModules(Box::new(modrc_core::vector_method::VectorMethod::new(
        DynModuleController::new(oa.clone())?,
        DynModuleController::new(gs.clone())?,
    ))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exploring_recipe_seeds_are_distinct_within_and_across_pipeline_seeds_and_repeatable() {
        let all: Vec<u64> = (0..20).flat_map(|seed| exploring_recipe_seeds(seed, 8)).collect();
        let distinct: std::collections::BTreeSet<u64> = all.iter().copied().collect();
        assert_eq!(distinct.len(), all.len());
        assert!(all.iter().all(|&s| s > EXPLORING_RECIPE_SEEDS_FROM));
        assert_eq!(exploring_recipe_seeds(3, 8), exploring_recipe_seeds(3, 8));
        assert_eq!(exploring_recipe_seeds(1, 2), [1_001_001, 1_001_002]);
    }

    #[test]
    fn oa_inputs_reach_the_trained_module_and_its_definition() {
        assert_eq!(OaInputs::PAPER.magnitude_or_paper(), 0.1);
        assert_eq!(OaInputs::SMALL_WEIGHTS.magnitude_or_paper(), SMALL_OA_INPUT_MAGNITUDE);
        let strip = OaInputs::follow_gate_small_weights(SensorModel::FrontStrip);
        assert_eq!(strip.map, InputMap::follow_gate_of(&SensorModel::FrontStrip.wall_follower()));
        assert_ne!(strip.map, OaInputs::follow_gate(SensorModel::SingleRay).map, "the strip's wider gate");

        let sizes = Sizes { oa_neurons: 12, gs_neurons: 10, scm_neurons: 16, oa_rows: 600, gs_rows: 400 };
        let (sim, progress) = (SimConfig::default(), Progress::hidden());
        let data = record_exploring_oa(EXPLORING_OA_TEACHER, &sizes, &sim, 2, &progress).unwrap();
        let inputs = OaInputs::follow_gate_small_weights(SensorModel::SingleRay);
        let module =
            train_exploring_oa(ExploringOa::with_inputs(inputs), &data, &sizes, &sim, Scheme::NormalF32, 2, &progress)
                .unwrap();
        assert_eq!(module.esn.definition().input_magnitude, SMALL_OA_INPUT_MAGNITUDE);
        let blob = module.esn.to_blob();
        assert_eq!(modrc_core::blob::BlobView::parse(&blob).unwrap().input_map(), inputs.map, "the blob keeps the map");
    }

    #[test]
    fn hierarchy_refuses_a_variant_of_another_scheme_and_builds_one_of_its_own() {
        let sizes = Sizes { oa_neurons: 12, gs_neurons: 10, scm_neurons: 16, oa_rows: 600, gs_rows: 400 };
        let progress = Progress::hidden();
        let demos =
            record_demonstrations(&sizes, &SimConfig::default(), RedSwitchParams::DEFAULT, 5, &progress).unwrap();
        let modules = Modules::train(&demos, &sizes, Scheme::NormalF32, 5, &progress).unwrap();
        let own = ScmVariant::paper(sizes.scm_neurons);
        let other = ScmVariant { q15: true, ..own.clone() };

        let refused = modules.hierarchy(&demos, &other, 5, &progress).unwrap_err();
        assert!(
            matches!(&refused, ToolError::Options(m) if m.contains("uniform-q15") && m.contains("normal-f32")),
            "{refused}"
        );
        let built = modules.hierarchy(&demos, &own, 5, &progress).unwrap();
        assert_eq!(built.oa.esn.reservoir().state().len(), 12);
        assert_eq!(built.scm.esn.reservoir().state().len(), 16);
    }
}
