"""Layering: the simulator's internals are private to flapgym.sim, and no library module
imports a layer above it (the CLI, the report) or names a CLI flag in its errors."""

from __future__ import annotations

import ast
import re
from pathlib import Path

PKG = Path(__file__).resolve().parent.parent / "flapgym"

#: modules inside flapgym.sim whose contents are private to it
PRIVATE_MODULES = ("flapgym.sim.core", "flapgym.sim.integrate", "flapgym.sim.models")
#: names of flapgym.sim.simulate that are private to flapgym.sim
PRIVATE_NAMES = {"_atol", "_model_atol", "W1", "W2", "run_batch", "run_wingbeats", "run_rows", "dp5"}
#: still to be switched to Simulator.run by the env work (issue 14); the set may only shrink
PENDING: set[str] = set()


def _imports(path: Path):
    tree = ast.parse(path.read_text(), str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            yield node.lineno, node.module, [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name, []


def _modules(*exclude: str):
    for p in sorted(PKG.rglob("*.py")):
        rel = p.relative_to(PKG).as_posix()
        if not any(rel.startswith(e) for e in exclude):
            yield rel, p


def test_no_module_outside_sim_uses_the_simulator_internals():
    bad = []
    for rel, p in _modules("sim/"):
        if rel in PENDING:
            continue
        for line, mod, names in _imports(p):
            if mod.startswith(PRIVATE_MODULES) or (mod == "flapgym.sim" and set(names) & {"core", "integrate", "models"}):
                bad.append(f"{rel}:{line} imports {mod}")
            if mod.startswith("flapgym.sim"):
                for n in names:
                    if n in PRIVATE_NAMES or re.fullmatch(r"S_[A-Z]+", n):
                        bad.append(f"{rel}:{line} imports {mod}.{n}")
    assert not bad, "private simulator names used outside flapgym/sim:\n" + "\n".join(bad)


def test_pending_modules_still_exist():
    """Remove an entry from PENDING when its module stops using the internals."""
    for rel in PENDING:
        p = PKG / rel
        uses = [m for _, m, _ in _imports(p) if m.startswith(PRIVATE_MODULES)] if p.exists() else []
        assert uses, f"{rel} no longer uses the simulator internals: drop it from PENDING"


def test_no_upward_imports():
    """The library below the CLI never imports flapgym.cli; the simulator, physics and model
    layers import none of the layers built on them."""
    bad = []
    low = ("sim/", "physics/", "model/", "plotting.py", "paper.py", "errors.py")
    above = ("flapgym.cli", "flapgym.report", "flapgym.envs", "flapgym.baselines", "flapgym.stability",
             "flapgym.experiment", "flapgym.passive", "flapgym.rl", "flapgym.agents")
    for rel, p in _modules("cli/", "__main__.py"):
        for line, mod, _ in _imports(p):
            if mod.startswith("flapgym.cli"):
                bad.append(f"{rel}:{line} imports {mod}")
            if rel.startswith(low) and mod.startswith(above):
                bad.append(f"{rel}:{line} imports {mod}")
    assert not bad, "upward imports:\n" + "\n".join(bad)


def test_library_errors_do_not_name_cli_flags():
    """Errors raised by the library name the API argument (the CLI may add its flag)."""
    bad = []
    flag = re.compile(r"""FlapgymValueError\(\s*f?["'][^"']*?(?<![\w-])--[a-z][a-z-]+""")
    for rel, p in _modules("cli/", "envs/", "rl/"):
        text = p.read_text()
        for m in flag.finditer(text):
            bad.append(f"{rel}:{text.count(chr(10), 0, m.start()) + 1}")
    assert not bad, "library errors naming CLI flags:\n" + "\n".join(bad)


def test_the_papers_figures_live_only_in_flapgym_paper():
    """Table 1/3 J, the spring-damper fits, the exponents, the live monarch's
    figures and the climb target appear as numbers in one module, flapgym/paper.py (and the
    task data)."""
    from flapgym import paper

    figures = set(paper.J.values()) | {abs(x) for v in paper.SPRING_DAMPER.values() for x in v}
    figures |= {abs(x) for v in paper.EXPONENTS.values() for x in v}  # (the 2-digit reductions are too common)
    figures |= set(paper.LIVE_MULTIPLIERS) | {paper.LIVE_BETA_DEG, paper.LIVE_YAW_OFFSET_DEG, 0.1654, 0.0626}
    pending: set[str] = set()
    bad = []
    for rel, p in _modules("paper.py"):
        if rel in pending:
            continue
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.Constant) and isinstance(node.value, float) and node.value in figures:
                bad.append(f"{rel}:{node.lineno} {node.value!r}")
    assert not bad, "the paper's figures outside flapgym/paper.py:\n" + "\n".join(bad)


#: flapgym.sim's modules from the bottom up: each imports only modules listed before it (at
#: the top of the file or inside a function), so the imports point one way and no two import
#: each other. ``_kernels_aot`` is the compiled extension the loader imports. A new module of
#: flapgym.sim takes its place here.
SIM_ORDER = ("_kernels_aot", "limits", "free", "_aot", "_compile", "models", "integrate", "core", "simulate",
             "shooting", "analysis", "warmup", "_aot_build")


def _imports_outside_main(path: Path):
    """Like :func:`_imports`, without the ``if __name__ == "__main__":`` block (what runs only
    when the file is the program, not when the module is imported)."""
    tree = ast.parse(path.read_text(), str(path))

    def is_main(node):
        t = getattr(node, "test", None)
        return (isinstance(node, ast.If) and isinstance(t, ast.Compare) and isinstance(t.left, ast.Name)
                and t.left.id == "__name__" and any(isinstance(c, ast.Constant) and c.value == "__main__"
                                                     for c in t.comparators))

    stack = [tree]
    while stack:
        node = stack.pop()
        if is_main(node):
            continue
        if isinstance(node, ast.ImportFrom) and node.module:
            yield node.lineno, node.module, [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name, []
        stack.extend(ast.iter_child_nodes(node))


def _sim_targets(mod: str, names: list[str]) -> list[str]:
    """The flapgym.sim modules an import statement loads."""
    if mod == "flapgym.sim":
        return [n for n in names if n in SIM_ORDER]
    if mod.startswith("flapgym.sim."):
        return [mod.split(".")[2]]
    return []


def test_sim_modules_import_one_way():
    rank = {m: i for i, m in enumerate(SIM_ORDER)}
    files = {p.stem: p for p in sorted((PKG / "sim").glob("*.py")) if p.stem != "__init__"}
    unplaced = sorted(set(files) - set(rank))
    assert not unplaced, f"flapgym/sim modules missing from SIM_ORDER (place them): {unplaced}"
    bad = []
    for name, p in files.items():
        for line, mod, names in _imports_outside_main(p):
            for target in _sim_targets(mod, names):
                if target not in rank:
                    bad.append(f"sim/{name}.py:{line} imports flapgym.sim.{target}, which SIM_ORDER does not place")
                elif rank[target] >= rank[name]:
                    bad.append(f"sim/{name}.py:{line} imports flapgym.sim.{target} (at or above it)")
    assert not bad, "imports inside flapgym/sim that point up or in a circle:\n" + "\n".join(bad)


def test_the_sim_order_check_sees_a_circle(tmp_path):
    """The check above flags an upward import (a function-level one included) and skips the
    ``__main__`` block."""
    p = tmp_path / "core.py"
    p.write_text("def f():\n    from flapgym.sim import simulate\nif __name__ == '__main__':\n"
                 "    from flapgym.sim.warmup import warmup\n")
    found = [t for _, mod, names in _imports_outside_main(p) for t in _sim_targets(mod, names)]
    assert found == ["simulate"]
