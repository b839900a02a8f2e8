//! The rimless wheel: a rigid wheel of mass 1 with spokes of unit length at
//! half-angle `alpha` between neighbours, its mass at the hub with a radius
//! of gyration `r` about the hub (`gyration`, in spoke lengths; 0 is a point
//! mass at the hub), l = g = 1. State `(theta, theta_dot)`, the stance
//! spoke's angle from the slope normal. Pivoting on the stance spoke's tip,
//! `(1 + r^2) theta_ddot = sin(theta - slope)`. A step runs from
//! theta = +alpha to theta = -alpha, where the next spoke lands plastically,
//! conserving angular momentum about the new contact:
//! `theta_dot+ = eta theta_dot-`, `eta = (cos 2 alpha + r^2) / (1 + r^2)`.

use crate::error::{CoreError, non_negative, slope};
use crate::hybrid::{Direction, Guard, HybridModel, Name, Transition};

pub const SPOKE_STRIKE: usize = 0;
pub const ROLL_BACK: usize = 1;

static GUARDS: [Guard; 2] = [
    Guard {
        id: SPOKE_STRIKE,
        direction: Direction::Falling,
        kind: Name::Static("heelstrike"),
    },
    Guard {
        id: ROLL_BACK,
        direction: Direction::Rising,
        kind: Name::Static("stopped"),
    },
];

#[derive(Clone, Debug)]
pub struct RimlessWheel {
    pub slope: f64,
    pub half_angle: f64,
    /// Radius of gyration about the hub over the spoke length (>= 0).
    pub gyration: f64,
    /// 1 + gyration^2: the moment of inertia about a spoke tip.
    inertia: f64,
    /// The impact's rate ratio, (cos 2 alpha + r^2) / (1 + r^2).
    restitution: f64,
}

impl RimlessWheel {
    /// A wheel with a point mass at the hub (`gyration = 0`).
    pub fn new(slope_angle: f64, half_angle: f64) -> Result<Self, CoreError> {
        Self::with_gyration(slope_angle, half_angle, 0.0)
    }

    /// A wheel whose moment of inertia about the hub is `gyration^2` (mass 1,
    /// spoke length 1).
    pub fn with_gyration(
        slope_angle: f64,
        half_angle: f64,
        gyration: f64,
    ) -> Result<Self, CoreError> {
        let slope = slope(slope_angle)?;
        if !(half_angle.is_finite() && half_angle > 0.0 && half_angle < std::f64::consts::FRAC_PI_4)
        {
            return Err(CoreError::invalid(
                "half_angle",
                format!(
                    "must lie in (0, pi/4) radians (at least four spokes... and a cos(2 alpha) > 0), got {half_angle}"
                ),
            ));
        }
        let gyration = non_negative("gyration", gyration)?;
        let r2 = gyration * gyration;
        if !r2.is_finite() {
            return Err(CoreError::invalid(
                "gyration",
                format!("must be small enough to square (below about 1e154), got {gyration:e}"),
            ));
        }
        let inertia = 1.0 + r2;
        let restitution = ((2.0 * half_angle).cos() + r2) / inertia;
        Ok(RimlessWheel {
            slope,
            half_angle,
            gyration,
            inertia,
            restitution,
        })
    }

    /// The rate ratio of the impact, theta_dot+ / theta_dot- =
    /// (cos 2 alpha + r^2) / (1 + r^2).
    pub fn impact_ratio(&self) -> f64 {
        self.restitution
    }

    /// The closed-form rolling fixed point of the return map (theta_dot just
    /// after impact). Energy over a step gives
    /// `w_end^2 = w_start^2 + k`, `k = 4 sin(alpha) sin(slope) / (1 + r^2)`,
    /// and the impact `w_next = eta w_end`, so `w*^2 = eta^2 k / (1 - eta^2)`
    /// with `1 - eta^2 = 4 sin^2(alpha) (cos^2(alpha) + r^2) / (1 + r^2)^2`:
    /// `w* = -sqrt(eta (cos 2 alpha + r^2) / (cos^2 alpha + r^2) sin(slope) / sin(alpha))`
    /// (r = 0: `-cot(2 alpha) sqrt(4 sin(alpha) sin(slope))`), written without
    /// the cancellation in `1 - eta^2` or an overflow for large r. NaN for a
    /// slope < 0, where the wheel has no steady rolling.
    pub fn fixed_point_rate(&self) -> f64 {
        let a = self.half_angle;
        let r2 = self.gyration * self.gyration;
        let c = a.cos();
        let ratio = ((2.0 * a).cos() + r2) / (c * c + r2);
        -(self.restitution * ratio * self.slope.sin() / a.sin()).sqrt()
    }

