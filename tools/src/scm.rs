//! The S&CM's training set, built exactly as Fig. 7, and its training (§V).
//!
//! The OA and GS demonstrations are concatenated in time: first the OA part, then the GS part.
//! Each row holds the 20 inputs of Fig. 6 — camera (8), distances (8), OA speeds / 300 (2),
//! GS speeds / 300 (2) — and a target:
//!
//! | | OA part, row `k` | GS part, row `k` |
//! |---|---|---|
//! | camera | GS camera of row `k mod n_GS` (arrow B) | GS camera of row `k` |
//! | distances | OA distances of row `k` | OA distances of row `k mod n_OA` (arrow A) |
//! | OA speed inputs | the OA speeds (source below) | the fill |
//! | GS speed inputs | the fill | the GS speeds (source below) |
//! | target (teacher-forced) | the OA teacher's speeds / 300 | the GS teacher's speeds / 300 |
//!
//! Rows are aligned by sample index; when the donor dataset is shorter it is **tiled** (indices
//! wrap around), when longer only its first rows are used. Every choice Fig. 7 leaves open is an
//! explicit option recorded in the blob:
//!
//! * [`Fill`] — the absent module's speed inputs: a constant (the paper: 1) or that module's own
//!   outputs on the filled data;
//! * [`SpeedSource`] — where the present module's speed inputs come from: the teacher's recorded
//!   speeds (what the paper implies) or the trained OA/GS module run open-loop over the part,
//!   its outputs bounded to ±1 by [`speed_input`] as in closed loop;
//! * noise on `y_prev` and on the inputs, and whether the readout sees the inputs directly
//!   ([`TrainOptions`]).
//!
//! Each part is its own training sequence: the reservoir starts from rest at the start of each
//! part and both parts have their washout and their held-out tail.
//!
//! [`Construction::Demonstrated`] (ours, not the paper's) trains on a demonstration of the switch
//! itself instead ([`ScmData::Switch`], recorded by `modrc record scm`: the
//! [`RedSwitch`](modrc_core::teacher::RedSwitch) teacher in `scm-train`). Each row holds the same
//! 20 inputs, with the first layer's own outputs on that row's senses as the speed inputs, and the
//! switch teacher's command as target. Rows then show red and obstacles together, and the speed
//! inputs are what the first layer really says in those states.
//!
//! **The trap.** With the teachers' speeds as inputs the targets are among the inputs: in the OA
//! part the target *is* the OA speed input, in the GS part it *is* the GS speed input, so the
//! fixed sum `y = y_OA + y_GS − fill` fits both parts exactly without the reservoir. A near-zero
//! validation NRMSE then means a degenerate solution, not success. [`train_scm`] fits the speed
//! inputs alone linearly; if that fit's validation NRMSE is below [`DEGENERATE_NRMSE`] it reports
//! the solution as degenerate (and records `degenerate=yes`). Judge such a module in closed loop.

use std::borrow::Cow;
use std::fmt;

use modrc_core::controller::CAMERA_BLOCKS;
use modrc_core::hierarchy::{speed_input, SCM_INPUTS};
use modrc_core::ModuleKind;

use crate::dataset::Dataset;
use crate::dyn_esn::DynEsn;
use crate::error::ToolError;
use crate::progress::Progress;
use crate::train::{fit, ReservoirOverrides, Sequence, TrainOptions, Trained, OUTPUTS};

/// A speed-input baseline below this validation NRMSE marks the solution degenerate.
pub const DEGENERATE_NRMSE: f64 = 0.05;

/// The first of the four speed input channels (OA left, OA right, GS left, GS right).
pub const SPEED_INPUTS: usize = 16;

/// What the absent module's two speed inputs hold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fill {
    /// A constant in the normalised unit (the paper: 1).
    Constant(f32),
    /// The absent module's own outputs on the filled data (needs [`SpeedSource::Modules`]).
    Module,
}

