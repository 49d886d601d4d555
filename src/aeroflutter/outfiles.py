"""Output files, written one way: atomically, and never over a file this tool did not write.

Every figure, CSV, report and JSON file goes through :func:`write_with` (or its shortcuts
:func:`write_text`):

- the content is written to a temporary file in the destination's directory, flushed to
  disk, then moved over the destination with ``os.replace`` (atomic on POSIX and Windows);
  an error or Ctrl-C before that removes the temporary file and leaves the destination as it
  was, so no truncated file is ever left behind;
- each directory written to keeps a record, :data:`RECORD` (``{"files": {name: sha256}}``),
  of the files written there. An existing destination is replaced only when the record shows
  this tool wrote it and it is unchanged since (its hash matches); any other existing file
  is refused with :class:`OverwriteError` unless overwriting is allowed (``--force`` on the
  command line, :func:`overwrite_policy`). A report folder therefore lists what it holds.

The library's default allows overwriting (a Python caller chose the path); the command line
runs every command under ``overwrite_policy(force=args.force)``.
"""
from __future__ import annotations

import contextlib
import contextvars
import hashlib
import json
import os
import secrets
from pathlib import Path

__all__ = ["RECORD", "OverwriteError", "overwrite_policy", "write_with", "write_text",
           "replace_bytes", "written_files", "check_destination", "check_folder",
           "file_sha256"]

#: the record of the files written in a directory
RECORD = ".aeroflutter-written.json"

_FORCE = contextvars.ContextVar("aeroflutter_overwrite_force", default=True)


class OverwriteError(FileExistsError):
    """The destination exists and was not written by this tool (or was changed since)."""


@contextlib.contextmanager
def overwrite_policy(force: bool):
    """Within the block, replace files this tool did not write only if ``force``."""
    token = _FORCE.set(bool(force))
    try:
        yield
    finally:
        _FORCE.reset(token)


def file_sha256(path) -> str:
    """SHA-256 (hex) of the file at ``path``, read in 1 MiB blocks."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def written_files(directory) -> dict:
    """{file name: sha256} of the files this tool recorded writing in ``directory`` ({} when
    it has no record, or an unreadable one)."""
    try:
        data = json.loads((Path(directory) / RECORD).read_text())
    except (OSError, ValueError):
        return {}
    files = data.get("files") if isinstance(data, dict) else None
    return {str(k): str(v) for k, v in files.items()} if isinstance(files, dict) else {}


def _check_overwrite(path: Path) -> None:
    if not path.exists() or _FORCE.get():
        return
    if path.is_dir():
        raise OverwriteError(f"`{path}` is a directory, not a file to write")
    if written_files(path.parent).get(path.name) == file_sha256(path):
        return
    raise OverwriteError(f"`{path}` exists and was not written by aeroflutter (or was "
                         "changed since): pass --force to replace it, or choose another name")


def check_destination(path) -> None:
    """Before any work: refuse (:class:`OverwriteError`) a destination that is an existing
    file this tool did not write, unless overwriting is allowed."""
    _check_overwrite(Path(path).expanduser())


def check_folder(directory) -> None:
    """Before any work: a report folder must be new, empty, or one this tool wrote into (it
    holds :data:`RECORD`), unless overwriting is allowed."""
    directory = Path(directory).expanduser()
    if _FORCE.get() or not directory.exists():
        return
    if not directory.is_dir():
        raise OverwriteError(f"`{directory}` exists and is not a directory")
    if any(directory.iterdir()) and not (directory / RECORD).is_file():
        raise OverwriteError(f"`{directory}` holds files aeroflutter did not write (no "
                             f"{RECORD}): pass --force to write into it, or choose another "
                             "folder")


def _new_temporary(path: Path) -> Path:
    """A new empty file ``.<name>.<random><suffix>`` next to ``path``, created with mode
    0o666 less the process umask, applied by the system as for any new file (``mkstemp``
    would give 0o600, and reading the umask means setting it: not thread-safe)."""
    for _ in range(100):
        tmp = path.parent / f".{path.name}.{secrets.token_hex(6)}{path.suffix}"
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        return tmp
    raise FileExistsError(f"no free temporary name next to `{path}`")


def _replace_atomically(path: Path, fill) -> None:
    """``fill(temporary path)`` then ``os.replace`` onto ``path``; the temporary file keeps
    ``path``'s suffix (matplotlib picks the format from it)."""
    tmp = _new_temporary(path)
    try:
        fill(tmp)
        with tmp.open("rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:       # an error or Ctrl-C: nothing half-written is left
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def replace_bytes(path, data: bytes) -> None:
    """Replace ``path`` by ``data`` atomically (temporary file, fsync, rename), with no record
    and no overwrite check: for files a caller manages itself (the sweep store's chunks, its
    own record and the final sorted file)."""
    _replace_atomically(Path(path), lambda tmp: tmp.write_bytes(data))


def _record(path: Path) -> None:
    files = written_files(path.parent)
    files[path.name] = file_sha256(path)
    text = json.dumps({"files": dict(sorted(files.items()))}, indent=2) + "\n"
    _replace_atomically(path.parent / RECORD, lambda tmp: tmp.write_text(text))


def write_with(path, fill) -> Path:
    """Write ``path`` through ``fill(temporary_path)`` (which must create that file), then
    move it into place atomically and record it; the parent directory is created. Raises
    :class:`OverwriteError` for an existing file this tool did not write (unless allowed)."""
    path = Path(path)
    if path.name in ("", ".", "..") or path.name == RECORD:
        raise ValueError(f"`{path}` is not a file name to write")
    path.parent.mkdir(parents=True, exist_ok=True)
    _check_overwrite(path)
    _replace_atomically(path, fill)
    _record(path)
    return path


def write_text(path, text: str) -> Path:
    """:func:`write_with` for a text file (UTF-8)."""
    return write_with(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))
