//! The planar walkers of [`PlanarParams`] (straight legs or kneed, round
//! feet, foot offset, hip mass, hip spring and damper, knee stop, both
//! heelstrike rules) as `Walker2D` presents them: a [`DescribedWalker`]
//! running the description [`described::planar`] writes, seen through
//! Walker2D's coordinates.
//!
//! The description keeps every body's angle; Walker2D's state leaves out
//! what the walker's locks fix. Internal state: kneed `(q_st, q_th, q_sh,
//! rates)`, the stance thigh, swing thigh and swing shank (the stance knee
//! is held at its stop all step, so the stance shank is at q_st +
//! knee_stop and turns with it); straight `(q_st, q_sw, rates)`. Section
//! state `(q_st, q_sw, rate_st, rate_sw)`, the swing shank at its stop
//! turning with its thigh, and with the thesis's heelstrike rule
//! (`release_swing_knee`) a fifth entry, the swing shank's rate. Modes:
//! [`LOCKED_PRE`], [`FREE`], [`LOCKED`] (a walker with one mode, straight
//! legs or knees locked, runs in [`LOCKED`]).
//!
//! Each layout is an affine selection (every entry one entry of the other
//! plus a constant), so every map and Jacobian of [`HybridModel`] is the
//! described walker's, its rows picked and its columns summed: nothing of
//! the physics is written here. `tests/rust_walker2d.rs` checks it against
//! reference strides of the hand-written planar walker it replaced.

use crate::description::Description;
use crate::error::CoreError;
use crate::hybrid::{Guard, HybridModel, Transition};
use crate::models::described::{self, DescribedWalker};
use crate::models::planar::{ImpactReport, PlanarParams};

/// Modes of a step: the swing knee held at its stop (until its holding
/// torque would pull), free, locked again after kneestrike.
pub const LOCKED_PRE: usize = 0;
pub const FREE: usize = 1;
pub const LOCKED: usize = 2;

/// Each entry of a vector as one entry of another plus a constant (fixed
/// arrays: the vector field's copies run on every evaluation).
#[derive(Clone, Debug)]
struct Select {
    from: [usize; N],
    offset: [f64; N],
    len: usize,
}

impl Select {
    fn new(from: &[usize], offset: &[f64]) -> Self {
        let mut s = Select {
            from: [0; N],
            offset: [0.0; N],
            len: from.len(),
        };
        s.from[..from.len()].copy_from_slice(from);
        s.offset[..offset.len()].copy_from_slice(offset);
        s
    }
    fn pick(from: &[usize]) -> Self {
        Select::new(from, &[])
    }
    fn len(&self) -> usize {
        self.len
    }
    fn from(&self) -> &[usize] {
        &self.from[..self.len]
    }
    /// out = the selection of x (with the constants).
    #[inline(always)]
    fn apply(&self, x: &[f64], out: &mut [f64]) {
        for i in 0..self.len {
            out[i] = x[self.from[i]] + self.offset[i];
        }
    }
    /// Rows `self.from` of a (_ x c) matrix: the selection's derivative
    /// applied on the left.
    fn rows(&self, a: &[f64], c: usize, out: &mut [f64]) {
        for (i, &j) in self.from().iter().enumerate() {
            out[i * c..(i + 1) * c].copy_from_slice(&a[j * c..(j + 1) * c]);
        }
    }
    /// a (r x self.len()) times the selection's derivative (self.len() x
    /// n): each column of `a` added into the column it selects from.
    fn columns(&self, a: &[f64], r: usize, n: usize, out: &mut [f64]) {
        let k = self.len();
        out[..r * n].fill(0.0);
        for i in 0..r {
            for (c, &j) in self.from().iter().enumerate() {
                out[i * n + j] += a[i * k + c];
            }
        }
    }
}

/// Scratch for the described walker's states and matrices (at most
/// [`crate::description::MAX_PLANAR_STATE`] entries).
const N: usize = crate::description::MAX_PLANAR_STATE;