impl fmt::Display for Fill {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Constant(v) => write!(f, "{v}"),
            Self::Module => f.write_str("module"),
        }
    }
}

impl std::str::FromStr for Fill {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        if s == "module" {
            return Ok(Self::Module);
        }
        match s.parse::<f32>() {
            Ok(v) if v.is_finite() => Ok(Self::Constant(v)),
            _ => Err(format!("{s:?} is neither a finite number nor `module`")),
        }
    }
}

/// Where the present module's speed inputs come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum SpeedSource {
    /// The teachers' recorded speeds / 300 (what the paper implies).
    #[default]
    Teachers,
    /// The trained OA and GS modules' own outputs, run open-loop over the part.
    Modules,
}

impl SpeedSource {
    /// The name used on the command line and in the options record.
    pub fn name(self) -> &'static str {
        match self {
            Self::Teachers => "teachers",
            Self::Modules => "modules",
        }
    }
}

/// How the two datasets become the S&CM's training sequences.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Construction {
    /// The paper's Fig. 7: the OA demonstration followed by the GS one, each with the absent
    /// module's speed inputs filled.
    Fig7,
    /// Fig. 7, then the OA part's camera blanked and the GS part reduced to the rows with red in
    /// view: "no red" means "follow OA" (the shipped hierarchy's, with `--fill 0 --speed-source
    /// modules --feedback-noise 0.1`).
    RedGated,
    /// A demonstration of the switch itself (`record scm`), with the modules' outputs as speed
    /// inputs (needs `--speed-source modules`).
    Demonstrated,
}

impl Construction {
    /// The name used on the command line and in the options record.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fig7 => "fig7",
            Self::RedGated => "red-gated",
            Self::Demonstrated => "demonstrated",
        }
    }
}

impl serde::Serialize for Construction {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

/// What the S&CM is trained on.
#[derive(Clone, Copy, Debug)]
pub enum ScmData<'a> {
    /// The OA and GS demonstrations ([`Construction::Fig7`], [`Construction::RedGated`]).
    Primitives {
        /// The OA teacher's demonstration.
        oa: &'a Dataset,
        /// The GS teacher's demonstration.
        gs: &'a Dataset,
    },
    /// Demonstrations of the switch itself ([`Construction::Demonstrated`]), one per episode:
    /// the recording and, after DAgger ([`crate::dagger::train_scm_with_dagger`]), each of the
    /// learner's runs. The reservoirs start from rest at each.
    Switch(&'a [Dataset]),
    /// [`ScmData::Switch`] with the first layer already run over each episode
    /// ([`demonstrated_sequence`]): DAgger keeps these, so a round does not run the first layer
    /// over the earlier episodes again. The same bits as `Switch` over the same episodes.
    SwitchSequences(&'a [Sequence]),
}

/// The Fig. 7 choices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScmOptions {
    /// The absent module's speed inputs.
    pub fill: Fill,
    /// The present module's speed inputs.
    pub speed_source: SpeedSource,
    /// Fig. 7 as written, or red-gated.
    pub construction: Construction,
}

impl Default for ScmOptions {
    fn default() -> Self {
        Self { fill: Fill::Constant(1.0), speed_source: SpeedSource::Teachers, construction: Construction::Fig7 }
    }
}

/// The trained OA and GS modules, when the speed inputs come from them.
#[derive(Clone, Copy, Debug)]
pub struct FirstLayer<'a> {
    /// Obstacle avoidance.
    pub oa: &'a DynEsn,
    /// Goal seeking.
    pub gs: &'a DynEsn,
}

