"""Progress reports for long calls (``bifurcation_diagram``, ``basin``, the CLI).

Every long call takes ``progress=``:

- ``None`` (the default): a tqdm bar on stderr when stderr is a terminal,
  shown only once the call has run for ``AUTO_DELAY`` seconds; silent when
  stderr is not a terminal (a log file, a batch job, a test);
- ``False``: silent;
- ``True``: a tqdm bar on stderr when stderr is a terminal, otherwise (a log
  file, a batch job, a notebook's captured stream) one plain line per update,
  ``label: done/total unit (pct%) elapsed s``;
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

#: seconds a call runs before the default (``progress=None``) bar appears
AUTO_DELAY = 2.0


class LineProgress:
    """One plain line per update on a stream, at most one per ``every`` percent.

    Plus the last. Lines read ``label: done/total unit (pct%) elapsed s``.

    Parameters
    ----------
    label : str
        What is running.
    stream : file-like, optional
        Where to write (default: stderr).
    every : float, optional
        Percent between lines.
    unit : str, optional
        What ``done`` and ``total`` count.
    """

    def __init__(self, label: str, stream: Any = None, every: float = 5.0, unit: str = "") -> None:
        self.label = label
        self.stream = stream
        self.every = every
        self.unit = unit
        self.t0 = time.perf_counter()
        self._last = -1.0

    def __call__(self, done: int, total: int) -> None:
        pct = 100.0 * done / total if total else 100.0
        if pct < 100.0 and pct - self._last < self.every:
            return
        if pct >= 100.0 and self._last >= 100.0:
            return  # the end, once
        self._last = pct
        dt = time.perf_counter() - self.t0
        stream = self.stream if self.stream is not None else sys.stderr
        unit = f" {self.unit}" if self.unit else ""
        print(
            f"{self.label}: {done}/{total}{unit} ({pct:.1f}%) {dt:.1f} s", file=stream, flush=True
        )


class TqdmProgress:
    """A tqdm bar fed by ``(done, total)`` updates; closes itself at the end.

    Parameters
    ----------
    label : str
        The bar's description.
    delay : float, optional
        Seconds before the bar appears.
    unit : str, optional
        What ``done`` and ``total`` count.
    """

    def __init__(self, label: str, delay: float = 0.0, unit: str = "it") -> None:
        self.label = label
        self.delay = delay
        self.unit = unit
        self.t0 = time.perf_counter()
        self._bar: Any = None
        self._done = 0
        self._closed = False

    def __call__(self, done: int, total: int) -> None:
        if self._closed:
            return
        if self._bar is None:
            from tqdm.auto import tqdm

            # the bar's clock starts with the call, not with its first update
            wait = max(0.0, self.delay - (time.perf_counter() - self.t0))
            self._bar = tqdm(
                total=total,
                desc=self.label,
                file=sys.stderr,
                leave=True,
                delay=wait,
                unit=self.unit,
            )
            self._bar.start_t = self.t0
        self._bar.update(done - self._done)
        self._done = done
        if done >= total:
            self._bar.close()
            self._closed = True


def _tty() -> bool:
    try:
        return bool(sys.stderr.isatty())
    except (AttributeError, ValueError):
        return False


def _has_tqdm() -> bool:
    try:
        import tqdm  # noqa: F401
    except ImportError:
        return False
    return True


def resolve(progress: Any, label: str, unit: str = "") -> Progress | None:
    """The reporter for a ``progress=`` argument (see the module docstring).

    Parameters
    ----------
    progress : None, bool or callable
        The argument: None (a bar on a terminal after ``AUTO_DELAY`` s), False,
        True, or a callable ``progress(done, total)``.
    label : str
        What is running.
    unit : str, optional
        What ``done`` and ``total`` count.

    Returns
    -------
    callable or None
        A callable ``(done, total) -> None``, or None for silence.

    Raises
    ------
    ValueError
        ``progress``: none of those.
    """
    if progress is False:
        return None
    if progress is None:
        if _tty() and _has_tqdm():
            return TqdmProgress(label, delay=AUTO_DELAY, unit=unit or "it")
        return None
    if progress is True:
        if _tty() and _has_tqdm():
            return TqdmProgress(label, unit=unit or "it")
        return LineProgress(label, unit=unit)
    if callable(progress):
        return progress  # type: ignore[no-any-return]
    raise ValueError(
        f"progress: must be None, True or a callable progress(done, total), got {progress!r}"
    )
