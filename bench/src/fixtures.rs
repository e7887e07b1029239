//! Paper-size networks and inputs for the benchmarks, all from fixed seeds.
//!
//! The spectral-radius scale is set from the circular law (`ρ ≈ σ·√(N·p)` for i.i.d. weights of
//! variance `σ²` kept with probability `p`) instead of an eigensolver: the speed of a step does not
//! depend on it, and the states stay in the same regime as a trained network's.

use bytemuck::Zeroable;
use modrc_core::batch::LockstepRecurrent;
use modrc_core::normalise::ZScore;
use modrc_core::readout::Readout;
use modrc_core::recurrent::{DenseF32, DenseQ15, FormError};
use modrc_core::rng::SplitMix64;
use modrc_core::{Esn, Hierarchy, ModuleKind, ReservoirDef, WeightScheme};

/// Seed of every benchmark network.
pub const SEED: u64 = 2024;

/// The paper's definition for `kind` with a circular-law scale.
pub fn paper_def(kind: ModuleKind) -> ReservoirDef {
    with_circular_scale(ReservoirDef::paper(kind, SEED))
}

/// The same in the microcontroller scheme ([`WeightScheme::UniformQ15`]).
pub fn paper_def_q15(kind: ModuleKind) -> ReservoirDef {
    with_circular_scale(ReservoirDef::paper(kind, SEED).with_q15())
}

/// `def` with `scale` such that the spectral radius is about `def.spectral_radius`.
pub fn with_circular_scale(def: ReservoirDef) -> ReservoirDef {
    let n = def.neurons as f32;
    // N(0, 1) has variance 1; uniform on [−1, 1) (Q15 / 32768) has variance 1/3.
    let variance = match def.scheme {
        WeightScheme::NormalF32 => 1.0,
        WeightScheme::UniformQ15 => 1.0 / 3.0,
    };
    let radius = (variance * n * def.connection_fraction).sqrt();
    ReservoirDef { scale: def.spectral_radius / radius, ..def }
}

/// Dense f32 weights of `def`, filled in place on the heap (the 1200-neuron form is 5.76 MB).
pub fn dense_f32<const N: usize>(def: &ReservoirDef) -> Result<Box<DenseF32<N>>, FormError> {
    let mut form: Box<DenseF32<N>> = bytemuck::zeroed_box();
    form.fill(def)?;
    Ok(form)
}

/// Dense Q15 weights of `def`, on the heap.
pub fn dense_q15<const N: usize>(def: &ReservoirDef) -> Result<Box<DenseQ15<N>>, FormError> {
    let mut form: Box<DenseQ15<N>> = bytemuck::zeroed_box();
    form.fill(def)?;
    Ok(form)
}

/// Uniform values in `[lo, hi)` from `rng`.
fn uniform(rng: &mut SplitMix64, lo: f32, hi: f32) -> f32 {
    lo + (hi - lo) * rng.next_unit()
}

/// A readout with small seeded weights (what a trained one looks like in magnitude).
pub fn readout<const I: usize, const N: usize>(seed: u64) -> Readout<I, N, 2> {
    let mut rng = SplitMix64::new(seed);
    let mut r = Readout::<I, N, 2>::zero();
    for w in r.w_u.as_flattened_mut().iter_mut().chain(r.w_x.as_flattened_mut()) {
        *w = 0.02 * rng.next_normal();
    }
    r.w_y = [[0.5, 0.0], [0.0, 0.5]];
    r
}

/// Normalisation of the module's raw inputs: distances 0…255, camera blocks 0/1, S&CM mixed.
pub fn normaliser<const I: usize>(kind: ModuleKind) -> ZScore<I> {
    let (mean, deviation) = match kind {
        ModuleKind::ObstacleAvoidance => (40.0, 60.0),
        ModuleKind::GoalSeeking => (0.2, 0.4),
        ModuleKind::SwitchCombination => (10.0, 30.0),
    };
    ZScore::new([mean; I], [deviation; I], modrc_core::normalise::DEFAULT_CLIP).unwrap_or_else(|_| ZScore::identity())
}

/// A paper-size module sharing `weights` (pass `&*boxed` for the heap forms).
pub fn module<const I: usize, const N: usize, W: LockstepRecurrent<N>>(
    kind: ModuleKind,
    def: &ReservoirDef,
    weights: W,
) -> Result<Esn<I, N, 2, W>, FormError> {
    let reservoir = modrc_core::reservoir::Reservoir::with_weights(def, weights)?;
    Ok(Esn::from_parts(kind, normaliser(kind), reservoir, readout(def.seed ^ kind as u64)))
}

/// The paper-size hierarchy's definitions (OA 300, GS 800, S&CM 1200) and dense weights, on the
/// heap; [`modules`](Self::modules) and [`hierarchy`](Self::hierarchy) borrow them.
pub struct PaperWeights<WO, WG, WS> {
    /// OA, GS and S&CM definitions.
    pub defs: [ReservoirDef; 3],
    /// OA weights.
    pub oa: Box<WO>,
    /// GS weights.
    pub gs: Box<WG>,
    /// S&CM weights.
    pub scm: Box<WS>,
}

/// The hierarchy's three definitions (OA, GS, S&CM): [`paper_def`], or [`paper_def_q15`] with `q15`.
pub fn paper_defs(q15: bool) -> [ReservoirDef; 3] {
    let kinds = [ModuleKind::ObstacleAvoidance, ModuleKind::GoalSeeking, ModuleKind::SwitchCombination];
    kinds.map(if q15 { paper_def_q15 } else { paper_def })
}

