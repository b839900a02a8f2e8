//! McGeer's three-dimensional straight-legged walker with disk feet (Garcia
//! thesis chapter 5), on the multibody core.
//!
//! Two identical rigid straight legs hang from a rigid hip axle; their hips
//! are `h` apart. A point mass sits at the hip centre. Each foot is a disk of
//! radius R in its leg's sagittal plane, centred on the leg axis. The stance
//! disk rolls on the slope without slipping (nonholonomic). Optional: a
//! torsional hip spring and damper between the legs' pitches, and a steering
//! damper on the heading.
//!
//! Frames (ground): x downhill, y to the walker's left, z the slope normal.
//! The stance leg is the right leg; its orientation is
//! Rz(psi) Rx(phi) R(-y, theta_st): heading psi about z, bank phi about the
//! turned x, pitch theta about -y so that theta > 0 puts the foot ahead of the
//! hip (the planar convention). The swing leg shares heading and bank and
//! pitches on the axle: Rz(psi) Rx(phi) R(-y, theta_sw).
//!
//! Section state (8): (psi, phi, theta_st, theta_sw, psi', phi', theta_st',
//! theta_sw'). Internal state (10): the same, then the stance disk centre's
//! position (x, y) along the slope, integrated from its rolling velocity for
//! energies and drawing (the dynamics do not depend on it).
//!
//! A step ends at heelstrike. The heelstrike is a plastic, no-slip impact of
//! the swing disk: the old stance foot leaves and the legs swap. The new state
//! is then mirrored left-right, so that the stance leg is again the right
//! leg: psi, phi and their rates change sign. One step plus the mirror is the
//! stride map, and a symmetric gait is its fixed point.

#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use crate::dual::{Dual, Real, factor_spd, solve_spd, solve3, substitute_spd, tangent};
use crate::error::{CoreError, finite, non_negative, positive, slope as check_slope};
use crate::hybrid::{Direction, Guard, HybridModel, Transition};
use crate::multibody::banked_form::BankedForm;
use crate::multibody::dynamics::{Pose, equations_of_motion_n, spring_energy};
use crate::multibody::impact::{contact_rows, extended_mass, free_tree, quadratic, solve_impact};
use crate::multibody::tree::{BaseKind, Body, CoordinateMap, Joint, Tree};
use crate::multibody::{C3, Space};

/// The one mode of a step.
pub const SWING: usize = 0;

/// Guard ids.
pub const HEELSTRIKE: usize = 0;
pub const FALL: usize = 1;
pub const TURNED: usize = 2;

static GUARDS: [Guard; 3] = [
    Guard {
        id: HEELSTRIKE,
        direction: Direction::Falling,
        kind: "heelstrike",
    },
    Guard {
        id: FALL,
        direction: Direction::Falling,
        kind: "fall",
    },
    Guard {
        id: TURNED,
        direction: Direction::Falling,
        kind: "turned",
    },
];

/// One leg: mass, length, centre of mass and inertia about it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg3D {
    pub mass: f64,
    pub length: f64,
    /// Distance of the centre of mass down the leg from its hip end.
    pub com: f64,
    /// Offset of the centre of mass ahead of the leg axis.
    pub com_forward: f64,
    /// Offset of the centre of mass away from the walker's midline.
    pub com_outward: f64,
    /// Inertia about the centre of mass in the RIGHT leg's frame (x forward,
    /// y along the axle to the left, z up the leg). The left leg has its mirror
    /// image diag(1, -1, 1) I diag(1, -1, 1).
    pub inertia: [C3; 3],
}

/// Parameters of the 3-D walker.
#[derive(Clone, Debug, PartialEq)]
pub struct Walker3DParams {
    pub slope: f64,
    pub gravity: f64,
    pub leg: Leg3D,
    pub hip_mass: f64,
    pub hip_spacing: f64,
    pub foot_radius: f64,
    pub hip_stiffness: f64,
    pub hip_damping: f64,
    pub steering_damping: f64,
}

