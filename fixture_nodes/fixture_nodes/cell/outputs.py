"""An output directory held by one run at a time: ``fixture-cell demo`` twice at once on
the same ``--out`` must not delete each other's outputs. The lock is an exclusive
``flock`` on ``DIR/.fixture-cell.lock`` (released by the kernel when the process ends,
however it ends); a second run gets :class:`OutputBusy`, one line naming the directory
and the process that holds it."""

from __future__ import annotations

import fcntl
import os
import pathlib

LOCK_NAME = '.fixture-cell.lock'


class OutputBusy(RuntimeError):
    """The output directory is held by another run."""


class OutputLock:
    """Hold ``directory`` (created if needed; OSError when it cannot be) until
    :meth:`release`; a context manager."""

    def __init__(self, directory: str | os.PathLike):
        self.directory = pathlib.Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        path = self.directory / LOCK_NAME
        self._file = open(path, 'a+')      # noqa: SIM115 - held until release()
        try:
            fcntl.flock(self._file, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._file.seek(0)
            holder = self._file.read().strip() or 'unknown'
            self._file.close()
            raise OutputBusy(f'{self.directory}: in use by another run (pid {holder}); wait '
                             f'for it or give another output directory (--out)') from None
        self._file.seek(0)
        self._file.truncate()
        self._file.write(str(os.getpid()))
        self._file.flush()

    def release(self) -> None:
        if not self._file.closed:
            fcntl.flock(self._file, fcntl.LOCK_UN)
            self._file.close()

    def __enter__(self) -> OutputLock:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()
