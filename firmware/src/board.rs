//! The processor-in-the-loop board: semihosting file I/O on two named pipes to the host simulator.
//!
//! QEMU (`-semihosting-config enable=on,target=native`) opens the files in its working directory:
//! `sensors.pipe` (host to firmware, opened first) and `commands.pipe` (firmware to host). Each
//! control period is one sensor frame in and one command frame out (`controller::hardware::wire`).

use controller::hardware::wire::{
    CommandFrame, SensorFrame, Status, command_frame_len, sensor_frame_len,
};
use core::sync::atomic::{AtomicUsize, Ordering};
use cortex_m_semihosting::syscall;

/// Semihosting open modes "rb" and "wb".
const MODE_RB: usize = 1;
const MODE_WB: usize = 5;
/// No command pipe open yet.
const CLOSED: usize = usize::MAX;
/// The command pipe's handle, for the panic and fault handlers.
static COMMANDS: AtomicUsize = AtomicUsize::new(CLOSED);
/// Largest frame (words): sized for any arm of up to 58 joints.
const MAX_FRAME: usize = 256;

/// Opens a host file; `name` ends with NUL.
fn open(name: &[u8], mode: usize) -> Option<usize> {
    // SAFETY: SYS_OPEN reads `name.len() - 1` bytes from a live, NUL-terminated buffer.
    let h = unsafe { syscall!(OPEN, name.as_ptr(), mode, name.len() - 1) };
    (h as isize >= 0).then_some(h)
}

/// Writes all of `buf`; false when the host did not take it.
fn write_all(handle: usize, buf: &[u8]) -> bool {
    // SAFETY: SYS_WRITE reads `buf.len()` bytes from a live buffer; it returns the bytes not written.
    unsafe { syscall!(WRITE, handle, buf.as_ptr(), buf.len()) == 0 }
}

/// The two pipes of the link.
pub struct Link<const NA: usize> {
    sensors: usize,
    commands: usize,
}

impl<const NA: usize> Link<NA> {
    /// Opens the sensor pipe, then the command pipe (the host opens them in the same order).
    pub fn open() -> Result<Self, ()> {
        let sensors = open(b"sensors.pipe\0", MODE_RB).ok_or(())?;
        let commands = open(b"commands.pipe\0", MODE_WB).ok_or(())?;
        COMMANDS.store(commands, Ordering::SeqCst);
        Ok(Self { sensors, commands })
    }

    /// Reads one sensor frame; `None` at end of file or for a garbled frame.
    pub fn receive(&mut self) -> Option<SensorFrame<NA>> {
        let mut buf = [0u8; 4 * MAX_FRAME];
        let frame = buf.get_mut(..sensor_frame_len(NA))?;
        let mut done = 0;
        while done < frame.len() {
            let rest = frame.get_mut(done..)?;
            // SAFETY: SYS_READ writes at most `rest.len()` bytes into a live buffer; it returns the
            // bytes not read (a pipe may deliver a frame in pieces).
            let left = unsafe { syscall!(READ, self.sensors, rest.as_mut_ptr(), rest.len()) };
            if left >= rest.len() {
                return None;
            }
            done += rest.len() - left;
        }
        SensorFrame::decode(frame)
    }

    /// Sends one command frame (a failed write is reported by the host, which stops waiting).
    pub fn send(&mut self, frame: &CommandFrame<NA>) {
        let mut buf = [0u8; 4 * MAX_FRAME];
        if let Some(out) = buf.get_mut(..command_frame_len(NA)) {
            frame.encode(out);
            write_all(self.commands, out);
        }
    }
}

/// The safe state of this board's outputs: a command frame with zero duty, brakes engaged and zero
/// arm effort, tagged with why. Safe to call from any context; does nothing before the link is open.
pub fn safe_outputs(status: Status) {
    let handle = COMMANDS.load(Ordering::SeqCst);
    if handle == CLOSED {
        return;
    }
    let mut buf = [0u8; 4 * MAX_FRAME];
    if let Some(out) = buf.get_mut(..command_frame_len(crate::robot::NA)) {
        CommandFrame::<{ crate::robot::NA }>::safe(status).encode(out);
        write_all(handle, out);
    }
}
