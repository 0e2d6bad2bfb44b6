//! The eight solution branches of a 6R arm with a spherical wrist, and one closed-form solution.

use std::fmt;
use std::str::FromStr;

/// The wrist label of the value `sin(q5 - q5_straight)`.
pub(super) fn wrist_label(value: f64) -> Wrist {
    if value <= 0.0 {
        Wrist::NoFlip
    } else {
        Wrist::Flip
    }
}

/// Which side of the shoulder the wrist centre is on (see [`SphericalWristIk`](super::SphericalWristIk) for the exact
/// definition). On an arm without shoulder offset, `Right` reaches to the front of link 1 and
/// `Left` over its back.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Shoulder {
    /// The wrist centre is behind the shoulder plane (lefty).
    Left,
    /// The wrist centre is in front of the shoulder plane (righty).
    Right,
}

/// Which side of the shoulder-wrist line the elbow is on (see [`SphericalWristIk`](super::SphericalWristIk)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Elbow {
    /// The elbow is above the shoulder-wrist line.
    Up,
    /// The elbow is below the shoulder-wrist line.
    Down,
}

/// Sign of joint 5 from its straight position (see [`SphericalWristIk`](super::SphericalWristIk)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Wrist {
    /// `sin(q5 - q5_straight) > 0`.
    Flip,
    /// `sin(q5 - q5_straight) <= 0`.
    NoFlip,
}

impl Shoulder {
    /// `"left"` or `"right"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Shoulder::Left => "left",
            Shoulder::Right => "right",
        }
    }
}

impl Elbow {
    /// `"up"` or `"down"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Elbow::Up => "up",
            Elbow::Down => "down",
        }
    }
}

impl Wrist {
    /// `"flip"` or `"noflip"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Wrist::Flip => "flip",
            Wrist::NoFlip => "noflip",
        }
    }
}

impl fmt::Display for Shoulder {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Display for Elbow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Display for Wrist {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// One of the (up to) eight solution branches of a 6R arm with a spherical wrist: shoulder,
/// elbow and wrist configuration, as defined in [`SphericalWristIk`](super::SphericalWristIk).
///
/// Written and parsed as `shoulder-elbow-wrist`, e.g. `right-up-noflip`. Parsing ignores case and
/// also takes the one-letter forms `r-u-n` and `run` (`l`/`r`, `u`/`d`, `n`/`f`, the letters of
/// Corke's toolbox, with the same meaning for the PUMA 560, see [`SphericalWristIk`](super::SphericalWristIk)).
///
/// ```
/// use coop_kinematics::ik::{Branch, Elbow, Shoulder, Wrist};
/// let branch: Branch = "left-up-flip".parse().unwrap();
/// assert_eq!(branch, Branch { shoulder: Shoulder::Left, elbow: Elbow::Up, wrist: Wrist::Flip });
/// assert_eq!(branch.to_string(), "left-up-flip");
/// assert_eq!("R-D-N".parse::<Branch>().unwrap().to_string(), "right-down-noflip");
/// assert_eq!(Branch::ALL[branch.index()], branch);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Branch {
    /// Shoulder configuration.
    pub shoulder: Shoulder,
    /// Elbow configuration.
    pub elbow: Elbow,
    /// Wrist configuration.
    pub wrist: Wrist,
}

impl Branch {
    /// The eight branches, in the order [`SphericalWristIk::solve`](super::SphericalWristIk::solve) returns them: right before
    /// left, up before down, noflip before flip.
    pub const ALL: [Branch; 8] = {
        use Elbow::{Down, Up};
        use Shoulder::{Left, Right};
        use Wrist::{Flip, NoFlip};
        [
            Branch {
                shoulder: Right,
                elbow: Up,
                wrist: NoFlip,
            },
            Branch {
                shoulder: Right,
                elbow: Up,
                wrist: Flip,
            },
            Branch {
                shoulder: Right,
                elbow: Down,
                wrist: NoFlip,
            },
            Branch {
                shoulder: Right,
                elbow: Down,
                wrist: Flip,
            },
            Branch {
                shoulder: Left,
                elbow: Up,
                wrist: NoFlip,
            },
            Branch {
                shoulder: Left,
                elbow: Up,
                wrist: Flip,
            },
            Branch {
                shoulder: Left,
                elbow: Down,
                wrist: NoFlip,
            },
            Branch {
                shoulder: Left,
                elbow: Down,
                wrist: Flip,
            },
        ]
    };

