"""Atomic output folders: a failed or killed run never destroys an earlier good report.

Invariants (tested with kill -9 and concurrent writers in ``tests/test_output_safety.py``):

* a report folder is only ever a direct child of the results root, under a sanitised name;
* at every instant either the old or the new report is in place under its own name: the new
  folder is written beside it and swapped in with one ``renameat2(RENAME_EXCHANGE)`` on Linux
  (where that call is missing, two renames; the old folder is kept until the second succeeded);
* writers of the same name are serialised by an advisory lock file, so interleaved runs queue
  instead of failing; temporaries left by a killed writer are removed by the next writer of
  that name (it holds the lock, so no live writer owns them).
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import errno
import fcntl
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from ..naming import safe_name

def inside(root: Path, name: str) -> Path:
    """``root / safe_name(name)``, checked to resolve to a direct child of ``root``."""
    root = Path(root)
    target = root / safe_name(name)
    if target.resolve().parent != root.resolve():
        raise ValueError(f"report folder {target} would not be inside {root}")
    return target


def check_writable(root: Path) -> None:
    """Fail before any computation when the results root cannot take a report (OSError with reason)."""
    root = Path(root)
    if root.exists() and not root.is_dir():
        raise OSError(errno.ENOTDIR, "exists and is not a folder", str(root))
    root.mkdir(parents=True, exist_ok=True)
    probe = tempfile.mkdtemp(prefix=".probe-", dir=root)
    os.rmdir(probe)


_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _libc():
    try:
        lib = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        fn = lib.renameat2
    except (OSError, AttributeError):
        return None
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    fn.restype = ctypes.c_int
    return fn


_renameat2 = _libc()


def exchange(a: Path, b: Path) -> bool:
    """Atomically swap two existing paths; False where the system has no such call."""
    if _renameat2 is None:
        return False
    rc = _renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE)
    if rc == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        return False
    raise OSError(err, os.strerror(err), str(a))


@contextlib.contextmanager
def locked(target: Path) -> Iterator[None]:
    """Hold ``.NAME.lock`` beside ``target`` (blocking: a second writer waits its turn)."""
    lock = target.parent / f".{target.name}.lock"
    fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)


def clean_stale(target: Path) -> list[Path]:
    """Remove temporaries of ``target`` left by killed writers (call while holding the lock)."""
    removed = []
    for p in target.parent.glob(f".tmp-{target.name}-*"):
        shutil.rmtree(p, ignore_errors=True)
        removed.append(p)
    for p in target.parent.glob(f".old-{target.name}-*"):
        if target.exists():
            shutil.rmtree(p, ignore_errors=True)
        else:  # killed between the two renames of the fallback: the old report comes back
            p.rename(target)
        removed.append(p)
    return removed


@contextlib.contextmanager
def atomic_directory(target: Path) -> Iterator[Path]:
    """Yield a temporary folder beside ``target``; on success it replaces ``target`` atomically.

    If the body raises (or the process dies), ``target`` is left exactly as it was.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    with locked(target):
        clean_stale(target)
        tmp = Path(tempfile.mkdtemp(prefix=f".tmp-{target.name}-", dir=target.parent))
        tmp.chmod(0o755)  # mkdtemp makes it private; a report folder is for everyone to read
        try:
            yield tmp
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        if not target.exists():
            tmp.rename(target)
            return
        if exchange(tmp, target):
            shutil.rmtree(tmp, ignore_errors=True)  # tmp now holds the old report
            return
        old = tmp.with_name(tmp.name.replace(".tmp-", ".old-", 1))
        target.rename(old)
        tmp.rename(target)
        shutil.rmtree(old, ignore_errors=True)
