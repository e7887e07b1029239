//! Several robots' clones of one trained module (or hierarchy) stepped together.
//!
//! A sweep runs one network for many seeds. Stepped one robot at a time, every step streams the
//! whole recurrent matrix (5.76 MB for the 1200-neuron S&CM) for one state; stepped together, the
//! dense f32 product reads each weight once for four robots
//! ([`dispatch::dense_f32_product_four`]). Everything else (normalisation, input term, leaky
//! update, readout) is the single-robot code per robot, so robot `r` gets exactly the bits of
//! [`DynEsn::step`] / [`DynHierarchy::step`] on its own inputs (tested below). Robots whose
//! modules do not share one materialised dense f32 matrix, and the Q15 scheme (bound by
//! arithmetic, not by reading weights), are stepped one at a time.

use std::sync::Arc;

use modrc_core::controller::{ControlError, Observation};
use modrc_core::hierarchy::{check_senses, scm_input, HierarchyOutputs};
use modrc_core::normalise::{check_finite, InputError};

use super::{DynEsn, DynHierarchy, DynReservoir, RecurrentWeights};
use crate::dispatch;

/// `pre = scale · W x` for every reservoir: four at a time through one pass over the weights
/// where they share one dense f32 matrix, else one by one.
fn recurrent_products(reservoirs: &mut [&mut DynReservoir]) {
    let shared = reservoirs.first().map(|first| Arc::clone(&first.weights));
    let dense = match shared.as_deref() {
        Some(RecurrentWeights::DenseF32 { weights })
            if reservoirs.iter().all(|r| shared.as_ref().is_some_and(|w| Arc::ptr_eq(&r.weights, w))) =>
        {
            Some(weights)
        }
        _ => None,
    };
    let count = reservoirs.len();
    let mut alone = 0;
    if let Some(weights) = dense {
        let mut groups = reservoirs.chunks_exact_mut(4);
        for group in &mut groups {
            if let [a, b, c, d] = group {
                dispatch::dense_f32_product_four(
                    weights,
                    a.def.scale,
                    [&a.state, &b.state, &c.state, &d.state],
                    [&mut a.pre, &mut b.pre, &mut c.pre, &mut d.pre],
                );
            }
        }
        alone = count - groups.into_remainder().len();
    }
    for reservoir in &mut reservoirs[alone..] {
        reservoir.recurrent_product();
    }
}

/// One step of each module on its raw inputs, as [`DynEsn::step`] would take it: `modules[r]`
/// reads `raws[r]`. A module whose input is rejected is left unchanged and gets the error.
/// The modules must be clones of one module (same sizes); others are stepped correctly but
/// without sharing the weight reads.
pub fn step_modules(modules: &mut [&mut DynEsn], raws: &[&[f32]]) -> Vec<Result<(), InputError>> {
    let results: Vec<Result<(), InputError>> = modules
        .iter_mut()
        .zip(raws)
        .map(|(m, raw)| {
            check_finite(raw)?;
            let mut u = std::mem::take(&mut m.input);
            let normalised = m.normaliser.apply(raw, &mut u);
            m.input = u;
            normalised
        })
        .collect();
    let mut accepted: Vec<&mut DynEsn> =
        modules.iter_mut().zip(&results).filter(|(_, r)| r.is_ok()).map(|(m, _)| &mut **m).collect();
    let mut reservoirs: Vec<&mut DynReservoir> = accepted.iter_mut().map(|m| &mut m.reservoir).collect();
    recurrent_products(&mut reservoirs);
    for m in accepted {
        m.reservoir.finish_update(&m.input);
        m.readout.output(&m.input, &m.reservoir.state, &m.previous, &mut m.output);
        m.previous.copy_from_slice(&m.output);
    }
    results
}

/// One step of each hierarchy on its observation, as [`DynHierarchy::step`] would take it. A
/// non-finite sense is rejected before any module of that robot changes.
pub fn step_hierarchies(
    nets: &mut [&mut DynHierarchy],
    observations: &[Observation],
) -> Vec<Result<HierarchyOutputs, ControlError>> {
    let mut results: Vec<Result<HierarchyOutputs, ControlError>> = observations
        .iter()
        .map(|o| {
            check_senses(o)?;
            Ok(HierarchyOutputs { oa: [0.0; 2], gs: [0.0; 2], scm: [0.0; 2] })
        })
        .collect();
    step_layer(nets, &mut results, |net| &mut net.oa, |r, _| observations[r].distances.to_vec(), |o, y| o.oa = y);
    step_layer(nets, &mut results, |net| &mut net.gs, |r, _| observations[r].camera.to_vec(), |o, y| o.gs = y);
    step_layer(
        nets,
        &mut results,
        |net| &mut net.scm,
        |r, o| scm_input(&observations[r], &o.oa, &o.gs).to_vec(),
        |o, y| o.scm = y,
    );
    results
}

