//! Every weight, schedule and threshold, as documented config structs with `Default`.
//! A `--config FILE.json` may override any subset (missing fields keep their defaults);
//! the values used are written into `grasps.json`.
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Energy weights: `E = Σ w_term · E_term` (see each term in [`crate::energy`]).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct Weights {
    /// Force closure (net wrench of unit normal forces), DexGraspNet weight 1; off by default:
    /// on the YCB development objects in MuJoCo's hold test, the friction-cone term alone
    /// (weight 100, fc 0) held 11 of 64 grasps, with fc 1 beside it 7 of 64 (before the
    /// validity filters; experiments/README.md).
    pub fc: f64,
    /// Friction-cone load residual (per N², [`crate::energy::cone`]); 0 skips the term. On the
    /// YCB development objects in MuJoCo: weight 0 / 1 / 10 / 100 held 3 / 4 / 7 / 7 of 64.
    pub cone: f64,
    /// Grasp-matrix rank term (keeps `G Gᵀ` well conditioned).
    pub rank: f64,
    /// Contact distance to the target part (per metre), DexGraspNet weight 100.
    pub dis: f64,
    /// Object points inside the hand (per metre of depth), DexGraspNet weight 100.
    pub pen: f64,
    /// Hand spheres inside the object (per metre of depth).
    pub hpen: f64,
    /// Self-penetration between digits (per metre), DexGraspNet weight 10.
    pub spen: f64,
    /// Joint-limit violation (per radian), DexGraspNet weight 1.
    pub joints: f64,
    /// Hand within `part_margin` of a non-target part (per metre).
    pub part: f64,
    /// Hand below the table plane (per metre); only when a table is given.
    pub table: f64,
}

impl Weights {
    /// Weights in the order of [`crate::energy::Terms::NAMES`].
    pub fn values(&self) -> [f64; 10] {
        [
            self.fc,
            self.cone,
            self.rank,
            self.dis,
            self.pen,
            self.hpen,
            self.spen,
            self.joints,
            self.part,
            self.table,
        ]
    }
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            fc: 0.0,
            cone: 100.0,
            rank: 1.0,
            dis: 100.0,
            pen: 100.0,
            hpen: 300.0,
            spen: 10.0,
            joints: 1.0,
            part: 100.0,
            table: 100.0,
        }
    }
}

/// Energy-term constants.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct EnergyParams {
    /// Object surface points used for object-into-hand penetration (farthest point sampling).
    pub object_points: usize,
    /// Rank term threshold ε on the eigenvalues of `G Gᵀ` (m² for the torque block).
    pub rank_eps: f64,
    /// Distance (m) the hand keeps from non-target parts.
    pub part_margin: f64,
    /// Optional table plane `n·x = h` in the object frame: `[nx, ny, nz, h]`; the hand must
    /// stay on the side `n·x > h`.
    pub table: Option<[f64; 4]>,
    /// Friction coefficient of the cone term (below the hold test's 0.6, as BODex's 0.1 is).
    pub cone_mu: f64,
    /// Price ρ of the normal forces in the cone term (per N², dimensionless ratio to the load²).
    pub cone_rho: f64,
    /// Load the cone term's contacts must resist along each axis (N): the hold test's
    /// 0.1 kg × 10 m/s².
    pub cone_load: f64,
    /// Distance-grid spacing bounds (m); the spacing is chosen per object within them.
    pub grid_min_spacing: f64,
    pub grid_max_spacing: f64,
    /// Target number of grid nodes (controls the chosen spacing).
    pub grid_nodes: usize,
    /// Margin (m) of the grid box around the object.
    pub grid_margin: f64,
}

impl Default for EnergyParams {
    fn default() -> Self {
        EnergyParams {
            object_points: 2000,
            rank_eps: 2e-4,
            part_margin: 0.008,
            table: None,
            cone_mu: 0.3,
            cone_rho: 0.01,
            cone_load: 1.0,
            grid_min_spacing: 0.0015,
            grid_max_spacing: 0.004,
            grid_nodes: 400_000,
            grid_margin: 0.04,
        }
    }
}

