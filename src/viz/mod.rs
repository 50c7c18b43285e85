//! Visualization in rerun (feature `viz`, on by default). Domain types stay in the library;
//! this module converts them at the edge and logs them.
//!
//! Entity paths (object frame, metres):
//! - `object/parts/<part>`: the object's part meshes (static), one colour per part
//!   ([`PART_COLORS`] in part order); point clouds: `object/points` coloured by part.
//! - on the `grasp` timeline (sequence = rank in `grasps.json`): `grasp/hand` (posed hand
//!   mesh, every link closed), `grasp/contacts` (contact points, coloured by part),
//!   `grasp/normals` (object normals at the contacts, 1 cm arrows), `grasp/metrics` (text:
//!   metrics and energy terms) and `grasp/energy` (nine scalar series, [`TERM_NAMES`]).
//! - with `--trace N`, on the `iter` timeline: `trace/<candidate>/energy` (nine series) and
//!   `trace/<candidate>/total` (scalars every step) and `trace/<candidate>/hand` (the hand
//!   mesh every 10 steps).
use crate::energy::Terms;
use crate::error::{Error, Result};
use crate::hand::{HandModel, HandPose};
use crate::object::{Geometry, Object};
use crate::optim::anneal::TraceStep;
use crate::output::GraspRecord;
use std::path::Path;

/// RGB colours of parts 0, 1, 2, … (cycled).
pub const PART_COLORS: [[u8; 3]; 6] = [
    [200, 170, 120],
    [230, 120, 40],
    [90, 160, 220],
    [120, 190, 90],
    [200, 90, 160],
    [160, 160, 160],
];
/// Series order of the energy scalars (`…/energy`).
pub const TERM_NAMES: [&str; 9] = ["fc", "rank", "dis", "pen", "hpen", "spen", "joints", "part", "table"];
/// Colour of the hand.
pub const HAND_COLOR: [u8; 3] = [70, 110, 230];

fn rgba(i: usize) -> rerun::Rgba32 {
    let c = PART_COLORS[i % PART_COLORS.len()];
    rerun::Rgba32::from_rgb(c[0], c[1], c[2])
}

fn color(i: usize) -> rerun::Color {
    rerun::Color::from(rgba(i))
}

fn err<E: std::fmt::Display>(e: E) -> Error {
    Error::Viz(e.to_string())
}

/// A rerun recording. `prefix` is prepended to every entity path (bench: `bench/<k>/`).
pub struct Viz {
    rec: rerun::RecordingStream,
    pub prefix: String,
}

impl Viz {
    /// Record to an .rrd file.
    pub fn to_file(path: &Path) -> Result<Viz> {
        let rec = rerun::RecordingStreamBuilder::new("dexgrasp").save(path).map_err(err)?;
        Ok(Viz {
            rec,
            prefix: String::new(),
        })
    }
    /// Spawn a viewer (the `rerun` executable must be on PATH) and stream to it.
    pub fn spawn() -> Result<Viz> {
        let rec = rerun::RecordingStreamBuilder::new("dexgrasp").spawn().map_err(err)?;
        Ok(Viz {
            rec,
            prefix: String::new(),
        })
    }

    /// The object, static.
    pub fn log_object(&self, obj: &Object) -> Result<()> {
        match &obj.geometry {
            Geometry::Mesh { patches, .. } => {
                for (i, (name, pm)) in obj.parts.iter().zip(patches).enumerate() {
                    let Some(m) = pm else { continue };
                    let v: Vec<[f32; 3]> = m
                        .mesh
                        .vertices()
                        .iter()
                        .map(|p| [p.x as f32, p.y as f32, p.z as f32])
                        .collect();
                    let t: Vec<[u32; 3]> = m.mesh.indices().to_vec();
                    self.rec
                        .log_static(
                            format!("{}object/parts/{name}", self.prefix),
                            &rerun::Mesh3D::new(v)
                                .with_triangle_indices(t)
                                .with_albedo_factor(rgba(i)),
                        )
                        .map_err(err)?;
                }
            }
            Geometry::Cloud(c) => {
                let v: Vec<[f32; 3]> = c.points.iter().map(|p| [p.x as f32, p.y as f32, p.z as f32]).collect();
                let cols: Vec<rerun::Color> = c.labels.iter().map(|&l| color(l)).collect();
                self.rec
                    .log_static(
                        format!("{}object/points", self.prefix),
                        &rerun::Points3D::new(v).with_colors(cols).with_radii([0.0012f32]),
                    )
                    .map_err(err)?;
            }
        }
        Ok(())
    }

