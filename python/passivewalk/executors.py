"""Running chunks of work on an executor: a ``concurrent.futures`` Executor,
a ``dask.distributed`` Client, or here."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any


def run_chunks(
    executor: Any,
    fn: Callable[..., Any],
    chunks: Sequence[tuple[Any, ...]],
    describe: Callable[[int], str],
    done: Callable[[int], None] | None = None,
) -> list[Any]:
    """``fn(*args)`` for every chunk, on ``executor`` (a concurrent.futures
    Executor or a dask.distributed Client) or here when it is None; results in
    order. A chunk that fails raises RuntimeError saying what it held."""
    if executor is None:
        out = []
        for i, args in enumerate(chunks):
            out.append(fn(*args))
            if done is not None:
                done(i)
        return out
    if not hasattr(executor, "submit"):
        raise ValueError(
            f"executor: must be a concurrent.futures.Executor or a dask Client, got {type(executor).__name__}"
        )
    futures = [executor.submit(fn, *args) for args in chunks]
    out = []
    for i, f in enumerate(futures):
        try:
            out.append(f.result())
        except Exception as exc:
            for g in futures[i + 1 :]:
                cancel = getattr(g, "cancel", None)
                if cancel is not None:
                    cancel()
            raise RuntimeError(f"a chunk failed on a worker ({describe(i)}): {exc!r}") from exc
        if done is not None:
            done(i)
    return out