/// Initialization around the target part (DexGraspNet recipe, scaled to a human hand).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct InitParams {
    /// Outward inflation of the target part's convex hull (m).
    pub hull_inflation: f64,
    /// Palm-centre stand-off from the inflated hull, uniform in `[lo, hi]` (m).
    pub standoff: [f64; 2],
    /// Half-angle of the palm-direction jitter cone (rad).
    pub cone: f64,
    /// Joint jitter σ as a fraction of each joint's range (truncated normal at ±2σ).
    pub joint_sigma: f64,
    /// Selected contacts besides the thumb's, each on a different finger (1–4).
    pub finger_contacts: usize,
    /// Probability that an elongated part's start has its knuckle axis along the part's
    /// principal axis (`optim::init` docs); 0: a uniform roll always (and no extra draws).
    /// Off by default: at 0.5 (development objects, MuJoCo, 16 grasps each, seed 3) the YCB
    /// hard cases held 46 → 53 of 64 (the wide can 11 → 16, the fork 10 → 12; the cups are
    /// not elongated) but the procedural handles 94 → 78 of 128 (mugs 35 → 18 of 64: four
    /// fingers along a loop handle do not fit through it) (`experiments/README.md`).
    pub axis_align: f64,
    /// σ of the roll about that alignment (rad).
    pub axis_jitter: f64,
    /// A part is elongated when λ₁ / λ₂ of its samples' covariance is at least this.
    pub axis_min_ratio: f64,
    /// A proposed start (a learned proposer's) is first moved out of the object until no
    /// hand sphere reaches more than this far into it (m; [`crate::optim::driver::clear_start`]);
    /// 0: proposals start where they are proposed. Off by default: at 0.002 (one-view clouds of
    /// the development meshes, the view-trained diffusion model, 80 iterations) delivered rose
    /// 81.6 → 88.7 % but held fell 42.6 → 25.6 % (`experiments/train/README.md`).
    pub proposal_clearance: f64,
    /// With a table plane (`energy.table`) or scene obstacles
    /// ([`crate::energy::EnergyModel::set_obstacles`]), a hull start is drawn up to this many
    /// times until no hand sphere lies below the table or inside an obstacle; when none is
    /// clear, the draw reaching least into them is kept (1: the first draw, as without a
    /// scene). A start from under the table cannot get out: the object is in the way.
    pub scene_tries: usize,
}

impl Default for InitParams {
    fn default() -> Self {
        InitParams {
            hull_inflation: 0.01,
            standoff: [0.02, 0.04],
            cone: 30f64.to_radians(),
            joint_sigma: 0.1,
            finger_contacts: 3,
            axis_align: 0.0,
            axis_jitter: 20f64.to_radians(),
            axis_min_ratio: 2.0,
            proposal_clearance: 0.0,
            scene_tries: 16,
        }
    }
}

/// Annealing (RMSProp-scaled gradient steps, contact switching, Metropolis acceptance).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct AnnealParams {
    /// Number of annealing iterations.
    pub iterations: usize,
    /// Step size `s₀ · decay^⌊t/step_period⌋` (units of each parameter: m or rad).
    pub step_size: f64,
    pub step_decay: f64,
    pub step_period: usize,
    /// RMSProp: `ema ← μ g² + (1 − μ) ema`, step `= s g / (√ema + 1e-6)`.
    pub rmsprop_mu: f64,
    /// Temperature `T₀ · decay^⌊t/temp_period⌋`.
    pub temperature: f64,
    pub temp_decay: f64,
    pub temp_period: usize,
    /// Probability that each contact slot is resampled at a step.
    pub switch_probability: f64,
    /// Scale applied to the rotation and joint steps relative to translation.
    pub rotation_scale: f64,
    pub joint_scale: f64,
}

