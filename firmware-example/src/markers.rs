//! The step markers: the QEMU plugin (`qemu-plugin/step_count.c`) counts the instructions
//! executed from the entry of [`ringtire_step_begin`] to the entry of [`ringtire_step_end`],
//! that is one model step. Never inlined, and with distinct bodies (distinct values written), so
//! that the linker cannot merge them. The writes are volatile: a plain store to a static that
//! nothing reads would be removed, and the empty functions with it.

use core::sync::atomic::AtomicU32;

/// What the markers write: keeps their bodies distinct and observable.
pub static MARK: AtomicU32 = AtomicU32::new(0);

/// Called just before the model step.
#[inline(never)]
#[unsafe(no_mangle)]
pub extern "C" fn ringtire_step_begin() {
    // SAFETY: a valid, aligned pointer to a static; only the markers write it.
    unsafe { MARK.as_ptr().write_volatile(0x5354_4550) }; // "STEP"
}

/// Called just after the model step.
#[inline(never)]
#[unsafe(no_mangle)]
pub extern "C" fn ringtire_step_end() {
    // SAFETY: as above.
    unsafe { MARK.as_ptr().write_volatile(0x444f_4e45) }; // "DONE"
}
