//! Cases embedded in the binary, so that users start from a working file
//! (`jetgrout case show NAME`).

/// (name, TOML text) of every embedded case.
pub const CASES: &[(&str, &str)] = &[
    ("dam-break", include_str!("../../../cases/dam-break.toml")),
    (
        "dam-break-3d",
        include_str!("../../../cases/dam-break-3d.toml"),
    ),
    (
        "hydrostatic",
        include_str!("../../../cases/hydrostatic.toml"),
    ),
    (
        "hydrostatic-3d",
        include_str!("../../../cases/hydrostatic-3d.toml"),
    ),
    ("poiseuille", include_str!("../../../cases/poiseuille.toml")),
    (
        "bingham-poiseuille",
        include_str!("../../../cases/bingham-poiseuille.toml"),
    ),
    ("two-layers", include_str!("../../../cases/two-layers.toml")),
    (
        "three-materials-3d",
        include_str!("../../../cases/three-materials-3d.toml"),
    ),
    (
        "square-drop",
        include_str!("../../../cases/square-drop.toml"),
    ),
    ("jet-in-air", include_str!("../../../cases/jet-in-air.toml")),
    ("free-jet", include_str!("../../../cases/free-jet.toml")),
    (
        "free-jet-3d",
        include_str!("../../../cases/free-jet-3d.toml"),
    ),
    (
        "rotating-nozzle",
        include_str!("../../../cases/rotating-nozzle.toml"),
    ),
    ("process-2d", include_str!("../../../cases/process-2d.toml")),
    (
        "jet-grouting",
        include_str!("../../../cases/jet-grouting.toml"),
    ),
    (
        "jet-cutting-2d",
        include_str!("../../../cases/jet-cutting-2d.toml"),
    ),
    (
        "paper-table1",
        include_str!("../../../cases/paper-table1.toml"),
    ),
    (
        "paper-table1-faithful",
        include_str!("../../../cases/paper-table1-faithful.toml"),
    ),
];

/// The case `jetgrout run` runs without arguments.
pub const DEFAULT: &str = "jet-grouting";

pub fn find(name: &str) -> Option<&'static str> {
    CASES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

pub fn names() -> Vec<&'static str> {
    CASES.iter().map(|(n, _)| *n).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Case;

    #[test]
    fn every_embedded_case_parses() {
        for (name, text) in CASES {
            let c = Case::from_toml(text, name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(&c.name, name);
        }
        assert!(find(DEFAULT).is_some());
    }

    /// The case files docs/ gives to reproduce its tables read as they are written.
    #[test]
    fn the_case_files_of_docs_scripts_parse() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/scripts");
        let mut read = 0;
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                let (c, _) = Case::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
                assert!(!c.name.is_empty());
                read += 1;
            }
        }
        assert!(read >= 3, "{read} case files in {dir}");
    }

    /// Issue 17: the validated flows run on the scheme their materials pick, with no
    /// `[numerics]` override; the cases that still override say why in their comments
    /// (docs/validation.md), and this list says which they are.
    #[test]
    fn validated_cases_run_on_their_schemes_defaults() {
        let overriding = [
            "free-jet",
            "free-jet-3d",
            "hydrostatic",
            "hydrostatic-3d",
            "square-drop",
            "two-layers",
        ];
        for (name, text) in CASES {
            let c = Case::from_toml(text, name).unwrap();
            let picked = mps::Scheme::for_rheologies(c.materials.iter().map(|m| &m.rheology));
            let on_defaults = c.numerics_overrides.is_empty() && c.scheme == picked;
            assert_eq!(
                on_defaults,
                !overriding.contains(name),
                "{name}: scheme {}, overrides {:?}",
                c.scheme.name(),
                c.numerics_overrides
            );
        }
    }
}