/// One layer of [`step_hierarchies`] over the robots still running: `module` picks the layer's
/// module, `input` its raw input from the robot's index and its outputs so far, `store` where its
/// output goes. A rejected input ends that robot's step with the error.
fn step_layer(
    nets: &mut [&mut DynHierarchy],
    results: &mut [Result<HierarchyOutputs, ControlError>],
    module: fn(&mut DynHierarchy) -> &mut DynEsn,
    input: impl Fn(usize, &HierarchyOutputs) -> Vec<f32>,
    store: fn(&mut HierarchyOutputs, [f32; 2]),
) {
    let running: Vec<usize> = (0..results.len()).filter(|&r| results[r].is_ok()).collect();
    let inputs: Vec<Vec<f32>> =
        running.iter().filter_map(|&r| results[r].as_ref().ok().map(|outputs| input(r, outputs))).collect();
    let raws: Vec<&[f32]> = inputs.iter().map(Vec::as_slice).collect();
    let mut modules: Vec<&mut DynEsn> =
        nets.iter_mut().enumerate().filter(|(r, _)| results[*r].is_ok()).map(|(_, net)| module(net)).collect();
    let stepped = step_modules(&mut modules, &raws);
    for ((&r, module), step) in running.iter().zip(modules).zip(stepped) {
        match (step, &mut results[r]) {
            (Ok(()), Ok(outputs)) => {
                let y = module.previous_output();
                store(outputs, [y[0], y[1]]);
            }
            (Err(e), result) => *result = Err(e.into()),
            (Ok(()), Err(_)) => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::small_blob;
    use super::*;
    use modrc_core::{ModuleKind, ReservoirDef};

    fn observation(robot: usize, k: usize) -> Observation {
        Observation {
            distances: core::array::from_fn(|j| ((robot * 13 + k * 7 + j * 3) % 11) as f32 * 23.0),
            camera: core::array::from_fn(|j| ((k / 5 + j + robot) % 3 == 0) as u8 as f32),
        }
    }

    fn bits(v: &[f32]) -> Vec<u32> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn lockstep_hierarchies_give_each_robots_own_bits_and_reject_a_nan_alone() {
        // 33 neurons: a full panel and a tail; 6 robots: one group of four and two alone.
        let oa = small_blob(
            ModuleKind::ObstacleAvoidance,
            ReservoirDef { neurons: 33, inputs: 8, scale: 0.2, ..ReservoirDef::paper_oa(5) },
            1,
        );
        let gs = small_blob(
            ModuleKind::GoalSeeking,
            ReservoirDef { neurons: 12, inputs: 8, scale: 0.3, ..ReservoirDef::paper_gs(6) },
            2,
        );
        let scm = ReservoirDef { neurons: 40, inputs: 20, scale: 0.25, ..ReservoirDef::paper_scm(7) };
        let scm = small_blob(ModuleKind::SwitchCombination, scm, 3);
        let net = DynHierarchy::new(
            DynEsn::from_blob(&oa).unwrap(),
            DynEsn::from_blob(&gs).unwrap(),
            DynEsn::from_blob(&scm).unwrap(),
        )
        .unwrap();
        let robots = 6;
        let mut alone: Vec<DynHierarchy> = vec![net.clone(); robots];
        let mut together: Vec<DynHierarchy> = vec![net; robots];
        for k in 0..60 {
            let mut observations: Vec<Observation> = (0..robots).map(|r| observation(r, k)).collect();
            if k == 30 {
                observations[2].camera[4] = f32::NAN;
            }
            let expected: Vec<_> = alone.iter_mut().zip(&observations).map(|(n, o)| n.step(o)).collect();
            let mut nets: Vec<&mut DynHierarchy> = together.iter_mut().collect();
            let got = step_hierarchies(&mut nets, &observations);
            assert_eq!(got, expected, "step {k}");
            for (a, b) in alone.iter().zip(&together) {
                for (x, y) in [(&a.oa, &b.oa), (&a.gs, &b.gs), (&a.scm, &b.scm)] {
                    assert_eq!(bits(x.reservoir().state()), bits(y.reservoir().state()), "state at step {k}");
                    assert_eq!(bits(x.previous_output()), bits(y.previous_output()), "output at step {k}");
                }
            }
        }
        assert!(together[0].scm.reservoir().state().iter().any(|&x| x.abs() > 0.01));
    }

    #[test]
    fn lockstep_modules_of_the_q15_scheme_or_other_weights_step_one_by_one_with_the_same_bits() {
        let def = ReservoirDef { neurons: 36, inputs: 8, scale: 0.3, ..ReservoirDef::paper_oa(8).with_q15() };
        let q15 = DynEsn::from_blob(&small_blob(ModuleKind::ObstacleAvoidance, def, 4)).unwrap();
        let def = ReservoirDef { neurons: 36, inputs: 8, scale: 0.3, ..ReservoirDef::paper_oa(9) };
        let blob = small_blob(ModuleKind::ObstacleAvoidance, def, 5);
        // Two decodes of one blob: equal modules that do not share their weights.
        let (f32_a, f32_b) = (DynEsn::from_blob(&blob).unwrap(), DynEsn::from_blob(&blob).unwrap());
        for group in [vec![q15.clone(); 5], vec![f32_a.clone(), f32_b.clone(), f32_a, f32_b.clone(), f32_b]] {
            let mut alone = group.clone();
            let mut together = group;
            for k in 0..40 {
                let raws: Vec<[f32; 8]> = (0..alone.len()).map(|r| observation(r, k).distances).collect();
                let expected: Vec<Vec<u32>> =
                    alone.iter_mut().zip(&raws).map(|(m, raw)| bits(m.step(raw).unwrap())).collect();
                let mut modules: Vec<&mut DynEsn> = together.iter_mut().collect();
                let slices: Vec<&[f32]> = raws.iter().map(|r| &r[..]).collect();
                assert!(step_modules(&mut modules, &slices).iter().all(Result::is_ok));
                let got: Vec<Vec<u32>> = together.iter().map(|m| bits(m.previous_output())).collect();
                assert_eq!(got, expected, "step {k}");
            }
        }
    }
}
