"""Build hook: ship ``flapgym-gymnasium.pth`` at the top of site-packages.

Everything else about the package is declared in pyproject.toml. The .pth's one line imports
``_flapgym_hook`` (a top-level module of this distribution) at interpreter start, which makes
``gymnasium.make("flapgym/...")`` work in fresh processes that never import flapgym (see
_flapgym_hook.py). Wheels get the file through ``build_lib``; editable installs
(``pip install -e``, PEP 660) through the unpacked editable wheel, which setuptools' editable_wheel
command hands to ``install_lib``.
"""

import os

from setuptools import setup
from setuptools.command.build_py import build_py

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

    def get_outputs(self, include_bytecode=1):
        out = super().get_outputs(include_bytecode)
        if not getattr(self, "editable_mode", False):
            out.append(os.path.join(self.build_lib, PTH_NAME))
        return out


setup(cmdclass={"build_py": build_py_with_pth})
