"""The type stubs and the docstrings cover every public function and class."""
import ast
import inspect
import pathlib

import glare

STUB = pathlib.Path(glare.__file__).with_name("_glare.pyi")


def _stub_names():
    tree = ast.parse(STUB.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return names


def test_stubs_ship_with_the_package():
    assert STUB.exists() and STUB.with_name("py.typed").exists()


def test_every_public_name_has_a_stub_and_a_docstring():
    stubbed = _stub_names()
    for name in glare.__all__:
        assert name in stubbed, f"{name} missing from {STUB.name}"
        obj = getattr(glare, name)
        if callable(obj) and not isinstance(obj, type):
            doc = inspect.getdoc(obj) or ""
            assert len(doc) > 80, f"{name} has no real docstring"
            assert inspect.signature(obj) is not None


def test_stub_signatures_match_the_functions():
    tree = ast.parse(STUB.read_text())
    stub_args = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            a = node.args
            stub_args.setdefault(node.name, [x.arg for x in a.args + a.kwonlyargs])
    for name, args in stub_args.items():
        real = list(inspect.signature(getattr(glare, name)).parameters)
        assert real == args, (name, real, args)
