//! A scene: the arms, every body, and the pairs that must keep apart (what may touch is left
//! out: adjacent links, each arm's hand with the object, the floor under the bases, pairs the
//! task allows).

use coop_kinematics::{ArmModel, JointKind};
use coop_se3::{Isometry3, Vector3};
use parry3d_f64::shape::SharedShape;

use crate::body::{Attachment, Body, Role};
use crate::error::CollisionError;
use crate::shape::BoundingSphere;

/// One arm of a scene.
#[derive(Clone, Debug)]
pub struct SceneArm {
    /// Its name (the prefix of its bodies' names).
    pub name: String,
    /// Its kinematics.
    pub model: ArmModel,
    /// Its base in the world.
    pub world_from_base: Isometry3<f64>,
}

/// A body ready for queries.
#[derive(Clone, Debug)]
pub(crate) struct Prepared {
    pub name: String,
    pub attachment: Attachment,
    /// Parry shapes, each with its pose in the attachment's frame.
    pub parts: Vec<(Isometry3<f64>, SharedShape)>,
    /// Around every part, in the attachment's frame (infinite for the floor).
    pub sphere: BoundingSphere,
    /// The floor's plane (its z = 0, solid below) in the attachment's frame: for the floor,
    /// lower bounds are heights above it, not sphere distances.
    pub floor: Option<Isometry3<f64>>,
    /// Per joint `j` of its arm that moves it: a bound on the distance of any of its points
    /// from joint `j`'s origin, whatever the configuration (`reach`), or, for a prismatic joint,
    /// 1 (a translation moves every point by the joint's increment).
    pub reach: Vec<f64>,
}

/// The arms, the bodies and the pairs to check, with the margin every pair must keep.
#[derive(Clone, Debug)]
pub struct Scene {
    pub(crate) arms: Vec<SceneArm>,
    pub(crate) bodies: Vec<Prepared>,
    pub(crate) pairs: Vec<(usize, usize)>,
    pub(crate) margin: f64,
}

impl Scene {
    /// A scene of `arms` and `bodies` (their attachments index `arms`): every pair of bodies is
    /// checked except two bodies fixed in the world, adjacent bodies of one arm (no body of that
    /// arm between them in the chain: base, link 1..n, tool), the object with each arm's last
    /// link and tool, the floor with each arm's base and first link, and the pairs of `allow`
    /// (body names). Every other pair must keep `margin` (m) apart.
    pub fn new(
        arms: Vec<SceneArm>,
        bodies: &[Body],
        allow: &[(String, String)],
        margin: f64,
    ) -> Result<Scene, CollisionError> {
        let prepared = bodies
            .iter()
            .map(|b| prepare(b, &arms))
            .collect::<Result<Vec<_>, _>>()?;
        let index = |name: &str| {
            bodies.iter().position(|b| b.name == name).ok_or_else(|| {
                let known: Vec<&str> = bodies.iter().take(12).map(|b| b.name.as_str()).collect();
                CollisionError::UnknownBody {
                    name: name.to_owned(),
                    known: known.join(", "),
                }
            })
        };
        let mut allowed = Vec::with_capacity(allow.len());
        for (a, b) in allow {
            let (a, b) = (index(a)?, index(b)?);
            allowed.push((a.min(b), a.max(b)));
        }
        let chains = Chains::of(bodies, &arms);
        let mut pairs = Vec::new();
        for a in 0..bodies.len() {
            for b in a + 1..bodies.len() {
                if !allowed.contains(&(a, b)) && !may_touch(bodies, &arms, &chains, a, b) {
                    pairs.push((a, b));
                }
            }
        }
        Ok(Scene {
            arms,
            bodies: prepared,
            pairs,
            margin,
        })
    }

    /// The pairs checked, as body names.
    pub fn pairs(&self) -> impl Iterator<Item = (&str, &str)> {
        self.pairs
            .iter()
            .map(|&(a, b)| (self.bodies[a].name.as_str(), self.bodies[b].name.as_str()))
    }

    /// The arms.
    pub fn arms(&self) -> &[SceneArm] {
        &self.arms
    }
}

/// A body's place along its arm's chain: base -1, link k at k, tool at n.
fn chain_order(attachment: Attachment, arms: &[SceneArm]) -> Option<(usize, i64)> {
    match attachment {
        Attachment::World => None,
        Attachment::Base { arm } => Some((arm, -1)),
        Attachment::Link { arm, joint } => Some((arm, joint as i64)),
        Attachment::Tool { arm } => Some((arm, arms[arm].model.dof() as i64)),
    }
}

/// What the rules of [`Scene::new`] read of each arm's chain, gathered once: the orders of its
/// link and tool bodies (sorted), and of its links alone (base excluded) the first and last.
struct Chains {
    orders: Vec<Vec<i64>>,
    first_link: Vec<Option<i64>>,
    last_link: Vec<Option<i64>>,
}

impl Chains {
    fn of(bodies: &[Body], arms: &[SceneArm]) -> Chains {
        let mut orders = vec![Vec::new(); arms.len()];
        let mut first_link = vec![None; arms.len()];
        let mut last_link = vec![None; arms.len()];
        for body in bodies {
            let Some((arm, order)) = chain(body, arms) else {
                continue;
            };
            orders[arm].push(order);
            if body.role == Role::Link && order >= 0 {
                first_link[arm] = Some(first_link[arm].map_or(order, |o: i64| o.min(order)));
                last_link[arm] = Some(last_link[arm].map_or(order, |o: i64| o.max(order)));
            }
        }
        orders.iter_mut().for_each(|o| o.sort_unstable());
        Chains {
            orders,
            first_link,
            last_link,
        }
    }
}