/// A planar walker of [`PlanarParams`] in Walker2D's coordinates.
#[derive(Clone, Debug)]
pub struct Walker2D {
    pub p: PlanarParams,
    inner: DescribedWalker,
    kneed: bool,
    beta: f64,
    leg_length: f64,
    /// Our internal state -> the described state, and back.
    embed: Select,
    pick: Select,
    /// Our section state -> the described section state, and back.
    section_embed: Select,
    section_pick: Select,
    /// Our section coordinates -> the described walker's.
    z_embed: Select,
    /// Our mode -> the described walker's, and back.
    modes: [usize; 3],
    /// Whether our internal state is the described walker's (straight legs).
    same: bool,
    back: Vec<usize>,
}

impl Walker2D {
    /// The walker of `p`; an error names the parameter at fault.
    pub fn new(p: PlanarParams) -> Result<Self, CoreError> {
        let (_, beta, leg_length) = p.validate()?;
        let inner = DescribedWalker::new(described::planar(&p)?)?;
        let kneed = p.shank.is_some();
        let released = kneed && p.release_swing_knee && !p.lock_knees;
        let stop = p.knee_stop;
        let (embed, pick, section_embed, section_pick) = if kneed {
            // described: (stance shank, stance thigh, swing thigh, swing shank, rates)
            let sec_from: &[usize] = if released {
                &[0, 0, 1, 1, 2, 2, 3, 4]
            } else {
                &[0, 0, 1, 1, 2, 2, 3, 3]
            };
            let sec_pick: &[usize] = if released {
                &[1, 2, 5, 6, 7]
            } else {
                &[1, 2, 5, 6]
            };
            (
                Select::new(&[0, 0, 1, 2, 3, 3, 4, 5], &[stop]),
                Select::pick(&[1, 2, 3, 5, 6, 7]),
                Select::new(sec_from, &[stop, 0.0, 0.0, stop]),
                Select::pick(sec_pick),
            )
        } else {
            let id = Select::pick(&[0, 1, 2, 3]);
            (id.clone(), id.clone(), id.clone(), id)
        };
        // our section coordinates leave out q_sw (entry 1); the described
        // walker's are the entries of its section state it keeps (a row of
        // its projection's Jacobian each), each one of ours plus a constant
        let (nd, kd) = (inner.state_dim(), inner.section_dim());
        let mut pj = vec![0.0; kd * nd];
        inner.project_jacobian(&vec![0.0; nd], &mut pj);
        let (mut zf, mut zo) = (Vec::new(), Vec::new());
        for row in pj.chunks(nd) {
            let i = row.iter().position(|&v| v == 1.0).unwrap_or(0);
            let j = section_embed.from[i];
            if j == 1 {
                return Err(CoreError::invalid(
                    "section",
                    "the described section keeps the swing leg's angle",
                ));
            }
            zf.push(if j == 0 { 0 } else { j - 1 });
            zo.push(section_embed.offset[i]);
        }
        let z_embed = Select::new(&zf, &zo);
        let (modes, back) = if inner.modes() == 3 {
            ([LOCKED_PRE, FREE, LOCKED], vec![LOCKED_PRE, FREE, LOCKED])
        } else {
            ([0, 0, 0], vec![LOCKED])
        };
        Ok(Walker2D {
            p,
            inner,
            kneed,
            beta,
            leg_length,
            embed,
            pick,
            section_embed,
            section_pick,
            z_embed,
            modes,
            same: !kneed,
            back,
        })
    }

    /// The described walker it runs on.
    pub fn described(&self) -> &DescribedWalker {
        &self.inner
    }

    /// Its description.
    pub fn description(&self) -> &Description {
        self.inner.description()
    }

    pub fn kneed(&self) -> bool {
        self.kneed
    }

    /// Whether the new swing knee is released at heelstrike (then the section
    /// state has a fifth entry, the swing shank's rate).
    pub fn released(&self) -> bool {
        self.kneed && self.p.release_swing_knee && !self.p.lock_knees
    }

    pub fn total_mass(&self) -> f64 {
        self.p.hip_mass + 2.0 * (self.p.thigh.mass + self.p.shank.map(|s| s.mass).unwrap_or(0.0))
    }

    pub fn leg_length(&self) -> f64 {
        self.leg_length
    }

