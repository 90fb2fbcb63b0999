"""The binding mirrors the core (issue 16): every binding file has a core twin of the same name,
exposed as the submodule ``marine._core.<name>``, whose functions and classes say so.

Read from the source tree and the built module, so a new binding file without a core module, a
file that is not registered, or a class left in the wrong module fails here.
"""

from __future__ import annotations

import importlib
import inspect
import types
from pathlib import Path

import pytest

from marine import _core

ROOT = Path(__file__).resolve().parents[2]
BINDING = ROOT / "crates" / "marine-py" / "src"
CORE = ROOT / "crates" / "marine-core" / "src"
#: binding infrastructure, not bindings of a core module
INFRA = {"lib", "convert", "errors", "arg_names"}


def _binding_modules() -> list[str]:
    top = sorted(p.stem for p in BINDING.glob("*.rs") if p.stem not in INFRA)
    studies = sorted(p.stem for p in (BINDING / "studies").glob("*.rs") if p.stem != "mod")
    return top + ["studies"] + [f"studies.{s}" for s in studies]


def _core_twin(name: str) -> Path:
    parts = name.split(".")
    base = CORE.joinpath(*parts)
    return base.with_suffix(".rs") if base.with_suffix(".rs").is_file() else base / "mod.rs"


@pytest.mark.parametrize("name", _binding_modules())
def test_every_binding_file_has_a_core_twin(name: str) -> None:
    assert _core_twin(name).is_file(), f"crates/marine-py/src/{name.replace('.', '/')}.rs binds no core module"


@pytest.mark.parametrize("name", [n for n in _binding_modules() if not n.startswith("studies.")])
def test_every_binding_file_is_an_importable_submodule(name: str) -> None:
    mod = importlib.import_module(f"marine._core.{name}")
    assert getattr(_core, name) is mod
    stub = ROOT / "python" / "marine" / "_core" / f"{name}.pyi"
    assert stub.is_file(), f"no stub {stub.name} for marine._core.{name}"
    for attr, obj in vars(mod).items():
        if inspect.isclass(obj):
            assert obj.__module__ == f"marine._core.{name}", f"{name}.{attr} declares {obj.__module__}"


def test_the_top_level_holds_only_constants_and_submodules() -> None:
    public = {n: v for n, v in vars(_core).items() if not n.startswith("_")}
    loose = sorted(n for n, v in public.items() if not isinstance(v, types.ModuleType | float))
    assert loose == []
    subs = {n for n, v in public.items() if isinstance(v, types.ModuleType)}
    assert subs == {n for n in _binding_modules() if not n.startswith("studies.")}