    /// Position of this branch in [`Branch::ALL`].
    pub fn index(self) -> usize {
        let shoulder = match self.shoulder {
            Shoulder::Right => 0,
            Shoulder::Left => 4,
        };
        let elbow = match self.elbow {
            Elbow::Up => 0,
            Elbow::Down => 2,
        };
        let wrist = match self.wrist {
            Wrist::NoFlip => 0,
            Wrist::Flip => 1,
        };
        shoulder + elbow + wrist
    }
}

impl fmt::Display for Branch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}-{}-{}", self.shoulder, self.elbow, self.wrist)
    }
}

impl FromStr for Branch {
    /// A message naming the text and the accepted forms.
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let lower = text.trim().to_ascii_lowercase();
        let parts: Vec<&str> = if lower.contains('-') {
            lower.split('-').collect()
        } else if lower.len() == 3 && lower.is_ascii() {
            vec![&lower[0..1], &lower[1..2], &lower[2..3]]
        } else {
            Vec::new()
        };
        let bad = || {
            format!(
                "`{text}` is not an IK branch: expected shoulder-elbow-wrist, \
                 (left|right)-(up|down)-(noflip|flip), e.g. `right-up-noflip`, `r-u-n` or `run`"
            )
        };
        let [shoulder, elbow, wrist] = parts.as_slice() else {
            return Err(bad());
        };
        let shoulder = match *shoulder {
            "right" | "r" => Shoulder::Right,
            "left" | "l" => Shoulder::Left,
            _ => return Err(bad()),
        };
        let elbow = match *elbow {
            "up" | "u" => Elbow::Up,
            "down" | "d" => Elbow::Down,
            _ => return Err(bad()),
        };
        let wrist = match *wrist {
            "noflip" | "n" => Wrist::NoFlip,
            "flip" | "f" => Wrist::Flip,
            _ => return Err(bad()),
        };
        Ok(Branch {
            shoulder,
            elbow,
            wrist,
        })
    }
}

/// The singular configurations a closed-form solution lies at (within `SINGULAR_TOL` of the
/// arm's size, or of the workspace boundary for the elbow). At a shoulder or wrist singularity
/// the solution is one of infinitely many: the free joint took the reference's value.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Singularity {
    /// The wrist centre is on axis 1: joint 1 is free (it turns the wrist centre about itself).
    pub shoulder: bool,
    /// The wrist centre is at the arm's full stretch or fold: elbow up and down coincide.
    pub elbow: bool,
    /// Axes 4 and 6 are aligned (joint 5 straight): only `q4 + q6` (or `q4 - q6`) is fixed.
    pub wrist: bool,
}

impl Singularity {
    /// Whether any of the three holds.
    pub fn any(self) -> bool {
        self.shoulder || self.elbow || self.wrist
    }

    /// The names of those that hold (`"shoulder"`, `"elbow"`, `"wrist"`), for JSON.
    pub fn names(self) -> Vec<&'static str> {
        [
            (self.shoulder, "shoulder"),
            (self.elbow, "elbow"),
            (self.wrist, "wrist"),
        ]
        .into_iter()
        .filter_map(|(holds, name)| holds.then_some(name))
        .collect()
    }

    /// Both flags' union.
    pub fn union(self, other: Singularity) -> Singularity {
        Singularity {
            shoulder: self.shoulder || other.shoulder,
            elbow: self.elbow || other.elbow,
            wrist: self.wrist || other.wrist,
        }
    }
}

impl fmt::Display for Singularity {
    /// What each singularity means for the solutions, one clause each, joined by "; ".
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut clauses = Vec::new();
        if self.shoulder {
            clauses.push(
                "shoulder singularity (the wrist centre is on axis 1): any q1 reaches the \
                 target, with the other joints following it",
            );
        }
        if self.elbow {
            clauses.push(
                "elbow singularity (the arm at full stretch or fold): elbow up and down coincide",
            );
        }
        if self.wrist {
            clauses.push(
                "wrist singularity (joint 5 straight, axes 4 and 6 aligned): only q4 + q6 (or \
                 q4 - q6) is fixed, so infinitely many (q4, q6) reach the target, and flip and \
                 noflip coincide",
            );
        }
        f.write_str(&clauses.join("; "))
    }
}

/// One closed-form solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BranchSolution {
    /// Joint angles (rad), each wrapped into its joint limits when a multiple of `2 pi` allows,
    /// else into `(-pi, pi]`.
    pub q: [f64; 6],
    /// The branch of `q` (what [`SphericalWristIk::branch_of`](super::SphericalWristIk::branch_of) returns for it).
    pub branch: Branch,
    /// `|log(base_from_tool(q)^-1 target)|` by the model's forward kinematics.
    pub residual: f64,
    /// `true` when every `q[k]` is inside joint `k`'s position limits.
    pub within_limits: bool,
    /// The singularities `q` lies at; at a shoulder (wrist) singularity, q1 (q4) is the
    /// reference's value (0 without one).
    pub singular: Singularity,
}
