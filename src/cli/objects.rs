use anyhow::Result;
use clap::Subcommand;
use dexgrasp::object::{Object, procedural};
use std::path::PathBuf;

#[derive(Subcommand)]
pub enum ObjectsCmd {
    /// Print size, parts and watertightness.
    Info {
        object: PathBuf,
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
    },
    /// Generate the procedural part-labelled library.
    Generate {
        #[arg(long, default_value = "objects/procedural")]
        out: PathBuf,
        #[arg(long, default_value_t = 6)]
        per_category: usize,
        #[arg(long, default_value_t = 7)]
        seed: u64,
    },
    /// Sample a labelled point cloud (PLY + parts sidecar) from a mesh object.
    SampleCloud {
        object: PathBuf,
        #[arg(long)]
        out: PathBuf,
        #[arg(long, default_value_t = 8000)]
        points: usize,
        /// Keep only points facing this view direction x,y,z (a one-view partial cloud).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        view: Option<Vec<f64>>,
        /// Leave the normals out (they are then estimated when loading).
        #[arg(long)]
        no_normals: bool,
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

pub fn run(cmd: ObjectsCmd) -> Result<()> {
    match cmd {
        ObjectsCmd::Info { object, scale } => {
            let o = Object::load(&object, scale)?;
            print!("{}", o.info());
        }
        ObjectsCmd::Generate {
            out,
            per_category,
            seed,
        } => {
            let names = procedural::generate_library(&out, per_category, seed)?;
            eprintln!("wrote {} objects under {}", names.len(), out.display());
        }
        ObjectsCmd::SampleCloud {
            object,
            out,
            points,
            view,
            no_normals,
            seed,
        } => {
            let o = Object::load(&object, 1.0)?;
            let view = match view {
                Some(v) if v.len() == 3 => Some(dexgrasp::math::V3::new(v[0], v[1], v[2]).normalize()),
                Some(_) => anyhow::bail!("--view needs three numbers x,y,z"),
                None => None,
            };
            let n = dexgrasp::object::sample_cloud(&o, &out, points, view, !no_normals, seed)?;
            eprintln!("wrote {n} points to {}", out.display());
        }
    }
    Ok(())
}