    fn hand_mesh(hand: &HandModel, pose: &HandPose) -> rerun::Mesh3D {
        let fk = hand.fk(pose);
        let m = hand.posed_mesh(&fk, 2);
        let v: Vec<[f32; 3]> = m
            .vertices
            .iter()
            .map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect();
        rerun::Mesh3D::new(v)
            .with_triangle_indices(m.faces)
            .with_albedo_factor(rerun::Rgba32::from_rgb(HAND_COLOR[0], HAND_COLOR[1], HAND_COLOR[2]))
    }

    fn log_terms(&self, path: &str, t: &Terms) -> Result<()> {
        // one entity, nine series (order of TERM_NAMES), so the viewer draws one plot
        let v = [t.fc, t.rank, t.dis, t.pen, t.hpen, t.spen, t.joints, t.part, t.table];
        self.rec
            .log_static(path, &rerun::SeriesLines::new().with_names(TERM_NAMES))
            .map_err(err)?;
        self.rec.log(path, &rerun::Scalars::new(v)).map_err(err)?;
        Ok(())
    }

    /// Bare poses (bench results) on the `grasp` timeline: hand meshes only.
    pub fn log_poses(&self, hand: &HandModel, poses: &[HandPose]) -> Result<()> {
        for (i, p) in poses.iter().enumerate() {
            self.rec.set_time_sequence("grasp", i as i64);
            self.rec
                .log(format!("{}grasp/hand", self.prefix), &Self::hand_mesh(hand, p))
                .map_err(err)?;
        }
        Ok(())
    }

    /// Grasps on the `grasp` timeline.
    pub fn log_grasps(&self, hand: &HandModel, obj: &Object, grasps: &[GraspRecord]) -> Result<()> {
        for g in grasps {
            self.rec.set_time_sequence("grasp", g.rank as i64);
            self.rec
                .log(
                    format!("{}grasp/hand", self.prefix),
                    &Self::hand_mesh(hand, &g.pose(hand)),
                )
                .map_err(err)?;
            let pts: Vec<[f32; 3]> = g.contacts.iter().map(|c| c.point.map(|x| x as f32)).collect();
            let cols: Vec<rerun::Color> = g
                .contacts
                .iter()
                .map(|c| color(obj.parts.iter().position(|p| *p == c.part).unwrap_or(0)))
                .collect();
            let labels: Vec<String> = g.contacts.iter().map(|c| format!("{} ({})", c.joint, c.part)).collect();
            self.rec
                .log(
                    format!("{}grasp/contacts", self.prefix),
                    &rerun::Points3D::new(pts.clone())
                        .with_colors(cols)
                        .with_radii([0.002f32])
                        .with_labels(labels),
                )
                .map_err(err)?;
            let vecs: Vec<[f32; 3]> = g.contacts.iter().map(|c| c.normal.map(|x| (x * 0.01) as f32)).collect();
            self.rec
                .log(
                    format!("{}grasp/normals", self.prefix),
                    &rerun::Arrows3D::from_vectors(vecs).with_origins(pts),
                )
                .map_err(err)?;
            let text = serde_json::to_string_pretty(&serde_json::json!({
                "energy": g.energy, "energy_terms": g.energy_terms, "metrics": g.metrics,
            }))
            .unwrap_or_default();
            self.rec
                .log(format!("{}grasp/metrics", self.prefix), &rerun::TextDocument::new(text))
                .map_err(err)?;
            self.log_terms(&format!("{}grasp/energy", self.prefix), &g.energy_terms)?;
        }
        Ok(())
    }

    /// One candidate's optimizer trace on the `iter` timeline.
    pub fn log_trace(&self, hand: &HandModel, candidate: usize, trace: &[TraceStep]) -> Result<()> {
        for s in trace {
            self.rec.set_time_sequence("iter", s.iter as i64);
            self.log_terms(&format!("{}trace/{candidate}/energy", self.prefix), &s.terms)?;
            self.rec
                .log(
                    format!("{}trace/{candidate}/total", self.prefix),
                    &rerun::Scalars::single(s.energy),
                )
                .map_err(err)?;
            if s.iter % 10 == 0 {
                self.rec
                    .log(
                        format!("{}trace/{candidate}/hand", self.prefix),
                        &Self::hand_mesh(hand, &s.pose),
                    )
                    .map_err(err)?;
            }
        }
        Ok(())
    }

    /// Flush everything to the sink.
    pub fn flush(&self) -> Result<()> {
        self.rec.flush_blocking().map_err(err)
    }
}
