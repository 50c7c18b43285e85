//! Scale-out on Ray (`experiments/ray/`): a local cluster on 127.0.0.1 (a head and two
//! worker nodes), `dataset generate` in three shards with the first attempt of one shard
//! killing its worker (Ray retries it), then the merge: the dataset folder equals a
//! one-process run's byte for byte; `bench` in two shards gives the one-process figures
//! but for the timings. Without Ray's Python package the test says it skipped, unless
//! `DEXGRASP_REQUIRE_RAY=1` (set by `.ci/run`, which installs the pinned version).
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

const RAY: &str = "ray==2.60.0";

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

fn ray_available() -> bool {
    common::python_imports_or_skip("ray", "DEXGRASP_REQUIRE_RAY", RAY)
}

/// The local cluster, stopped when dropped (also when the test fails).
struct Cluster {
    address: String,
}

impl Cluster {
    fn start(port: u16) -> Cluster {
        let o = Command::new(repo("experiments/ray/local_cluster.sh"))
            .args(["start", "2", "1", &port.to_string()])
            .output()
            .unwrap();
        let c = Cluster {
            address: String::from_utf8_lossy(&o.stdout).trim().to_string(),
        };
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        c
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new(repo("experiments/ray/local_cluster.sh"))
            .arg("stop")
            .output();
    }
}

/// Every file under `dir`, by path relative to it.
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, d: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.insert(p.strip_prefix(root).unwrap().to_path_buf(), std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn dexgrasp(args: &[&str], extra: &[&Path]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_dexgrasp"))
        .args(args)
        .args(extra)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "{args:?}: {err}");
    err
}

fn driver(address: &str, shards: usize, extra: &[&str], command: &[&str]) -> String {
    let o = Command::new("python3")
        .arg(repo("experiments/ray/driver.py"))
        .args([
            "--address",
            address,
            "--shards",
            &shards.to_string(),
            "--bin",
            env!("CARGO_BIN_EXE_dexgrasp"),
        ])
        .args(extra)
        .args(command)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(o.status.success(), "driver: {err}");
    err
}

/// A JSON file without the keys that hold wall times.
fn without_timings(bytes: &[u8]) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(bytes).unwrap();
    if let Some(m) = v.as_object_mut() {
        m.remove("time_s");
        m.remove("grasps_per_second");
    }
    v
}

#[test]
fn sharded_on_a_local_ray_cluster_equals_one_process() {
    if !ray_available() {
        return;
    }
    let d = std::env::temp_dir().join(format!("dexgrasp_ray_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let set = d.join("dev.txt");
    let objs = ["bottle_00", "mug_00", "hammer_00"];
    let lines: String = objs
        .iter()
        .map(|o| format!("{}\n", repo(&format!("objects/procedural/{o}")).display()))
        .collect();
    std::fs::write(&set, lines).unwrap();
    let cfg = d.join("cheap.json");
    std::fs::write(&cfg, r#"{"anneal": {"iterations": 60}}"#).unwrap();
    let (set_s, cfg_s) = (set.display().to_string(), cfg.display().to_string());
    let one = d.join("one");
    let sharded = d.join("sharded");
    let gen_args = [
        "--set",
        &set_s,
        "--per-object",
        "2",
        "--variants",
        "2",
        "--points",
        "128",
        "--candidates-factor",
        "2",
        "--config",
        &cfg_s,
    ];
    let mut a = vec!["dataset", "generate"];
    a.extend(gen_args);
    a.push("--out");
    dexgrasp(&a, &[&one]);

    let port = 6400 + (std::process::id() % 500) as u16;
    let cluster = Cluster::start(port);
    let mut cmd = vec!["dataset", "--"];
    cmd.extend(gen_args);
    let out_s = sharded.display().to_string();
    cmd.extend(["--out", &out_s]);
    let err = driver(&cluster.address, 3, &["--kill-first-attempt", "2"], &cmd);
    // the killed worker's shard came in after a retry; every shard came back; the merge
    // synthesized nothing
    assert!(err.contains("\"killed_worker_retried\": true"), "{err}");
    assert!(err.contains("\"nodes_with_cpus\": 2"), "{err}");
    for k in 1..=3 {
        assert!(err.contains(&format!("shard {k}/3 in")), "{err}");
    }
    assert!(err.contains("6 units (0 generated now, 6 from an earlier run"), "{err}");
    let (a, b) = (files(&one), files(&sharded));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert_eq!(a.len(), 7, "{:?}", a.keys());
    for (k, v) in &a {
        assert!(b[k] == *v, "{} differs", k.display());
    }

    // bench: two shards over two objects; the figures equal, timings aside
    let bset = d.join("bench.txt");
    std::fs::write(
        &bset,
        format!(
            "{}\n{}\n",
            repo("objects/procedural/bottle_00").display(),
            repo("objects/procedural/mug_00").display()
        ),
    )
    .unwrap();
    let bset_s = bset.display().to_string();
    let bench_args = ["--set", &bset_s, "--num", "2", "--config", &cfg_s];
    let (b1, b2) = (d.join("bench_one"), d.join("bench_sharded"));
    let mut a = vec!["bench"];
    a.extend(bench_args);
    a.push("--out");
    dexgrasp(&a, &[&b1]);
    let mut cmd = vec!["bench", "--"];
    cmd.extend(bench_args);
    let b2_s = b2.display().to_string();
    cmd.extend(["--out", &b2_s]);
    driver(&cluster.address, 2, &[], &cmd);
    drop(cluster);
    let (a, b) = (files(&b1), files(&b2));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for k in ["summary.json", "objects/0000.json", "objects/0001.json"] {
        let k = Path::new(k);
        assert_eq!(without_timings(&a[k]), without_timings(&b[k]), "{}", k.display());
    }
    let _ = std::fs::remove_dir_all(&d);
}
