"""Griffe extension for the documentation site: Sphinx roles in docstrings become links.

The docstrings are numpydoc with reStructuredText markup, which is what ``help()`` and
IDEs show. mkdocstrings renders docstrings as Markdown, where ``:func:`critical_speed```
would come out as the literal text ``:func:`` before the name. This extension rewrites
each role ``:func:`name``` (also ``:class:``, ``:meth:``, ``:attr:``, ``:data:``,
``:mod:``, ``:exc:``, ``:obj:``; ``~`` shows the last component only) into an optional
cross-reference to the documented object: a link where the object is on a page of the
site, plain code where it is not. A bare ``::`` that closes a paragraph becomes ``:``.

Relative names are resolved as Sphinx does: a member of the enclosing class, a member of
the enclosing module, then a name that the package exports (``bogie_rs.<name>``, which is
where the API pages document it).

Used from mkdocs.yml (``plugins.mkdocstrings.handlers.python.options.extensions``).
"""

from __future__ import annotations

import html
import re
from typing import Any

import griffe

ROLE = re.compile(r":(?:py:)?(?:func|class|meth|attr|data|mod|exc|obj):`(~?)([\w.]+)(\(\))?`")
DOUBLE_COLON = re.compile(r"(\S)::$", re.MULTILINE)


def _exported(pkg: griffe.Module) -> dict[str, str]:
    """Canonical path -> ``<package>.<name>`` for every name in the package's ``__all__``."""
    out = {}
    for name in pkg.exports or ():
        member = pkg.members.get(str(name))
        if member is not None:
            canonical = member.target_path if member.is_alias else member.path
            out[canonical] = f"{pkg.name}.{name}"
    return out


def _canonical(path: str, pkg: griffe.Module) -> str | None:
    """The canonical path of the object at ``path`` (dotted, from the package), or None."""
    if path == pkg.name:
        return path
    try:
        found = pkg[path[len(pkg.name) + 1 :]]
    except Exception:  # griffe raises KeyError or an alias-resolution error
        return None
    return found.target_path if found.is_alias else found.path


def _resolve(target: str, obj: griffe.Object, pkg: griffe.Module, exported: dict[str, str]) -> str:
    """The identifier under which the API pages document ``target`` seen from ``obj``."""
    root = pkg.name + "."
    candidates = []
    if target.startswith(root) or target == pkg.name:
        candidates.append(target)
    else:
        scope: griffe.Object | None = obj if obj.is_class or obj.is_module else obj.parent
        while scope is not None:
            candidates.append(f"{scope.path}.{target}")
            scope = scope.parent
    for candidate in candidates:
        canonical = _canonical(candidate, pkg)
        if canonical is None:
            continue
        parts = canonical.split(".")
        for cut in range(len(parts), 0, -1):
            head = ".".join(parts[:cut])
            if head in exported:
                return ".".join([exported[head], *parts[cut:]])
        return canonical
    return target


class SphinxRoles(griffe.Extension):
    """Rewrite Sphinx roles of every docstring in the package into Markdown links."""

    def on_package(self, *, pkg: griffe.Module, **kwargs: Any) -> None:
        exported = _exported(pkg)
        seen: set[int] = set()

        def visit(obj: griffe.Object) -> None:
            if id(obj) in seen:
                return
            seen.add(id(obj))
            if obj.docstring is not None:
                obj.docstring.value = self.rewrite(obj.docstring.value, obj, pkg, exported)
            for member in obj.members.values():
                if not member.is_alias:
                    visit(member)

        visit(pkg)

    @staticmethod
    def rewrite(text: str, obj: griffe.Object, pkg: griffe.Module, exported: dict[str, str]) -> str:
        """``text`` with its roles as optional cross-references."""

        def link(match: re.Match[str]) -> str:
            short, target, call = match.group(1), match.group(2), match.group(3) or ""
            shown = target.rsplit(".", 1)[-1] if short else target
            ident = _resolve(target, obj, pkg, exported)
            return (
                f'<autoref identifier="{html.escape(ident)}" optional>'
                f"<code>{html.escape(shown + call)}</code></autoref>"
            )

        return DOUBLE_COLON.sub(r"\1:", ROLE.sub(link, text))
