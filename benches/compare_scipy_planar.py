"""Stride-map speed on the kneed walker: passivewalk's Rust engine beside SciPy.

    python benches/compare_scipy_planar.py     # after `pip install .` and `pip install scipy`

Runs one stride of McGeer's nominal kneed walker (``Walker2D.mcgeer_kneed``,
foot-centre offset 0.04, slope 0.0456, its period-one gait) twice: with
passivewalk, and with SciPy's DOP853 ``solve_ivp`` on a NumPy / pure-Python
port of the same equations (rust/models/planar.rs): the recursive
Newton-Euler pass, the locked / free knee modes, the knee-unlock, kneestrike,
heelstrike and fall guards, and the kneestrike and heelstrike impulse solves.
Each phase is one ``solve_ivp`` call that ends on a terminal event; the reset
is applied and the next phase starts, until heelstrike. Checks that both land
on the same state and step period to 1e-8, then prints the time per stride
side by side with the ratio, and the cost of one right-hand-side evaluation
of the Python port.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy_reference import best_of, stride_bench_arguments

import passivewalk as pw

FOOT_OFFSET = 0.04

# modes and guard ids, as in rust/models/planar.rs
LOCKED_PRE, FREE, LOCKED = 0, 1, 2
HEELSTRIKE, FALL, KNEE_UNLOCK, KNEESTRIKE, EARLY_HEELSTRIKE = 0, 1, 2, 3, 4
KINDS = {
    HEELSTRIKE: "heelstrike",
    FALL: "fall",
    KNEE_UNLOCK: "knee unlock",
    KNEESTRIKE: "kneestrike",
    EARLY_HEELSTRIKE: "heelstrike before kneestrike",
}


# ----- planar 2-vectors as tuples: d = (s, -c) down the segment, f = (c, s) forward


def local(s: float, c: float, along: float, w: float) -> tuple[float, float]:
    """Point at (along, w) in a segment's frame: along d + w f."""
    return along * s + w * c, -along * c + w * s


def local_da(s: float, c: float, along: float, w: float) -> tuple[float, float]:
    """d/d(angle) of `local`: along f - w d."""
    return along * c - w * s, along * s + w * c


def point_acc(acc, al: float, w: float, r) -> tuple[float, float]:
    """Acceleration of a point at r from a reference point with acceleration acc."""
    return acc[0] - al * r[1] - w * w * r[0], acc[1] + al * r[0] - w * w * r[1]


def cross(a, b) -> float:
    return a[0] * b[1] - a[1] * b[0]


def solve_small(a: list[list[float]], b: list[float]) -> list[float]:
    """Gaussian elimination with partial pivoting (rust/dual.rs `solve`), in place."""
    n = len(b)
    for col in range(n):
        piv = max(range(col, n), key=lambda r: abs(a[r][col]))
        if not abs(a[piv][col]) > 1e-300:
            return [math.nan] * n
        if piv != col:
            a[col], a[piv] = a[piv], a[col]
            b[col], b[piv] = b[piv], b[col]
        p = a[col][col]
        for r in range(col + 1, n):
            f = a[r][col] / p
            if f != 0.0:
                ar, ac = a[r], a[col]
                for k in range(col, n):
                    ar[k] -= f * ac[k]
                b[r] -= f * b[col]
    for col in range(n - 1, -1, -1):
        s = b[col]
        for j in range(col + 1, n):
            s -= a[col][j] * b[j]
        b[col] = s / a[col][col]
    return b


