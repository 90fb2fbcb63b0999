"""The API reference pages: one page per public module of ``marine``, rendered by mkdocstrings.

Modules are discovered from the installed package (names starting with ``_`` are private and
skipped), so a module that is added, renamed or removed changes the reference with it. The
compiled core ``marine._core`` gets its own page from its hand-written stubs ``_core/*.pyi`` (one
per submodule), which griffe reads statically; names the public modules re-export from it (``marine.vessels.Vessel3``,
...) are rendered from the same stub.
"""

from __future__ import annotations

import pkgutil

__all__ = ["SKIP", "core_page", "modules", "page"]

#: Not on the API pages: the bundled scenario files (a data folder) and the command line (its
#: own generated reference page, reference/cli.md).
SKIP = {"scenarios", "cli"}


def modules() -> list[str]:
    """Public modules and packages directly under ``marine``, sorted, plus ``marine`` itself."""
    import marine

    names = sorted(m.name for m in pkgutil.iter_modules(marine.__path__) if not m.name.startswith("_"))
    return ["marine", *(f"marine.{n}" for n in names if n not in SKIP)]


def page(module: str) -> str:
    """Markdown of one API page."""
    return f"# `{module}`\n\n::: {module}\n"


def core_page() -> str:
    """The page of the compiled core, from its stub."""
    return (
        "# `marine._core` (compiled core)\n\n"
        "The Rust extension module, built by maturin from `crates/marine-py`. It is private: use "
        "the public modules, which re-export or wrap it. Each submodule `marine._core.<name>` binds "
        "the core module `marine_core::<name>`. Signatures come from the hand-written "
        "stubs `python/marine/_core/*.pyi` (checked against the binary by `mypy.stubtest` in "
        "`make check`). The classes' numpydoc docstrings come from the binary and their "
        "constructor signatures from the stub's `__new__`, which griffe does not match to a "
        "docstring's Parameters section, so that check is off on this page only.\n\n"
        "::: marine._core\n"
        "    options:\n"
        "      filters: ['!^_[^_]']\n"
        "      show_submodules: true\n"
        "      docstring_options:\n"
        "        warn_unknown_params: false\n"
    )
