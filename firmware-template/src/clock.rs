//! SysTick as a deterministic instruction counter.
//!
//! QEMU's netduinoplus2 clocks SysTick from its 168 MHz system clock, and with `-icount shift=0`
//! virtual time advances exactly 1 ns per executed instruction. So every SysTick tick is
//! `1000 / 168` instructions: [`InstructionCounter::instructions`] converts, exact to ±6 instructions
//! per reading and identical on every run. The 24-bit counter wraps every 2^24 ticks (≈ 100 M
//! instructions); the SysTick exception counts wraps, so regions of any length can be measured.
//! [`InstructionCounter::calibrate`] checks the conversion against a loop of known length, so a run
//! without `-icount shift=0` (or on hardware) is detected instead of printing wrong numbers.
//!
//! On real hardware at 168 MHz the same counter measures cycles instead (1 tick = 1 cycle); DWT's
//! CYCCNT would be the better choice there, but QEMU does not emulate it.

use core::sync::atomic::{AtomicU32, Ordering};

use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::{SCB, SYST};
use cortex_m_rt::exception;

/// SysTick ticks per microsecond of virtual time (the 168 MHz system clock).
pub const TICKS_PER_US: u64 = 168;
/// Virtual nanoseconds per instruction with `-icount shift=0`.
pub const NS_PER_INSTRUCTION: u64 = 1;
const RELOAD: u32 = 0x00FF_FFFF;

static WRAPS: AtomicU32 = AtomicU32::new(0);

#[exception]
fn SysTick() {
    WRAPS.fetch_add(1, Ordering::Relaxed);
}

/// Free-running SysTick with wrap counting.
pub struct InstructionCounter {
    _syst: SYST,
}

impl InstructionCounter {
    /// Takes SysTick and starts it at full reload from the core clock, its interrupt counting wraps.
    pub fn start(mut syst: SYST) -> Self {
        syst.disable_counter();
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(RELOAD);
        syst.clear_current();
        syst.enable_interrupt();
        syst.enable_counter();
        // The cleared counter reads 0 until its first reload.
        while SYST::get_current() == 0 {}
        Self { _syst: syst }
    }

    /// Ticks since [`start`](Self::start).
    pub fn ticks(&self) -> u64 {
        loop {
            let before = WRAPS.load(Ordering::SeqCst);
            let current = SYST::get_current();
            // A wrap whose exception has not run yet: the counter has just reloaded.
            let pending = SCB::is_pendst_pending() && current > RELOAD / 2;
            let after = WRAPS.load(Ordering::SeqCst);
            if before == after {
                let wraps = u64::from(before) + u64::from(pending);
                return (wraps << 24) + u64::from(RELOAD - current);
            }
        }
    }

    /// Instructions executed since start (under QEMU `-icount shift=0`).
    pub fn instructions(&self) -> u64 {
        ticks_to_instructions(self.ticks())
    }

    /// Instructions executed by `f`, and its result.
    #[inline(always)]
    pub fn measure<R>(&self, f: impl FnOnce() -> R) -> (u64, R) {
        let start = self.ticks();
        let r = f();
        let end = self.ticks();
        (ticks_to_instructions(end - start), r)
    }

    /// Times a delay loop of known length; returns `(expected, measured)` instruction counts.
    pub fn calibrate(&self) -> (u64, u64) {
        const ITERATIONS: u32 = 4_000_000;
        // `asm::delay(n)` runs `n + 1` iterations of `subs; bne`.
        let expected = 2 * (u64::from(ITERATIONS) + 1);
        let (measured, ()) = self.measure(|| cortex_m::asm::delay(ITERATIONS));
        (expected, measured)
    }
}

/// Converts SysTick ticks to instructions (rounded to nearest).
pub fn ticks_to_instructions(ticks: u64) -> u64 {
    (ticks * 1000 + TICKS_PER_US * NS_PER_INSTRUCTION / 2) / (TICKS_PER_US * NS_PER_INSTRUCTION)
}