class KneedWalker:
    """NumPy / pure-Python port of the kneed case of rust/models/planar.rs.

    Internal state (q_st, q_th, q_sh, rates): stance thigh angle (the stance
    knee is locked, the stance shank at q_st + knee_stop), swing thigh, swing shank.
    """

    def __init__(self, p: dict) -> None:
        th, sh = p["thigh"], p["shank"]
        self.r = p["foot_radius"]
        self.off = p["foot_offset"]
        self.ks = p["knee_stop"]
        self.hip_mass = p["hip_mass"]
        self.k_hip, self.c_hip = p["hip_stiffness"], p["hip_damping"]
        self.th = (th.mass, th.mass * th.gyration**2, th.length, th.com, th.com_offset)
        self.sh = (sh.mass, sh.mass * sh.gyration**2, sh.length, sh.com, sh.com_offset)
        self.lf = sh.length - self.r
        s0, c0 = math.sin(self.ks), math.cos(self.ks)
        leg_d = th.length + self.lf * c0 - self.off * s0
        leg_f = self.lf * s0 + self.off * c0
        self.beta = math.atan2(leg_f, leg_d)
        g, slope = p["gravity"], p["slope"]
        self.g_vec = (g * math.sin(slope), -g * math.cos(slope))
        self.t_max = 12.0 * math.sqrt((th.length + sh.length) / g) * math.pi
        self.rhs_of_mode = {m: self._rhs_fn(m) for m in (LOCKED_PRE, FREE, LOCKED)}
        self.events_of_mode = {
            LOCKED_PRE: [
                self._event(HEELSTRIKE, -1, self.swing_height, self._accept_heelstrike),
                self._event(FALL, -1, self.hip_height),
                self._event(KNEE_UNLOCK, -1, lambda y: self.knee_torques(LOCKED_PRE, y)[1]),
            ],
            FREE: [
                self._event(KNEESTRIKE, 1, self.knee_gap, on_surface_at_start=True),
                self._event(EARLY_HEELSTRIKE, -1, self.swing_height, self._accept_early),
                self._event(FALL, -1, self.hip_height),
            ],
            LOCKED: [
                self._event(HEELSTRIKE, -1, self.swing_height, self._accept_heelstrike),
                self._event(FALL, -1, self.hip_height),
            ],
        }

    # ----- the Newton-Euler pass -------------------------------------------

    def rnea(self, q, qd, qdd, gravity: bool) -> tuple[float, float, float, float, float]:
        """(generalised forces on the 3 angles, stance knee moment, swing knee moment)."""
        r, off, lf = self.r, self.off, self.lf
        m_t, i_t, l_t, c_t, w_t = self.th
        m_s, i_s, _, c_s, w_s = self.sh
        a0, a2, a3 = q[0], q[1], q[2]
        a1 = a0 + self.ks
        s0, co0 = math.sin(a0), math.cos(a0)
        s1, co1 = math.sin(a1), math.cos(a1)
        s2, co2 = math.sin(a2), math.cos(a2)
        s3, co3 = math.sin(a3), math.cos(a3)
        w1, w2, w3 = qd[0], qd[1], qd[2]
        al1, al2, al3 = qdd[0], qdd[1], qdd[2]
        base = (-self.g_vec[0], -self.g_vec[1]) if gravity else (0.0, 0.0)
        # B0 stance shank, reference: foot centre C
        acc_c = (base[0] - al1 * r, base[1])
        k0 = local(s1, co1, lf, off)
        r_k0 = (-k0[0], -k0[1])
        c0 = local(s1, co1, c_s, w_s)
        r_c0 = (r_k0[0] + c0[0], r_k0[1] + c0[1])
        acc_k = point_acc(acc_c, al1, w1, r_k0)
        acc_c0 = point_acc(acc_c, al1, w1, r_c0)
        # B1 stance thigh, reference: stance knee K
        h1 = local(s0, co0, l_t, 0.0)
        r_h1 = (-h1[0], -h1[1])
        c1 = local(s0, co0, c_t, w_t)
        r_c1 = (r_h1[0] + c1[0], r_h1[1] + c1[1])
        acc_h = point_acc(acc_k, al1, w1, r_h1)
        acc_c1 = point_acc(acc_k, al1, w1, r_c1)
        # B2 swing thigh, reference: hip H
        r_k2 = local(s2, co2, l_t, 0.0)
        r_c2 = local(s2, co2, c_t, w_t)
        acc_k2 = point_acc(acc_h, al2, w2, r_k2)
        acc_c2 = point_acc(acc_h, al2, w2, r_c2)
        # B3 swing shank, reference: swing knee
        r_c3 = local(s3, co3, c_s, w_s)
        acc_c3 = point_acc(acc_k2, al3, w3, r_c3)
        # backward pass
        f3 = (acc_c3[0] * m_s, acc_c3[1] * m_s)
        n3 = al3 * i_s + cross(r_c3, f3)
        fi2 = (acc_c2[0] * m_t, acc_c2[1] * m_t)
        f2 = (fi2[0] + f3[0], fi2[1] + f3[1])
        n2 = al2 * i_t + cross(r_c2, fi2) + n3 + cross(r_k2, f3)
        fi1 = (acc_c1[0] * m_t, acc_c1[1] * m_t)
        fh = (acc_h[0] * self.hip_mass, acc_h[1] * self.hip_mass)
        f1 = (fi1[0] + fh[0] + f2[0], fi1[1] + fh[1] + f2[1])
        n1 = al1 * i_t + cross(r_c1, fi1) + cross(r_h1, (fh[0] + f2[0], fh[1] + f2[1])) + n2
        fi0 = (acc_c0[0] * m_s, acc_c0[1] * m_s)
        f0x = fi0[0] + f1[0]
        n0 = al1 * i_s + cross(r_c0, fi0) + cross(r_k0, f1) + n1
        roll = n0 - f0x * r
        return roll - n2, n2 - n3, n3, n1, n3

    def mass_matrix(self, q) -> list[list[float]]:
        cols = [
            self.rnea(q, (0.0, 0.0, 0.0), e, False)
            for e in ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
        ]
        return [[cols[j][i] for j in range(3)] for i in range(3)]

    def mass_and_bias(self, q, qd) -> tuple[list[list[float]], list[float]]:
        """M and h with M q'' + h = 0 (h: gravity, velocity products, hip spring/damper)."""
        b = self.rnea(q, qd, (0.0, 0.0, 0.0), True)
        h = [b[0], b[1], b[2]]
        if self.k_hip != 0.0 or self.c_hip != 0.0:
            tau = -(q[1] - q[0]) * self.k_hip - (qd[1] - qd[0]) * self.c_hip
            h[0] += tau
            h[1] -= tau
        return self.mass_matrix(q), h

    def accelerations(self, mode: int, x) -> list[float]:
        q, qd = x[:3], x[3:]
        m, h = self.mass_and_bias(q, qd)
        if mode != FREE:
            # knee locked: q3 = q2 + stop, reduce with T = [[1,0],[0,1],[0,1]]
            mr = [
                [m[0][0], m[0][1] + m[0][2]],
                [m[1][0] + m[2][0], m[1][1] + m[1][2] + m[2][1] + m[2][2]],
            ]
            b = solve_small(mr, [-h[0], -(h[1] + h[2])])
            return [b[0], b[1], b[1]]
        return solve_small(m, [-h[0], -h[1], -h[2]])

    def rhs(self, mode: int, x) -> list[float]:
        qdd = self.accelerations(mode, x)
        return [x[3], x[4], x[5], qdd[0], qdd[1], qdd[2]]

    def _rhs_fn(self, mode: int):
        def f(t: float, y: np.ndarray) -> list[float]:
            return self.rhs(mode, y.tolist())

        return f

    def knee_torques(self, mode: int, x) -> tuple[float, float]:
        """(stance knee locking torque, swing knee stop torque); > 0: the stop pushes."""
        x = list(x)
        qdd = self.accelerations(mode, x)
        r = self.rnea(x[:3], x[3:], qdd, True)
        return r[3], -r[4]

    # ----- geometry and guards ---------------------------------------------

    def foot_rel(self, a_th: float, a_sh: float) -> tuple[float, float]:
        """Foot centre relative to the hip for a leg at (thigh, shank) angles."""
        t = local(math.sin(a_th), math.cos(a_th), self.th[2], 0.0)
        s = local(math.sin(a_sh), math.cos(a_sh), self.lf, self.off)
        return t[0] + s[0], t[1] + s[1]

    def swing_height(self, x) -> float:
        st = self.foot_rel(x[0], x[0] + self.ks)
        sw = self.foot_rel(x[1], x[2])
        return sw[1] - st[1]

    def hip_height(self, x) -> float:
        return self.r - self.foot_rel(x[0], x[0] + self.ks)[1]

    def knee_gap(self, x) -> float:
        return x[2] - x[1] - self.ks

    def _accept_heelstrike(self, x) -> bool:
        # past mid-stance; crossings near mid-stance are scuffing
        return x[0] + self.beta < 0.0 and x[1] + self.beta > 0.0

    def _accept_early(self, x) -> bool:
        st = self.foot_rel(x[0], x[0] + self.ks)
        sw = self.foot_rel(x[1], x[2])
        return x[0] + self.beta < 0.0 and sw[0] > st[0]

    def _event(self, gid: int, direction: int, guard, accept=None, on_surface_at_start=False):
        """A terminal solve_ivp event: -1 where the root would not be accepted
        (so only accepted crossings count), and -1 at t = 0 for a guard that
        every phase of its mode starts on (the free knee starts at its stop)."""

        def event(t: float, y: np.ndarray) -> float:
            if on_surface_at_start and t == 0.0:
                return -1.0
            if accept is not None and not accept(y):
                return -1.0
            return guard(y)

        event.terminal = True  # type: ignore[attr-defined]
        event.direction = direction  # type: ignore[attr-defined]
        event.gid = gid  # type: ignore[attr-defined]
        return event

    def initial_mode(self, x) -> int:
        # the swing knee stays at its stop only while the stop has to push
        return LOCKED_PRE if self.knee_torques(LOCKED_PRE, x)[1] > 0.0 else FREE

    # ----- impacts -----------------------------------------------------------

    def kneestrike(self, x) -> np.ndarray:
        """Plastic lock of the swing knee at its stop: [M -A^T; A 0][qd+; l] = [M qd-; 0]."""
        q, qd = np.asarray(x[:3]), np.asarray(x[3:])
        m = np.array(self.mass_matrix(q))
        a = np.array([0.0, -1.0, 1.0])
        kkt = np.zeros((4, 4))
        kkt[:3, :3] = m
        kkt[:3, 3] = -a
        kkt[3, :3] = a
        sol = np.linalg.solve(kkt, np.concatenate([m @ qd, [0.0]]))
        return np.array([q[0], q[1], q[2], sol[0], sol[1], sol[1]])  # exactly locked

    def _angles(self, x) -> list[float]:
        return [x[0], x[0] + self.ks, x[1], x[2]]

    def ext_mass(self, a) -> np.ndarray:
        """Mass matrix in the extended coordinates (x_H, y_H, 4 segment angles)."""
        me = np.zeros((6, 6))
        sc = [(math.sin(v), math.cos(v)) for v in a]
        l_t = self.th[2]
        for seg, col, parent in (
            (self.th, 0, None),
            (self.sh, 1, 0),
            (self.th, 2, None),
            (self.sh, 3, 2),
        ):
            mass, inertia, _, com, w = seg
            jc = np.zeros((6, 2))
            jc[0] = (1.0, 0.0)
            jc[1] = (0.0, 1.0)
            jc[2 + col] = local_da(*sc[col], com, w)
            if parent is not None:
                jc[2 + parent] = local_da(*sc[parent], l_t, 0.0)
            me += mass * (jc @ jc.T)
            me[2 + col, 2 + col] += inertia
        me[0, 0] += self.hip_mass
        me[1, 1] += self.hip_mass
        return me

    def foot_rel_da(self, a_th: float, a_sh: float):
        return (
            local_da(math.sin(a_th), math.cos(a_th), self.th[2], 0.0),
            local_da(math.sin(a_sh), math.cos(a_sh), self.lf, self.off),
        )

    def ext_velocity(self, x) -> np.ndarray:
        """Extended velocities with the stance foot rolling (H = C1 - rel, C1' = (-R a', 0))."""
        a = self._angles(x)
        rates = (x[3], x[3], x[4], x[5])
        dt, ds = self.foot_rel_da(a[0], a[1])
        hx = -rates[1] * self.r - dt[0] * rates[0] - ds[0] * rates[1]
        hy = -dt[1] * rates[0] - ds[1] * rates[1]
        return np.array([hx, hy, *rates])

    def contact_jacobian(self, a, swing: bool) -> np.ndarray:
        """Velocity Jacobian (2 x 6) of a foot's material contact point."""
        it, is_ = (2, 3) if swing else (0, 1)
        dt, ds = self.foot_rel_da(a[it], a[is_])
        jac = np.zeros((2, 6))
        jac[0, 0] = jac[1, 1] = 1.0
        jac[:, 2 + it] = dt
        jac[:, 2 + is_] = (ds[0] + self.r, ds[1])
        return jac

    def heelstrike(self, x) -> np.ndarray:
        """Plastic impact at the swing foot, no slip, trailing foot leaves, both
        knees held locked through the impact; legs swap."""
        a = self._angles(x)
        me = self.ext_mass(a)
        v = self.ext_velocity(x)
        g = np.zeros((4, 6))
        g[:2] = self.contact_jacobian(a, True)
        g[2, 2], g[2, 3] = -1.0, 1.0  # old stance knee locked
        g[3, 4], g[3, 5] = -1.0, 1.0  # old swing knee locked
        kkt = np.zeros((10, 10))
        kkt[:6, :6] = me
        kkt[:6, 6:] = -g.T
        kkt[6:, :6] = g
        vp = np.linalg.solve(kkt, np.concatenate([me @ v, np.zeros(4)]))[:6]
        return np.array([a[2], a[0], a[1], vp[4], vp[2], vp[3]])

    # ----- the section -------------------------------------------------------

    def enter(self, x) -> np.ndarray:
        return np.array([x[0], x[1], x[1] + self.ks, x[2], x[3], x[3]])

    @staticmethod
    def leave(x) -> np.ndarray:
        return np.array([x[0], x[1], x[3], x[4]])


