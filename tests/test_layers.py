"""The layers of docs/architecture.md, read off the code: every import (lazy ones inside functions too)
of every module under cookbot/, checked against what its layer may import."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "cookbot"
BACKENDS = ("cookbot.hal.sim", "cookbot.hal.ros2", "cookbot.hal.replay")
ABOVE_RECIPES = ("cookbot.runner", "cookbot.cli", "cookbot.lab")
#: module prefix -> what it must not import. The most specific prefix applies.
FORBIDDEN = {
    "cookbot.errors": ("cookbot.",), "cookbot.limits": ("cookbot.hal", "cookbot.perception", "cookbot.executive",
                                                       "cookbot.recipe", "cookbot.media", *ABOVE_RECIPES),
    "cookbot.media": ("cookbot.hal", "cookbot.perception", "cookbot.executive", "cookbot.recipe", *ABOVE_RECIPES),
    "cookbot.hal": ("cookbot.perception", "cookbot.executive", "cookbot.recipe", *ABOVE_RECIPES, *BACKENDS),
    "cookbot.hal.sim": ("cookbot.perception", "cookbot.executive", "cookbot.recipe", *ABOVE_RECIPES,
                        "cookbot.hal.ros2", "cookbot.hal.replay"),
    "cookbot.hal.ros2": ("cookbot.perception", "cookbot.executive", "cookbot.recipe", *ABOVE_RECIPES,
                         "cookbot.hal.sim", "cookbot.hal.replay"),
    "cookbot.hal.replay": ("cookbot.perception", "cookbot.executive", "cookbot.recipe", *ABOVE_RECIPES,
                           "cookbot.hal.sim", "cookbot.hal.ros2"),
    "cookbot.perception": ("cookbot.hal", "cookbot.executive", "cookbot.recipe", *ABOVE_RECIPES),
    "cookbot.executive": ("cookbot.perception", "cookbot.recipe", *ABOVE_RECIPES, *BACKENDS),
    "cookbot.recipe": (*ABOVE_RECIPES, *BACKENDS),
    "cookbot.runner": ("cookbot.cli", "cookbot.lab", *BACKENDS),
    "cookbot.lab": ("cookbot.executive", "cookbot.recipe", "cookbot.runner", "cookbot.cli"),
}
#: Shared helpers below every layer: they import none of the layers.
for common in ("cookbot.files", "cookbot.yamlsource", "cookbot.assets"):
    FORBIDDEN[common] = FORBIDDEN["cookbot.limits"]


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(source: str) -> list[tuple[int, str]]:
    """(line, module) for every absolute import in ``source``, wherever it stands."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.append((node.lineno, node.module))
    return found


def rule_for(module: str) -> tuple[str, ...]:
    owners = [prefix for prefix in FORBIDDEN if module == prefix or module.startswith(prefix + ".")]
    return FORBIDDEN[max(owners, key=len)] if owners else ()


def reaches(module: str, imported: str) -> bool:
    return any(imported == f.rstrip(".") or imported.startswith(f if f.endswith(".") else f + ".")
               for f in rule_for(module))


def violations() -> list[str]:
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module = module_name(path)
        for line, imported in imports(path.read_text()):
            if reaches(module, imported):
                found.append(f"{path.relative_to(PACKAGE.parent)}:{line}: {module} imports {imported}")
    return found


def test_no_layer_reaches_up_or_sideways():
    assert violations() == []


@pytest.mark.parametrize("module, imported", [
    ("cookbot.hal.replay", "cookbot.hal.clocks"), ("cookbot.hal.ros2.messages", "cookbot.media"),
    ("cookbot.executive.behaviours", "cookbot.hal.verbs"), ("cookbot.recipe.loader", "cookbot.perception.recognizer"),
    ("cookbot.lab.scenarios", "cookbot.hal.sim.world"), ("cookbot.runner", "cookbot.perception.watcher"),
])
def test_what_the_layers_may_import(module, imported):
    assert not reaches(module, imported)


@pytest.mark.parametrize("module, imported", [
    ("cookbot.hal.replay", "cookbot.executive.clock"), ("cookbot.hal.sim.backend", "cookbot.perception.recordings"),
    ("cookbot.perception.watcher", "cookbot.hal"), ("cookbot.media", "cookbot.perception.encoding"),
    ("cookbot.executive.run", "cookbot.hal.sim.backend"), ("cookbot.hal.verbs", "cookbot.hal.ros2.backend"),
    ("cookbot.recipe.compiler", "cookbot.runner"), ("cookbot.errors", "cookbot.hal"),
])
def test_a_layer_reaching_up_is_caught(module, imported):
    assert reaches(module, imported)


def test_lazy_imports_inside_functions_count():
    source = "def f():\n    from cookbot.executive.run import run\n    import cookbot.cli\n"
    assert imports(source) == [(2, "cookbot.executive.run"), (3, "cookbot.cli")]