impl Walker3DParams {
    /// McGeer's 3-D walker as `Walker3D.mcgeer()` builds it: the thesis's
    /// fig. 5.10 leg (its inertia from the figure's d and alpha parameters,
    /// as the Python preset computes it), hip spacing 0.15, feet of radius
    /// 0.3, slope 0.032, nondimensional (leg length = g = 1). For Rust users,
    /// the benchmarks and the instruction-count example.
    pub fn mcgeer() -> Self {
        let inertia = [
            [
                0.1068592215389816,
                -0.0008415325749335197,
                0.005270165370754768,
            ],
            [
                -0.0008415325749335197,
                0.10450404546615612,
                0.016027988527007965,
            ],
            [
                0.005270165370754768,
                0.016027988527007965,
                0.0062663867261956024,
            ],
        ];
        Walker3DParams {
            slope: 0.032,
            gravity: 1.0,
            leg: Leg3D {
                mass: 1.0,
                length: 1.0,
                com: 0.38,
                com_forward: -0.004,
                com_outward: 0.015,
                inertia,
            },
            hip_mass: 0.0,
            hip_spacing: 0.15,
            foot_radius: 0.3,
            hip_stiffness: 0.0,
            hip_damping: 0.0,
            steering_damping: 0.0,
        }
    }
}

/// The gait of [`Walker3DParams::mcgeer`] (section state: heading, bank,
/// stance and swing pitch, their rates), `Walker3D.mcgeer()`'s reference gait.
pub const MCGEER_GAIT: [f64; 8] = [
    -0.413891662621,
    0.022890464647,
    0.287940212706,
    -0.270127802557,
    0.032367166639,
    0.060149256811,
    -0.359624542101,
    -0.252062341412,
];

/// What a heelstrike did.
#[derive(Clone, Copy, Debug, Default)]
pub struct ImpactReport3D {
    /// Impulse on the new stance foot (ground frame).
    pub impulse: [f64; 3],
    /// Normal velocity of the old stance foot's contact point just after (> 0: it leaves).
    pub takeoff_speed: f64,
    pub kinetic_before: f64,
    pub kinetic_after: f64,
}

#[derive(Clone, Debug)]
pub struct Walker3D {
    pub p: Walker3DParams,
    tree: Tree,
    free: Tree,
    map: CoordinateMap,
    /// The tree compiled for its banked frame: the vector field's fast path.
    form: BankedForm,
    gravity: C3,
    /// Indices of the named points the guards use.
    hip: usize,
    swing_foot: usize,
}

fn mirror(i: &[C3; 3]) -> [C3; 3] {
    let s = [1.0, -1.0, 1.0];
    std::array::from_fn(|r| std::array::from_fn(|c| i[r][c] * s[r] * s[c]))
}