impl PaperWeights<DenseF32<300>, DenseF32<800>, DenseF32<1200>> {
    /// The paper's N(0, 1) definitions in the dense f32 form.
    pub fn dense_f32() -> Result<Self, FormError> {
        let defs = paper_defs(false);
        Ok(Self { oa: dense_f32(&defs[0])?, gs: dense_f32(&defs[1])?, scm: dense_f32(&defs[2])?, defs })
    }
}

impl PaperWeights<DenseQ15<300>, DenseQ15<800>, DenseQ15<1200>> {
    /// The UniformQ15 definitions in the dense Q15 form.
    pub fn dense_q15() -> Result<Self, FormError> {
        let defs = paper_defs(true);
        Ok(Self { oa: dense_q15(&defs[0])?, gs: dense_q15(&defs[1])?, scm: dense_q15(&defs[2])?, defs })
    }
}

/// The three paper-size modules over borrowed weights.
pub type PaperModules<'w, WO, WG, WS> = (Esn<8, 300, 2, &'w WO>, Esn<8, 800, 2, &'w WG>, Esn<20, 1200, 2, &'w WS>);

impl<WO, WG, WS> PaperWeights<WO, WG, WS>
where
    for<'w> &'w WO: LockstepRecurrent<300>,
    for<'w> &'w WG: LockstepRecurrent<800>,
    for<'w> &'w WS: LockstepRecurrent<1200>,
{
    /// OA, GS and S&CM modules ([`module`]) sharing these weights.
    pub fn modules(&self) -> Result<PaperModules<'_, WO, WG, WS>, FormError> {
        let [oa, gs, scm] = &self.defs;
        Ok((
            module(ModuleKind::ObstacleAvoidance, oa, &*self.oa)?,
            module(ModuleKind::GoalSeeking, gs, &*self.gs)?,
            module(ModuleKind::SwitchCombination, scm, &*self.scm)?,
        ))
    }

    /// The hierarchy of [`modules`](Self::modules).
    #[allow(clippy::type_complexity)]
    pub fn hierarchy(&self) -> Result<Hierarchy<300, 800, 1200, &WO, &WG, &WS>, FormError> {
        let (oa, gs, scm) = self.modules()?;
        Ok(Hierarchy::new(oa, gs, scm))
    }
}

/// `steps` raw input vectors of `I` channels for a module of `kind` (seeded).
pub fn raw_inputs<const I: usize>(kind: ModuleKind, steps: usize, seed: u64) -> Vec<[f32; I]> {
    let mut rng = SplitMix64::new(seed);
    (0..steps)
        .map(|_| {
            core::array::from_fn(|_| match kind {
                ModuleKind::ObstacleAvoidance => uniform(&mut rng, 0.0, 255.0),
                ModuleKind::GoalSeeking => f32::from(rng.next_unit() < 0.2),
                ModuleKind::SwitchCombination => uniform(&mut rng, -1.0, 60.0),
            })
        })
        .collect()
}

/// `steps` observations: distances 0…255, about one camera block in five red.
pub fn observations(steps: usize, seed: u64) -> Vec<modrc_core::Observation> {
    let d = raw_inputs::<8>(ModuleKind::ObstacleAvoidance, steps, seed);
    let c = raw_inputs::<8>(ModuleKind::GoalSeeking, steps, seed ^ 0x5eed);
    d.into_iter().zip(c).map(|(distances, camera)| modrc_core::Observation { distances, camera }).collect()
}

/// Bytes of stored recurrent weights a dense step streams: `N²` times the weight size.
pub const fn dense_weight_bytes(neurons: usize, bytes_per_weight: usize) -> usize {
    neurons * neurons * bytes_per_weight
}

/// A zeroed value of a `Zeroable` type on the heap (helper for large lockstep groups).
pub fn zeroed_box<T: Zeroable>() -> Box<T> {
    bytemuck::zeroed_box()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circular_scale_brings_the_spectral_radius_near_target() {
        // Power iteration on a 200-neuron paper-like matrix: |λ_max| within 15 % of 0.9.
        let def = with_circular_scale(ReservoirDef { neurons: 200, ..ReservoirDef::paper_gs(5) });
        let w = dense_f32::<200>(&def).unwrap();
        let mut v = vec![1.0f64; 200];
        let mut norm = 0.0;
        for _ in 0..300 {
            let mut next = vec![0.0f64; 200];
            for (i, n) in next.iter_mut().enumerate() {
                for (j, &x) in v.iter().enumerate() {
                    *n += f64::from(w.raw(i, j).unwrap()) * f64::from(def.scale) * x;
                }
            }
            norm = next.iter().map(|x| x * x).sum::<f64>().sqrt() / v.iter().map(|x| x * x).sum::<f64>().sqrt();
            let len = next.iter().map(|x| x * x).sum::<f64>().sqrt();
            v = next.into_iter().map(|x| x / len).collect();
        }
        assert!((0.6..1.2).contains(&norm), "growth factor {norm}");
    }

    #[test]
    fn inputs_are_seeded() {
        assert_eq!(observations(5, 1), observations(5, 1));
        assert_ne!(observations(5, 1), observations(5, 2));
    }
}
