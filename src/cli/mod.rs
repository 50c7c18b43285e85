//! Command-line definitions (clap) and the thin glue to the library.
mod bench;
mod eval;
mod grasp;
mod objects;
mod view;
mod viz;

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::io::IsTerminal;

#[derive(Parser)]
#[command(
    name = "dexgrasp",
    version,
    about = "Dexterous grasp synthesis for a MANO-style hand"
)]
struct Cli {
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Synthesize grasps for one object.
    Grasp(grasp::GraspArgs),
    /// Object tools: info, generate the procedural library, sample a labelled cloud.
    Objects {
        #[command(subcommand)]
        cmd: objects::ObjectsCmd,
    },
    /// Synthesis + metrics on every object of a set file; resumable.
    Bench(bench::BenchArgs),
    /// Add the field's metrics and physics results to a grasps.json.
    Eval(eval::EvalArgs),
    /// Log a grasps.json (and its object) to rerun.
    View(view::ViewArgs),
}

pub fn run() -> Result<()> {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0 {
            anyhow::bail!("--threads must be at least 1");
        }
        rayon::ThreadPoolBuilder::new().num_threads(n).build_global()?;
    }
    match cli.cmd {
        Cmd::Grasp(a) => grasp::run(a),
        Cmd::Objects { cmd } => objects::run(cmd),
        Cmd::Bench(a) => bench::run(a),
        Cmd::Eval(a) => eval::run(a),
        Cmd::View(a) => view::run(a),
    }
}

/// The hand from `--hand FILE`, or the embedded default.
pub fn load_hand(path: Option<&std::path::Path>) -> Result<dexgrasp::hand::HandModel> {
    Ok(match path {
        Some(p) => dexgrasp::hand::HandModel::load(p)?,
        None => dexgrasp::hand::HandModel::default_hand(),
    })
}

/// A progress printer on stderr, silent when stderr is not a terminal.
pub fn progress(label: &'static str) -> impl Fn(usize, usize) + Sync {
    let tty = std::io::stderr().is_terminal();
    move |done, total| {
        if tty {
            eprint!("\r{label}: {done}/{total} candidates");
            if done == total {
                eprintln!();
            }
        }
    }
}
