"""Compiled kernels: a CasADi function as C compiled by the system compiler, cached per user.

``kernel_function(fun, kernel)`` returns ``fun`` itself (CasADi's virtual machine) or an
equivalent ``ca.external`` loaded from a shared library built from CasADi's C code
generation (``ca.CodeGenerator``) by the system C compiler, ``$CC`` or ``cc``, with
:data:`CFLAGS`. The path is chosen by ``kernel``:

* ``"vm"``: CasADi's virtual machine;
* ``"auto"`` (default): the compiled library (built on first use) where it can be had. Where
  no compiler exists, the code cannot be generated or the compilation fails, the function runs
  on the virtual machine (the same results to rounding) after a one-line notice on stderr,
  once per process and cause: never a wrong result;
* ``"compiled"``: the compiled library or a :class:`KernelError` naming why it cannot be had
  (for CI and for timings, where a silent fallback would hide what is measured).

``kernel=None`` reads the environment variable ``AEROFLUTTER_KERNEL`` (default ``auto``).

A function's C code is generated and hashed once per function object; a second call looks the
loaded kernel up by that digest. :func:`compiled_library` is the same machinery for any C
source: the compiled Newton driver (:mod:`aeroflutter.newton_driver`) goes through it too.

The cache lives in ``$AEROFLUTTER_CACHE`` or ``$XDG_CACHE_HOME/aeroflutter/kernels`` (else
``~/.cache/aeroflutter/kernels``), outside the repository. An entry is keyed by the SHA-256 of
the generated C source, the CasADi version, the compiler's identity (``cc --version``) and the
flags; it is ``<name>-<key>.so`` with ``<name>-<key>.sha256`` (the digest of the library).
Several processes may compile at once: the build holds an exclusive lock on
``<name>-<key>.lock`` (``flock``, or an O_EXCL lock file where the file system has
none, e.g. NFS without a lock daemon: :func:`_lock`), compiles into a temporary file in
the cache directory and moves the library and then its digest into place with
``os.replace``, so a half-written library is never loaded. An entry whose library does not
match its digest (a truncated or overwritten file) or that ``ca.external`` cannot load is
removed and rebuilt, with a one-line notice.
"""
from __future__ import annotations

import ctypes
import errno
import fcntl
import hashlib
import os
import shlex
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import weakref
from pathlib import Path

import casadi as ca

from .outfiles import file_sha256

#: the kernel paths
KERNELS = ("auto", "compiled", "vm")
#: environment variable choosing the default path
ENV_KERNEL = "AEROFLUTTER_KERNEL"
#: environment variable overriding the cache directory
ENV_CACHE = "AEROFLUTTER_CACHE"
#: compiler flags (part of the cache key). -O1: the straight-line code CasADi generates runs
#: as fast as at -O2 (the lb16 augmented Hopf Jacobian: 24 us either way, against 83 us on
#: the virtual machine) and compiles in 2/3 of the time (4.8 s against 7.4 s);
#: -ffp-contract=off: no fused multiply-adds, so each operation rounds as on the virtual
#: machine
CFLAGS = ("-O1", "-ffp-contract=off", "-shared", "-fPIC")

#: the comment CasADi's C code opens its declarations of external functions with
_EXTERNAL_MARK = "/* External functions */"

_LOADED: dict = {}          # cache key -> loaded ca.external (one load per process)
_NOTICED: set = set()       # causes already announced on stderr
_COMPILER: dict = {}        # $CC value -> (argv, identity) or None
_DIGESTS = weakref.WeakKeyDictionary()  # function -> digest of its C source (None: external)
_SOURCES: dict = {}         # id of a loaded kernel -> (kernel, the function it was built from)


class KernelError(RuntimeError):
    """``kernel="compiled"`` was asked for and cannot be had (no compiler, no C code for the
    function, a failed build); ``kernel="auto"`` falls back to the virtual machine instead."""


def check_kernel(kernel=None) -> str:
    """The kernel path: ``kernel`` if given, else ``$AEROFLUTTER_KERNEL``, else ``auto``;
    ValueError naming it when it is not one of :data:`KERNELS`."""
    source = "kernel"
    if kernel is None:
        kernel, source = os.environ.get(ENV_KERNEL) or "auto", ENV_KERNEL
    if kernel not in KERNELS:
        raise ValueError(f"`{source}` must be one of {', '.join(KERNELS)}, got {kernel!r}")
    return kernel


