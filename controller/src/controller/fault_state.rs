//! The fault state machine: the active fault code and the recovery count.
//!
//! A fault trips at once; control resumes only after `faults.recovery_samples` consecutive sane
//! samples (code `Recovering` in between), so one good sample amid bad ones does not restart the law.

use crate::faults::FaultCode;

/// The active code and the sane samples seen since the last fault.
#[derive(Clone, Copy, Debug)]
pub(super) struct FaultState {
    code: FaultCode,
    sane: u32,
}

impl FaultState {
    /// The state before the first sample (`Starting`).
    pub(super) fn new() -> Self {
        Self {
            code: FaultCode::Starting,
            sane: 0,
        }
    }

    /// Records a fault: the recovery count restarts.
    pub(super) fn trip(&mut self, code: FaultCode) {
        self.code = code;
        self.sane = 0;
    }

    /// Counts one sane sample; true when the law may run (no fault, or recovery complete).
    pub(super) fn admit(&mut self, recovery_samples: u32) -> bool {
        if self.code.is_fault() {
            self.sane = self.sane.saturating_add(1);
            if self.sane < recovery_samples {
                return false;
            }
            self.code = FaultCode::None;
        }
        true
    }
}
