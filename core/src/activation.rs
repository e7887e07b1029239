//! The reservoir's activation function, `tanh`.
//!
//! By default `libm::tanhf`'s arithmetic: a software routine, so host and microcontroller agree
//! bit for bit. On 32-bit ARM it is `libm::tanhf` itself; elsewhere [`tanhf_select`], the same
//! operations with every branch computed and the result selected, which the compiler vectorises
//! across a reservoir's neurons (an exhaustive test checks all 2³² inputs against `libm::tanhf`).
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
    #[cfg(all(not(feature = "fast-tanh"), target_arch = "arm"))]
    {
        libm::tanhf(x)
    }
    #[cfg(all(not(feature = "fast-tanh"), not(target_arch = "arm")))]
    {
        tanhf_select(x)
    }
    #[cfg(feature = "fast-tanh")]
    {
        fast_tanh(x)
    }
}

/// `libm::tanhf` (FreeBSD's `s_tanhf.c` over `s_expm1f.c`) without branches: the same f32
/// operations in the same order on every path, each path computed and the result selected, so
/// the bits are `libm::tanhf`'s for every input (NaNs included) while a loop over it vectorises.
///
/// Only the paths `tanhf` can take through `expm1f` are kept: `expm1f(2|x|)` for
/// `|x| ∈ (0.2554, 10]` (reduction `k ∈ 1..=29`, reduced argument above −0.19) and
/// `expm1f(−2|x|)` for `|x| ∈ [2⁻¹²⁶, 0.2554]` (`k ∈ {−1, 0}`, or the argument itself below
/// 2⁻²⁵). On an in-order core without SIMD the branches are cheaper, so 32-bit ARM calls
/// `libm::tanhf`.
#[inline(always)]
pub fn tanhf_select(x: f32) -> f32 {
    // expm1f's constants, by their bits.
    const LN2_HI: f32 = f32::from_bits(0x3f31_7180);
    const LN2_LO: f32 = f32::from_bits(0x3717_f7d1);
    const INV_LN2: f32 = f32::from_bits(0x3fb8_aa3b);
    const Q1: f32 = f32::from_bits(0xbd08_8868); // -0x888868.0p-28
    const Q2: f32 = f32::from_bits(0x3acf_3010); // 0xcf3010.0p-33

    let bits = x.to_bits();
    let w = bits & 0x7fff_ffff;
    let ax = f32::from_bits(w);
    // tanhf's cases: |x| > 10 or NaN; > ln(3)/2; > ln(5/3)/2 (these two on expm1f(2|x|)); normal.
    let huge = w > 0x4120_0000;
    let big = w > 0x3f0c_9f54;
    let positive = w > 0x3e82_c578;
    let normal = w >= 0x0080_0000;

    // expm1f(a): a = 2|x| ∈ (0.51, 20] or −2|x|. Lanes whose result is not selected below may
    // compute anything (hence the wrapping integer steps), but never panic.
    let a = if positive { 2.0 * ax } else { -(2.0 * ax) };
    let ha = a.to_bits() & 0x7fff_ffff;
    let k: i32 = if positive {
        if ha < 0x3f85_1592 {
            1
        } else {
            truncate_small(INV_LN2 * a + 0.5)
        }
    } else if ha > 0x3eb1_7218 {
        -1
    } else {
        0
    };
    // Argument reduction: k = ±1 subtracts ±ln 2 exactly as expm1f's own branch does, k = 0 none.
    let t = k as f32;
    let hi = a - t * LN2_HI;
    let lo = t * LN2_LO;
    let r = hi - lo;
    let c = (hi - r) - lo;
    let hfx = 0.5 * r;
    let hxs = r * hfx;
    let r1 = 1.0 + hxs * (Q1 + hxs * Q2);
    let t3 = 3.0 - r1 * hfx;
    let e0 = hxs * ((r1 - t3) / (6.0 - r * t3));
    let e = (r * (e0 - c) - c) - hxs;
    let two_pk = f32::from_bits((0x7f_i32.wrapping_add(k) << 23) as u32);
    let two_mk = f32::from_bits((0x7f_i32.wrapping_sub(k) << 23) as u32);
    let expm1 = match k {
        0 => r - (r * e0 - hxs),
        -1 => 0.5 * (r - e) - 0.5,
        // expm1f's `r < −0.25` case of k = 1 cannot occur here: k = 1 means a > 0.51, r > −0.19.
        1 => 1.0 + 2.0 * (r - e),
        ..=22 => (r - e + (1.0 - two_mk)) * two_pk,
        _ => (r - (e + two_mk) + 1.0) * two_pk,
    };
    let expm1 = if ha < 0x3300_0000 { a } else { expm1 };

    let (numerator, denominator) = if huge {
        (0.0, ax)
    } else if big {
        (2.0, expm1 + 2.0)
    } else if positive {
        (expm1, expm1 + 2.0)
    } else {
        (-expm1, expm1 + 2.0)
    };
    let q = numerator / denominator;
    let magnitude = if huge {
        1.0 + q
    } else if big {
        1.0 - q
    } else if normal {
        q
    } else {
        ax
    };
    f32::from_bits(magnitude.to_bits() ^ (bits & 0x8000_0000))
}

