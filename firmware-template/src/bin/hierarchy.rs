//! The shipped firmware, run under QEMU: boot-validates the embedded blobs, runs the control loop
//! on the emulated board, checks every output against the host's test vector bit for bit, and
//! prints instruction counts (per module and for the whole hierarchy), boot cost and peak stack.
//!
//! Exit status 0 only if the calibration, the boot validation and every comparison pass.
//! `bench.sh` parses the `RESULT` / `FOOTPRINT` lines.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use modrc_core::camera::{CameraImage, RedThreshold};
use modrc_core::hierarchy::{scm_input, HierarchyOutputs};
use modrc_core::kernel;
use modrc_core::rng::{hash, Stream};
use modrc_core::{ControlError, Controller, WheelSpeeds};
use modrc_firmware::blobs::{self, Shipped, GS_NEURONS, OA_NEURONS, SCM_NEURONS};
use modrc_firmware::clock::InstructionCounter;
use modrc_firmware::control::{self, PeriodReport};
use modrc_firmware::emulated::{EmulatedBoard, EmulatedTimer};
use modrc_firmware::vectors::{Expected, Record, TestVector, HIERARCHY_VECTOR};
use modrc_firmware::{exit, println, stack};

/// Form name printed in the results.
const FORM: &str = "seeded-q15";

/// Min / mean / max of instruction counts.
#[derive(Clone, Copy)]
struct Stats {
    min: u64,
    max: u64,
    sum: u64,
    count: u64,
}

impl Stats {
    const EMPTY: Self = Self { min: u64::MAX, max: 0, sum: 0, count: 0 };

    fn add(&mut self, v: u64) {
        self.min = self.min.min(v);
        self.max = self.max.max(v);
        self.sum += v;
        self.count += 1;
    }

    fn print(&self, module: &str, neurons: usize, weights: usize) {
        let mean = self.sum / self.count.max(1);
        println!(
            "RESULT form={} module={} neurons={} weights={} steps={} min={} mean={} max={}",
            FORM, module, neurons, weights, self.count, self.min, mean, self.max
        );
    }
}

/// Compares one outcome with the vector; prints the first mismatches.
struct Checker {
    mismatches: u32,
}

impl Checker {
    fn check(
        &mut self,
        pass: &str,
        step: usize,
        got: &Result<HierarchyOutputs, ControlError>,
        wheels: WheelSpeeds,
        expected: &Expected,
    ) {
        let ok = match (got, expected) {
            (Ok(out), Expected::Outputs { modules, wheels: w }) => {
                let got_modules = [out.oa[0], out.oa[1], out.gs[0], out.gs[1], out.scm[0], out.scm[1]];
                same_bits(&got_modules, modules) && same_bits(&[wheels.left, wheels.right], w)
            }
            (Err(_), Expected::ControlError) => wheels == WheelSpeeds::STOP,
            _ => false,
        };
        if !ok {
            self.mismatches += 1;
            if self.mismatches <= 5 {
                println!(
                    "MISMATCH pass={} step={}: got {:?} wheels {:?}, expected {:?}",
                    pass, step, got, wheels, expected
                );
            }
        }
    }
}

