//! Shape-erased kernels: the arithmetic of eq. (2) and (3) on slices.
//!
//! Every statically sized type of the crate calls these functions, and so does host code that
//! chooses sizes at run time; identical inputs therefore give identical bits wherever they run.
//! The summation orders are part of the contract:
//!
//! * recurrent product, f32: for each row `i`, `acc = +0; acc += W_ij·x_j` for `j = 0, 1, …`
//!   (zero weights may be skipped: adding `±0` to an accumulator that started at `+0` never changes
//!   it), then `rec_i = scale · acc`;
//! * recurrent product, Q15: `x_j` is quantised to `q_j = round(32767·x_j)`, `acc = Σ W_ij·q_j`
//!   exactly in `i64` (so any order), then `rec_i = (acc as f32) · (scale / 32768 / 32767)`;
//! * pre-activation: `pre_i = (rec_i + Σ_j (c_ij·v)·u_j) + b_i`, the input sum from `+0` in `j` order;
//! * leaky update (eq. 3): `x_i = clamp((1−λ)·x_i + λ·tanh(pre_i), −1, 1)`;
//! * readout (eq. 2): `y_o = w_b + Σ w_u·u + Σ w_x·x + Σ w_y·y_prev`, in that order.
//!
//! Slices of mismatched length are never indexed out of bounds: the kernels iterate with `zip`,
//! so the shortest slice wins. The typed API makes lengths agree at compile time; host callers
//! check them once at construction.

use crate::activation::tanh;
use crate::definition::ReservoirDef;
use crate::rng::RowLcg;

/// `32768 · 32767`: the unit of a Q15 weight times a Q15 state.
pub const Q15_PRODUCT_UNIT: f32 = 32_768.0 * 32_767.0;

/// Quantises a state in `[−1, 1]` to Q15 (`round(32767·x)`, saturating; NaN maps to 0).
#[inline]
pub fn quantise_q15(x: f32) -> i16 {
    libm::roundf(x * 32_767.0) as i16
}

/// Dense f32 product; `columns` is column-major (`columns[j·n + i] = W_ij`, `n = out.len()`).
pub fn dense_f32_product(columns: &[f32], scale: f32, x: &[f32], out: &mut [f32]) {
    out.fill(0.0);
    let n = out.len();
    if n == 0 {
        return;
    }
    for (column, &xj) in columns.chunks_exact(n).zip(x) {
        for (acc, &w) in out.iter_mut().zip(column) {
            *acc += w * xj;
        }
    }
    for acc in out.iter_mut() {
        *acc *= scale;
    }
}

/// Sparse f32 product with fixed in-degree `k`: row `i` holds `(indices, weights)[i·k .. i·k + k]`,
/// kept connections in increasing column order, padded with zero weights.
pub fn sparse_f32_product(indices: &[u16], weights: &[f32], k: usize, scale: f32, x: &[f32], out: &mut [f32]) {
    if k == 0 {
        out.fill(0.0);
        return;
    }
    for ((acc, row_idx), row_w) in out.iter_mut().zip(indices.chunks_exact(k)).zip(weights.chunks_exact(k)) {
        let mut sum = 0.0f32;
        for (&j, &w) in row_idx.iter().zip(row_w) {
            sum += w * x.get(usize::from(j)).copied().unwrap_or(0.0);
        }
        *acc = sum * scale;
    }
}

/// Seeded f32 product: every weight regenerated from the definition, nothing stored.
pub fn seeded_f32_product(def: &ReservoirDef, x: &[f32], out: &mut [f32]) {
    for (i, acc) in out.iter_mut().enumerate() {
        let mut sum = 0.0f32;
        for (j, &xj) in x.iter().enumerate() {
            let w = def.recurrent_raw(i as u32, j as u32);
            if w != 0.0 {
                sum += w * xj;
            }
        }
        *acc = sum * def.scale;
    }
}

/// Quantises every state to Q15 into `q` (the shorter length wins).
pub fn quantise_states(x: &[f32], q: &mut [i16]) {
    for (q, &x) in q.iter_mut().zip(x) {
        *q = quantise_q15(x);
    }
}