impl Walker3D {
    pub fn new(p: Walker3DParams) -> Result<Self, CoreError> {
        check_slope(p.slope)?;
        positive("gravity", p.gravity)?;
        let leg = p.leg;
        non_negative("leg.mass", leg.mass)?;
        positive("leg.length", leg.length)?;
        finite("leg.com", leg.com)?;
        finite("leg.com_forward", leg.com_forward)?;
        finite("leg.com_outward", leg.com_outward)?;
        for (r, row) in leg.inertia.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                finite("leg.inertia", *v)?;
                if (v - leg.inertia[c][r]).abs() > 1e-12 * (1.0 + v.abs()) {
                    return Err(CoreError::invalid("leg.inertia", "must be symmetric"));
                }
            }
            if row[r] < 0.0 {
                return Err(CoreError::invalid(
                    "leg.inertia",
                    "moments of inertia must not be negative",
                ));
            }
        }
        non_negative("hip_mass", p.hip_mass)?;
        // negative spacing is the mirror image (legs crossed): allowed, so
        // continuation can pass through the planar walker at 0
        finite("hip_spacing", p.hip_spacing)?;
        non_negative("foot_radius", p.foot_radius)?;
        non_negative("hip_stiffness", p.hip_stiffness)?;
        non_negative("hip_damping", p.hip_damping)?;
        non_negative("steering_damping", p.steering_damping)?;
        if p.foot_radius >= leg.length {
            return Err(CoreError::invalid(
                "foot_radius",
                format!(
                    "{} must be shorter than the leg ({})",
                    p.foot_radius, leg.length
                ),
            ));
        }
        if !(2.0 * leg.mass + p.hip_mass > 0.0) {
            return Err(CoreError::invalid("mass", "the walker has no mass"));
        }
        let swing_inertia =
            leg.inertia[1][1] + leg.mass * (leg.com.powi(2) + leg.com_forward.powi(2));
        if !(swing_inertia > 0.0) {
            return Err(CoreError::invalid(
                "leg",
                "the swing leg has no inertia about the hip axle (not positive)",
            ));
        }
        let (tree, map) = describe(&p);
        let (gs, gc) = p.slope.sin_cos();
        let find = |name: &str| tree.points.iter().position(|p| p.name == name).expect(name);
        let form =
            BankedForm::compile(&tree, &map).expect("the walker's tree is a leg pair on a disk");
        Ok(Walker3D {
            form,
            hip: find("hip centre"),
            swing_foot: find("swing foot centre"),
            free: free_tree::<Space, f64>(&tree),
            tree,
            map,
            gravity: [p.gravity * gs, 0.0, -p.gravity * gc],
            p,
        })
    }

    /// The multibody description the walker runs on.
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    pub fn total_mass(&self) -> f64 {
        2.0 * self.p.leg.mass + self.p.hip_mass
    }

    /// Distance from the hip end to the foot centre.
    fn reach(&self) -> f64 {
        self.p.leg.length - self.p.foot_radius
    }

    fn pose<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> Pose<'_, Space, T> {
        let s = self.map.apply(&x[..4], true);
        let r = self.p.foot_radius;
        Pose::<Space, T>::new(&self.tree, &s, [x[8], x[9], x[1].cos() * r])
    }

    fn rhs_generic<T: Real + Send + Sync + 'static>(&self, x: &[T], dx: &mut [T]) {
        let zero = T::cst(0.0);
        let mut m = [zero; 16];
        let mut b = [zero; 4];
        let v = self
            .form
            .equations(&x[..4], &x[4..8], &self.gravity, &mut m, &mut b);
        for bi in b.iter_mut() {
            *bi = -*bi;
        }
        if !solve_spd::<T, 4>(&mut m, &mut b) {
            b = [T::cst(f64::NAN); 4];
        }
        dx[..4].copy_from_slice(&x[4..8]);
        dx[4..8].copy_from_slice(&b);
        dx[8] = v[0];
        dx[9] = v[1];
    }

    /// The accelerations and the disk centre's velocity at internal state `x`
    /// from the recursive passes (Newton-Euler and composite rigid bodies in
    /// the ground frame) and from the banked form: (recursive, banked).
    pub fn accelerations_both(&self, x: &[f64]) -> ([f64; 6], [f64; 6]) {
        let s = self.map.apply(&x[..4], true);
        let r = self.p.foot_radius;
        let pose = Pose::<Space, f64>::new_n::<2>(&self.tree, &s, [x[8], x[9], x[1].cos() * r]);
        let mut m = [0.0; 16];
        let mut h = [0.0; 4];
        equations_of_motion_n::<2, Space, f64>(
            &pose,
            &self.map,
            &x[4..8],
            self.gravity,
            &mut m,
            &mut h,
        );
        let mut b = [-h[0], -h[1], -h[2], -h[3]];
        let ok = solve_spd::<f64, 4>(&mut m, &mut b);
        let sd = self.map.apply(&x[4..8], false);
        let mut v = [0.0; 3];
        for k in 0..3 {
            for (i, vi) in v.iter_mut().enumerate() {
                *vi += pose.base_v[k][i] * sd[k];
            }
        }
        let rec = if ok {
            [b[0], b[1], b[2], b[3], v[0], v[1]]
        } else {
            [f64::NAN; 6]
        };
        let mut dx = [0.0; 10];
        self.rhs_generic(x, &mut dx);
        (rec, [dx[4], dx[5], dx[6], dx[7], dx[8], dx[9]])
    }

    /// World positions: (hip centre, stance disk centre, swing disk centre,
    /// stance contact point, swing foot's lowest point).
    pub fn points<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> [[T; 3]; 5] {
        let pose = self.pose(x);
        let named = |n: &str| {
            let (b, l) = self.tree.point(n);
            pose.point(b, &l)
        };
        let r = T::cst(self.p.foot_radius);
        // the banked normal z'' = (sin psi sin phi, -cos psi sin phi, cos phi)
        let (sp, cp) = x[0].sin_cos();
        let (sf, cf) = x[1].sin_cos();
        let up = [sp * sf * r, -(cp * sf) * r, cf * r];
        let c1 = pose.origin[0];
        let c2 = named("swing foot centre");
        let sub = |a: [T; 3], b: [T; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
        [named("hip centre"), c1, c2, sub(c1, up), sub(c2, up)]
    }

    /// The height of a named point over the slope at internal state `x`.
    fn height_of<T: Real + Send + Sync + 'static>(&self, x: &[T], point: usize) -> T {
        let p = &self.tree.points[point];
        self.form.height(&x[..4], p.body, &p.local)
    }

    fn guard_generic<T: Real + Send + Sync + 'static>(&self, id: usize, x: &[T]) -> T {
        match id {
            HEELSTRIKE => {
                // the swing disk's lowest point over the slope: the disks share
                // their bank, so it is the centres' height difference
                self.height_of(x, self.swing_foot) - x[1].cos() * self.p.foot_radius
            }
            FALL => self.height_of(x, self.hip),
            _ => x[0].cos(), // TURNED: heading past a right angle
        }
    }

    /// Heelstrike from internal state `x` into `out` (mirrored); the report.
    fn heelstrike_generic<T: Real + Send + Sync + 'static>(
        &self,
        x: &[T],
        out: &mut [T],
    ) -> ImpactReport3D {
        let pose = self.pose(x);
        let ext = pose.extended(&self.free);
        let ne = self.free.nvars();
        let zero = T::cst(0.0);
        let mut me = [zero; 49];
        extended_mass(&ext, &mut me);
        let sd = self.map.apply(&x[4..8], false);
        let mut u = [zero; 7];
        pose.extended_velocity(&sd, &mut u);
        let pts = self.points(x);
        let mut g = [zero; 21];
        contact_rows(&ext, 1, pts[4], &mut g);
        let mut up = [zero; 7];
        let mut lam = [zero; 3];
        if !solve_impact(&me, &g, 3, &u, &mut up, &mut lam) {
            for o in out.iter_mut() {
                *o = T::cst(f64::NAN);
            }
            return ImpactReport3D::default();
        }
        let after = ext.motion(&up[..ne]);
        // the new stance leg's rates: w = psi' z + phi' x' + theta' (-a)
        let bw = &pose.base_w;
        let a = [
            bw[0][0], bw[1][0], bw[2][0], bw[0][1], bw[1][1], bw[2][1], bw[0][2], bw[1][2],
            bw[2][2],
        ];
        let mut rates = after.w[1];
        if !solve3(&a, &mut rates) {
            rates = [T::cst(f64::NAN); 3];
        }
        let takeoff = ext.point_velocity(&after, 0, pts[3])[2];
        // swap the legs and mirror left-right
        out[0] = -x[0];
        out[1] = -x[1];
        out[2] = x[3];
        out[3] = x[2];
        out[4] = -rates[0];
        out[5] = -rates[1];
        out[6] = rates[2];
        out[7] = rates[2] - up[6];
        out[8] = pts[2][0];
        out[9] = -pts[2][1];
        ImpactReport3D {
            impulse: [lam[0].value(), lam[1].value(), lam[2].value()],
            takeoff_speed: takeoff.value(),
            kinetic_before: quadratic(&me, &u).value(),
            kinetic_after: quadratic(&me, &up).value(),
        }
    }

    /// Details of the heelstrike from pre-impact internal state `x`.
    pub fn heelstrike_report(&self, x: &[f64]) -> ImpactReport3D {
        let mut out = [0.0; 10];
        self.heelstrike_generic(x, &mut out)
    }

    /// Angular momentum (ground frame) of the whole walker about world point
    /// `about`, and of the swing leg about the hip axis through its hip (a
    /// scalar along -a): (whole, swing leg about the axle).
    pub fn angular_momenta(&self, x: &[f64], about: C3) -> ([f64; 3], f64) {
        let pose = self.pose(x);
        let sd = self.map.apply(&x[4..8], false);
        let whole = pose.angular_momentum(&sd[..4], about, &[0, 1]);
        let hip = pose.origin[1];
        let sw = pose.angular_momentum(&sd[..4], hip, &[1]);
        let axis = pose.axis[1];
        (whole, sw[0] * axis[0] + sw[1] * axis[1] + sw[2] * axis[2])
    }

    /// The vector field and its derivative along the 8 columns of `psi`
    /// (10 x 8) from one dual-number pass through the whole field, solve
    /// included: the reference for [`HybridModel::rhs_tangent`], which
    /// computes the same derivatives as `tangent_held`.
    pub fn rhs_tangent_duals(&self, x: &[f64], psi: &[f64], dx: &mut [f64], dpsi: &mut [f64]) {
        tangent::<8>(x, psi, dx, dpsi, |xd, o| self.rhs_generic(xd, o));
    }

    /// [`Self::tangent_held`], compiled for AVX where the processor has it:
    /// a Dual<8> operation is then two 4-wide instructions instead of four
    /// 2-wide ones, and the pass's code (straight-line, tens of kilobytes)
    /// half the size. The same operations (no fused multiply-add), so the
    /// same result.
    #[inline(always)]
    fn tangent_held_dispatch(&self, x: &[f64], psi: &[f64], dx: &mut [f64], dpsi: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the processor has AVX (checked just above)
                unsafe { self.tangent_held_avx(x, psi, dx, dpsi) };
                return;
            }
        }
        self.tangent_held(x, psi, dx, dpsi);
    }

    /// The held-accelerations tangent as compiled for any processor (no AVX
    /// dispatch), for tests: it must equal `rhs_tangent` bit for bit.
    #[doc(hidden)]
    pub fn rhs_tangent_portable(&self, x: &[f64], psi: &[f64], dx: &mut [f64], dpsi: &mut [f64]) {
        self.tangent_held(x, psi, dx, dpsi);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn tangent_held_avx(&self, x: &[f64], psi: &[f64], dx: &mut [f64], dpsi: &mut [f64]) {
        self.tangent_held(x, psi, dx, dpsi);
    }

    /// The vector field and its derivative along the 8 columns of `psi`
    /// (10 x 8) with the accelerations held: a = q'' from the plain M and h
    /// (M factored once), then one dual pass of the residual M a + h with a
    /// fixed, seeded by `psi`: d a = -M^-1 d(M a + h), the 8 lanes solved
    /// with the plain factorisation. The positions' rates are the speeds,
    /// whose derivatives are psi's speed rows.
    #[inline(always)]
    fn tangent_held(&self, x: &[f64], psi: &[f64], dx: &mut [f64], dpsi: &mut [f64]) {
        let mut m = [0.0; 16];
        let mut h = [0.0; 4];
        let trig = self.form.trig(&x[..4]);
        let v = self.form.equations_with(
            &x[..4],
            &x[4..8],
            &self.gravity,
            Some(&trig),
            &mut m,
            &mut h,
        );
        let mut a = [[-h[0]], [-h[1]], [-h[2]], [-h[3]]];
        let ok = factor_spd::<4>(&mut m);
        if ok {
            substitute_spd::<4, 1>(&m, &mut a);
        }
        let acc = [a[0][0], a[1][0], a[2][0], a[3][0]];
        let mut xd = [Dual::<8>::constant(0.0); 8];
        for i in 0..8 {
            xd[i].v = x[i];
            xd[i].d.copy_from_slice(&psi[i * 8..(i + 1) * 8]);
        }
        let (r, vd) = self
            .form
            .residual(&xd[..4], &xd[4..8], &acc, &self.gravity, &trig);
        let mut da = [[0.0; 8]; 4];
        for i in 0..4 {
            for (o, d) in da[i].iter_mut().zip(r[i].d) {
                *o = -d;
            }
        }
        if ok {
            substitute_spd::<4, 8>(&m, &mut da);
        } else {
            da = [[f64::NAN; 8]; 4];
        }
        dx[..4].copy_from_slice(&x[4..8]);
        dpsi[..32].copy_from_slice(&psi[32..64]);
        for i in 0..4 {
            dx[4 + i] = if ok { acc[i] } else { f64::NAN };
            dpsi[(4 + i) * 8..(5 + i) * 8].copy_from_slice(&da[i]);
        }
        dx[8] = v[0];
        dx[9] = v[1];
        dpsi[64..72].copy_from_slice(&vd[0].d);
        dpsi[72..80].copy_from_slice(&vd[1].d);
    }

    fn jacobian_of<const N: usize>(
        &self,
        x: &[f64],
        nin: usize,
        jac: &mut [f64],
        f: impl Fn(&[Dual<N>], &mut [Dual<N>]),
    ) {
        let n = x.len();
        let mut xd = [Dual::<N>::constant(0.0); 10];
        for (i, d) in xd.iter_mut().enumerate().take(n) {
            *d = if i < nin {
                Dual::variable(x[i], i)
            } else {
                Dual::constant(x[i])
            };
        }
        let mut out = [Dual::<N>::constant(0.0); 10];
        f(&xd[..n], &mut out[..n]);
        jac.fill(0.0);
        for i in 0..n {
            jac[i * n..i * n + nin].copy_from_slice(&out[i].d[..nin]);
        }
    }
}