/// Runs a module open-loop (its own outputs fed back) from rest over rows of raw inputs and gives
/// its outputs as the S&CM's speed inputs, bounded by [`speed_input`] exactly as in closed loop.
fn run_module(module: &DynEsn, rows: &[[f32; 8]]) -> Result<Vec<[f32; OUTPUTS]>, ToolError> {
    let mut esn = module.clone();
    esn.reset();
    rows.iter()
        .map(|raw| {
            let y = esn
                .step(raw)
                .map_err(|e| ToolError::ModuleRun { module: module.kind().to_string(), message: e.to_string() })?;
            Ok(speed_input(&[y[0], y[1]]))
        })
        .collect()
}

/// Both first-layer modules are what their places need: OA and GS, 8 inputs, 2 outputs.
fn check_layer(layer: FirstLayer<'_>) -> Result<(), ToolError> {
    for (esn, kind) in [(layer.oa, ModuleKind::ObstacleAvoidance), (layer.gs, ModuleKind::GoalSeeking)] {
        if esn.kind() != kind || esn.inputs() != kind.inputs() || esn.outputs() != OUTPUTS {
            return Err(ToolError::Options(format!(
                "the {kind} first-layer module is a {} module with {} inputs and {} outputs",
                esn.kind(),
                esn.inputs(),
                esn.outputs()
            )));
        }
    }
    Ok(())
}

/// The two Fig. 7 parts as training sequences `[OA part, GS part]`.
pub fn build_fig7(
    oa: &Dataset,
    gs: &Dataset,
    options: &ScmOptions,
    modules: Option<FirstLayer<'_>>,
) -> Result<[Sequence; 2], ToolError> {
    if oa.is_empty() || gs.is_empty() {
        return Err(ToolError::DatasetContent {
            what: if oa.is_empty() { "oa".into() } else { "gs".into() },
            message: "the S&CM needs both demonstrations; this one has no samples".into(),
        });
    }
    let needs_modules = options.speed_source == SpeedSource::Modules || options.fill == Fill::Module;
    if options.fill == Fill::Module && options.speed_source != SpeedSource::Modules {
        return Err(ToolError::Options("--fill module needs --speed-source modules".into()));
    }
    let modules = match (needs_modules, modules) {
        (true, None) => {
            return Err(ToolError::Options("--speed-source modules needs --oa-blob and --gs-blob".into()));
        }
        (true, Some(m)) => {
            check_layer(m)?;
            Some(m)
        }
        (false, _) => None,
    };
    let (n_oa, n_gs) = (oa.len(), gs.len());
    // Each part's camera and distance columns, after arrows A and B.
    let oa_distances: Vec<[f32; 8]> = oa.samples.iter().map(|s| s.distances).collect();
    let oa_camera: Vec<[f32; 8]> = (0..n_oa).map(|k| gs.samples[k % n_gs].camera).collect();
    let gs_camera: Vec<[f32; 8]> = gs.samples.iter().map(|s| s.camera).collect();
    let gs_distances: Vec<[f32; 8]> = (0..n_gs).map(|k| oa.samples[k % n_oa].distances).collect();

    let teacher = |d: &Dataset| -> Vec<[f32; OUTPUTS]> { d.samples.iter().map(|s| s.speeds_unit()).collect() };
    let constant = |v: f32, n: usize| vec![[v; OUTPUTS]; n];
    // (OA speed inputs, GS speed inputs) per part.
    let (oa_part_oa, gs_part_gs) = match (options.speed_source, modules) {
        (SpeedSource::Modules, Some(m)) => (run_module(m.oa, &oa_distances)?, run_module(m.gs, &gs_camera)?),
        _ => (teacher(oa), teacher(gs)),
    };
    let (oa_part_gs, gs_part_oa) = match (options.fill, modules) {
        (Fill::Module, Some(m)) => (run_module(m.gs, &oa_camera)?, run_module(m.oa, &gs_distances)?),
        (Fill::Constant(v), _) => (constant(v, n_oa), constant(v, n_gs)),
        (Fill::Module, None) => unreachable_fill(),
    };

    let part = |camera: &[[f32; 8]], distances: &[[f32; 8]], oa_in: &[[f32; 2]], gs_in: &[[f32; 2]], d: &Dataset| {
        let mut s = Sequence { inputs: Vec::with_capacity(d.len() * SCM_INPUTS), targets: teacher(d) };
        for k in 0..d.len() {
            s.inputs.extend_from_slice(&camera[k]);
            s.inputs.extend_from_slice(&distances[k]);
            s.inputs.extend_from_slice(&oa_in[k]);
            s.inputs.extend_from_slice(&gs_in[k]);
        }
        s
    };
    Ok([
        part(&oa_camera, &oa_distances, &oa_part_oa, &oa_part_gs, oa),
        part(&gs_camera, &gs_distances, &gs_part_oa, &gs_part_gs, gs),
    ])
}