    /// Angle of the hip-to-foot-centre line from the (locked) leg's thigh axis.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// Our internal state in the described walker's coordinates: kneed,
    /// (q_st + stop, q_st, q_th, q_sh, r_st, r_st, r_th, r_sh) (written
    /// out: it runs on every evaluation); straight legs alike.
    #[inline(always)]
    fn full(&self, x: &[f64]) -> [f64; N] {
        let mut y = [0.0; N];
        if self.same {
            y[..4].copy_from_slice(&x[..4]);
        } else {
            y[..8].copy_from_slice(&self.kneed8(x));
        }
        y
    }

    /// A kneed walker's described state (stance shank, stance thigh, swing
    /// thigh, swing shank, their rates) from our 6 entries.
    #[inline(always)]
    fn kneed8(&self, x: &[f64]) -> [f64; 8] {
        let x: &[f64; 6] = x[..6].try_into().expect("a kneed state of 6");
        [
            x[0] + self.p.knee_stop,
            x[0],
            x[1],
            x[2],
            x[3],
            x[3],
            x[4],
            x[5],
        ]
    }

    /// The described walker's mode of our `mode`.
    pub fn described_mode(&self, mode: usize) -> usize {
        self.modes[mode]
    }

    /// [`HybridModel::rhs_tangent`] of a kneed walker with `M` sensitivity
    /// columns: the described rows (stance shank, stance thigh, swing
    /// thigh, swing shank, their rates) from ours (the stance shank's rows
    /// the stance thigh's: its angle is the thigh's plus the stop), and ours
    /// picked back (the stance shank's left out); the same values as
    /// [`Select`]'s general copies.
    #[inline(always)]
    fn tangent_kneed<const M: usize>(
        &self,
        mode: usize,
        x: &[f64],
        psi: &[f64],
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        let y = self.kneed8(x);
        let (r, _) = psi[..6 * M].as_chunks::<M>();
        let p = [r[0], r[0], r[1], r[2], r[3], r[3], r[4], r[5]];
        let mut d = [0.0; 8];
        let mut dp = [[0.0; M]; 8];
        self.inner.rhs_tangent(
            self.modes[mode],
            &y,
            p.as_flattened(),
            M,
            &mut d,
            dp.as_flattened_mut(),
        );
        dx[..6].copy_from_slice(&[d[1], d[2], d[3], d[5], d[6], d[7]]);
        let (out, _) = dpsi[..6 * M].as_chunks_mut::<M>();
        for (o, k) in out.iter_mut().zip([1, 2, 3, 5, 6, 7]) {
            *o = dp[k];
        }
    }

    /// Our internal state `x` as the described walker's state (every
    /// body's angle, then rate): for its name-keyed quantities.
    pub fn described_state(&self, x: &[f64]) -> Vec<f64> {
        self.full(x)[..self.nd()].to_vec()
    }

    fn nd(&self) -> usize {
        self.embed.len()
    }

    fn named(&self, y: &[f64], name: &str) -> (f64, f64) {
        self.inner
            .point(&y[..self.nd()], name)
            .unwrap_or((f64::NAN, f64::NAN))
    }

    /// Hip, stance foot centre, swing foot centre (slope frame, the stance
    /// foot centre at x = -R * (stance shank angle), y = R).
    pub fn points(&self, x: &[f64]) -> ((f64, f64), (f64, f64), (f64, f64)) {
        let y = self.full(x);
        (
            self.named(&y, "hip"),
            self.named(&y, "stance_foot_centre"),
            self.named(&y, "swing_foot_centre"),
        )
    }

    /// The swing foot's contact point (lowest point of its arc).
    pub fn swing_contact(&self, x: &[f64]) -> (f64, f64) {
        let y = self.full(x);
        self.inner
            .contact_point(&y[..self.nd()], "swing_foot")
            .unwrap_or((f64::NAN, f64::NAN))
    }

    /// The stance foot's contact point.
    pub fn stance_contact(&self, x: &[f64]) -> (f64, f64) {
        let y = self.full(x);
        self.inner
            .contact_point(&y[..self.nd()], "stance_foot")
            .unwrap_or((f64::NAN, f64::NAN))
    }

