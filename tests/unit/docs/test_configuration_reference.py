"""docs/configuration.md cannot drift: every config field is listed, every listed path exists, defaults match."""

import ast
import os
import re

import pytest

from grasp_gym import GRASP_GYM_ROOT_DIR
from grasp_gym.config import class_to_dict
from grasp_gym.envs.base.base_task_config import BaseTaskCfg, BaseTaskCfgPPO
from grasp_gym.envs.franka.franka_grasp_config import FrankaGraspCfg, FrankaGraspCfgPPO

DOC = os.path.join(GRASP_GYM_ROOT_DIR, "docs", "configuration.md")
# documented class -> (its parent whose unchanged fields it need not repeat, path prefix on the command line)
CLASSES = {
    BaseTaskCfg: (None, ""),
    BaseTaskCfgPPO: (None, "train."),
    FrankaGraspCfg: (BaseTaskCfg, ""),
    FrankaGraspCfgPPO: (BaseTaskCfgPPO, "train."),
}
_MISSING = object()
ROW = re.compile(r"^\| `([\w.]+)` \| (.*?) \| .* \|$")


def walk(cfg, prefix=""):
    """{dotted path: value} of every field of a config instance, and the set of its section paths."""
    fields, sections = {}, set()

    def visit(node, data, path):
        for name, value in data.items():
            dotted = f"{path}{name}"
            if isinstance(value, dict) and not isinstance(getattr(node, name), dict):  # a section, not a dict field
                sections.add(dotted)
                visit(getattr(node, name), value, dotted + ".")
            else:
                fields[dotted] = value

    visit(cfg, class_to_dict(cfg), prefix)
    return fields, sections


def plain(value):
    """value with tuples as lists, so a literal in the doc compares equal."""
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    return value


def doc_parts():
    """{class name: text of its '## ... `Class`' part of the doc}."""
    with open(DOC) as f:
        text = f.read()
    parts = {}
    for chunk in re.split(r"^## ", text, flags=re.M)[1:]:
        heading = chunk.splitlines()[0]
        for cls in CLASSES:
            if f"`{cls.__name__}`" in heading:
                parts[cls.__name__] = chunk
    return parts


def rows(part):
    """{path: default cell} of the table rows of a doc part."""
    return {m.group(1): m.group(2) for m in map(ROW.match, part.splitlines()) if m}


@pytest.mark.parametrize("cls", list(CLASSES), ids=lambda c: c.__name__)
def test_every_field_is_documented_and_every_documented_path_exists(cls):
    parent, prefix = CLASSES[cls]
    part = doc_parts().get(cls.__name__)
    assert part is not None, f"docs/configuration.md has no '## ... `{cls.__name__}`' section"
    fields, sections = walk(cls(), prefix)
    inherited = walk(parent(), prefix)[0] if parent else {}
    # a subclass's part lists what it adds or changes
    required = {p for p, v in fields.items() if inherited.get(p, _MISSING) != v}
    listed = rows(part)
    assert not sorted(required - set(listed)), f"fields of {cls.__name__} missing from the doc"
    assert not sorted(set(listed) - set(fields)), f"paths in the doc that {cls.__name__} does not have"
    new_sections = sections - (walk(parent(), prefix)[1] if parent else set())
    unmentioned = [
        s for s in sorted(new_sections) if f"`{s}`" not in part and not any(p.startswith(s + ".") for p in listed)
    ]
    assert not unmentioned, f"sections of {cls.__name__} not mentioned in the doc"


@pytest.mark.parametrize("cls", list(CLASSES), ids=lambda c: c.__name__)
def test_documented_defaults_are_the_code_values(cls):
    _, prefix = CLASSES[cls]
    fields, _ = walk(cls(), prefix)
    for path, cell in rows(doc_parts()[cls.__name__]).items():
        assert path in fields, f"{path} is not a field of {cls.__name__}"
        literal = re.fullmatch(r"`(.*)`", cell)
        if literal:
            assert plain(ast.literal_eval(literal.group(1))) == plain(fields[path]), f"default of {path}"
        else:  # only values too long for a table cell may be described in words
            assert len(repr(fields[path])) > 60, f"{path}: give the default as a `literal`, not {cell!r}"


def test_rows_are_unique_per_part():
    for name, part in doc_parts().items():
        paths = [m.group(1) for m in map(ROW.match, part.splitlines()) if m]
        assert len(paths) == len(set(paths)), f"a path is listed twice in the {name} part"
