//! `ldvnav`: command-line tools of ldv-nav. A thin shell: argument parsing,
//! files and printing here; all navigation mathematics in nav-core.
#![forbid(unsafe_code)]
mod cmd_align;
mod cmd_calibrate;
mod cmd_deadreckon;
mod cmd_demo;
mod cmd_encode;
mod cmd_simulate;
mod diagnostics;
mod drive;
mod plots;
mod run;
mod site;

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
    /// Online calibration of the LDV over a recorded drive.
    Calibrate(cmd_calibrate::Args),
    /// Dead reckoning (raw / scale_misalignment / full) against a reference.
    Deadreckon(cmd_deadreckon::Args),
    /// The end-to-end demonstration on a simulated 40-minute drive.
    Demo(cmd_demo::Args),
    /// Turn an IMU CSV (docs/formats.md) into a candump log of the IMU CAN protocol.
    EncodeImu(cmd_encode::ImuArgs),
    /// Turn an LDV CSV into a serial capture of the LDV protocol.
    EncodeLdv(cmd_encode::LdvArgs),
    /// Simulator LDV CSV -> the car's wheel-speed frames of a DBC mapping (candump log).
    EncodeSpeed(cmd_encode::SpeedArgs),
}

fn main() -> anyhow::Result<()> {
    match Cli::parse().cmd {
        Cmd::Simulate(a) => cmd_simulate::run(&a),
        Cmd::Align(a) => cmd_align::run(&a),
        Cmd::Calibrate(a) => cmd_calibrate::run(&a),
        Cmd::Deadreckon(a) => cmd_deadreckon::run(&a),
        Cmd::Demo(a) => cmd_demo::run(&a),
        Cmd::EncodeImu(a) => cmd_encode::imu(&a),
        Cmd::EncodeLdv(a) => cmd_encode::ldv(&a),
        Cmd::EncodeSpeed(a) => cmd_encode::speed(&a),
    }
}
