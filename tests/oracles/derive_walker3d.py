"""Derive the 3-D straight-legged walker's swing equations with SymPy (Kane's
method) and write them out as plain Python / NumPy: tests/oracles/walker3d_numpy.py.

    pip install sympy && python tests/oracles/derive_walker3d.py

An independent derivation for checking passivewalk's engine and for the SciPy
side of benches/compare_scipy_3d.py; it follows the conventions of the engine's
3-D walker (heading psi, bank phi, the two pitches; the right leg on the
stance disk) but shares no code with it.

Generalised coordinates q = (psi, phi, theta_st, theta_sw), generalised speeds
u = q'. The stance disk rolls without slip, v_C = w_st x (R z''), so the
velocity of every mass point and the angular velocity of every body is linear
in u with coefficients depending on q: v = V(q) u, w = W(q) u (the partial
velocities are the columns). Accelerations follow by differentiating in time.
Kane's equations, F_r + F*_r = 0 for r = 1..4:

    sum_points  m  V_r . (V u' + (dV/dt) u)
  + sum_bodies  W_r . (I (W u' + (dW/dt) u) + w x I w)   = Q_r

with the generalised active forces Q_r: gravity (sum m g . V_r), the hip
spring and damper between the pitches, the steering damper on psi. The angular
terms are written in each leg's body frame, where its inertia is constant.

The generated module has no SymPy dependency: only math and numpy.
"""

from __future__ import annotations

import pathlib
import time

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

OUT = pathlib.Path(__file__).with_name("walker3d_numpy.py")

psi, phi, th1, th2 = sp.symbols("psi phi theta_st theta_sw")
u1, u2, u3, u4 = sp.symbols("u_psi u_phi u_st u_sw")
q = [psi, phi, th1, th2]
u = [u1, u2, u3, u4]
m, mh, ll, rr, hh, g, gam = sp.symbols("m m_h length R h g gamma")
kk, cc, cs = sp.symbols("k c c_s")
cf, co, cd = sp.symbols("com_forward com_outward com")
ixx, iyy, izz, ixy, ixz, iyz = sp.symbols("I_xx I_yy I_zz I_xy I_xz I_yz")
xc, yc = sp.symbols("x_C y_C")

PARAMS = [m, mh, ll, rr, hh, g, gam, kk, cc, cs, cd, cf, co, ixx, iyy, izz, ixy, ixz, iyz]


def rot_z(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rot_x(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = sp.cos(a), sp.sin(a)
    return sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])


ex, ey, ez = sp.Matrix([1, 0, 0]), sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1])
r_bank = rot_z(psi) * rot_x(phi)
r_st = r_bank * rot_y(-th1)
r_sw = r_bank * rot_y(-th2)
axle = r_bank * ey  # a
normal = r_bank * ez  # z''
x1 = rot_z(psi) * ex  # x'

# angular velocities in the ground frame and in each leg's own frame
w_st = u1 * ez + u2 * x1 - u3 * axle
w_sw = u1 * ez + u2 * x1 - u4 * axle


def body_rate(theta, rate):
    # R^T w for R = Rz(psi) Rx(phi) Ry(-theta): Ry(theta) (Rx(-phi) psi' e_z + phi' e_x) - theta' e_y
    return rot_y(theta) * (rot_x(-phi) * (u1 * ez) + u2 * ex) - rate * ey


wb_st = body_rate(th1, u3)
wb_sw = body_rate(th2, u4)

# positions relative to the stance disk centre C
hip_st = r_st * sp.Matrix([0, 0, ll - rr])
hip_c = hip_st + hh / 2 * axle
hip_sw = hip_st + hh * axle
com_st = hip_st + r_st * sp.Matrix([cf, -co, -cd])
com_sw = hip_sw + r_sw * sp.Matrix([cf, co, -cd])
disk_sw = hip_sw + r_sw * sp.Matrix([0, 0, -(ll - rr)])

v_c = w_st.cross(rr * normal)


def velocity(rel):
    """Velocity of C + rel(q): v_C + d(rel)/dq u."""
    return v_c + rel.jacobian(q) * sp.Matrix(u)


def rate_of(expr_u):
    """Time derivative at u' = 0 of an expression linear in u: (d/dq expr) u."""
    return expr_u.jacobian(q) * sp.Matrix(u)


