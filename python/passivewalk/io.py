"""Results that describe themselves: saving, loading and tabulating.

One name for four modules: ``passivewalk.files`` (``save``, ``load``, the
self-describing document), ``passivewalk.units`` (unit systems and field
units), ``passivewalk.registry`` (models to and from descriptions) and
``passivewalk.tables`` (DataFrames and HTML). See ``passivewalk.files`` for the
formats.
"""

from __future__ import annotations

from .files import CODES as CODES
from .files import FORMAT as FORMAT
from .files import FORMAT_VERSION as FORMAT_VERSION
from .files import _result_types as _result_types
from .files import describe as describe
from .files import header as header
from .files import json_safe as json_safe
from .files import load as load
from .files import read_description as read_description
from .files import save as save
from .registry import MODEL_KINDS as MODEL_KINDS
from .registry import model_from_dict as model_from_dict
from .registry import model_to_dict as model_to_dict
from .tables import html_summary as html_summary
from .tables import to_dataframe as to_dataframe
from .units import FIELD_UNITS as FIELD_UNITS
from .units import _units_for as _units_for
from .units import gait_units as gait_units
from .units import model_units as model_units

__all__ = [
    "CODES",
    "FIELD_UNITS",
    "FORMAT",
    "FORMAT_VERSION",
    "MODEL_KINDS",
    "describe",
    "gait_units",
    "header",
    "html_summary",
    "json_safe",
    "load",
    "model_from_dict",
    "model_to_dict",
    "model_units",
    "read_description",
    "save",
    "to_dataframe",
]
