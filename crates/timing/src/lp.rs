//! The two-variable linear program of one TOPP-RA stage (Pham and Pham 2018, Sec. IV): the
//! smallest and largest `x` over the polygon `{(u, x) : alpha_k u + beta_k x <= gamma_k}`.
//!
//! `u` is eliminated exactly (Fourier-Motzkin): a row with `alpha > 0` bounds `u` from above, one
//! with `alpha < 0` from below, and a pair of such rows admits some `u` exactly where their
//! non-negative combination that cancels `u`, `|alpha_l| row_k + alpha_k row_l`, holds. The
//! feasible `x` are then an interval cut out by those combinations and the rows without `u`. With
//! tens of rows per stage the pairs cost less than a general solver's set-up, and the answer is
//! exact to the rounding of one product per coefficient.

/// One inequality `alpha u + beta x <= gamma`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// The coefficient of `u` (the path acceleration `s_ddot`).
    pub alpha: f64,
    /// The coefficient of `x` (the squared path speed `s_dot^2`).
    pub beta: f64,
    /// The bound.
    pub gamma: f64,
}

impl Row {
    /// `alpha u + beta x <= gamma`.
    pub fn new(alpha: f64, beta: f64, gamma: f64) -> Self {
        Self { alpha, beta, gamma }
    }

    /// The same inequality scaled so that `max(|alpha|, |beta|) = 1` (a row of zeros is kept).
    fn normalised(self) -> Self {
        let scale = self.alpha.abs().max(self.beta.abs());
        if scale > 0.0 {
            Self::new(self.alpha / scale, self.beta / scale, self.gamma / scale)
        } else {
            self
        }
    }
}

/// Below this, a normalised row's `alpha` counts as 0: the row bounds `x` alone (a joint whose
/// path derivative vanishes at this `s`; its `u` coefficient carries no information).
pub const ALPHA_TINY: f64 = 1e-12;

/// The interval of `x` over which some `u` satisfies every row, or `None` when there is none.
/// Bounds are exact; `slack` only decides feasibility: a row of zeros with `gamma >= -slack`,
/// or bounds crossed by at most `slack`, count as met (rounding of the caller's bounds).
pub fn x_range(rows: &[Row], slack: f64) -> Option<(f64, f64)> {
    let rows: Vec<Row> = rows.iter().map(|r| r.normalised()).collect();
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut bound = |beta: f64, gamma: f64| -> bool {
        if beta > 0.0 {
            hi = hi.min(gamma / beta);
        } else if beta < 0.0 {
            lo = lo.max(gamma / beta);
        } else if gamma < -slack {
            return false;
        }
        true
    };
    for r in &rows {
        if r.alpha.abs() <= ALPHA_TINY && !bound(r.beta, r.gamma) {
            return None;
        }
    }
    for upper in rows.iter().filter(|r| r.alpha > ALPHA_TINY) {
        for lower in rows.iter().filter(|r| r.alpha < -ALPHA_TINY) {
            // upper.alpha * lower + |lower.alpha| * upper: the u terms cancel.
            let (a, b) = (upper.alpha, -lower.alpha);
            let beta = a * lower.beta + b * upper.beta;
            let gamma = a * lower.gamma + b * upper.gamma;
            if !bound(beta, gamma) {
                return None;
            }
        }
    }
    // Bounds that cross by no more than `slack` meet in one point: rounding.
    (lo <= hi + slack).then_some((lo.min(hi), hi.max(lo)))
}

/// The interval of `u` allowed by every row at this `x` (rows with a tiny `alpha` are left out:
/// they bound `x`, which the caller has already placed in [`x_range`]).
pub fn u_range(rows: &[Row], x: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for r in rows.iter().map(|r| r.normalised()) {
        if r.alpha > ALPHA_TINY {
            hi = hi.min((r.gamma - r.beta * x) / r.alpha);
        } else if r.alpha < -ALPHA_TINY {
            lo = lo.max((r.gamma - r.beta * x) / r.alpha);
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The smallest and largest x over the polygon by brute force: every vertex (the
    /// intersection of two rows) that satisfies every row.
    fn by_vertices(rows: &[Row]) -> Option<(f64, f64)> {
        let mut found: Option<(f64, f64)> = None;
        for (i, p) in rows.iter().enumerate() {
            for q in &rows[i + 1..] {
                let det = p.alpha * q.beta - p.beta * q.alpha;
                if det.abs() < 1e-9 {
                    continue;
                }
                let u = (p.gamma * q.beta - p.beta * q.gamma) / det;
                let x = (p.alpha * q.gamma - p.gamma * q.alpha) / det;
                if rows
                    .iter()
                    .all(|r| r.alpha * u + r.beta * x <= r.gamma + 1e-9)
                {
                    found = Some(found.map_or((x, x), |(lo, hi)| (lo.min(x), hi.max(x))));
                }
            }
        }
        found
    }

    fn row() -> impl Strategy<Value = Row> {
        (-1.0..1.0f64, -1.0..1.0f64, -0.2..1.0f64).prop_map(|(a, b, c)| Row::new(a, b, c))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Over bounded polygons (a box on u and x plus random rows), the interval is the one
        /// of the polygon's vertices.
        #[test]
        fn the_range_is_that_of_the_vertices(rows in prop::collection::vec(row(), 0..12)) {
            let mut all = vec![
                Row::new(1.0, 0.0, 3.0),
                Row::new(-1.0, 0.0, 3.0),
                Row::new(0.0, 1.0, 2.0),
                Row::new(0.0, -1.0, 0.0),
            ];
            all.extend(rows);
            let got = x_range(&all, 0.0);
            let expected = by_vertices(&all);
            match (got, expected) {
                (Some(g), Some(e)) => {
                    prop_assert!((g.0 - e.0).abs() < 1e-7 && (g.1 - e.1).abs() < 1e-7, "{g:?} vs {e:?}");
                    // u_range at the largest x is non-empty.
                    let (lo, hi) = u_range(&all, g.1);
                    prop_assert!(lo <= hi + 1e-7, "{lo} > {hi}");
                }
                // A polygon reduced to a sliver can be missed by the vertex test's det cut.
                (Some(g), None) => prop_assert!((g.1 - g.0).abs() < 1e-6, "{g:?}"),
                (None, e) => prop_assert!(e.is_none(), "infeasible, but {e:?}"),
            }
        }
    }

    #[test]
    fn a_stage_of_one_joint_gives_the_classic_bounds() {
        // |q' u + q'' x| <= a with q' = 2, q'' = 1, a = 4; x <= 9 from the speed limit; the next
        // stage's set [0, 5] reached with x + 2 * 0.1 u.
        let rows = [
            Row::new(2.0, 1.0, 4.0),
            Row::new(-2.0, -1.0, 4.0),
            Row::new(0.0, 1.0, 9.0),
            Row::new(0.0, -1.0, 0.0),
            Row::new(0.2, 1.0, 5.0),
            Row::new(-0.2, -1.0, 0.0),
        ];
        let (lo, hi) = x_range(&rows, 0.0).unwrap_or((f64::NAN, f64::NAN));
        // Largest x: decelerate fully, u = (-4 - x) / 2, and land at <= 5: x - 0.1 (4 + x) <= 5.
        assert_eq!(lo, 0.0);
        assert!((hi - 5.4 / 0.9).abs() < 1e-12, "{hi}");
        let (ul, uh) = u_range(&rows, hi);
        assert!((ul - (-4.0 - hi) / 2.0).abs() < 1e-12 && ul <= uh + 1e-12);
        assert!(x_range(&[Row::new(0.0, 0.0, -1.0)], 0.0).is_none());
    }
}
