"""Imports point down the layers only: robot <- algorithms <- derive <- numeric <- codegen <-
sim / report <- identify / check <- cli <- web (the web front end runs the command line).
Every import statement counts, also those inside functions (a lazy import still runs
against the layers)."""
import ast
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src" / "robodyn"
# a package may import its own layer and the layers below it
LAYERS = {"registry": 0, "outputs": 0, "robot": 1, "algorithms": 2, "derive": 3, "numeric": 4, "codegen": 5,
          "sim": 6, "report": 6, "identify": 7, "check": 7, "cli": 8, "web": 9}


def _package(path: Path) -> str:
    rel = path.relative_to(SRC)
    return rel.parts[0].removesuffix(".py") if rel.parts else ""


def _targets(path: Path, tree: ast.AST):
    pkg = path.relative_to(SRC).parent.parts
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(pkg[:len(pkg) - node.level + 1]) if node.level > 1 else list(pkg)
                mod = base + (node.module.split(".") if node.module else [])
                if not node.module:                       # from . import x, y
                    for alias in node.names:
                        yield (base + [alias.name])[0] if base else alias.name, node.lineno
                    continue
            elif node.module and node.module.split(".")[0] == "robodyn":
                mod = node.module.split(".")[1:]
            else:
                continue
            if mod:
                yield mod[0], node.lineno
        elif isinstance(node, ast.Import):
            for alias in node.names:
                parts = alias.name.split(".")
                if parts[0] == "robodyn" and len(parts) > 1:
                    yield parts[1], node.lineno


def test_no_import_runs_against_the_layers():
    bad = []
    for path in sorted(SRC.rglob("*.py")):
        own = _package(path)
        if own not in LAYERS:                 # robodyn/__init__.py, the top: imports everything
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for target, line in _targets(path, tree):
            target = target.removesuffix(".py")
            if target in LAYERS and LAYERS[target] > LAYERS[own]:
                bad.append(f"{path.relative_to(SRC)}:{line} ({own}) imports {target}")
    assert not bad, "\n".join(bad)


def test_every_package_has_a_layer():
    packages = {p.name for p in SRC.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    modules = {p.stem for p in SRC.glob("*.py") if p.stem != "__init__"}
    assert packages | modules <= set(LAYERS), sorted((packages | modules) - set(LAYERS))
