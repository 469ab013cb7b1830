//! Measurements on the target: instruction counts from SysTick and the stack high-water mark.
//!
//! SysTick counts down at the processor clock. Under QEMU with `-icount shift=0` the virtual clock
//! advances one nanosecond per instruction, so SysTick ticks are a fixed number of instructions;
//! [`calibrate`] measures that number with a loop of known length rather than assuming QEMU's
//! clock for the board. The stack is painted at start-up; [`stack_used`] finds the deepest word
//! that was overwritten.

use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;

/// SysTick's 24-bit reload value.
const RELOAD: u32 = 0x00FF_FFFF;
/// The paint pattern.
const PAINT: u32 = 0xC5C5_C5C5;
/// Iterations of the calibration loop (two instructions each).
const CAL_LOOPS: u32 = controller::hardware::wire::CALIBRATION_INSTRUCTIONS / 2;

unsafe extern "C" {
    /// End of .bss and .uninit: the stack may grow down to here (cortex-m-rt).
    static __sheap: u32;
    /// Initial stack pointer, the top of RAM (cortex-m-rt).
    static _stack_start: u32;
}

/// Starts SysTick free-running at the processor clock.
pub fn start_timer(syst: &mut SYST) {
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(RELOAD);
    syst.clear_current();
    syst.enable_counter();
}

/// The current SysTick value (counting down).
pub fn now() -> u32 {
    SYST::get_current()
}

/// Ticks since `start` (correct across one wrap of the 24-bit counter).
pub fn since(start: u32) -> u32 {
    start.wrapping_sub(now()) & RELOAD
}

/// Ticks of a loop of 2 * CAL_LOOPS instructions (`subs` and `bne` per iteration).
pub fn calibrate() -> u32 {
    let t0 = now();
    // SAFETY: a register-only countdown loop; no memory or stack access.
    unsafe {
        core::arch::asm!(
            "2:",
            "subs {n}, #1",
            "bne 2b",
            n = inout(reg) CAL_LOOPS => _,
            options(nomem, nostack),
        );
    }
    since(t0)
}

fn stack_bottom() -> usize {
    core::ptr::addr_of!(__sheap) as usize
}

fn stack_top() -> usize {
    core::ptr::addr_of!(_stack_start) as usize
}

/// Paints the free stack below the caller's frame (a 64-byte margin below the current stack pointer).
#[inline(never)]
pub fn paint_stack() {
    let sp = cortex_m::register::msp::read() as usize;
    let mut a = (stack_bottom() + 3) & !3;
    while a + 64 < sp {
        // SAFETY: [__sheap, sp - 64) is RAM that nothing uses yet: above it lies the live stack,
        // below it the statics.
        unsafe { core::ptr::write_volatile(a as *mut u32, PAINT) };
        a += 4;
    }
}

/// Bytes the stack may use: from the end of the statics to the top of RAM.
pub fn stack_capacity() -> u32 {
    (stack_top() - ((stack_bottom() + 3) & !3)) as u32
}

/// Bytes between the top of the stack and the deepest overwritten word (equal to
/// [`stack_capacity`] when the stack reached the statics: an overflow).
pub fn stack_used() -> u32 {
    let mut a = (stack_bottom() + 3) & !3;
    let top = stack_top();
    // SAFETY: reads of RAM words between the statics and the top of the stack.
    while a < top && unsafe { core::ptr::read_volatile(a as *const u32) } == PAINT {
        a += 4;
    }
    (top - a) as u32
}
