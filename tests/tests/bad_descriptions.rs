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
