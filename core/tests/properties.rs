//! Property tests of the core's invariants: bounded states, bit-identical weight forms, and the
//! rejection of non-finite inputs without touching any state.

use modrc_core::controller::{ControlError, Controller, Observation};
use modrc_core::hierarchy::Hierarchy;
use modrc_core::normalise::{InputError, ZScore};
use modrc_core::readout::Readout;
use modrc_core::recurrent::{DenseF32, DenseQ15, FromDefinition, Recurrent, SeededF32, SeededQ15, SparseF32};
use modrc_core::reservoir::Reservoir;
use modrc_core::{Esn, ModuleKind, ReservoirDef, WeightScheme};
use proptest::prelude::*;

/// Any finite f32: moderate values most of the time, the extremes of the type the rest.
fn finite() -> impl Strategy<Value = f32> {
    prop_oneof![
        3 => -5.0f32..5.0,
        1 => prop::num::f32::NORMAL | prop::num::f32::SUBNORMAL | prop::num::f32::ZERO,
        1 => prop_oneof![Just(f32::MAX), Just(f32::MIN), Just(f32::MIN_POSITIVE), Just(-0.0f32), Just(1e30), Just(-1e30)],
    ]
}

fn non_finite() -> impl Strategy<Value = f32> {
    prop_oneof![Just(f32::NAN), Just(f32::INFINITY), Just(f32::NEG_INFINITY), Just(-f32::NAN)]
}

/// A random valid definition of `neurons × inputs` in `scheme` (scale up to 3: well beyond the
/// echo-state regime, so the states saturate).
fn definition(neurons: u32, inputs: u32, scheme: WeightScheme) -> impl Strategy<Value = ReservoirDef> {
    (any::<u64>(), 0.0f32..=1.0, 0.0f32..3.0, 0.0f32..=1.0, 0.0f32..4.0, -1.0f32..1.0, 0.0f32..=1.0, 0.01f32..=1.0)
        .prop_map(move |(seed, fraction, scale, zero_p, magnitude, bias_value, bias_fraction, leak_rate)| {
            ReservoirDef {
                seed,
                neurons,
                inputs,
                scheme,
                spectral_radius: 0.9,
                scale,
                connection_fraction: if scheme == WeightScheme::UniformQ15 { 1.0 } else { fraction },
                input_zero_probability: zero_p,
                input_magnitude: magnitude,
                bias_value,
                bias_fraction,
                leak_rate,
            }
        })
}

fn inputs<const I: usize>(steps: usize) -> impl Strategy<Value = Vec<[f32; I]>> {
    prop::collection::vec(prop::array::uniform(finite()), 1..=steps)
}

fn bits<const N: usize>(x: &[f32; N]) -> [u32; N] {
    x.map(f32::to_bits)
}

fn assert_bounded<const N: usize>(x: &[f32; N]) -> Result<(), TestCaseError> {
    for (i, v) in x.iter().enumerate() {
        prop_assert!((-1.0..=1.0).contains(v), "state {i} = {v}");
    }
    Ok(())
}

/// Steps the NormalF32 forms side by side and demands identical bits after every step.
fn f32_forms_agree<const I: usize, const N: usize>(def: &ReservoirDef, us: &[[f32; I]]) -> Result<(), TestCaseError> {
    let dense = bytemuck::zeroed_box::<DenseF32<N>>();
    let mut dense = dense;
    dense.fill(def).unwrap();
    let mut a = Reservoir::<I, N, &DenseF32<N>>::with_weights(def, &*dense).unwrap();
    let mut b = Reservoir::<I, N, SparseF32<N, N>>::new(def).unwrap();
    let mut c = Reservoir::<I, N, SeededF32<N>>::new(def).unwrap();
    for (k, u) in us.iter().enumerate() {
        a.update(u);
        b.update(u);
        c.update(u);
        prop_assert_eq!(bits(a.state()), bits(b.state()), "dense vs sparse, step {}", k);
        prop_assert_eq!(bits(a.state()), bits(c.state()), "dense vs seeded, step {}", k);
        assert_bounded(a.state())?;
    }
    Ok(())
}

