//! Running a trained module open-loop over a dataset (`modrc predict`).
//!
//! Teacher-forced mode feeds the readout the teacher's previous output (`y_prev = t[k−1]`, 0 at
//! the first row), exactly as training did, so predicting over the training data reproduces the
//! training fit; free-run mode feeds the module its own previous output, as in closed loop. An
//! OA module reads the distances, a GS module the camera; an S&CM needs the first layer and sees
//! the 20 inputs of Fig. 6 (camera, distances, OA and GS outputs of that step).

use std::path::Path;

use modrc_core::controller::Observation;
use modrc_core::hierarchy::scm_input;
use modrc_core::normalise::unit_to_speed;
use modrc_core::ModuleKind;

use crate::atomic::write_atomically;
use crate::dataset::Dataset;
use crate::dyn_esn::DynEsn;
use crate::error::ToolError;
use crate::train::{nrmse, target_deviation, OUTPUTS};

/// How `y_prev` is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feedback {
    /// The teacher's previous output.
    TeacherForced,
    /// The module's own previous output.
    FreeRun,
}

/// The first layer an S&CM needs.
#[derive(Clone, Debug)]
pub struct FirstLayerModules {
    /// Obstacle avoidance.
    pub oa: DynEsn,
    /// Goal seeking.
    pub gs: DynEsn,
}

/// Outputs of a module over a dataset, normalised unit, one per row.
#[derive(Clone, Debug, PartialEq)]
pub struct Prediction {
    /// The module's outputs.
    pub outputs: Vec<[f32; OUTPUTS]>,
    /// The teacher's outputs (`speed / 300`).
    pub targets: Vec<[f32; OUTPUTS]>,
}

impl Prediction {
    /// NRMSE over rows `range`, each output's RMSE divided by the standard deviation of its
    /// target over rows `reference` (training uses every row after the washout).
    pub fn nrmse(&self, range: std::ops::Range<usize>, reference: std::ops::Range<usize>) -> f64 {
        let sd = target_deviation(&self.targets[reference]);
        nrmse(&self.outputs[range.clone()], &self.targets[range], sd)
    }
}

/// Whether a module of `kind` goes with the first-layer blobs given (`oa`, `gs`): an S&CM needs
/// both, an OA or GS module neither.
pub fn check_first_layer(kind: ModuleKind, oa: bool, gs: bool) -> Result<(), ToolError> {
    match (kind, oa, gs) {
        (ModuleKind::SwitchCombination, true, true)
        | (ModuleKind::ObstacleAvoidance | ModuleKind::GoalSeeking, false, false) => Ok(()),
        (ModuleKind::SwitchCombination, _, _) => {
            Err(ToolError::Options("predicting with an S&CM blob needs --oa-blob and --gs-blob".into()))
        }
        (kind, _, _) => Err(ToolError::Options(format!("--oa-blob/--gs-blob only apply to an S&CM blob, not {kind}"))),
    }
}

/// The validation fraction `module` was trained with (its blob's `validation=` option), or
/// training's default for a blob that does not record it.
pub fn validation_fraction(module: &DynEsn) -> f64 {
    module
        .training()
        .option("validation")
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|v| *v > 0.0 && *v < 1.0)
        .unwrap_or(crate::train::TrainOptions::default().validation_fraction)
}

/// Runs `module` from rest over `data`.
pub fn predict(
    module: &DynEsn,
    first_layer: Option<&FirstLayerModules>,
    data: &Dataset,
    feedback: Feedback,
) -> Result<Prediction, ToolError> {
    let mut esn = module.clone();
    esn.reset();
    check_first_layer(module.kind(), first_layer.is_some(), first_layer.is_some())?;
    let mut layer = first_layer.map(|l| {
        let (mut oa, mut gs) = (l.oa.clone(), l.gs.clone());
        oa.reset();
        gs.reset();
        (oa, gs)
    });
    let targets: Vec<[f32; OUTPUTS]> = data.samples.iter().map(|s| s.speeds_unit()).collect();
    let mut outputs = Vec::with_capacity(data.len());
    let err = |row: usize, e: modrc_core::normalise::InputError| ToolError::DatasetContent {
        what: "prediction".into(),
        message: format!("row {row}: {e}"),
    };
    for (k, s) in data.samples.iter().enumerate() {
        let input: Vec<f32> = match (&mut layer, module.kind()) {
            (Some((oa, gs)), _) => {
                let obs = Observation { distances: s.distances, camera: s.camera };
                let a = oa.step(&s.distances).map_err(|e| err(k, e))?;
                let a = [a[0], a[1]];
                let g = gs.step(&s.camera).map_err(|e| err(k, e))?;
                let g = [g[0], g[1]];
                scm_input(&obs, &a, &g).to_vec()
            }
            (None, ModuleKind::GoalSeeking) => s.camera.to_vec(),
            (None, _) => s.distances.to_vec(),
        };
        let y = match feedback {
            Feedback::TeacherForced => {
                let prev = if k == 0 { [0.0; OUTPUTS] } else { targets[k - 1] };
                esn.step_forced(&input, &prev)
            }
            Feedback::FreeRun => esn.step(&input),
        }
        .map_err(|e| err(k, e))?;
        outputs.push([y[0], y[1]]);
    }
    Ok(Prediction { outputs, targets })
}

/// Writes a prediction as CSV: `time_s`, the module's speeds in steps/s and in the unit, and the
/// teacher's speeds in steps/s.
pub fn write_prediction(path: &Path, data: &Dataset, p: &Prediction) -> Result<(), ToolError> {
    write_atomically(path, |w| {
        let mut csv = csv::Writer::from_writer(w);
        csv.write_record([
            "time_s",
            "left_steps_s",
            "right_steps_s",
            "left_unit",
            "right_unit",
            "teacher_left_steps_s",
            "teacher_right_steps_s",
        ])?;
        for ((s, y), _) in data.samples.iter().zip(&p.outputs).zip(&p.targets) {
            csv.write_record(&[
                format!("{}", s.time_s),
                format!("{}", unit_to_speed(y[0])),
                format!("{}", unit_to_speed(y[1])),
                format!("{}", y[0]),
                format!("{}", y[1]),
                format!("{}", s.left_steps_s),
                format!("{}", s.right_steps_s),
            ])?;
        }
        csv.flush()?;
        Ok(())
    })
}