    /// This wheel in 3-D ([`rimless_wheel3d`], a flat wheel with this
    /// gyration about its axle): its straight downhill rolling is this
    /// wheel's motion. The half-angle must be pi over a whole number of
    /// spokes and the gyration positive.
    pub fn description3d(&self) -> Result<crate::description::Description, CoreError> {
        let n = std::f64::consts::PI / self.half_angle;
        let spokes = n.round();
        if (n - spokes).abs() > 1e-9 * n {
            return Err(CoreError::invalid(
                "half_angle",
                format!(
                    "a 3-D wheel has a whole number of spokes: pi / half_angle = {n}, not a whole \
                     number"
                ),
            ));
        }
        rimless_wheel3d(spokes as usize, self.slope, self.gyration)
    }

    /// The slope of the return map at its fixed point, eta^2 =
    /// ((cos 2 alpha + r^2) / (1 + r^2))^2 (cos^2(2 alpha) for r = 0; it
    /// tends to 1 as r grows).
    pub fn map_slope(&self) -> f64 {
        self.restitution * self.restitution
    }
}

impl HybridModel for RimlessWheel {
    fn dim(&self) -> usize {
        2
    }
    fn section_dim(&self) -> usize {
        1
    }
    fn rhs(&self, _mode: usize, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = (x[0] - self.slope).sin() / self.inertia;
    }
    fn rhs_jacobian(&self, _mode: usize, x: &[f64], j: &mut [f64]) {
        j[0] = 0.0;
        j[1] = 1.0;
        j[2] = (x[0] - self.slope).cos() / self.inertia;
        j[3] = 0.0;
    }
    fn guards(&self, _mode: usize) -> &[Guard] {
        &GUARDS
    }
    fn guard(&self, _mode: usize, id: usize, x: &[f64]) -> f64 {
        match id {
            SPOKE_STRIKE => x[0] + self.half_angle,
            _ => x[1],
        }
    }
    fn guard_gradient(&self, _mode: usize, id: usize, _x: &[f64], g: &mut [f64]) {
        match id {
            SPOKE_STRIKE => {
                g[0] = 1.0;
                g[1] = 0.0;
            }
            _ => {
                g[0] = 0.0;
                g[1] = 1.0;
            }
        }
    }
    fn transition(&self, _mode: usize, id: usize) -> Transition {
        match id {
            SPOKE_STRIKE => Transition::EndStride,
            _ => Transition::Fall(Name::Static("stopped and rolled back")),
        }
    }
    fn reset(&self, _mode: usize, _id: usize, x: &[f64], out: &mut [f64]) {
        out[0] = -x[0];
        out[1] = self.restitution * x[1];
    }
    fn reset_jacobian(&self, _mode: usize, _id: usize, _x: &[f64], j: &mut [f64]) {
        j[0] = -1.0;
        j[1] = 0.0;
        j[2] = 0.0;
        j[3] = self.restitution;
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        x[0] = self.half_angle;
        x[1] = z[0];
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        z[0] = x[1];
    }
    fn lift_jacobian(&self, _z: &[f64], j: &mut [f64]) {
        j[0] = 0.0;
        j[1] = 1.0;
    }
    fn project_jacobian(&self, _x: &[f64], j: &mut [f64]) {
        j[0] = 0.0;
        j[1] = 1.0;
    }
    fn energy(&self, _mode: usize, x: &[f64]) -> f64 {
        0.5 * self.inertia * x[1] * x[1] + (x[0] - self.slope).cos()
    }
    fn kinetic_energy(&self, _mode: usize, x: &[f64]) -> f64 {
        0.5 * self.inertia * x[1] * x[1]
    }
    fn default_t_max(&self) -> f64 {
        50.0
    }
}