/// Fill the multibody description: the stance (right) leg as the root on a
/// rolling disk, origin at its disk centre; the hip mass lumped into it at the
/// hip centre; the swing (left) leg on the axle, h to the left.
fn describe(p: &Walker3DParams) -> (Tree, CoordinateMap) {
    let leg = p.leg;
    let reach = leg.length - p.foot_radius;
    let h = p.hip_spacing;
    let mut stance = Body {
        name: "stance leg",
        mass: leg.mass,
        com: [leg.com_forward, -leg.com_outward, reach - leg.com],
        inertia: leg.inertia,
        parent: 0,
        joint: None,
    };
    stance.add_point_mass(p.hip_mass, [0.0, 0.5 * h, reach]);
    let mut tree = Tree::new(
        BaseKind::RollingDisk {
            radius: p.foot_radius,
            steering_damping: p.steering_damping,
        },
        stance,
    );
    let swing = Body {
        name: "swing leg",
        mass: leg.mass,
        com: [leg.com_forward, leg.com_outward, -leg.com],
        inertia: mirror(&leg.inertia),
        parent: 0,
        joint: None,
    };
    let b = tree.add(
        0,
        Joint::revolute([0.0, h, reach], [0.0, -1.0, 0.0])
            .with_spring(p.hip_stiffness, p.hip_damping),
        swing,
    );
    tree.name_point("stance hip", 0, [0.0, 0.0, reach]);
    tree.name_point("hip centre", 0, [0.0, 0.5 * h, reach]);
    tree.name_point("swing hip", b, [0.0; 3]);
    tree.name_point("swing foot centre", b, [0.0, 0.0, -reach]);
    let mut map = CoordinateMap::new(4, 4);
    map.set(0, &[(0, 1.0)], 0.0)
        .set(1, &[(1, 1.0)], 0.0)
        .set(2, &[(2, 1.0)], 0.0)
        .set(3, &[(3, 1.0), (2, -1.0)], 0.0);
    (tree, map)
}

