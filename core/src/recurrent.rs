//! The three forms of the recurrent weights `W_r^r` behind one trait, statically sized.
//!
//! | form | stores | scheme |
//! |---|---|---|
//! | [`DenseF32`] | `N·N` f32 in row panels, each column by column (the host's fast path) | [`WeightScheme::NormalF32`] |
//! | [`SparseF32`] | `N·K` (index, weight), fixed in-degree `K` | [`WeightScheme::NormalF32`] |
//! | [`SeededF32`] | nothing: regenerated from `(seed, row, column)` | [`WeightScheme::NormalF32`] |
//! | [`DenseQ15`] | `N·N` i16, row-major | [`WeightScheme::UniformQ15`] |
//! | [`SeededQ15`] | nothing: one LCG step per two weights | [`WeightScheme::UniformQ15`] |
//!
//! Forms of the same scheme built from the same definition give bit-identical products (see
//! [`crate::kernel`] for the summation order). Building checks the definition's scheme and size;
//! after that, [`Recurrent::product`] cannot fail or panic.

use core::fmt;

use bytemuck::Zeroable;

use crate::definition::{DefinitionError, ReservoirDef, WeightScheme};
use crate::kernel;

/// A form of the recurrent weights of an `N`-neuron reservoir.
pub trait Recurrent<const N: usize> {
    /// The scheme the form implements.
    const SCHEME: WeightScheme;

    /// The recurrent term `rec_i = scale · Σ_j W_ij·x_j` for every neuron.
    fn product(&self, x: &[f32; N], out: &mut [f32; N]);
}

impl<const N: usize, T: Recurrent<N> + ?Sized> Recurrent<N> for &T {
    const SCHEME: WeightScheme = T::SCHEME;

    #[inline]
    fn product(&self, x: &[f32; N], out: &mut [f32; N]) {
        (**self).product(x, out)
    }
}

/// A form that can be built from a definition by value (small `N`, or forms that store nothing).
pub trait FromDefinition<const N: usize>: Recurrent<N> + Sized {
    /// Builds the form for `def`, checking scheme and size.
    fn from_definition(def: &ReservoirDef) -> Result<Self, FormError>;
}

/// Why a form cannot be built from a definition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum FormError {
    /// The definition itself is invalid.
    Definition(DefinitionError),
    /// The form implements another scheme.
    WrongScheme {
        /// The form's scheme.
        expected: WeightScheme,
        /// The definition's scheme.
        found: WeightScheme,
    },
    /// A row has more connections than the sparse form's in-degree `K`.
    InDegreeExceeded {
        /// The row.
        row: u32,
        /// Its number of connections.
        connections: u32,
        /// The capacity `K`.
        capacity: u32,
    },
}

impl fmt::Display for FormError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Definition(e) => e.fmt(f),
            Self::WrongScheme { expected, found } => {
                write!(f, "reservoir form implements {expected:?}, definition uses {found:?}")
            }
            Self::InDegreeExceeded { row, connections, capacity } => {
                write!(f, "sparse reservoir: row {row} has {connections} connections, in-degree capacity is {capacity}")
            }
        }
    }
}

impl core::error::Error for FormError {}

impl From<DefinitionError> for FormError {
    fn from(e: DefinitionError) -> Self {
        Self::Definition(e)
    }
}

fn check(def: &ReservoirDef, n: usize, scheme: WeightScheme) -> Result<(), FormError> {
    def.validate()?;
    if def.neurons as usize != n {
        return Err(
            DefinitionError::SizeMismatch { dimension: "neurons", expected: n as u32, found: def.neurons }.into()
        );
    }
    if def.scheme != scheme {
        return Err(FormError::WrongScheme { expected: scheme, found: def.scheme });
    }
    Ok(())
}

/// Dense stored f32 weights in the panel layout of [`kernel::panels`]: blocks of
/// [`kernel::PANEL_ROWS`] rows, each stored column by column, so the product keeps a panel's
/// accumulators in registers, streams the weights once and vectorises across rows while each row
/// is still summed in column order.
#[derive(Clone, Zeroable)]
#[repr(C)]
pub struct DenseF32<const N: usize> {
    pub(crate) scale: f32,
    /// `N·N` weights in panel layout (not `[row][column]`; see [`kernel::panel_index`]).
    pub(crate) weights: [[f32; N]; N],
}

