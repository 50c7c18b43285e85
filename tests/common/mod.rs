//! Helpers shared by the integration tests that declare `mod common;`.

/// Whether `python3` can import `modules` (comma-separated, as in `import a, b`). When it
/// cannot, the calling test says it skipped — unless the environment variable `require` is
/// set (`.ci/run` sets it after installing `pip`), where this fails the test.
#[allow(dead_code)]
pub fn python_imports_or_skip(modules: &str, require: &str, pip: &str) -> bool {
    let ok = std::process::Command::new("python3")
        .args(["-c", &format!("import {modules}")])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !ok {
        assert!(
            std::env::var(require).is_err(),
            "python3 must import {modules} ({require} is set; pip install {pip})"
        );
        eprintln!("skipped: python3 cannot import {modules} (pip install {pip})");
    }
    ok
}

/// Whether `g`, the analytic derivative of `energy` along parameter `i` at `q`, matches
/// central differences at one of the steps 1e-6, 1e-7, 3e-8: a kink (relu, grid cell
/// boundary) inside the step spoils one step size, a wrong gradient is wrong at every size.
/// Tolerance `1e-4 · max(|fd|, |g|) + 1e-5 + 1e-15 · |e0| / h` (`e0` the energy at `q`: the
/// round-off of the difference). `Err((fd, h))`: the last difference and step tried.
#[allow(dead_code)]
pub fn matches_central_difference(
    energy: impl Fn(&[f64]) -> f64,
    q: &[f64],
    i: usize,
    g: f64,
    e0: f64,
) -> Result<(), (f64, f64)> {
    let mut last = (0.0, 0.0);
    for h in [1e-6, 1e-7, 3e-8] {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[i] += h;
        qm[i] -= h;
        let fd = (energy(&qp) - energy(&qm)) / (2.0 * h);
        if (fd - g).abs() <= 1e-4 * fd.abs().max(g.abs()) + 1e-5 + 1e-15 * e0.abs() / h {
            return Ok(());
        }
        last = (fd, h);
    }
    Err(last)
}