def scipy_stride(
    w: KneedWalker, x0: np.ndarray, tol: float
) -> tuple[np.ndarray, float, list[str], int]:
    """One stride: a solve_ivp call per phase, each ended by a terminal event.
    Returns the section state after heelstrike, the period, the events, rhs calls."""
    y = w.enter(x0)
    mode = w.initial_mode(y)
    t_seg0 = 0.0
    kinds = []
    nfev = 0
    while True:
        events = w.events_of_mode[mode]
        sol = solve_ivp(
            w.rhs_of_mode[mode],
            (0.0, w.t_max - t_seg0),
            y,
            method="DOP853",
            rtol=tol,
            atol=tol,
            events=events,
        )
        if sol.status != 1:
            raise RuntimeError(f"no heelstrike before t_max ({sol.message})")
        nfev += sol.nfev
        i = next(i for i, te in enumerate(sol.t_events) if te.size)
        gid = events[i].gid
        xm = sol.y_events[i][0]
        t_seg0 += float(sol.t_events[i][0])
        kinds.append(KINDS[gid])
        if gid == HEELSTRIKE:
            return w.leave(w.heelstrike(xm)), t_seg0, kinds, nfev
        if gid == KNEE_UNLOCK:
            mode, y = FREE, xm
        elif gid == KNEESTRIKE:
            mode, y = LOCKED, w.kneestrike(xm)
        else:
            raise RuntimeError(f"the walker fell: {KINDS[gid]}")


