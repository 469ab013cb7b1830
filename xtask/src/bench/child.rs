//! Generation of one robot in a child process, so that its peak memory (VmHWM) is its own.
//!
//! The parent re-executes the xtask binary with the hidden `bench --child-generate <yaml>` flag;
//! the child runs `codegen::generate::generate`, writes the module source, and prints one JSON
//! object with its timings, sizes and the VmHWM it read from `/proc/self/status` at its end.

use anyhow::{Context, bail};
use std::path::Path;
use std::process::Command;

/// What one generation cost, as the child reports it.
#[derive(Clone, Debug, Default)]
pub struct GenCost {
    /// Module name.
    pub name: String,
    /// Description loading, ms.
    pub load_ms: f64,
    /// Symbolic derivation of M, C, G, A, S, B and the reduced terms, ms.
    pub derive_ms: f64,
    /// Property verification, ms.
    pub verify_ms: f64,
    /// CSE, emission and formatting, ms.
    pub emit_ms: f64,
    /// Peak resident memory of the whole child process, KiB.
    pub peak_kib: u64,
    /// Lines of the emitted module.
    pub lines: usize,
    /// Operations of the ten functions before CSE (tree count, saturating).
    pub ops_before: u64,
    /// Operations emitted after CSE.
    pub ops_after: u64,
}

impl GenCost {
    /// Derivation plus emission (the cost a user waits for, verification excluded), ms.
    pub fn derive_emit_ms(&self) -> f64 {
        self.derive_ms + self.emit_ms
    }
}

/// The peak resident set size of this process, KiB, from the `VmHWM:` line of `/proc/self/status`.
pub fn vm_hwm_kib() -> anyhow::Result<u64> {
    let status =
        std::fs::read_to_string("/proc/self/status").context("/proc/self/status: cannot read")?;
    parse_vm_hwm(&status).context("/proc/self/status: no VmHWM line")
}

/// Parses `VmHWM:   12345 kB` out of a `/proc/<pid>/status` text.
fn parse_vm_hwm(status: &str) -> Option<u64> {
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.trim_start_matches("VmHWM:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()
}

/// Runs in the child: generates `yaml`, writes the source to `out`, prints the JSON cost line.
pub fn run_child(yaml: &Path, out: &Path) -> anyhow::Result<()> {
    let g = codegen::generate::generate(yaml)
        .with_context(|| format!("{}: generation failed", yaml.display()))?;
    std::fs::write(out, &g.source).with_context(|| format!("{}: cannot write", out.display()))?;
    let s = g.stats;
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    let json = serde_json::json!({
        "name": g.name,
        "load_ms": ms(s.load),
        "derive_ms": ms(s.derive),
        "verify_ms": ms(s.verify),
        "emit_ms": ms(s.emit),
        "peak_kib": vm_hwm_kib()?,
        "lines": s.lines,
        "ops_before": s.ops_before.total,
        "ops_after": s.ops_after.total,
    });
    println!("{json}");
    Ok(())
}

/// Runs in the parent: re-executes `exe` as a generation child and parses its report.
pub fn spawn(exe: &Path, yaml: &Path, out: &Path) -> anyhow::Result<GenCost> {
    let output = Command::new(exe)
        .arg("bench")
        .arg("--child-generate")
        .arg(yaml)
        .arg("--child-out")
        .arg(out)
        .output()
        .with_context(|| format!("{}: cannot start generation child", exe.display()))?;
    if !output.status.success() {
        bail!(
            "{}: generation child failed: {}",
            yaml.display(),
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    let text = String::from_utf8_lossy(&output.stdout);
    let v: serde_json::Value = serde_json::from_str(text.trim()).with_context(|| {
        format!(
            "{}: generation child printed no JSON: {text}",
            yaml.display()
        )
    })?;
    let f = |k: &str| {
        v[k].as_f64()
            .with_context(|| format!("{}: child report lacks '{k}'", yaml.display()))
    };
    Ok(GenCost {
        name: v["name"].as_str().unwrap_or_default().to_owned(),
        load_ms: f("load_ms")?,
        derive_ms: f("derive_ms")?,
        verify_ms: f("verify_ms")?,
        emit_ms: f("emit_ms")?,
        peak_kib: f("peak_kib")? as u64,
        lines: f("lines")? as usize,
        ops_before: f("ops_before")? as u64,
        ops_after: f("ops_after")? as u64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_vm_hwm_line() {
        let status = "Name:\txtask\nVmPeak:\t  99999 kB\nVmHWM:\t   12345 kB\nVmRSS:\t 1 kB\n";
        assert_eq!(parse_vm_hwm(status), Some(12345));
        assert_eq!(parse_vm_hwm("Name:\tx\n"), None);
    }

    /// The live value is at least the memory this test process provably touched.
    #[test]
    fn live_vm_hwm_sees_a_large_allocation() {
        let big = vec![1u8; 64 << 20];
        std::hint::black_box(&big);
        assert!(vm_hwm_kib().unwrap() >= 64 << 10);
    }
}
