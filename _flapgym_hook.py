"""Registers flapgym's Gymnasium ids as soon as ``gymnasium`` is imported.

Gymnasium >= 1.0 loads no entry-point plugins, so a fresh interpreter that never imports
flapgym (a ``SubprocVecEnv`` / ``AsyncVectorEnv`` worker started by ``spawn`` or
``forkserver``, a Ray worker) would not know ``"flapgym/MonarchHover-v0"``. flapgym's wheel
installs ``flapgym-gymnasium.pth`` next to this module; Python's ``site`` runs its one line
(``import _flapgym_hook``) at every start of that environment's interpreter. All it does is put
a finder on ``sys.meta_path`` (no import of gymnasium, numpy or flapgym: well under a
millisecond). When something imports ``gymnasium``, the finder lets the normal loader run and
then imports ``flapgym.envs``, which registers the ids (string entry points only, so nothing
heavy is loaded until an env is made), and removes itself.

``import flapgym`` calls :func:`install` too, so a source tree on ``PYTHONPATH`` (no .pth)
behaves the same within one interpreter. Set ``FLAPGYM_NO_GYMNASIUM_HOOK=1`` to disable the
automatic registration (then ``import flapgym.envs`` registers the ids).
"""

import os
import sys

__all__ = ["install"]


def _register() -> None:
    try:
        import flapgym.envs  # noqa: F401  (registers the flapgym/... ids)
    except Exception as e:  # never break `import gymnasium` because of flapgym
        import warnings

        warnings.warn(f"flapgym could not register its Gymnasium ids ({e!r}); "
                      "`import flapgym.envs` shows the error", RuntimeWarning, stacklevel=2)


class _GymnasiumFinder:
    """Meta-path finder that only reacts to the top-level ``gymnasium`` import, once."""

    def find_spec(self, name, path=None, target=None):
        if name != "gymnasium":
            return None
        _uninstall()
        from importlib.util import find_spec

        spec = find_spec(name)  # the normal finders, this one removed
        if spec is None or spec.loader is None or not hasattr(spec.loader, "exec_module"):
            return spec
        loader = spec.loader
        exec_module = loader.exec_module

        def exec_then_register(module):
            exec_module(module)
            del loader.exec_module  # back to the loader's own method
            _register()

        loader.exec_module = exec_then_register  # this loader instance serves only this spec
        return spec


_FINDER_NAME = _GymnasiumFinder.__name__


def _uninstall() -> None:
    sys.meta_path[:] = [f for f in sys.meta_path if type(f).__name__ != _FINDER_NAME]


def install() -> None:
    """Register the ids now if gymnasium is loaded, else when it is first imported (idempotent)."""
    if os.environ.get("FLAPGYM_NO_GYMNASIUM_HOOK"):
        return
    if "gymnasium" in sys.modules:
        _register()
    elif not any(type(f).__name__ == _FINDER_NAME for f in sys.meta_path):
        sys.meta_path.insert(0, _GymnasiumFinder())
