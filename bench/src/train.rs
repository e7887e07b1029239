//! Case 4: the S&CM readout trained end to end — harvesting states, then the ridge fit.
//!
//! Features per sample are eq. (4)'s `[u; x; y_prev; 1]` (teacher forcing: `y_prev` is the
//! previous target). They are harvested in blocks of [`BLOCK`] rows as f64; each block adds its
//! Gram matrix to `MᵀM` and `MᵀY` with matrix products (nalgebra's `gemm`, a cache-blocked SIMD
//! kernel) — for `MᵀM` only the panel blocks on and above the diagonal, mirrored at the end. The fit solves `(MᵀM + λI) W = MᵀY` by Cholesky. This is the benchmark's own trainer;
//! the CLI's trainer (`modrc-tools`) may differ in details, not in the work done.

use std::time::Duration;

use cpu_time::ThreadTime;

use modrc_core::recurrent::Recurrent;
use modrc_core::reservoir::Reservoir;
use nalgebra::DMatrix;

/// Samples harvested before a Gram update.
pub const BLOCK: usize = 256;

/// The accumulated normal equations.
pub struct Normal {
    /// `MᵀM`, features × features.
    pub mtm: DMatrix<f64>,
    /// `MᵀY`, features × outputs.
    pub mty: DMatrix<f64>,
    /// Number of samples.
    pub samples: usize,
}

/// How long each part took, in thread CPU time (see [`crate::cputime`]).
#[derive(Clone, Copy, Debug)]
pub struct Timings {
    /// Reservoir updates and Gram accumulation.
    pub harvest: Duration,
    /// Regularisation and solve.
    pub fit: Duration,
}

/// Why a fit failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FitError {
    /// `inputs` and `targets` differ in length.
    LengthMismatch,
    /// `MᵀM + λI` is not positive definite (λ too small for the data).
    NotPositiveDefinite,
}

impl std::fmt::Display for FitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::LengthMismatch => f.write_str("inputs and targets differ in length"),
            Self::NotPositiveDefinite => f.write_str("regularised normal matrix is not positive definite"),
        }
    }
}

impl std::error::Error for FitError {}

/// Runs `reservoir` over `inputs` (normalised) and accumulates the normal equations.
pub fn harvest<const I: usize, const N: usize, const O: usize, W: Recurrent<N>>(
    reservoir: &mut Reservoir<I, N, W>,
    inputs: &[[f32; I]],
    targets: &[[f32; O]],
) -> Result<Normal, FitError> {
    if inputs.len() != targets.len() {
        return Err(FitError::LengthMismatch);
    }
    let features = I + N + O + 1;
    let mut mtm = DMatrix::<f64>::zeros(features, features);
    let mut mty = DMatrix::<f64>::zeros(features, O);
    // Row-major block (features contiguous per sample) viewed both ways for the products.
    let mut bt = DMatrix::<f64>::zeros(features, BLOCK);
    let mut yb = DMatrix::<f64>::zeros(BLOCK, O);
    let mut previous = [0.0f32; O];
    let mut filled = 0;
    for (u, y) in inputs.iter().zip(targets) {
        reservoir.update(u);
        let mut col = bt.column_mut(filled);
        let feats = u.iter().chain(reservoir.state()).chain(&previous).chain(&[1.0f32]);
        for (slot, &v) in col.iter_mut().zip(feats) {
            *slot = f64::from(v);
        }
        for (o, &t) in y.iter().enumerate() {
            yb[(filled, o)] = f64::from(t);
        }
        previous = *y;
        filled += 1;
        if filled == BLOCK {
            accumulate(&mut mtm, &mut mty, &bt, &yb, BLOCK);
            filled = 0;
        }
    }
    if filled > 0 {
        accumulate(&mut mtm, &mut mty, &bt, &yb, filled);
    }
    mirror_upper(&mut mtm);
    Ok(Normal { mtm, mty, samples: inputs.len() })
}

/// Feature panels of the Gram update: only the blocks on and above the diagonal are computed
/// (`MᵀM` is symmetric), 10 of 16 blocks, and the lower triangle is mirrored once at the end.
const GRAM_PANELS: usize = 4;

/// `(first, len)` of feature panel `p` of `features`.
fn panel(features: usize, p: usize) -> (usize, usize) {
    let (first, next) = (p * features / GRAM_PANELS, (p + 1) * features / GRAM_PANELS);
    (first, next - first)
}

fn accumulate(mtm: &mut DMatrix<f64>, mty: &mut DMatrix<f64>, bt: &DMatrix<f64>, yb: &DMatrix<f64>, rows: usize) {
    let b = bt.columns(0, rows);
    let bt_t = b.transpose();
    let features = mtm.nrows();
    for pi in 0..GRAM_PANELS {
        let (r0, rn) = panel(features, pi);
        for pj in pi..GRAM_PANELS {
            let (c0, cn) = panel(features, pj);
            mtm.view_mut((r0, c0), (rn, cn)).gemm(1.0, &b.rows(r0, rn), &bt_t.columns(c0, cn), 1.0);
        }
    }
    mty.gemm(1.0, &b, &yb.rows(0, rows), 1.0);
}