/// A folder of synthetic MANO-layout files (`scripts/synthetic_mano.py --seed 1`), made once
/// per test process; `None` (the test skips) when python3 has no numpy, unless
/// `DEXGRASP_REQUIRE_MUJOCO` is set (numpy comes with MuJoCo's bindings in `.ci/run`).
#[allow(dead_code)]
pub fn synthetic_mano_dir() -> Option<std::path::PathBuf> {
    use std::sync::OnceLock;
    static DIR: OnceLock<Option<std::path::PathBuf>> = OnceLock::new();
    DIR.get_or_init(|| {
        if !python_imports_or_skip("numpy", "DEXGRASP_REQUIRE_MUJOCO", "numpy") {
            return None;
        }
        let d = std::env::temp_dir().join(format!("dexgrasp_mano_{}", std::process::id()));
        let o = std::process::Command::new("python3")
            .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/synthetic_mano.py"))
            .args(["--seed", "1", "--out"])
            .arg(&d)
            .output()
            .expect("python3 runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        Some(d)
    })
    .clone()
}

/// One joint of [`TEST_URDF_JOINTS`]: name, type, parent, child, origin xyz, rpy, axis, limits.
#[allow(dead_code)]
pub type UrdfJoint = (
    &'static str,
    &'static str,
    &'static str,
    &'static str,
    [f64; 3],
    [f64; 3],
    [f64; 3],
    [f64; 2],
);

/// A small three-digit robot hand (thumb and two fingers) with rotated joint origins, a fixed
/// fingertip, a continuous joint and every collision geometry kind.
#[allow(dead_code)]
pub const TEST_URDF_JOINTS: [UrdfJoint; 8] = [
    (
        "th_base",
        "revolute",
        "base",
        "th1",
        [0.02, -0.03, 0.0],
        [0.3, 0.0, 0.5],
        [0.0, 0.0, 1.0],
        [0.0, 1.2],
    ),
    (
        "th_flex",
        "revolute",
        "th1",
        "th2",
        [0.0, 0.0, 0.04],
        [0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [-0.2, 1.4],
    ),
    (
        "th_tip",
        "fixed",
        "th2",
        "th2_tip",
        [0.0, 0.0, 0.03],
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 0.0],
    ),
    (
        "f1_abd",
        "revolute",
        "base",
        "f1a",
        [0.0, 0.01, 0.09],
        [0.1, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [-0.4, 0.4],
    ),
    (
        "f1_flex",
        "revolute",
        "f1a",
        "f1b",
        [0.0, 0.0, 0.01],
        [0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [-0.1, 1.6],
    ),
    (
        "f1_dist",
        "revolute",
        "f1b",
        "f1c",
        [0.0, 0.0, 0.04],
        [0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 1.5],
    ),
    (
        "f2_flex",
        "revolute",
        "base",
        "f2a",
        [0.0, -0.01, 0.09],
        [0.0, 0.0, 0.2],
        [0.0, 1.0, 0.0],
        [-0.1, 1.6],
    ),
    (
        "f2_dist",
        "continuous",
        "f2a",
        "f2b",
        [0.0, 0.0, 0.045],
        [0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0],
    ),
];

/// Write the test hand's URDF (and the phalanx mesh it names, an octagonal prism in mm) to
/// `dir`; returns the URDF's path.
#[allow(dead_code)]
pub fn write_test_urdf(dir: &std::path::Path) -> std::path::PathBuf {
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    let mut obj = String::new();
    for z in [0.0, 30.0] {
        for k in 0..8 {
            let a = k as f64 * std::f64::consts::PI / 4.0;
            obj.push_str(&format!("v {} {} {z}\n", 8.0 * a.cos(), 8.0 * a.sin()));
        }
    }
    for k in 0..8 {
        let (a, b) = (k + 1, (k + 1) % 8 + 1);
        obj.push_str(&format!("f {a} {b} {}\nf {a} {} {}\n", b + 8, b + 8, a + 8));
    }
    for k in 1..7 {
        obj.push_str(&format!("f 1 {} {}\nf 9 {} {}\n", k + 2, k + 1, k + 9, k + 10));
    }
    std::fs::write(dir.join("meshes/phalanx.obj"), obj).unwrap();
    let geom = |link: &str| -> &'static str {
        match link {
            "base" => r#"<origin xyz="0 0 0.045"/><geometry><box size="0.03 0.08 0.09"/></geometry>"#,
            "th1" => r#"<origin xyz="0 0 0.02"/><geometry><cylinder radius="0.01" length="0.04"/></geometry>"#,
            "th2" => r#"<origin xyz="0 0 0.015" rpy="0 0 0.3"/><geometry><box size="0.016 0.018 0.03"/></geometry>"#,
            "th2_tip" => r#"<geometry><sphere radius="0.009"/></geometry>"#,
            "f1a" => r#"<origin xyz="0 0 0.005"/><geometry><sphere radius="0.009"/></geometry>"#,
            "f1b" => r#"<origin xyz="0 0 0.02"/><geometry><cylinder radius="0.009" length="0.04"/></geometry>"#,
            "f1c" => r#"<geometry><mesh filename="meshes/phalanx.obj" scale="0.001 0.001 0.001"/></geometry>"#,
            "f2a" => r#"<origin xyz="0 0 0.0225"/><geometry><box size="0.018 0.02 0.045"/></geometry>"#,
            _ => r#"<origin xyz="0 0 0.015"/><geometry><capsule radius="0.008" length="0.02"/></geometry>"#,
        }
    };
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"tri_hand\">\n");
    for l in ["base", "th1", "th2", "th2_tip", "f1a", "f1b", "f1c", "f2a", "f2b"] {
        s.push_str(&format!("  <link name=\"{l}\"><visual><geometry><box size=\"1 1 1\"/></geometry></visual><collision>{}</collision></link>\n", geom(l)));
    }
    for (n, t, p, c, xyz, rpy, axis, lim) in TEST_URDF_JOINTS {
        s.push_str(&format!(
            "  <joint name=\"{n}\" type=\"{t}\"><parent link=\"{p}\"/><child link=\"{c}\"/><origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><axis xyz=\"{} {} {}\"/><limit lower=\"{}\" upper=\"{}\" effort=\"1\" velocity=\"1\"/></joint>\n",
            xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2], axis[0], axis[1], axis[2], lim[0], lim[1]
        ));
    }
    s.push_str("</robot>\n");
    let p = dir.join("tri_hand.urdf");
    std::fs::write(&p, s).unwrap();
    p
}

