//! The generated crate root `model/src/lib.rs`: the module list and a name dispatcher.

use super::shared::HEADER;
use std::fmt::Write as _;

/// Source of `model/src/lib.rs` for the robot modules `names` (sorted here, so the
/// bytes do not depend on discovery order).
///
/// Besides one `pub mod` per robot it emits `ROBOTS` (the sorted names) and the
/// macro `model::dispatch!(name, m => body, _ => otherwise)`, which evaluates `body`
/// with `m` bound to the module called `name`: a host tool (the compiled `eval`)
/// can then pick a robot at run time without a hand-written list. Each module
/// carries `#[rustfmt::skip]` because its layout is prettyplease's, which the
/// freshness check pins byte for byte.
pub fn module_list(names: &[String]) -> String {
    let mut names: Vec<&str> = names.iter().map(String::as_str).collect();
    names.sort_unstable();
    names.dedup();
    let mut s = String::new();
    s.push_str(HEADER);
    s.push_str("\n//!\n//! Generated constrained dynamics of wheeled mobile manipulators.\n");
    if !names.is_empty() {
        let links: Vec<String> = names.iter().map(|n| format!("[`{n}`]")).collect();
        let _ = writeln!(s, "//!\n//! Robot modules: {}.", links.join(", "));
    }
    s.push_str("#![cfg_attr(not(feature = \"std\"), no_std)]\n\nmod dynamics;\npub mod trig;\npub use dynamics::{\n    ArmJoint, Dynamics, ForwardDerivatives, ForwardTerms, JointKind, MassFactor, ReducedTerms,\n    ResidualPartials,\n};\nmod identification;\npub use identification::{Identification, body_of_standard, standard_of_body};\n");
    for n in &names {
        let _ = write!(s, "\n#[rustfmt::skip]\npub mod {n};\n");
    }
    let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    let _ = write!(
        s,
        "\n/// Names of every generated robot module, sorted.\npub const ROBOTS: [&str; {}] = [{}];\n",
        names.len(),
        quoted.join(", ")
    );
    s.push_str(
        "\n/// Evaluates `$body` with `$m` naming the robot module called `$name` (a `&str`),\n\
         /// or `$otherwise` when no module has that name.\n\
         #[macro_export]\n\
         macro_rules! dispatch {\n    \
         ($name:expr, $m:ident => $body:expr, _ => $otherwise:expr $(,)?) => {\n        \
         match $name {\n",
    );
    for n in &names {
        let _ = write!(
            s,
            "            \"{n}\" => {{\n                use $crate::{n} as $m;\n                $body\n            }}\n"
        );
    }
    s.push_str("            _ => $otherwise,\n        }\n    };\n}\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sorted_deduplicated_and_independent_of_input_order() {
        let a = module_list(&["paper".into(), "arm7".into(), "paper".into()]);
        let b = module_list(&["arm7".into(), "paper".into()]);
        assert_eq!(a, b);
        let arm = a.find("pub mod arm7;").expect("arm7 listed");
        let paper = a.find("pub mod paper;").expect("paper listed");
        assert!(arm < paper);
        assert!(a.starts_with(HEADER));
        assert!(a.contains("pub const ROBOTS: [&str; 2] = [\"arm7\", \"paper\"];"));
        assert!(a.contains("#![cfg_attr(not(feature = \"std\"), no_std)]"));
        assert!(
            a.contains("mod dynamics;\npub mod trig;\npub use dynamics::{\n    ArmJoint, Dynamics, ForwardDerivatives, ForwardTerms, JointKind, MassFactor, ReducedTerms,\n    ResidualPartials,\n};")
        );
    }

    #[test]
    fn empty_list_still_compiles_shape() {
        let s = module_list(&[]);
        assert!(s.contains("pub const ROBOTS: [&str; 0] = [];"));
        assert!(s.contains("_ => $otherwise"));
        // No robot modules: the only module declared public is the hand-written `trig`.
        assert_eq!(s.matches("pub mod").count(), 1);
        assert!(s.contains("pub mod trig;"));
    }
}
