//! `dexgrasp hand check`: what a hand file gives the optimizer — its DoFs and limits, links,
//! contact candidates and collision spheres per digit — and, for a hand made from a MANO
//! file, how closely the fitted shapes follow the mesh.
use super::HandPose;
use super::model::{Finger, HandModel, Shape};
use crate::math::M3;
use std::fmt::Write;

/// Distances (m) of the MANO template's vertices (at the rest pose) to the hand's collision
/// shapes: positive outside them.
#[derive(Debug, Clone, serde::Serialize)]
pub struct MeshFit {
    pub vertices: usize,
    pub median_abs: f64,
    pub p95_abs: f64,
    pub max_abs: f64,
}

impl HandModel {
    /// How far the MANO mesh lies from the fitted shapes at rest; `None` for other hands.
    pub fn mano_mesh_fit(&self) -> Option<MeshFit> {
        let m = self.mano.as_ref()?;
        let rest = HandPose {
            translation: m.rest_joints[0],
            rotation: M3::identity(),
            joints: vec![0.0; self.ndof()],
        };
        let fk = self.fk(&rest);
        let mut d: Vec<f64> = m.v_shaped.iter().map(|p| self.sdf(&fk, p).0.abs()).collect();
        d.sort_by(f64::total_cmp);
        let q = |x: f64| d[((d.len() - 1) as f64 * x).round() as usize];
        Some(MeshFit {
            vertices: d.len(),
            median_abs: q(0.5),
            p95_abs: q(0.95),
            max_abs: q(1.0),
        })
    }

    /// A readable summary: DoFs (axis in the joint frame, limits and open angle), links,
    /// contact candidates and spheres per digit, self-collision pairs, the MANO fit.
    pub fn check_report(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "hand '{}': {} joints, {} DoFs, {} links",
            self.name,
            self.joints.len(),
            self.ndof(),
            self.links.len()
        );
        if !self.frame.is_empty() {
            let _ = writeln!(s, "frame: {}", self.frame);
        }
        let _ = writeln!(
            s,
            "{:<20} {:<10} {:>24} {:>8} {:>8} {:>8}",
            "dof", "joint", "axis", "lo", "hi", "open"
        );
        for d in &self.dofs {
            let a = d.axis;
            let _ = writeln!(
                s,
                "{:<20} {:<10} {:>24} {:>8.3} {:>8.3} {:>8.3}",
                d.name,
                self.joints[d.joint].name,
                format!("({:.3}, {:.3}, {:.3})", a.x, a.y, a.z),
                d.lo,
                d.hi,
                d.open
            );
            if let Some(m) = d.mimic {
                let _ = writeln!(
                    s,
                    "{:<20} = {} × {} + {} (coupled)",
                    "", m.multiplier, self.dofs[m.source].name, m.offset
                );
            }
        }
        let _ = writeln!(s, "{:<10} {:<7} shape", "link", "digit");
        for l in &self.links {
            let shape = match &l.shape {
                Shape::Capsule { a, b, radius } => {
                    format!(
                        "capsule length {:.1} mm, radius {:.1} mm",
                        (b - a).norm() * 1e3,
                        radius * 1e3
                    )
                }
                Shape::RoundedBox { half, radius, .. } => format!(
                    "rounded box {:.1} × {:.1} × {:.1} mm, radius {:.1} mm",
                    (half.x + radius) * 2e3,
                    (half.y + radius) * 2e3,
                    (half.z + radius) * 2e3,
                    radius * 1e3
                ),
            };
            let _ = writeln!(s, "{:<10} {:<7} {shape}", self.joints[l.joint].name, l.finger.name());
        }
        let _ = write!(s, "contact candidates: {} (", self.contacts.len());
        let digits = std::iter::once(Finger::Palm).chain(Finger::DIGITS);
        let per: Vec<String> = digits
            .clone()
            .map(|f| {
                format!(
                    "{} {}",
                    f.name(),
                    self.contacts.iter().filter(|c| c.finger == f).count()
                )
            })
            .collect();
        let _ = writeln!(s, "{})", per.join(", "));
        let per: Vec<String> = digits
            .map(|f| format!("{} {}", f.name(), self.spheres.iter().filter(|c| c.finger == f).count()))
            .collect();
        let _ = writeln!(s, "collision spheres: {} ({})", self.spheres.len(), per.join(", "));
        let _ = writeln!(
            s,
            "self-collision pairs: {}, palm checks: {}",
            self.self_pairs.len(),
            self.palm_checks.len()
        );
        if let Some(m) = &self.mano {
            let _ = writeln!(
                s,
                "MANO: {} side, {} vertices, {} faces, betas {:?}",
                if m.model.side == super::Side::Right {
                    "right"
                } else {
                    "left"
                },
                m.model.n_vertices(),
                m.model.faces.len(),
                m.betas
            );
            if let Some(f) = self.mano_mesh_fit() {
                let _ = writeln!(
                    s,
                    "mesh to shapes at rest: median {:.2} mm, 95 % {:.2} mm, max {:.2} mm",
                    f.median_abs * 1e3,
                    f.p95_abs * 1e3,
                    f.max_abs * 1e3
                );
            }
        }
        s
    }
}