def cache_dir() -> Path:
    """The per-user directory of compiled kernels (see the module docstring)."""
    if os.environ.get(ENV_CACHE):
        return Path(os.environ[ENV_CACHE])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "aeroflutter" / "kernels"


def notice(cause: str, message: str) -> None:
    """One line on stderr, the first time ``cause`` occurs in this process."""
    if cause not in _NOTICED:
        _NOTICED.add(cause)
        print(f"aeroflutter: {message}", file=sys.stderr, flush=True)


def compiler():
    """(argv, identity) of the C compiler (``$CC`` or ``cc``), or None when there is none;
    the identity is the first line of ``--version``."""
    cc = os.environ.get("CC") or "cc"
    if cc not in _COMPILER:
        argv = shlex.split(cc)
        found = shutil.which(argv[0]) if argv else None
        ident = None
        if found:
            try:
                out = subprocess.run([found, *argv[1:], "--version"], capture_output=True,
                                     text=True, timeout=30)
                if out.returncode == 0:
                    ident = (out.stdout.strip().splitlines() or [found])[0]
            except (OSError, subprocess.SubprocessError):
                ident = None
        _COMPILER[cc] = ([found, *argv[1:]], ident) if ident else None
    return _COMPILER[cc]


def is_compiled(fun: ca.Function) -> bool:
    """Whether ``fun`` is a compiled kernel (a loaded shared library)."""
    return fun.class_name() == "GenericExternal" or fun.is_a("External")


def kernel_function(fun: ca.Function, kernel=None) -> ca.Function:
    """``fun`` on the chosen path: itself (``vm``) or its compiled kernel (``compiled``, or
    ``auto`` where it can be had: else the virtual machine, with a notice).

    The C code of ``fun`` is generated and hashed once per function object (a second call
    with the same object looks its kernel up without generating it again)."""
    kernel = check_kernel(kernel)
    if kernel == "vm" or is_compiled(fun):
        return fun
    if compiler() is not None:
        try:
            digest, text = _source_digest(fun)
        except RuntimeError as exc:
            return _fallback(kernel, fun, f"codegen-{fun.name()}",
                             f"no C code for `{fun.name()}` "
                             f"({str(exc).strip().splitlines()[-1][:120]})",
                             "it runs on CasADi's virtual machine")
        if digest is None:
            return fun          # it calls compiled kernels already (e.g. the map of one)
    else:
        digest = text = ""
    out = compiled_library(fun.name(), digest, lambda: text or _source(fun),
                           lambda so: _load(fun, so), kernel, fun,
                           "CasADi functions that fail to compile run on its virtual machine")
    if out is not fun:
        _SOURCES[id(out)] = (out, fun)
    return out


def source_function(fun: ca.Function) -> ca.Function:
    """The function a compiled kernel of :func:`kernel_function` was built from (its C is
    generated from that function's algorithm), else ``fun`` itself."""
    got = _SOURCES.get(id(fun))
    return got[1] if got is not None and got[0] is fun else fun


def compiled_library(name: str, digest: str, source, load, kernel: str, fallback,
                     then: str, cflags: tuple = CFLAGS):
    """What ``load(path)`` makes of the shared library built from C source ``source()``
    (digest ``digest``: its SHA-256, the cache key with the CasADi version, the compiler
    and ``cflags``, by default :data:`CFLAGS`), from this process's loaded libraries, the
    cache or a fresh build.

    ``load`` returns None when the library is not what it should be (the entry is then
    rebuilt). Where the library cannot be had (no compiler, a failed build), ``kernel="auto"``
    gives ``fallback`` after a one-line notice (ending with ``then``: what runs instead) and
    ``kernel="compiled"`` raises :class:`KernelError`. Every compiled artefact of the
    package (each CasADi kernel, the Newton driver of :mod:`aeroflutter.newton_driver`)
    goes through here: one cache, one lock, one digest check.
    """
    cc = compiler()
    if cc is None:
        cc_name = os.environ.get("CC") or "cc"
        return _fallback(kernel, fallback, "no-compiler", f"no C compiler (`{cc_name}`) found",
                         "CasADi functions run on its virtual machine (kernel=vm); install "
                         "gcc for compiled kernels")
    key = hashlib.sha256("\0".join((digest, ca.__version__, cc[1], " ".join(cflags)))
                         .encode()).hexdigest()[:32]
    if key in _LOADED:
        return _LOADED[key]
    try:
        out = _load_or_build(name, source, load, key, cc[0], cflags)
    except _BuildError as exc:
        return _fallback(kernel, fallback, f"compile-failed-{then}",
                         f"compiling `{name}` failed ({exc})", then)
    _LOADED[key] = out
    return out


