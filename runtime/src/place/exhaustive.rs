//! Every set of `m` groups, evaluated exactly: the global optimum of a small placement
//! problem (the oracle of the greedy selection's tests).

use super::candidates::Candidates;
use super::objective::{Objective, SetValue};
use crate::gait::GaitError;

/// Largest number of sets [`exhaustive`] evaluates before it refuses.
pub const MAX_SETS: u128 = 2_000_000;

/// The best set of `m` groups of `candidates` (candidate positions, ascending) and its value.
pub fn exhaustive(
    objective: &Objective,
    candidates: &Candidates,
    m: usize,
) -> Result<(Vec<usize>, SetValue), GaitError> {
    let (groups, value) = best_groups(objective, candidates, m)?;
    let mut s: Vec<usize> = groups.iter().flat_map(|&g| candidates.groups[g].iter().copied()).collect();
    s.sort_unstable();
    Ok((s, value))
}

/// The best set of `m` groups as group indices (ascending) and its value.
pub fn best_groups(
    objective: &Objective,
    candidates: &Candidates,
    m: usize,
) -> Result<(Vec<usize>, SetValue), GaitError> {
    let n = candidates.groups.len();
    if m == 0 || m > n {
        return Err(GaitError::InvalidArgument(format!("cannot choose {m} of {n} candidate groups")));
    }
    let sets = binomial(n, m);
    if sets > MAX_SETS {
        return Err(GaitError::InvalidArgument(format!(
            "{sets} sets of {m} among {n} groups are too many to enumerate (at most {MAX_SETS})"
        )));
    }
    let mut pick: Vec<usize> = (0..m).collect();
    let mut best: Option<(Vec<usize>, SetValue)> = None;
    loop {
        let mut s: Vec<usize> = pick.iter().flat_map(|&g| candidates.groups[g].iter().copied()).collect();
        s.sort_unstable();
        let v = objective.value(&s)?;
        let better = match &best {
            None => true,
            Some((_, b)) => v.lambda > b.lambda,
        };
        if better {
            best = Some((pick.clone(), v));
        }
        // the next combination in lexicographic order
        let Some(i) = (0..m).rev().find(|&i| pick[i] < n - m + i) else { break };
        pick[i] += 1;
        for k in i + 1..m {
            pick[k] = pick[k - 1] + 1;
        }
    }
    best.ok_or(GaitError::EigenFailed)
}

/// The number of sets of `k` among `n`.
pub fn binomial(n: usize, k: usize) -> u128 {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    (0..k).fold(1u128, |acc, i| acc * (n - i) as u128 / (i + 1) as u128)
}
