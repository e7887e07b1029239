//! The spectral radius of the recurrent matrix and the scale that sets it (§II).
//!
//! The raw matrix `W_ij = ReservoirDef::recurrent_value(i, j)` is materialised in f64 and its
//! eigenvalues computed with nalgebra's real Schur decomposition (Hessenberg reduction + Francis
//! QR) under an iteration bound, so a matrix it cannot converge on is an error rather than a hang;
//! the spectral radius is the largest `|λ|`. At the paper's largest size (N = 1200) this takes
//! seconds to tens of seconds on one core (nalgebra's dense eigensolver is unblocked, and the
//! bounded form also accumulates the orthogonal factor, ≈ 1.7× the unbounded eigenvalues-only
//! call, with the same eigenvalues bit for bit); it runs once per raw matrix in
//! a process (the trainings of one reservoir share it, see [`with_scale`]) and the result is
//! stored in the blob. A power iteration in the tests cross-checks it. The definition's `scale`
//! becomes `spectral_radius / ρ(W_raw)`, so the matrix the core applies, `scale · W_raw`, has
//! exactly the requested radius (up to f32 rounding of `scale`).

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use modrc_core::ReservoirDef;
use nalgebra::DMatrix;

use crate::error::ToolError;

/// The raw (unscaled) recurrent matrix of `def`, row-major semantics (`m[(i, j)] = W_ij`).
pub fn raw_matrix(def: &ReservoirDef) -> DMatrix<f64> {
    let n = def.neurons as usize;
    DMatrix::from_fn(n, n, |i, j| f64::from(def.recurrent_value(i as u32, j as u32)))
}

/// Iterations of the Schur decomposition allowed per row before it counts as not converging
/// (LAPACK's `dhseqr` allows 30; the total is `30 · max(n, 10)`).
const SCHUR_ITERATIONS_PER_ROW: usize = 30;

/// Largest absolute eigenvalue of a square matrix (real Schur decomposition); 0 for a zero
/// matrix, an error when the decomposition does not converge.
pub fn spectral_radius(m: &DMatrix<f64>) -> Result<f64, ToolError> {
    if m.nrows() != m.ncols() || m.nrows() == 0 {
        return Err(ToolError::Spectral(format!("matrix is {}×{}, not square and non-empty", m.nrows(), m.ncols())));
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(ToolError::Spectral("the matrix holds a non-finite value".into()));
    }
    // nalgebra's Schur iteration divides by the largest |entry| (NaN for a zero matrix) and has
    // no exceptional shifts, so a zero or very sparse matrix can make it loop forever.
    if m.iter().all(|&v| v == 0.0) {
        return Ok(0.0);
    }
    // `try_new` bounds the iterations; its quasi-triangular factor is bit-identical to the one
    // `complex_eigenvalues` computes (the orthogonal factor it also accumulates never feeds back).
    let n = m.nrows();
    let max_iterations = SCHUR_ITERATIONS_PER_ROW * n.max(10);
    let schur = nalgebra::Schur::try_new(m.clone(), f64::EPSILON, max_iterations).ok_or_else(|| {
        ToolError::Spectral(format!(
            "the eigensolver did not converge within {max_iterations} iterations (a very sparse matrix? raise \
             --connection-fraction)"
        ))
    })?;
    let radius = schur.complex_eigenvalues().iter().map(|z| libm::hypot(z.re, z.im)).fold(0.0f64, f64::max);
    if radius.is_finite() {
        Ok(radius)
    } else {
        Err(ToolError::Spectral("eigenvalues are not finite".into()))
    }
}

