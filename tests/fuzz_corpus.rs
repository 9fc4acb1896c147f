//! The fuzz targets' property (`fuzz/check.rs`) on their seed corpora and on deterministic
//! mutations of them, so that the regular test run covers what `cargo fuzz` explores for
//! longer (`fuzz/README.md`).

#[path = "../fuzz/check.rs"]
mod check;

use std::path::Path;

/// Pieces that mutations insert: the OBJ's and MTL's keywords, numbers at the edges of `f32`,
/// and the part marks.
const TOKENS: &[&[u8]] = &[
    b"v ",
    b"vt ",
    b"vn ",
    b"f ",
    b"l ",
    b"o ",
    b"g ",
    b"s off",
    b"usemtl ",
    b"mtllib m.mtl\n",
    b"newmtl ",
    b"map_Kd t.png",
    b"Kd ",
    b"/",
    b"//",
    b"-",
    b"-1",
    b"0",
    b"3.4e38",
    b"1e-45",
    b"nan",
    b"inf",
    b"1e39",
    b"4294967295",
    b"\n",
    b"\r\n",
    b"\t",
    b" ",
    b"\\",
    b"#",
    check::MTL_MARK,
    check::TEXTURE_MARK,
];

#[cfg(feature = "gltf")]
/// What glTF mutations insert: JSON keys and values at the edges of what the loader checks.
const GLTF_TOKENS: &[&[u8]] = &[
    b"\"count\": ",
    b"\"bufferView\": ",
    b"\"byteOffset\": ",
    b"\"byteStride\": ",
    b"\"byteLength\": ",
    b"\"componentType\": ",
    b"\"type\": \"VEC2\"",
    b"\"mode\": ",
    b"\"children\": [0]",
    b"\"extensionsRequired\": [\"KHR_mesh_quantization\"], ",
    b"\"uri\": \"m.bin\"",
    b"\"sparse\": {\"count\": 1}",
    b"5120",
    b"5121",
    b"5123",
    b"5125",
    b"5126",
    b"-1",
    b"0",
    b"4294967295",
    b"1e39",
    b"null",
    b"[",
    b"]",
    b"{",
    b"}",
    b",",
    b"\"",
    b"\x00",
    check::BIN_MARK,
];

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> usize {
        // xorshift64*
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 32) as usize
    }
}

fn mutate(seed: &[u8], rng: &mut Rng, tokens: &[&[u8]]) -> Vec<u8> {
    let mut data = seed.to_vec();
    for _ in 0..1 + rng.next() % 4 {
        let at = if data.is_empty() { 0 } else { rng.next() % (data.len() + 1) };
        match rng.next() % 5 {
            0 if !data.is_empty() => {
                let i = at.min(data.len() - 1);
                data[i] ^= 1 << (rng.next() % 8);
            }
            1 => {
                let token = tokens[rng.next() % tokens.len()];
                data.splice(at..at, token.iter().copied());
            }
            2 if !data.is_empty() => {
                let end = (at + 1 + rng.next() % 16).min(data.len());
                data.drain(at.min(end)..end);
            }
            3 => {
                // Repeat a line: many faces on the same vertices, long polygons.
                let start = data[..at].iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
                let end =
                    data[at..].iter().position(|&b| b == b'\n').map_or(data.len(), |p| at + p);
                let line = data[start..end].to_vec();
                data.splice(end..end, [b"\n".as_slice(), &line].concat());
            }
            _ => data.insert(at, rng.next() as u8),
        }
    }
    data
}

fn corpus(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|path| {
            let name = path.file_name().unwrap_or_default().to_string_lossy().into_owned();
            (name, std::fs::read(&path).unwrap())
        })
        .collect()
}

#[test]
fn the_seed_corpus_holds_the_property() {
    let corpus = corpus("load_obj");
    assert!(corpus.len() >= 10, "the seed corpus has {} files", corpus.len());
    for (name, data) in &corpus {
        eprintln!("{name}");
        check::check(data);
    }
}

/// Checks `check` on `rounds` deterministic mutations (random generator seeded with `seed`,
/// inserting `tokens`) of each seed of `target`'s corpus.
fn mutations_hold(target: &str, tokens: &[&[u8]], rounds: usize, seed: u64, check: fn(&[u8])) {
    let mut rng = Rng(seed);
    let mut checked = 0;
    for (name, data) in corpus(target) {
        for round in 0..rounds {
            let mutated = mutate(&data, &mut rng, tokens);
            if std::panic::catch_unwind(|| check(&mutated)).is_err() {
                panic!(
                    "{name}, mutation {round} breaks the property; its bytes:\n{:?}",
                    String::from_utf8_lossy(&mutated)
                );
            }
            checked += 1;
        }
    }
    eprintln!("{checked} mutated inputs checked");
}

#[test]
fn mutations_of_the_corpus_hold_the_property() {
    mutations_hold("load_obj", TOKENS, 300, 0x9e37_79b9_7f4a_7c15, check::check);
}

#[cfg(feature = "gltf")]
#[test]
fn the_gltf_seed_corpus_loads_and_holds_the_property() {
    let corpus = corpus("load_gltf");
    assert!(corpus.len() >= 7, "the seed corpus has {} files", corpus.len());
    for (name, data) in &corpus {
        eprintln!("{name}");
        let (gltf, bin) = check::split(data, check::BIN_MARK);
        // Every seed is a file that loads: the mutations start from the loader's whole path.
        let files = |n: &str| (n == "m.bin").then(|| bin.to_vec());
        gongbi::gltf::load_gltf_from_memory(name, gltf, files, &Default::default())
            .unwrap_or_else(|e| panic!("the seed {name} does not load: {e}"));
        check::check_gltf(data);
    }
}

#[cfg(feature = "gltf")]
#[test]
fn mutations_of_the_gltf_corpus_hold_the_property() {
    // GONGBI_FUZZ_ROUNDS (default 20,000) sets the mutations of each seed, for a longer search.
    let rounds =
        std::env::var("GONGBI_FUZZ_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(20_000);
    mutations_hold("load_gltf", GLTF_TOKENS, rounds, 0x2545_f491_4f6c_dd1d, check::check_gltf);
}
