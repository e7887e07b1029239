//! Instruction counts of every reservoir form on the Cortex-M4F, under QEMU.
//!
//! Each module (OA 8 inputs, GS 8, S&CM 20) is built in each form of `modrc_core::recurrent` and
//! stepped a few times on pseudo-random normalised inputs; one `RESULT` line per form × module.
//! The seeded forms run at the paper's sizes. The stored forms are built in RAM at small sizes
//! (a paper-size dense f32 matrix is 8.7 MB, nine times the flash): their per-weight cost is what
//! scales; each is measured at two sizes for OA, so `report.py` can split a step into a cost per
//! weight and a cost per neuron. Readouts are zero: they do not change the instruction count.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use modrc_core::normalise::ZScore;
use modrc_core::readout::Readout;
use modrc_core::recurrent::{DenseF32, DenseQ15, FromDefinition, SeededF32, SeededQ15, SparseF32};
use modrc_core::rng::{hash, unit_f32, Stream};
use modrc_core::{Esn, ModuleKind, ReservoirDef};
use modrc_firmware::clock::InstructionCounter;
use modrc_firmware::{exit, println, stack};

/// Steps timed per form × module.
const STEPS: u32 = 3;

/// Builds module `kind` with `N` neurons in form `W`, steps it and prints min / mean / max.
#[inline(never)]
fn measure<const I: usize, const N: usize, W: FromDefinition<N>>(
    counter: &InstructionCounter,
    form: &str,
    kind: ModuleKind,
    q15: bool,
) -> bool {
    let mut def = ReservoirDef { neurons: N as u32, ..ReservoirDef::paper(kind, 7 + kind as u64) };
    if q15 {
        def = def.with_q15();
    }
    // Spectral radius ≈ σ·√(N·CF) (circular law): σ² = 1 for N(0,1), 1/3 for uniform Q15 weights.
    let variance = if q15 { 1.0 / 3.0 } else { 1.0 };
    def.scale = def.spectral_radius / libm::sqrtf(variance * N as f32 * def.connection_fraction);
    let mut esn = match Esn::<I, N, 2, W>::new(kind, &def, ZScore::identity(), Readout::zero()) {
        Ok(esn) => esn,
        Err(e) => {
            println!("FAIL: {} {}: {}", form, kind, e);
            return false;
        }
    };
    let (mut min, mut max, mut sum) = (u64::MAX, 0u64, 0u64);
    for k in 0..STEPS {
        let u: [f32; I] = core::array::from_fn(|j| unit_f32(hash(1, Stream::Input, k, j as u32) as u32) * 2.0 - 1.0);
        let (t, _) = counter.measure(|| esn.step_normalised(&u));
        min = min.min(t);
        max = max.max(t);
        sum += t;
    }
    println!(
        "RESULT form={} module={} neurons={} weights={} steps={} min={} mean={} max={}",
        form,
        kind,
        N,
        N * N,
        STEPS,
        min,
        sum / u64::from(STEPS),
        max
    );
    true
}

#[entry]
fn main() -> ! {
    let Some(peripherals) = cortex_m::Peripherals::take() else { exit(false) };
    let counter = InstructionCounter::start(peripherals.SYST);
    let (expected, measured) = counter.calibrate();
    println!("CALIBRATION delay loop: {} instructions expected, {} measured", expected, measured);
    if measured.abs_diff(expected) > expected / 10_000 + 50 {
        println!("FAIL: SysTick does not count instructions (run under qemu -icount shift=0)");
        exit(false)
    }
    use ModuleKind::{GoalSeeking as Gs, ObstacleAvoidance as Oa, SwitchCombination as Scm};
    let c = &counter;
    let results = [
        // Paper size, nothing stored.
        measure::<8, 300, SeededQ15<300>>(c, "seeded-q15", Oa, true),
        measure::<8, 800, SeededQ15<800>>(c, "seeded-q15", Gs, true),
        measure::<20, 1200, SeededQ15<1200>>(c, "seeded-q15", Scm, true),
        measure::<8, 300, SeededF32<300>>(c, "seeded-f32", Oa, false),
        measure::<8, 800, SeededF32<800>>(c, "seeded-f32", Gs, false),
        measure::<20, 1200, SeededF32<1200>>(c, "seeded-f32", Scm, false),
        // Small stored forms (built in RAM).
        measure::<8, 64, DenseF32<64>>(c, "dense-f32", Oa, false),
        measure::<20, 64, DenseF32<64>>(c, "dense-f32", Scm, false),
        measure::<8, 64, SparseF32<64, 64>>(c, "sparse-f32", Oa, false),
        measure::<20, 64, SparseF32<64, 64>>(c, "sparse-f32", Scm, false),
        measure::<8, 128, DenseQ15<128>>(c, "dense-q15", Oa, true),
        measure::<20, 128, DenseQ15<128>>(c, "dense-q15", Scm, true),
        measure::<8, 128, SeededQ15<128>>(c, "seeded-q15", Oa, true),
        // Second sizes, for the marginal cost per weight (report.py).
        measure::<8, 96, DenseF32<96>>(c, "dense-f32", Oa, false),
        measure::<8, 96, SparseF32<96, 96>>(c, "sparse-f32", Oa, false),
        measure::<8, 64, DenseQ15<64>>(c, "dense-q15", Oa, true),
        measure::<8, 64, SeededQ15<64>>(c, "seeded-q15", Oa, true),
        measure::<20, 128, SeededQ15<128>>(c, "seeded-q15", Scm, true),
    ];
    println!("FOOTPRINT static_ram={} peak_stack={}", stack::static_ram_bytes(), stack::peak_stack_bytes());
    let ok = results.iter().all(|&r| r);
    println!("{}", if ok { "PASS" } else { "FAIL" });
    exit(ok)
}