fn q15_forms_agree<const I: usize, const N: usize>(def: &ReservoirDef, us: &[[f32; I]]) -> Result<(), TestCaseError> {
    let mut a = Reservoir::<I, N, DenseQ15<N>>::new(def).unwrap();
    let mut b = Reservoir::<I, N, SeededQ15<N>>::new(def).unwrap();
    for (k, u) in us.iter().enumerate() {
        a.update(u);
        b.update(u);
        prop_assert_eq!(bits(a.state()), bits(b.state()), "dense vs seeded Q15, step {}", k);
        assert_bounded(a.state())?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    // 45 = 32 + 8 + 4 + 1 neurons: a full panel and every kind of remainder panel.
    #[test]
    fn normal_f32_forms_are_bit_identical(def in definition(45, 3, WeightScheme::NormalF32), us in inputs::<3>(60)) {
        f32_forms_agree::<3, 45>(&def, &us)?;
    }

    #[test]
    fn normal_f32_forms_are_bit_identical_small(def in definition(7, 2, WeightScheme::NormalF32), us in inputs::<2>(40)) {
        f32_forms_agree::<2, 7>(&def, &us)?;
    }

    #[test]
    fn q15_forms_are_bit_identical(def in definition(45, 3, WeightScheme::UniformQ15), us in inputs::<3>(60)) {
        q15_forms_agree::<3, 45>(&def, &us)?;
    }

    #[test]
    fn q15_forms_are_bit_identical_odd(def in definition(9, 2, WeightScheme::UniformQ15), us in inputs::<2>(40)) {
        q15_forms_agree::<2, 9>(&def, &us)?;
    }

    /// Any finite input, even one whose input term overflows to ±∞, leaves every state in [−1, 1].
    #[test]
    fn states_stay_in_unit_interval_for_any_finite_input(
        def in definition(20, 4, WeightScheme::NormalF32),
        us in inputs::<4>(50),
    ) {
        let mut r = Reservoir::<4, 20, SeededF32<20>>::new(&def).unwrap();
        for u in &us {
            r.update(u);
            assert_bounded(r.state())?;
        }
    }

    /// Through a module: normalisation with any statistics, then the reservoir.
    #[test]
    fn esn_states_stay_in_unit_interval(
        def in definition(20, 4, WeightScheme::UniformQ15),
        mean in prop::array::uniform4(-1e3f32..1e3),
        deviation in prop::array::uniform4(1e-6f32..1e3),
        raw in inputs::<4>(50),
    ) {
        let norm = ZScore::new(mean, deviation, 5.0).unwrap();
        let mut esn = Esn::<4, 20, 2, SeededQ15<20>>::new(ModuleKind::ObstacleAvoidance, &def, norm, Readout::zero())
            .unwrap();
        for u in &raw {
            esn.step(u).unwrap();
            assert_bounded(esn.reservoir().state())?;
        }
    }

    /// A non-finite input is rejected with the channel's index; state, previous output and last
    /// input stay exactly as they were.
    #[test]
    fn esn_rejects_non_finite_input_untouched(
        def in definition(12, 4, WeightScheme::NormalF32),
        warmup in inputs::<4>(10),
        channel in 0usize..4,
        bad in non_finite(),
        others in prop::array::uniform4(finite()),
    ) {
        let readout = Readout::<4, 12, 2> { w_u: [[0.1; 4]; 2], w_x: [[0.2; 12]; 2], w_y: [[0.3; 2]; 2], w_b: [0.05; 2] };
        let norm = ZScore::new([1.0; 4], [2.0; 4], 5.0).unwrap();
        let mut esn = Esn::<4, 12, 2, SeededF32<12>>::new(ModuleKind::ObstacleAvoidance, &def, norm, readout).unwrap();
        for u in &warmup {
            esn.step(u).unwrap();
        }
        let (state, previous, last) = (bits(esn.reservoir().state()), bits(esn.previous_output()), bits(esn.last_input()));
        let mut u = others;
        u[channel] = bad;
        prop_assert_eq!(esn.step(&u), Err(InputError::NonFinite { channel }));
        prop_assert_eq!(bits(esn.reservoir().state()), state);
        prop_assert_eq!(bits(esn.previous_output()), previous);
        prop_assert_eq!(bits(esn.last_input()), last);
    }

    /// The hierarchy rejects a non-finite sense (distances are channels 0–7, camera 8–15) before
    /// any of its three modules changes, and then continues exactly as if the bad step never was.
    #[test]
    fn hierarchy_rejects_non_finite_input_untouched(
        seed in any::<u64>(),
        channel in 0usize..16,
        bad in non_finite(),
        steps in 1usize..6,
    ) {
        let mut h = small_hierarchy(seed);
        let mut reference = small_hierarchy(seed);
        let obs = |k: usize| Observation {
            distances: core::array::from_fn(|i| ((k * 37 + i * 11) % 256) as f32),
            camera: core::array::from_fn(|i| ((k + i) % 3 == 0) as u8 as f32),
        };
        for k in 0..steps {
            h.control(&obs(k)).unwrap();
            reference.control(&obs(k)).unwrap();
        }
        let mut broken = obs(steps);
        if channel < 8 { broken.distances[channel] = bad } else { broken.camera[channel - 8] = bad }
        prop_assert_eq!(h.control(&broken), Err(ControlError::Input(InputError::NonFinite { channel })));
        prop_assert_eq!(bits(h.oa.reservoir().state()), bits(reference.oa.reservoir().state()));
        prop_assert_eq!(bits(h.gs.reservoir().state()), bits(reference.gs.reservoir().state()));
        prop_assert_eq!(bits(h.scm.reservoir().state()), bits(reference.scm.reservoir().state()));
        for k in steps..steps + 3 {
            let (a, b) = (h.control(&obs(k)).unwrap(), reference.control(&obs(k)).unwrap());
            prop_assert_eq!((a.left.to_bits(), a.right.to_bits()), (b.left.to_bits(), b.right.to_bits()));
        }
    }
}

type SmallHierarchy = Hierarchy<10, 12, 14, SeededF32<10>, DenseF32<12>, SeededQ15<14>>;

fn small_hierarchy(seed: u64) -> SmallHierarchy {
    let readout =
        |g: f32| Readout { w_u: [[0.01 * g; 8]; 2], w_x: [[0.1 * g; 10]; 2], w_y: [[0.2; 2]; 2], w_b: [0.1; 2] };
    let oa_def = ReservoirDef { neurons: 10, scale: 0.4, ..ReservoirDef::paper_oa(seed) };
    let gs_def = ReservoirDef { neurons: 12, scale: 0.3, ..ReservoirDef::paper_gs(seed ^ 1) };
    let scm_def = ReservoirDef { neurons: 14, scale: 0.5, ..ReservoirDef::paper_scm(seed ^ 2) }.with_q15();
    let scm_def = ReservoirDef { scale: 0.5, ..scm_def };
    let norm = ZScore::new([100.0; 8], [50.0; 8], 5.0).unwrap();
    let oa = Esn::new(ModuleKind::ObstacleAvoidance, &oa_def, norm, readout(1.0)).unwrap();
    let gs_readout = Readout { w_x: [[0.1; 12]; 2], ..Readout::zero() };
    let gs = Esn::new(ModuleKind::GoalSeeking, &gs_def, ZScore::identity(), Readout { w_b: [0.2, -0.2], ..gs_readout })
        .unwrap();
    let scm_readout = Readout { w_u: [[0.02; 20]; 2], w_x: [[0.05; 14]; 2], w_y: [[0.1; 2]; 2], w_b: [0.0; 2] };
    let scm = Esn::new(ModuleKind::SwitchCombination, &scm_def, ZScore::identity(), scm_readout).unwrap();
    Hierarchy::new(oa, gs, scm)
}

#[test]
fn extreme_inputs_keep_states_bounded_in_every_form() {
    let def = ReservoirDef { neurons: 33, inputs: 2, scale: 5.0, input_magnitude: 1e3, ..ReservoirDef::paper_scm(5) };
    let q15 = ReservoirDef { scale: 5.0, ..def.with_q15() };
    let extremes = [[f32::MAX, f32::MIN], [f32::MAX, f32::MAX], [f32::MIN_POSITIVE, -0.0], [1e30, -1e30], [0.0, 0.0]];
    let mut f = Reservoir::<2, 33, DenseF32<33>>::new(&def).unwrap();
    let mut q = Reservoir::<2, 33, DenseQ15<33>>::new(&q15).unwrap();
    for _ in 0..20 {
        for u in &extremes {
            f.update(u);
            q.update(u);
            assert!(f.state().iter().chain(q.state()).all(|v| (-1.0..=1.0).contains(v)));
        }
    }
}

#[test]
fn boxed_dense_weights_work_by_reference() {
    // The `&T` impl lets a heap-allocated dense form be shared by reference.
    let def = ReservoirDef { neurons: 64, scale: 0.1, ..ReservoirDef::paper_oa(3) };
    let mut boxed = bytemuck::zeroed_box::<DenseF32<64>>();
    boxed.fill(&def).unwrap();
    let seeded = SeededF32::<64>::from_definition(&def).unwrap();
    let x: [f32; 64] = core::array::from_fn(|i| (i as f32 * 0.37).sin());
    let (mut a, mut b) = ([0.0; 64], [0.0; 64]);
    let by_ref: &DenseF32<64> = &boxed;
    Recurrent::<64>::product(&by_ref, &x, &mut a);
    seeded.product(&x, &mut b);
    assert_eq!(bits(&a), bits(&b));
    for (i, j) in [(0, 0), (31, 63), (32, 5), (63, 63)] {
        assert_eq!(boxed.raw(i, j), Some(def.recurrent_raw(i as u32, j as u32)));
    }
    assert_eq!(boxed.raw(64, 0), None);
}
