//! The firmware under QEMU: named pipes, the emulator process and the per-period frame exchange.

use controller::hardware::wire::{
    CommandFrame, Control, SensorFrame, Status, command_frame_len, sensor_frame_len,
};
use controller::sim::Error;
use controller::sim::pil::Stepper;
use controller::{Commands, Sensors};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::Duration;

/// How long the host waits for QEMU to open the pipes or answer a frame.
const TIMEOUT: Duration = Duration::from_secs(20);

/// A requested fault in the firmware, for the tests of its handlers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Inject {
    /// `panic!` in the firmware.
    Panic,
    /// An undefined instruction (HardFault).
    Fault,
}

fn io(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

fn fifo(path: &Path) -> Result<(), Error> {
    if path.exists() {
        std::fs::remove_file(path).map_err(|e| io(path, e))?;
    }
    let st = Command::new("mkfifo")
        .arg(path)
        .status()
        .map_err(|e| io(path, format!("cannot run mkfifo: {e}")))?;
    if st.success() {
        Ok(())
    } else {
        Err(io(path, "mkfifo failed"))
    }
}

/// The running firmware.
pub struct Firmware<const NA: usize> {
    child: Child,
    log: PathBuf,
    to_fw: Option<std::fs::File>,
    from_fw: Receiver<std::io::Result<Vec<u8>>>,
    inject: Option<(Inject, u64)>,
    /// Timer ticks of each step.
    pub ticks: Vec<u32>,
    /// The last command frame received.
    pub last: Option<CommandFrame<NA>>,
    /// The current control step.
    step: u64,
}

impl<const NA: usize> Firmware<NA> {
    /// Starts `qemu-system-arm` on `elf` in `dir` (where the pipes are) and opens the pipes.
    pub fn start(elf: &Path, dir: &Path, inject: Option<(Inject, u64)>) -> Result<Self, Error> {
        // QEMU runs in `dir`, where the firmware opens the pipes by relative name.
        let elf = std::fs::canonicalize(elf).map_err(|e| io(elf, e))?;
        let (s_pipe, c_pipe) = (dir.join("sensors.pipe"), dir.join("commands.pipe"));
        fifo(&s_pipe)?;
        fifo(&c_pipe)?;
        let log = dir.join("qemu.log");
        let out = std::fs::File::create(&log).map_err(|e| io(&log, e))?;
        let err = out.try_clone().map_err(|e| io(&log, e))?;
        let child = Command::new("qemu-system-arm")
            .args([
                "-M",
                "mps2-an386",
                "-cpu",
                "cortex-m4",
                "-nodefaults",
                "-display",
                "none",
                "-nic",
                "none",
            ])
            .args([
                "-semihosting-config",
                "enable=on,target=native",
                "-icount",
                "shift=0",
            ])
            .arg("-kernel")
            .arg(&elf)
            .current_dir(dir)
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .spawn()
            .map_err(|e| {
                io(
                    Path::new("qemu-system-arm"),
                    format!("cannot start: {e} (Debian package qemu-system-arm)"),
                )
            })?;
        // Opening a pipe blocks until the other end opens it: in a thread, so that a QEMU that
        // never opens them ends the run with an error instead of a hang.
        let (tx, rx) = channel();
        let (sp, cp) = (s_pipe.clone(), c_pipe.clone());
        std::thread::spawn(move || {
            let r = std::fs::OpenOptions::new()
                .write(true)
                .open(&sp)
                .and_then(|w| std::fs::File::open(&cp).map(|r| (w, r)));
            let _ = tx.send(r);
        });
        let mut fw = Self {
            child,
            log,
            to_fw: None,
            from_fw: channel().1,
            inject,
            ticks: Vec::new(),
            last: None,
            step: 0,
        };
        // Polled, so that a QEMU that exits at once (a bad ELF, say) is reported at once.
        let t0 = std::time::Instant::now();
        let (w, mut r) = loop {
            match rx.recv_timeout(Duration::from_millis(50)) {
                Ok(Ok(p)) => break p,
                Ok(Err(e)) => return Err(fw.fail(&format!("cannot open the pipes: {e}"))),
                Err(_) if t0.elapsed() > TIMEOUT => {
                    return Err(fw.fail("QEMU did not open the pipes within 20 s"));
                }
                Err(_) => {
                    if let Ok(Some(st)) = fw.child.try_wait() {
                        return Err(
                            fw.fail(&format!("QEMU exited with {st} before opening the pipes"))
                        );
                    }
                }
            }
        };
        fw.to_fw = Some(w);
        let (ftx, frx) = channel();
        std::thread::spawn(move || {
            loop {
                let mut b = vec![0u8; command_frame_len(NA)];
                let res = r.read_exact(&mut b).map(|()| b);
                let end = res.is_err();
                if ftx.send(res).is_err() || end {
                    break;
                }
            }
        });
        fw.from_fw = frx;
        Ok(fw)
    }

    /// QEMU's output so far (the firmware's semihosting messages).
    pub fn log(&self) -> String {
        std::fs::read_to_string(&self.log).unwrap_or_default()
    }

    /// Ends QEMU and turns `what` into an error carrying the firmware's messages.
    fn fail(&mut self, what: &str) -> Error {
        // A firmware that sent its safe frame is still reporting and exits by itself: give it 2 s.
        let t0 = std::time::Instant::now();
        while matches!(self.child.try_wait(), Ok(None)) && t0.elapsed() < Duration::from_secs(2) {
            std::thread::sleep(Duration::from_millis(10));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
        // The firmware's own lines (QEMU's warnings about the board's unused devices left out).
        let said: Vec<String> = self
            .log()
            .lines()
            .filter(|l| !l.starts_with("qemu-system-arm: warning"))
            .map(str::to_owned)
            .collect();
        Error::Firmware {
            step: self.step,
            problem: format!("{what}; it said: {}", said.join(" / ")),
        }
    }

    fn send(&mut self, control: Control, sensors: &Sensors<f32, NA>) -> Result<(), Error> {
        let mut b = vec![0u8; sensor_frame_len(NA)];
        SensorFrame {
            control,
            sensors: *sensors,
        }
        .encode(&mut b);
        let sent = match self.to_fw.as_mut() {
            Some(w) => w.write_all(&b),
            None => Err(std::io::ErrorKind::NotConnected.into()),
        };
        match sent {
            Ok(()) => Ok(()),
            Err(e) => Err(self.fail(&format!("cannot send the sensor frame: {e}"))),
        }
    }

    fn receive(&mut self) -> Result<CommandFrame<NA>, Error> {
        let frame = match self.from_fw.recv_timeout(TIMEOUT) {
            Ok(Ok(b)) => CommandFrame::decode(&b),
            Ok(Err(e)) => return Err(self.fail(&format!("the command pipe closed ({e})"))),
            Err(RecvTimeoutError::Timeout) => return Err(self.fail("no answer within 20 s")),
            Err(RecvTimeoutError::Disconnected) => return Err(self.fail("the command pipe closed")),
        };
        match frame {
            Some(f) => {
                self.last = Some(f);
                Ok(f)
            }
            None => Err(self.fail("garbled command frame")),
        }
    }

    /// Sends the stop frame and returns (control-loop stack bytes, calibration ticks, start-up stack bytes).
    pub fn stop(mut self) -> Result<(u32, u32, u32), Error> {
        self.send(
            Control::Stop,
            &Sensors {
                time: 0.0,
                wheel_counts: [0; 2],
                arm_positions: [0.0; NA],
            },
        )?;
        let f = self.receive()?;
        if f.status != Status::Report {
            return Err(self.fail("no report frame at the end of the run"));
        }
        let st = self
            .child
            .wait()
            .map_err(|e| io(Path::new("qemu-system-arm"), e))?;
        if !st.success() {
            return Err(self.fail(&format!("QEMU exited with {st}")));
        }
        Ok((f.a, f.b, f.c))
    }
}

impl<const NA: usize> Stepper<NA> for Firmware<NA> {
    fn step(
        &mut self,
        k: u64,
        sensors: &Sensors<f32, NA>,
    ) -> Result<(Commands<f32, NA>, u32), Error> {
        self.step = k;
        let control = match self.inject {
            Some((Inject::Panic, at)) if at == k => Control::Panic,
            Some((Inject::Fault, at)) if at == k => Control::Fault,
            _ => Control::Step,
        };
        self.send(control, sensors)?;
        let f = self.receive()?;
        match f.status {
            Status::Commands => {
                self.ticks.push(f.b);
                Ok((f.commands, f.a))
            }
            Status::Panicked | Status::HardFault => {
                let what = if f.status == Status::Panicked {
                    "panicked"
                } else {
                    "hard fault"
                };
                let c = &f.commands;
                let safe =
                    c.wheel_duty == [0.0; 2] && c.arm_effort.iter().all(|e| *e == 0.0) && f.c == 1;
                Err(self.fail(&format!(
                    "{what}; last command frame: duty {:?}, arm effort {:?}, brakes {} ({})",
                    c.wheel_duty,
                    c.arm_effort,
                    if f.c == 1 { "engaged" } else { "released" },
                    if safe { "safe" } else { "NOT SAFE" }
                )))
            }
            Status::Report => Err(self.fail("unexpected report frame")),
        }
    }
}
