"""Progress reports for long calls (``bifurcation_diagram``, ``basin``, the CLI).

Every long call takes ``progress=``:

- ``None`` or ``False`` (the default): silent;
- ``True``: a tqdm bar on stderr when stderr is a terminal, otherwise (a log
  file, a batch job, a notebook's captured stream) one plain line per update,
  ``label: done/total (pct%) elapsed s``;
- a callable ``progress(done, total)``: called after each group of work with
  the number of items done (parameter values, grid cells) and the total, and
  once more with ``done == total`` at the end. Use it to drive your own bar
  or to log.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from typing import Any

Progress = Callable[[int, int], None]


class LineProgress:
    """One plain line per update on a stream (stderr by default), at most one
    per ``every`` percent, plus the last."""

    def __init__(self, label: str, stream: Any = None, every: float = 5.0) -> None:
        self.label = label
        self.stream = stream
        self.every = every
        self.t0 = time.perf_counter()
        self._last = -1.0

    def __call__(self, done: int, total: int) -> None:
        pct = 100.0 * done / total if total else 100.0
        if pct < 100.0 and pct - self._last < self.every:
            return
        self._last = pct
        dt = time.perf_counter() - self.t0
        stream = self.stream if self.stream is not None else sys.stderr
        print(f"{self.label}: {done}/{total} ({pct:.1f}%) {dt:.1f} s", file=stream, flush=True)


class TqdmProgress:
    """A tqdm bar fed by ``(done, total)`` updates; closes itself at the end."""

    def __init__(self, label: str) -> None:
        self.label = label
        self._bar: Any = None
        self._done = 0

    def __call__(self, done: int, total: int) -> None:
        if self._bar is None:
            from tqdm.auto import tqdm

            self._bar = tqdm(total=total, desc=self.label, file=sys.stderr, leave=True)
        self._bar.update(done - self._done)
        self._done = done
        if done >= total:
            self._bar.close()


def _tty() -> bool:
    try:
        return bool(sys.stderr.isatty())
    except (AttributeError, ValueError):
        return False


def resolve(progress: Any, label: str) -> Progress | None:
    """The reporter for a ``progress=`` argument (see the module docstring)."""
    if progress is None or progress is False:
        return None
    if progress is True:
        if _tty():
            try:
                import tqdm  # noqa: F401
            except ImportError:
                return LineProgress(label)
            return TqdmProgress(label)
        return LineProgress(label)
    if callable(progress):
        return progress  # type: ignore[no-any-return]
    raise ValueError(
        f"progress: must be None, True or a callable progress(done, total), got {progress!r}"
    )
