"""cmake --install puts an importable package into the prefix's Python site directory, and the installed module
loads the installed library (relative RPATH), not the build tree's."""

import os
import shutil
import subprocess
import sys


def test_installed_package_imports_from_the_prefix(tmp_path, small_model_path):
    build, cmake = os.environ["MLW_BUILD_DIR"], os.environ["MLW_CMAKE"]
    prefix = tmp_path / "prefix"
    subprocess.run([cmake, "--install", build, "--prefix", str(prefix), "--component", "python"], check=True,
                   capture_output=True)
    packages = list(prefix.glob("lib/python3*/*-packages/pcl_mlwave"))
    assert len(packages) == 1, list(prefix.rglob("*"))
    assert {p.name for p in packages[0].iterdir()} >= {"__init__.py", "mesh.py"}
    # The library belongs to the default install component (tests/consumer installs and uses it); put the built one
    # where that component installs it.
    libdir = prefix / os.environ["MLW_INSTALL_LIBDIR"]
    libdir.mkdir(parents=True, exist_ok=True)
    library = os.environ["MLW_LIBRARY"]
    for name in os.listdir(os.path.dirname(library)):
        if name.startswith("libpcl_mlwave.so"):
            shutil.copy2(os.path.join(os.path.dirname(library), name), libdir / name, follow_symlinks=False)

    script = ("import pcl_mlwave, sys\n"
              f"model = pcl_mlwave.load_model({str(small_model_path)!r})\n"
              "libraries = [line.split()[-1] for line in open('/proc/self/maps') if 'libpcl_mlwave.so' in line]\n"
              "print(pcl_mlwave.__file__); print(libraries[0]); print(model.num_vertices)\n")
    env = {key: value for key, value in os.environ.items() if key not in ("PYTHONPATH", "LD_LIBRARY_PATH")}
    env["PYTHONPATH"] = str(packages[0].parent)
    run = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=env, check=True, capture_output=True,
                         text=True)
    module_file, library_file, vertices = run.stdout.split()
    assert module_file.startswith(str(prefix)) and library_file.startswith(str(prefix)), run.stdout
    assert vertices == "117"
