//! `ldvnav`: command-line tools of ldv-nav. A thin shell: argument parsing,
//! files and printing here; all navigation mathematics in nav-core.
mod cmd_align;
mod cmd_demo;
mod cmd_simulate;
mod drive;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "ldvnav", version, about = "SINS/1D-LDV navigation tools")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Simulate a drive and write it in the documented file formats.
    Simulate(cmd_simulate::Args),
    /// Static alignment of an IMU file: attitude, heading, biases and sigmas.
    Align(cmd_align::Args),
    /// The end-to-end demonstration on a simulated 40-minute drive.
    Demo(cmd_demo::Args),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().cmd {
        Cmd::Simulate(a) => cmd_simulate::run(&a),
        Cmd::Align(a) => cmd_align::run(&a),
        Cmd::Demo(a) => cmd_demo::run(&a),
    }
}