impl AnnealParams {
    /// The last `k` iterations of this schedule as a schedule of its own (refinement of a
    /// proposal): `k` iterations starting at step size `s₀ · decay^⌊(N − k)/step_period⌋` and
    /// temperature `T₀ · decay^⌊(N − k)/temp_period⌋`, N = `iterations`. Periods are kept, so
    /// the later decays fall where they fell in the whole schedule up to the phase shift.
    pub fn tail(&self, k: usize) -> AnnealParams {
        let skip = self.iterations.saturating_sub(k);
        let mut p = self.clone();
        p.iterations = k;
        p.step_size *= self.step_decay.powi((skip / self.step_period.max(1)) as i32);
        p.temperature *= self.temp_decay.powi((skip / self.temp_period.max(1)) as i32);
        p
    }
}

impl Default for AnnealParams {
    fn default() -> Self {
        AnnealParams {
            iterations: 400,
            step_size: 0.004,
            step_decay: 0.95,
            step_period: 25,
            rmsprop_mu: 0.98,
            temperature: 18.0,
            temp_decay: 0.95,
            temp_period: 10,
            switch_probability: 0.2,
            rotation_scale: 2.0,
            joint_scale: 5.0,
        }
    }
}

/// Quasi-Newton polish (argmin L-BFGS with More–Thuente line search).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct PolishParams {
    /// Maximum L-BFGS iterations (0 disables the polish).
    pub iterations: u64,
    /// L-BFGS memory.
    pub memory: usize,
}

impl Default for PolishParams {
    fn default() -> Self {
        PolishParams {
            iterations: 60,
            memory: 7,
        }
    }
}

