//! The built-in scenes: the files in `scenes/`, compiled into the binary so
//! that `capsim run NAME` works from any directory.

macro_rules! scenes {
    ($($name:literal),* $(,)?) => {
        /// (name, TOML source) of every built-in scene.
        pub const BUILTIN: &[(&str, &str)] = &[
            $(($name, include_str!(concat!("../../scenes/", $name, ".toml")))),*
        ];
    };
}

scenes!(
    "paper-fig6-rho0.9",
    "paper-fig6-rho1.5",
    "paper-fig6-rho5.0",
    "paper-fig7-rho0.5",
    "paper-fig7-rho0.7",
    "paper-fig11-v0.6",
    "paper-fig11-v3.5",
    "paper-fig11-v5.0",
    "table1-si",
    "sticking-mu0.1",
    "liftoff-demo",
    "paper-fig3",
    "paper-fig8",
    "table1-tracking",
    "pdc-tracking",
);

/// The TOML text of the built-in scene `name`, if there is one.
pub fn find(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}

/// Up to three built-in names closest to `name` (edit distance at most a
/// third of its length, or sharing its prefix), closest first.
pub fn nearest(name: &str) -> Vec<String> {
    let mut scored: Vec<(usize, &str)> = BUILTIN
        .iter()
        .map(|(n, _)| (strsim::levenshtein(name, n), *n))
        .filter(|(d, n)| *d <= (name.len() / 3).max(2) || (name.len() >= 4 && n.starts_with(name)))
        .collect();
    scored.sort();
    scored.into_iter().take(3).map(|(_, n)| n.to_string()).collect()
}
