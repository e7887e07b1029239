//! A trained module as a NumPy `.npz` archive (`modrc export`), for numpy and ReservoirPy.
//!
//! Arrays (f32 unless noted; `N` neurons, `I` inputs, `O` outputs):
//!
//! | name | shape | meaning |
//! |---|---|---|
//! | `W_raw` | N×N | raw recurrent weights, `W_raw[i, j]` = weight from neuron j to neuron i |
//! | `scale` | () | spectral-radius scale; the recurrent matrix is `W = scale · W_raw` |
//! | `W` | N×N | `scale · W_raw` (ρ(W) = `spectral_radius`) |
//! | `W_in` | N×I | input weights `c_ij · v` |
//! | `bias` | N | reservoir bias `W_b^r` |
//! | `W_out` | O×(I+N+O+1) | readout on `[u; x; y_prev; 1]`, = `[w_u | w_x | w_y | w_b]` |
//! | `w_u`, `w_x`, `w_y`, `w_b` | O×I, O×N, O×O, O | the readout's blocks |
//! | `leak_rate`, `spectral_radius`, `clip` | () | λ of eq. (3), target radius, `|z|` bound |
//! | `mean`, `deviation` | I | normalisation statistics of eq. (5) |
//! | `scheme` | () u8 | 0 = normal-f32, 1 = uniform-q15 |
//! | `module` | () u8 | 0 = OA, 1 = GS, 2 = S&CM |
//! | `nrmse` | 3 f32 | train, validation (teacher-forced), free-run |
//! | `conventions` | u8 | UTF-8 text of the equations below: `bytes(z["conventions"]).decode()` |
//! | `options` | u8 | UTF-8 text of the training options |
//!
//! One step, from `x = 0`, `y_prev = 0` (see [`CONVENTIONS`]):
//! `u = clip((raw − mean) / deviation, ±clip)`; `x ← (1 − λ)·x + λ·tanh(W x + W_in u + bias)`,
//! each state clamped to `[−1, 1]`; `y = W_out · [u; x; y_prev; 1]`; `y_prev ← y`; wheel speeds
//! are `300 · y`. In the uniform-q15 scheme the recurrent product uses states quantised to
//! `round(32767 x) / 32767` (weights are exact in `W_raw`), so float recomputation differs from
//! the integer arithmetic by that quantisation.

use std::io::Cursor;
use std::path::Path;

use ndarray::{arr0, Array1, Array2};
use ndarray_npy::NpzWriter;

use crate::atomic::write_bytes;
use crate::dyn_esn::DynEsn;
use crate::error::ToolError;

/// The equations the exported arrays follow, stored as `conventions` in the archive.
pub const CONVENTIONS: &str = "\
modrc ESN, one step k (x[0] = 0, y[0] = 0):
  u[k]   = clip((raw[k] - mean) / deviation, -clip, clip)            (eq. 5)
  x[k+1] = clamp((1 - leak_rate) * x[k] + leak_rate * tanh(W @ x[k] + W_in @ u[k] + bias), -1, 1)   (eq. 3)
  y[k+1] = W_out @ concat(u[k], x[k+1], y[k], [1])                   (eq. 2, features of eq. 4)
  W = scale * W_raw;  W_raw[i, j] is the weight from neuron j to neuron i
  W_out = [w_u | w_x | w_y | w_b]; outputs are wheel speeds / 300 (left, right)
  uniform-q15 scheme: W @ x uses x quantised to round(32767 x) / 32767
";

fn module_code(esn: &DynEsn) -> u8 {
    esn.kind() as u8
}

/// Writes `esn` to `path` as an `.npz` archive, atomically.
pub fn export_npz(esn: &DynEsn, path: &Path) -> Result<(), ToolError> {
    let npz_err = |e: &dyn std::fmt::Display| ToolError::Npz { path: path.to_owned(), message: e.to_string() };
    let d = esn.definition();
    let (n, m, o) = (d.neurons as usize, d.inputs as usize, esn.outputs());
    let weights = esn.reservoir().weights();
    let w_raw = Array2::from_shape_fn((n, n), |(i, j)| weights.value(n, i, j));
    let w = w_raw.mapv(|v| d.scale * v);
    let w_in = Array2::from_shape_fn((n, m), |(i, j)| f32::from(d.input_code(i as u32, j as u32)) * d.input_magnitude);
    let r = esn.readout();
    let block = |v: &[f32], cols: usize| Array2::from_shape_fn((o, cols), |(a, b)| v[a * cols + b]);
    let w_out = Array2::from_shape_fn((o, m + n + o + 1), |(a, b)| {
        if b < m {
            r.w_u[a * m + b]
        } else if b < m + n {
            r.w_x[a * n + b - m]
        } else if b < m + n + o {
            r.w_y[a * o + b - m - n]
        } else {
            r.w_b[a]
        }
    });
    let t = esn.training();
    let mut npz = NpzWriter::new(Cursor::new(Vec::new()));
    let f2 = [
        ("W_raw", w_raw),
        ("W", w),
        ("W_in", w_in),
        ("W_out", w_out),
        ("w_u", block(&r.w_u, m)),
        ("w_x", block(&r.w_x, n)),
        ("w_y", block(&r.w_y, o)),
    ];
    for (name, a) in &f2 {
        npz.add_array(*name, a).map_err(|e| npz_err(&e))?;
    }
    let f1 = [
        ("bias", Array1::from(esn.reservoir().bias().to_vec())),
        ("w_b", Array1::from(r.w_b.clone())),
        ("mean", Array1::from(esn.normaliser().mean.clone())),
        ("deviation", Array1::from(esn.normaliser().deviation.clone())),
        ("nrmse", Array1::from(vec![t.nrmse_train, t.nrmse_validation, t.nrmse_free_run])),
    ];
    for (name, a) in &f1 {
        npz.add_array(*name, a).map_err(|e| npz_err(&e))?;
    }
    let f0 = [
        ("scale", d.scale),
        ("leak_rate", d.leak_rate),
        ("spectral_radius", d.spectral_radius),
        ("clip", esn.normaliser().clip),
    ];
    for (name, v) in f0 {
        npz.add_array(name, &arr0(v)).map_err(|e| npz_err(&e))?;
    }
    npz.add_array("scheme", &arr0(d.scheme as u8)).map_err(|e| npz_err(&e))?;
    npz.add_array("module", &arr0(module_code(esn))).map_err(|e| npz_err(&e))?;
    npz.add_array("conventions", &Array1::from(CONVENTIONS.as_bytes().to_vec())).map_err(|e| npz_err(&e))?;
    npz.add_array("options", &Array1::from(t.options.as_bytes().to_vec())).map_err(|e| npz_err(&e))?;
    let bytes = npz.finish().map_err(|e| npz_err(&e))?.into_inner();
    write_bytes(path, &bytes)
}
