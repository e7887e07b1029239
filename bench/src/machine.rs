//! The machine's limits for one dense step, measured in the same run as the step itself.
//!
//! * [`stream_read`] reads a buffer once, summing it in 32 independent lanes so the loop is load
//!   bound: timing it on a buffer the size of a weight matrix gives the bandwidth of the cache
//!   level those weights live in, hence the **bandwidth bound** of a step (`bytes ÷ bandwidth`).
//! * [`axpy_in_l1`] is the dense kernel's inner loop (`acc_i += w_i · x`, separate multiply and
//!   add, as the summation contract requires) on data that stays in L1: its rate is the
//!   **compute bound** of that loop as compiled for this target.
//! * [`nominal_fma_peak`] is the hardware's nominal fused multiply-add rate from its specification,
//!   for scale (the contract rules out fused multiply-adds, and the default x86-64 target has no
//!   AVX).

/// Sum of `buf` in 32 lanes (the value only defeats dead-code elimination).
pub fn stream_read(buf: &[f32]) -> f32 {
    let mut acc = [0.0f32; 32];
    let mut chunks = buf.chunks_exact(32);
    for chunk in &mut chunks {
        for (a, &x) in acc.iter_mut().zip(chunk) {
            *a += x;
        }
    }
    acc.iter().sum::<f32>() + chunks.remainder().iter().sum::<f32>()
}

/// Sum of `buf` read as `i16` (the Q15 weights' element type), in 32 lanes of `i32`.
pub fn stream_read_i16(buf: &[i16]) -> i32 {
    let mut acc = [0i32; 32];
    let mut chunks = buf.chunks_exact(32);
    for chunk in &mut chunks {
        for (a, &x) in acc.iter_mut().zip(chunk) {
            *a = a.wrapping_add(i32::from(x));
        }
    }
    let tail = chunks.remainder().iter().fold(0i32, |s, &x| s.wrapping_add(i32::from(x)));
    acc.iter().fold(tail, |s, &a| s.wrapping_add(a))
}

/// `rounds` passes of `acc_i += w_i · x` over `acc` and `w` (keep both small enough for L1).
/// Performs `rounds · acc.len()` multiply-adds.
pub fn axpy_in_l1(acc: &mut [f32], w: &[f32], x: f32, rounds: usize) {
    for _ in 0..rounds {
        for (a, &wi) in acc.iter_mut().zip(w) {
            *a += wi * x;
        }
        core::hint::black_box(&mut *acc);
    }
}

/// The hardware's nominal FMA rate of one core, multiply-adds per second:
/// `clock · FMA units · f32 lanes`. The caller supplies the facts (see `BENCHMARKS.md`).
pub fn nominal_fma_peak(clock_hz: f64, fma_units: u32, f32_lanes: u32) -> f64 {
    clock_hz * f64::from(fma_units) * f64::from(f32_lanes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stream_reads_sum_everything() {
        let v: Vec<f32> = (0..1000).map(|i| (i % 7) as f32).collect();
        assert_eq!(stream_read(&v), v.iter().sum::<f32>());
        let q: Vec<i16> = (0..1000).map(|i| (i % 300) as i16 - 150).collect();
        assert_eq!(stream_read_i16(&q), q.iter().map(|&x| i32::from(x)).sum::<i32>());
    }

    #[test]
    fn axpy_accumulates() {
        let mut acc = vec![1.0f32; 8];
        axpy_in_l1(&mut acc, &[2.0; 8], 0.5, 3);
        assert_eq!(acc, vec![4.0; 8]);
        assert_eq!(nominal_fma_peak(2.0e9, 2, 16), 64.0e9);
    }
}