/// `Fill::Module` without modules is rejected before the columns are built.
fn unreachable_fill() -> (Vec<[f32; OUTPUTS]>, Vec<[f32; OUTPUTS]>) {
    (Vec::new(), Vec::new())
}

/// A trained S&CM and whether its fit is degenerate.
#[derive(Clone, Debug)]
pub struct ScmTrained {
    /// The module and its figures.
    pub trained: Trained,
    /// Validation NRMSE of the targets fitted linearly on the four speed inputs alone.
    pub speed_inputs_nrmse: f64,
    /// A warning when that fit is (near) exact: the readout can copy its inputs.
    pub degenerate: Option<String>,
}

/// Trains the S&CM on `scm.construction` of `data`.
pub fn train_scm(
    data: ScmData<'_>,
    reservoir: &ReservoirOverrides,
    options: &TrainOptions,
    scm: &ScmOptions,
    modules: Option<FirstLayer<'_>>,
    progress: &Progress,
) -> Result<ScmTrained, ToolError> {
    let def = reservoir.definition(ModuleKind::SwitchCombination)?;
    let (sequences, text) = match (scm.construction, data) {
        (Construction::Demonstrated, ScmData::Switch(demos)) => {
            let layer = demonstrated_layer(scm.speed_source, modules)?;
            let sequences = demos.iter().map(|d| demonstrated_sequence(d, layer)).collect::<Result<Vec<_>, _>>()?;
            demonstrated(Cow::Owned(sequences))?
        }
        (Construction::Demonstrated, ScmData::SwitchSequences(sequences)) => {
            demonstrated_layer(scm.speed_source, modules)?;
            demonstrated(Cow::Borrowed(sequences))?
        }
        (Construction::Demonstrated, ScmData::Primitives { .. }) => {
            return Err(ToolError::Options(
                "the demonstrated construction trains on a demonstration of the switch (`record scm`), \
                 not on the OA and GS demonstrations"
                    .into(),
            ))
        }
        (Construction::Fig7 | Construction::RedGated, ScmData::Switch(_) | ScmData::SwitchSequences(_)) => {
            return Err(ToolError::Options(format!(
                "the {} construction needs the OA and GS demonstrations, not a switch demonstration",
                scm.construction.name()
            )))
        }
        (Construction::Fig7, ScmData::Primitives { oa, gs }) => {
            let text = format!(
                "module=scm fill={} speed_source={} oa_rows={} gs_rows={} alignment=index-tiled parts=reset-each",
                scm.fill,
                scm.speed_source.name(),
                oa.len(),
                gs.len()
            );
            (Cow::Owned(Vec::from(build_fig7(oa, gs, scm, modules)?)), text)
        }
        (Construction::RedGated, ScmData::Primitives { oa, gs }) => {
            let sequences = red_gated_sequences(oa, gs, scm, modules)?;
            let text = format!(
                "module=scm fill={} speed_source={} construction=red-gated oa_rows={} gs_rows_with_red={}",
                scm.fill,
                scm.speed_source.name(),
                sequences[0].len(),
                sequences[1].len()
            );
            (Cow::Owned(Vec::from(sequences)), text)
        }
    };
    let speed_channels: Vec<usize> = (SPEED_INPUTS..SCM_INPUTS).collect();
    let mut trained = fit(
        ModuleKind::SwitchCombination,
        &def,
        &sequences,
        options,
        &text,
        &[("speed_inputs", speed_channels)],
        progress,
    )?;
    let baseline = &trained.report.baselines[1];
    let speed_inputs_nrmse = baseline.nrmse_validation;
    let degenerate = (speed_inputs_nrmse < DEGENERATE_NRMSE).then(|| {
        let names = ["oaL", "oaR", "gsL", "gsR"];
        let fits: Vec<String> = baseline
            .coefficients
            .iter()
            .zip(["left", "right"])
            .map(|(c, side)| {
                let terms: Vec<String> = names.iter().zip(c).map(|(n, v)| format!("{v:+.3}·{n}")).collect();
                format!("{side} ≈ {} {:+.3}", terms.join(" "), c[names.len()])
            })
            .collect();
        format!(
            "DEGENERATE: the targets are a linear function of the four speed inputs alone (validation NRMSE \
             {speed_inputs_nrmse:.4} < {DEGENERATE_NRMSE}): {}. The readout can copy its inputs without the \
             reservoir, so a low validation NRMSE here is not success; judge this S&CM in closed loop.",
            fits.join("; ")
        )
    });
    let record = trained.esn.training().clone();
    let options_text = format!(
        "{} degenerate={} speed_inputs_nrmse={speed_inputs_nrmse:.4}",
        record.options,
        crate::train::yes_no(degenerate.is_some())
    );
    trained.esn = trained.esn.with_options(options_text);
    Ok(ScmTrained { trained, speed_inputs_nrmse, degenerate })
}

