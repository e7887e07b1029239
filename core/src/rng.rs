//! Counter-based and small sequential generators: every random choice in modrc comes from here.
//!
//! The reservoir's weights are a pure function of `(seed, stream, row, column)` ([`hash`]), so any
//! weight can be regenerated on the fly in any order — that is what makes the *seeded* reservoir
//! form possible. [`RowLcg`] is the cheap per-row stream of the Q15 scheme (one multiply-add per
//! two weights), and [`SplitMix64`] is a tiny `rand_core` generator for everything sequential
//! (sensor noise, scripted events). Nothing here reaches for a clock or a global RNG.

use rand_core::{impls, RngCore};

/// Independent streams of the counter-based hash; one per kind of random choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Stream {
    /// Recurrent weights `W_r^r`.
    Recurrent = 0x5245_4355,
    /// Input weights `W_i^r`.
    Input = 0x494E_5055,
    /// Bias weights `W_b^r`.
    Bias = 0x4249_4153,
}

/// SplitMix64's finaliser: a bijective 64-bit mixer with full avalanche.
#[inline]
pub const fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The counter-based generator: 64 random bits for `(seed, stream, row, column)`.
#[inline]
pub const fn hash(seed: u64, stream: Stream, row: u32, column: u32) -> u64 {
    let key = mix64(seed ^ (stream as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    mix64(key ^ (((row as u64) << 32) | column as u64).wrapping_mul(0xD1B5_4A32_D192_ED03))
}

/// A uniform value in `[0, 1)` from the top 24 bits of `bits`.
#[inline]
pub fn unit_f32(bits: u32) -> f32 {
    (bits >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// A uniform value in `(0, 1]` from the top 24 bits of `bits` (safe for `ln`).
#[inline]
pub fn unit_open_f32(bits: u32) -> f32 {
    ((bits >> 8) + 1) as f32 * (1.0 / 16_777_216.0)
}

/// A standard normal value from 48 random bits (Box–Muller; `libm`, so every platform agrees).
#[inline]
pub fn normal_f32(bits: u64) -> f32 {
    let u1 = unit_open_f32(bits as u32);
    let u2 = unit_f32(((bits >> 24) as u32) & 0xFFFF_FF00);
    libm::sqrtf(-2.0 * libm::logf(u1)) * libm::cosf(core::f32::consts::TAU * u2)
}

/// The per-row linear congruential stream of the Q15 scheme.
///
/// Each step is one 32-bit multiply-add; the output `s ^ (s >> 16)` folds the good high bits into
/// the weak low half, and its two 16-bit halves are two Q15 weights (low half first).
#[derive(Clone, Copy, Debug)]
pub struct RowLcg {
    state: u32,
}

impl RowLcg {
    /// Multiplier of the LCG (Knuth / Numerical Recipes).
    pub const MULTIPLIER: u32 = 1_664_525;
    /// Increment of the LCG.
    pub const INCREMENT: u32 = 1_013_904_223;

    /// The stream of `row` for the reservoir seeded with `seed`.
    #[inline]
    pub const fn for_row(seed: u64, row: u32) -> Self {
        Self { state: hash(seed, Stream::Recurrent, row, u32::MAX) as u32 }
    }

    /// The next two Q15 weights, packed as `low | high << 16`.
    #[inline(always)]
    pub fn next_pair(&mut self) -> u32 {
        self.state = self.state.wrapping_mul(Self::MULTIPLIER).wrapping_add(Self::INCREMENT);
        self.state ^ (self.state >> 16)
    }

    /// Fills `row` with the stream's weights in column order (the dense Q15 form's row).
    #[inline]
    pub fn fill(mut self, row: &mut [i16]) {
        for pair in row.chunks_mut(2) {
            let w = self.next_pair();
            for (k, slot) in pair.iter_mut().enumerate() {
                *slot = (w >> (16 * k)) as u16 as i16;
            }
        }
    }
}

/// SplitMix64 as a `rand_core` generator: for sequential choices (noise, events), seeded explicitly.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator whose whole future is determined by `seed`.
    pub const fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// A uniform `f32` in `[0, 1)`.
    pub fn next_unit(&mut self) -> f32 {
        unit_f32(self.next_u32())
    }

    /// A standard normal `f32`.
    pub fn next_normal(&mut self) -> f32 {
        normal_f32(self.next_u64())
    }
}

impl RngCore for SplitMix64 {
    fn next_u32(&mut self) -> u32 {
        (self.next_u64() >> 32) as u32
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        mix64(self.state)
    }

    fn fill_bytes(&mut self, dst: &mut [u8]) {
        impls::fill_bytes_via_next(self, dst)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_depends_on_every_coordinate() {
        let base = hash(1, Stream::Recurrent, 2, 3);
        assert_ne!(base, hash(2, Stream::Recurrent, 2, 3));
        assert_ne!(base, hash(1, Stream::Input, 2, 3));
        assert_ne!(base, hash(1, Stream::Recurrent, 3, 3));
        assert_ne!(base, hash(1, Stream::Recurrent, 2, 4));
        assert_ne!(hash(0, Stream::Bias, 0, 1), hash(0, Stream::Bias, 1, 0));
    }

    #[test]
    fn normal_has_zero_mean_unit_variance() {
        let n = 200_000u32;
        let (mut sum, mut sq) = (0.0f64, 0.0f64);
        for i in 0..n {
            let z = normal_f32(hash(7, Stream::Recurrent, 0, i)) as f64;
            sum += z;
            sq += z * z;
        }
        let mean = sum / n as f64;
        let var = sq / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "var {var}");
    }

    #[test]
    fn unit_ranges() {
        assert_eq!(unit_f32(0), 0.0);
        assert!(unit_f32(u32::MAX) < 1.0);
        assert!(unit_open_f32(0) > 0.0);
        assert_eq!(unit_open_f32(u32::MAX), 1.0);
    }

    #[test]
    fn row_lcg_halves_are_balanced() {
        let mut lcg = RowLcg::for_row(3, 5);
        let (mut lo, mut hi) = (0i64, 0i64);
        for _ in 0..100_000 {
            let p = lcg.next_pair();
            lo += (p as u16 as i16) as i64;
            hi += ((p >> 16) as u16 as i16) as i64;
        }
        assert!((lo / 100_000).abs() < 300 && (hi / 100_000).abs() < 300);
    }

    #[test]
    fn splitmix_is_reproducible() {
        let mut a = SplitMix64::new(42);
        let mut b = SplitMix64::new(42);
        for _ in 0..10 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        let mut bytes = [0u8; 13];
        a.fill_bytes(&mut bytes);
        assert!(bytes.iter().any(|&b| b != 0));
    }
}
