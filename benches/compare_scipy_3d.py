"""Stride-map speed on the 3-D walker: passivewalk's Rust engine beside SciPy.

    python benches/compare_scipy_3d.py     # after `pip install .` and `pip install scipy`

The SciPy side is an independent implementation of the 3-D straight-legged
walker with disk feet: the swing equations derived with SymPy by Kane's method
(benches/derive_walker3d.py, generated into benches/walker3d_numpy.py) and the
heelstrike written out by hand (benches/walker3d_reference.py); SciPy's DOP853
``solve_ivp`` integrates to the heelstrike event. Both sides start from the same
section state: the planar gait of the same walker at h = 0 (found here with
SciPy), given a bank rate and run at the walker's hip spacing. That is not a
gait in 3-D (the walker banks and turns), only the same one stride for both.

Checks that the engine's right-hand side equals the NumPy one along the SciPy
stride (to 1e-11) and that both land on the same state and step period, then
prints the time per stride: SciPy, passivewalk's ``stride`` from Python, and
``strides`` on 1 and 2 cores. Without a passivewalk that has ``Walker3D``, runs
the SciPy side alone.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
import walker3d_numpy as gen
from scipy.optimize import fsolve
from scipy_reference import best_of
from walker3d_reference import Walker3DReference

try:
    import passivewalk as pw

    HAVE_ENGINE = hasattr(pw, "Walker3D")
except ImportError:  # the SciPy side alone
    HAVE_ENGINE = False

# the walker: McGeer-like straight legs on disk feet
LEG = {"mass": 1.0, "length": 1.0, "com": 0.37, "com_forward": 0.0, "com_outward": 0.0}
RADII = (
    0.326,
    0.326,
    0.06,
)  # of gyration about the leg's x (fore-aft), y (hip axis), z (long axis)
WALKER = {"slope": 0.032, "hip_mass": 0.0, "foot_radius": 0.3, "gravity": 1.0}


def reference_params(hip_spacing: float) -> dict:
    m = LEG["mass"]
    return gen.parameters(
        m=m,
        m_h=WALKER["hip_mass"],
        length=LEG["length"],
        R=WALKER["foot_radius"],
        h=hip_spacing,
        g=WALKER["gravity"],
        gamma=WALKER["slope"],
        com=LEG["com"],
        com_forward=LEG["com_forward"],
        com_outward=LEG["com_outward"],
        inertia=np.diag([m * r * r for r in RADII]),
    )


def engine_walker(hip_spacing: float):
    leg = pw.Leg3D(radii=RADII, **LEG)
    return pw.Walker3D(
        WALKER["slope"],
        leg,
        hip_mass=WALKER["hip_mass"],
        hip_spacing=hip_spacing,
        foot_radius=WALKER["foot_radius"],
        gravity=WALKER["gravity"],
    )


def planar_gait(tol: float) -> np.ndarray:
    """The planar gait at h = 0, by shooting on the SciPy stride from a state
    that walks into it."""
    ref = Walker3DReference(reference_params(0.0))

    def residual(z: np.ndarray) -> np.ndarray:
        x = np.array([0.0, 0.0, z[0], -z[0], 0.0, 0.0, z[1], z[2]])
        y = ref.stride(x, tol)[0]
        return np.array([y[2] - z[0], y[6] - z[1], y[7] - z[2]])

    x = np.array([0.0, 0.0, 0.25, -0.25, 0.0, 0.0, -0.36, -0.36])
    for _ in range(6):
        x = ref.stride(x, 1e-8)[0]
    z = fsolve(residual, [x[2], x[6], x[7]], xtol=1e-12)
    assert np.max(np.abs(residual(z))) < 1e-9, "no planar gait"
    return np.array([0.0, 0.0, z[0], -z[0], 0.0, 0.0, z[1], z[2]])


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--tol", type=float, default=1e-10)
    p.add_argument("--hip-spacing", type=float, default=0.15)
    p.add_argument("--bank-rate", type=float, default=0.05)
    p.add_argument("--scipy-strides", type=int, default=5)
    p.add_argument("--batch", type=int, default=2000)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    tol, reps, h = args.tol, args.repeats, args.hip_spacing

    x0 = planar_gait(tol)
    x0[5] = args.bank_rate
    ref = Walker3DReference(reference_params(h))
    y_ref, t_ref, nfev = ref.stride(x0, tol)
    print(
        f"3-D walker: slope {WALKER['slope']}, hip spacing {h}, foot radius "
        f"{WALKER['foot_radius']}, leg com {LEG['com']}, radii {RADII}; rtol = atol = {tol:g}"
    )
    print(f"  start: the planar gait with bank rate {args.bank_rate}: {np.round(x0, 6).tolist()}")
    print(f"  after one stride (SciPy): {np.round(y_ref, 6).tolist()}, step period {t_ref:.10f}")

    n_sp = args.scipy_strides
    t_scipy = best_of(lambda: [ref.stride(x0, tol) for _ in range(n_sp)], reps) / n_sp
    xl = np.concatenate([x0, [0.0, 0.0]])
    n_rhs = 2000
    t_rhs = best_of(lambda: [ref.f(0.0, xl) for _ in range(n_rhs)], reps) / n_rhs
    print(f"  one rhs evaluation of the NumPy equations: {t_rhs * 1e6:.1f} us; {nfev} per stride")
    if not HAVE_ENGINE:
        print(f"  SciPy solve_ivp DOP853: {t_scipy * 1e3:.2f} ms per stride")
        print("  (this passivewalk has no Walker3D: the SciPy side alone)")
        return

    walker = engine_walker(h)
    # the engine's vector field against the NumPy one along the SciPy stride
    from scipy.integrate import solve_ivp

    sol = solve_ivp(ref.f, (0.0, t_ref), xl, method="DOP853", rtol=tol, atol=tol)
    rhs_gap = max(
        float(np.max(np.abs(np.asarray(walker._engine.rhs(x, 0)) - ref.f(0.0, x)))) for x in sol.y.T
    )
    ours = walker.stride(x0, tol, tol)
    gap = float(np.max(np.abs(np.asarray(ours.state) - y_ref)))
    dt = abs(ours.period - t_ref)
    print(f"  engine vs NumPy rhs along the stride ({sol.y.shape[1]} states): {rhs_gap:.2e}")
    print(f"  agreement with SciPy: state {gap:.2e}, step period {dt:.2e}")
    assert rhs_gap < 1e-11, "the engine's equations differ from the NumPy ones"
    assert gap < 1e-9 and dt < 1e-9, "the two integrations disagree"

    n_py = 1000
    t_call = best_of(lambda: [walker.stride(x0, tol, tol) for _ in range(n_py)], reps) / n_py
    X = np.tile(x0, (args.batch, 1))
    t1 = best_of(lambda: walker.strides(X, tol, tol, threads=1), reps) / args.batch
    t2 = best_of(lambda: walker.strides(X, tol, tol, threads=2), reps) / args.batch
    evals = getattr(ours, "rhs_evaluations", None)
    if evals is not None:
        print(f"  rhs evaluations per stride: passivewalk {evals}, SciPy {nfev}")
    print(f"  {'':34}{'time per stride':>18}{'vs SciPy':>12}")
    print(f"  {'SciPy solve_ivp DOP853':34}{t_scipy * 1e3:>15.2f} ms{1.0:>11.0f}x")
    for name, t in (
        ("passivewalk stride() from Python", t_call),
        ("passivewalk strides(), 1 core", t1),
        ("passivewalk strides(), 2 cores", t2),
    ):
        print(f"  {name:34}{t * 1e6:>15.1f} us{t_scipy / t:>11.0f}x")
    if not math.isfinite(t1):
        raise SystemExit(1)


if __name__ == "__main__":
    main()
