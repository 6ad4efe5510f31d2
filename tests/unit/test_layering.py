"""The package's layering holds: imports only run downward, no cycles, no private name imported from elsewhere."""

import ast
import os

from grasp_gym import GRASP_GYM_ROOT_DIR

PACKAGE = os.path.join(GRASP_GYM_ROOT_DIR, "grasp_gym")
# bottom up (docs/architecture.md); a module may import its own layer and the ones below
LAYERS = {
    "paths": 0,
    "seeding": 0,
    "cpu_threads": 0,
    "config": 0,
    "sim": 1,
    "modules": 1,
    "algorithms": 1,
    "curriculum": 1,
    "energy": 1,
    "energy_table": 1,
    "rl": 2,
    "registry": 3,
    "envs": 3,  # envs/__init__.py registers the tasks in the registry (legged_gym's idiom)
    "eval": 4,
    "lab": 5,
    "cli": 6,
}


def _modules():
    """{dotted module name: path} of every module of the package."""
    out = {}
    for folder, _, files in os.walk(PACKAGE):
        for name in files:
            if name.endswith(".py"):
                rel = os.path.relpath(os.path.join(folder, name), GRASP_GYM_ROOT_DIR)[:-3].replace(os.sep, ".")
                out[rel.removesuffix(".__init__")] = os.path.join(folder, name)
    return out


def _imports(path):
    """(imported grasp_gym module, imported names) of every import in a file, function-level ones included."""
    for node in ast.walk(ast.parse(open(path).read())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("grasp_gym"):
            yield node.module, [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("grasp_gym"):
                    yield alias.name, []


def _layer(module):
    """The layer of grasp_gym.<part>...; the package root (its path constants) is below everything."""
    parts = module.split(".")
    return -1 if len(parts) == 1 else LAYERS[parts[1]]


def test_every_part_of_the_package_has_a_layer():
    assert {m.split(".")[1] for m in _modules() if m != "grasp_gym"} == set(LAYERS)


def test_imports_run_downward_only():
    upward = []
    for module, path in _modules().items():
        for target, _ in _imports(path):
            if _layer(target) > _layer(module):
                upward.append(f"{module} imports {target}")
    assert not upward, upward


def test_no_import_cycles():
    modules = _modules()
    graph = {m: {t for t, _ in _imports(p) if t in modules and t != m} for m, p in modules.items()}
    # a package's __init__ importing its own submodules is how packages export names, not a cycle
    graph = {m: {t for t in ts if not t.startswith(m + ".")} for m, ts in graph.items()}
    state, cycles = {}, []

    def visit(node, trail):
        state[node] = "open"
        for nxt in graph[node]:
            if state.get(nxt) == "open":
                cycles.append(trail[trail.index(nxt) :] + [nxt])
            elif nxt not in state:
                visit(nxt, trail + [nxt])
        state[node] = "done"

    for module in graph:
        if module not in state:
            visit(module, [module])
    assert not cycles, cycles


def test_no_private_name_is_imported_across_modules():
    files = list(_modules().values())
    for folder in ("scripts", "tests"):
        for root, _, names in os.walk(os.path.join(GRASP_GYM_ROOT_DIR, folder)):
            files += [os.path.join(root, n) for n in names if n.endswith(".py")]
    private = [
        f"{os.path.relpath(path, GRASP_GYM_ROOT_DIR)}: {target}.{name}"
        for path in files
        for target, names in _imports(path)
        for name in names
        if name.startswith("_")
    ]
    assert not private, private
