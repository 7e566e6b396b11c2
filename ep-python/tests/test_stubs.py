"""What `help()` and editors see: every public function and class of `ep` is in the type
stubs (ep.pyi, shipped with py.typed) with the module's own parameter names in the same
order, and every function's docstring names each of its arguments."""

import ast
import inspect
import pathlib

import pytest

import ep

STUBS = pathlib.Path(__file__).resolve().parents[1] / "ep.pyi"
PUBLIC = [n for n in dir(ep) if not n.startswith("_") and not inspect.ismodule(getattr(ep, n))]


def stub_signatures():
    tree = ast.parse(STUBS.read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            a = node.args
            out[node.name] = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs]
        elif isinstance(node, ast.ClassDef):
            out[node.name] = None
    return out


def test_every_public_name_has_a_stub():
    stubs = stub_signatures()
    missing = [n for n in PUBLIC if n not in stubs and n != "__version__"]
    assert not missing, missing


@pytest.mark.parametrize("name", [n for n in PUBLIC if inspect.isbuiltin(getattr(ep, n))])
def test_signatures_match_the_stubs_and_docstrings_name_every_argument(name):
    f = getattr(ep, name)
    params = list(inspect.signature(f).parameters)
    assert stub_signatures()[name] == params, name
    doc = f.__doc__ or ""
    assert len(doc) > 80, name
    for p in params:
        assert f"`{p}`" in doc or f"{p}=" in doc, f"{name}: `{p}` is not documented"


def test_classes_and_methods_have_docstrings():
    for name in PUBLIC:
        obj = getattr(ep, name)
        if inspect.isclass(obj):
            assert obj.__doc__, name
            for attr, member in vars(obj).items():
                if not attr.startswith("_") and callable(member):
                    assert member.__doc__, f"{name}.{attr}"