/// Validity thresholds applied to the exact (not grid) metrics of a finished grasp.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct ValidityParams {
    /// Largest allowed penetration, either direction (mm).
    pub max_penetration_mm: f64,
    /// With a scene (table plane, obstacles): largest allowed reach of a hand sphere below the
    /// table or into an obstacle (mm; the planner's clearance tolerance,
    /// [`crate::plan::planner::PlanParams::collision_tol`]).
    pub max_scene_penetration_mm: f64,
    /// Fewest digits (thumb counts, palm does not) within `contact_mm` of the object. (On the
    /// YCB development objects, grasps touching with 4 digits held 31 % of the time in MuJoCo,
    /// with all 5 74 %; 5 held no more grasps in all, and almost no mug-handle grasp has 5.)
    pub min_fingers: usize,
    /// Contact distance (mm): hand surface within this of the object counts as contact.
    pub contact_mm: f64,
    /// Smallest share of contacts on the target part (partial requests only).
    pub min_target_share: f64,
    /// Within each group of the output's order (holding, then the fill's groups;
    /// [`crate::optim::driver`]), grasps with at least this share of their contacts on the
    /// requested part come first (partial requests). 0.8: the share of the "≥ 3 digits and
    /// ≥ 80 % on the part" figure. On the development handles (four procedural mugs and four
    /// saucepans, 16 grasps each, seed 3; `experiments/README.md`, eighteenth session) that
    /// figure rose 108 → 116 of 128 and MuJoCo holds fell 115 → 113; applied to the holding
    /// group alone it gained 1 and cost none.
    pub preferred_target_share: f64,
    /// Largest relative residual of the hold test's loads over the grasp's contacts
    /// ([`crate::optim::stages::load_residual`]) for a grasp to be predicted to hold
    /// (`metrics.holds`; such grasps come first and the driver runs until it has enough of
    /// them) where the settle check does not run (`settle_check` off; else
    /// `max_load_residual_settled`).
    /// Tuned on the YCB development objects in MuJoCo: of 64 grasps, those at ≤ 0.07 held
    /// 69 %, ≤ 0.10 54 %, all 27 % (experiments/README.md).
    pub max_load_residual: f64,
    /// The load check's threshold where the settle check also runs (it catches the grasps a
    /// looser load check lets through). 0.15 from the YCB development objects in MuJoCo: of
    /// the grasps of the pipeline without the settle check, those between 0.07 and 0.15 held
    /// 21 of 21, those above 1 of 3; with the settle check, 0.15 held 90.6 %, 0.07 87.5 %
    /// (`experiments/README.md`).
    pub max_load_residual_settled: f64,
    /// Candidates tried at most, as a multiple of the requested number (the loop stops
    /// earlier once enough grasps are predicted to hold). 8 from a development sweep (YCB
    /// development objects, 16 grasps each, seed 3, rapier hold test): 4× held 78.1 %, 8×
    /// 88.3 % (89.1 % with the touch guard of `stages.touch_iterations`).
    pub max_candidates_factor: usize,
    /// Run the settle check where it applies (`eval::validate::synthesize_settled`: the
    /// candidates that pass the load check; a point cloud is simulated as the surface
    /// reconstructed from its distance grid); `metrics.holds` then needs both.
    pub settle_check: bool,
    /// A point cloud's body in the settle check and the hold test is the zero level set of its
    /// signed distance sampled on a grid this many times finer than the energy's distance grid
    /// (same box; 1: that grid itself), closed by surface nets. 1 (twenty-seventh session,
    /// `experiments/README.md`, "The cloud's simulated surface on a finer grid"): 2 held 124
    /// against 116 of 160 on the development clouds in MuJoCo, within their noise, and 254
    /// against 277 of 384 on the held-out YCB test clouds measured after it, so the earlier
    /// surface stays. K > 1 costs K³ × the grid's nodes once per cloud.
    pub cloud_surface_refine: usize,
    /// Largest displacement of the object at the end of the squeeze (mm) for a grasp to be
    /// predicted to hold, where the settle check runs ([`crate::optim::Screen`]). 5 mm / 10°
    /// from the YCB development objects (rapier: settled grasps held 103 of 103 at 5 mm; in
    /// MuJoCo 96.1 %, 98.7 % at 3 mm with a third more rejected; `experiments/README.md`).
    pub max_settle_mm: f64,
    /// Largest rotation of the object at the end of the squeeze (degrees), with
    /// `max_settle_mm`.
    pub max_settle_deg: f64,
    /// Where the settle check runs, also put the candidates that settled through the whole
    /// articulated hold test (`sim::hold::hold_test`, the six loads of issue 9's protocol);
    /// `metrics.holds` then needs it to hold (`metrics.hold_test`), and the fill takes those
    /// that settled but failed it first. On by default (twelfth session), with the larger
    /// candidate budget `max_candidates_factor_hold_check`: chosen on the development objects
    /// alone (MuJoCo, 16 grasps each, seed 3): YCB hard cases (`sets/ycb_dev_hard.txt`) 46 →
    /// 54 of 64 held, procedural handles 94 → 96 of 128, YCB development set 116 → 116 of 128
    /// (266 / 320 against 256). Alone, at the old budget, it sharpened the prediction but not
    /// the grasps (45 / 64, 97 / 128): too few candidates pass it (`experiments/README.md`).
    /// Costs 1.5–3× the synthesis time.
    pub hold_check: bool,
    /// The candidate budget (a multiple of the requested number) where the hold check runs
    /// (`hold_check`; meshes and clouds): it rejects more candidates than the load and settle checks,
    /// so it needs more of them. 16 with `hold_check` from the development objects (above);
    /// elsewhere (`settle_check` or `hold_check` off) `max_candidates_factor`.
    pub max_candidates_factor_hold_check: usize,
}

impl ValidityParams {
    /// The settle check's verdict on the object's motion at the end of the squeeze (mm,
    /// degrees): within `max_settle_mm` and `max_settle_deg`.
    pub fn settled(&self, displacement_mm: f64, rotation_deg: f64) -> bool {
        displacement_mm <= self.max_settle_mm && rotation_deg <= self.max_settle_deg
    }
}