fn same_bits(a: &[f32], b: &[f32]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[entry]
fn main() -> ! {
    let Some(peripherals) = cortex_m::Peripherals::take() else {
        println!("FAIL: core peripherals already taken");
        exit(false)
    };
    let counter = InstructionCounter::start(peripherals.SYST);

    let (expected, measured) = counter.calibrate();
    println!("CALIBRATION delay loop: {} instructions expected, {} measured", expected, measured);
    if measured.abs_diff(expected) > expected / 10_000 + 50 {
        println!("FAIL: SysTick does not count instructions (run under qemu -icount shift=0)");
        exit(false)
    }

    if !kernel_self_test() {
        exit(false)
    }

    // Boot: validate the blobs; a bad blob halts here with its error.
    let boot_start = counter.instructions();
    // Borrowed, never moved: the hierarchy stays where `load` put it.
    let mut loaded = blobs::load();
    let boot_instructions = counter.instructions() - boot_start;
    let hierarchy = match &mut loaded {
        Ok(h) => h,
        Err(e) => {
            println!("FAIL: {}", e);
            exit(false)
        }
    };
    println!(
        "BOOT blobs validated: oa {} B, gs {} B, scm {} B in {} instructions",
        blobs::OA_BLOB.len(),
        blobs::GS_BLOB.len(),
        blobs::SCM_BLOB.len(),
        boot_instructions
    );
    let boot_peak_stack = stack::peak_stack_bytes();
    stack::repaint();
    let ok = exercise(hierarchy, &counter);
    println!(
        "FOOTPRINT static_ram={} peak_stack={} boot_peak_stack={} control_loop_peak_stack={}",
        stack::static_ram_bytes(),
        boot_peak_stack.max(stack::peak_stack_bytes()),
        boot_peak_stack,
        stack::peak_stack_bytes()
    );
    println!("{}", if ok { "PASS" } else { "FAIL" });
    exit(ok)
}

/// The core's seeded Q15 row on this target (the `SMLALD` assembly for word-aligned states)
/// against its portable reference: every length 0..=64 at both alignments, extreme values included.
fn kernel_self_test() -> bool {
    let mut buf = [0i16; 66];
    for (j, v) in buf.iter_mut().enumerate() {
        *v = match j % 5 {
            0 => i16::MIN,
            1 => i16::MAX,
            _ => hash(9, Stream::Input, j as u32, 0) as u16 as i16,
        };
    }
    let (mut cases, mut assembly) = (0u32, 0u32);
    for start in 0..2 {
        for len in 0..=64 {
            let q = &buf[start..start + len];
            for row in 0..3 {
                let fast = kernel::seeded_q15_row(0xF00D, row, q);
                let reference = kernel::seeded_q15_row_portable(0xF00D, row, q);
                if fast != reference {
                    println!(
                        "FAIL: seeded_q15_row(row {}, len {}, offset {}): {} != portable {}",
                        row, len, start, fast, reference
                    );
                    return false;
                }
                cases += 1;
                assembly += u32::from(q.as_ptr() as usize % 4 == 0 && len >= 8);
            }
        }
    }
    println!("KERNEL seeded_q15_row = portable reference in {} cases ({} through the SMLALD loop)", cases, assembly);
    assembly > 0
}

/// Runs the three passes over the test vector and prints the results; `true` if all passed.
#[inline(never)]
fn exercise(hierarchy: &mut Shipped, counter: &InstructionCounter) -> bool {
    let vector = match TestVector::parse(HIERARCHY_VECTOR) {
        Ok(v) => v,
        Err(e) => {
            println!("FAIL: {}", e);
            return false;
        }
    };
    let steps = vector.len();
    let mut checker = Checker { mismatches: 0 };

    // Pass 1: the real control loop on the emulated board.
    let mut board = EmulatedBoard::new(vector);
    let mut timer = EmulatedTimer::new(counter);
    let mut step = 0usize;
    let loop_start = counter.instructions();
    let outcome = control::run(hierarchy, &mut board, &mut timer, |report: &PeriodReport| {
        if let Some(record) = vector.record(step) {
            checker.check("loop", step, &report.outcome, report.wheels, &record.expected);
        }
        step += 1;
        step < steps
    });
    let loop_instructions = counter.instructions() - loop_start;
    if outcome.is_err() || step != steps {
        println!("FAIL: control loop ended after {} of {} periods", step, steps);
        return false;
    }
    println!(
        "LOOP {} periods of 64 ms: {} instructions busy, {} ms idle (virtual time at 168 MHz)",
        steps,
        loop_instructions,
        timer.slept_ns() / 1_000_000
    );

    // Pass 2: the same periods again, each stage timed.
    hierarchy.reset();
    let mut board = EmulatedBoard::new(vector);
    let mut image = CameraImage::default();
    let red = RedThreshold::DEFAULT;
    let (mut sense_stats, mut step_stats, mut error_stats) = (Stats::EMPTY, Stats::EMPTY, Stats::EMPTY);
    for k in 0..steps {
        let (t_sense, observation) = counter.measure(|| control::sense(&mut board, &mut image, &red));
        let Ok(observation) = observation;
        let (t_step, (outcome, wheels)) = counter.measure(|| control::decide(hierarchy, &observation));
        let Ok(()) = control::act(&mut board, wheels);
        sense_stats.add(t_sense);
        if outcome.is_ok() {
            step_stats.add(t_step);
        } else {
            error_stats.add(t_step);
        }
        if let Some(Record { expected, .. }) = board.current() {
            checker.check("timed", k, &outcome, wheels, &expected);
        }
    }

    // Pass 3: module by module, in the order Hierarchy::step runs them.
    hierarchy.reset();
    let mut board = EmulatedBoard::new(vector);
    let (mut oa_stats, mut gs_stats, mut scm_stats) = (Stats::EMPTY, Stats::EMPTY, Stats::EMPTY);
    for k in 0..steps {
        let Ok(observation) = control::sense(&mut board, &mut image, &red);
        let Some(record) = board.current() else { break };
        let outcome = if let Err(e) = observation.check() {
            Err(ControlError::Input(e))
        } else {
            let (t_oa, oa) = counter.measure(|| hierarchy.oa.step(&observation.distances));
            let (t_gs, gs) = counter.measure(|| hierarchy.gs.step(&observation.camera));
            match (oa, gs) {
                (Ok(oa), Ok(gs)) => {
                    let u = scm_input(&observation, &oa, &gs);
                    let (t_scm, scm) = counter.measure(|| hierarchy.scm.step(&u));
                    oa_stats.add(t_oa);
                    gs_stats.add(t_gs);
                    scm_stats.add(t_scm);
                    scm.map(|scm| HierarchyOutputs { oa, gs, scm }).map_err(ControlError::from)
                }
                (Err(e), _) | (_, Err(e)) => Err(ControlError::from(e)),
            }
        };
        let wheels = match &outcome {
            Ok(out) => out.wheel_speeds(),
            Err(_) => WheelSpeeds::STOP,
        };
        checker.check("modules", k, &outcome, wheels, &record.expected);
    }

    let weights = OA_NEURONS * OA_NEURONS + GS_NEURONS * GS_NEURONS + SCM_NEURONS * SCM_NEURONS;
    oa_stats.print("oa", OA_NEURONS, OA_NEURONS * OA_NEURONS);
    gs_stats.print("gs", GS_NEURONS, GS_NEURONS * GS_NEURONS);
    scm_stats.print("scm", SCM_NEURONS, SCM_NEURONS * SCM_NEURONS);
    step_stats.print("hierarchy", OA_NEURONS + GS_NEURONS + SCM_NEURONS, weights);
    sense_stats.print("sense+camera", 0, 0);
    if error_stats.count > 0 {
        println!(
            "REJECTED {} step(s) with a non-finite input in {} instructions (wheels stopped)",
            error_stats.count, error_stats.max
        );
    }
    let per_weight_milli = step_stats.max * 1000 / weights as u64;
    println!(
        "BUDGET hierarchy max {} instructions/step (budget 10700000), {}.{:03} per recurrent weight, {} Hz at 168 MHz",
        step_stats.max,
        per_weight_milli / 1000,
        per_weight_milli % 1000,
        168_000_000 / step_stats.max.max(1)
    );

    let ok = checker.mismatches == 0 && step_stats.max <= 10_700_000;
    if checker.mismatches == 0 {
        println!("BITEXACT {} steps x 3 passes identical to the host core", steps);
    } else {
        println!("FAIL: {} mismatches against the host core", checker.mismatches);
    }
    ok
}
