"""Piecewise-constant state over data time: a value applies to the samples at and after its
stamp, whatever order the values arrive in.

Stamps are integer nanoseconds of data time (a message's header stamp), so that ordering
and window boundaries never depend on float rounding.
"""

from __future__ import annotations

import bisect
from collections.abc import Iterator
from typing import Generic, TypeVar

T = TypeVar('T')

NEVER = -(2 ** 63)          # [ns] before every stamp: the watermark of a stream not yet seen


class Timeline(Generic[T]):
    """Values keyed by stamp [ns]; ``at(t)`` is the value of the latest stamp <= t.

    ``initial`` applies before the first stamp. ``watermark`` is the latest stamp received
    (how far the stream is known). Values older than :meth:`forget` are dropped, keeping
    the one in force.
    """

    def __init__(self, initial: T | None = None):
        self.initial = initial
        self.stamps: list[int] = []
        self.values: list[T] = []
        self.watermark = NEVER
        self.count = 0                 # values received

    def __len__(self) -> int:
        return len(self.stamps)

    @property
    def seen(self) -> bool:
        return self.count > 0

    def add(self, stamp: int, value: T) -> None:
        """Insert ``value`` at ``stamp``; a second value at the same stamp replaces it."""
        i = bisect.bisect_right(self.stamps, stamp)
        if i and self.stamps[i - 1] == stamp:
            self.values[i - 1] = value
        else:
            self.stamps.insert(i, stamp)
            self.values.insert(i, value)
        self.watermark = max(self.watermark, stamp)
        self.count += 1

    def at(self, stamp: int) -> T | None:
        i = bisect.bisect_right(self.stamps, stamp)
        return self.values[i - 1] if i else self.initial

    def between(self, after: int, until: int) -> Iterator[tuple[int, T]]:
        """(stamp, value) with after < stamp <= until, in stamp order."""
        i = bisect.bisect_right(self.stamps, after)
        j = bisect.bisect_right(self.stamps, until)
        return zip(self.stamps[i:j], self.values[i:j], strict=True)

    def latest(self) -> T | None:
        return self.values[-1] if self.values else self.initial

    def forget(self, before: int) -> None:
        """Drop values stamped before ``before`` except the one in force at it."""
        i = bisect.bisect_right(self.stamps, before) - 1
        if i > 0:
            self.initial = self.values[i - 1]
            del self.stamps[:i], self.values[:i]

    def restart(self) -> None:
        """A new time base (clock jump): the latest value becomes the initial one."""
        self.initial = self.latest()
        self.stamps.clear()
        self.values.clear()
        self.watermark = NEVER