    /// (stance knee locking torque, swing knee stop torque) in `mode`:
    /// positive means the stop pushes (holds); negative, it would have to
    /// pull. Zeros for straight legs.
    pub fn knee_torques(&self, mode: usize, x: &[f64]) -> (f64, f64) {
        if !self.kneed {
            return (0.0, 0.0);
        }
        let y = self.full(x);
        let m = self.modes[mode];
        let y = &y[..self.nd()];
        let torque = |j: &str| self.inner.joint_torque(m, j, y).unwrap_or(f64::NAN);
        (torque("stance_thigh"), -torque("swing_shank"))
    }

    /// Details of the heelstrike from pre-impact state `x` (internal coordinates).
    pub fn heelstrike_report(&self, x: &[f64]) -> ImpactReport {
        let y = self.full(x);
        let Some(r) = self.inner.impact_report(&y[..self.nd()], "heelstrike") else {
            return ImpactReport::default();
        };
        let held = |j: &str| {
            r.held_impulses
                .iter()
                .find(|(n, _)| n == j)
                .map(|h| h.1)
                .unwrap_or(0.0)
        };
        ImpactReport {
            impulse: r.impulse,
            // the old swing knee holds the new stance leg; the old stance
            // knee the new swing leg (its impulse zero if released)
            stance_knee_impulse: -held("swing_shank"),
            swing_knee_impulse: held("stance_thigh"),
            takeoff_speed: r.takeoff_speed,
            kinetic_before: r.kinetic_before,
            kinetic_after: r.kinetic_after,
        }
    }

    /// Angular momentum about point `about` (slope frame, same origin as
    /// [`Self::points`]) of the whole walker, and about the hip of the swing
    /// leg and of the stance leg: (whole, swing leg, stance leg).
    pub fn angular_momenta(&self, x: &[f64], about: (f64, f64)) -> (f64, f64, f64) {
        let y = self.full(x);
        let y = &y[..self.nd()];
        let hip = self.named(y, "hip");
        let (stance, swing): (&[&str], &[&str]) = if self.kneed {
            (
                &["stance_shank", "stance_thigh"],
                &["swing_thigh", "swing_shank"],
            )
        } else {
            (&["stance_leg"], &["swing_leg"])
        };
        let of = |at, bodies| {
            self.inner
                .angular_momentum_of(y, at, bodies)
                .unwrap_or(f64::NAN)
        };
        (
            self.inner.angular_momentum(y, about),
            of(hip, swing),
            of(hip, stance),
        )
    }

    /// Angular momentum of each shank about its own knee: (stance shank
    /// about the stance knee, swing shank about the swing knee); kneed
    /// walkers (zeros otherwise). A knee free during an impact takes no
    /// impulsive torque, so its shank's value is conserved through it.
    pub fn shank_momenta(&self, x: &[f64]) -> (f64, f64) {
        if !self.kneed {
            return (0.0, 0.0);
        }
        let y = self.full(x);
        let y = &y[..self.nd()];
        let about = |knee: &str, shank: &str| {
            let k = self.named(y, knee);
            self.inner
                .angular_momentum_of(y, k, &[shank])
                .unwrap_or(f64::NAN)
        };
        (
            about("stance_knee", "stance_shank"),
            about("swing_knee", "swing_shank"),
        )
    }

    /// The accelerations of our angles in `mode` from the recursive passes
    /// and from the closed form (None without one), for tests.
    pub fn accelerations_both(&self, mode: usize, x: &[f64]) -> (Vec<f64>, Option<Vec<f64>>) {
        let y = self.full(x);
        let (a, b) = self
            .inner
            .accelerations_both_in(self.modes[mode], &y[..self.nd()]);
        let k = self.dim() / 2;
        let ours = |v: &[f64]| self.pick.from()[..k].iter().map(|&j| v[j]).collect();
        (ours(&a), b.as_deref().map(ours))
    }
}

