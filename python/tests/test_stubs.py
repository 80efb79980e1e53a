# python/aerofit.pyi, the module's type stubs, against the module: every public name
# of the module (not starting with "_") is in the stub and every name the stub gives
# is in the module, at the top level and in each class; every function's docstring
# carries its signature, with concrete return types.
import ast
import inspect

import pytest

import aerofit
from conftest import SOURCE_DIR

STUB = SOURCE_DIR / "python" / "aerofit.pyi"


def _public(names):
    return {n for n in names if not n.startswith("_")}


def _stub():
    tree = ast.parse(STUB.read_text())
    top, classes = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            top.add(node.target.id)
        elif isinstance(node, ast.Assign):
            top.update(t.id for t in node.targets if isinstance(t, ast.Name))
        if isinstance(node, ast.ClassDef):
            members = set()
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    members.add(item.name)
                elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                    members.add(item.target.id)
            classes[node.name] = members
    return _public(top), classes


def test_the_stub_names_the_modules_public_names():
    top, _ = _stub()
    module = _public(dir(aerofit))
    assert module - top == set(), "in the module, not in python/aerofit.pyi"
    assert top - module == set(), "in python/aerofit.pyi, not in the module"


def test_the_stub_names_each_result_classs_members():
    _, classes = _stub()
    for name, members in classes.items():
        cls = getattr(aerofit, name)
        if issubclass(cls, (BaseException, dict)):
            continue  # InputError's, JobError's and Case's attributes are each instance's
        own = _public(vars(cls))
        assert own - _public(members) == set(), f"{name}: in the module, not in the stub"
        assert _public(members) - own == set(), f"{name}: in the stub, not in the module"


@pytest.mark.parametrize("name", sorted(n for n in _public(dir(aerofit))
                                        if inspect.isbuiltin(getattr(aerofit, n))))
def test_every_function_documents_its_signature(name):
    doc = getattr(aerofit, name).__doc__
    first = doc.splitlines()[0]
    assert first.startswith(name + "("), first
    assert "-> object" not in first and "-> handle" not in first, first