/// The 3-D rimless wheel (Coleman, Chatterjee and Ruina 1997) as a
/// description: one rigid body, `spokes` spokes of unit length in its x-z
/// plane, mass 1 at the hub with moments of inertia `gyration^2` about the
/// axle (the body's y axis) and half that about the two axes in its plane (a
/// flat wheel); its root frame on the stance spoke's tip, z up the spoke. The
/// stance tip is a point pivot (a ball joint with the slope: heading, bank and
/// pitch free); the step ends when the next spoke's tip (ahead, at
/// 2 pi / spokes) reaches the slope, a plastic no-slip impact after which
/// that spoke is the stance spoke: the swap keeps heading and bank and
/// shifts the pitch by the angle between spokes. On the section the last
/// spoke's tip touches the slope, which fixes the pitch; the section state
/// is (heading, bank, their rates, the pitch rate). Rolling straight
/// downhill (heading, bank and their rates 0) it is the planar
/// [`RimlessWheel`] with half-angle pi / spokes.
pub fn rimless_wheel3d(
    spokes: usize,
    slope_angle: f64,
    gyration: f64,
) -> Result<crate::description::Description, CoreError> {
    use crate::description::{
        Ahead, BodySpec, ContactKind, ContactSpec, Description, GuardKind, GuardOutcome, GuardSpec,
        ImpactSpec, ModeSpec, PointSpec, SectionSpec, SwapEntry,
    };
    if !(5..=1000).contains(&spokes) {
        return Err(CoreError::invalid(
            "spokes",
            format!("must be 5 to 1000 (a half-angle below pi/4), got {spokes}"),
        ));
    }
    let slope = slope(slope_angle)?;
    let gyration = non_negative("gyration", gyration)?;
    if !(gyration > 0.0 && gyration <= 1e3) {
        return Err(CoreError::invalid(
            "gyration",
            format!(
                "must be in (0, 1e3] spoke lengths (at 0 nothing resists a spin about the \
                 stance spoke), got {gyration}"
            ),
        ));
    }
    let beta = 2.0 * std::f64::consts::PI / spokes as f64;
    let (sb, cb) = beta.sin_cos();
    let i_axle = gyration * gyration;
    let s = |v: &str| v.to_string();
    let pivot = |name: &str, centre: &str| ContactSpec {
        kind: ContactKind::PointPivot,
        ..ContactSpec::new(name, "wheel", centre, 0.0)
    };
    // the hub, then every spoke's tip (k = 0 the stance spoke, 1 the next
    // ahead, n - 1 the last): spoke k at k beta ahead of the stance spoke
    let mut points = vec![
        PointSpec::new("stance_tip", "wheel", [0.0, 0.0, 0.0]),
        PointSpec::new("hub", "wheel", [0.0, 0.0, 1.0]),
    ];
    for k in 1..spokes {
        let name = match k {
            1 => "next_tip".to_string(),
            _ if k == spokes - 1 => "last_tip".to_string(),
            _ => format!("spoke_{k}_tip"),
        };
        let (s, c) = if k == 1 {
            (sb, cb)
        } else if k == spokes - 1 {
            (-sb, cb)
        } else {
            (k as f64 * beta).sin_cos()
        };
        points.push(PointSpec::new(&name, "wheel", [s, 0.0, 1.0 - c]));
    }
    let guard = |name: &str, kind: GuardKind, direction, accept: Vec<Ahead>, outcome| GuardSpec {
        name: s(name),
        kind,
        direction,
        accept,
        outcome,
    };
    Ok(Description {
        name: s("rimless_wheel_3d"),
        space: 3,
        slope,
        gravity: 1.0,
        leg_length: 1.0,
        bodies: vec![BodySpec {
            name: s("wheel"),
            parent: None,
            joint: None,
            mass: 1.0,
            gyration: 0.0,
            inertia: Some([
                [0.5 * i_axle, 0.0, 0.0],
                [0.0, i_axle, 0.0],
                [0.0, 0.0, 0.5 * i_axle],
            ]),
            com: [0.0, 0.0, 1.0],
            point_masses: vec![],
        }],
        points,
        contacts: vec![
            pivot("stance_spoke", "stance_tip"),
            pivot("next_spoke", "next_tip"),
            pivot("last_spoke", "last_tip"),
        ],
        stance: s("stance_spoke"),
        modes: vec![ModeSpec {
            name: s("rolling"),
            held: vec![],
            guards: vec![
                guard(
                    "heelstrike",
                    GuardKind::ContactHeight {
                        contact: s("next_spoke"),
                    },
                    Direction::Falling,
                    vec![Ahead::new("next_tip", "stance_tip")],
                    GuardOutcome::Impact {
                        impact: s("spoke_strike"),
                    },
                ),
                guard(
                    "stopped",
                    GuardKind::ContactHeight {
                        contact: s("last_spoke"),
                    },
                    Direction::Falling,
                    vec![],
                    GuardOutcome::Fall {
                        reason: s("stopped and rolled back"),
                    },
                ),
                guard(
                    "fell over",
                    GuardKind::PointHeight { point: s("hub") },
                    Direction::Falling,
                    vec![],
                    GuardOutcome::Fall {
                        reason: s("fell over (the hub reached the slope)"),
                    },
                ),
                guard(
                    "turned",
                    GuardKind::Turned,
                    Direction::Falling,
                    vec![],
                    GuardOutcome::Fall {
                        reason: s("turned across the slope"),
                    },
                ),
            ],
        }],
        initial_mode: s("rolling"),
        impacts: vec![ImpactSpec {
            name: s("spoke_strike"),
            contact: s("next_spoke"),
            swap_legs: true,
            held: vec![],
            release: None,
        }],
        swap: vec![SwapEntry {
            from: s("wheel"),
            sign: 1.0,
            shift: beta,
        }],
        mirror: None,
        section: SectionSpec {
            contact: s("last_spoke"),
            removes: s("wheel"),
            free_rates: vec![],
        },
    })
}
