//! Shape-erased kernels: the arithmetic of eq. (2) and (3) on slices.
//!
//! Every statically sized type of the crate calls these functions, and so does host code that
//! chooses sizes at run time; identical inputs therefore give identical bits wherever they run.
//! The summation orders are part of the contract:
//!
//! * recurrent product, f32: for each row `i`, `acc = +0; acc += W_ij·x_j` for `j = 0, 1, …`
//!   (zero weights may be skipped: adding `±0` to an accumulator that started at `+0` never changes
//!   it), then `rec_i = scale · acc`; separate multiply and add, never a fused multiply-add;
//!   the dense form stores its weights in row panels ([`panels`]) so this order vectorises;
//! * recurrent product, Q15: `x_j` is quantised to `q_j = round(32767·x_j)`, `acc = Σ W_ij·q_j`
//!   exactly in `i64` (so any order), then `rec_i = (acc as f32) · (scale / 32768 / 32767)`;
//! * pre-activation: `pre_i = (rec_i + Σ_j (c_ij·v)·u_j) + b_i`, the input sum from `+0` in `j` order;
//! * leaky update (eq. 3): `x_i = clamp((1−λ)·x_i + λ·t_i, −1, 1)`, `t_i = tanh(pre_i)` (0 if NaN);
//! * readout (eq. 2): `y_o = w_b + Σ w_u·u + Σ w_x·x + Σ w_y·y_prev`, in that order, then an
//!   overflowed sum held finite ([`finite_output`]).
//!
//! Slices of mismatched length are never indexed out of bounds: the kernels iterate with `zip`,
//! so the shortest slice wins. The typed API makes lengths agree at compile time; host callers
//! check them once at construction.
//!
//! The host's reservoir loops (the dense products, the input term, the leaky update) are
//! `inline(always)` off 32-bit ARM, so that host code compiled for wider vectors than the
//! baseline target (`modrc_tools::dispatch`) gets them whole; the firmware's code is left as the
//! compiler chooses it.

use crate::activation::tanh;
use crate::definition::ReservoirDef;
use crate::rng::RowLcg;

/// `32768 · 32767`: the unit of a Q15 weight times a Q15 state.
pub const Q15_PRODUCT_UNIT: f32 = 32_768.0 * 32_767.0;

/// Quantises a state in `[−1, 1]` to Q15 (`round(32767·x)`, halves away from zero, saturating;
/// NaN maps to 0). States in `[−1, 1]` give `[−32767, 32767]`, never `i16::MIN`.
///
/// The same bits as `libm::roundf(x · 32767) as i16` for every `f32` (an exhaustive test checks all
/// 2³² inputs), without the call: clamping to the `i16` range first makes the truncation `t` and
/// the fraction `v − t` exact, and the fraction decides the rounding. It vectorises.
#[inline]
pub fn quantise_q15(x: f32) -> i16 {
    // NaN passes `clamp` unchanged and converts to 0 (`as` saturates, NaN → 0).
    let v = (x * 32_767.0).clamp(-32_768.0, 32_767.0);
    let t = v as i32;
    let fraction = v - t as f32;
    (t + i32::from(fraction >= 0.5) - i32::from(fraction <= -0.5)) as i16
}

/// Rows per full panel of the dense f32 layout (a power of two).
pub const PANEL_ROWS: usize = 32;

/// The panels of the dense f32 layout of an `n × n` matrix, in storage order, as
/// `(first row, height)`.
///
/// Rows are cut into `n / PANEL_ROWS` full panels of [`PANEL_ROWS`] rows; the remaining
/// `n % PANEL_ROWS` rows are cut into panels of decreasing powers of two (e.g. 300 = 9·32 + 8 + 4),
/// so every panel has a height known at compile time. Panel `p` with first row `s` and height `h`
/// occupies `s·n .. (s + h)·n` of the storage, column by column: `W_(s+r)j` is at `s·n + j·h + r`.
pub fn panels(n: usize) -> impl Iterator<Item = (usize, usize)> {
    let full = n / PANEL_ROWS;
    let remainder = n % PANEL_ROWS;
    let tail = (0..PANEL_ROWS.trailing_zeros()).rev().map(|b| 1usize << b).filter(move |h| remainder & h != 0);
    core::iter::repeat_n(PANEL_ROWS, full).chain(tail).scan(0usize, |start, height| {
        let first = *start;
        *start += height;
        Some((first, height))
    })
}

/// Where `W_ij` of an `n × n` matrix lives in the dense f32 panel layout (see [`panels`]);
/// `None` if `row` or `column` is out of range.
pub fn panel_index(n: usize, row: usize, column: usize) -> Option<usize> {
    if row >= n || column >= n {
        return None;
    }
    let (first, height) = panels(n).find(|&(first, height)| row < first + height)?;
    Some(first * n + column * height + (row - first))
}

/// Dense f32 product in the panel layout of [`panels`] (`weights.len() = n²`, `n = out.len()`).
///
/// Each panel keeps its rows' accumulators in registers while it streams its weights once,
/// column by column, so every row is still summed in column order (bit-identical to the seeded
/// form) while the arithmetic runs across rows in SIMD lanes. Whatever the SIMD width the compiler
/// picks, every lane performs the same sequence of f32 operations, so the bits do not depend on
/// the target CPU. A `weights` slice shorter than `n²` leaves the uncovered rows at zero.
#[cfg_attr(not(target_arch = "arm"), inline(always))]
pub fn dense_f32_product(weights: &[f32], scale: f32, x: &[f32], out: &mut [f32]) {
    let n = out.len();
    let covered = panel_sums(weights, n, n, x, |first, sums| {
        for (o, a) in out.iter_mut().skip(first).zip(sums) {
            *o = a * scale;
        }
    });
    if let Some(rest) = out.get_mut(covered..) {
        rest.fill(0.0);
    }
}

