//! What a check found: the smallest clearance at the instants measured, the pair it was
//! between, and each pair that came closer than the margin, with when and how deep.

use crate::scene::Scene;

/// One pair that came closer than the margin.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    /// One body's name.
    pub a: String,
    /// The other's.
    pub b: String,
    /// The first time found closer than the margin (s).
    pub t_first: f64,
    /// The last (s).
    pub t_last: f64,
    /// The most it went inside the margin: `margin - signed distance` (m).
    pub depth_max: f64,
}

/// The results of a check.
#[derive(Clone, Debug, PartialEq)]
pub struct CollisionReport {
    /// The smallest signed distance measured (m; negative: penetration depth), at the instants
    /// and the subdivision points where a pair was measured exactly; infinite when no pair is
    /// checked.
    pub min_clearance: f64,
    /// The pair of `min_clearance`, and when.
    pub closest: Option<(String, String, f64)>,
    /// Every pair closer than the margin somewhere, by `t_first`.
    pub collisions: Vec<Contact>,
    /// Exact distance queries run (the bound and the spheres spared the others).
    pub evaluations: u64,
}

/// Whether a pair at signed distance `d` is in contact: closer than `margin`, or at it when
/// the margin is positive (a zero margin is touching only when the bodies overlap).
pub(crate) fn in_contact(d: f64, margin: f64) -> bool {
    d < margin || (d == margin && margin > 0.0)
}

#[derive(Clone, Copy, Debug)]
struct Span {
    t_first: f64,
    t_last: f64,
    depth: f64,
}

/// The running results, one slot per pair, allocated once.
#[derive(Clone, Debug)]
pub(crate) struct Accumulator {
    min: f64,
    closest: Option<(usize, f64)>,
    spans: Vec<Option<Span>>,
}

impl Accumulator {
    pub(crate) fn new(pairs: usize) -> Self {
        Accumulator {
            min: f64::INFINITY,
            closest: None,
            spans: vec![None; pairs],
        }
    }

    pub(crate) fn min_clearance(&self) -> f64 {
        self.min
    }

    /// Pair `p` measured at `t`: signed distance `d` against `margin`.
    pub(crate) fn record(&mut self, p: usize, t: f64, d: f64, margin: f64) {
        if d < self.min {
            self.min = d;
            self.closest = Some((p, t));
        }
        if in_contact(d, margin) {
            let depth = margin - d;
            let span = self.spans[p].get_or_insert(Span {
                t_first: t,
                t_last: t,
                depth,
            });
            span.t_first = span.t_first.min(t);
            span.t_last = span.t_last.max(t);
            span.depth = span.depth.max(depth);
        }
    }

    pub(crate) fn report(&self, scene: &Scene, evaluations: u64) -> CollisionReport {
        let name = |p: usize| {
            let (a, b) = scene.pairs[p];
            (scene.bodies[a].name.clone(), scene.bodies[b].name.clone())
        };
        let mut collisions: Vec<Contact> = self
            .spans
            .iter()
            .enumerate()
            .filter_map(|(p, span)| {
                span.map(|s| {
                    let (a, b) = name(p);
                    Contact {
                        a,
                        b,
                        t_first: s.t_first,
                        t_last: s.t_last,
                        depth_max: s.depth,
                    }
                })
            })
            .collect();
        collisions.sort_by(|x, y| x.t_first.total_cmp(&y.t_first));
        CollisionReport {
            min_clearance: self.min,
            closest: self.closest.map(|(p, t)| {
                let (a, b) = name(p);
                (a, b, t)
            }),
            collisions,
            evaluations,
        }
    }
}