/// Copies the upper triangle of the panel-accumulated `MᵀM` onto the lower one.
fn mirror_upper(mtm: &mut DMatrix<f64>) {
    for c in 0..mtm.ncols() {
        for r in c + 1..mtm.nrows() {
            mtm[(r, c)] = mtm[(c, r)];
        }
    }
}

/// Solves the ridge problem; the readout as `features × outputs` (`[u; x; y_prev; 1]` order).
pub fn fit(normal: Normal, ridge: f64) -> Result<DMatrix<f64>, FitError> {
    let mut a = normal.mtm;
    for i in 0..a.nrows() {
        a[(i, i)] += ridge;
    }
    let chol = a.cholesky().ok_or(FitError::NotPositiveDefinite)?;
    Ok(chol.solve(&normal.mty))
}

/// Harvest + fit, timed separately (single-threaded: nalgebra's products run on this thread).
pub fn train<const I: usize, const N: usize, const O: usize, W: Recurrent<N>>(
    reservoir: &mut Reservoir<I, N, W>,
    inputs: &[[f32; I]],
    targets: &[[f32; O]],
    ridge: f64,
) -> Result<(DMatrix<f64>, Timings), FitError> {
    let t0 = ThreadTime::now();
    let normal = harvest(reservoir, inputs, targets)?;
    let harvest = t0.elapsed();
    let t1 = ThreadTime::now();
    let w = fit(normal, ridge)?;
    Ok((w, Timings { harvest, fit: t1.elapsed() }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::with_circular_scale;
    use modrc_core::recurrent::{FromDefinition, SeededF32};
    use modrc_core::ReservoirDef;

    #[test]
    fn fit_recovers_a_readout_that_generated_the_targets() {
        let def = with_circular_scale(ReservoirDef { neurons: 30, inputs: 2, ..ReservoirDef::paper_scm(1) });
        let mut r =
            Reservoir::<2, 30, SeededF32<30>>::with_weights(&def, SeededF32::from_definition(&def).unwrap()).unwrap();
        let inputs: Vec<[f32; 2]> = (0..700).map(|k| [(k as f32 * 0.1).sin(), (k as f32 * 0.07).cos()]).collect();
        // Targets: a fixed readout of [u; x; 1] (no y_prev), computed on a replay.
        let mut replay = r.clone();
        let truth: Vec<f64> = (0..33).map(|i| ((i * 7 % 11) as f64 - 5.0) * 0.05).collect();
        let targets: Vec<[f32; 1]> = inputs
            .iter()
            .map(|u| {
                replay.update(u);
                let feats = u.iter().chain(replay.state());
                let s: f64 = feats.zip(&truth).map(|(&f, &w)| f64::from(f) * w).sum::<f64>() + truth[32];
                [s as f32]
            })
            .collect();
        let (w, _) = train(&mut r, &inputs, &targets, 1e-9).unwrap();
        assert_eq!(w.shape(), (34, 1));
        let max_err = (0..32).map(|i| (w[(i, 0)] - truth[i]).abs()).fold(0.0, f64::max);
        assert!(max_err < 1e-2, "max weight error {max_err}");
        assert!((w[(33, 0)] - truth[32]).abs() < 1e-2);
        assert_eq!(harvest(&mut r, &inputs[..3], &targets[..2]).err(), Some(FitError::LengthMismatch));
    }

    #[test]
    fn panel_gram_equals_the_full_gram_and_is_symmetric() {
        let def = with_circular_scale(ReservoirDef { neurons: 37, inputs: 3, ..ReservoirDef::paper_scm(2) });
        let r =
            Reservoir::<3, 37, SeededF32<37>>::with_weights(&def, SeededF32::from_definition(&def).unwrap()).unwrap();
        // 300 samples: a full block of 256 and a partial one.
        let inputs: Vec<[f32; 3]> =
            (0..300).map(|k| core::array::from_fn(|j| ((k * 3 + j) as f32 * 0.13).sin())).collect();
        let targets: Vec<[f32; 2]> = (0..300).map(|k| [(k as f32 * 0.05).cos(), 0.1]).collect();
        let normal = harvest(&mut r.clone(), &inputs, &targets).unwrap();
        let mut replay = r;
        let mut full = DMatrix::<f64>::zeros(43, 43);
        let mut previous = [0.0f32; 2];
        for (u, y) in inputs.iter().zip(&targets) {
            replay.update(u);
            let f: Vec<f64> =
                u.iter().chain(replay.state()).chain(&previous).chain(&[1.0f32]).map(|&v| f64::from(v)).collect();
            for (i, &a) in f.iter().enumerate() {
                for (j, &b) in f.iter().enumerate() {
                    full[(i, j)] += a * b;
                }
            }
            previous = *y;
        }
        let worst = (&normal.mtm - &full).abs().max();
        assert!(worst < 1e-9 * full.abs().max(), "worst difference {worst}");
        assert_eq!(normal.mtm, normal.mtm.transpose());
    }
}
