"""Compiled kernels (aeroflutter.kernels): both paths give the same results, the kernel_cache, the
fallback to CasADi's virtual machine.

The compiled path needs a C compiler: under CI (``.ci/run`` installs gcc) its absence fails
these tests instead of skipping them.

Tolerance of the "same results" tests: the compiled C and the virtual machine evaluate the
same expression graph in the same order, with the same libm, and the kernels are built with
``-ffp-contract=off`` (no fused multiply-add), so every evaluation rounds the same way and the
results are expected to agree bit for bit. The assertions allow 1e-12 relative (a few
hundred ulps) so that they do not depend on that: a compiler that reassociated would move a
Newton root by (condition number) x eps, far below 1e-12 for these well-conditioned roots,
while a wrong kernel (another function, a lost output) would be off by O(1).
"""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import casadi as ca
import numpy as np

from aeroflutter.cli.output import read_csv
import pytest

from aeroflutter import kernels
from aeroflutter.casadi_buffers import BufferedFunction
from conftest import needs_cc

REL = 1e-12


def _toy(name="toy_fJ", k=1.0):
    x, p = ca.SX.sym("x", 3), ca.SX.sym("p", 2)
    f = ca.vertcat(ca.sin(x[0]) * p[0] + x[1] ** 2, ca.exp(-x[2]) * p[1] + k, x[0] * x[1] * x[2])
    return ca.Function(name, [x, p], [f, ca.densify(ca.jacobian(f, x))], ["x", "p"], ["f", "J"])


def _run(code, env_extra, cwd):
    env = {**os.environ, **env_extra}
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, env=env, cwd=cwd, timeout=300)


# -- the option --------------------------------------------------------------------------------
def test_kernel_option_is_checked_and_defaults_to_auto(monkeypatch):
    monkeypatch.delenv(kernels.ENV_KERNEL, raising=False)
    assert kernels.check_kernel() == "auto"
    monkeypatch.setenv(kernels.ENV_KERNEL, "vm")
    assert kernels.check_kernel() == "vm"
    assert kernels.check_kernel("compiled") == "compiled"
    with pytest.raises(ValueError, match="`kernel` must be one of auto, compiled, vm"):
        kernels.check_kernel("fast")
    monkeypatch.setenv(kernels.ENV_KERNEL, "gpu")
    with pytest.raises(ValueError, match="`AEROFLUTTER_KERNEL` must be one of"):
        kernels.check_kernel()
    from aeroflutter import System
    with pytest.raises(ValueError, match="`kernel` must be one of"):
        System("pitchplunge", preset="hodges-pierce", kernel="jit")


def test_vm_path_is_the_function_itself(kernel_cache):
    f = _toy()
    assert kernels.kernel_function(f, "vm") is f
    assert not kernel_cache.exists()


# -- the cache -----------------------------------------------------------------------------
@needs_cc
def test_compiled_equals_vm_and_is_cached(kernel_cache, monkeypatch):
    f = _toy()
    g = kernels.kernel_function(f, "compiled")
    assert kernels.is_compiled(g) and not kernels.is_compiled(f)
    assert list(g.name_in()) == ["x", "p"] and list(g.name_out()) == ["f", "J"]
    x, p = np.array([0.3, -1.2, 0.7]), np.array([2.0, 0.5])
    for a, b in zip(BufferedFunction(f, "vm")(x, p), BufferedFunction(g, "vm")(x, p)):
        np.testing.assert_allclose(b, a, rtol=REL, atol=0)
    libs = sorted(kernel_cache.glob("*.so"))
    assert len(libs) == 1 and libs[0].name.startswith("toy_fJ-")
    assert not list(kernel_cache.glob(".build-*"))            # the build directory is removed
    # a second process (here: an empty in-process table) loads the entry without compiling
    monkeypatch.setattr(kernels, "_LOADED", {})

    def no_build(*args):
        raise AssertionError("recompiled a cached kernel")
    monkeypatch.setattr(kernels, "_build", no_build)
    assert kernels.is_compiled(kernels.kernel_function(_toy(), "compiled"))
    # another function (other source) is another entry
    monkeypatch.undo()
    monkeypatch.setenv(kernels.ENV_CACHE, str(kernel_cache))
    kernels.kernel_function(_toy(k=2.0), "compiled")
    assert len(list(kernel_cache.glob("*.so"))) == 2