/// The first layer the demonstrated construction takes its speed inputs from (it must have one).
fn demonstrated_layer<'a>(source: SpeedSource, modules: Option<FirstLayer<'a>>) -> Result<FirstLayer<'a>, ToolError> {
    match (source, modules) {
        (SpeedSource::Modules, Some(layer)) => Ok(layer),
        (SpeedSource::Modules, None) => {
            Err(ToolError::Options("--speed-source modules needs --oa-blob and --gs-blob".into()))
        }
        (SpeedSource::Teachers, _) => Err(ToolError::Options(
            "the demonstrated construction takes its speed inputs from the first layer: \
             use --speed-source modules with --oa-blob and --gs-blob"
                .into(),
        )),
    }
}

/// The demonstrated construction's training sequences (at least one) and their description.
fn demonstrated(sequences: Cow<'_, [Sequence]>) -> Result<(Cow<'_, [Sequence]>, String), ToolError> {
    if sequences.is_empty() {
        return Err(ToolError::DatasetContent { what: "scm".into(), message: "no switch demonstration".into() });
    }
    let rows: Vec<String> = sequences.iter().map(|s| s.len().to_string()).collect();
    let text = format!("module=scm speed_source=modules construction=demonstrated rows={}", rows.join("+"));
    Ok((sequences, text))
}

/// The demonstrated-switch construction: every row of `demo` with Fig. 6's 20 inputs, the first
/// layer run open-loop over the rows' senses giving the speed inputs, and the switch teacher's
/// command as target.
pub fn demonstrated_sequence(demo: &Dataset, layer: FirstLayer<'_>) -> Result<Sequence, ToolError> {
    if demo.is_empty() {
        return Err(ToolError::DatasetContent {
            what: "scm".into(),
            message: "the switch demonstration has no samples".into(),
        });
    }
    check_layer(layer)?;
    let distances: Vec<[f32; 8]> = demo.samples.iter().map(|s| s.distances).collect();
    let camera: Vec<[f32; 8]> = demo.samples.iter().map(|s| s.camera).collect();
    let (oa, gs) = (run_module(layer.oa, &distances)?, run_module(layer.gs, &camera)?);
    let mut sequence = Sequence {
        inputs: Vec::with_capacity(demo.len() * SCM_INPUTS),
        targets: demo.samples.iter().map(|s| s.speeds_unit()).collect(),
    };
    for k in 0..demo.len() {
        sequence.inputs.extend_from_slice(&camera[k]);
        sequence.inputs.extend_from_slice(&distances[k]);
        sequence.inputs.extend_from_slice(&oa[k]);
        sequence.inputs.extend_from_slice(&gs[k]);
    }
    Ok(sequence)
}

