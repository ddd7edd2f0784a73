"""An output folder whose files are never half-written (the CLI's ``--out DIR``).

A run writes every file to a temporary name in the same folder, fsyncs it and renames it
into place (an atomic replace on POSIX), so each file a reader sees is either the old one
or the new one, complete. ``summary.json`` is written **last** and is the completion
marker: it records every other file of the run with its size and SHA-256. A reader can
therefore tell a finished run (``summary.json`` present, hashes match) from an
interrupted one (no ``summary.json``).

At the start of a run (:meth:`OutputFolder.begin`):

0. the run locks the folder (``fcntl.flock`` on ``.parastiff.lock``, held until
   :meth:`OutputFolder.finish` or :meth:`OutputFolder.release`, and by the operating system
   only while the process lives): a second run into the same folder meanwhile fails at once
   with :class:`OutputConflictError`, instead of both completing with a folder that mixes
   their files;
1. the files that look like ours (``produces``) must be accounted for — listed by the old
   ``summary.json`` or by the journal of an interrupted run — otherwise the run refuses
   with :class:`OutputConflictError` rather than overwrite or delete files it does not own;
2. a journal (``.parastiff-run.json``) records what this run may write, so a run killed
   now leaves files a later run recognises;
3. the old ``summary.json`` is removed (from here on the folder is "incomplete");
4. outputs of the earlier run that this run will not rewrite (e.g. PNGs under
   ``--no-figures``) and temporary files of killed runs are removed.

Example
-------
>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> out = OutputFolder(d, produces=("a.txt", "summary.json"), writes=("a.txt",), command="demo")
>>> out.begin()
>>> _ = out.write_text("a.txt", "hello\\n")
>>> s = out.finish({"answer": 42})
>>> sorted(p.name for p in d.iterdir())
['a.txt', 'summary.json']
>>> verify(d)
[]
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

__all__ = ["MARKER", "OutputConflictError", "OutputFolder", "verify"]

#: The completion marker, written last.
MARKER = "summary.json"
#: The journal of a run in progress (removed when the run completes).
JOURNAL = ".parastiff-run.json"
#: The lock file of a run in progress (empty; removed by the run that holds it).
LOCK = ".parastiff.lock"
_TMP_TAG = ".partial-"


class OutputConflictError(ValueError):
    """The output folder holds files with our names that no earlier run of ours accounts for."""


def _fsync_dir(folder: Path) -> None:
    # Makes the renames/unlinks themselves durable (POSIX); harmless where unsupported.
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _digest(path: Path) -> dict[str, Any]:
    h = hashlib.sha256()
    size = 0
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
            size += len(block)
    return {"bytes": size, "sha256": h.hexdigest()}


def _read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _tmp_name(name: str) -> str:
    # Same folder (so the rename is atomic), hidden, same suffix (savefig/savez go by it).
    p = Path(name)
    return f".{p.stem}{_TMP_TAG}{os.getpid()}{p.suffix}"


def write_file_atomic(final: Path, fn: Callable[[Path], Any]) -> Path:
    """Writes ``final`` by calling ``fn(temporary_path)`` (a hidden file beside it, with its
    suffix, so ``savefig`` picks the format), syncs it, then renames it over ``final``.

    On any failure (a full disk, Ctrl-C) the temporary file is removed and ``final`` is left
    as it was: an earlier good file is never replaced by a truncated one.
    """
    tmp = final.parent / _tmp_name(final.name)
    try:
        fn(tmp)
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    _fsync_dir(final.parent)
    return final


def _listed(doc: Any) -> set[str] | None:
    """Names a summary.json or journal accounts for; None if it is not one of ours."""
    if not isinstance(doc, dict):
        return None
    names: set[str] = set()
    outputs = doc.get("outputs")
    if isinstance(outputs, dict):
        names.update(str(k) for k in outputs)
    files = doc.get("files")
    if isinstance(files, list):
        names.update(str(f) for f in files)
    return names if names or "outputs" in doc or "files" in doc else None


class OutputFolder:
    """Writes one run's files into ``folder`` atomically, ``summary.json`` last.

    Parameters
    ----------
    folder : path
        The output folder (created if missing).
    produces : iterable of str
        Every file name this command can write (its namespace in the folder).
    writes : iterable of str
        The files this run will write (a subset of ``produces``, without ``summary.json``).
    command : str
        The command's name, recorded in ``summary.json``; a folder holding another command's
        completed outputs is refused.
    """

    def __init__(
        self, folder: str | Path, *, produces: Iterable[str], writes: Iterable[str], command: str
    ):
        self.folder = Path(folder)
        self.produces = tuple(dict.fromkeys(produces))
        self.writes = tuple(n for n in dict.fromkeys(writes) if n != MARKER)
        self.command = command
        unknown = set(self.writes) - set(self.produces)
        if unknown:
            raise ValueError(f"writes names outside produces: {sorted(unknown)}")
        self.records: dict[str, dict[str, Any]] = {}
        self._lock: int | None = None

    # ---- start of a run -----------------------------------------------------------
    def check(self) -> None:
        """Checks, changing nothing, that the run can write here: call it before computing.

        The folder (or, if it does not exist yet, its nearest existing parent, in which it
        will be created) must be a directory this process can create files in — tested by
        creating and removing a temporary file, not guessed from permission bits — and must
        hold no files with our names that no earlier run accounts for. Raises ``OSError``
        whose ``strerror`` names the folder and the reason, or :class:`OutputConflictError`.
        """
        where = self.folder
        while not where.exists() and where != where.parent:
            if where.is_symlink():  # a dangling link: mkdir would fail on it
                break
            where = where.parent
        try:
            if not where.is_dir():
                raise NotADirectoryError(errno.ENOTDIR, os.strerror(errno.ENOTDIR), str(where))
            with tempfile.TemporaryFile(dir=where, prefix=f".{_TMP_TAG.strip('.-')}-check-"):
                pass
        except OSError as e:
            reason = e.strerror or type(e).__name__
            at = f"{reason}" if where == self.folder else f"{where}: {reason}"
            raise OSError(
                e.errno,
                f"cannot write the output folder {self.folder} ({at}); checked before "
                "computing: nothing was computed or written",
            ) from None
        if self.folder.is_dir():
            self._foreign(self._known())
            self._acquire()  # another run writing here now: refused before computing too
            self.release()

    def _foreign(self, known: set[str]) -> None:
        present = {n for n in self.produces if (self.folder / n).exists()}
        foreign = sorted(present - known - {MARKER})
        if foreign:
            raise OutputConflictError(
                f"{self.folder} holds {', '.join(foreign)}, not listed by a summary.json of an "
                "earlier parastiff run: move them away or choose another output folder"
            )

    def begin(self) -> None:
        """Locks the folder, checks it, journals this run, removes the old marker and stale
        outputs. The caller must end the run with :meth:`finish` or :meth:`release`."""
        self.folder.mkdir(parents=True, exist_ok=True)
        self._acquire()
        try:
            self._begin_locked()
        except BaseException:
            self.release()
            raise

    def _acquire(self) -> None:
        """Takes the folder's lock, or raises :class:`OutputConflictError` if another run
        holds it. The lock file is removed by its holder on release, so a holder checks,
        once locked, that the path is still the file it locked (else it locked a removed
        one: it tries again)."""
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not POSIX: no lock, as before
            return
        path = self.folder / LOCK
        while True:
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                raise OutputConflictError(
                    f"another parastiff run is writing into {self.folder} now: wait for it to "
                    "end, or choose another output folder"
                ) from None
            try:
                same = os.path.samestat(os.fstat(fd), os.stat(path))
            except FileNotFoundError:
                same = False
            if same:
                self._lock = fd
                return
            os.close(fd)

    def release(self) -> None:
        """Ends the run's hold on the folder (its lock); idempotent. :meth:`finish` calls
        it; call it when a run stops early (an error after :meth:`begin`)."""
        if self._lock is None:
            return
        (self.folder / LOCK).unlink(missing_ok=True)  # before unlocking: see _acquire
        os.close(self._lock)
        self._lock = None

    def _begin_locked(self) -> None:
        known = self._known()
        present = {n for n in self.produces if (self.folder / n).exists()}
        self._foreign(known)
        self._write_atomic(
            JOURNAL,
            lambda p: p.write_text(
                json.dumps({"command": self.command, "files": sorted(known | set(self.writes))}),
                encoding="utf-8",
            ),
        )
        self._unlink(MARKER)
        for name in sorted((known & present) - set(self.writes) - {MARKER}):
            self._unlink(name)
        for p in self.folder.glob(f".*{_TMP_TAG}*"):
            p.unlink(missing_ok=True)
        _fsync_dir(self.folder)

    def _known(self) -> set[str]:
        """Names accounted for by the old summary.json and an interrupted run's journal."""
        known: set[str] = set()
        marker = self.folder / MARKER
        if marker.exists():
            doc = _read_json(marker)
            names = _listed(doc)
            if names is None:
                raise OutputConflictError(
                    f"{marker} is not a parastiff summary: move it away or choose another "
                    "output folder"
                )
            other = doc.get("command")
            if other is not None and other != self.command:
                raise OutputConflictError(
                    f"{self.folder} holds the outputs of `parastiff {other}`: choose another "
                    "output folder"
                )
            outside = sorted(names - set(self.produces))
            if outside:
                raise OutputConflictError(
                    f"{marker} lists files this command does not write ({', '.join(outside)}): "
                    "choose another output folder"
                )
            known |= names
        journal = _listed(_read_json(self.folder / JOURNAL))
        if journal is not None:
            known |= journal & set(self.produces)
        return known

    # ---- writing files ------------------------------------------------------------
    def write(self, name: str, fn: Callable[[Path], Any]) -> Path:
        """Writes ``name`` by calling ``fn(temporary_path)``, then renames it into place.

        The temporary path has ``name``'s suffix, so ``savefig``/``savez`` pick the format.
        """
        if name not in self.writes:
            raise ValueError(f"{name!r} is not among the files this run declared")
        path = self._write_atomic(name, fn)
        self.records[name] = _digest(path)
        return path

    def write_text(self, name: str, text: str) -> Path:
        """Writes ``text`` (UTF-8) as ``name``, atomically."""
        return self.write(name, lambda p: p.write_text(text, encoding="utf-8"))

    def _write_atomic(self, name: str, fn: Callable[[Path], Any]) -> Path:
        return write_file_atomic(self.folder / name, fn)

    def _unlink(self, name: str) -> None:
        (self.folder / name).unlink(missing_ok=True)

    # ---- end of a run -------------------------------------------------------------
    def finish(self, summary: dict[str, Any]) -> dict[str, Any]:
        """Writes ``summary.json`` (``summary`` plus the file records) last; ends the run.

        Every declared file must have been written. Returns the summary as written.
        """
        missing = [n for n in self.writes if n not in self.records]
        if missing:
            raise RuntimeError(f"run finished without writing {', '.join(missing)}")
        doc = {
            **summary,
            "command": self.command,
            "files": [*self.writes, MARKER],
            "outputs": {n: self.records[n] for n in self.writes},
        }
        text = json.dumps(doc, indent=2, allow_nan=False) + "\n"
        self._write_atomic(MARKER, lambda p: p.write_text(text, encoding="utf-8"))
        self._unlink(JOURNAL)
        _fsync_dir(self.folder)
        self.release()
        return doc


def verify(folder: str | Path) -> list[str]:
    """Problems with a completed output folder (``[]`` if consistent).

    Checks that ``summary.json`` exists and that every file it records exists with the
    recorded size and SHA-256.
    """
    folder = Path(folder)
    doc = _read_json(folder / MARKER)
    if not isinstance(doc, dict) or not isinstance(doc.get("outputs"), dict):
        return [f"{folder / MARKER} is missing or has no file records"]
    problems = []
    for name, rec in doc["outputs"].items():
        p = folder / name
        if not p.exists():
            problems.append(f"{name}: missing")
        elif _digest(p) != {"bytes": rec.get("bytes"), "sha256": rec.get("sha256")}:
            problems.append(f"{name}: size or SHA-256 differs from summary.json")
    return problems