impl HybridModel for Walker3D {
    fn dim(&self) -> usize {
        10
    }
    fn state_dim(&self) -> usize {
        8
    }
    fn section_dim(&self) -> usize {
        7
    }
    fn enter(&self, x: &[f64], out: &mut [f64]) {
        out[..8].copy_from_slice(&x[..8]);
        out[8] = 0.0;
        out[9] = 0.0;
    }
    fn enter_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        for i in 0..8 {
            jac[i * 8 + i] = 1.0;
        }
    }
    fn leave(&self, x: &[f64], out: &mut [f64]) {
        out[..8].copy_from_slice(&x[..8]);
    }
    fn leave_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        for i in 0..8 {
            jac[i * 10 + i] = 1.0;
        }
    }
    fn rhs(&self, _mode: usize, x: &[f64], dx: &mut [f64]) {
        self.rhs_generic(x, dx);
    }
    fn rhs_jacobian(&self, _mode: usize, x: &[f64], jac: &mut [f64]) {
        // nothing depends on the centre's position: the tangent along the
        // first 8 unit vectors, the last two columns zero
        let mut eye = [0.0; 80];
        for i in 0..8 {
            eye[i * 8 + i] = 1.0;
        }
        let mut dx = [0.0; 10];
        let mut d = [0.0; 80];
        self.tangent_held_dispatch(x, &eye, &mut dx, &mut d);
        for i in 0..10 {
            jac[i * 10..i * 10 + 8].copy_from_slice(&d[i * 8..(i + 1) * 8]);
            jac[i * 10 + 8] = 0.0;
            jac[i * 10 + 9] = 0.0;
        }
    }
    fn rhs_tangent(
        &self,
        mode: usize,
        x: &[f64],
        psi: &[f64],
        m: usize,
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        // one pass on duals seeded with the sensitivities' rows (8 columns:
        // the section state)
        if m != 8 {
            crate::hybrid::tangent_from_jacobian(self, mode, x, psi, m, dx, dpsi);
            return;
        }
        self.tangent_held_dispatch(x, psi, dx, dpsi);
    }
    fn guards(&self, _mode: usize) -> &'static [Guard] {
        &GUARDS
    }
    fn guard(&self, _mode: usize, id: usize, x: &[f64]) -> f64 {
        self.guard_generic(id, x)
    }
    fn guard_gradient(&self, _mode: usize, id: usize, x: &[f64], grad: &mut [f64]) {
        let mut xd = [Dual::<8>::constant(0.0); 10];
        for i in 0..10 {
            xd[i] = if i < 8 {
                Dual::variable(x[i], i)
            } else {
                Dual::constant(x[i])
            };
        }
        let g = self.guard_generic(id, &xd);
        grad.fill(0.0);
        grad[..8].copy_from_slice(&g.d);
    }
    fn guard_accepts(&self, _mode: usize, id: usize, x: &[f64]) -> bool {
        match id {
            // past mid-stance with the swing foot ahead; crossings near
            // mid-stance are scuffing
            HEELSTRIKE => x[2] < 0.0 && x[3] > 0.0,
            _ => true,
        }
    }
    fn transition(&self, _mode: usize, id: usize) -> Transition {
        match id {
            HEELSTRIKE => Transition::EndStride,
            FALL => Transition::Fall("hip reached the ground"),
            _ => Transition::Fall("turned back uphill (heading past a right angle)"),
        }
    }
    fn reset(&self, _mode: usize, id: usize, x: &[f64], out: &mut [f64]) {
        match id {
            HEELSTRIKE => {
                self.heelstrike_generic(x, out);
            }
            _ => out.copy_from_slice(x),
        }
    }
    fn reset_jacobian(&self, _mode: usize, id: usize, x: &[f64], jac: &mut [f64]) {
        match id {
            HEELSTRIKE => {
                // the disk centre's position (x[8], x[9]) only translates the
                // walker: the impact does not see it, and the new centre's
                // position moves with it, mirrored (out[8] = x[8] + ...,
                // out[9] = -x[9] - ...). Dual numbers on the other 8 inputs.
                self.jacobian_of::<8>(x, 8, jac, |xd, o| {
                    self.heelstrike_generic(xd, o);
                });
                jac[8 * 10 + 8] = 1.0;
                jac[9 * 10 + 9] = -1.0;
            }
            _ => {
                jac.fill(0.0);
                for i in 0..10 {
                    jac[i * 10 + i] = 1.0;
                }
            }
        }
    }
    /// Independent section coordinates: the state without the swing pitch,
    /// which both feet on the ground fix:
    /// (l - R) cos(phi) (cos theta_st - cos theta_sw) + h sin(phi) = 0.
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        let c = z[2].cos() + self.p.hip_spacing / self.reach() * z[1].tan();
        x[0] = z[0];
        x[1] = z[1];
        x[2] = z[2];
        x[3] = if c.abs() <= 1.0 { -c.acos() } else { f64::NAN };
        x[4..8].copy_from_slice(&z[3..7]);
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        z[..3].copy_from_slice(&x[..3]);
        z[3..7].copy_from_slice(&x[4..8]);
    }
    fn lift_jacobian(&self, z: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        let k = self.p.hip_spacing / self.reach();
        let c = z[2].cos() + k * z[1].tan();
        // theta_sw = -acos(c): d/dc = 1 / sqrt(1 - c^2)
        let dc = 1.0 / (1.0 - c * c).sqrt();
        for i in 0..3 {
            jac[i * 7 + i] = 1.0;
        }
        jac[3 * 7 + 1] = dc * k / z[1].cos().powi(2);
        jac[3 * 7 + 2] = -dc * z[2].sin();
        for i in 0..4 {
            jac[(4 + i) * 7 + 3 + i] = 1.0;
        }
    }
    fn project_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        for i in 0..3 {
            jac[i * 8 + i] = 1.0;
        }
        for i in 0..4 {
            jac[(3 + i) * 8 + 4 + i] = 1.0;
        }
    }
    fn energy(&self, _mode: usize, x: &[f64]) -> f64 {
        let pose = self.pose(x);
        let sd = self.map.apply(&x[4..8], false);
        pose.kinetic_energy(&sd[..4]) + pose.potential_energy(self.gravity) + spring_energy(&pose)
    }
    fn kinetic_energy(&self, _mode: usize, x: &[f64]) -> f64 {
        let pose = self.pose(x);
        let sd = self.map.apply(&x[4..8], false);
        pose.kinetic_energy(&sd[..4])
    }
    fn default_t_max(&self) -> f64 {
        12.0 * (self.p.leg.length / self.p.gravity).sqrt() * std::f64::consts::PI
    }
}