def _fallback(kernel, value, cause, why, then):
    """``value`` after a notice (``auto``), or KernelError (``compiled``)."""
    if kernel == "compiled":
        raise KernelError(f"kernel=compiled: {why} (under kernel=auto: {then})")
    notice(cause, f"{why}: {then}")
    return value


class _BuildError(RuntimeError):
    pass


def _source(fun: ca.Function) -> str:
    gen = ca.CodeGenerator(f"{fun.name()}.c", {"with_header": False})
    gen.add(fun)
    return gen.dump()


def _source_digest(fun: ca.Function):
    """(SHA-256 of ``fun``'s C source or None when it calls compiled kernels already, the
    source when it was generated by this call else ""): the source is generated once per
    function object; RuntimeError when CasADi cannot generate C for it."""
    try:
        return _DIGESTS[fun], ""
    except (KeyError, TypeError):   # TypeError: not weakly referenceable (no memo)
        pass
    source = _source(fun)
    digest = None if _EXTERNAL_MARK in source else _digest_of(source)
    try:
        _DIGESTS[fun] = digest
    except TypeError:           # not weakly referenceable: no memo
        pass
    return digest, source


def _digest_of(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def _valid(so: Path, meta: Path) -> bool:
    try:
        return meta.read_text().strip() == file_sha256(so)
    except OSError:
        return False


def _load(fun: ca.Function, so: Path):
    """The external of ``so`` with ``fun``'s signature, or None if it cannot be loaded.

    The library is first opened with every symbol resolved at once (ctypes' RTLD_NOW): a
    function CasADi's C calls but no library defines (e.g. ``erfinv``, which libm lacks) is
    then an OSError here, where ``ca.external``'s lazy binding would end the process at the
    first call ("symbol lookup error")."""
    try:
        ctypes.CDLL(str(so))
        ext = ca.external(fun.name(), str(so))
    except (OSError, RuntimeError):
        return None
    same = (ext.n_in() == fun.n_in() and ext.n_out() == fun.n_out()
            and all(ext.sparsity_in(i) == fun.sparsity_in(i) for i in range(fun.n_in()))
            and all(ext.sparsity_out(i) == fun.sparsity_out(i) for i in range(fun.n_out())))
    return ext if same else None


def _load_or_build(name: str, source, load, key: str, cc: list, cflags: tuple):
    root = cache_dir()
    try:
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise _BuildError(f"cannot create the cache {root}: {exc.strerror}") from None
    stem = f"{name}-{key}"
    so, meta, lock = root / f"{stem}.so", root / f"{stem}.sha256", root / f"{stem}.lock"
    if _valid(so, meta):
        ext = load(so)
        if ext is not None:
            return ext
    with open(lock, "a") as fh:
        held = _lock(fh, lock)              # one builder at a time; the others wait here
        try:
            if so.exists() or meta.exists():
                if _valid(so, meta):        # built by another process meanwhile
                    ext = load(so)
                    if ext is not None:
                        return ext
                notice(f"corrupt-{stem}", f"corrupt kernel cache entry {so.name} removed "
                                          f"and rebuilt")
                for p in (so, meta):
                    p.unlink(missing_ok=True)
            notice("compiling", f"compiling CasADi kernels with {Path(cc[0]).name} (first use; "
                                f"cached in {root})")
            _build(source(), so, meta, cc, root, cflags)
            ext = load(so)
            if ext is None:
                raise _BuildError(f"the library {so.name} just built does not load")
            return ext
        finally:
            _unlock(fh, held)


#: errors of ``flock`` that mean "no lock service here" (NFS without lockd, some FUSE and
#: network file systems), not "the lock is taken": then an O_EXCL lock file is used
_NO_FLOCK = frozenset(getattr(errno, n) for n in ("ENOLCK", "EOPNOTSUPP", "ENOTSUP", "ENOSYS")
                      if hasattr(errno, n))
#: age [s] after which an O_EXCL lock file is taken for the leftover of a killed builder and
#: broken: far longer than any build (model B's largest kernel: about 5 s, a minute on a
#: loaded machine)
STALE_LOCK_SECONDS = 600.0


def _lock(fh, path: Path):
    """Hold the exclusive build lock of ``path`` (``fh`` open on it); returns what
    :func:`_unlock` releases.

    ``fcntl.flock`` where the file system supports it (released by the kernel even when the
    holder is killed). Where it raises one of :data:`_NO_FLOCK` (e.g. ENOLCK on an NFS home
    directory without a lock daemon), the lock is the file ``<path>.excl`` created with
    O_CREAT | O_EXCL (atomic on local file systems and NFSv3+), holding the owner's host and
    pid; a waiter polls for it and breaks it when its owner is a process of this host that no
    longer exists, or when it is older than :data:`STALE_LOCK_SECONDS` (a killed builder's
    on another host). A lock broken in a race costs at worst a duplicate build, never a wrong
    library: every build goes to its own temporary directory and is moved into place
    atomically, and a library is loaded only when it matches its digest.
    An O_EXCL lock that cannot be created or written (a read-only or full cache) is a
    :class:`_BuildError`, and leaves no lock file behind."""
    try:
        fcntl.flock(fh, fcntl.LOCK_EX)
        return None
    except OSError as exc:
        if exc.errno not in _NO_FLOCK:
            raise
    excl = path.with_name(path.name + ".excl")
    owner = f"{socket.gethostname()} {os.getpid()}\n".encode()
    while True:
        try:
            fd = os.open(excl, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            try:
                age = time.time() - excl.stat().st_mtime
            except FileNotFoundError:
                continue                    # released meanwhile: try again at once
            old, gone = age > STALE_LOCK_SECONDS, _owner_gone(excl)
            if old or gone:
                why = "its owner process is gone" if gone else \
                    f"older than {STALE_LOCK_SECONDS:.0f} s"
                notice(f"stale-{excl.name}", f"stale kernel cache lock {excl.name} "
                                             f"({age:.0f} s old, {why}) broken")
                excl.unlink(missing_ok=True)
                continue
            time.sleep(0.05)
            continue
        except OSError as exc:
            raise _BuildError(f"cannot lock the cache entry {excl.name}: "
                              f"{exc.strerror}") from None
        try:
            os.write(fd, owner)
        except OSError as exc:              # e.g. ENOSPC: no ownerless lock left behind
            os.close(fd)
            excl.unlink(missing_ok=True)
            raise _BuildError(f"cannot lock the cache entry {excl.name}: "
                              f"{exc.strerror}") from None
        os.close(fd)
        return excl


def _owner_gone(excl: Path) -> bool:
    """Whether the O_EXCL lock ``excl`` was taken by a process of this host that no longer
    exists (a lock of another host is only broken by age)."""
    try:
        host, pid = excl.read_text().split()
        pid = int(pid)
    except (OSError, ValueError):
        return False                        # being written, or gone: not judged here
    if host != socket.gethostname():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:                         # alive, another user's
        return False
    return False


def _unlock(fh, held) -> None:
    """Release what :func:`_lock` returned."""
    if held is None:
        fcntl.flock(fh, fcntl.LOCK_UN)
    else:
        held.unlink(missing_ok=True)


def _build(source: str, so: Path, meta: Path, cc: list, root: Path, cflags: tuple) -> None:
    with tempfile.TemporaryDirectory(dir=root, prefix=".build-") as tmp:
        c_file, lib = Path(tmp) / f"{so.stem}.c", Path(tmp) / so.name
        c_file.write_text(source)
        try:
            res = subprocess.run([*cc, *cflags, "-o", str(lib), str(c_file), "-lm"],
                                 capture_output=True, text=True)
        except OSError as exc:
            raise _BuildError(f"{cc[0]}: {exc.strerror}") from None
        if res.returncode != 0 or not lib.exists():
            last = (res.stderr.strip().splitlines() or ["no output"])[-1][:160]
            raise _BuildError(f"{Path(cc[0]).name} exit {res.returncode}: {last}")
        digest = file_sha256(lib)
        tmp_meta = Path(tmp) / meta.name
        tmp_meta.write_text(digest + "\n")
        os.replace(lib, so)                 # atomic within the cache directory
        os.replace(tmp_meta, meta)
