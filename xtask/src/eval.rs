//! `cargo xtask eval` (being built; see the issue that owns it).

/// Command-line arguments of `cargo xtask eval`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `cargo xtask eval`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("cargo xtask eval is not built yet")
}
