//! The step markers: the QEMU plugin (`qemu-plugin/step_count.c`) counts the instructions
//! executed from the entry of [`ringtire_step_begin`] to the entry of [`ringtire_step_end`],
//! that is one model step. Never inlined, and with distinct bodies (distinct values written), so
//! that the linker cannot merge them.

use core::sync::atomic::{AtomicU32, Ordering};

/// What the markers write: keeps their bodies distinct and observable.
pub static MARK: AtomicU32 = AtomicU32::new(0);

/// Called just before the model step.
#[inline(never)]
#[unsafe(no_mangle)]
pub extern "C" fn ringtire_step_begin() {
    MARK.store(0x5354_4550, Ordering::Relaxed); // "STEP"
}

/// Called just after the model step.
#[inline(never)]
#[unsafe(no_mangle)]
pub extern "C" fn ringtire_step_end() {
    MARK.store(0x444f_4e45, Ordering::Relaxed); // "DONE"
}
