//! Where a result came from: the comparison of recorded tunable values with the values a
//! model is evaluated at, shared by the readers of gait files and plant files, so that a
//! result made for one parameter set is never used with another.

use std::collections::BTreeMap;

/// Relative tolerance when comparing recorded tunable values (they are written to JSON with
/// round-trip digits, so equal values compare equal; this only absorbs a hand-edited file's
/// last digit).
pub const TUNABLE_RTOL: f64 = 1e-12;

/// `name=value` pairs joined by spaces, `(none)` when empty.
pub fn show_tunables<'a>(items: impl IntoIterator<Item = (&'a String, &'a f64)>) -> String {
    let items: Vec<String> = items.into_iter().map(|(n, v)| format!("{n}={v}")).collect();
    if items.is_empty() {
        "(none)".to_string()
    } else {
        items.join(" ")
    }
}

/// `None` when `recorded` has exactly the names of `now` with the same values (to
/// [`TUNABLE_RTOL`]); otherwise a sentence naming both sets.
pub fn tunables_mismatch(recorded: &BTreeMap<String, f64>, now: &[(String, f64)]) -> Option<String> {
    let now: BTreeMap<String, f64> = now.iter().cloned().collect();
    let same = recorded.len() == now.len()
        && recorded
            .iter()
            .zip(&now)
            .all(|((a, x), (b, y))| a == b && (x == y || (x - y).abs() <= TUNABLE_RTOL * x.abs().max(y.abs())));
    (!same).then(|| {
        format!("it was made with tunables {}, the model's are {}", show_tunables(recorded), show_tunables(&now))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(items: &[(&str, f64)]) -> BTreeMap<String, f64> {
        items.iter().map(|(n, v)| (n.to_string(), *v)).collect()
    }

    fn list(items: &[(&str, f64)]) -> Vec<(String, f64)> {
        items.iter().map(|(n, v)| (n.to_string(), *v)).collect()
    }

    #[test]
    fn equal_sets_match_and_other_values_or_names_do_not() {
        assert_eq!(tunables_mismatch(&map(&[("k", 1.5), ("v_y", 0.4)]), &list(&[("v_y", 0.4), ("k", 1.5)])), None);
        assert_eq!(tunables_mismatch(&map(&[]), &[]), None);
        let other = tunables_mismatch(&map(&[("k", 1.5)]), &list(&[("k", 1.6)])).expect("another value");
        assert!(other.contains("k=1.5") && other.contains("k=1.6"), "{other}");
        assert!(tunables_mismatch(&map(&[("k", 1.5)]), &list(&[("c", 1.5)])).is_some(), "another name");
        assert!(tunables_mismatch(&map(&[("k", 1.5)]), &[]).unwrap_or_default().contains("(none)"));
        // the last digit of a hand-edited file is absorbed, a relative 1e-9 is not
        assert_eq!(tunables_mismatch(&map(&[("k", 1.5)]), &list(&[("k", 1.5 * (1.0 + 1e-14))])), None);
        assert!(tunables_mismatch(&map(&[("k", 1.5)]), &list(&[("k", 1.5 * (1.0 + 1e-9))])).is_some());
    }
}
