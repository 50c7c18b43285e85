//! Visualization in rerun (feature `viz`, on by default). Domain types stay in the library;
//! this module converts them at the edge and logs them.
//!
//! Entity paths (object frame, metres):
//! - `object/parts/<part>`: the object's part meshes (static), one colour per part
//!   ([`PART_COLORS`] in part order); point clouds: `object/points` coloured by part.
//! - on the `grasp` timeline (sequence = rank in `grasps.json`): `grasp/hand` (posed hand
//!   mesh, every link closed), `grasp/contacts` (contact points, coloured by part),
//!   `grasp/normals` (object normals at the contacts, 1 cm arrows), `grasp/metrics` (text:
//!   metrics and energy terms) and `grasp/energy` (one scalar series per term, [`TERM_NAMES`]).
//! - with `--trace N`, on the `iter` timeline: `trace/<candidate>/energy` (one series per term) and
//!   `trace/<candidate>/total` (scalars every step) and `trace/<candidate>/hand` (the hand
//!   mesh every 10 steps).
//! - `plan` (world frame, z up): `scene/bin` (boxes), `scene/objects/<id>` (meshes: the
//!   target green, top-level obstructors red, other obstructors orange, the rest grey),
//!   `scene/camera` (pinhole at its pose) with `scene/camera/depth` (depth image, mm) and
//!   `scene/camera/instances` (segmentation by id), `scene/camera/edges` (2D arrows from each
//!   occluder's contact pixel label), `plan/step/<k>/hand` (the grasp of step k, world frame)
//!   and `plan/summary` (text: status, paths, order).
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
pub const TERM_NAMES: [&str; 10] = Terms::NAMES;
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

    /// A plan on its scene (see the module docs for the entity paths).
    pub fn log_plan(
        &self,
        hand: &HandModel,
        state: &crate::plan::world::SceneState,
        depth: &[u16],
        instances: &[u16],
        plan: &crate::plan::planner::Plan,
    ) -> Result<()> {
        let r = &self.rec;
        let p = &self.prefix;
        let (centres, halves): (Vec<[f32; 3]>, Vec<[f32; 3]>) = state
            .scene
            .bin
            .boxes()
            .iter()
            .map(|(c, h)| {
                (
                    [c.x as f32, c.y as f32, c.z as f32],
                    [h.x as f32, h.y as f32, h.z as f32],
                )
            })
            .unzip();
        r.log_static(
            format!("{p}scene/bin"),
            &rerun::Boxes3D::from_centers_and_half_sizes(centres, halves)
                .with_colors([rerun::Color::from(rerun::Rgba32::from_rgb(120, 120, 120))]),
        )
        .map_err(err)?;
        let anc: Vec<u16> = plan
            .steps
            .iter()
            .filter(|s| s.role == crate::plan::planner::Role::Obstructor)
            .map(|s| s.object)
            .collect();
        for o in &state.objects {
            let c = if o.id == plan.target {
                [60, 200, 90]
            } else if plan.top_objects.contains(&o.id) && !plan.top_objects.contains(&plan.target) {
                [220, 60, 60]
            } else if anc.contains(&o.id) {
                [240, 150, 40]
            } else {
                [170, 170, 170]
            };
            let Geometry::Mesh { components, .. } = &o.model.object.geometry else {
                continue;
            };
            for (k, m) in components.iter().enumerate() {
                let v: Vec<[f32; 3]> = m
                    .mesh
                    .vertices()
                    .iter()
                    .map(|q| {
                        let w = o.pose.apply(&crate::math::V3::new(q.x, q.y, q.z));
                        [w.x as f32, w.y as f32, w.z as f32]
                    })
                    .collect();
                r.log_static(
                    format!("{p}scene/objects/{}/{k}", o.id),
                    &rerun::Mesh3D::new(v)
                        .with_triangle_indices(m.mesh.indices().to_vec())
                        .with_albedo_factor(rerun::Rgba32::from_rgb(c[0], c[1], c[2])),
                )
                .map_err(err)?;
            }
        }
        let cam = &state.scene.camera;
        let rc = cam.r_wc();
        // rerun's Mat3x3 is built from columns
        let cols = [0, 1, 2].map(|j| [rc[(0, j)] as f32, rc[(1, j)] as f32, rc[(2, j)] as f32]);
        let pos = [cam.position[0] as f32, cam.position[1] as f32, cam.position[2] as f32];
        r.log_static(
            format!("{p}scene/camera"),
            &rerun::Transform3D::from_translation_mat3x3(pos, cols),
        )
        .map_err(err)?;
        r.log_static(
            format!("{p}scene/camera"),
            &rerun::Pinhole::from_focal_length_and_resolution(
                [cam.fx as f32, cam.fy as f32],
                [cam.width as f32, cam.height as f32],
            )
            .with_principal_point([cam.cx as f32, cam.cy as f32]),
        )
        .map_err(err)?;
        let wh = [cam.width, cam.height];
        let d: Vec<u8> = depth.iter().flat_map(|x| x.to_le_bytes()).collect();
        r.log_static(
            format!("{p}scene/camera/depth"),
            &rerun::DepthImage::from_gray16(d, wh).with_meter(1000.0),
        )
        .map_err(err)?;
        let i: Vec<u8> = instances.iter().flat_map(|x| x.to_le_bytes()).collect();
        r.log_static(
            format!("{p}scene/camera/instances"),
            &rerun::SegmentationImage::new(
                i,
                rerun::datatypes::ImageFormat::segmentation(wh, rerun::datatypes::ChannelDatatype::U16),
            ),
        )
        .map_err(err)?;
        let marks: Vec<(f32, f32, String)> = plan
            .edges
            .iter()
            .filter_map(|e| {
                e.contact_px.map(|c| {
                    (
                        c[0] as f32,
                        c[1] as f32,
                        format!("{}→{} {}", e.occluder, e.occluded, e.severity),
                    )
                })
            })
            .collect();
        if !marks.is_empty() {
            r.log_static(
                format!("{p}scene/camera/edges"),
                &rerun::Points2D::new(marks.iter().map(|m| [m.0, m.1]))
                    .with_labels(marks.iter().map(|m| m.2.clone()))
                    .with_radii([3.0f32]),
            )
            .map_err(err)?;
        }
        for (k, st) in plan.steps.iter().enumerate() {
            if let Some(g) = &st.grasp {
                let pose = HandPose {
                    translation: g.wrist.t(),
                    rotation: g.wrist.r(),
                    joints: g.joints.clone(),
                };
                r.log_static(format!("{p}plan/step/{k}/hand"), &Self::hand_mesh(hand, &pose))
                    .map_err(err)?;
            }
        }
        let order: Vec<String> = plan
            .steps
            .iter()
            .map(|s| format!("{} ({}, {})", s.object, s.name, s.role))
            .collect();
        let text = format!(
            "target {} ({}): {} · {} · top-level {:?}\npaths: {:?}\norder: {}",
            plan.target,
            plan.target_name,
            plan.status,
            plan.difficulty_name(),
            plan.top_objects,
            plan.paths,
            order.join(" → ")
        );
        r.log_static(format!("{p}plan/summary"), &rerun::TextDocument::new(text))
            .map_err(err)?;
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
        // one entity, one series per term (order of TERM_NAMES), so the viewer draws one plot
        let v = t.values();
        self.rec
            .log_static(path, &rerun::SeriesLines::new().with_names(TERM_NAMES))
            .map_err(err)?;
        self.rec.log(path, &rerun::Scalars::new(v)).map_err(err)?;
        Ok(())
    }

    /// A hand at its open pose in the canonical frame: link shapes (`hand/shapes`), contact
    /// candidates with their normals (`hand/contacts`, coloured by digit), collision spheres
    /// (`hand/spheres`) and, for a MANO hand, the skinned mesh (`hand/mano`).
    pub fn log_hand(&self, hand: &HandModel) -> Result<()> {
        let pose = HandPose {
            translation: crate::math::V3::zeros(),
            rotation: crate::math::M3::identity(),
            joints: hand.open_pose(),
        };
        let fk = hand.fk(&pose);
        self.rec
            .log("hand/shapes", &Self::hand_mesh(hand, &pose))
            .map_err(err)?;
        let digit = |f: crate::hand::Finger| {
            std::iter::once(crate::hand::Finger::Palm)
                .chain(crate::hand::Finger::DIGITS)
                .position(|d| d == f)
                .unwrap_or(0)
        };
        let f32s = |p: crate::math::V3| [p.x as f32, p.y as f32, p.z as f32];
        let pts: Vec<[f32; 3]> = hand
            .contacts
            .iter()
            .map(|c| f32s(fk.point(c.joint, &c.point)))
            .collect();
        let cols: Vec<rerun::Color> = hand.contacts.iter().map(|c| color(digit(c.finger))).collect();
        self.rec
            .log(
                "hand/contacts",
                &rerun::Points3D::new(pts.clone())
                    .with_colors(cols)
                    .with_radii([0.0015f32]),
            )
            .map_err(err)?;
        let normals: Vec<[f32; 3]> = hand
            .contacts
            .iter()
            .map(|c| f32s(fk.dir(c.joint, &c.normal) * 0.006))
            .collect();
        self.rec
            .log(
                "hand/contact_normals",
                &rerun::Arrows3D::from_vectors(normals).with_origins(pts),
            )
            .map_err(err)?;
        let centres: Vec<[f32; 3]> = hand
            .spheres
            .iter()
            .map(|s| f32s(fk.point(s.joint, &s.center)))
            .collect();
        let radii: Vec<f32> = hand.spheres.iter().map(|s| s.radius as f32).collect();
        self.rec
            .log("hand/spheres", &rerun::Points3D::new(centres).with_radii(radii))
            .map_err(err)?;
        if let Some(m) = hand.mano_mesh(&pose) {
            let v: Vec<[f32; 3]> = m.vertices.iter().map(|p| f32s(*p)).collect();
            self.rec
                .log("hand/mano", &rerun::Mesh3D::new(v).with_triangle_indices(m.faces))
                .map_err(err)?;
        }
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