impl Default for ValidityParams {
    fn default() -> Self {
        ValidityParams {
            max_penetration_mm: 5.0,
            max_scene_penetration_mm: 3.0,
            min_fingers: 3,
            contact_mm: 5.0,
            min_target_share: 0.6,
            preferred_target_share: 0.8,
            max_load_residual: 0.07,
            max_load_residual_settled: 0.15,
            max_candidates_factor: 8,
            settle_check: true,
            cloud_surface_refine: 1,
            max_settle_mm: 5.0,
            max_settle_deg: 10.0,
            hold_check: true,
            max_candidates_factor_hold_check: 16,
        }
    }
}

/// Children of holding grasps ([`crate::optim::driver`]): while the hull (or proposer)
/// starts' holding yield is below `max_yield`, a share of every round after the first starts
/// from a perturbed copy of a *parent* instead of a hull start, and is refined by a short
/// tail of the annealing schedule. Where few hull starts hold (a mug's handle, a thin bowl),
/// the neighbourhood of one that does holds far more often than a fresh start. The parents,
/// taken in turn: the grasps predicted to hold so far (those with `min_parent_share` of their
/// contacts on the part first, then best energy), then those that settled and held at least
/// [`crate::optim::driver::FILL_MIN_DIRECTIONS`] push directions before failing the hold test
/// (most first). Rounds have at most `round_factor × num` candidates while children run.
/// Within each group of the output's order, children come after the hull starts. The
/// perturbation, in the object frame:
/// wrist translation `t + σ_t ξ` (ξ ~ N(0, I₃)), rotation `exp([σ_r ζ]ₓ) R` (ζ ~ N(0, I₃),
/// σ_r in rad), joints `q + σ_q η` clamped to the limits; the parent's selected contacts.
/// A child passes every check a hull candidate does.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct ReseedParams {
    /// Share of each round after the first that starts from a parent (when one exists);
    /// 0 turns children off.
    pub share: f64,
    /// σ_t of the wrist translation (m, per axis).
    pub translation_m: f64,
    /// σ_r of the wrist rotation (degrees, per axis of the rotation vector).
    pub rotation_deg: f64,
    /// σ_q of each joint angle (rad).
    pub joint_rad: f64,
    /// Children start only while the hull (or proposer) starts' holding yield so far is below
    /// this: where enough of them hold, children (near copies of few parents) would only
    /// narrow the grasps and repeat their parents' errors.
    pub max_yield: f64,
    /// Parents with at least this share of their contacts on the requested part come first
    /// (then the others): the children of a grasp that wraps past a handle's edge wrap past
    /// it too. 0.8: the share of the "≥ 3 digits and ≥ 80 % on the part" figure.
    pub min_parent_share: f64,
    /// While children run, a round has at most this many times the requested number of
    /// candidates (0: no cap), so that a parent found late still gets children before the
    /// candidate budget is spent.
    pub round_factor: usize,
    /// A child is refined with the part term's weight (`weights.part`) multiplied by this
    /// (its energy is then reported with the usual weights): the neighbourhood of a holding
    /// grasp is searched for grasps that keep off the other parts. 1: the usual weights.
    pub part_weight_factor: f64,
    /// Annealing iterations of a child: the last this many of `anneal`'s schedule
    /// ([`AnnealParams::tail`]; the whole schedule where it is shorter), then the polish and
    /// touch as usual.
    pub refine_iterations: usize,
}

impl Default for ReseedParams {
    fn default() -> Self {
        ReseedParams {
            share: 0.5,
            translation_m: 0.005,
            rotation_deg: 5.0,
            joint_rad: 0.1,
            max_yield: 0.05,
            min_parent_share: 0.8,
            round_factor: 2,
            part_weight_factor: 1.0,
            refine_iterations: 80,
        }
    }
}