@needs_cc
def test_a_second_call_does_not_generate_the_c_code_again(kernel_cache, monkeypatch):
    """The C source of a function is generated and hashed once per function object: a
    second call (e.g. every ``ThreeDof.state_matrices``) only looks the kernel up."""
    calls = []
    source = kernels._source
    monkeypatch.setattr(kernels, "_source", lambda fun: calls.append(fun.name()) or source(fun))
    f = _toy()
    g = kernels.kernel_function(f, "compiled")
    assert kernels.is_compiled(g) and calls == ["toy_fJ"]
    assert kernels.kernel_function(f, "compiled") is g
    assert kernels.kernel_function(f, "auto") is g
    assert calls == ["toy_fJ"]
    # another object with the same source: generated once more, the same loaded kernel
    assert kernels.kernel_function(_toy(), "compiled") is g and len(calls) == 2
    # the model whose sweeps call it at every use
    from aeroflutter.models.threedof.model import ThreeDof, ThreeDofParameters
    m = ThreeDof(ThreeDofParameters.seed_baseline(), kernel="compiled")
    m.state_matrices([10.0, 20.0])
    before = len(calls)
    A = m.state_matrices([10.0, 20.0])
    assert len(calls) == before and np.isfinite(A).all()


@needs_cc
@pytest.mark.parametrize("damage", ["truncate", "garbage", "digest"])
def test_corrupt_entry_is_removed_and_rebuilt(kernel_cache, monkeypatch, capsys, damage):
    # the entry is built by another process: this one must not have the library mapped
    # while the test damages the file in place (that would crash it, as it would any
    # process using a library overwritten under it; the cache itself never writes in place)
    built = _run("""
        import sys; sys.path.insert(0, %r)
        from test_kernels import _toy
        from aeroflutter import kernels
        assert kernels.is_compiled(kernels.kernel_function(_toy(), "compiled"))
    """ % os.path.dirname(__file__), {kernels.ENV_CACHE: str(kernel_cache)}, kernel_cache.parent)
    assert built.returncode == 0, built.stderr
    f = _toy()
    so = next(kernel_cache.glob("*.so"))
    meta = so.with_suffix(".sha256")
    if damage == "truncate":
        so.write_bytes(so.read_bytes()[:1000])
    elif damage == "garbage":
        so.write_bytes(b"\x7fELF not a library")
    else:
        meta.write_text("0" * 64 + "\n")
    monkeypatch.setattr(kernels, "_LOADED", {})
    capsys.readouterr()
    g = kernels.kernel_function(_toy(), "compiled")
    err = capsys.readouterr().err.splitlines()
    corrupt = [line for line in err if "corrupt kernel cache entry" in line]
    assert len(corrupt) == 1 and so.name in corrupt[0]
    assert len(err) == 2 and err[1].startswith("aeroflutter: compiling CasADi kernels")
    assert kernels.is_compiled(g)
    assert kernels._valid(so, meta)
    x, p = np.array([0.1, 0.2, 0.3]), np.array([1.0, -1.0])
    np.testing.assert_allclose(np.asarray(g(x, p)[1]), np.asarray(f(x, p)[1]), rtol=REL, atol=0)


