//! The trained linear readout, eq. (2) with the features of eq. (4).
//!
//! `y[k+1] = W_u·u[k] + W_x·x[k+1] + W_y·y[k] + w_b`: inputs, reservoir states, the previous
//! outputs and a bias. In closed loop `y[k]` is the network's own previous output; in training it
//! is the teacher's (teacher forcing). Outputs are in the normalised speed unit (`/ 300`).

use crate::kernel;

/// Readout weights for `I` inputs, `N` neurons and `O` outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Readout<const I: usize, const N: usize, const O: usize> {
    /// Weights on the inputs `u[k]`, one row per output.
    pub w_u: [[f32; I]; O],
    /// Weights on the states `x[k+1]`.
    pub w_x: [[f32; N]; O],
    /// Weights on the previous outputs `y[k]`.
    pub w_y: [[f32; O]; O],
    /// Bias per output.
    pub w_b: [f32; O],
}

impl<const I: usize, const N: usize, const O: usize> Readout<I, N, O> {
    /// The all-zero readout.
    pub const fn zero() -> Self {
        Self { w_u: [[0.0; I]; O], w_x: [[0.0; N]; O], w_y: [[0.0; O]; O], w_b: [0.0; O] }
    }

    /// Eq. (2).
    pub fn output(&self, u: &[f32; I], x: &[f32; N], y_prev: &[f32; O]) -> [f32; O] {
        let mut y = [0.0; O];
        let blocks = kernel::ReadoutBlocks {
            inputs: self.w_u.as_flattened(),
            state: self.w_x.as_flattened(),
            feedback: self.w_y.as_flattened(),
            bias: &self.w_b,
        };
        kernel::readout(blocks, u, x, y_prev, &mut y);
        y
    }

    /// Whether every weight is finite.
    pub fn is_finite(&self) -> bool {
        self.w_u
            .as_flattened()
            .iter()
            .chain(self.w_x.as_flattened())
            .chain(self.w_y.as_flattened())
            .chain(&self.w_b)
            .all(|w| w.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readout_uses_all_four_feature_blocks() {
        let r = Readout::<1, 2, 1> { w_u: [[1.0]], w_x: [[2.0, 3.0]], w_y: [[4.0]], w_b: [0.5] };
        assert_eq!(r.output(&[1.0], &[1.0, 1.0], &[1.0]), [10.5]);
        assert_eq!(r.output(&[0.0], &[0.0, 0.0], &[0.0]), [0.5]);
        assert!(r.is_finite());
        assert!(!Readout::<1, 2, 1> { w_b: [f32::NAN], ..r }.is_finite());
    }
}
