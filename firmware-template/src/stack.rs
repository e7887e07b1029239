//! Peak stack use by stack painting.
//!
//! `cortex-m-rt`'s `paint-stack` feature fills the free RAM between the end of the statics
//! (`_stack_end`) and the top of the stack (`_stack_start`) with `0xCCCC_CCCC` before `main`.
//! [`peak_stack_bytes`] scans up from the bottom for the first word that is no longer painted: the
//! stack has reached down to there. It is a lower bound on the true peak only if the program wrote
//! the paint value itself, which real data practically never does.

use cortex_m_rt::STACK_PAINT_VALUE;

extern "C" {
    static _stack_start: u32;
    static _stack_end: u32;
    static __sdata: u32;
    static __edata: u32;
    static __sbss: u32;
    static __ebss: u32;
}

fn address(symbol: *const u32) -> usize {
    symbol as usize
}

/// `(bottom, top)` addresses of the painted stack region.
pub fn region() -> (usize, usize) {
    (address(&raw const _stack_end), address(&raw const _stack_start))
}

/// Bytes of RAM used by statics: `.data` plus `.bss`.
pub fn static_ram_bytes() -> usize {
    let data = address(&raw const __edata) - address(&raw const __sdata);
    let bss = address(&raw const __ebss) - address(&raw const __sbss);
    data + bss
}

/// Paints the free stack again, from the bottom up to 256 bytes below the current stack pointer,
/// so that [`peak_stack_bytes`] afterwards measures the peak of what runs from here on (e.g. the
/// control loop after the boot-time blob decoding).
#[allow(unsafe_code)]
#[inline(never)]
pub fn repaint() {
    let (bottom, _) = region();
    let limit = (cortex_m::register::msp::read() as usize).saturating_sub(256) & !3;
    let mut at = bottom;
    while at < limit {
        // SAFETY: `at` is 4-aligned and in `[_stack_end, sp − 256)`: free stack below every live
        // frame (this function's own frame is above `sp`, and 256 bytes of headroom cover the
        // loop's registers). Nothing references this memory; an exception entering meanwhile
        // pushes its frame below `sp` and may overwrite paint, which only makes the measurement
        // count that use, as it should.
        unsafe { core::ptr::write_volatile(at as *mut u32, STACK_PAINT_VALUE) };
        at += 4;
    }
}

/// The deepest the stack has been since boot (or since [`repaint`]), in bytes.
#[allow(unsafe_code)]
pub fn peak_stack_bytes() -> usize {
    let (bottom, top) = region();
    let mut at = bottom;
    while at < top {
        // SAFETY: `at` is 4-aligned (the linker script asserts `_stack_end % 4 == 0`) and lies in
        // `[_stack_end, _stack_start)`, RAM that is mapped and owned by the stack for the whole
        // program; a volatile read of it has no side effects and cannot alias a Rust reference that
        // is being written (the words below the current stack pointer are not in use).
        let word = unsafe { core::ptr::read_volatile(at as *const u32) };
        if word != STACK_PAINT_VALUE {
            break;
        }
        at += 4;
    }
    top - at
}