/// Write a small MJCF test hand to `dir` (`hand.xml` including `defaults.xml`, the phalanx
/// mesh of [`write_test_urdf`] under `meshes/`): a floating mount with an arm and a wrist hinge
/// above the palm, a thumb and two fingers; degrees, `euler` / `quat` / `axisangle` /
/// `xyaxes` / `zaxis` frames, default classes with `childclass`, a joint pivot off its body's
/// origin, two joints in one body, an unlimited joint, `fromto`, sphere, ellipsoid and mesh
/// geoms, a visual geom and a 1 mm marker (both skipped). Returns `hand.xml`'s path.
#[allow(dead_code)]
pub fn write_test_mjcf(dir: &std::path::Path) -> std::path::PathBuf {
    write_test_urdf(dir);
    std::fs::write(
        dir.join("defaults.xml"),
        r#"<mujoco>
  <default>
    <geom contype="1" conaffinity="1"/>
    <default class="hand">
      <joint damping="0.1"/>
      <default class="visual"><geom contype="0" conaffinity="0"/></default>
      <default class="phalanx"><geom type="capsule" size="0.009 0.014"/></default>
      <default class="flexer"><joint axis="1 0 0" range="0 80"/></default>
    </default>
  </default>
</mujoco>
"#,
    )
    .unwrap();
    let hand = r#"<mujoco model="test_mjcf_hand">
  <compiler angle="degree" eulerseq="xyz" meshdir="meshes"/>
  <include file="defaults.xml"/>
  <asset><mesh name="tipmesh" file="phalanx.obj" scale="0.001 0.001 0.001"/></asset>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="marker" pos="0 0 1"><geom type="sphere" size="0.01"/></body>
    <body name="mount" pos="0.3 -0.2 0.5" euler="90 0 180">
      <freejoint name="float"/>
      <geom name="arm" type="capsule" fromto="0 0 -0.1 0 0 0" size="0.02"/>
      <body name="wrist" pos="0 0 0.02">
        <joint name="wrist_flex" axis="1 0 0" range="-30 30"/>
        <body name="palm" pos="0 0 0.03" childclass="hand">
          <geom name="palm_box" type="box" size="0.04 0.01 0.05" pos="0 0 0.05"/>
          <geom name="palm_vis" class="visual" type="box" size="0.045 0.012 0.055" pos="0 0 0.05"/>
          <geom name="marker_box" type="box" size="0.001 0.001 0.001"/>
          <body name="f1_base" pos="0.02 0 0.1" quat="0.9990482 0 0 0.0436194">
            <joint name="f1_abd" axis="0 1 0" range="-20 20"/>
            <joint name="f1_flex" axis="1 0 0.1" pos="0 0 0.005" range="0 90"/>
            <geom name="f1_prox" type="capsule" size="0.009 0.02" pos="0 0 0.025"/>
            <body name="f1_dist" pos="0 0 0.05" axisangle="0 0 1 10">
              <joint name="f1_dist" axis="1 0 0" range="0 100"/>
              <geom name="f1_tip" type="mesh" mesh="tipmesh" pos="0 0 0.002"/>
            </body>
          </body>
          <body name="f2_base" pos="-0.02 0 0.1" xyaxes="1 0 0 0 0.9961947 0.0871557">
            <joint name="f2_flex" axis="1 0 0" range="0 90"/>
            <geom name="f2_prox" type="cylinder" fromto="0 0.002 0 0 0 0.045" size="0.008"/>
            <body name="f2_dist" pos="0 0 0.05" zaxis="0 0.1 1">
              <joint name="f2_dist" axis="1 0 0" limited="false"/>
              <geom name="f2_pad" type="sphere" size="0.009" pos="0 0 0.012"/>
              <geom name="f2_tip" type="ellipsoid" size="0.008 0.007 0.014" pos="0 0 0.02"/>
            </body>
          </body>
          <body name="th_base" pos="0.04 -0.02 0.03" euler="0 45 0">
            <joint name="th_rot" axis="0 0 -1" range="-60 60"/>
            <joint name="th_flex" axis="1 0 0" range="0 70"/>
            <geom name="th_prox" class="phalanx" size="0.011 0.018" pos="0 0 0.02"/>
            <body name="th_dist" pos="0 0 0.04">
              <joint name="th_dist" class="flexer"/>
              <geom name="th_tip" class="phalanx" pos="0 0 0.015"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"#;
    let p = dir.join("hand.xml");
    std::fs::write(&p, hand).unwrap();
    p
}

/// The robot hands fetched by `scripts/fetch_hands.sh` (`DEXGRASP_ROBOT_HANDS`, which `.ci/run`
/// sets after fetching them from the Python registry); `None` (the test says it skipped) when
/// unset, unless `DEXGRASP_REQUIRE_ROBOT_HANDS` is set.
#[allow(dead_code)]
pub fn robot_hands_dir() -> Option<std::path::PathBuf> {
    match std::env::var_os("DEXGRASP_ROBOT_HANDS") {
        Some(d) => Some(std::path::PathBuf::from(d)),
        None => {
            assert!(
                std::env::var("DEXGRASP_REQUIRE_ROBOT_HANDS").is_err(),
                "DEXGRASP_ROBOT_HANDS must name scripts/fetch_hands.sh's folder (DEXGRASP_REQUIRE_ROBOT_HANDS is set)"
            );
            eprintln!("skipped: DEXGRASP_ROBOT_HANDS is not set (scripts/fetch_hands.sh DIR fetches the hands)");
            None
        }
    }
}

/// Write joint vectors (in `hand.dofs` order) as a JSON list of `{dof name: angle}` objects,
/// the input of `tests/py/mjcf_fk.py` and `tests/py/urdf_fk.py`.
#[allow(dead_code)]
pub fn write_joint_configs(hand: &dexgrasp::hand::HandModel, configs: &[Vec<f64>], path: &std::path::Path) {
    let v: Vec<serde_json::Value> = configs
        .iter()
        .map(|c| {
            serde_json::Value::Object(
                hand.dofs
                    .iter()
                    .zip(c)
                    .map(|(x, v)| (x.name.clone(), serde_json::json!(v)))
                    .collect(),
            )
        })
        .collect();
    std::fs::write(path, serde_json::to_string(&v).unwrap()).unwrap();
}

/// `dexgrasp grasp --num 2 --seed SEED --hand HAND --out OUT` on the embedded object; asserts it
/// succeeded and returns the grasps file.
#[allow(dead_code)]
pub fn grasp_with_hand(hand: &std::path::Path, seed: u64, out: &std::path::Path) -> serde_json::Value {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(["grasp", "--num", "2", "--seed", &seed.to_string(), "--hand"])
        .arg(hand)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap()
}