/// Settings of the pregrasp / squeeze construction ([`crate::optim::stages`]).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct StageParams {
    /// Friction coefficient of the squeeze forces; half the hold test's 0.6 as a margin.
    pub mu: f64,
    /// Normal force per contact (N) of the squeeze; the hold test pulls a 0.1 kg object with
    /// 1 N and μ 0.6, so several contacts of a few N carry it by friction with a margin.
    /// 5 N from a sweep on the YCB development objects (2 / 3 / 5 / 8 / 12 N held
    /// 69.5 / 71.9 / 78.1 / 78.1 / 70.3 %, `experiments/README.md`).
    pub normal_force: f64,
    /// The load of the stages' load check (N): the hold test's 0.1 kg × 10 m/s².
    pub load: f64,
    /// Actuator gain K (N·m/rad); must equal the exported hand's `kp`
    /// ([`crate::hand::export::ExportParams`], tested).
    pub kp: f64,
    /// Wrist back-off distances to try for the pregrasp (m), in order; the first whose
    /// approach is clear is taken. Smallest first: the hand then arrives slowly (the hold test
    /// moves it over a fixed 0.4 s) and knocks the free object less.
    pub backoff_m: Vec<f64>,
    /// Pregrasp openings to try first: the digit contacts retreat along their normals by
    /// each of these (m, damped least squares on the joints), before the
    /// [`Self::open_fraction`] openings.
    pub retreat_m: Vec<f64>,
    /// Opening fractions toward the open pose to try, largest first.
    pub open_fraction: Vec<f64>,
    /// Clearance the pregrasp keeps from the object (m); along the approach the hand keeps
    /// this times the remaining fraction of the way ([`crate::optim::stages::approach_margin`]).
    pub clearance_m: f64,
    /// Poses checked along the approach.
    pub path_samples: usize,
    /// Joint steps that bring the digit contacts of an optimized grasp onto the surface
    /// ([`crate::optim::stages::touch`]); 0 returns the optimizer's pose as it is. The
    /// touched pose is kept unless it penetrates deeper than `validity.max_penetration_mm`
    /// where the optimizer's pose did not: on walls thinner than a finger (a bowl, a cup) the
    /// touch can pull a phalanx through the wall, which no link sample inside the wall reveals.
    pub touch_iterations: usize,
    /// Signed distance (m) those contacts are brought to.
    pub touch_target_m: f64,
}

impl Default for StageParams {
    fn default() -> Self {
        StageParams {
            mu: 0.3,
            normal_force: 5.0,
            load: 1.0,
            kp: 5.0,
            backoff_m: vec![0.01, 0.02, 0.03, 0.045, 0.0],
            retreat_m: vec![0.02, 0.01],
            open_fraction: vec![1.0, 0.6, 0.3, 0.0],
            clearance_m: 0.005,
            path_samples: 10,
            touch_iterations: 10,
            touch_target_m: 0.0,
        }
    }
}

/// All settings of one synthesis run.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    pub weights: Weights,
    pub energy: EnergyParams,
    pub init: InitParams,
    pub anneal: AnnealParams,
    pub polish: PolishParams,
    pub validity: ValidityParams,
    pub stages: StageParams,
    pub reseed: ReseedParams,
}