/// A link or tool body's arm and place in its chain.
fn chain(body: &Body, arms: &[SceneArm]) -> Option<(usize, i64)> {
    match body.role {
        Role::Link | Role::Tool => chain_order(body.attachment, arms),
        _ => None,
    }
}

/// The rules of [`Scene::new`] for one pair (before `allow`).
fn may_touch(bodies: &[Body], arms: &[SceneArm], chains: &Chains, a: usize, b: usize) -> bool {
    let (ba, bb) = (&bodies[a], &bodies[b]);
    if ba.attachment == Attachment::World && bb.attachment == Attachment::World {
        return true;
    }
    // Adjacent on one chain: no body of the arm strictly between them.
    if let (Some((arm_a, oa)), Some((arm_b, ob))) = (chain(ba, arms), chain(bb, arms))
        && arm_a == arm_b
    {
        let (lo, hi) = (oa.min(ob), oa.max(ob));
        return !chains.orders[arm_a].iter().any(|&o| lo < o && o < hi);
    }
    // The hand that holds the object, the base that stands on the floor.
    for (x, y) in [(ba, bb), (bb, ba)] {
        let Some((arm, order)) = chain(y, arms) else {
            continue;
        };
        let touches = match x.role {
            Role::Object => y.role == Role::Tool || chains.last_link[arm] == Some(order),
            Role::Floor => order < 0 || chains.first_link[arm] == Some(order),
            _ => false,
        };
        if touches {
            return true;
        }
    }
    false
}

/// The parry shapes, bounding sphere and motion reach of a body.
fn prepare(body: &Body, arms: &[SceneArm]) -> Result<Prepared, CollisionError> {
    let mut parts = Vec::with_capacity(body.parts.len());
    let mut spheres = Vec::with_capacity(body.parts.len());
    let mut floor = None;
    for (frame_from_shape, shape) in &body.parts {
        let (parry, shape_from_parry) = shape.parry(&body.name)?;
        parts.push((frame_from_shape * shape_from_parry, parry));
        let s = shape.bounding_sphere();
        spheres.push(BoundingSphere {
            centre: (frame_from_shape * nalgebra::Point3::from(s.centre)).coords,
            radius: s.radius,
        });
        if matches!(shape, crate::shape::Shape::HalfSpace) {
            floor = Some(*frame_from_shape);
        }
    }
    let sphere = enclosing(&spheres);
    let reach = match body.attachment {
        Attachment::Link { arm, joint } => reach(&arms[arm], joint, &sphere)?,
        Attachment::Tool { arm } => {
            let model = &arms[arm].model;
            let last_from_tool = model.last_from_flange() * model.flange_from_tool();
            let in_last = BoundingSphere {
                centre: (last_from_tool * nalgebra::Point3::from(sphere.centre)).coords,
                radius: sphere.radius,
            };
            reach(&arms[arm], model.dof() - 1, &in_last)?
        }
        Attachment::World | Attachment::Base { .. } => Vec::new(),
    };
    Ok(Prepared {
        name: body.name.clone(),
        attachment: body.attachment,
        parts,
        sphere,
        floor,
        reach,
    })
}

/// A sphere holding the spheres (about the first's centre: simple, not the smallest).
fn enclosing(spheres: &[BoundingSphere]) -> BoundingSphere {
    let centre = spheres.first().map_or(Vector3::zeros(), |s| s.centre);
    let radius = spheres
        .iter()
        .map(|s| (s.centre - centre).norm() + s.radius)
        .fold(0.0, f64::max);
    BoundingSphere { centre, radius }
}

/// For each joint `j <= k` of `arm`: the chain's length from joint `j`'s origin to joint `k`'s
/// (each prismatic joint between adding its largest travel) plus the body's sphere, given in
/// joint `k`'s frame: no point of the body is farther from joint `j`'s origin, in any
/// configuration. Prismatic joints get 1 (their increment moves every point by as much).
fn reach(arm: &SceneArm, k: usize, sphere: &BoundingSphere) -> Result<Vec<f64>, CollisionError> {
    let joints = arm.model.joints();
    let own = sphere.centre.norm() + sphere.radius;
    let mut out = vec![0.0; k + 1];
    let mut length = own;
    for j in (0..=k).rev() {
        out[j] = match joints[j].kind {
            JointKind::Revolute => length,
            JointKind::Prismatic => 1.0,
        };
        // Joint j's origin seen from joint j - 1's: its fixed offset, plus its travel.
        let travel = match joints[j].kind {
            JointKind::Revolute => 0.0,
            JointKind::Prismatic => {
                let limits = &joints[j].limits;
                let travel = limits.lower.abs().max(limits.upper.abs());
                if !travel.is_finite() {
                    return Err(CollisionError::UnboundedPrismatic {
                        arm: arm.name.clone(),
                        joint: j + 1,
                    });
                }
                travel
            }
        };
        length += joints[j].previous_from_joint.translation.vector.norm() + travel;
    }
    Ok(out)
}
