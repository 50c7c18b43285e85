//! The objects of scenes, loaded once: the mesh, its rigid body (convex decomposition) for
//! the bin physics, its body in the articulated hold test, its hull area for model-free
//! perception and its distance grid for pose fitting.
use crate::error::{Error, Result};
use crate::object::{Geometry, Object};
use crate::plan::fit::FitModel;
use crate::sim::hold::{HoldObject, HoldParams};
use crate::sim::rigid::{SimObject, SimParams};
use parry3d_f64::math::Vector as PV;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// A model with what the planner derives from it once.
pub struct Model {
    pub path: PathBuf,
    pub object: Arc<Object>,
    pub body: SimObject,
    /// Its body in the articulated hold test ([`crate::sim::hold`]), for library grasps.
    pub hold: HoldObject,
    /// Surface area of the convex hull of the model (m²).
    pub hull_area: f64,
    /// Distance grid and samples for pose fitting ([`crate::plan::fit`]), built on first use.
    fit: std::sync::OnceLock<FitModel>,
}

impl Model {
    /// Expected silhouette area (m²) for perception: Cauchy's mean projected area of the
    /// convex hull, S/4.
    pub fn prior_area(&self) -> f64 {
        self.hull_area / 4.0
    }

    /// What pose fitting needs of the model (built once, on first use).
    pub fn fit_model(&self) -> &FitModel {
        self.fit.get_or_init(|| FitModel::new(&self.object))
    }
}

/// Models loaded once per canonical path and shared (scenes reuse the same files many
/// times; scene generation, planning and execution all load through one cache).
#[derive(Default)]
pub struct ModelCache {
    map: Mutex<HashMap<PathBuf, Arc<Model>>>,
}

/// Surface area (m²) of the convex hull of a mesh object's vertices.
pub fn hull_area(obj: &Object) -> f64 {
    let Geometry::Mesh { components, .. } = &obj.geometry else {
        return 0.0;
    };
    let pts: Vec<PV> = components
        .iter()
        .flat_map(|c| c.mesh.vertices().iter().copied())
        .collect();
    let (v, f) = parry3d_f64::transformation::convex_hull(&pts);
    f.iter()
        .map(|t| {
            let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
            (b - a).cross(c - a).length() / 2.0
        })
        .sum()
}

impl ModelCache {
    pub fn get(&self, path: &Path) -> Result<Arc<Model>> {
        let key = path.canonicalize().map_err(|e| Error::io(path, e))?;
        if let Some(m) = self
            .map
            .lock()
            .map_err(|_| Error::Scene("cache poisoned".into()))?
            .get(&key)
        {
            return Ok(m.clone());
        }
        let object = Object::load(&key, 1.0)?;
        if object.is_cloud() {
            return Err(Error::Scene(format!(
                "{}: scenes need mesh objects (a point cloud has no surface to render)",
                path.display()
            )));
        }
        let object = Arc::new(object);
        let body = SimObject::new(&object, &SimParams::default())?;
        let hold = HoldObject::new(&object, &HoldParams::default())?;
        let m = Arc::new(Model {
            path: key.clone(),
            hull_area: hull_area(&object),
            object,
            body,
            hold,
            fit: Default::default(),
        });
        let mut map = self.map.lock().map_err(|_| Error::Scene("cache poisoned".into()))?;
        Ok(map.entry(key).or_insert(m).clone())
    }
}
