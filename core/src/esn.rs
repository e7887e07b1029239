//! One trained module of the hierarchy: normalisation → reservoir → readout (Fig. 1, Fig. 6).
//!
//! [`Esn::step`] takes the module's raw inputs (distance values, camera blocks, or the S&CM's 20
//! values), normalises them (eq. 5), updates the reservoir (eq. 3) and returns the readout (eq. 2)
//! in the normalised speed unit, feeding it back as `y[k]` next step. A non-finite input is
//! rejected before anything changes; otherwise a step cannot fail.

use crate::definition::{ModuleKind, ReservoirDef};
use crate::normalise::{InputError, ZScore};
use crate::readout::Readout;
use crate::recurrent::{FormError, FromDefinition, Recurrent};
use crate::reservoir::Reservoir;

/// A trained Echo State Network with `I` inputs, `N` neurons, `O` outputs, weights in form `W`.
#[derive(Clone)]
pub struct Esn<const I: usize, const N: usize, const O: usize, W> {
    kind: ModuleKind,
    normaliser: ZScore<I>,
    reservoir: Reservoir<I, N, W>,
    readout: Readout<I, N, O>,
    previous: [f32; O],
    input: [f32; I],
}

impl<const I: usize, const N: usize, const O: usize, W: Recurrent<N>> Esn<I, N, O, W> {
    /// Assembles a module from its parts; the reservoir starts at rest and `y[0] = 0`.
    pub fn from_parts(
        kind: ModuleKind,
        normaliser: ZScore<I>,
        reservoir: Reservoir<I, N, W>,
        readout: Readout<I, N, O>,
    ) -> Self {
        Self { kind, normaliser, reservoir, readout, previous: [0.0; O], input: [0.0; I] }
    }

    /// Which module this is.
    pub fn kind(&self) -> ModuleKind {
        self.kind
    }

    /// The reservoir's definition.
    pub fn definition(&self) -> &ReservoirDef {
        self.reservoir.definition()
    }

    /// The reservoir (its state is what Fig. 9a plots).
    pub fn reservoir(&self) -> &Reservoir<I, N, W> {
        &self.reservoir
    }

    /// The normalisation statistics.
    pub fn normaliser(&self) -> &ZScore<I> {
        &self.normaliser
    }

    /// The readout.
    pub fn readout(&self) -> &Readout<I, N, O> {
        &self.readout
    }

    /// The last output `y[k]` (normalised unit).
    pub fn previous_output(&self) -> &[f32; O] {
        &self.previous
    }

    /// The last normalised input `u[k]`.
    pub fn last_input(&self) -> &[f32; I] {
        &self.input
    }

    /// Back to rest: `x = 0`, `y = 0`.
    pub fn reset(&mut self) {
        self.reservoir.reset();
        self.previous = [0.0; O];
        self.input = [0.0; I];
    }

    /// One step on raw inputs: eq. (5), (3), (2). Returns `y[k+1]` in the normalised unit.
    pub fn step(&mut self, raw: &[f32; I]) -> Result<[f32; O], InputError> {
        let u = self.normaliser.apply(raw)?;
        Ok(self.step_normalised(&u))
    }

    /// One step on already-normalised (finite) inputs.
    pub fn step_normalised(&mut self, u: &[f32; I]) -> [f32; O] {
        self.input = *u;
        self.reservoir.update(u);
        let y = self.readout.output(u, self.reservoir.state(), &self.previous);
        self.previous = y;
        y
    }
}

impl<const I: usize, const N: usize, const O: usize, W: FromDefinition<N>> Esn<I, N, O, W> {
    /// A module whose weights are built from `def`.
    pub fn new(
        kind: ModuleKind,
        def: &ReservoirDef,
        normaliser: ZScore<I>,
        readout: Readout<I, N, O>,
    ) -> Result<Self, FormError> {
        Ok(Self::from_parts(kind, normaliser, Reservoir::new(def)?, readout))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recurrent::SeededF32;

    #[test]
    fn step_normalises_updates_and_feeds_back() {
        let def = ReservoirDef { neurons: 10, inputs: 2, scale: 0.4, ..ReservoirDef::paper_oa(2) };
        let norm = ZScore::new([1.0, 0.0], [2.0, 1.0], 5.0).unwrap();
        let readout = Readout::<2, 10, 1> { w_u: [[1.0, 0.0]], w_x: [[0.0; 10]], w_y: [[0.5]], w_b: [0.25] };
        let mut esn = Esn::<2, 10, 1, SeededF32<10>>::new(ModuleKind::ObstacleAvoidance, &def, norm, readout).unwrap();
        // u = [(3−1)/2, 0] = [1, 0]; y1 = 0.25 + 1 + 0.5·0; y2 = 0.25 + 1 + 0.5·1.25.
        assert_eq!(esn.step(&[3.0, 0.0]).unwrap(), [1.25]);
        assert_eq!(esn.step(&[3.0, 0.0]).unwrap(), [1.875]);
        let before = *esn.reservoir().state();
        assert!(esn.step(&[f32::NAN, 0.0]).is_err());
        assert_eq!(esn.reservoir().state(), &before);
        assert_eq!(esn.previous_output(), &[1.875]);
        esn.reset();
        assert_eq!(esn.reservoir().state(), &[0.0; 10]);
    }

    #[test]
    fn an_overflowing_output_does_not_jam_the_module() {
        // Already-normalised inputs (no clip) and large weights: the sum overflows, ∞ − ∞ = NaN.
        let def = ReservoirDef { neurons: 10, inputs: 2, scale: 0.4, ..ReservoirDef::paper_oa(2) };
        let readout = Readout::<2, 10, 1> { w_u: [[10.0, 10.0]], w_x: [[0.0; 10]], w_y: [[0.5]], w_b: [0.0] };
        let mut esn =
            Esn::<2, 10, 1, SeededF32<10>>::new(ModuleKind::ObstacleAvoidance, &def, ZScore::identity(), readout)
                .unwrap();
        assert_eq!(esn.step(&[3e38, -3e38]).unwrap(), [0.0], "NaN is held at 0");
        assert_eq!(esn.step(&[3e38, 0.0]).unwrap(), [f32::MAX], "+∞ is held at the largest f32");
        // From there on the feedback of 0.5 halves it every step, back to ordinary values.
        let mut previous = f32::MAX;
        for _ in 0..200 {
            let y = esn.step(&[0.0, 0.0]).unwrap()[0];
            assert_eq!(y, 0.5 * previous);
            previous = y;
        }
        assert!(previous < 1.0);
    }
}