/// The row sums of a `rows × columns` matrix in the panel layout of [`panels`] (over its rows;
/// panel `p` with first row `s` and height `h` at `s·columns .. (s + h)·columns`, column by
/// column) times `x`: calls `finish(s, sums)` with `sums[r] = Σ_j W_(s+r)j·x_j`, summed from `+0`
/// in column order, for each panel in turn. Returns the rows covered: all of them, or those
/// before the first panel a short `weights` does not hold.
#[inline(always)]
fn panel_sums(weights: &[f32], rows: usize, columns: usize, x: &[f32], mut finish: impl FnMut(usize, &[f32])) -> usize {
    let mut rest = weights;
    for (first, height) in panels(rows) {
        let Some((w, next)) = rest.split_at_checked(height * columns) else {
            return first;
        };
        match height {
            PANEL_ROWS => finish(first, &panel_f32::<PANEL_ROWS>(w, x)),
            16 => finish(first, &panel_f32::<16>(w, x)),
            8 => finish(first, &panel_f32::<8>(w, x)),
            4 => finish(first, &panel_f32::<4>(w, x)),
            2 => finish(first, &panel_f32::<2>(w, x)),
            _ => finish(first, &panel_f32::<1>(w, x)),
        }
        rest = next;
    }
    rows
}

