//! The bad-description corpus: every case under tests/corpus/ must fail to load with its expected text.
//!
//! Each case is a directory holding `robot.yaml` (and usually `robot.urdf`) plus `expected.txt`,
//! a substring the error message must contain. A case without `expected.txt` fails the test, so
//! a new case cannot silently pass.

use std::path::{Path, PathBuf};

fn corpus() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("corpus");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("readable corpus entry").path())
        .filter(|p| p.is_dir())
        .collect();
    cases.sort();
    cases
}

/// Loads one case, returning its error message, or a description of why the case is broken.
fn run(case: &Path) -> Result<String, String> {
    let expected = std::fs::read_to_string(case.join("expected.txt"))
        .map_err(|e| format!("missing expected.txt ({e})"))?;
    let expected = expected.trim();
    if expected.is_empty() {
        return Err("expected.txt is empty".into());
    }
    let message = match codegen::description::load(&case.join("robot.yaml")) {
        Ok(_) => return Err(format!("loaded without error; expected '{expected}'")),
        Err(e) => e.to_string(),
    };
    if !message.contains(expected) {
        return Err(format!("error '{message}' does not contain '{expected}'"));
    }
    Ok(message)
}

#[test]
fn corpus_is_large_enough() {
    let n = corpus().len();
    assert!(n >= 30, "only {n} bad descriptions in tests/corpus");
}

#[test]
fn every_bad_description_fails_with_its_text() {
    let failures: Vec<String> = corpus()
        .iter()
        .filter_map(|case| {
            run(case)
                .err()
                .map(|why| format!("{}: {why}", case.display()))
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} corpus cases failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn every_error_names_its_file() {
    for case in corpus() {
        let Ok(message) = run(&case) else { continue };
        // The message starts with the offending file: the YAML, the URDF it names, or a missing URDF.
        let file = message.split(": ").next().unwrap_or("");
        assert!(
            Path::new(file).starts_with(&case) && Path::new(file).extension().is_some(),
            "{}: error does not start with a file in the case: {message}",
            case.display()
        );
    }
}

#[test]
fn errors_are_deterministic() {
    for case in corpus().iter().take(10) {
        assert_eq!(run(case), run(case), "{}", case.display());
    }
}

mod mutations {
    //! Random damage to a valid description must give Ok or a clean error, never a panic.

    use proptest::prelude::*;
    use std::path::{Path, PathBuf};

    fn planar2() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/planar2")
    }

    /// Writes the (possibly damaged) pair into a fresh temporary directory and loads it.
    fn load_pair(tag: &str, yaml: &[u8], urdf: &[u8]) -> Result<(), String> {
        let guard = tempfile::Builder::new()
            .prefix(&format!("bad-desc-{tag}-"))
            .tempdir()
            .map_err(|e| e.to_string())?;
        let dir = guard.path();
        std::fs::write(dir.join("robot.yaml"), yaml).map_err(|e| e.to_string())?;
        std::fs::write(dir.join("robot.urdf"), urdf).map_err(|e| e.to_string())?;
        match codegen::description::load(&dir.join("robot.yaml")) {
            Ok(_) => Ok(()),
            // An error must still name a file of the case.
            Err(e) if e.to_string().starts_with(&dir.display().to_string()) => Ok(()),
            Err(e) => Err(format!("error does not name the file: {e}")),
        }
    }

    /// Replaces the byte range at `at` (a fraction of the length) of `len` bytes with `with`.
    fn damage(text: &[u8], at: f64, len: usize, with: &[u8]) -> Vec<u8> {
        let start = ((text.len() as f64) * at) as usize;
        let end = (start + len).min(text.len());
        [&text[..start], with, &text[end..]].concat()
    }

    fn fragment() -> impl Strategy<Value = Vec<u8>> {
        prop_oneof![
            Just(Vec::new()),
            Just(b"<".to_vec()),
            Just(b"\"".to_vec()),
            Just(b"nan".to_vec()),
            Just(b"-1e400".to_vec()),
            Just(b": [".to_vec()),
            Just(vec![0xff, 0xfe]),
            prop::collection::vec(any::<u8>(), 0..8),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]
        #[test]
        fn damaged_urdf_never_panics(at in 0.0..1.0_f64, len in 0usize..12, with in fragment()) {
            let yaml = std::fs::read(planar2().join("robot.yaml")).unwrap();
            let urdf = std::fs::read(planar2().join("robot.urdf")).unwrap();
            let result = load_pair("urdf", &yaml, &damage(&urdf, at, len, &with));
            prop_assert!(result.is_ok(), "{}", result.unwrap_err());
        }

        #[test]
        fn damaged_yaml_never_panics(at in 0.0..1.0_f64, len in 0usize..12, with in fragment()) {
            let yaml = std::fs::read(planar2().join("robot.yaml")).unwrap();
            let urdf = std::fs::read(planar2().join("robot.urdf")).unwrap();
            let result = load_pair("yaml", &damage(&yaml, at, len, &with), &urdf);
            prop_assert!(result.is_ok(), "{}", result.unwrap_err());
        }
    }
}
