use anyhow::Result;
use clap::{Subcommand, ValueEnum};
use dexgrasp::hand::export::{ExportParams, Format};
use std::path::PathBuf;

#[derive(Clone, Copy, ValueEnum)]
pub enum ExportFormat {
    /// MuJoCo MJCF (`<hand>.xml`): bodies, hinge joints named as the DoFs, position actuators.
    Mjcf,
    /// URDF (`<hand>.urdf`): links, revolute joints named as the DoFs.
    Urdf,
}

#[derive(Subcommand)]
pub enum HandCmd {
    /// Write the hand as MJCF or URDF (canonical hand frame; see `src/hand/export.rs`).
    Export {
        #[arg(long, value_enum)]
        format: ExportFormat,
        /// Output folder; the file is `<hand name>.xml` or `.urdf`.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        hand: super::HandArg,
    },
    /// Print what a hand file gives the optimizer: DoFs and limits, links, contact candidates
    /// and collision spheres per digit (and, for `mano:FILE`, how closely the fitted shapes
    /// follow the mesh); `--rerun` draws the hand at its open pose with both.
    Check {
        /// The hand: a hand JSON, a `.urdf` or `mano:FILE[:betas=…]` (as `--hand`).
        file: PathBuf,
        #[command(flatten)]
        rerun: super::RerunArgs,
    },
}

pub fn run(cmd: HandCmd) -> Result<()> {
    match cmd {
        HandCmd::Export { format, out, hand } => {
            let hand = hand.load()?;
            let f = match format {
                ExportFormat::Mjcf => Format::Mjcf,
                ExportFormat::Urdf => Format::Urdf,
            };
            let path = dexgrasp::hand::export::export(&hand, f, &ExportParams::default(), &out)?;
            println!("{}", path.display());
            Ok(())
        }
        HandCmd::Check { file, rerun } => {
            let hand = super::load_hand(Some(&file))?;
            print!("{}", hand.check_report());
            if let Some(v) = super::viz::open(rerun.file.as_deref(), rerun.spawn)? {
                super::viz::log_hand(&v, &hand)?;
            }
            Ok(())
        }
    }
}
