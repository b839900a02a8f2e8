"""Units: a model's unit system and the units of every result field."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .models import Model


def model_units(model: Model | None) -> dict[str, str]:
    """The unit system of a model.

    Parameters
    ----------
    model : Model or None
        The walker (``None``: nondimensional).

    Returns
    -------
    dict of str to str
        ``system`` ("SI" when ``gravity() != 1``, else "nondimensional") and
        the units of time, length, energy, angle, torque, momentum and angular
        impulse (``sqrt(l/g)``, ``l``, ``M g l``, ... or s, m, J, ...).
    """
    si = model is not None and model.gravity() != 1.0
    if si:
        return {
            "system": "SI",
            "time": "s",
            "length": "m",
            "energy": "J",
            "angle": "rad",
            "torque": "N m",
            "momentum": "N s",
            "angular_impulse": "N m s",
        }
    # l: leg length (spoke length for the rimless wheel), M: hip (total) mass
    return {
        "system": "nondimensional",
        "time": "sqrt(l/g)",
        "length": "l",
        "energy": "M g l",
        "angle": "rad",
        "torque": "M g l",
        "momentum": "M sqrt(g l)",
        "angular_impulse": "M l sqrt(g l)",
    }


#: the unit of each kind of parameter (``params.QUANTITIES``) as model
#: files write it, per unit system (counts and switches have none)
_QUANTITY_UNITS = {
    "SI": {
        "angle": "rad",
        "length": "m",
        "mass": "kg",
        "acceleration": "m/s^2",
        "stiffness": "N m per rad",
        "damping": "N m s per rad",
        "momentum": "N s",
        "inertia": "kg m^2",
    },
    "nondimensional": {
        "angle": "rad",
        "length": "l",
        "mass": "M",
        "acceleration": "g (1: nondimensional)",
        "stiffness": "M g l per rad",
        "damping": "M g l sqrt(l/g) per rad",
        "momentum": "M sqrt(g l)",
        "inertia": "M l^2",
    },
}


def quantity_unit(quantity: str, model: Model | None) -> str:
    """The unit of a kind of parameter in ``model``'s unit system, as text.

    Parameters
    ----------
    quantity : str
        One of ``passivewalk.params.QUANTITIES`` (``"length"``, ...).
    model : Model or None
        The walker (``None``: nondimensional).

    Returns
    -------
    str
        ``"m"``, ``"M g l per rad"``, ...; ``""`` for a count or a switch.
    """
    return _QUANTITY_UNITS[model_units(model)["system"]].get(quantity, "")


_STATE = "section state ({names}): rad and rad/{time}"


_POINTS = "independent section coordinates ({section}): rad and rad/{time}"


_JACOBIAN = (
    "d state after / d state before ({names}): 1 for an angle by an angle or a rate by a "
    "rate, {time} for an angle by a rate, 1/{time} for a rate by an angle"
)


_SECTION_JACOBIAN = (
    "the same in the independent section coordinates ({section}): 1, {time} or 1/{time}"
)


FIELD_UNITS: dict[str, dict[str, str]] = {
    "Gait": {
        "state": _STATE,
        "period": "{time}",
        "step_periods": "{time}",
        "eigenvalues": "1 (complex, full stride-map Jacobian)",
        "section_eigenvalues": "1 (complex, in the independent coordinates)",
        "step_length": "{length}",
        "speed": "{length}/{time}",
        "collision_loss": "{energy} per step",
        "heelstrike_loss": "{energy} per step",
        "kneestrike_loss": "{energy} per step",
        "cost_of_transport": "1",
        "min_foot_clearance": "{length}",
        "min_knee_torque": "{torque} (torque)",
        "heelstrike_impulse": "{momentum} (along the slope, normal to it)",
        "knee_impulse": "{angular_impulse} (angular impulse)",
        "jacobian": _JACOBIAN,
        "section_jacobian": _SECTION_JACOBIAN,
        "residual": "the section state's units (norm of the fixed-point residual)",
        "cycle_states": _STATE,
    },
    "Branch": {
        "values": "the parameter's unit",
        "states": _STATE,
        "periods": "{time}",
        "eigenvalues": "1 (complex, section eigenvalues per point)",
    },
    "BifurcationPoint": {"value": "the parameter's unit", "state": _STATE},
    "Diagram": {"values": "the parameter's unit", "points": _STATE, "fell_at": "stride (-1: none)"},
    "Basin": {"x": "the first axis' unit", "y": "the second axis' unit", "strides": "stride"},
    "PoincareSection": {"states": _STATE, "points": _POINTS, "fell_at": "stride (-1: none)"},
    "Lyapunov": {"exponents": "1/stride"},
    "Trajectory": {
        "times": "{time}",
        "states": "internal state ({internal}): angles in rad, rates in rad/{time}{positions}",
        "event_times": "{time}",
        "event_ids": "index into model.event_names",
        "section_states": _STATE,
        "periods": "{time}",
    },
    "Step": {
        "state": _STATE,
        "before_impact": _STATE,
        "period": "{time}",
        "jacobian": _JACOBIAN,
        "period_gradient": "d period / d state: {time}/rad by an angle, {time}^2/rad by a rate",
    },
    "Strides": {"states": _STATE, "periods": "{time}"},
    "HeelstrikeReport": {
        "impulse": "{momentum} (linear impulse)",
        "stance_knee_impulse": "{angular_impulse} (angular impulse)",
        "swing_knee_impulse": "{angular_impulse} (angular impulse)",
        "takeoff_speed": "{length}/{time}",
        "kinetic_before": "{energy}",
        "kinetic_after": "{energy}",
    },
    "GaitScaling": {
        "slopes": "rad",
        "step_length": "{length}",
        "speed": "{length}/{time}",
        "stance_angle": "rad",
        "power": "{energy}/{time}",
        "cost_of_transport": "1",
    },
    "Crossover": {
        "slopes": "rad",
        "step_length": "{length}",
        "local_exponent": "1 (d log step length / d log slope)",
        "linear_prefactor": "{length}/rad",
        "cube_root_prefactor": "{length}/rad^(1/3)",
        "estimate": "rad",
        "computed": "rad",
    },
    "BoxCounting": {
        "sizes": "the points' units",
        "counts": "boxes",
        "fit_range": "the points' units",
        "dimension": "1",
    },
    "ControlledWalk": {"points": _POINTS, "states": _STATE, "inputs": "the control's unit"},
    "ParameterStudy": {
        "values": "the parameter's unit",
        "periods": "{time}",
        "states": _STATE,
        "eigenvalues": "1 (complex, section eigenvalues per point)",
        "z1": "1",
        "z2": "1",
        "stability_ratio": "1",
    },
    "StableGaitSearch": {
        "lows": "the parameters' units",
        "highs": "the parameters' units",
        "samples": "the parameters' units",
        "max_abs_eigenvalue": "1",
        "eigenvalues": "1 (complex, section eigenvalues per sample)",
        "states": _STATE,
    },
    "StabilityOptimum": {
        "max_abs_eigenvalue": "1",
        "gradient": "1 per the parameters' units",
    },
}
FIELD_UNITS["BifurcationPoint"]["eigenvalues"] = "1 (complex, section eigenvalues)"


def _units_for(kind: str, model: Model | None) -> dict[str, str]:
    u = model_units(model)
    sub = {
        "time": u["time"],
        "length": u["length"],
        "energy": u["energy"],
        "torque": u["torque"],
        "momentum": u["momentum"],
        "angular_impulse": u["angular_impulse"],
        "names": ", ".join(model.state_names) if model is not None else "",
        "section": ", ".join(model.section_names) if model is not None else "",
        "internal": ", ".join(model.internal_names) if model is not None else "",
        "positions": (
            f", positions in {u['length']}"
            if model is not None and "stance_disk_x" in model.internal_names
            else ""
        ),
    }
    return {k: val.format(**sub) for k, val in FIELD_UNITS.get(kind, {}).items()}


def gait_units(model: Model | None) -> dict[str, str]:
    """The units of a Gait's fields, as ``save`` writes them.

    Parameters
    ----------
    model : Model or None
        The walker.

    Returns
    -------
    dict of str to str
        Field name to unit, from ``FIELD_UNITS["Gait"]`` in the model's unit
        system.
    """
    return _units_for("Gait", model)
