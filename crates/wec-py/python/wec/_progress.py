"""Progress reporting: ``tqdm`` bars when tqdm is installed, else silence (or the user's
callable)."""
from __future__ import annotations

import contextlib
from typing import Any, Callable, Iterator, Optional, Union

Progress = Union[bool, Callable[..., None], None]


def _tqdm():
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    return tqdm


@contextlib.contextmanager
def optimisation_bar(progress: Progress) -> Iterator[Optional[Callable[[int, float, float], None]]]:
    """A callback ``(evaluation, parameter, value)`` for an optimisation of unknown length.

    ``progress`` callable: that callable. ``False``: none. ``True`` or ``None``: a tqdm bar,
    opened at the first evaluation (so a run without an optimisation shows nothing), when
    tqdm is installed.
    """
    if callable(progress):
        yield progress
        return
    tqdm = _tqdm() if progress is not False else None
    if tqdm is None:
        yield None
        return
    bar: Any = None

    def cb(count: int, g: float, p: float) -> None:
        nonlocal bar
        if bar is None:
            bar = tqdm(desc="optimising G", unit="run")
        bar.update(1)
        bar.set_postfix(G=f"{g:.4g}", P=f"{p:.4g} W")

    try:
        yield cb
    finally:
        if bar is not None:
            bar.close()


@contextlib.contextmanager
def cells_bar(progress: Progress, total: Optional[int]) -> Iterator[Optional[Callable[[int], None]]]:
    """A callback ``(cells done)`` for a sweep of ``total`` cells."""
    if callable(progress):
        yield progress
        return
    tqdm = _tqdm() if progress is not False else None
    if tqdm is None:
        yield None
        return
    bar = tqdm(total=total, desc="sea states", unit="cell")
    done = 0

    def cb(n: int) -> None:
        nonlocal done
        bar.update(n - done)
        done = n

    try:
        yield cb
    finally:
        bar.close()