@needs_cc
def test_two_processes_compiling_at_once_give_one_valid_entry(tmp_path):
    code = """
        import sys, time
        import casadi as ca, numpy as np
        from aeroflutter import kernels
        x = ca.SX.sym("x", 40)
        f = ca.Function("race_fJ", [x], [ca.jacobian(ca.cumsum(ca.sin(x) * ca.exp(x)), x)])
        g = kernels.kernel_function(f, "compiled")
        assert kernels.is_compiled(g), "not compiled"
        v = np.linspace(0, 1, 40)
        assert np.array_equal(np.asarray(g(v)), np.asarray(f(v)))
        print("ok")
    """
    env = {kernels.ENV_CACHE: str(tmp_path / "k")}
    procs = [subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], env={
        **os.environ, **env}, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for _ in range(2)]
    outs = [p.communicate(timeout=300) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode == 0 and out.strip() == "ok", err
        assert "corrupt" not in err
    libs = list((tmp_path / "k").glob("*.so"))
    assert len(libs) == 1
    assert kernels._valid(libs[0], libs[0].with_suffix(".sha256"))
    assert not list((tmp_path / "k").glob(".build-*"))


# -- the fallback ----------------------------------------------------------------------------
def test_no_compiler_falls_back_to_the_vm_with_one_notice(tmp_path):
    code = """
        import casadi as ca, numpy as np
        from aeroflutter import kernels, System
        x = ca.SX.sym("x", 2)
        f = ca.Function("fb", [x], [ca.sin(x)])
        g = kernels.kernel_function(f, "auto")
        assert g is f
        s = System("pitchplunge", preset="hodges-pierce", kernel="auto")
        ev = s.eigenvalues(U=1.0)
        ref = System("pitchplunge", preset="hodges-pierce", kernel="vm").eigenvalues(U=1.0)
        assert np.array_equal(ev, ref)
        assert not kernels.is_compiled(s._fJ.fun)
        print("ok")
    """
    res = _run(code, {"CC": "/nonexistent/cc", kernels.ENV_CACHE: str(tmp_path / "k"),
                      kernels.ENV_KERNEL: "auto"}, tmp_path)
    assert res.returncode == 0 and res.stdout.strip() == "ok", res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert lines[0].startswith("aeroflutter: no C compiler (`/nonexistent/cc`) found: CasADi "
                               "functions run on its virtual machine")
    assert not (tmp_path / "k").exists()


def test_compiled_without_a_compiler_is_an_error_naming_it(kernel_cache, monkeypatch, capsys):
    monkeypatch.setenv("CC", "/nonexistent/cc")
    with pytest.raises(kernels.KernelError, match=r"kernel=compiled: no C compiler "
                                                  r"\(`/nonexistent/cc`\) found"):
        kernels.kernel_function(_toy(), "compiled")
    from aeroflutter import System
    s = System("pitchplunge", preset="hodges-pierce", kernel="compiled")
    with pytest.raises(kernels.KernelError, match="under kernel=auto: CasADi functions run on its virtual machine"):
        s.rhs(np.zeros(s.n))
    assert capsys.readouterr().err == ""
    # the command line: one line, exit 1 (a computation that cannot run as asked)
    res = _run("""
        import sys
        from aeroflutter.cli import main
        sys.exit(main(["eigenvalues", "pitchplunge", "--preset", "hodges-pierce", "--param",
                       "U", "--range", "0.1", "2", "--kernel", "compiled"]))
    """, {"CC": "/nonexistent/cc", kernels.ENV_CACHE: str(kernel_cache)}, kernel_cache.parent)
    assert res.returncode == 1, res.stderr
    assert res.stderr.strip().count("\n") == 0
    assert res.stderr.startswith("aeroflutter: error: kernel=compiled: no C compiler")


def test_compile_failure_falls_back_to_the_vm_with_one_notice(tmp_path, kernel_cache, capsys,
                                                              monkeypatch):
    broken = tmp_path / "brokencc"
    broken.write_text("#!/bin/sh\nif [ \"$1\" = --version ]; then echo 'brokencc 1.0'; "
                      "exit 0; fi\necho 'brokencc: internal error' >&2\nexit 3\n")
    broken.chmod(0o755)
    monkeypatch.setenv("CC", str(broken))
    f, h = _toy(), _toy("other", 3.0)
    assert kernels.kernel_function(f, "auto") is f
    assert kernels.kernel_function(h, "auto") is h
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2, err
    assert err[0].startswith("aeroflutter: compiling CasADi kernels with brokencc")
    assert "compiling `toy_fJ` failed (brokencc exit 3: brokencc: internal error)" in err[1]
    assert not list(kernel_cache.glob("*.so")) and not list(kernel_cache.glob(".build-*"))
    with pytest.raises(kernels.KernelError, match="compiling `toy_fJ` failed"):
        kernels.kernel_function(f, "compiled")


def test_a_library_with_an_unresolved_symbol_is_a_build_failure_not_a_dead_process(
        kernel_cache, capsys):
    # CasADi's C calls erfinv, which libm does not define: the library links (a shared
    # library may leave symbols unresolved) but cannot be bound; loaded lazily, the process
    # would end at the first call with "symbol lookup error"
    x = ca.SX.sym("x")
    f = ca.Function("toy_erfinv", [x], [ca.erfinv(x)])
    assert kernels.kernel_function(f, "auto") is f       # the VM, after a notice
    err = capsys.readouterr().err
    assert "toy_erfinv" in err and "does not load" in err, err
    # erfinv(0.5) = 0.4769362762044699; CasADi's own erfinv is good to about 3e-11
    assert float(f(0.5)) == pytest.approx(0.4769362762044699, rel=1e-9)
    with pytest.raises(kernels.KernelError, match="toy_erfinv.*under kernel=auto"):
        kernels.kernel_function(f, "compiled")


# -- the same results on both paths -----------------------------------------------------------
def _close(a, b, rel=REL):
    """Equal to ``rel`` relative (absolute below 1); NaN (no value) on both sides or none."""
    a, b = np.asarray(a, dtype=complex), np.asarray(b, dtype=complex)
    assert a.shape == b.shape
    nan = np.isnan(a)
    assert np.array_equal(nan, np.isnan(b)), (a, b)
    assert np.all(np.abs(a - b)[~nan] <= rel * np.maximum(np.abs(a), 1.0)[~nan]), (a, b)


@needs_cc
def test_hopf_point_of_model_b_is_the_same_on_both_paths():
    from aeroflutter import LB16
    from aeroflutter.models.lb16.hopf import find_hopf_points

    out = {}
    for kernel in ("vm", "compiled"):
        model = LB16.from_spec(10, 0.3, 0.6, 20, kernel=kernel)
        res = find_hopf_points(model, "simplified", (1.0, 5000.0), lyapunov=True, fast=True)
        out[kernel] = res
        assert res.flutter.kind == "hopf" and res.flutter.point.status == "converged"
    from aeroflutter.models.lb16.branch import LB16Hopf
    st = LB16Hopf(LB16.from_spec(10, 0.3, 0.6, 20, kernel="compiled"), "simplified")._st
    assert kernels.is_compiled(st.fast_step().fun)
    assert kernels.is_compiled(st.problem(tuple(out["compiled"].flutter.switches))._lin.fun)
    a, b = out["vm"].flutter, out["compiled"].flutter
    _close(a.mu, b.mu)
    _close(a.point.omega, b.point.omega)
    _close(a.point.x, b.point.x)
    _close(a.l1, b.l1, 1e-9)     # from third derivatives, summed: a looser 1e-9
    assert a.iterations == b.iterations


@needs_cc
def test_threedof_flutter_boundary_and_sweep_are_the_same_on_both_paths():
    from aeroflutter import System

    scans, sweeps = {}, {}
    for kernel in ("vm", "compiled"):
        s = System("threedof", preset="seed-baseline", kernel=kernel)
        scans[kernel] = s.scan("v", 0, 100)
        sweeps[kernel] = s.sweep("v", 0, 100, 201)
        assert kernels.is_compiled(s._fJ.fun) == (kernel == "compiled")
    a, b = scans["vm"], scans["compiled"]
    assert sorted(e.kind for e in a.events) == ["hopf", "real"]
    assert [e.kind for e in a.events] == [e.kind for e in b.events]
    for ea, eb in zip(a.events, b.events):
        assert ea.kind == eb.kind and ea.status == eb.status == "converged"
        _close(ea.value, eb.value)
        _close(ea.frequency, eb.frequency)
    _close(sweeps["vm"].eigenvalues, sweeps["compiled"].eigenvalues)
    # the damped model's flutter onset is a Hopf point located by Newton (augmented system)
    hopf = {}
    for kernel in ("vm", "compiled"):
        s = System("threedof", preset="seed-baseline", values={"c_alpha": 0.01, "c_h": 0.5},
                   kernel=kernel)
        ev = next(e for e in s.scan("v", 0, 100).events if e.kind == "hopf")
        hopf[kernel] = s.hopf_point(ev, "v")
    assert hopf["vm"].status == hopf["compiled"].status == "converged"
    _close(hopf["vm"].parameters["v"], hopf["compiled"].parameters["v"])
    _close(hopf["vm"].omega, hopf["compiled"].omega)


@needs_cc
def test_cli_kernel_flag_gives_the_same_table(tmp_path):
    base = [sys.executable, "-m", "aeroflutter.cli", "eigenvalues", "threedof", "--preset",
            "seed-baseline", "--param", "v", "--range", "0", "100", "--points", "41", "--csv"]
    outs = {}
    for kernel in ("vm", "compiled"):
        path = tmp_path / f"{kernel}.csv"
        res = subprocess.run(base + [str(path), "--kernel", kernel], capture_output=True,
                             text=True, timeout=300)
        assert res.returncode == 0, res.stderr
        _head, rows = read_csv(path)        # the commented header block, then the table
        outs[kernel] = np.array([[float(v) for k, v in r.items()
                                  if k not in ("status", "missing")] for r in rows])
    np.testing.assert_allclose(outs["compiled"], outs["vm"], rtol=REL, atol=REL)
    bad = subprocess.run(base[:-1] + ["--kernel", "gpu"], capture_output=True, text=True,
                         timeout=300)
    assert bad.returncode == 2 and bad.stderr.strip().count("\n") == 0
    assert "--kernel" in bad.stderr


# -- the build lock where flock is not supported (NFS) ------------------------------------
def _no_flock(monkeypatch, code):
    def flock(fh, op):
        raise OSError(code, os.strerror(code))
    monkeypatch.setattr(kernels.fcntl, "flock", flock)


@needs_cc
@pytest.mark.parametrize("code", ["ENOLCK", "EOPNOTSUPP"])
def test_build_without_flock_uses_an_exclusive_lock_file(kernel_cache, monkeypatch, code):
    """flock raising ENOLCK (NFS without a lock daemon) or EOPNOTSUPP: the build still
    compiles, under the O_EXCL lock file, which it removes."""
    import errno
    _no_flock(monkeypatch, getattr(errno, code))
    taken = []
    real_lock = kernels._lock

    def spy(fh, path):
        held = real_lock(fh, path)
        taken.append((held, held.exists()))
        return held
    monkeypatch.setattr(kernels, "_lock", spy)
    g = kernels.kernel_function(_toy(), "compiled")
    assert kernels.is_compiled(g) and len(taken) == 1
    held, existed = taken[0]
    assert held.name.endswith(".lock.excl") and existed      # the O_EXCL file was the lock
    assert len(list(kernel_cache.glob("*.so"))) == 1 and not list(kernel_cache.glob("*.excl"))


def test_exclusive_lock_file_waits_for_its_holder_and_breaks_a_dead_ones(tmp_path,
                                                                         monkeypatch):
    import errno
    import socket
    import threading
    import time
    _no_flock(monkeypatch, errno.ENOLCK)
    path = tmp_path / "f.lock"
    excl = tmp_path / "f.lock.excl"
    # held by a live process of this host (this one): the waiter waits until it is released
    excl.write_text(f"{socket.gethostname()} {os.getpid()}\n")
    released = []

    def release():
        time.sleep(0.3)
        released.append(time.monotonic())
        excl.unlink()
    th = threading.Thread(target=release)
    th.start()
    with open(path, "a") as fh:
        held = kernels._lock(fh, path)
        got = time.monotonic()
        th.join()
        assert released and got >= released[0] and held == excl and excl.exists()
        kernels._unlock(fh, held)
    assert not excl.exists()
    # held by a process that no longer exists: broken at once
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    excl.write_text(f"{socket.gethostname()} {dead}\n")
    monkeypatch.setattr(kernels, "_NOTICED", set())
    with open(path, "a") as fh:
        t0 = time.monotonic()
        held = kernels._lock(fh, path)
        assert time.monotonic() - t0 < 5 and excl.read_text().split()[1] == str(os.getpid())
        kernels._unlock(fh, held)
    # held by another host, older than the stale timeout: broken by age; younger: waited for
    excl.write_text("elsewhere.example 1\n")
    old = time.time() - kernels.STALE_LOCK_SECONDS - 10
    os.utime(excl, (old, old))
    with open(path, "a") as fh:
        held = kernels._lock(fh, path)
        assert excl.read_text().split()[1] == str(os.getpid())
        kernels._unlock(fh, held)
    excl.write_text("elsewhere.example 1\n")
    monkeypatch.setattr(kernels, "STALE_LOCK_SECONDS", 0.5)
    with open(path, "a") as fh:
        t0 = time.monotonic()
        held = kernels._lock(fh, path)
        assert time.monotonic() - t0 >= 0.4
        kernels._unlock(fh, held)


def test_other_flock_errors_are_not_taken_for_a_missing_lock_service(tmp_path, monkeypatch):
    import errno
    _no_flock(monkeypatch, errno.EBADF)
    path = tmp_path / "f.lock"
    with open(path, "a") as fh, pytest.raises(OSError):
        kernels._lock(fh, path)
    assert not (tmp_path / "f.lock.excl").exists()


def test_exclusive_lock_file_that_cannot_be_written_is_removed(tmp_path, monkeypatch):
    """Writing the owner into the O_EXCL lock fails (a full cache): a build error, and no
    ownerless lock left behind for the next builder to wait on."""
    import errno
    _no_flock(monkeypatch, errno.ENOLCK)
    real_write = os.write

    def write(fd, data):
        if data.endswith(f" {os.getpid()}\n".encode()):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_write(fd, data)
    monkeypatch.setattr(kernels.os, "write", write)
    path = tmp_path / "f.lock"
    with open(path, "a") as fh, pytest.raises(kernels._BuildError, match="cannot lock"):
        kernels._lock(fh, path)
    assert not (tmp_path / "f.lock.excl").exists()
