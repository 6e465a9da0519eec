# The shipped type stub (apps/python/imgtool.pyi, copied beside the module) names every function
# of the module with the module's own parameter names, and every function has a docstring with
# an example.
import ast
import re

import imgtool
from conftest import SOURCE_DIR

STUB = SOURCE_DIR / "apps" / "python" / "imgtool.pyi"


def stub_functions():
    funcs = {}
    for node in ast.parse(STUB.read_text()).body:
        if isinstance(node, ast.FunctionDef):
            a = node.args
            funcs.setdefault(node.name, [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs])
    return funcs


def module_functions():
    return {n: f for n, f in vars(imgtool).items() if callable(f) and not isinstance(f, type)
            and not n.startswith("__")}


def test_stub_and_module_name_the_same_functions():
    assert set(stub_functions()) == set(module_functions())


def test_stub_parameters_are_the_modules():
    stub = stub_functions()
    for name, f in module_functions().items():
        signature = f.__doc__.splitlines()[0]  # pybind11: "name(a: T, *, b: T = ...) -> R"
        params = re.findall(r"(?:\(|, )(\w+):", signature)
        assert params == stub[name], name


def test_every_function_and_exception_has_a_docstring_with_an_example():
    for name, f in module_functions().items():
        if name.startswith("_"):
            continue
        assert ">>>" in f.__doc__, name
    for cls in (imgtool.Error, imgtool.CorruptDataError):
        assert cls.__doc__