/// The red-gated construction: Fig. 7's two parts, then the OA part's camera blanked (no red) and
/// the GS part reduced to the rows with red in view (kept in order as one sequence).
fn red_gated_sequences(
    oa: &Dataset,
    gs: &Dataset,
    scm: &ScmOptions,
    layer: Option<FirstLayer<'_>>,
) -> Result<[Sequence; 2], ToolError> {
    let [mut oa_part, gs_part] = build_fig7(oa, gs, scm, layer)?;
    // With the modules as speed sources, the OA part's GS inputs are what the GS module says when
    // it sees no red (its search turn), exactly what it feeds the S&CM in closed loop.
    let mut gs_module = layer.map(|l| l.gs.clone());
    if let Some(m) = gs_module.as_mut() {
        m.reset();
    }
    for row in oa_part.inputs.chunks_mut(SCM_INPUTS) {
        row[..CAMERA_BLOCKS].fill(0.0);
        if let Some(m) = gs_module.as_mut() {
            let y = m.step(&[0.0; CAMERA_BLOCKS]).map_err(|e| ToolError::ModuleRun {
                module: ModuleKind::GoalSeeking.to_string(),
                message: e.to_string(),
            })?;
            row[SPEED_INPUTS + 2..SCM_INPUTS].copy_from_slice(&speed_input(&[y[0], y[1]]));
        }
    }
    let mut gated = Sequence::default();
    for (row, target) in gs_part.inputs.chunks(SCM_INPUTS).zip(&gs_part.targets) {
        if row[..CAMERA_BLOCKS].iter().any(|&c| c > 0.5) {
            gated.inputs.extend_from_slice(row);
            gated.targets.push(*target);
        }
    }
    if gated.is_empty() {
        return Err(ToolError::DatasetContent {
            what: "gs".into(),
            message: "the red-gated construction needs rows with red in view; this demonstration has none".into(),
        });
    }
    Ok([oa_part, gated])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::Sample;

    fn tiny(offset: f32, n: usize) -> Dataset {
        Dataset::new(
            (0..n)
                .map(|k| Sample {
                    distances: core::array::from_fn(|i| offset + (10 * k + i) as f32),
                    camera: core::array::from_fn(|i| ((k + i) % 2) as f32),
                    left_steps_s: offset + 3.0 * k as f32,
                    right_steps_s: -(offset + 3.0 * k as f32),
                    ..Default::default()
                })
                .collect(),
        )
    }

    #[test]
    fn fig7_cell_by_cell() {
        let (oa, gs) = (tiny(0.0, 3), tiny(100.0, 2));
        let [a, b] =
            build_fig7(&oa, &gs, &ScmOptions { fill: Fill::Constant(1.0), ..Default::default() }, None).unwrap();
        assert_eq!((a.len(), b.len()), (3, 2));
        for k in 0..3 {
            let row = &a.inputs[k * 20..(k + 1) * 20];
            assert_eq!(&row[..8], &gs.samples[k % 2].camera, "OA part row {k}: camera from GS (arrow B), tiled");
            assert_eq!(&row[8..16], &oa.samples[k].distances, "OA part row {k}: own distances");
            assert_eq!(&row[16..18], &oa.samples[k].speeds_unit(), "OA part row {k}: OA teacher speeds");
            assert_eq!(&row[18..20], &[1.0, 1.0], "OA part row {k}: GS speeds filled");
            assert_eq!(a.targets[k], oa.samples[k].speeds_unit(), "OA part target");
        }
        for k in 0..2 {
            let row = &b.inputs[k * 20..(k + 1) * 20];
            assert_eq!(&row[..8], &gs.samples[k].camera, "GS part row {k}: own camera");
            assert_eq!(&row[8..16], &oa.samples[k].distances, "GS part row {k}: distances from OA (arrow A)");
            assert_eq!(&row[16..18], &[1.0, 1.0], "GS part row {k}: OA speeds filled");
            assert_eq!(&row[18..20], &gs.samples[k].speeds_unit(), "GS part row {k}: GS teacher speeds");
            assert_eq!(b.targets[k], gs.samples[k].speeds_unit(), "GS part target");
        }
        // A longer GS donor is truncated: the OA part only uses its first rows.
        let [a, _] = build_fig7(&tiny(0.0, 2), &tiny(100.0, 5), &ScmOptions::default(), None).unwrap();
        assert_eq!(a.len(), 2);
        assert_eq!(&a.inputs[20..28], &tiny(100.0, 5).samples[1].camera);
    }

    #[test]
    fn demonstrated_rows_hold_the_first_layers_outputs_and_the_switch_command() {
        use crate::synthetic;
        use crate::train::train_module;
        let p = Progress::hidden();
        let small = |n| ReservoirOverrides { neurons: Some(n), seed: 1, ..Default::default() };
        let fit = TrainOptions::default();
        let oa_data = synthetic::obstacle_avoidance(300, 1);
        let oa = train_module(ModuleKind::ObstacleAvoidance, &oa_data, &small(20), &fit, &p).unwrap().esn;
        let gs_data = synthetic::goal_seeking(300, 2);
        let gs = train_module(ModuleKind::GoalSeeking, &gs_data, &small(20), &fit, &p).unwrap().esn;
        let (demo, layer) = (tiny(0.0, 5), FirstLayer { oa: &oa, gs: &gs });
        let rows = demonstrated_sequence(&demo, layer).unwrap();
        let (mut oa_alone, mut gs_alone) = (oa.clone(), gs.clone());
        oa_alone.reset();
        gs_alone.reset();
        for (k, s) in demo.samples.iter().enumerate() {
            let row = &rows.inputs[k * SCM_INPUTS..(k + 1) * SCM_INPUTS];
            assert_eq!(&row[..8], &s.camera, "row {k}: its own camera");
            assert_eq!(&row[8..16], &s.distances, "row {k}: its own distances");
            let (oa_y, gs_y) = (oa_alone.step(&s.distances).unwrap(), gs_alone.step(&s.camera).unwrap());
            assert_eq!(row[16..18], speed_input(&[oa_y[0], oa_y[1]]), "row {k}: the OA module's output");
            assert_eq!(row[18..20], speed_input(&[gs_y[0], gs_y[1]]), "row {k}: the GS module's output");
            assert_eq!(rows.targets[k], s.speeds_unit(), "row {k}: the switch teacher's command");
        }

        // The construction, its data and its speed source must agree.
        let demonstrated = ScmOptions {
            speed_source: SpeedSource::Modules,
            construction: Construction::Demonstrated,
            ..Default::default()
        };
        let train = |data, scm: &ScmOptions, layer| train_scm(data, &small(30), &fit, scm, layer, &p).map(|_| ());
        let primitives = ScmData::Primitives { oa: &oa_data, gs: &gs_data };
        let e = train(primitives, &demonstrated, Some(layer)).unwrap_err().to_string();
        assert!(e.contains("not on the OA and GS demonstrations"), "{e}");
        let e =
            train(ScmData::Switch(std::slice::from_ref(&demo)), &ScmOptions::default(), None).unwrap_err().to_string();
        assert!(e.contains("fig7 construction needs the OA and GS demonstrations"), "{e}");
        let by_teachers = ScmOptions { speed_source: SpeedSource::Teachers, ..demonstrated };
        let e = train(ScmData::Switch(std::slice::from_ref(&demo)), &by_teachers, Some(layer)).unwrap_err().to_string();
        assert!(e.contains("use --speed-source modules"), "{e}");
        let swapped = FirstLayer { oa: &gs, gs: &oa };
        let e = demonstrated_sequence(&demo, swapped).unwrap_err().to_string();
        assert!(e.contains("first-layer module is a gs module"), "{e}");
        assert!(demonstrated_sequence(&Dataset::default(), layer).is_err(), "an empty demonstration");
    }

    #[test]
    fn training_rows_bound_an_overshooting_module_as_the_closed_loop_does() {
        use crate::synthetic;
        use crate::train::train_module;
        use modrc_core::hierarchy::scm_input;
        use modrc_core::Observation;
        let p = Progress::hidden();
        let small = ReservoirOverrides { neurons: Some(20), seed: 1, ..Default::default() };
        let fit = TrainOptions::default();
        let oa_data = synthetic::obstacle_avoidance(300, 1);
        let oa = train_module(ModuleKind::ObstacleAvoidance, &oa_data, &small, &fit, &p).unwrap().esn;
        let gs_data = synthetic::goal_seeking(300, 2);
        let gs = train_module(ModuleKind::GoalSeeking, &gs_data, &small, &fit, &p).unwrap().esn;
        // Far past the wheels' range, like the exploring OA module's first outputs from rest.
        let mut readout = oa.readout().clone();
        readout.w_b = vec![10.5, -6.7];
        let (normaliser, reservoir, record) = (oa.normaliser().clone(), oa.reservoir().clone(), oa.training().clone());
        let oa = DynEsn::from_parts(oa.kind(), normaliser, reservoir, readout, record).unwrap();
        let demo = tiny(0.0, 5);
        let rows = demonstrated_sequence(&demo, FirstLayer { oa: &oa, gs: &gs }).unwrap();
        let (mut oa_alone, mut gs_alone) = (oa.clone(), gs.clone());
        oa_alone.reset();
        gs_alone.reset();
        let mut overshoots = 0;
        for (k, s) in demo.samples.iter().enumerate() {
            let oa_y: [f32; 2] = oa_alone.step(&s.distances).unwrap().try_into().unwrap();
            let gs_y: [f32; 2] = gs_alone.step(&s.camera).unwrap().try_into().unwrap();
            overshoots += oa_y.iter().filter(|v| v.abs() > 1.0).count();
            let observation = Observation { distances: s.distances, camera: s.camera };
            let closed_loop = scm_input(&observation, &oa_y, &gs_y);
            assert_eq!(rows.inputs[k * SCM_INPUTS..(k + 1) * SCM_INPUTS], closed_loop, "row {k}");
        }
        assert!(overshoots > 0, "the biased module leaves the wheels' range");
    }

    #[test]
    fn contradictory_choices_are_rejected() {
        let (oa, gs) = (tiny(0.0, 3), tiny(100.0, 2));
        let e = build_fig7(
            &oa,
            &gs,
            &ScmOptions { fill: Fill::Module, speed_source: SpeedSource::Teachers, ..Default::default() },
            None,
        );
        assert!(e.unwrap_err().to_string().contains("--fill module needs --speed-source modules"));
        let e = build_fig7(&oa, &gs, &ScmOptions { speed_source: SpeedSource::Modules, ..Default::default() }, None);
        assert!(e.unwrap_err().to_string().contains("--oa-blob and --gs-blob"));
        assert!("module".parse::<Fill>().is_ok() && "0.5".parse::<Fill>() == Ok(Fill::Constant(0.5)));
        assert!("x".parse::<Fill>().is_err() && "inf".parse::<Fill>().is_err());
    }
}
