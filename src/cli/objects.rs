use anyhow::Result;
use clap::Subcommand;
use dexgrasp::object::{Object, procedural};
use std::path::PathBuf;

#[derive(Subcommand)]
pub enum ObjectsCmd {
    /// Print size, parts and watertightness.
    Info {
        /// Mesh file, part folder or point cloud.
        object: PathBuf,
        #[command(flatten)]
        scale: super::ScaleArg,
    },
    /// Generate the procedural part-labelled library.
    Generate {
        /// Output folder (one part folder per instance, `<category>_<k>`).
        #[arg(long, default_value = "objects/procedural")]
        out: PathBuf,
        /// Instances per category.
        #[arg(long, default_value_t = 6)]
        per_category: usize,
        /// Seed of the shapes (the committed library is seed 7).
        #[arg(long, default_value_t = 7)]
        seed: u64,
    },
    /// Sample a labelled point cloud (PLY + parts sidecar) from a mesh object.
    SampleCloud {
        /// Mesh file or part folder.
        object: PathBuf,
        /// Output PLY (the parts sidecar `<stem>.parts.json` goes beside it).
        #[arg(long)]
        out: PathBuf,
        /// Points sampled on the surface (area-weighted).
        #[arg(long, default_value_t = 8000)]
        points: usize,
        /// Keep only points facing this view direction x,y,z (a one-view partial cloud).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        view: Option<Vec<f64>>,
        /// Leave the normals out (they are then estimated when loading).
        #[arg(long)]
        no_normals: bool,
        /// Seed of the sampling.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Render one depth view of a mesh object as a depth camera sees it: depth.png (16-bit mm),
    /// mask.png, intrinsics.json (OpenCV) and camera_pose.json (camera → object frame) in OUT,
    /// ready for `grasp --depth`.
    Render {
        /// Mesh file or part folder.
        object: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Camera distance from the object's bounding-box centre (m).
        #[arg(long, default_value_t = 0.45)]
        distance: f64,
        /// Camera azimuth about +z from +x (degrees).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        azimuth: f64,
        /// Camera elevation above the xy plane (degrees).
        #[arg(long, default_value_t = 30.0, allow_hyphen_values = true)]
        elevation: f64,
        /// Image width (pixels).
        #[arg(long, default_value_t = 320)]
        width: u32,
        /// Image height (pixels).
        #[arg(long, default_value_t = 240)]
        height: u32,
        /// Focal length (pixels; fx = fy, principal point at the image centre).
        #[arg(long, default_value_t = 300.0)]
        focal: f64,
        /// Gaussian depth noise (mm).
        #[arg(long, default_value_t = 0.0)]
        noise_mm: f64,
        /// Share of returns replaced by flying pixels.
        #[arg(long, default_value_t = 0.0)]
        outliers: f64,
        /// Share of returns dropped.
        #[arg(long, default_value_t = 0.0)]
        dropout: f64,
        /// Seed of the noise, outliers and dropout.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Also write the view as a labelled cloud, view.ply (object frame, normals facing the
        /// camera, each point labelled with the part of the nearest mesh surface) + sidecar.
        #[arg(long)]
        cloud: bool,
    },
}

pub fn run(cmd: ObjectsCmd) -> Result<()> {
    match cmd {
        ObjectsCmd::Info { object, scale } => {
            let o = Object::load(&object, scale.value)?;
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
        ObjectsCmd::Render {
            object,
            out,
            distance,
            azimuth,
            elevation,
            width,
            height,
            focal,
            noise_mm,
            outliers,
            dropout,
            seed,
            cloud,
        } => {
            let o = Object::load(&object, 1.0)?;
            let p = dexgrasp::plan::render::CaptureParams {
                distance,
                azimuth_deg: azimuth,
                elevation_deg: elevation,
                width,
                height,
                focal,
                noise_mm,
                outliers,
                dropout,
                seed,
                cloud,
            };
            let n = dexgrasp::plan::render::write_capture(&o, &p, &out)?;
            eprintln!(
                "wrote {n} of {} pixels on the object to {}",
                width * height,
                out.display()
            );
        }
    }
    Ok(())
}
