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
    /// Render one depth view of a mesh object as a depth camera sees it: depth.png (16-bit mm),
    /// mask.png, intrinsics.json (OpenCV) and camera_pose.json (camera → object frame) in OUT,
    /// ready for `grasp --depth`.
    Render {
        object: PathBuf,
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
        /// Image size (pixels) and focal length (pixels).
        #[arg(long, default_value_t = 320)]
        width: u32,
        #[arg(long, default_value_t = 240)]
        height: u32,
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
            use dexgrasp::plan::render;
            let ok = distance.is_finite()
                && distance > 0.0
                && (1..=4096).contains(&width)
                && (1..=4096).contains(&height)
                && focal.is_finite()
                && focal > 0.0
                && [azimuth, elevation, noise_mm].iter().all(|x| x.is_finite())
                && noise_mm >= 0.0
                && (0.0..=1.0).contains(&outliers)
                && (0.0..=1.0).contains(&dropout)
                && outliers + dropout <= 1.0;
            if !ok {
                anyhow::bail!(
                    "objects render: distance and focal must be positive, the size 1–4096 px, noise ≥ 0, outliers and dropout shares in [0, 1]"
                );
            }
            let o = Object::load(&object, 1.0)?;
            let base = dexgrasp::plan::scene::Camera {
                width,
                height,
                fx: focal,
                fy: focal,
                cx: width as f64 / 2.0,
                cy: height as f64 / 2.0,
                ..Default::default()
            };
            let cam = render::look_at_camera(&o, distance, azimuth.to_radians(), elevation.to_radians(), &base);
            let clean = render::render_object(&cam, &o);
            if clean.iter().all(|&d| d == 0) {
                anyhow::bail!("objects render: the object is not in view of the camera");
            }
            let mut depth = clean.clone();
            render::degrade(&mut depth, noise_mm, outliers, dropout, seed);
            std::fs::create_dir_all(&out)?;
            // the renderer's rays pass through pixel centres at u + 0.5; OpenCV puts pixel
            // centres at integer coordinates, so its principal point is half a pixel less
            let k = dexgrasp::object::depth::Intrinsics {
                width,
                height,
                fx: focal,
                fy: focal,
                cx: base.cx - 0.5,
                cy: base.cy - 0.5,
                depth_scale: 0.001,
            };
            let pose = dexgrasp::object::depth::CameraPose {
                translation: cam.position,
                rotation: cam.rotation,
            };
            let mask: Vec<bool> = clean.iter().map(|&d| d > 0).collect();
            render::write_png16(&out.join("depth.png"), width, height, &depth)?;
            render::write_mask(&out.join("mask.png"), width, height, &mask)?;
            dexgrasp::output::write_atomic(
                &out.join("intrinsics.json"),
                serde_json::to_string_pretty(&k)?.as_bytes(),
            )?;
            dexgrasp::output::write_atomic(
                &out.join("camera_pose.json"),
                serde_json::to_string_pretty(&pose)?.as_bytes(),
            )?;
            if cloud {
                let input = dexgrasp::object::depth::DepthInput {
                    depth: out.join("depth.png"),
                    intrinsics: out.join("intrinsics.json"),
                    mask: Some(out.join("mask.png")),
                    mask_id: None,
                    camera_pose: Some(out.join("camera_pose.json")),
                };
                let (raw, _) = dexgrasp::object::depth::depth_cloud(&input)?;
                let labels: Vec<i64> = raw.points.iter().map(|p| o.closest(p).part as i64).collect();
                let normals = raw.normals.as_deref();
                dexgrasp::object::write_labelled_cloud(&o.parts, &out.join("view.ply"), &raw.points, normals, &labels)?;
            }
            eprintln!(
                "wrote {} of {} pixels on the object to {}",
                depth.iter().filter(|&&d| d > 0).count(),
                width * height,
                out.display()
            );
        }
    }
    Ok(())
}
