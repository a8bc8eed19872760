"""Build hooks: ship ``flapgym-gymnasium.pth`` at the top of site-packages, and compile the
simulator's kernels ahead of time.

Everything else about the package is declared in pyproject.toml. The .pth's one line imports
``_flapgym_hook`` (a top-level module of this distribution) at interpreter start, which makes
``gymnasium.make("flapgym/...")`` work in fresh processes that never import flapgym (see
_flapgym_hook.py). Wheels get the file through ``build_lib``; editable installs
(``pip install -e``, PEP 660) through the unpacked editable wheel, which setuptools' editable_wheel
command hands to ``install_lib``.

The ahead-of-time kernels (flapgym/sim/_aot.py; which ones: the table in flapgym/sim/_aot_build.py)
are compiled by ``python -m flapgym.sim._aot`` in a child process, into the wheel's ``flapgym/sim``
(or, for an editable install, the source tree's), so that the first simulation, Floquet evaluation
or passive-abdomen run does not compile. Set
``FLAPGYM_BUILD_AOT=0`` to skip it; if it fails (no C compiler, say) the build goes on and the
simulator compiles on first use instead.
"""

import os
import subprocess
import sys

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))

PTH_NAME = "flapgym-gymnasium.pth"  # sorts after setuptools' "__editable__.*.pth"
PTH_LINE = "import _flapgym_hook; _flapgym_hook.install()\n"


class build_py_with_pth(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            target = self.get_finalized_command("install").install_lib
        else:
            target = self.build_lib
        os.makedirs(target, exist_ok=True)
        path = os.path.join(target, PTH_NAME)
        with open(path, "w", encoding="utf-8") as f:
            f.write(PTH_LINE)
        self._build_aot()

    def _aot_dir(self):
        if getattr(self, "editable_mode", False):
            return os.path.join(HERE, "flapgym", "sim")
        return os.path.join(self.build_lib, "flapgym", "sim")

    def _build_aot(self):
        if os.environ.get("FLAPGYM_BUILD_AOT", "1").strip() == "0":
            print("flapgym: FLAPGYM_BUILD_AOT=0: not compiling the kernels ahead of time", file=sys.stderr)
            return
        out = self._aot_dir()
        os.makedirs(out, exist_ok=True)
        env = dict(os.environ, PYTHONPATH=HERE + os.pathsep + os.environ.get("PYTHONPATH", ""))
        env.pop("NUMBA_CACHE_DIR", None)  # the build uses a scratch cache of its own
        print("flapgym: compiling the simulator's kernels ahead of time (a few minutes of CPU)",
              file=sys.stderr, flush=True)
        try:
            subprocess.run([sys.executable, "-m", "flapgym.sim._aot", "--out", out], cwd=HERE, env=env, check=True)
        except (OSError, subprocess.CalledProcessError) as e:
            print(f"flapgym: WARNING: the ahead-of-time build failed ({e}); the simulator will compile on "
                  "first use instead (30-60 s of CPU, once)", file=sys.stderr, flush=True)

    def get_outputs(self, include_bytecode=1):
        out = super().get_outputs(include_bytecode)
        if not getattr(self, "editable_mode", False):
            out.append(os.path.join(self.build_lib, PTH_NAME))
            d = self._aot_dir()
            if os.path.isdir(d):
                out += [os.path.join(d, n) for n in os.listdir(d) if n.startswith("_kernels_aot.")]
        return out


class BinaryDistribution(Distribution):
    """The wheel holds a compiled module: tag it for this platform and Python."""

    def has_ext_modules(self):
        return True


setup(cmdclass={"build_py": build_py_with_pth}, distclass=BinaryDistribution)