/// Computes `scale = spectral_radius / ρ(W_raw)` and returns `def` with it filled in.
///
/// `ρ(W_raw)` is computed once per process for each raw matrix ([`raw_radius`]), so retraining a
/// reservoir (a DAgger round, another S&CM variant over it) does not run the eigensolver again.
pub fn with_scale(def: &ReservoirDef) -> Result<(ReservoirDef, f64), ToolError> {
    let rho = raw_radius(def)?;
    if rho <= 0.0 {
        return Err(ToolError::Spectral(
            "the raw recurrent matrix has spectral radius 0 (too few connections: raise --connection-fraction)".into(),
        ));
    }
    let scale = (f64::from(def.spectral_radius) / rho) as f32;
    Ok((ReservoirDef { scale, ..*def }, rho))
}

/// What a raw matrix depends on: seed, size, weight scheme and connection fraction (its bits).
type MatrixKey = (u64, u32, u8, u32);

/// `ρ(W_raw)` of `def`, memoised: the first caller for a raw matrix computes it, later ones (and
/// concurrent ones, which wait) get the same `f64`. A pure function of the key, so the bits do
/// not depend on which training asks first.
pub fn raw_radius(def: &ReservoirDef) -> Result<f64, ToolError> {
    type Slot = Arc<OnceLock<Result<f64, String>>>;
    static RADII: OnceLock<Mutex<HashMap<MatrixKey, Slot>>> = OnceLock::new();
    let key = (def.seed, def.neurons, def.scheme as u8, def.connection_fraction.to_bits());
    let slot = {
        let mut radii = RADII.get_or_init(Mutex::default).lock().unwrap_or_else(PoisonError::into_inner);
        Arc::clone(radii.entry(key).or_default())
    };
    let radius = slot.get_or_init(|| {
        spectral_radius(&raw_matrix(def)).map_err(|e| match e {
            ToolError::Spectral(message) => message,
            other => other.to_string(),
        })
    });
    radius.clone().map_err(ToolError::Spectral)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest |eigenvalue| estimated by power iteration on `Wᵀ W`-free iterates (a cross-check only:
    /// for a non-normal matrix it converges to ρ slowly; the stored scale never comes from here).
    fn power_iteration_radius(m: &DMatrix<f64>, iterations: usize) -> f64 {
        let n = m.nrows();
        let mut v = nalgebra::DVector::from_fn(n, |i, _| 1.0 + (i % 7) as f64 * 0.1);
        let mut estimate = 0.0;
        let mut log_growth = 0.0;
        for k in 0..iterations {
            let w = m * &v;
            let norm = w.norm();
            if norm == 0.0 {
                return 0.0;
            }
            // Geometric mean of the growth over the second half of the iterations.
            if k >= iterations / 2 {
                log_growth += libm::log(norm);
                estimate = libm::exp(log_growth / (k + 1 - iterations / 2) as f64);
            }
            v = w / norm;
        }
        estimate
    }

    #[test]
    fn known_spectrum() {
        // Block-diagonal with a rotation block (eigenvalues 0.5 ± 2i, |λ| = √4.25) and a real 1.5,
        // conjugated by an invertible upper-triangular similarity so the matrix is not normal.
        let d = DMatrix::from_row_slice(3, 3, &[0.5, -2.0, 0.0, 2.0, 0.5, 0.0, 0.0, 0.0, 1.5]);
        let s = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, -1.0, 0.0, 1.0, 3.0, 0.0, 0.0, 2.0]);
        let s_inv = s.clone().try_inverse().unwrap();
        let m = &s * d * s_inv;
        let rho = spectral_radius(&m).unwrap();
        assert!((rho - 4.25f64.sqrt()).abs() < 1e-12, "{rho}");
        let diag = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![0.3, -0.9, 0.1]));
        assert!((spectral_radius(&diag).unwrap() - 0.9).abs() < 1e-15);
    }

    #[test]
    fn the_memoised_radius_is_the_eigensolvers_and_follows_every_part_of_the_matrix() {
        let def = ReservoirDef { neurons: 60, ..ReservoirDef::paper_oa(11) };
        let direct = spectral_radius(&raw_matrix(&def)).unwrap();
        assert_eq!(raw_radius(&def).unwrap().to_bits(), direct.to_bits());
        assert_eq!(raw_radius(&def).unwrap().to_bits(), direct.to_bits());
        // Parts the raw matrix does not depend on share the entry; each part it does has its own.
        let same = ReservoirDef { leak_rate: 0.3, inputs: 20, spectral_radius: 0.5, ..def };
        assert_eq!(raw_radius(&same).unwrap().to_bits(), direct.to_bits());
        for other in [
            ReservoirDef { seed: 12, ..def },
            ReservoirDef { neurons: 61, ..def },
            def.with_q15(),
            ReservoirDef { connection_fraction: def.connection_fraction / 2.0, ..def },
        ] {
            let radius = raw_radius(&other).unwrap();
            assert_eq!(radius.to_bits(), spectral_radius(&raw_matrix(&other)).unwrap().to_bits());
            assert_ne!(radius.to_bits(), direct.to_bits());
        }
    }

    #[test]
    fn scaled_matrix_has_the_requested_radius_and_power_iteration_agrees() {
        for def in [
            ReservoirDef { neurons: 120, ..ReservoirDef::paper_oa(5) },
            ReservoirDef { neurons: 120, ..ReservoirDef::paper_gs(5).with_q15() },
        ] {
            let (scaled, rho) = with_scale(&def).unwrap();
            let m = raw_matrix(&scaled) * f64::from(scaled.scale);
            let after = spectral_radius(&m).unwrap();
            assert!((after - 0.9).abs() < 1e-6, "{after}");
            // Random N(0,1) matrices with fraction p: ρ ≈ √(N·p·σ²) (circular law).
            let p = f64::from(def.connection_fraction);
            let sigma2 = if def.scheme == modrc_core::WeightScheme::NormalF32 { 1.0 } else { 1.0 / 3.0 };
            let circular = (120.0 * p * sigma2).sqrt();
            assert!((rho / circular - 1.0).abs() < 0.15, "{rho} vs {circular}");
            let power = power_iteration_radius(&raw_matrix(&def), 2000);
            assert!((power / rho - 1.0).abs() < 0.05, "{power} vs {rho}");
        }
    }

    #[test]
    fn the_bounded_decomposition_gives_the_unbounded_ones_bits() {
        for def in [
            ReservoirDef { neurons: 90, ..ReservoirDef::paper_oa(3) },
            ReservoirDef { neurons: 150, ..ReservoirDef::paper_gs(4).with_q15() },
            ReservoirDef { neurons: 200, ..ReservoirDef::paper_scm(2) },
        ] {
            let m = raw_matrix(&def);
            let unbounded = m.complex_eigenvalues().iter().map(|z| libm::hypot(z.re, z.im)).fold(0.0f64, f64::max);
            assert_eq!(spectral_radius(&m).unwrap().to_bits(), unbounded.to_bits());
        }
    }

    #[test]
    fn a_zero_or_very_sparse_matrix_ends_instead_of_looping() {
        assert_eq!(spectral_radius(&DMatrix::zeros(5, 5)).unwrap(), 0.0);
        let none = ReservoirDef { neurons: 50, connection_fraction: 0.0, ..ReservoirDef::paper_oa(1) };
        let e = with_scale(&none).unwrap_err().to_string();
        assert!(e.contains("spectral radius 0") && e.contains("--connection-fraction"), "{e}");
        // This one made the unbounded iteration spin forever (a few nonzero entries, none
        // converging without an exceptional shift).
        let sparse = ReservoirDef { neurons: 50, connection_fraction: 0.005, ..ReservoirDef::paper_oa(1) };
        match spectral_radius(&raw_matrix(&sparse)) {
            Ok(rho) => assert!(rho.is_finite()),
            Err(e) => assert!(e.to_string().contains("did not converge"), "{e}"),
        }
    }

    #[test]
    fn rejects_non_square() {
        assert!(spectral_radius(&DMatrix::zeros(2, 3)).is_err());
    }
}
