//! Stack high-water mark: [`paint`] fills the free stack with a pattern at start-up;
//! [`high_water`] finds the deepest word that no longer holds it.

use core::ptr;

unsafe extern "C" {
    /// Top of the stack (cortex-m-rt: the end of RAM).
    static _stack_start: u32;
    /// Lowest address the stack may reach (cortex-m-rt: the end of the statics).
    static _stack_end: u32;
}

const PAINT: u32 = 0x5354_4b21; // "STK!"

fn bounds() -> (usize, usize) {
    // Only the symbols' addresses are taken (safe since Rust 1.82).
    (
        ptr::addr_of!(_stack_end) as usize,
        ptr::addr_of!(_stack_start) as usize,
    )
}

/// Paints the stack from its lowest address to a little below the current stack pointer.
#[inline(never)]
pub fn paint() {
    let (lo, _) = bounds();
    let hi = (cortex_m::register::msp::read() as usize).saturating_sub(64) & !3;
    let mut p = lo;
    while p < hi {
        // SAFETY: free stack below the live frames, word aligned, inside RAM.
        unsafe { (p as *mut u32).write_volatile(PAINT) };
        p += 4;
    }
}

/// Bytes of stack used at most since [`paint`], and the stack's size.
pub fn high_water() -> (usize, usize) {
    let (lo, top) = bounds();
    let mut p = lo;
    // SAFETY: reads of RAM between the statics and the top of the stack.
    while p < top && unsafe { (p as *const u32).read_volatile() } == PAINT {
        p += 4;
    }
    (top - p, top - lo)
}