/// One panel of `H` rows: `Σ_j W_rj·x_j` for each row, summed from `+0` in column order.
#[inline(always)]
fn panel_f32<const H: usize>(weights: &[f32], x: &[f32]) -> [f32; H] {
    let mut acc = [0.0f32; H];
    for (column, &xj) in weights.chunks_exact(H).zip(x) {
        for (a, &w) in acc.iter_mut().zip(column) {
            *a += w * xj;
        }
    }
    acc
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
#[cfg_attr(not(target_arch = "arm"), inline(always))]
pub fn quantise_states(x: &[f32], q: &mut [i16]) {
    for (q, &x) in q.iter_mut().zip(x) {
        *q = quantise_q15(x);
    }
}

/// A row's exact Q15 sum as its recurrent term `rec_i` (every Q15 form and the lockstep batch).
#[inline]
pub(crate) fn q15_to_pre(acc: i64, scale: f32) -> f32 {
    acc as f32 * (scale / Q15_PRODUCT_UNIT)
}

/// Dense Q15 product; `rows` is row-major (`rows[i·n + j] = W_ij`, `n = q.len()`).
///
/// Each row's exact sum is formed two products per 32-bit lane (the shape of x86's `pmaddwd`, see
/// `dot_q15_pairs`) unless `q` holds an `i16::MIN`, which no quantised state in `[−1, 1]` does
/// (see [`quantise_q15`]), or the target is 32-bit ARM; then it is [`dot_q15`]
/// (`pairs_pay_against`). Both are exact, so the bits agree.
#[cfg_attr(not(target_arch = "arm"), inline(always))]
pub fn dense_q15_product(rows: &[i16], scale: f32, q: &[i16], out: &mut [f32]) {
    let n = q.len();
    if n == 0 {
        out.fill(0.0);
        return;
    }
    // Two loops rather than `exact_dot_against`'s function pointer, so that a caller compiled for
    // wider vectors (`modrc_tools::dispatch`) inlines the dot product as well.
    if pairs_pay_against(q) {
        for (acc, row) in out.iter_mut().zip(rows.chunks_exact(n)) {
            *acc = q15_to_pre(dot_q15_pairs(row, q), scale);
        }
    } else {
        for (acc, row) in out.iter_mut().zip(rows.chunks_exact(n)) {
            *acc = q15_to_pre(dot_q15(row, q), scale);
        }
    }
}

/// The fastest exact dot product against `q` on this target: [`dot_q15_pairs`] where the pair
/// shape vectorises and is exact for `q`, else [`dot_q15`]. On 32-bit ARM (no SIMD lanes; the
/// Cortex-M4 has single-cycle `SMLAL`) the pair form costs about twice the instructions, so it is
/// never used there. Both are exact, so the choice never changes a bit.
#[inline]
pub(crate) fn exact_dot_against(q: &[i16]) -> fn(&[i16], &[i16]) -> i64 {
    if pairs_pay_against(q) {
        dot_q15_pairs
    } else {
        dot_q15
    }
}

/// Whether [`dot_q15_pairs`] is the one to use against `q`: it is exact there, and this is not
/// 32-bit ARM (see [`exact_dot_against`]).
#[inline]
fn pairs_pay_against(q: &[i16]) -> bool {
    !cfg!(target_arch = "arm") && pairs_are_exact(q)
}

/// Whether [`dot_q15_pairs`] is exact against `q` whatever the other vector: `q` has no `i16::MIN`.
///
/// A pair sum `a·q + a'·q'` lies in `(−2³¹, 2³¹)` unless `q = q' = a = a' = −32768`.
#[inline]
pub(crate) fn pairs_are_exact(q: &[i16]) -> bool {
    // An OR over every element (not `contains`): the scan vectorises without early exits.
    !q.iter().fold(false, |found, &v| found | (v == i16::MIN))
}

/// Pair lanes of [`dot_q15_pairs`] (`2 · Q15_PAIR_LANES` products per iteration).
const Q15_PAIR_LANES: usize = 16;

/// Elements per step of the pair kernel of [`dense_q15_product`] (`2 · Q15_PAIR_LANES`): rows
/// and states padded with zeros to a multiple of it are summed without a scalar tail.
pub const Q15_PAIR_CHUNK: usize = 2 * Q15_PAIR_LANES;

/// Pairs per block of [`dot_q15_pairs`] (all lanes together); keeps both sums exact (see there).
const Q15_PAIR_BLOCK: usize = 1 << 16;

/// The exact `Σ a_j·b_j` of [`dot_q15`] in 32-bit lanes, two products per lane and step, provided
/// no pair sum overflows `i32` — true whenever `a` or `b` has no `i16::MIN` ([`pairs_are_exact`]);
/// otherwise the result may be wrong (never a panic), so callers check first.
///
/// Each step forms pair sums `p = a_2k·b_2k + a_2k+1·b_2k+1` (`|p| ≤ 2³¹ − 2¹⁶`; on x86 one
/// `pmaddwd` per 8 products) and adds them to two `i32` sums: `wrapped`, the sum modulo 2³², and
/// `high`, the sum of `p >> 16` (`|p >> 16| ≤ 2¹⁵ − 1`, so over a block of at most
/// [`Q15_PAIR_BLOCK`] = 2¹⁶ pairs it stays below 2³¹: no overflow). With `E = 2¹⁶·high`, the
/// block's true sum `T` satisfies `0 ≤ T − E = Σ (p mod 2¹⁶) ≤ 2¹⁶·(2¹⁶ − 1) < 2³²`, so
/// `T = E + ((wrapped − E) mod 2³²)` exactly. Lanes are summed in `i32` before that step (both
/// bounds hold for the whole block). Tests compare it with [`dot_q15`] on random and extreme rows.
#[cfg_attr(not(target_arch = "arm"), inline(always))]
pub(crate) fn dot_q15_pairs(a: &[i16], b: &[i16]) -> i64 {
    // The shortest slice wins, as in every kernel: the blocks below pair each slice's own tail.
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    if n <= 2 * Q15_PAIR_BLOCK {
        return dot_q15_pair_block(a, b);
    }
    a.chunks(2 * Q15_PAIR_BLOCK).zip(b.chunks(2 * Q15_PAIR_BLOCK)).map(|(a, b)| dot_q15_pair_block(a, b)).sum()
}

/// One block of [`dot_q15_pairs`]: at most [`Q15_PAIR_BLOCK`] pairs (more would be wrong).
#[inline(always)]
fn dot_q15_pair_block(a: &[i16], b: &[i16]) -> i64 {
    let mut wrapped = [0i32; Q15_PAIR_LANES];
    let mut high = [0i32; Q15_PAIR_LANES];
    let (chunks_a, chunks_b) = (a.chunks_exact(Q15_PAIR_CHUNK), b.chunks_exact(Q15_PAIR_CHUNK));
    let (rest_a, rest_b) = (chunks_a.remainder(), chunks_b.remainder());
    for (ca, cb) in chunks_a.zip(chunks_b) {
        // Indexing (not `chunks_exact(2)`) is the shape LLVM turns into `pmaddwd`.
        for k in 0..Q15_PAIR_LANES {
            let p = (i32::from(ca[2 * k]) * i32::from(cb[2 * k]))
                .wrapping_add(i32::from(ca[2 * k + 1]) * i32::from(cb[2 * k + 1]));
            wrapped[k] = wrapped[k].wrapping_add(p);
            high[k] = high[k].wrapping_add(p >> 16);
        }
    }
    let mut w = wrapped.iter().fold(0i32, |s, &v| s.wrapping_add(v));
    let mut h = high.iter().fold(0i32, |s, &v| s.wrapping_add(v));
    let (pairs_a, pairs_b) = (rest_a.chunks_exact(2), rest_b.chunks_exact(2));
    let (last_a, last_b) = (pairs_a.remainder(), pairs_b.remainder());
    for (pa, pb) in pairs_a.zip(pairs_b) {
        let p = (i32::from(pa[0]) * i32::from(pb[0])).wrapping_add(i32::from(pa[1]) * i32::from(pb[1]));
        w = w.wrapping_add(p);
        h = h.wrapping_add(p >> 16);
    }
    let estimate = i64::from(h) << 16;
    let mut sum = estimate + i64::from((w as u32).wrapping_sub(estimate as u32));
    for (&x, &y) in last_a.iter().zip(last_b) {
        sum += i64::from(i32::from(x) * i32::from(y));
    }
    sum
}

/// Exact `Σ a_j·b_j` of two Q15 vectors (the shorter length wins).
///
/// Every product fits `i32` (`|a_j·b_j| ≤ 2^30`) and is added to an `i64` on its own, so the sum is
/// exact for all inputs and the order does not matter.
#[inline]
pub fn dot_q15(a: &[i16], b: &[i16]) -> i64 {
    a.iter().zip(b).fold(0i64, |sum, (&x, &y)| sum + i64::from(i32::from(x) * i32::from(y)))
}

/// One row of the seeded Q15 product: the row's LCG stream against the quantised states.
///
/// Pair `m` of the stream holds the weights of columns `2m` (low half) and `2m + 1` (high half);
/// the result is the exact `Σ_j W_ij·q_j` in `i64`. With the `arm-dsp` feature on ARM (Cortex-M4/M7)
/// a word-aligned `q` takes an inline-assembly loop built on `SMLALD`, two products per
/// instruction (≈ 2 instructions per weight); everywhere else, and for a misaligned `q`, it is
/// [`seeded_q15_row_portable`]. Integer arithmetic makes the two bit-identical; the firmware's
/// QEMU run checks it. Never inlined: inside a large caller LLVM re-materialises the LCG constants
/// every pair; one call per row costs nothing.
#[inline(never)]
pub fn seeded_q15_row(seed: u64, row: u32, q: &[i16]) -> i64 {
    #[cfg(all(target_arch = "arm", feature = "arm-dsp"))]
    if let Some(sum) = dsp::seeded_q15_row(seed, row, q) {
        return sum;
    }
    seeded_q15_row_portable(seed, row, q)
}

/// The reference of [`seeded_q15_row`] in plain Rust: each product is widened to `i64` on its own,
/// so the sum is exact for all inputs (on a Cortex-M4 LLVM makes it `MLA` + `EOR` for the LCG step
/// and two loads and two `SMLALTB` per pair, ≈ 3.6 instructions per weight).
pub fn seeded_q15_row_portable(seed: u64, row: u32, q: &[i16]) -> i64 {
    let mut lcg = RowLcg::for_row(seed, row);
    let mut sum = 0i64;
    let mut pairs = q.chunks_exact(2);
    for pair in &mut pairs {
        let w = lcg.next_pair();
        sum += i64::from(i32::from(w as u16 as i16) * i32::from(pair[0]));
        sum += i64::from(i32::from((w >> 16) as u16 as i16) * i32::from(pair[1]));
    }
    if let [last] = pairs.remainder() {
        let w = lcg.next_pair();
        sum += i64::from(i32::from(w as u16 as i16) * i32::from(*last));
    }
    sum
}

/// The Cortex-M4 DSP path of [`seeded_q15_row`].
#[cfg(all(target_arch = "arm", feature = "arm-dsp"))]
mod dsp {
    use crate::rng::RowLcg;

    /// `MULTIPLIER⁻¹ mod 2³²` (Newton's iteration doubles the correct low bits each step).
    const INVERSE_MULTIPLIER: u32 = {
        let a = RowLcg::MULTIPLIER;
        let mut inv = a; // correct to 3 bits for odd a
        let mut k = 0;
        while k < 5 {
            inv = inv.wrapping_mul(2u32.wrapping_sub(a.wrapping_mul(inv)));
            k += 1;
        }
        inv
    };
    const _: () = assert!(RowLcg::MULTIPLIER.wrapping_mul(INVERSE_MULTIPLIER) == 1);

    /// One LCG step on a bare state: the same arithmetic as [`RowLcg::next_pair`].
    #[inline(always)]
    fn step(state: &mut u32) -> u32 {
        *state = state.wrapping_mul(RowLcg::MULTIPLIER).wrapping_add(RowLcg::INCREMENT);
        *state ^ (*state >> 16)
    }

    /// The row's sum, or `None` if `q` is not word-aligned (the caller then runs the portable code).
    #[allow(unsafe_code)]
    pub(super) fn seeded_q15_row(seed: u64, row: u32, q: &[i16]) -> Option<i64> {
        if q.as_ptr() as usize % 4 != 0 {
            return None;
        }
        // `RowLcg` keeps its state private; recover it from the first output. `next_pair` returns
        // `x = s ^ (s >> 16)` of the stepped state `s`, and `x ^ (x >> 16) = s`; one inverse LCG
        // step then gives the state before pair 0.
        let first = RowLcg::for_row(seed, row).next_pair();
        let stepped = first ^ (first >> 16);
        let mut state = stepped.wrapping_sub(RowLcg::INCREMENT).wrapping_mul(INVERSE_MULTIPLIER);

        let blocks = q.len() / 8; // 4 pairs of weights per iteration
        let (mut lo, mut hi) = (0u32, 0u32);
        if blocks > 0 {
            let mut ptr = q.as_ptr();
            let mut count = blocks;
            // SAFETY: the loop reads `blocks` × 16 bytes from `q.as_ptr()` upwards with `LDRD`,
            // and `blocks × 8 ≤ q.len()` elements of 2 bytes, so every load is inside `q`; the
            // pointer is word-aligned (checked above), as `LDRD` requires. The block writes no
            // memory and no stack (`readonly, nostack`); it clobbers the flags (`SUBS`), which is
            // allowed because `preserves_flags` is not claimed. Every register it changes is an
            // operand. `SMLALD`, `MLA` and `EOR` are the exact integer operations of the portable
            // path: `SMLALD` adds both 16×16 products to the 64-bit `hi:lo` without intermediate
            // rounding or overflow (|sum| < 2⁶³ for any row of ≤ 8192 Q15 products).
            unsafe {
                core::arch::asm!(
                    "2:",
                    "ldrd {x0}, {x1}, [{p}], #8",
                    "mla {s}, {s}, {a}, {c}",
                    "eor {w}, {s}, {s}, lsr #16",
                    "smlald {lo}, {hi}, {w}, {x0}",
                    "mla {s}, {s}, {a}, {c}",
                    "eor {w}, {s}, {s}, lsr #16",
                    "smlald {lo}, {hi}, {w}, {x1}",
                    "ldrd {x0}, {x1}, [{p}], #8",
                    "mla {s}, {s}, {a}, {c}",
                    "eor {w}, {s}, {s}, lsr #16",
                    "smlald {lo}, {hi}, {w}, {x0}",
                    "mla {s}, {s}, {a}, {c}",
                    "eor {w}, {s}, {s}, lsr #16",
                    "smlald {lo}, {hi}, {w}, {x1}",
                    "subs {n}, {n}, #1",
                    "bne 2b",
                    p = inout(reg) ptr,
                    n = inout(reg) count,
                    s = inout(reg) state,
                    lo = inout(reg) lo,
                    hi = inout(reg) hi,
                    a = in(reg) RowLcg::MULTIPLIER,
                    c = in(reg) RowLcg::INCREMENT,
                    w = out(reg) _,
                    x0 = out(reg) _,
                    x1 = out(reg) _,
                    options(readonly, nostack),
                );
            }
            let _ = (ptr, count);
        }
        let mut sum = ((u64::from(hi) << 32) | u64::from(lo)) as i64;
        let rest = q.get(blocks * 8..).unwrap_or(&[]);
        let mut pairs = rest.chunks_exact(2);
        for pair in &mut pairs {
            let w = step(&mut state);
            sum += i64::from(i32::from(w as u16 as i16) * i32::from(pair[0]));
            sum += i64::from(i32::from((w >> 16) as u16 as i16) * i32::from(pair[1]));
        }
        if let [last] = pairs.remainder() {
            let w = step(&mut state);
            sum += i64::from(i32::from(w as u16 as i16) * i32::from(*last));
        }
        Some(sum)
    }
}

/// Seeded Q15 product: nothing stored; the microcontroller's default form.
pub fn seeded_q15_product(def: &ReservoirDef, q: &[i16], out: &mut [f32]) {
    for (i, acc) in out.iter_mut().enumerate() {
        *acc = q15_to_pre(seeded_q15_row(def.seed, i as u32, q), def.scale);
    }
}

/// Rows of one block of [`add_input_and_bias`]: independent sums interleaved to hide the latency
/// of each row's chain of additions.
const INPUT_BLOCK_ROWS: usize = 8;

/// Adds the input and bias terms to the recurrent term in place: `pre_i = (rec_i + Σ_j c_ij·v·u_j) + b_i`.
/// `codes` is row-major (`codes[i·m + j] = c_ij`, `m = u.len()`).
///
/// Rows are taken eight at a time and their sums advanced together, column by
/// column; each row's sum still starts at `+0` and runs in `j` order, so the bits are those of one
/// row at a time (which is what 32-bit ARM runs).
pub fn add_input_and_bias(codes: &[i8], magnitude: f32, bias: &[f32], u: &[f32], pre: &mut [f32]) {
    let m = u.len();
    if m == 0 {
        for (p, &b) in pre.iter_mut().zip(bias) {
            *p += b;
        }
        return;
    }
    if cfg!(target_arch = "arm") {
        return input_and_bias_by_row(codes, magnitude, bias, u, pre);
    }
    let rows = (codes.len() / m).min(pre.len()).min(bias.len());
    let full = rows - rows % INPUT_BLOCK_ROWS;
    let (Some((codes_blocks, codes_rest)), Some((pre_blocks, pre_rest)), Some((bias_blocks, bias_rest))) =
        (codes.split_at_checked(full * m), pre.split_at_mut_checked(full), bias.split_at_checked(full))
    else {
        return; // unreachable: `full` is within every length
    };
    let blocks = codes_blocks.chunks_exact(INPUT_BLOCK_ROWS * m);
    for ((block, p), b) in
        blocks.zip(pre_blocks.chunks_exact_mut(INPUT_BLOCK_ROWS)).zip(bias_blocks.chunks_exact(INPUT_BLOCK_ROWS))
    {
        let rows: [&[i8]; INPUT_BLOCK_ROWS] = core::array::from_fn(|r| block.get(r * m..(r + 1) * m).unwrap_or(&[]));
        let mut sums = [0.0f32; INPUT_BLOCK_ROWS];
        for (j, &uj) in u.iter().enumerate() {
            for (sum, row) in sums.iter_mut().zip(&rows) {
                *sum += (f32::from(row.get(j).copied().unwrap_or(0)) * magnitude) * uj;
            }
        }
        for ((p, &b), sum) in p.iter_mut().zip(b).zip(sums) {
            *p = (*p + sum) + b;
        }
    }
    input_and_bias_by_row(codes_rest, magnitude, bias_rest, u, pre_rest);
}

/// [`add_input_and_bias`] with the input weights multiplied out, `W_ij = c_ij·v` in f32, and
/// stored in the panel layout of an `n × m` matrix ([`panels`] over its `n = pre.len()` rows,
/// panel `p` with first row `s` and height `h` at `s·m .. (s + h)·m`, column by column;
/// `m = u.len()`): the same bits, vectorised across rows. The host's dense form (four bytes a
/// weight against the codes' one); rows a short `weights` does not hold get neither term.
#[cfg_attr(not(target_arch = "arm"), inline(always))]
pub fn add_input_panels_and_bias(weights: &[f32], bias: &[f32], u: &[f32], pre: &mut [f32]) {
    panel_sums(weights, pre.len(), u.len(), u, |first, sums| {
        for ((p, &b), sum) in pre.iter_mut().skip(first).zip(bias.iter().skip(first)).zip(sums) {
            *p = (*p + sum) + b;
        }
    });
}

/// The input weights `c_ij·v` of `def` in the panel layout of [`add_input_panels_and_bias`].
pub fn input_weight_panels(def: &ReservoirDef) -> impl Iterator<Item = f32> + '_ {
    let m = def.inputs;
    panels(def.neurons as usize).flat_map(move |(first, height)| {
        (0..m).flat_map(move |j| {
            (first..first + height).map(move |i| f32::from(def.input_code(i as u32, j)) * def.input_magnitude)
        })
    })
}

