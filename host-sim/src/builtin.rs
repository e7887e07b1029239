//! The built-in arenas, one per experiment of the paper, reconstructed from its figures.
//!
//! Each is an arena file in `host-sim/arenas/` compiled into the crate, so they double as
//! examples of the [format](crate::arena). Names:
//!
//! | name | paper | what happens |
//! |---|---|---|
//! | `oa-train` | Fig. 4a | OA training room; one extra cube moved to random free spots at random moments |
//! | `gs-train` | Fig. 4b | GS training room; the red object moved A → B → A … on each catch |
//! | `oa-test` | Fig. 3 right, Fig. 5a | OA test room, different from training |
//! | `gs-test` | Fig. 5b | GS test room; red object at 1 → 2 → 3 → 4 → 1 … on each catch |
//! | `hierarchy` | Fig. 8, 9 | red period: object placed at step 1164, moved on each catch, removed at 1880 |
//! | `scenario1` | Fig. 10a, Table I | rectangle, camera facing the top border, red object at 1 just right of the view |
//! | `scenario2` | Fig. 10a, Table I | as scenario 1 with obstacle A hiding the object |
//! | `risky` | Fig. 10b | red object in a corner pocket among obstacles |
//! | `scm-train` | — (ours) | the OA room with red periods, for demonstrating the S&CM's switch |

use std::fmt;

use crate::arena::{Arena, ArenaError};

const SOURCES: [(&str, &str); 9] = [
    ("oa-train", include_str!("../arenas/oa-train.toml")),
    ("gs-train", include_str!("../arenas/gs-train.toml")),
    ("oa-test", include_str!("../arenas/oa-test.toml")),
    ("gs-test", include_str!("../arenas/gs-test.toml")),
    ("hierarchy", include_str!("../arenas/hierarchy.toml")),
    ("scenario1", include_str!("../arenas/scenario1.toml")),
    ("scenario2", include_str!("../arenas/scenario2.toml")),
    ("risky", include_str!("../arenas/risky.toml")),
    ("scm-train", include_str!("../arenas/scm-train.toml")),
];

/// The names of the built-in arenas.
pub fn names() -> impl Iterator<Item = &'static str> {
    SOURCES.iter().map(|(n, _)| *n)
}

/// The TOML source of a built-in arena.
pub fn source(name: &str) -> Option<&'static str> {
    SOURCES.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}

/// A built-in arena could not be provided.
#[derive(Clone, Debug, PartialEq)]
pub enum BuiltinError {
    /// No built-in arena has this name.
    Unknown(String),
    /// The built-in file is invalid (a bug; the tests parse every one).
    Invalid(String, ArenaError),
}

impl fmt::Display for BuiltinError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unknown(n) => {
                write!(f, "no built-in arena is called `{n}` (known: {})", names().collect::<Vec<_>>().join(", "))
            }
            Self::Invalid(n, e) => write!(f, "built-in arena `{n}` is invalid: {e}"),
        }
    }
}

impl std::error::Error for BuiltinError {}

/// The built-in arena called `name`.
pub fn arena(name: &str) -> Result<Arena, BuiltinError> {
    let src = source(name).ok_or_else(|| BuiltinError::Unknown(name.to_string()))?;
    Arena::from_toml_str(src).map_err(|e| BuiltinError::Invalid(name.to_string(), e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_parses_under_its_own_name() {
        for n in names() {
            let a = arena(n).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(a.name, n);
            assert!(!a.description.is_empty());
        }
        assert_eq!(names().count(), 9);
    }

    #[test]
    fn unknown_names_are_errors() {
        let e = arena("nowhere").unwrap_err();
        assert!(matches!(e, BuiltinError::Unknown(_)));
        assert!(e.to_string().contains("oa-train"));
    }
}