#[inline]
fn q15_to_pre(acc: i64, scale: f32) -> f32 {
    acc as f32 * (scale / Q15_PRODUCT_UNIT)
}

/// Dense Q15 product; `rows` is row-major (`rows[i·n + j] = W_ij`, `n = q.len()`).
pub fn dense_q15_product(rows: &[i16], scale: f32, q: &[i16], out: &mut [f32]) {
    let n = q.len();
    if n == 0 {
        out.fill(0.0);
        return;
    }
    for (acc, row) in out.iter_mut().zip(rows.chunks_exact(n)) {
        *acc = q15_to_pre(dot_q15(row, q), scale);
    }
}

/// Exact `Σ a_j·b_j` of two Q15 vectors, in pairs (each pair fits `i32`: `|q_j| ≤ 32767`).
#[inline]
pub fn dot_q15(a: &[i16], b: &[i16]) -> i64 {
    let mut sum = 0i64;
    let mut pairs_a = a.chunks_exact(2);
    let mut pairs_b = b.chunks_exact(2);
    for (pa, pb) in (&mut pairs_a).zip(&mut pairs_b) {
        let p = i32::from(pa[0]) * i32::from(pb[0]) + i32::from(pa[1]) * i32::from(pb[1]);
        sum += i64::from(p);
    }
    for (&ra, &rb) in pairs_a.remainder().iter().zip(pairs_b.remainder()) {
        sum += i64::from(i32::from(ra) * i32::from(rb));
    }
    sum
}

/// One row of the seeded Q15 product: the row's LCG stream against the quantised states.
#[inline]
pub fn seeded_q15_row(seed: u64, row: u32, q: &[i16]) -> i64 {
    let mut lcg = RowLcg::for_row(seed, row);
    let mut sum = 0i64;
    let mut pairs = q.chunks_exact(2);
    for pair in &mut pairs {
        let w = lcg.next_pair();
        let p =
            i32::from(w as u16 as i16) * i32::from(pair[0]) + i32::from((w >> 16) as u16 as i16) * i32::from(pair[1]);
        sum += i64::from(p);
    }
    if let [last] = pairs.remainder() {
        let w = lcg.next_pair();
        sum += i64::from(i32::from(w as u16 as i16) * i32::from(*last));
    }
    sum
}

/// Seeded Q15 product: nothing stored; the microcontroller's default form.
pub fn seeded_q15_product(def: &ReservoirDef, q: &[i16], out: &mut [f32]) {
    for (i, acc) in out.iter_mut().enumerate() {
        *acc = q15_to_pre(seeded_q15_row(def.seed, i as u32, q), def.scale);
    }
}

/// Adds the input and bias terms to the recurrent term in place: `pre_i = (rec_i + Σ_j c_ij·v·u_j) + b_i`.
/// `codes` is row-major (`codes[i·m + j] = c_ij`, `m = u.len()`).
pub fn add_input_and_bias(codes: &[i8], magnitude: f32, bias: &[f32], u: &[f32], pre: &mut [f32]) {
    let m = u.len();
    if m == 0 {
        for (p, &b) in pre.iter_mut().zip(bias) {
            *p += b;
        }
        return;
    }
    for ((p, row), &b) in pre.iter_mut().zip(codes.chunks_exact(m)).zip(bias) {
        let mut sum = 0.0f32;
        for (&c, &uj) in row.iter().zip(u) {
            sum += (f32::from(c) * magnitude) * uj;
        }
        *p = (*p + sum) + b;
    }
}

/// The leaky-integrator update of eq. (3), clamped to `[−1, 1]`.
pub fn leaky_update(leak_rate: f32, pre: &[f32], x: &mut [f32]) {
    let keep = 1.0 - leak_rate;
    for (x, &p) in x.iter_mut().zip(pre) {
        *x = (keep * *x + leak_rate * tanh(p)).clamp(-1.0, 1.0);
    }
}

