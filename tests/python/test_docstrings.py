# SPDX-License-Identifier: GPL-2.0-or-later
"""The public Python API listed in doc/python.md has numpydoc docstrings and
type hints (issue 13).

Every name written as ``name(...)`` under a ``### `icedem.<module>``` heading
of doc/python.md that is defined in that module is checked:

* its docstring parses with numpydoc (``numpydoc.docscrape``) and has a
  summary; a function or class with parameters has a ``Parameters`` section
  that lists each of them (``*args``/``**kwargs`` as ``*args``/``**kwargs``);
  a function that returns something has a ``Returns`` section;
* every parameter and the return value carry a type hint (for a class: the
  parameters of ``__init__``, or the fields of a dataclass / named tuple).
"""

import dataclasses
import importlib
import inspect
import re
import warnings
from pathlib import Path

import pytest

docscrape = pytest.importorskip("numpydoc.docscrape")

DOC = Path(__file__).resolve().parents[2] / "doc" / "python.md"


def documented_api():
    """[(module name, object name)] of doc/python.md's module sections."""
    out = []
    module = None
    for line in DOC.read_text().splitlines():
        m = re.match(r"^###\s+`(icedem\.\w+)`", line)
        if m:
            module = m.group(1)
            continue
        if line.startswith("## "):
            module = None
        if module is None:
            continue
        for name in re.findall(r"`([A-Za-z_]\w*)\(", line):
            if (module, name) not in out:
                out.append((module, name))
    mods = {m for m, _ in out}
    kept = []
    for modname, name in out:
        mod = importlib.import_module(modname)
        obj = getattr(mod, name, None)
        if obj is None or getattr(obj, "__module__", None) != modname:
            continue            # another module's name quoted in the text
        kept.append((modname, name))
    assert {"icedem.io", "icedem.fragments", "icedem.analysis", "icedem.plot",
            "icedem.lattice", "icedem.moduli", "icedem.calving", "icedem.plan",
            "icedem.cliff", "icedem.material"} <= mods
    return kept


API = documented_api()


def _signature_params(obj):
    """(parameters to document, function whose hints are checked, is a class)."""
    if inspect.isclass(obj):
        if dataclasses.is_dataclass(obj):
            names = [f.name for f in dataclasses.fields(obj) if f.init]
            return names, None, True
        if issubclass(obj, tuple) and hasattr(obj, "_fields"):
            return list(obj._fields), None, True
        fn = obj.__init__
        params = list(inspect.signature(fn).parameters.values())[1:]
    else:
        fn = obj
        params = list(inspect.signature(fn).parameters.values())
    names = []
    for p in params:
        if p.kind is p.VAR_POSITIONAL:
            names.append("*" + p.name)
        elif p.kind is p.VAR_KEYWORD:
            names.append("**" + p.name)
        else:
            names.append(p.name)
    return names, fn, inspect.isclass(obj)


def _doc_param_names(section):
    names = []
    for p in section:
        for n in p.name.split(","):
            n = n.strip()
            if n:
                names.append(n.replace("\\*", "*"))
    return names


def test_api_list_is_complete():
    names = {n for _, n in API}
    assert {"read_dump", "universe", "fit_power_law", "FragmentAnalysis", "ProfileAnalysis",
            "plot_frame", "animate", "moduli_from_beams", "delaunay_beams"} <= names
    assert len(API) >= 35


@pytest.mark.parametrize("modname,name", API, ids=[f"{m}.{n}" for m, n in API])
def test_numpydoc_docstring_and_type_hints(modname, name):
    obj = getattr(importlib.import_module(modname), name)
    with warnings.catch_warnings():
        warnings.simplefilter("error")            # numpydoc warns of unknown sections
        doc = (docscrape.ClassDoc(obj, config={"show_class_members": False})
               if inspect.isclass(obj) else docscrape.FunctionDoc(obj))
    assert doc["Summary"] and "".join(doc["Summary"]).strip(), f"{name}: no summary line"
    params, fn, is_class = _signature_params(obj)
    documented = _doc_param_names(doc["Parameters"]) + (
        _doc_param_names(doc["Attributes"]) if is_class and fn is None else [])
    missing = [p for p in params if p not in documented]
    assert not missing, f"{modname}.{name}: parameters not in the docstring: {missing}"
    extra = [p for p in _doc_param_names(doc["Parameters"]) if p not in params]
    assert not extra, f"{modname}.{name}: documented parameters that do not exist: {extra}"

    if fn is None:                           # dataclass / named tuple: field annotations
        hints = getattr(obj, "__annotations__", {})
        unhinted = [p for p in params if p not in hints]
        assert not unhinted, f"{modname}.{name}: fields without type hints: {unhinted}"
        return
    sig = inspect.signature(fn)
    unhinted = [p.name for p in sig.parameters.values()
                if p.name != "self" and p.annotation is inspect.Parameter.empty]
    assert not unhinted, f"{modname}.{name}: parameters without type hints: {unhinted}"
    if not is_class:
        assert sig.return_annotation is not inspect.Signature.empty, \
            f"{modname}.{name}: no return type hint"
        if sig.return_annotation not in (None, "None"):
            assert doc["Returns"] or doc["Yields"], f"{modname}.{name}: no Returns section"
