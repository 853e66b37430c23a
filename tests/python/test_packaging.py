"""What `pip install .` must give a user beyond the package's behaviour, which test_rayfilm.py
and test_hostile.py check: the package installed into the environment with its stubs and type
marker, and the `rayfilm` command on the environment's PATH with its image module. Run by
tests/python/run.sh (`Python.PipInstall`, make test-full) only, against the installed package."""

import pathlib
import subprocess
import sys

import rayfilm

HERE = pathlib.Path(__file__).resolve().parent
SCENES = HERE.parent / "scenes"


def test_installed_package_not_the_source_tree():
    pkg = pathlib.Path(rayfilm.__file__).parent
    assert "site-packages" in str(pkg)
    assert (pkg / "py.typed").exists()
    assert (pkg / "_rayfilm.pyi").exists()
    assert "def render(" in (pkg / "_rayfilm.pyi").read_text()


def test_pip_installs_the_command_too():
    exe = pathlib.Path(sys.executable).parent / "rayfilm"
    assert exe.exists()
    # its image module is found from the environment (a PNG decodes through it)
    r = subprocess.run([str(exe), "info", str(SCENES / "checker.png")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "PNG" in r.stdout or "png" in r.stdout
