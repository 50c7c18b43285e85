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