inertia = sp.Matrix([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
mirror = sp.diag(1, -1, 1)
inertia_sw = mirror * inertia * mirror
gravity = g * sp.Matrix([sp.sin(gam), 0, -sp.cos(gam)])


def derive():
    t0 = time.perf_counter()
    mass = sp.zeros(4, 4)
    force = sp.zeros(4, 1)  # M u' = force
    for pm, rel in ((m, com_st), (m, com_sw), (mh, hip_c)):
        v = velocity(rel)
        jv = v.jacobian(u)
        abias = rate_of(v)
        mass += pm * jv.T * jv
        force += jv.T * (pm * gravity - pm * abias)
    for wb, inert in ((wb_st, inertia), (wb_sw, inertia_sw)):
        jw = wb.jacobian(u)
        alpha_bias = rate_of(wb)
        mass += jw.T * inert * jw
        force -= jw.T * (inert * alpha_bias + wb.cross(inert * wb))
    d, dd = th2 - th1, u4 - u3
    force[2] += kk * d + cc * dd
    force[3] += -kk * d - cc * dd
    force[0] += -cs * u1
    print(f"  equations formed in {time.perf_counter() - t0:.1f} s")

    # energy: C = (x_C, y_C, R cos phi)
    c_pos = sp.Matrix([xc, yc, rr * sp.cos(phi)])
    kin = 0
    pot = kk / 2 * d**2
    for pm, rel in ((m, com_st), (m, com_sw), (mh, hip_c)):
        v = velocity(rel)
        kin += pm * (v.T * v)[0] / 2
        pot -= pm * (gravity.T * (c_pos + rel))[0]
    for wb, inert in ((wb_st, inertia), (wb_sw, inertia_sw)):
        kin += (wb.T * inert * wb)[0] / 2
    return mass, force, kin + pot


class Printer(PythonCodePrinter):
    """math.* for the scalar functions; plain names for the symbols."""

    def _print_Symbol(self, expr):
        return expr.name

    def _print_Pow(self, expr, rational=False):
        if expr.exp == 2:
            return f"({self._print(expr.base)})**2"
        return super()._print_Pow(expr, rational)


def emit(name, outputs, args, doc):
    """A function computing the list `outputs` of expressions, via cse."""
    printer = Printer({"fully_qualified_modules": True, "standard": "python3"})
    subs, reduced = sp.cse(outputs, symbols=sp.numbered_symbols("t"), optimizations="basic")
    lines = [f"def {name}({', '.join(args)}):", f'    """{doc}"""']
    for s, e in subs:
        lines.append(f"    {s} = {printer.doprint(e)}")
    lines.append("    return (")
    for e in reduced:
        lines.append(f"        {printer.doprint(e)},")
    lines.append("    )")
    return "\n".join(lines) + "\n"


HEADER = '''"""The 3-D straight-legged walker's swing equations, generated by
tests/oracles/derive_walker3d.py (SymPy, Kane's method). Do not edit: re-run the
generator. Needs only math and numpy.

Internal state x (10): psi, phi, theta_st, theta_sw, their rates, x_C, y_C
(the stance disk centre along the slope). Parameters: a dict with the keys of
PARAMETERS (see `parameters`), or the tuple `pack(params)` returns.
"""

# ruff: noqa: E501
# fmt: off
from __future__ import annotations

import math

import numpy as np

PARAMETERS = {params!r}


def parameters(
    m=1.0, m_h=0.0, length=1.0, R=0.0, h=0.0, g=1.0, gamma=0.0, k=0.0, c=0.0, c_s=0.0,
    com=0.5, com_forward=0.0, com_outward=0.0, inertia=((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
):
    """A parameter dict; inertia: 3x3 about the right (stance) leg's centre of mass, leg frame."""
    i = np.asarray(inertia, dtype=float)
    return {{
        "m": m, "m_h": m_h, "length": length, "R": R, "h": h, "g": g, "gamma": gamma, "k": k, "c": c,
        "c_s": c_s, "com": com, "com_forward": com_forward, "com_outward": com_outward,
        "I_xx": i[0, 0], "I_yy": i[1, 1], "I_zz": i[2, 2], "I_xy": i[0, 1], "I_xz": i[0, 2], "I_yz": i[1, 2],
    }}


def pack(params):
    """The positional parameter tuple the generated functions take."""
    if isinstance(params, tuple):
        return params
    return tuple(float(params[name]) for name in PARAMETERS)


'''

FOOTER = '''

def rhs(x, params):
    """Time derivative of the 10-entry internal state."""
    p = pack(params)
    q = (x[0], x[1], x[2], x[3])
    w = (x[4], x[5], x[6], x[7])
    r = mass_and_force(*q, *w, *p)
    mass = np.array(r[:16]).reshape(4, 4)
    acc = np.linalg.solve(mass, np.array(r[16:20]))
    vc = centre_velocity(*q, *w, *p)
    return np.array([w[0], w[1], w[2], w[3], acc[0], acc[1], acc[2], acc[3], vc[0], vc[1]])


def energy(x, params):
    """Kinetic + potential (C at height R cos phi) + hip spring energy."""
    return total_energy(*(float(v) for v in x[:10]), *pack(params))[0]
'''


def main():
    t0 = time.perf_counter()
    mass, force, energy = derive()
    qa = [s.name for s in q] + [s.name for s in u]
    pa = [s.name for s in PARAMS]
    outputs = list(mass) + list(force)
    src = HEADER.format(params=tuple(pa))
    src += emit(
        "mass_and_force",
        outputs,
        qa + pa,
        "Row-major 4x4 mass matrix M (16 entries), then the forcing f (4): M u' = f.",
    )
    src += "\n\n" + emit(
        "centre_velocity",
        [v_c[0], v_c[1], v_c[2]],
        qa + pa,
        "The stance disk centre's velocity w_st x (R z'').",
    )
    src += "\n\n" + emit(
        "total_energy",
        [energy],
        qa + ["x_C", "y_C"] + pa,
        "Total mechanical energy.",
    )
    src += FOOTER
    OUT.write_text(src)
    print(f"wrote {OUT} ({len(src.splitlines())} lines) in {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