impl Config {
    /// Read overrides from a JSON file.
    pub fn load(path: &Path) -> Result<Config> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let c: Config = serde_json::from_str(&text).map_err(|e| Error::malformed("config", path, e.to_string()))?;
        c.validate()?;
        Ok(c)
    }
    /// Check ranges.
    pub fn validate(&self) -> Result<()> {
        let w = &self.weights;
        for (n, v) in crate::energy::Terms::NAMES.iter().zip(w.values()) {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::Config(format!("weights.{n} must be finite and ≥ 0")));
            }
        }
        if self.energy.object_points == 0 {
            return Err(Error::Config("energy.object_points must be > 0".into()));
        }
        if !(self.energy.grid_min_spacing > 0.0 && self.energy.grid_min_spacing <= self.energy.grid_max_spacing) {
            return Err(Error::Config("grid spacing bounds must satisfy 0 < min ≤ max".into()));
        }
        if !(0.0..=1.0).contains(&self.anneal.switch_probability) {
            return Err(Error::Config("anneal.switch_probability must be in [0, 1]".into()));
        }
        if !(1..=1024).contains(&self.init.scene_tries) {
            return Err(Error::Config("init.scene_tries must be 1 to 1024".into()));
        }
        if !(1..=4).contains(&self.init.finger_contacts) {
            return Err(Error::Config("init.finger_contacts must be 1 to 4".into()));
        }
        let pc = self.init.proposal_clearance;
        if !(pc.is_finite() && (0.0..=0.05).contains(&pc)) {
            return Err(Error::Config(format!(
                "init.proposal_clearance must be 0 to 0.05 m, got {pc}"
            )));
        }
        let st = &self.stages;
        if !(st.mu.is_finite() && st.mu >= 0.0 && st.normal_force.is_finite() && st.normal_force > 0.0) {
            return Err(Error::Config(
                "stages.mu must be ≥ 0 and stages.normal_force > 0".into(),
            ));
        }
        if !(st.kp.is_finite() && st.kp > 0.0) || st.backoff_m.is_empty() || st.open_fraction.is_empty() {
            return Err(Error::Config(
                "stages.kp must be > 0; stages.backoff_m and stages.open_fraction need a value each".into(),
            ));
        }
        if st.path_samples == 0
            || st.path_samples > 100
            || st.touch_iterations > 20
            || !(st.touch_target_m.is_finite() && st.touch_target_m.abs() <= 0.005)
        {
            return Err(Error::Config(
                "stages.path_samples must be 1 to 100, stages.touch_iterations ≤ 20 and |stages.touch_target_m| ≤ 0.005".into(),
            ));
        }
        let e = &self.energy;
        if !(e.rank_eps.is_finite() && e.rank_eps > 0.0 && e.part_margin.is_finite() && e.part_margin >= 0.0) {
            return Err(Error::Config(
                "energy.rank_eps must be finite and > 0 (the rank term divides by it), energy.part_margin finite and ≥ 0".into(),
            ));
        }
        if let Some([nx, ny, nz, h]) = e.table {
            let n = (nx * nx + ny * ny + nz * nz).sqrt();
            if !(h.is_finite() && (n - 1.0).abs() <= 1e-6) {
                return Err(Error::Config(format!(
                    "energy.table [{nx}, {ny}, {nz}, {h}]: the plane n·x = h needs a unit normal n and a finite h"
                )));
            }
        }
        if !([e.cone_mu, e.cone_rho, e.cone_load]
            .iter()
            .all(|v| v.is_finite() && *v >= 0.0))
        {
            return Err(Error::Config(
                "energy.cone_mu, energy.cone_rho and energy.cone_load must be finite and ≥ 0".into(),
            ));
        }
        let stage_lengths_ok = st
            .retreat_m
            .iter()
            .chain(&st.backoff_m)
            .all(|v| v.is_finite() && (0.0..=0.5).contains(v));
        let ok = (0.0..=1.0).contains(&self.validity.max_load_residual)
            && (0.0..=1.0).contains(&self.validity.max_load_residual_settled)
            && st.load.is_finite()
            && st.load >= 0.0
            && stage_lengths_ok;
        if !ok {
            return Err(Error::Config(
                "validity.max_load_residual and max_load_residual_settled must be in [0, 1], stages.load ≥ 0, stages.retreat_m and stages.backoff_m in [0, 0.5] m".into(),
            ));
        }
        if self.validity.max_candidates_factor == 0 || self.validity.max_candidates_factor_hold_check == 0 {
            return Err(Error::Config(
                "validity.max_candidates_factor and max_candidates_factor_hold_check must be ≥ 1".into(),
            ));
        }
        if !(1..=4).contains(&self.validity.cloud_surface_refine) {
            return Err(Error::Config(
                "validity.cloud_surface_refine must be 1 to 4 (times finer than the distance grid)".into(),
            ));
        }
        let i = &self.init;
        if !((0.0..=1.0).contains(&i.axis_align)
            && i.axis_jitter.is_finite()
            && i.axis_jitter >= 0.0
            && i.axis_min_ratio.is_finite()
            && i.axis_min_ratio >= 1.0)
        {
            return Err(Error::Config(
                "init.axis_align must be in [0, 1], init.axis_jitter finite and ≥ 0, init.axis_min_ratio finite and ≥ 1".into(),
            ));
        }
        let r = &self.reseed;
        if !((0.0..=1.0).contains(&r.share)
            && (0.0..=1.0).contains(&r.max_yield)
            && (0.0..=1.0).contains(&r.min_parent_share)
            && r.part_weight_factor.is_finite()
            && r.part_weight_factor >= 0.0
            && [r.translation_m, r.rotation_deg, r.joint_rad]
                .iter()
                .all(|x| x.is_finite() && *x >= 0.0))
        {
            return Err(Error::Config(
                "reseed.share, max_yield and min_parent_share must be in [0, 1], reseed.translation_m, rotation_deg, joint_rad and part_weight_factor finite and ≥ 0".into(),
            ));
        }
        let v = &self.validity;
        if !((0.0..=1.0).contains(&v.min_target_share) && (0.0..=1.0).contains(&v.preferred_target_share)) {
            return Err(Error::Config(
                "validity.min_target_share and preferred_target_share must be in [0, 1]".into(),
            ));
        }
        let settle = [self.validity.max_settle_mm, self.validity.max_settle_deg];
        if !settle.iter().all(|x| x.is_finite() && *x >= 0.0) {
            return Err(Error::Config(
                "validity.max_settle_mm and validity.max_settle_deg must be finite and ≥ 0".into(),
            ));
        }
        let sp = self.validity.max_scene_penetration_mm;
        if !(sp.is_finite() && sp >= 0.0) {
            return Err(Error::Config(format!(
                "validity.max_scene_penetration_mm must be finite and ≥ 0, got {sp}"
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn defaults_validate_and_new_ranges_are_checked() {
        Config::default().validate().unwrap();
        let mut c = Config::default();
        c.energy.table = Some([0.6, 0.0, 0.8, 0.02]);
        c.validate().unwrap();
        // a schedule shorter than the children's: they run the whole of it
        c.anneal.iterations = 10;
        c.validate().unwrap();
        let bad: [fn(&mut Config); 22] = [
            |c| c.reseed.share = 1.5,
            |c| c.reseed.rotation_deg = f64::NAN,
            |c| c.reseed.min_parent_share = -0.1,
            |c| c.reseed.part_weight_factor = f64::NAN,
            |c| c.validity.cloud_surface_refine = 0,
            |c| c.init.axis_align = 1.5,
            |c| c.init.axis_min_ratio = 0.5,
            |c| c.weights.cone = -1.0,
            |c| c.energy.cone_rho = f64::NAN,
            |c| c.validity.max_load_residual = 1.5,
            |c| c.stages.touch_iterations = 1000,
            |c| c.stages.retreat_m = vec![f64::INFINITY],
            |c| c.stages.path_samples = 0,
            |c| c.validity.max_settle_deg = f64::NAN,
            |c| c.validity.max_scene_penetration_mm = -1.0,
            |c| c.init.scene_tries = 0,
            |c| c.validity.preferred_target_share = 1.5,
            |c| c.energy.rank_eps = 0.0,
            |c| c.energy.part_margin = f64::NAN,
            |c| c.energy.table = Some([0.0, 0.0, 0.0, 0.0]),
            |c| c.energy.table = Some([0.0, 0.0, 2.0, 0.01]),
            |c| c.energy.table = Some([0.0, 0.0, 1.0, f64::INFINITY]),
        ];
        for (i, f) in bad.iter().enumerate() {
            let mut c = Config::default();
            f(&mut c);
            assert!(c.validate().is_err(), "case {i} accepted");
        }
    }
}
