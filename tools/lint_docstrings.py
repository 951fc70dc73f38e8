"""numpydoc validation of the library modules, with the project's three exemptions.

``python tools/lint_docstrings.py FILE...`` runs numpydoc's own checks (the
``[tool.numpydoc_validation]`` table of pyproject.toml) on every module, class and function,
except where a docstring would only repeat the code:

* closures (a function defined inside a function): private by construction;
* one-line properties (a ``@property`` whose body is one statement): the name says it;
* overrides (``@override`` from typing_extensions): the base method documents them.

Exit status 1 when any finding remains, as ``numpydoc lint``.
"""

from __future__ import annotations

import ast
import sys

from numpydoc.hooks import validate_docstrings as hook

_Func = ast.FunctionDef | ast.AsyncFunctionDef


def _decorator_names(node: _Func) -> set[str]:
    names = set()
    for dec in node.decorator_list:
        target = dec.func if isinstance(dec, ast.Call) else dec
        if isinstance(target, ast.Name):
            names.add(target.id)
        elif isinstance(target, ast.Attribute):
            names.add(target.attr)
    return names


def _body_without_docstring(node: _Func) -> list[ast.stmt]:
    body = list(node.body)
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        body = body[1:]
    return body


def exempt(node: ast.AST, stack: list[ast.AST]) -> bool:
    """Whether ``node`` (inside ``stack``) is a closure, a one-line property or an override.

    Parameters
    ----------
    node : ast.AST
        The definition being visited.
    stack : list of ast.AST
        Its enclosing definitions, outermost first (the module first).

    Returns
    -------
    bool
        True when the node needs no docstring of its own.
    """
    if not isinstance(node, _Func):
        return False
    if any(isinstance(parent, _Func) for parent in stack):
        return True
    decorators = _decorator_names(node)
    if "override" in decorators:
        return True
    return "property" in decorators and len(_body_without_docstring(node)) <= 1


class ExemptingVisitor(hook.DocstringVisitor):
    """numpydoc's visitor that skips the exempt definitions and everything inside them."""

    def visit(self, node: ast.AST) -> None:  # noqa: D102 - numpydoc's own visit, plus the rule
        if exempt(node, self.stack):
            return
        super().visit(node)


def main(files: list[str]) -> int:
    """Validate ``files``; print findings to stderr like ``numpydoc lint``.

    Parameters
    ----------
    files : list of str
        Python files to check.

    Returns
    -------
    int
        1 when anything was found, else 0.
    """
    hook.DocstringVisitor = ExemptingVisitor  # type: ignore[misc]
    return hook.run_hook(files)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
