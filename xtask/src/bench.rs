//! `cargo xtask bench` (being built; see the issue that owns it).

/// Command-line arguments of `cargo xtask bench`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `cargo xtask bench`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("cargo xtask bench is not built yet")
}
