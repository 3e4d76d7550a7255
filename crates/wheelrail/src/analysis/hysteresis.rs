//! The comparison of a sweep run up and down the same grid: where the two directions reach
//! motions of different q (hysteresis, coexisting attractors). One rule, used by
//! `wheelrail sweep --follow both`, `reproduce`'s hysteresis.csv and REPORT.md.

/// One grid value of a sweep run both ways.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionPair {
    /// The parameter value (the up sweep's).
    pub value: f64,
    /// q = p/n of the up sweep's point (`failed` where its run failed).
    pub q_up: String,
    /// q of the down sweep's point at the same value.
    pub q_down: String,
}

impl DirectionPair {
    /// Whether the two directions reached motions of different q.
    pub fn differ(&self) -> bool {
        self.q_up != self.q_down
    }
}

/// Pairs the up sweep's points `(value, q)` with the down sweep's: point i of the up sweep
/// and point n−1−i of the down sweep share a grid value. `None` when the two sweeps have
/// different lengths (they are not one grid run both ways).
///
/// ```
/// use wheelrail::analysis::hysteresis::{compare_directions, differing_ranges};
/// let up = [(1.0, "1/1"), (1.1, "2/2"), (1.2, "2/2"), (1.3, "1/1")];
/// let down = [(1.3, "1/1"), (1.2, "1/1"), (1.1, "1/1"), (1.0, "1/1")];
/// let pairs = compare_directions(&up, &down).unwrap();
/// assert!(pairs[1].differ() && pairs[2].differ() && !pairs[3].differ());
/// assert_eq!(differing_ranges(&pairs, 0.1), [(1.1, 1.2)]);
/// ```
pub fn compare_directions<Q: AsRef<str>>(
    up: &[(f64, Q)],
    down: &[(f64, Q)],
) -> Option<Vec<DirectionPair>> {
    if up.len() != down.len() {
        return None;
    }
    Some(
        up.iter()
            .zip(down.iter().rev())
            .map(|((value, qu), (_, qd))| DirectionPair {
                value: *value,
                q_up: qu.as_ref().to_string(),
                q_down: qd.as_ref().to_string(),
            })
            .collect(),
    )
}

/// The ranges `[first, last]` of values where the directions differ: differing values at
/// most 1.5 grid steps apart (`step`, the grid's spacing) belong to one range, so a range
/// is a run of neighbouring grid points.
pub fn differing_ranges(pairs: &[DirectionPair], step: f64) -> Vec<(f64, f64)> {
    let mut ranges: Vec<(f64, f64)> = Vec::new();
    for p in pairs.iter().filter(|p| p.differ()) {
        match ranges.last_mut() {
            Some(r) if (p.value - r.1).abs() <= 1.5 * step => r.1 = p.value,
            _ => ranges.push((p.value, p.value)),
        }
    }
    ranges
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Differing points 1.5 steps apart join one range; 1.6 steps apart start a new one;
    /// equal directions give none; different lengths are no pair.
    #[test]
    fn ranges_join_neighbours_only() {
        let pair = |value: f64, differ: bool| DirectionPair {
            value,
            q_up: "1/1".into(),
            q_down: if differ { "2/2" } else { "1/1" }.into(),
        };
        let joined = [pair(0.0, true), pair(1.5, true), pair(2.0, false)];
        assert_eq!(differing_ranges(&joined, 1.0), [(0.0, 1.5)]);
        let split = [pair(0.0, true), pair(1.6, true)];
        assert_eq!(differing_ranges(&split, 1.0), [(0.0, 0.0), (1.6, 1.6)]);
        assert!(differing_ranges(&[pair(0.0, false)], 1.0).is_empty());
        assert!(compare_directions(&[(0.0, "1/1")], &[]).is_none());
    }
}