/// `v as i32` for `v ∈ [0, 2²²)` in f32 and integer operations only (a saturating `as` does not
/// vectorise): adding 1.5·2²³ rounds `v` to the nearest integer `n`, which then sits in the low
/// mantissa bits; one less if that rounded up. Other `v` give some value, never a panic.
#[inline(always)]
fn truncate_small(v: f32) -> i32 {
    const ROUND: f32 = 12_582_912.0; // 1.5 · 2²³, bits 0x4b40_0000
    let biased = v + ROUND;
    let nearest = biased - ROUND;
    (biased.to_bits() as i32).wrapping_sub(0x4b40_0000).wrapping_sub(i32::from(nearest > v))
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

    /// The f32s at `tanhf`'s and `expm1f`'s thresholds and at the half of each (where `2|x|`
    /// meets it), each with four neighbours either side, of both signs.
    fn thresholds() -> impl Iterator<Item = f32> {
        let edges = [0x4120_0000u32, 0x3f0c_9f54, 0x3e82_c578, 0x0080_0000, 0x3f85_1592, 0x3eb1_7218, 0x3300_0000];
        let with_halves = edges.into_iter().flat_map(|e| [e, e.saturating_sub(0x0080_0000)]);
        with_halves.flat_map(|e| (e.saturating_sub(4)..=e + 4).flat_map(|b| [f32::from_bits(b), -f32::from_bits(b)]))
    }

    fn same_bits(x: f32) -> bool {
        tanhf_select(x).to_bits() == libm::tanhf(x).to_bits()
    }

    #[test]
    fn truncate_small_is_as_i32_below_two_to_the_22() {
        let steps = (0..(1u32 << 22)).step_by(7).map(|n| n as f32);
        let fractions = (0..=4000u32).map(|i| i as f32 * 0.007_5);
        for v in steps.chain(fractions).flat_map(|v| [v, f32::from_bits(v.to_bits() + 1), v + 0.5, v + 0.999]) {
            if v < 4_194_304.0 {
                assert_eq!(truncate_small(v), v as i32, "{v}");
            }
        }
    }

    #[test]
    fn select_form_is_libm_tanhf_on_thresholds_specials_and_a_stride_of_all_f32() {
        let specials = [0.0, -0.0, f32::NAN, -f32::NAN, f32::INFINITY, f32::NEG_INFINITY, f32::MAX, f32::MIN];
        for x in thresholds().chain(specials) {
            assert!(same_bits(x), "tanh({x:e}) = {:e}, libm {:e}", tanhf_select(x), libm::tanhf(x));
        }
        let mismatches = (0..=u32::MAX).step_by(101).filter(|&b| !same_bits(f32::from_bits(b))).count();
        assert_eq!(mismatches, 0);
    }

    /// All 2³² inputs (about 100 s in release):
    /// `cargo test -p modrc-core --release -- --ignored select_form`.
    #[test]
    #[ignore = "exhaustive over every f32; run on demand"]
    fn select_form_is_libm_tanhf_on_every_f32() {
        let mismatches = (0..=u32::MAX).filter(|&b| !same_bits(f32::from_bits(b))).count();
        assert_eq!(mismatches, 0);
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
