//! `cargo xtask sim` (being built; see the issue that owns it).

/// Command-line arguments of `cargo xtask sim`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `cargo xtask sim`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("cargo xtask sim is not built yet")
}