impl<const N: usize> DenseF32<N> {
    /// Materialises the weights of `def` in place (use on a zeroed heap allocation for large `N`).
    pub fn fill(&mut self, def: &ReservoirDef) -> Result<(), FormError> {
        check(def, N, WeightScheme::NormalF32)?;
        self.scale = def.scale;
        let mut slots = self.weights.as_flattened_mut().iter_mut();
        for (first, height) in kernel::panels(N) {
            for j in 0..N {
                for (r, w) in (&mut slots).take(height).enumerate() {
                    *w = def.recurrent_raw((first + r) as u32, j as u32);
                }
            }
        }
        Ok(())
    }

    /// The raw (unscaled) weight `W_ij`.
    pub fn raw(&self, row: usize, column: usize) -> Option<f32> {
        self.weights.as_flattened().get(kernel::panel_index(N, row, column)?).copied()
    }

    /// The scale factor applied to every row sum.
    pub fn scale(&self) -> f32 {
        self.scale
    }
}

impl<const N: usize> Recurrent<N> for DenseF32<N> {
    const SCHEME: WeightScheme = WeightScheme::NormalF32;

    fn product(&self, x: &[f32; N], out: &mut [f32; N]) {
        kernel::dense_f32_product(self.weights.as_flattened(), self.scale, x, out);
    }
}

impl<const N: usize> FromDefinition<N> for DenseF32<N> {
    fn from_definition(def: &ReservoirDef) -> Result<Self, FormError> {
        let mut form = Self::zeroed();
        form.fill(def)?;
        Ok(form)
    }
}

/// Sparse stored f32 weights with fixed in-degree `K` (rows padded with zero weights).
#[derive(Clone, Zeroable)]
#[repr(C)]
pub struct SparseF32<const N: usize, const K: usize> {
    pub(crate) scale: f32,
    pub(crate) indices: [[u16; K]; N],
    pub(crate) weights: [[f32; K]; N],
}

impl<const N: usize, const K: usize> SparseF32<N, K> {
    const FITS_U16: () = assert!(N <= u16::MAX as usize + 1, "sparse indices are u16");

    /// Materialises the kept connections of `def` in place.
    pub fn fill(&mut self, def: &ReservoirDef) -> Result<(), FormError> {
        let () = Self::FITS_U16;
        check(def, N, WeightScheme::NormalF32)?;
        self.scale = def.scale;
        for (i, (idx, w)) in self.indices.iter_mut().zip(self.weights.iter_mut()).enumerate() {
            idx.fill(0);
            w.fill(0.0);
            let mut count = 0usize;
            for j in 0..N {
                let value = def.recurrent_raw(i as u32, j as u32);
                if value == 0.0 {
                    continue;
                }
                match (idx.get_mut(count), w.get_mut(count)) {
                    (Some(slot_i), Some(slot_w)) => {
                        *slot_i = j as u16;
                        *slot_w = value;
                    }
                    _ => {
                        let connections = (0..N).filter(|&j| def.recurrent_raw(i as u32, j as u32) != 0.0).count();
                        return Err(FormError::InDegreeExceeded {
                            row: i as u32,
                            connections: connections as u32,
                            capacity: K as u32,
                        });
                    }
                }
                count += 1;
            }
        }
        Ok(())
    }
}

impl<const N: usize, const K: usize> Recurrent<N> for SparseF32<N, K> {
    const SCHEME: WeightScheme = WeightScheme::NormalF32;

    fn product(&self, x: &[f32; N], out: &mut [f32; N]) {
        kernel::sparse_f32_product(self.indices.as_flattened(), self.weights.as_flattened(), K, self.scale, x, out);
    }
}

impl<const N: usize, const K: usize> FromDefinition<N> for SparseF32<N, K> {
    fn from_definition(def: &ReservoirDef) -> Result<Self, FormError> {
        let mut form = Self::zeroed();
        form.fill(def)?;
        Ok(form)
    }
}

/// Seeded f32 weights: nothing stored, every weight regenerated on each product.
#[derive(Clone, Copy, Debug)]
pub struct SeededF32<const N: usize> {
    pub(crate) def: ReservoirDef,
}

impl<const N: usize> Recurrent<N> for SeededF32<N> {
    const SCHEME: WeightScheme = WeightScheme::NormalF32;

    fn product(&self, x: &[f32; N], out: &mut [f32; N]) {
        kernel::seeded_f32_product(&self.def, x, out);
    }
}

impl<const N: usize> FromDefinition<N> for SeededF32<N> {
    fn from_definition(def: &ReservoirDef) -> Result<Self, FormError> {
        check(def, N, WeightScheme::NormalF32)?;
        Ok(Self { def: *def })
    }
}

/// Dense stored Q15 weights, row-major (the host's fast path for the microcontroller scheme).
#[derive(Clone, Zeroable)]
#[repr(C)]
pub struct DenseQ15<const N: usize> {
    pub(crate) scale: f32,
    pub(crate) rows: [[i16; N]; N],
}

