//! The reservoir's activation function, `tanh`.
//!
//! By default `libm::tanhf`: a software routine, so host and microcontroller agree bit for bit.
//! The `fast-tanh` feature swaps in `1 − 2 / (exp(2x) + 1)` over micromath's fast `exp`
//! (micromath has no tanh of its own); its maximum absolute error is [`MAX_FAST_TANH_ERROR`],
//! checked against test vectors. Either way the result lies in `[−1, 1]` for every finite input.

/// Maximum absolute error of the `fast-tanh` approximation against `libm::tanhf`.
///
/// Measured: 1.06·10⁻³ (worst near `|x| ≈ 0.35`) on a sweep of every 97th `f32` in `[−10, 10]`
/// against an `f64` `tanh`; the bound keeps a margin over that. Checked by the tests on a grid.
pub const MAX_FAST_TANH_ERROR: f32 = 1.5e-3;

/// `tanh(x)`, the activation of eq. (1) and (3).
#[inline]
pub fn tanh(x: f32) -> f32 {
    #[cfg(not(feature = "fast-tanh"))]
    {
        libm::tanhf(x)
    }
    #[cfg(feature = "fast-tanh")]
    {
        fast_tanh(x)
    }
}

/// The approximation behind the `fast-tanh` feature.
#[cfg(feature = "fast-tanh")]
#[inline]
pub fn fast_tanh(x: f32) -> f32 {
    // Beyond |x| = 9 tanh is 1 in f32; clamping also keeps exp finite. The trait method is named
    // explicitly: where `std` is linked (the unit tests) `x.exp()` would pick std's inherent `exp`.
    let x = x.clamp(-9.0, 9.0);
    (1.0 - 2.0 / (micromath::F32Ext::exp(2.0 * x) + 1.0)).clamp(-1.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (x, tanh x) reference values (from high-precision arithmetic).
    const TEST_VECTORS: [(f32, f32); 9] = [
        (0.0, 0.0),
        (0.1, 0.099_667_996),
        (0.5, 0.462_117_16),
        (1.0, 0.761_594_2),
        (-1.0, -0.761_594_2),
        (2.0, 0.964_027_6),
        (-3.0, -0.995_054_8),
        (5.0, 0.999_909_2),
        (20.0, 1.0),
    ];

    #[test]
    fn tanh_matches_reference_vectors() {
        for (x, expected) in TEST_VECTORS {
            let err = (tanh(x) - expected).abs();
            let bound = if cfg!(feature = "fast-tanh") { MAX_FAST_TANH_ERROR } else { 1e-6 };
            assert!(err <= bound, "tanh({x}) error {err}");
        }
    }

    #[test]
    fn tanh_stays_in_unit_interval() {
        for x in [f32::MAX, f32::MIN, 1e30, -1e30, 88.0, -88.0] {
            assert!((-1.0..=1.0).contains(&tanh(x)));
        }
    }

    #[cfg(feature = "fast-tanh")]
    #[test]
    fn fast_tanh_error_is_bounded_on_a_grid() {
        let mut worst = 0.0f32;
        for i in -40_000..=40_000 {
            let x = i as f32 * 0.00025;
            worst = worst.max((fast_tanh(x) - libm::tanhf(x)).abs());
        }
        assert!(worst <= MAX_FAST_TANH_ERROR, "worst {worst}");
        // The bound is tight: the measured error is within a factor 1.5 of it.
        assert!(worst > MAX_FAST_TANH_ERROR / 1.5, "bound is loose: worst {worst}");
        for x in [f32::MAX, f32::MIN, 9.5, -9.5, 1e-30, -1e-30, 0.0] {
            assert!((fast_tanh(x) - libm::tanhf(x)).abs() <= MAX_FAST_TANH_ERROR, "x = {x}");
        }
    }
}