def gait_state(model: pw.Walker2D) -> np.ndarray:
    """The period-one gait: start from the straight-legged walker's long-period
    gait, walk 50 steps with knees, and polish the last section state."""
    straight = pw.Walker2D.mcgeer_straight(foot_offset=FOOT_OFFSET)
    x = pw.find_gait(straight, "long").state
    walk = model.simulate(x, steps=50)
    assert walk.status == "ok", walk.reason
    return pw.find_gait(model, walk.section_states[-1]).state


def main() -> None:
    args = stride_bench_arguments()
    tol, reps = args.tol, args.repeats
    model = pw.Walker2D.mcgeer_kneed(foot_offset=FOOT_OFFSET)
    port = KneedWalker(model.params)
    x0 = gait_state(model)

    # the port's vector field and knee torques against the engine's, along the
    # engine's recorded stride, in its mode at every sample and in every mode at the start
    xi = port.enter(x0)
    walk = model.simulate(x0, steps=1, rtol=tol, atol=tol)
    checks = [(xi, m) for m in (LOCKED_PRE, FREE, LOCKED)]
    checks += list(zip(walk.states, walk.modes, strict=True))
    rhs_gap = torque_gap = 0.0
    for x, m in checks:
        m = int(m)
        rhs_gap = max(rhs_gap, float(np.max(np.abs(port.rhs(m, x.tolist()) - model.rhs(x, m)))))
        torque_gap = max(
            torque_gap,
            float(np.max(np.abs(np.subtract(port.knee_torques(m, x), model.monitors(x, m)[2:])))),
        )
    assert abs(port.beta - model.beta) < 1e-15
    assert rhs_gap < 1e-12 and torque_gap < 1e-12, "the Python port's equations differ"

    ours = model.stride(x0, tol, tol)
    ref, t_ref, kinds, nfev = scipy_stride(port, x0, tol)
    gap = float(np.max(np.abs(ours.state - ref)))
    dt = abs(ours.period - t_ref)
    print(
        f"McGeer kneed walker, slope {model.slope}, foot offset {FOOT_OFFSET}, "
        f"period-one gait, rtol = atol = {tol:g}"
    )
    print(f"  phases: {' -> '.join(kinds)}; step period {ours.period:.10f}")
    print(
        f"  Python port vs the engine along the stride ({len(checks)} states): "
        f"rhs {rhs_gap:.2e}, knee torques {torque_gap:.2e}"
    )
    print(f"  agreement with SciPy: state {gap:.2e}, step period {dt:.2e}")
    assert [k for _, k in ours.events] == kinds, (ours.events, kinds)
    assert gap < 1e-8 and dt < 1e-8, "the two integrations disagree"

    n_sp = args.scipy_strides
    t_scipy = best_of(lambda: [scipy_stride(port, x0, tol) for _ in range(n_sp)], reps) / n_sp
    n_py = 1000
    t_call = best_of(lambda: [model.stride(x0, tol, tol) for _ in range(n_py)], reps) / n_py
    X = np.tile(x0, (args.batch, 1))
    t1 = best_of(lambda: model.strides(X, tol, tol, threads=1), reps) / args.batch
    xl = xi.tolist()
    n_rhs = 2000
    t_rhs = best_of(lambda: [port.rhs(FREE, xl) for _ in range(n_rhs)], reps) / n_rhs
    print(f"  rhs evaluations per stride: passivewalk {ours.rhs_evaluations}, SciPy {nfev}")
    print(f"  one rhs evaluation of the Python port (free knee): {t_rhs * 1e6:.1f} us")
    print(f"  {'':34}{'time per stride':>18}{'vs SciPy':>12}")
    print(f"  {'SciPy solve_ivp DOP853':34}{t_scipy * 1e3:>15.2f} ms{1.0:>11.0f}x")
    print(
        f"  {'passivewalk stride() from Python':34}{t_call * 1e6:>15.1f} us{t_scipy / t_call:>11.0f}x"
    )
    print(f"  {'passivewalk strides(), 1 core':34}{t1 * 1e6:>15.1f} us{t_scipy / t1:>11.0f}x")


if __name__ == "__main__":
    main()
