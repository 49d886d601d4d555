"""Shared fixtures. The SymPy derivation is built once per session (a few seconds)."""
from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # `derivations` is a top-level folder of the checkout
    sys.path.insert(0, str(ROOT))
TESTS = Path(__file__).resolve().parent
if str(TESTS) not in sys.path:
    sys.path.insert(0, str(TESTS))

IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")


def _have_cc() -> bool:
    from aeroflutter import kernels

    return kernels.compiler() is not None


#: a C compiler is here (the compiled kernel path can be built)
HAVE_CC = _have_cc()
#: mark of a test of the compiled path: skipped without a compiler outside CI only (CI
#: installs one: there a missing compiler fails the test, never skips it)
needs_cc = pytest.mark.skipif(not HAVE_CC and not IN_CI,
                              reason="no C compiler (cc/$CC): the compiled path cannot be built")


@pytest.fixture(scope="session")
def threedof_spec():
    from derivations.threedof import model

    return model.build()


def threedof_codes(readings):
    """The generated option vector ``o`` of threedof from the codes of its readings (lift_sign,
    flap_beta_constant, hinge_moment_sign): the aerodynamic-model options after them take
    their defaults (the steady functions do not read them)."""
    from derivations.threedof import quantities

    rest = quantities.OPTIONS[len(quantities.READINGS):]
    return [float(c) for c in readings] + [float(o.code(o.default)) for o in rest]


@pytest.fixture(scope="session")
def threedof_outputs(threedof_spec):
    """{function name: {output name: SymPy matrix}} of the derived model's steady functions
    (the unsteady ones, frequency-domain form and E, A of the finite-state systems, are
    ``threedof_unsteady_outputs``)."""
    unsteady = _threedof_unsteady_names(threedof_spec)
    return {fn.name: fn.outputs for fn in threedof_spec.functions if fn.name not in unsteady}


@pytest.fixture(scope="session")
def threedof_unsteady_outputs(threedof_spec):
    """{function name: {output name: SymPy matrix}} of the unsteady functions of threedof."""
    unsteady = _threedof_unsteady_names(threedof_spec)
    return {fn.name: fn.outputs for fn in threedof_spec.functions if fn.name in unsteady}


def _threedof_unsteady_names(spec):
    return {spec.frequency_domain["function"]} | {d.function for d in spec.descriptor_systems}

# The suite runs on CasADi's virtual machine unless AEROFLUTTER_KERNEL says otherwise
# (`AEROFLUTTER_KERNEL=compiled make test` runs every test on compiled kernels): a cold
# kernel cache would add a compilation of every function the suite builds to the first run.
# tests/test_kernels.py forces both paths explicitly, whatever this default.
os.environ.setdefault("AEROFLUTTER_KERNEL", "vm")


@pytest.fixture
def kernel_cache(tmp_path, monkeypatch):
    """A fresh kernel cache (``$AEROFLUTTER_CACHE`` in ``tmp_path``) and a process with no
    kernel loaded, no notice given and no compiler probed yet."""
    from aeroflutter import kernels

    monkeypatch.setenv(kernels.ENV_CACHE, str(tmp_path / "kernels"))
    monkeypatch.setattr(kernels, "_LOADED", {})
    monkeypatch.setattr(kernels, "_NOTICED", set())
    monkeypatch.setattr(kernels, "_COMPILER", {})
    return tmp_path / "kernels"


def refusing_compiler(directory: Path, marker: str, message: str) -> Path:
    """A stand-in C compiler in ``directory``: the real one (``aeroflutter.kernels``'s) except
    for a source containing ``marker`` (a grep pattern), which it refuses with ``message``
    on stderr and exit 3 (for the tests of one library's build failure)."""
    from aeroflutter import kernels

    real = kernels.compiler()[0][0]
    cc = directory / "picky-cc"
    cc.write_text("#!/bin/sh\n"
                  "for a in \"$@\"; do case \"$a\" in *.c) if grep -q '" + marker + "' \"$a\"; "
                  "then echo '" + message + "' >&2; exit 3; fi;; esac; done\n"
                  f"exec {real} \"$@\"\n")
    cc.chmod(0o755)
    return cc
