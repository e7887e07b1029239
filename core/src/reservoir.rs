//! The reservoir: leaky-integrator tanh neurons, eq. (3).
//!
//! `x[k+1] = (1−λ)·x[k] + λ·tanh(W·x[k] + W_in·u[k] + b)`, with `W` in any [`Recurrent`] form
//! and `W_in`, `b` generated once from the definition (`W_in` entries are `c·v`, `c ∈ {−1,0,1}`).
//! After construction, [`Reservoir::update`] never panics; states stay in `[−1, 1]`.

use crate::definition::{ReservoirDef, WeightScheme};
use crate::kernel;
use crate::normalise::limit;
use crate::recurrent::{FormError, FromDefinition, Recurrent};

/// Checks `def` for a reservoir of `I` inputs and `N` neurons whose weights implement `scheme`
/// (shared by every reservoir type). The weight arrays themselves are generated in place by the
/// constructors: returning them from a helper would put another copy on the stack, which the
/// firmware's boot budget cannot afford.
pub(crate) fn check_definition<const I: usize, const N: usize>(
    def: &ReservoirDef,
    scheme: WeightScheme,
) -> Result<(), FormError> {
    def.validate()?;
    def.check_sizes(N, I)?;
    if def.scheme != scheme {
        return Err(FormError::WrongScheme { expected: scheme, found: def.scheme });
    }
    Ok(())
}

/// An `N`-neuron reservoir driven by `I` inputs, its recurrent weights in form `W`.
#[derive(Clone)]
pub struct Reservoir<const I: usize, const N: usize, W> {
    def: ReservoirDef,
    weights: W,
    input_codes: [[i8; I]; N],
    bias: [f32; N],
    state: [f32; N],
    pre: [f32; N],
}

impl<const I: usize, const N: usize, W: Recurrent<N>> Reservoir<I, N, W> {
    /// A reservoir at rest (`x = 0`) with the given recurrent weights, which must have been built
    /// from `def`. Checked are the scheme and the sizes; that the weights come from `def`'s seed
    /// and scale is the caller's promise (a stored form does not record its seed).
    pub fn with_weights(def: &ReservoirDef, weights: W) -> Result<Self, FormError> {
        check_definition::<I, N>(def, W::SCHEME)?;
        let input_codes = core::array::from_fn(|i| core::array::from_fn(|j| def.input_code(i as u32, j as u32)));
        let bias = core::array::from_fn(|i| def.bias_weight(i as u32));
        Ok(Self { def: *def, weights, input_codes, bias, state: [0.0; N], pre: [0.0; N] })
    }

    /// The definition.
    pub fn definition(&self) -> &ReservoirDef {
        &self.def
    }

    /// The current state `x[k]`.
    pub fn state(&self) -> &[f32; N] {
        &self.state
    }

    /// Returns to rest (`x = 0`).
    pub fn reset(&mut self) {
        self.state = [0.0; N];
    }

    /// Sets the state (e.g. to continue a run); values are clamped to `[−1, 1]`, NaN becomes 0.
    pub fn set_state(&mut self, state: &[f32; N]) {
        for (x, &v) in self.state.iter_mut().zip(state) {
            *x = limit(v, 1.0);
        }
    }

    /// One step of eq. (3) with normalised input `u[k]` (the caller checks it is finite).
    pub fn update(&mut self, u: &[f32; I]) {
        self.weights.product(&self.state, &mut self.pre);
        kernel::add_input_and_bias(
            self.input_codes.as_flattened(),
            self.def.input_magnitude,
            &self.bias,
            u,
            &mut self.pre,
        );
        kernel::leaky_update(self.def.leak_rate, &self.pre, &mut self.state);
    }
}

impl<const I: usize, const N: usize, W: FromDefinition<N>> Reservoir<I, N, W> {
    /// A reservoir at rest whose weights are built from `def`.
    pub fn new(def: &ReservoirDef) -> Result<Self, FormError> {
        Self::with_weights(def, W::from_definition(def)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recurrent::{DenseF32, SeededF32};

    #[test]
    fn first_step_from_rest_is_input_and_bias_only() {
        let def = ReservoirDef {
            neurons: 16,
            inputs: 3,
            scale: 0.5,
            bias_fraction: 1.0,
            bias_value: 0.05,
            ..ReservoirDef::paper_oa(4)
        };
        let mut r = Reservoir::<3, 16, SeededF32<16>>::new(&def).unwrap();
        let u = [1.0, -2.0, 0.5];
        r.update(&u);
        for i in 0..16 {
            let mut s = 0.0f32;
            for (j, &uj) in u.iter().enumerate() {
                s += (f32::from(def.input_code(i as u32, j as u32)) * 0.1) * uj;
            }
            let expected = 0.5 * crate::activation::tanh((0.0 + s) + 0.05);
            assert_eq!(r.state()[i], expected, "neuron {i}");
        }
    }

    #[test]
    fn dense_and_seeded_reservoirs_agree_over_many_steps() {
        let def = ReservoirDef { neurons: 24, inputs: 2, scale: 0.3, ..ReservoirDef::paper_scm(8) };
        let mut a = Reservoir::<2, 24, DenseF32<24>>::new(&def).unwrap();
        let mut b = Reservoir::<2, 24, SeededF32<24>>::new(&def).unwrap();
        for k in 0..50 {
            let u = [libm::sinf(k as f32 * 0.3), if k % 7 == 0 { 3.0 } else { -0.5 }];
            a.update(&u);
            b.update(&u);
            assert_eq!(a.state().map(f32::to_bits), b.state().map(f32::to_bits));
        }
    }

    #[test]
    fn construction_checks_sizes() {
        let def = ReservoirDef::paper_oa(0);
        assert!(Reservoir::<8, 299, SeededF32<299>>::new(&def).is_err());
        assert!(
            Reservoir::<7, 300, SeededF32<300>>::with_weights(&def, SeededF32::from_definition(&def).unwrap()).is_err()
        );
    }
}
