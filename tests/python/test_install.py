"""`cmake --install` (its component python) puts the package in the system Python's
site-packages (here under a DESTDIR), and the installed package imports and flies a mission
without the build tree."""
import os
import subprocess
import sys

BUILD_DIR = os.environ.get("STAYGO_BUILD_DIR", "build")


def test_cmake_install_into_site_packages(tmp_path):
    env = dict(os.environ, DESTDIR=str(tmp_path))
    done = subprocess.run(["cmake", "--install", BUILD_DIR, "--component", "python"], env=env,
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    installed = [line.split("Installing: ", 1)[1] for line in done.stdout.splitlines()
                 if "Installing: " in line and "/staygo/" in line]
    assert any(p.endswith("/staygo/__init__.py") for p in installed)
    assert any(p.endswith("/staygo/env.py") for p in installed)
    site = os.path.dirname(os.path.dirname(installed[0]))
    assert site.startswith(str(tmp_path))
    # The directory is one of the system Python's site-packages.
    import site as site_module
    assert site[len(str(tmp_path)):] in site_module.getsitepackages()
    env = {"PYTHONPATH": site, "PATH": os.environ.get("PATH", "")}
    code = ("import staygo, staygo.env; assert 'build' not in staygo.__file__; "
            "print(staygo.simulate('go').mission_time_s)")
    run = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert float(run.stdout) > 0
