//! The core's reservoir loops compiled again for wider vectors and chosen at run time.
//!
//! The core is built for the baseline target (SSE2 on x86-64), so a `modrc` binary runs on any
//! x86-64. Each function here is the core kernel of the same name inlined into clones compiled
//! for AVX-512 and for AVX2 (the `multiversion` crate), and the first clone the CPU supports is
//! called. The bits stay those of the baseline: every lane performs the same f32 and integer
//! operations in the same order whatever the vector width, and Rust never fuses a multiply and
//! an add unless asked (`mul_add`), which these kernels do not. The tests below compare each
//! clone the CPU runs with the core kernel bit for bit.

use modrc_core::kernel;
use multiversion::multiversion;

/// [`kernel::dense_f32_product`]: `out = scale · W x`, `W` in the panel layout.
#[multiversion(targets("x86_64+avx512f+avx512bw+avx512vl", "x86_64+avx2"))]
pub fn dense_f32_product(weights: &[f32], scale: f32, x: &[f32], out: &mut [f32]) {
    kernel::dense_f32_product(weights, scale, x, out);
}

/// [`kernel::quantise_states`] of `x` into `q`, then [`kernel::dense_q15_product`] of the
/// row-major `rows` (`q.len()` entries a row) into `out`.
#[multiversion(targets("x86_64+avx512f+avx512bw+avx512vl", "x86_64+avx2"))]
pub fn dense_q15_product(rows: &[i16], scale: f32, x: &[f32], q: &mut [i16], out: &mut [f32]) {
    kernel::quantise_states(x, q);
    kernel::dense_q15_product(rows, scale, q, out);
}

/// [`kernel::add_input_panels_and_bias`]: `pre += W_in u` and the bias.
#[multiversion(targets("x86_64+avx512f+avx512bw+avx512vl", "x86_64+avx2"))]
pub fn add_input_panels_and_bias(weights: &[f32], bias: &[f32], u: &[f32], pre: &mut [f32]) {
    kernel::add_input_panels_and_bias(weights, bias, u, pre);
}

/// [`kernel::leaky_update`] of eq. (3).
#[multiversion(targets("x86_64+avx512f+avx512bw+avx512vl", "x86_64+avx2"))]
pub fn leaky_update(leak_rate: f32, pre: &[f32], x: &mut [f32]) {
    kernel::leaky_update(leak_rate, pre, x);
}

#[cfg(test)]
mod tests {
    use super::*;
    use modrc_core::rng::SplitMix64;

    fn values(n: usize, seed: u64, spread: f32) -> Vec<f32> {
        let mut rng = SplitMix64::new(seed);
        (0..n).map(|_| spread * (2.0 * rng.next_unit() - 1.0)).collect()
    }

    fn bits(v: &[f32]) -> Vec<u32> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    // Sizes around every panel height and the Q15 pair step, and a paper size.
    const SIZES: [usize; 7] = [1, 7, 31, 33, 100, 150, 300];

    #[test]
    fn every_clone_gives_the_core_kernels_bits() {
        for (k, &n) in SIZES.iter().enumerate() {
            let seed = 11 * k as u64;
            let x = values(n, seed, 1.0);
            let weights = values(n * n, seed + 1, 1.0);

            let (mut ours, mut core) = (vec![0.0; n], vec![0.0; n]);
            dense_f32_product(&weights, 0.37, &x, &mut ours);
            kernel::dense_f32_product(&weights, 0.37, &x, &mut core);
            assert_eq!(bits(&ours), bits(&core), "dense f32, n = {n}");

            let rows: Vec<i16> = values(n * n, seed + 2, 1.0).iter().map(|&w| kernel::quantise_q15(w)).collect();
            let (mut q_ours, mut q_core) = (vec![0; n], vec![0; n]);
            dense_q15_product(&rows, 0.37, &x, &mut q_ours, &mut ours);
            kernel::quantise_states(&x, &mut q_core);
            kernel::dense_q15_product(&rows, 0.37, &q_core, &mut core);
            assert_eq!((q_ours, bits(&ours)), (q_core, bits(&core)), "dense Q15, n = {n}");

            let m = 1 + n % 20;
            let (input_weights, bias, u) =
                (values(n * m, seed + 3, 0.1), values(n, seed + 4, 1.0), values(m, seed + 5, 3.0));
            let mut pre_ours = values(n, seed + 6, 2.0);
            let mut pre_core = pre_ours.clone();
            add_input_panels_and_bias(&input_weights, &bias, &u, &mut pre_ours);
            kernel::add_input_panels_and_bias(&input_weights, &bias, &u, &mut pre_core);
            assert_eq!(bits(&pre_ours), bits(&pre_core), "input term, n = {n}");

            // Pre-activations over tanh's every branch: tiny, moderate and saturating.
            let pre = values(n, seed + 7, 12.0)
                .iter()
                .enumerate()
                .map(|(i, &p)| p * 10f32.powi(i as i32 % 5 - 4))
                .collect::<Vec<_>>();
            let mut x_ours = x.clone();
            let mut x_core = x.clone();
            leaky_update(0.3, &pre, &mut x_ours);
            kernel::leaky_update(0.3, &pre, &mut x_core);
            assert_eq!(bits(&x_ours), bits(&x_core), "leaky update, n = {n}");
        }
    }
}
