//! `cargo xtask codegen` (being built; see the issue that owns it).

/// Command-line arguments of `cargo xtask codegen`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs `cargo xtask codegen`.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("cargo xtask codegen is not built yet")
}