/// `Σ a_j·b_j` from `init`, in order.
#[inline]
pub fn dot_f32(init: f32, a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).fold(init, |acc, (&a, &b)| acc + a * b)
}

/// Row `o` of a row-major block with rows of `len` (empty if out of range).
#[inline]
fn block_row(w: &[f32], len: usize, o: usize) -> &[f32] {
    w.get(o * len..(o + 1) * len).unwrap_or(&[])
}

/// The readout of eq. (2) on `[u; x; y_prev; 1]`; each weight block is row-major per output.
#[allow(clippy::too_many_arguments)]
pub fn readout(
    w_u: &[f32],
    w_x: &[f32],
    w_y: &[f32],
    w_b: &[f32],
    u: &[f32],
    x: &[f32],
    y_prev: &[f32],
    y: &mut [f32],
) {
    for (o, out) in y.iter_mut().enumerate() {
        let mut acc = w_b.get(o).copied().unwrap_or(0.0);
        acc = dot_f32(acc, block_row(w_u, u.len(), o), u);
        acc = dot_f32(acc, block_row(w_x, x.len(), o), x);
        acc = dot_f32(acc, block_row(w_y, y_prev.len(), o), y_prev);
        *out = acc;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_product_by_hand() {
        // W = [[1, 2], [3, 4]] column-major, x = [0.5, -1], scale 2 → [2·(0.5−2), 2·(1.5−4)].
        let cols = [1.0, 3.0, 2.0, 4.0];
        let mut out = [9.0; 2];
        dense_f32_product(&cols, 2.0, &[0.5, -1.0], &mut out);
        assert_eq!(out, [-3.0, -5.0]);
    }

    #[test]
    fn sparse_product_by_hand() {
        // Row 0: W_01 = 2; row 1: W_10 = 3, W_11 = 4; in-degree 2, row 0 padded.
        let idx = [1u16, 0, 0, 1];
        let w = [2.0, 0.0, 3.0, 4.0];
        let mut out = [0.0; 2];
        sparse_f32_product(&idx, &w, 2, 1.0, &[0.5, -1.0], &mut out);
        assert_eq!(out, [-2.0, -2.5]);
    }

    #[test]
    fn q15_dot_is_exact() {
        let a = [32767i16, -32768, 100];
        let b = [32767i16, 32767, -3];
        assert_eq!(dot_q15(&a, &b), 32767 * 32767 - 32768 * 32767 - 300);
        assert_eq!(quantise_q15(1.0), 32767);
        assert_eq!(quantise_q15(-1.0), -32767);
        assert_eq!(quantise_q15(0.5), 16384);
        assert_eq!(quantise_q15(f32::NAN), 0);
    }

    #[test]
    fn input_bias_and_leaky_update_by_hand() {
        // pre = rec + (1·0.1·2 + (−1)·0.1·4) + 0.05 = 0.3 − 0.2 + 0.05.
        let mut pre = [0.3f32];
        add_input_and_bias(&[1, -1], 0.1, &[0.05], &[2.0, 4.0], &mut pre);
        let (plus, minus) = (1.0f32 * 0.1, -0.1f32);
        let expected = (0.3f32 + (plus * 2.0 + minus * 4.0)) + 0.05;
        assert_eq!(pre[0], expected);
        let mut x = [0.5f32];
        leaky_update(0.5, &[0.0], &mut x);
        assert_eq!(x[0], 0.25);
        let mut x = [1.0f32];
        leaky_update(0.9, &[100.0], &mut x);
        assert!(x[0] <= 1.0);
    }

    #[test]
    fn readout_by_hand() {
        // one output: 0.5 + (1·2) + (3·4 + 5·6) + (7·8)
        let mut y = [0.0];
        readout(&[1.0], &[3.0, 5.0], &[7.0], &[0.5], &[2.0], &[4.0, 6.0], &[8.0], &mut y);
        assert_eq!(y[0], 0.5 + 2.0 + 12.0 + 30.0 + 56.0);
    }
}
