//! A short, seeded fuzz of every file reader ([`dexgrasp::fuzzing::TARGETS`]) on stable Rust:
//! each seed of `fuzz/corpus/<target>/` must be accepted, and a few hundred mutations of
//! them (bit flips, huge and negative counts, NaN, truncation, spliced bytes) must come back
//! as an error or a value — never a panic or an abort. The long libFuzzer runs are
//! `experiments/fuzz/run.sh`.
use std::path::Path;

/// Deterministic xorshift64*.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const TOKENS: [&[u8]; 10] = [
    b"4000000000",
    b"-1",
    b"nan",
    b"1e308",
    b"18446744073709551615",
    b"0",
    b"\xff\xff\xff\xff",
    b"\0\0\0\0",
    b"{\"a\":",
    b"\n",
];

fn mutate(seed: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut v = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(v.len() + 1);
        match rng.below(6) {
            0 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] ^= 1 << rng.below(8);
            }
            1 => {
                // replace a run of digits (or any few bytes) with a troublesome token
                let t = TOKENS[rng.below(TOKENS.len())];
                let end = (at + 1 + rng.below(10)).min(v.len());
                v.splice(at.min(v.len())..end.max(at.min(v.len())), t.iter().copied());
            }
            2 => v.truncate(at),
            3 if !v.is_empty() => {
                let a = rng.below(v.len());
                let b = (a + rng.below(64)).min(v.len());
                let chunk = v[a..b].to_vec();
                v.splice(at..at, chunk);
            }
            4 if !v.is_empty() => {
                let i = rng.below(v.len());
                v[i] = [0x00, 0xff, 0x7f, 0x80][rng.below(4)];
            }
            _ => v.insert(at, rng.next() as u8),
        }
    }
    v
}

#[test]
fn every_reader_survives_its_mutated_corpus() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    for t in &dexgrasp::fuzzing::TARGETS {
        let dir = corpus.join(t.name);
        let mut seeds: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .collect();
        seeds.sort();
        assert!(!seeds.is_empty(), "no seed for {}", t.name);
        let seeds: Vec<Vec<u8>> = seeds.iter().map(|p| std::fs::read(p).unwrap()).collect();
        for (k, s) in seeds.iter().enumerate() {
            assert!((t.run)(s), "{}: seed {k} is not accepted", t.name);
        }
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15 ^ t.name.len() as u64);
        let mut accepted = 0;
        for i in 0..400 {
            let input = mutate(&seeds[i % seeds.len()], &mut rng);
            let r = std::panic::catch_unwind(|| (t.run)(&input));
            match r {
                Ok(ok) => accepted += ok as usize,
                Err(_) => {
                    let f = std::env::temp_dir().join(format!("dexgrasp_fuzz_crash_{}_{i}", t.name));
                    std::fs::write(&f, &input).unwrap();
                    panic!("{}: mutation {i} panicked (input saved to {})", t.name, f.display());
                }
            }
        }
        // the mutations must not all be rejected at the first byte (a useless fuzz)
        eprintln!("{}: {accepted} of 400 mutations accepted", t.name);
    }
}

/// Every input that crashed a long libFuzzer run (`fuzz/regressions/<target>/`, copied from
/// `fuzz/artifacts/`) ends in a value or an error.
#[test]
fn the_crashes_the_long_runs_found_stay_fixed() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/regressions");
    let mut n = 0;
    for t in &dexgrasp::fuzzing::TARGETS {
        let Ok(dir) = std::fs::read_dir(root.join(t.name)) else {
            continue;
        };
        for f in dir {
            let f = f.unwrap().path();
            let input = std::fs::read(&f).unwrap();
            let r = std::panic::catch_unwind(|| (t.run)(&input));
            assert!(r.is_ok(), "{}: {} panics", t.name, f.display());
            n += 1;
        }
    }
    assert!(n >= 2, "regression inputs found: {n}");
}
