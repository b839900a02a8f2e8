"""Stride-map speed on the 3-D walker: passivewalk's Rust engine beside SciPy.

    python benches/compare_scipy_3d.py     # after `pip install .` and `pip install scipy`

Runs one stride of McGeer's 3-D walker (``Walker3D.mcgeer()``: h = 0.15, slope
0.032, foot radius 0.3, the thesis's fig. 5.10 leg) from its reference gait,
twice: with passivewalk, and with SciPy's DOP853 ``solve_ivp`` on an
independent implementation of the same walker: the swing equations derived
with SymPy by Kane's method (tests/oracles/derive_walker3d.py, generated into
tests/oracles/walker3d_numpy.py) and the heelstrike written out by hand
(tests/oracles/walker3d_reference.py). Only the parameters are taken from the
engine's walker.

Checks that the engine's right-hand side equals the NumPy one along the SciPy
stride (to 1e-11) and that both land on the same state and step period (to
1e-9), then prints the time per stride: SciPy, passivewalk's ``stride`` from
Python, and ``strides`` on 1 and 2 cores.
"""

from __future__ import annotations

import numpy as np
import oracles_path  # noqa: F401  (tests/oracles on the path)
from oracles.walker3d_reference import Walker3DReference, parameters_of
from scipy.integrate import solve_ivp
from scipy_reference import best_of, stride_bench_arguments

import passivewalk as pw


def reference_params(walker: pw.Walker3D) -> dict:
    """The engine walker's parameters for the independent model."""
    return parameters_of(walker)


def main() -> None:
    args = stride_bench_arguments()
    tol, reps = args.tol, args.repeats

    walker = pw.Walker3D.mcgeer()
    x0 = walker.guess("reference")
    ref = Walker3DReference(reference_params(walker))
    y_ref, t_ref, nfev = ref.stride(x0, tol)
    print(f"McGeer's 3-D walker ({walker!r}), its reference gait, rtol = atol = {tol:g}")
    print(f"  step period {t_ref:.10f}")

    n_sp = args.scipy_strides
    t_scipy = best_of(lambda: [ref.stride(x0, tol) for _ in range(n_sp)], reps) / n_sp
    xl = np.concatenate([x0, [0.0, 0.0]])
    n_rhs = 2000
    t_rhs = best_of(lambda: [ref.f(0.0, xl) for _ in range(n_rhs)], reps) / n_rhs
    print(f"  one rhs evaluation of the NumPy equations: {t_rhs * 1e6:.1f} us; {nfev} per stride")
    # the engine's vector field against the NumPy one along the SciPy stride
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


if __name__ == "__main__":
    main()