/// [`add_input_and_bias`] one row at a time (`u` non-empty): the tail of the blocked version, and
/// the whole of it on 32-bit ARM, where an in-order core gains nothing from interleaving and the
/// blocks' extra bookkeeping costs the firmware instructions.
#[inline]
fn input_and_bias_by_row(codes: &[i8], magnitude: f32, bias: &[f32], u: &[f32], pre: &mut [f32]) {
    for ((p, row), &b) in pre.iter_mut().zip(codes.chunks_exact(u.len())).zip(bias) {
        let mut sum = 0.0f32;
        for (&c, &uj) in row.iter().zip(u) {
            sum += (f32::from(c) * magnitude) * uj;
        }
        *p = (*p + sum) + b;
    }
}

/// The leaky-integrator update of eq. (3), clamped to `[−1, 1]`.
///
/// A NaN pre-activation — possible only when a huge finite input makes the input term overflow
/// (`∞ − ∞`) — counts as `tanh = 0`, so the states stay finite and in `[−1, 1]` for any input.
#[cfg_attr(not(target_arch = "arm"), inline(always))]
pub fn leaky_update(leak_rate: f32, pre: &[f32], x: &mut [f32]) {
    let keep = 1.0 - leak_rate;
    for (x, &p) in x.iter_mut().zip(pre) {
        let t = tanh(p);
        let t = if t.is_nan() { 0.0 } else { t };
        *x = (keep * *x + leak_rate * t).clamp(-1.0, 1.0);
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

/// `(Σ a_j·b_j from init_a, Σ c_j·b_j from init_c)`, each in order: two independent chains
/// advanced together (the bits of two [`dot_f32`] calls, in about the time of one).
#[inline]
fn dot_f32_two(init: (f32, f32), a: &[f32], c: &[f32], b: &[f32]) -> (f32, f32) {
    let (mut sa, mut sc) = init;
    if a.len() == c.len() {
        for ((&a, &c), &b) in a.iter().zip(c).zip(b) {
            sa += a * b;
            sc += c * b;
        }
        (sa, sc)
    } else {
        (dot_f32(sa, a, b), dot_f32(sc, c, b))
    }
}

/// The weight blocks of eq. (2)'s readout, each row-major per output.
#[derive(Clone, Copy, Debug)]
pub struct ReadoutBlocks<'a> {
    /// `W_u`: outputs × inputs.
    pub inputs: &'a [f32],
    /// `W_x`: outputs × neurons.
    pub state: &'a [f32],
    /// `W_y`: outputs × outputs (the previous output fed back).
    pub feedback: &'a [f32],
    /// `W_b`: one bias per output.
    pub bias: &'a [f32],
}

/// An output sum as the readout stores it: ±∞ (an overflow) held at ±`f32::MAX`, NaN (∞ − ∞)
/// as 0, every finite value unchanged. The output is fed back as `y_prev`, so without this one
/// overflow would make every later output NaN and stop the module for good.
#[inline]
pub fn finite_output(sum: f32) -> f32 {
    if sum.is_nan() {
        0.0
    } else {
        sum.clamp(-f32::MAX, f32::MAX)
    }
}

/// The readout of eq. (2) on `[u; x; y_prev; 1]` with the weight blocks `w`; every output is
/// [`finite_output`].
///
/// Outputs are computed two at a time (their sums interleaved, each in the order above), except
/// on 32-bit ARM (an in-order core: one at a time, fewer instructions).
pub fn readout(w: ReadoutBlocks<'_>, u: &[f32], x: &[f32], y_prev: &[f32], y: &mut [f32]) {
    let bias = |o: usize| w.bias.get(o).copied().unwrap_or(0.0);
    let first_single = if cfg!(target_arch = "arm") { 0 } else { y.len() - y.len() % 2 };
    for (k, out) in y[..first_single].chunks_exact_mut(2).enumerate() {
        let (o, p) = (2 * k, 2 * k + 1);
        let mut acc = (bias(o), bias(p));
        acc = dot_f32_two(acc, block_row(w.inputs, u.len(), o), block_row(w.inputs, u.len(), p), u);
        acc = dot_f32_two(acc, block_row(w.state, x.len(), o), block_row(w.state, x.len(), p), x);
        acc = dot_f32_two(acc, block_row(w.feedback, y_prev.len(), o), block_row(w.feedback, y_prev.len(), p), y_prev);
        out[0] = finite_output(acc.0);
        out[1] = finite_output(acc.1);
    }
    for (o, out) in y.iter_mut().enumerate().skip(first_single) {
        let mut acc = bias(o);
        acc = dot_f32(acc, block_row(w.inputs, u.len(), o), u);
        acc = dot_f32(acc, block_row(w.state, x.len(), o), x);
        acc = dot_f32(acc, block_row(w.feedback, y_prev.len(), o), y_prev);
        *out = finite_output(acc);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::vec; // test-only: the crate root links std under cfg(test)
    use std::vec::Vec; // test-only

    #[test]
    fn dense_product_by_hand() {
        // W = [[1, 2], [3, 4]]: one 2-row panel, column by column; x = [0.5, -1], scale 2
        // → [2·(0.5−2), 2·(1.5−4)].
        let cols = [1.0, 3.0, 2.0, 4.0];
        let mut out = [9.0; 2];
        dense_f32_product(&cols, 2.0, &[0.5, -1.0], &mut out);
        assert_eq!(out, [-3.0, -5.0]);
        // n = 3: a 2-row panel (rows 0–1) then a 1-row panel (row 2).
        // W = [[1, 2, 3], [4, 5, 6], [7, 8, 9]], x = [1, 10, 100].
        let w = [1.0, 4.0, 2.0, 5.0, 3.0, 6.0, 7.0, 8.0, 9.0];
        let mut out = [0.0; 3];
        dense_f32_product(&w, 1.0, &[1.0, 10.0, 100.0], &mut out);
        assert_eq!(out, [321.0, 654.0, 987.0]);
        for (i, j, at) in [(0, 0, 0), (1, 0, 1), (0, 2, 4), (2, 0, 6), (2, 2, 8)] {
            assert_eq!(panel_index(3, i, j), Some(at));
        }
        assert_eq!(panel_index(3, 3, 0), None);
    }

    #[test]
    fn panels_cover_every_row_once_with_power_of_two_heights() {
        for n in [0usize, 1, 2, 3, 31, 32, 33, 45, 300, 800, 1200] {
            let mut next = 0;
            for (first, height) in panels(n) {
                assert_eq!(first, next);
                assert!(height.is_power_of_two() && height <= PANEL_ROWS);
                next += height;
            }
            assert_eq!(next, n);
            // panel_index is a bijection onto 0..n².
            if n <= 45 {
                let mut seen = [false; 45 * 45];
                for i in 0..n {
                    for j in 0..n {
                        let at = panel_index(n, i, j).unwrap();
                        assert!(!seen[at]);
                        seen[at] = true;
                    }
                }
            }
        }
        assert_eq!(panels(300).map(|(_, h)| h).filter(|&h| h < PANEL_ROWS).collect::<Vec<_>>(), [8, 4]);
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
    fn q15_pair_dot_equals_plain_dot() {
        for n in [0usize, 1, 31, 32, 33, 45, 300, 1200, 8192, 8193, 20_000] {
            let a: Vec<i16> = (0..n).map(|k| ((k * 7919 + 13) % 65536) as u16 as i16).collect();
            let mut b: Vec<i16> = (0..n).map(|k| (((k * 3119) % 65535) as i32 - 32767) as i16).collect();
            assert!(pairs_are_exact(&b));
            assert_eq!(dot_q15_pairs(&a, &b), dot_q15(&a, &b), "n = {n}");
            // The extremes: every product −32768·32767 or 32767·32767.
            b.iter_mut().for_each(|v| *v = 32767);
            let worst: Vec<i16> = (0..n).map(|k| if k % 3 == 0 { 32767 } else { -32768 }).collect();
            assert_eq!(dot_q15_pairs(&worst, &b), dot_q15(&worst, &b));
            // The largest pair sums in magnitude: (−32768)·(∓32767) twice.
            let min = vec![i16::MIN; n]; // test-only
            for v in [-32767, 32767] {
                let b = vec![v; n]; // test-only
                assert_eq!(dot_q15_pairs(&min, &b), dot_q15(&min, &b));
                assert_eq!(dot_q15_pairs(&b, &min), dot_q15(&min, &b));
            }
            assert_eq!(pairs_are_exact(&min), n == 0);
        }
        // Slices of different lengths: the shorter wins, as in `dot_q15`.
        let a: Vec<i16> = (0..40).map(|k| k as i16 - 20).collect();
        let b = vec![3i16; 33]; // test-only
        assert_eq!(dot_q15_pairs(&a, &b), dot_q15(&a, &b));
        assert_eq!(dot_q15_pairs(&b, &a), dot_q15(&a, &b));
        // Random rows, values drawn near the extremes half of the time.
        use rand_core::RngCore;
        let mut rng = crate::rng::SplitMix64::new(99);
        for _ in 0..200 {
            let n = (rng.next_u32() % 10_000) as usize;
            let mut draw = || {
                let v = rng.next_u32();
                if v & 1 == 0 {
                    (v >> 16) as u16 as i16
                } else if v & 2 == 0 {
                    i16::MAX - (v >> 28) as i16
                } else {
                    i16::MIN + 1 + (v >> 28) as i16
                }
            };
            let a: Vec<i16> = (0..n).map(|_| draw()).collect();
            let b: Vec<i16> = (0..n).map(|_| draw()).collect();
            assert_eq!(dot_q15_pairs(&a, &b), dot_q15(&a, &b), "n = {n}");
        }
    }

    #[test]
    fn q15_pair_dot_is_exact_across_blocks() {
        // More than one block of 2¹⁶ pairs, every pair sum at its extreme.
        let n = 2 * 2 * Q15_PAIR_BLOCK + 45;
        let min = vec![i16::MIN; n]; // test-only
        for v in [-32767i16, 32767] {
            let b = vec![v; n]; // test-only
            assert_eq!(dot_q15_pairs(&min, &b), -i64::from(v) * 32768 * n as i64);
        }
    }

    #[test]
    fn dense_q15_product_is_exact_when_states_hold_i16_min() {
        // q = −32768 everywhere: every pair sum of a −32768 row is 2³¹, which wraps an i32; the
        // product falls back to the per-product sum.
        let n = 40;
        let rows: Vec<i16> = (0..n * n).map(|k| if k < n { i16::MIN } else { (k as i16).wrapping_mul(977) }).collect();
        for q in [vec![i16::MIN; n], (0..n).map(|k| if k % 2 == 0 { i16::MIN } else { 5 }).collect()] {
            let mut out = vec![0.0f32; n]; // test-only
            dense_q15_product(&rows, 0.5, &q, &mut out);
            for (row, &o) in rows.chunks_exact(n).zip(&out) {
                assert_eq!(o.to_bits(), q15_to_pre(dot_q15(row, &q), 0.5).to_bits());
            }
        }
        // The pair sums alone would be wrong here: the fallback is needed.
        let min = vec![i16::MIN; n]; // test-only
        assert_eq!(dot_q15(&rows[..n], &min), n as i64 * (1 << 30));
        assert_ne!(dot_q15_pairs(&rows[..n], &min), dot_q15(&rows[..n], &min));
    }

    /// The reference of [`quantise_q15`]: `libm::roundf`.
    fn quantise_reference(x: f32) -> i16 {
        libm::roundf(x * 32_767.0) as i16
    }

    #[test]
    fn quantise_matches_roundf_on_states_and_edges() {
        // Every f32 in [−1, 1] whose bits are a multiple of 61, plus the halves and the edges.
        for bits in (0..=1.0f32.to_bits()).step_by(61) {
            let x = f32::from_bits(bits);
            assert_eq!(quantise_q15(x), quantise_reference(x), "{x}");
            assert_eq!(quantise_q15(-x), quantise_reference(-x), "{}", -x);
        }
        for k in -70_000i32..=70_000 {
            for v in [k as f32 + 0.5, k as f32 - 0.5, k as f32] {
                for x in [
                    v / 32_767.0,
                    f32::from_bits((v / 32_767.0).to_bits() + 1),
                    f32::from_bits((v / 32_767.0).to_bits().wrapping_sub(1)),
                ] {
                    assert_eq!(quantise_q15(x), quantise_reference(x), "{x}");
                }
            }
        }
        for x in [f32::NAN, -f32::NAN, f32::INFINITY, f32::NEG_INFINITY, f32::MAX, f32::MIN, 1.0e10, -1.0e10, 0.0, -0.0]
        {
            assert_eq!(quantise_q15(x), quantise_reference(x), "{x}");
        }
    }

    /// All 2³² inputs (about a minute in release): `cargo test -p modrc-core --release -- --ignored`.
    #[test]
    #[ignore = "exhaustive over every f32; run on demand"]
    fn quantise_matches_roundf_on_every_f32() {
        let mismatches = (0..=u32::MAX).filter(|&bits| {
            let x = f32::from_bits(bits);
            quantise_q15(x) != quantise_reference(x)
        });
        assert_eq!(mismatches.count(), 0);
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
    fn q15_products_are_exact_at_the_extremes() {
        // Pairs of (−32768)² would overflow an i32 pair sum; every product is widened on its own.
        assert_eq!(dot_q15(&[-32768; 5], &[-32768; 5]), 5 << 30);
        let d = ReservoirDef::paper_oa(3).with_q15();
        let q = [-32768i16, 32767, -1, 0, 12345, -32768, 32767];
        let expected: i64 = (0..7).map(|j| i64::from(d.recurrent_q15(5, j)) * i64::from(q[j as usize])).sum();
        assert_eq!(seeded_q15_row(3, 5, &q), expected);
        assert_eq!(seeded_q15_row(3, 5, &q[..6]), expected - i64::from(d.recurrent_q15(5, 6)) * 32767);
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

    /// The one-row-at-a-time reference of [`add_input_and_bias`].
    fn input_and_bias_reference(codes: &[i8], magnitude: f32, bias: &[f32], u: &[f32], pre: &mut [f32]) {
        let m = u.len();
        for (i, (p, &b)) in pre.iter_mut().zip(bias).enumerate() {
            let Some(row) = codes.get(i * m..(i + 1) * m) else { break };
            let mut sum = 0.0f32;
            for (&c, &uj) in row.iter().zip(u) {
                sum += (f32::from(c) * magnitude) * uj;
            }
            *p = (*p + sum) + b;
        }
    }

    #[test]
    fn input_weight_panels_follow_the_panel_layout_of_the_codes() {
        let def = ReservoirDef::paper_oa(4);
        let (n, m) = (def.neurons as usize, def.inputs as usize);
        let weights: Vec<f32> = input_weight_panels(&def).collect();
        assert_eq!(weights.len(), n * m);
        for (first, h) in panels(n) {
            for j in 0..m {
                for r in 0..h {
                    let code = def.input_code((first + r) as u32, j as u32);
                    assert_eq!(weights[first * m + j * h + r], f32::from(code) * def.input_magnitude);
                }
            }
        }
        // A short weight slice leaves the uncovered rows alone.
        let codes: Vec<i8> =
            (0..n).flat_map(|i| (0..m).map(move |j| (i, j))).map(|(i, j)| def.input_code(i as u32, j as u32)).collect();
        let (bias, u) = (vec![0.125f32; n], vec![0.75f32; m]);
        let (mut pre, mut reference) = (vec![1.0f32; n], vec![1.0f32; n]);
        add_input_panels_and_bias(&weights[..PANEL_ROWS * m], &bias, &u, &mut pre);
        input_and_bias_reference(&codes, def.input_magnitude, &bias, &u, &mut reference[..PANEL_ROWS]);
        assert_eq!(pre, reference);
    }

    #[test]
    fn input_and_bias_blocks_match_one_row_at_a_time() {
        use rand_core::RngCore;
        let mut rng = crate::rng::SplitMix64::new(5);
        let mut f = |scale: f32| (rng.next_u32() as f32 / u32::MAX as f32 - 0.5) * scale;
        for (n, m, pre_len, bias_len) in [
            (300, 8, 300, 300),
            (1200, 20, 1200, 1200),
            (45, 3, 45, 45),
            (7, 1, 7, 7),
            (45, 20, 40, 45),
            (45, 20, 45, 33),
            (9, 5, 12, 12),
        ] {
            let codes: Vec<i8> = (0..n * m).map(|_| (f(4.0) as i8).clamp(-1, 1)).collect();
            let bias: Vec<f32> = (0..bias_len).map(|_| f(0.2)).collect();
            let u: Vec<f32> = (0..m).map(|_| f(8.0)).collect();
            let start: Vec<f32> = (0..pre_len).map(|_| f(3.0)).collect();
            let (mut fast, mut slow, mut panelled) = (start.clone(), start.clone(), start.clone());
            add_input_and_bias(&codes, 0.37, &bias, &u, &mut fast);
            input_and_bias_reference(&codes, 0.37, &bias, &u, &mut slow);
            let rows = n.min(pre_len);
            let weights: Vec<f32> = panels(rows)
                .flat_map(|(first, h)| (0..m).flat_map(move |j| (first..first + h).map(move |i| (i, j))))
                .map(|(i, j)| f32::from(codes[i * m + j]) * 0.37)
                .collect();
            add_input_panels_and_bias(&weights, &bias, &u, &mut panelled[..rows]);
            let bits = |v: &[f32]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&fast), bits(&slow), "{n}x{m}");
            assert_eq!(bits(&panelled), bits(&slow), "{n}x{m}, panels");
        }
    }

    #[test]
    fn readout_pairs_match_one_output_at_a_time() {
        let f = |k: usize| ((k as f32) * 0.618).sin();
        for outputs in [1usize, 2, 3, 5] {
            let (i, n, o) = (20, 1200, outputs);
            let w_u: Vec<f32> = (0..o * i).map(f).collect();
            let w_x: Vec<f32> = (0..o * n).map(|k| f(k + 7)).collect();
            let w_y: Vec<f32> = (0..o * o).map(|k| f(k + 3)).collect();
            let w_b: Vec<f32> = (0..o).map(|k| f(k + 11)).collect();
            let (u, x, yp): (Vec<f32>, Vec<f32>, Vec<f32>) = (
                (0..i).map(|k| f(k * 3)).collect(),
                (0..n).map(|k| f(k * 5)).collect(),
                (0..o).map(|k| f(k * 9)).collect(),
            );
            let mut y = vec![0.0f32; o]; // test-only
            readout(ReadoutBlocks { inputs: &w_u, state: &w_x, feedback: &w_y, bias: &w_b }, &u, &x, &yp, &mut y);
            for (k, &v) in y.iter().enumerate() {
                let mut acc = w_b[k];
                acc = dot_f32(acc, &w_u[k * i..(k + 1) * i], &u);
                acc = dot_f32(acc, &w_x[k * n..(k + 1) * n], &x);
                acc = dot_f32(acc, &w_y[k * o..(k + 1) * o], &yp);
                assert_eq!(v.to_bits(), acc.to_bits(), "output {k} of {o}");
            }
            // A short w_x leaves the later outputs' x terms out, as the shortest-slice rule says.
            if o > 1 {
                let mut short = vec![0.0f32; o]; // test-only
                let short_state = ReadoutBlocks { inputs: &w_u, state: &w_x[..n + 3], feedback: &w_y, bias: &w_b };
                readout(short_state, &u, &x, &yp, &mut short);
                assert_eq!(short[0].to_bits(), y[0].to_bits());
                let without_x = dot_f32(w_b[1], &w_u[i..2 * i], &u); // row 1 of w_x is out of range
                assert_eq!(short[1].to_bits(), dot_f32(without_x, &w_y[o..2 * o], &yp).to_bits());
            }
        }
    }

    #[test]
    fn readout_by_hand() {
        // one output: 0.5 + (1·2) + (3·4 + 5·6) + (7·8)
        let mut y = [0.0];
        let w = ReadoutBlocks { inputs: &[1.0], state: &[3.0, 5.0], feedback: &[7.0], bias: &[0.5] };
        readout(w, &[2.0], &[4.0, 6.0], &[8.0], &mut y);
        assert_eq!(y[0], 0.5 + 2.0 + 12.0 + 30.0 + 56.0);
    }
}