impl HybridModel for Walker2D {
    fn dim(&self) -> usize {
        self.pick.len()
    }
    fn state_dim(&self) -> usize {
        self.section_pick.len()
    }
    fn section_dim(&self) -> usize {
        self.z_embed.len()
    }
    fn enter(&self, x: &[f64], out: &mut [f64]) {
        let (mut y, mut e) = ([0.0; N], [0.0; N]);
        let nd = self.nd();
        self.section_embed.apply(x, &mut y);
        self.inner.enter(&y[..nd], &mut e[..nd]);
        self.pick.apply(&e, out);
    }
    fn enter_jacobian(&self, x: &[f64], jac: &mut [f64]) {
        let nd = self.nd();
        let mut y = [0.0; N];
        self.section_embed.apply(x, &mut y);
        let mut j = [0.0; N * N];
        self.inner.enter_jacobian(&y[..nd], &mut j[..nd * nd]);
        let mut r = [0.0; N * N];
        self.pick.rows(&j, nd, &mut r);
        self.section_embed
            .columns(&r, self.dim(), self.state_dim(), jac);
    }
    fn leave(&self, x: &[f64], out: &mut [f64]) {
        let nd = self.nd();
        let y = self.full(x);
        let mut s = [0.0; N];
        self.inner.leave(&y[..nd], &mut s[..nd]);
        self.section_pick.apply(&s, out);
    }
    fn leave_jacobian(&self, x: &[f64], jac: &mut [f64]) {
        let nd = self.nd();
        let y = self.full(x);
        let mut j = [0.0; N * N];
        self.inner.leave_jacobian(&y[..nd], &mut j[..nd * nd]);
        let mut r = [0.0; N * N];
        self.section_pick.rows(&j, nd, &mut r);
        self.embed.columns(&r, self.state_dim(), self.dim(), jac);
    }
    fn modes(&self) -> usize {
        3
    }
    fn initial_mode(&self, x: &[f64]) -> usize {
        let y = self.full(x);
        self.back[self.inner.initial_mode(&y[..self.nd()])]
    }
    #[inline]
    fn rhs(&self, mode: usize, x: &[f64], dx: &mut [f64]) {
        let m = self.modes[mode];
        if self.same {
            return self.inner.rhs(m, x, dx);
        }
        // full()'s first 8 entries, without the rest of its array
        let y = self.kneed8(x);
        let mut d = [0.0; 8];
        self.inner.rhs(m, &y, &mut d);
        // the stance shank's entries (0, 4) left out
        dx[..6].copy_from_slice(&[d[1], d[2], d[3], d[5], d[6], d[7]]);
    }
    fn rhs_jacobian(&self, mode: usize, x: &[f64], jac: &mut [f64]) {
        let y = self.full(x);
        let nd = self.nd();
        let mut j = [0.0; N * N];
        self.inner
            .rhs_jacobian(self.modes[mode], &y[..nd], &mut j[..nd * nd]);
        let mut r = [0.0; N * N];
        self.pick.rows(&j, nd, &mut r);
        self.embed.columns(&r, self.dim(), self.dim(), jac);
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
        if !self.same {
            // the kneed layout's rows written out, for the driver's sizes
            match m {
                4 => return self.tangent_kneed::<4>(mode, x, psi, dx, dpsi),
                5 => return self.tangent_kneed::<5>(mode, x, psi, dx, dpsi),
                6 => return self.tangent_kneed::<6>(mode, x, psi, dx, dpsi),
                _ => {}
            }
        }
        let y = self.full(x);
        let nd = self.nd();
        // the sensitivities in the described coordinates: rows selected
        let mut p = [0.0; N * N];
        self.embed.rows(psi, m, &mut p);
        let (mut d, mut dp) = ([0.0; N], [0.0; N * N]);
        self.inner.rhs_tangent(
            self.modes[mode],
            &y[..nd],
            &p[..nd * m],
            m,
            &mut d[..nd],
            &mut dp[..nd * m],
        );
        self.pick.apply(&d, dx);
        self.pick.rows(&dp, m, dpsi);
    }
    fn guards(&self, mode: usize) -> &[Guard] {
        self.inner.guards(self.modes[mode])
    }
    fn guard(&self, mode: usize, id: usize, x: &[f64]) -> f64 {
        if self.same {
            return self.inner.guard(self.modes[mode], id, x);
        }
        let y = self.full(x);
        self.inner.guard(self.modes[mode], id, &y[..self.nd()])
    }
    fn guard_gradient(&self, mode: usize, id: usize, x: &[f64], grad: &mut [f64]) {
        let y = self.full(x);
        let nd = self.nd();
        let mut g = [0.0; N];
        self.inner
            .guard_gradient(self.modes[mode], id, &y[..nd], &mut g[..nd]);
        self.embed.columns(&g, 1, self.dim(), grad);
    }
    fn guard_accepts(&self, mode: usize, id: usize, x: &[f64]) -> bool {
        let y = self.full(x);
        self.inner
            .guard_accepts(self.modes[mode], id, &y[..self.nd()])
    }
    fn transition(&self, mode: usize, id: usize) -> Transition {
        match self.inner.transition(self.modes[mode], id) {
            Transition::Continue { mode } => Transition::Continue {
                mode: self.back[mode],
            },
            t => t,
        }
    }
    fn reset(&self, mode: usize, id: usize, x: &[f64], out: &mut [f64]) {
        let y = self.full(x);
        let nd = self.nd();
        let mut o = [0.0; N];
        self.inner
            .reset(self.modes[mode], id, &y[..nd], &mut o[..nd]);
        self.pick.apply(&o, out);
    }
    fn reset_jacobian(&self, mode: usize, id: usize, x: &[f64], jac: &mut [f64]) {
        let y = self.full(x);
        let nd = self.nd();
        let mut j = [0.0; N * N];
        self.inner
            .reset_jacobian(self.modes[mode], id, &y[..nd], &mut j[..nd * nd]);
        let mut r = [0.0; N * N];
        self.pick.rows(&j, nd, &mut r);
        self.embed.columns(&r, self.dim(), self.dim(), jac);
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        let nd = self.nd();
        let (mut zd, mut s) = ([0.0; N], [0.0; N]);
        self.z_embed.apply(z, &mut zd);
        self.inner.lift(&zd[..self.z_embed.len()], &mut s[..nd]);
        self.section_pick.apply(&s, x);
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        let nd = self.nd();
        let (mut s, mut zd) = ([0.0; N], [0.0; N]);
        self.section_embed.apply(x, &mut s);
        let k = self.section_dim();
        self.inner.project(&s[..nd], &mut zd[..k]);
        for (c, &j) in self.z_embed.from().iter().enumerate() {
            z[j] = zd[c] - self.z_embed.offset[c];
        }
    }
    fn lift_jacobian(&self, z: &[f64], jac: &mut [f64]) {
        let nd = self.nd();
        let k = self.section_dim();
        let mut zd = [0.0; N];
        self.z_embed.apply(z, &mut zd);
        let mut j = [0.0; N * N];
        self.inner.lift_jacobian(&zd[..k], &mut j[..nd * k]);
        let mut r = [0.0; N * N];
        self.section_pick.rows(&j, k, &mut r);
        self.z_embed.columns(&r, self.state_dim(), k, jac);
    }
    fn project_jacobian(&self, x: &[f64], jac: &mut [f64]) {
        let nd = self.nd();
        let k = self.section_dim();
        let mut s = [0.0; N];
        self.section_embed.apply(x, &mut s);
        let mut j = [0.0; N * N];
        self.inner.project_jacobian(&s[..nd], &mut j[..k * nd]);
        // d z_d / d s = (d project_d / d y) (d y / d s); z[from[c]] = z_d[c]
        let ns = self.state_dim();
        let mut r = [0.0; N * N];
        self.section_embed.columns(&j, k, ns, &mut r);
        for (c, &i) in self.z_embed.from().iter().enumerate() {
            jac[i * ns..(i + 1) * ns].copy_from_slice(&r[c * ns..(c + 1) * ns]);
        }
    }
    fn energy(&self, mode: usize, x: &[f64]) -> f64 {
        let y = self.full(x);
        self.inner.energy(self.modes[mode], &y[..self.nd()])
    }
    fn kinetic_energy(&self, mode: usize, x: &[f64]) -> f64 {
        let y = self.full(x);
        self.inner.kinetic_energy(self.modes[mode], &y[..self.nd()])
    }
    fn default_t_max(&self) -> f64 {
        self.inner.default_t_max()
    }
}
