"""Progress display on stderr (tqdm), silenced by ``--quiet``."""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import TypeVar

from tqdm import tqdm

T = TypeVar("T")


@dataclass(frozen=True)
class RunOptions:
    """How a run behaves, not what it computes: passed down to every long step."""

    quiet: bool = False
    processes: int = 1
    allow_outside_paths: bool = False  # input files outside the problem's folder tree (CLI flag)


def _bars_off(options: RunOptions) -> bool:
    # Bars only on a terminal: in a log file or a CI capture they are carriage-return noise.
    return options.quiet or not getattr(sys.stderr, "isatty", lambda: False)()


def progress(iterable: Iterable[T], desc: str, options: RunOptions, total: int | None = None) -> Iterator[T]:
    """Iterate with a progress bar on stderr unless ``options.quiet`` or stderr is not a terminal."""
    yield from tqdm(iterable, desc=desc, total=total, disable=_bars_off(options), file=sys.stderr, leave=False)


def status(message: str, options: RunOptions) -> None:
    """One line of progress on stderr unless quiet (through tqdm, so an open bar is not broken)."""
    if not options.quiet:
        tqdm.write(message, file=sys.stderr)
