"""The documented surface: defaults equal the library's, the stub lists the native names,
every public function has a docstring example."""

import ast
import inspect
import pathlib

import wheelrail as wr
from wheelrail import _wheelrail


def test_keyword_defaults_equal_the_library_defaults():
    lib = _wheelrail.run_defaults()
    for fn in (wr.simulate, wr.sweep):
        sig = inspect.signature(fn)
        for name, value in lib.items():
            if name == "contact":
                continue
            default = sig.parameters[name].default
            assert (list(default) if name == "initial" else default) == value, (fn, name)
    assert wr.Model().contact == lib["contact"]
    assert lib["method"] == "dop853"  # wheelrail::Method::default()
    sig = inspect.signature(wr.System.integrate)
    for name in ("method", "rtol", "atol", "max_steps", "interior_samples"):
        assert sig.parameters[name].default == lib[name], name
    assert wr.METHODS == tuple(_wheelrail.method_names()) == (
        "dp5", "dop853", "rk4", "tsit5", "vern6")


def test_the_stub_declares_every_native_name():
    stub = pathlib.Path(_wheelrail.__file__).with_name("_wheelrail.pyi")
    tree = ast.parse(stub.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    declared |= {n.target.id for n in tree.body if isinstance(n, ast.AnnAssign)}
    native = {n for n in dir(_wheelrail) if not n.startswith("_")} | {"__version__"}
    assert native - declared == set()


def test_every_public_function_and_class_has_an_example():
    missing = []
    for name in wr.__all__:
        obj = getattr(wr, name)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            doc = inspect.getdoc(obj) or ""
            if ">>>" not in doc and not issubclass_safe(obj, BaseException):
                missing.append(name)
    for name in wr.plot.__all__:
        if ">>>" not in (inspect.getdoc(getattr(wr.plot, name)) or ""):
            missing.append(f"plot.{name}")
    assert missing == []


def issubclass_safe(obj, cls):
    return inspect.isclass(obj) and issubclass(obj, cls)