impl<const N: usize> DenseQ15<N> {
    /// Materialises the weights of `def` in place.
    pub fn fill(&mut self, def: &ReservoirDef) -> Result<(), FormError> {
        check(def, N, WeightScheme::UniformQ15)?;
        self.scale = def.scale;
        for (i, row) in self.rows.iter_mut().enumerate() {
            crate::rng::RowLcg::for_row(def.seed, i as u32).fill(row);
        }
        Ok(())
    }
}

impl<const N: usize> Recurrent<N> for DenseQ15<N> {
    const SCHEME: WeightScheme = WeightScheme::UniformQ15;

    fn product(&self, x: &[f32; N], out: &mut [f32; N]) {
        let mut q = [0i16; N];
        kernel::quantise_states(x, &mut q);
        kernel::dense_q15_product(self.rows.as_flattened(), self.scale, &q, out);
    }
}

impl<const N: usize> FromDefinition<N> for DenseQ15<N> {
    fn from_definition(def: &ReservoirDef) -> Result<Self, FormError> {
        let mut form = Self::zeroed();
        form.fill(def)?;
        Ok(form)
    }
}

/// Seeded Q15 weights: nothing stored; the microcontroller's default form.
#[derive(Clone, Copy, Debug)]
pub struct SeededQ15<const N: usize> {
    pub(crate) def: ReservoirDef,
}

impl<const N: usize> Recurrent<N> for SeededQ15<N> {
    const SCHEME: WeightScheme = WeightScheme::UniformQ15;

    fn product(&self, x: &[f32; N], out: &mut [f32; N]) {
        let mut q = [0i16; N];
        kernel::quantise_states(x, &mut q);
        kernel::seeded_q15_product(&self.def, &q, out);
    }
}

impl<const N: usize> FromDefinition<N> for SeededQ15<N> {
    fn from_definition(def: &ReservoirDef) -> Result<Self, FormError> {
        check(def, N, WeightScheme::UniformQ15)?;
        Ok(Self { def: *def })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn def(seed: u64) -> ReservoirDef {
        ReservoirDef { neurons: 40, scale: 0.13, ..ReservoirDef::paper_gs(seed) }
    }

    fn input(seed: u32) -> [f32; 40] {
        core::array::from_fn(|i| {
            crate::rng::unit_f32(crate::rng::hash(seed as u64, crate::rng::Stream::Bias, i as u32, 9) as u32) * 2.0
                - 1.0
        })
    }

    #[test]
    fn f32_forms_agree_bit_for_bit() {
        for seed in 0..5 {
            let d = def(seed);
            let dense = DenseF32::<40>::from_definition(&d).unwrap();
            let sparse = SparseF32::<40, 40>::from_definition(&d).unwrap();
            let seeded = SeededF32::<40>::from_definition(&d).unwrap();
            let x = input(seed as u32);
            let (mut a, mut b, mut c) = ([0.0; 40], [0.0; 40], [0.0; 40]);
            dense.product(&x, &mut a);
            sparse.product(&x, &mut b);
            seeded.product(&x, &mut c);
            assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits));
            assert_eq!(a.map(f32::to_bits), c.map(f32::to_bits));
        }
    }

    #[test]
    fn q15_forms_agree_bit_for_bit() {
        let d = def(3).with_q15();
        let d = ReservoirDef { scale: 0.2, ..d };
        let dense = DenseQ15::<40>::from_definition(&d).unwrap();
        let seeded = SeededQ15::<40>::from_definition(&d).unwrap();
        let x = input(1);
        let (mut a, mut b) = ([0.0; 40], [0.0; 40]);
        dense.product(&x, &mut a);
        seeded.product(&x, &mut b);
        assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits));
        assert!(a.iter().any(|&v| v != 0.0));
        for i in 0..40 {
            assert_eq!(dense.rows[i][7], d.recurrent_q15(i as u32, 7));
        }
    }

    #[test]
    fn building_checks_scheme_size_and_capacity() {
        let d = def(1);
        assert!(matches!(SeededQ15::<40>::from_definition(&d), Err(FormError::WrongScheme { .. })));
        assert!(matches!(
            SeededF32::<41>::from_definition(&d),
            Err(FormError::Definition(DefinitionError::SizeMismatch { dimension: "neurons", .. }))
        ));
        assert!(matches!(
            SparseF32::<40, 10>::from_definition(&d),
            Err(FormError::InDegreeExceeded { capacity: 10, .. })
        ));
    }
}
