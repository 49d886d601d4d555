"""The installed package (a built wheel, not the checkout) finds its generated functions."""
from __future__ import annotations

import os
import subprocess
import sys
import zipfile

import pytest
from conftest import ROOT


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """A wheel of the checkout, built without build isolation (once for the module)."""
    wheels = tmp_path_factory.mktemp("wheels")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                    "-q", "-w", str(wheels), str(ROOT)], check=True, capture_output=True)
    (path,) = wheels.glob("aeroflutter-*.whl")
    return path


def _install(wheel, tmp_path):
    """Install the wheel into a bare target directory; returns it."""
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target",
                    str(target), str(wheel)], check=True, capture_output=True)
    return target


def test_wheel_ships_generated_functions_and_loads_outside_checkout(wheel, tmp_path):
    """Build a wheel without build isolation, install it into a bare target directory and
    load the model from a process whose working directory is not the checkout."""
    names = zipfile.ZipFile(wheel).namelist()
    for required in ("aeroflutter_generated/MANIFEST.json",
                     "aeroflutter_generated/threedof/threedof_casadi.py",
                     "aeroflutter_generated/threedof/threedof.tex", "aeroflutter/cli/app.py",
                     "aeroflutter/newton_driver.c"):    # the compiled Newton driver's source
        assert required in names, required
    for required in ("derivations/__main__.py", "derivations/common/emitter.py",
                     "derivations/pitchplunge/model.py"):  # the toolkit of `aeroflutter derive`
        assert required in names, required
    src = ROOT / "src" / "aeroflutter"
    for init in src.rglob("__init__.py"):  # every subpackage ships
        rel = "aeroflutter/" + init.relative_to(src).as_posix()
        assert rel in names, rel
    target = _install(wheel, tmp_path)
    code = ("import sys; sys.path.insert(0, sys.argv[1]); import aeroflutter; "
            "assert aeroflutter.__file__.startswith(sys.argv[1]), aeroflutter.__file__; "
            "m = aeroflutter.ThreeDof(aeroflutter.ThreeDofParameters.preset('seed-baseline')); "
            "import aeroflutter.models.threedof.report, aeroflutter.cli; "
            "print(m.boundaries(0, 100).events[0].kind)")
    proc = subprocess.run([sys.executable, "-c", code, str(target)], cwd=tmp_path,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "flutter-onset"


def test_installed_wheel_derives_a_model_outside_the_checkout(wheel, tmp_path):
    """`aeroflutter derive` from the installed package (no checkout on the path) writes a
    model that `load_model(path=...)` loads and the generic scan analyses."""
    target = _install(wheel, tmp_path)
    work = tmp_path / "work"
    work.mkdir()
    text = (ROOT / "derivations" / "pitchplunge" / "model.py").read_text()
    (work / "mysection.py").write_text(text.replace('MODEL_ID = "pitchplunge"',
                                                    'MODEL_ID = "mysection"'))
    env = dict(os.environ, PYTHONPATH=str(target))
    code = ("import sys; from aeroflutter.cli import main; "
            "sys.exit(main(['derive', 'mysection.py', '--out', 'gen']))")
    proc = subprocess.run([sys.executable, "-c", code], cwd=work, env=env, capture_output=True,
                          text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    code = ("import aeroflutter, sys; assert aeroflutter.__file__.startswith(sys.argv[1]); "
            "s = aeroflutter.System('mysection', preset='hodges-pierce', path='gen'); "
            "print(s.scan('U', 0.1, 4).events[0].value)")
    proc = subprocess.run([sys.executable, "-c", code, str(target)], cwd=work, env=env,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert abs(float(proc.stdout) - 1.8425168723825) < 1e-9


def test_damaged_artefact_is_one_line_naming_make_derive(wheel, tmp_path):
    """An edited generated file of the installed package: the command line says which file
    and the remedy in one line (exit 1), never a traceback; the library raises
    GeneratedArtifactError."""
    target = _install(wheel, tmp_path)
    artefact = target / "aeroflutter_generated" / "lb16" / "lb16_casadi.py"
    artefact.write_text(artefact.read_text() + "\nprint('appended')\n")
    env = dict(os.environ, PYTHONPATH=str(target))
    code = "import sys; from aeroflutter.cli import main; sys.exit(main(sys.argv[1:]))"
    proc = subprocess.run([sys.executable, "-c", code, "describe", "lb16"], cwd=tmp_path,
                          env=env, capture_output=True, text=True)
    assert proc.returncode == 1, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "lb16/lb16_casadi.py" in lines[0] and "make derive" in lines[0]
    assert "appended" not in proc.stdout  # the damaged code never ran
    code = ("import aeroflutter\ntry:\n    aeroflutter.load_model('lb16')\n"
            "except aeroflutter.GeneratedArtifactError as e:\n    print('refused')\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                          capture_output=True, text=True)
    assert proc.stdout.strip() == "refused", proc.stdout + proc.stderr
