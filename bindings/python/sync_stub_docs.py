"""The type stubs' docstrings are the module's own: this script writes, into
every class, method, property and function of python/asv_fixed_time/*.pyi,
the docstring `help()` shows for it (inspect.getdoc of the installed
module), so an editor's completion and hover say what help() says. The
signatures are hand-written and checked by mypy.stubtest; the docstrings
come from the Rust doc comments through PyO3 and are copied, not written
twice.

    python3 bindings/python/sync_stub_docs.py          # rewrite the stubs
    python3 bindings/python/sync_stub_docs.py --check  # exit 1 if a docstring differs

The test `test_stubs.py::test_the_stub_docstrings_are_help` runs the check.
"""

from __future__ import annotations

import argparse
import ast
import inspect
import pathlib
import sys

import asv_fixed_time as asv

STUBS = pathlib.Path(__file__).resolve().parent / "python" / "asv_fixed_time"


def runtime(path: list[str]):
    """The installed object at `path` (class, then attribute), or None."""
    obj = asv
    for name in path:
        # vars() first: a property or staticmethod as defined, not as bound.
        space = vars(obj) if inspect.isclass(obj) else None
        if space is not None and name in space:
            obj = space[name]
        elif hasattr(obj, name):
            obj = getattr(obj, name)
        else:
            return None
    return obj


def wanted(path: list[str]) -> str | None:
    """The docstring the stub should carry at `path`: help()'s, if any."""
    if path[-1].startswith("_") or len(path) > 2:
        return None
    obj = runtime(path)
    if obj is None:
        return None
    # The function inside a property, staticmethod or classmethod: the
    # wrappers' own docstrings are Python's generic ones.
    if isinstance(obj, property):
        obj = obj.fget
    elif isinstance(obj, (staticmethod, classmethod)):
        obj = obj.__func__
    doc = inspect.getdoc(obj)
    if not doc or (inspect.isclass(obj) and not path[0][:1].isupper()):
        return None
    # A class without its own docstring inherits object's; PyO3 methods
    # without one get a generic text: neither is the module's.
    if doc == inspect.getdoc(object) or doc.startswith(("Return ", "Implement ")):
        return None
    return doc


def literal(doc: str, indent: str) -> str:
    body = doc.replace("\\", "\\\\").replace('"""', '\\"\\"\\"')
    lines = body.split("\n")
    if len(lines) == 1:
        return f'{indent}"""{body}"""'
    inner = "\n".join((indent + l) if l else "" for l in lines)
    return f'{indent}"""{inner.lstrip()}\n{indent}"""'


def edits(tree: ast.Module, lines: list[str]):
    """(start line, end line, replacement text) for every docstring to write."""
    out = []

    def visit(node, path):
        for child in node.body:
            if isinstance(child, (ast.ClassDef, ast.FunctionDef)):
                here = path + [child.name]
                # A property's setter shares the getter's name: skip it.
                if any(isinstance(d, ast.Attribute) and d.attr == "setter" for d in child.decorator_list):
                    continue
                doc = wanted(here)
                if doc is not None:
                    first = child.body[0]
                    indent = " " * (child.col_offset + 4)
                    has_doc = isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) \
                        and isinstance(first.value.value, str)
                    if has_doc:
                        if ast.get_docstring(child, clean=True) != doc:
                            out.append((first.lineno, first.end_lineno, literal(doc, indent), None))
                    elif isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) \
                            and first.value.value is Ellipsis and len(child.body) == 1:
                        # `def f(...) -> T: ...` becomes `def f(...) -> T:` and the docstring.
                        out.append((first.lineno, first.end_lineno, literal(doc, indent), first.col_offset))
                    else:
                        out.append((first.lineno, first.lineno - 1, literal(doc, indent), None))
                if isinstance(child, ast.ClassDef):
                    visit(child, here)

    visit(tree, [])
    return out


def sync(path: pathlib.Path) -> tuple[str, int]:
    text = path.read_text()
    lines = text.split("\n")
    changes = edits(ast.parse(text), lines)
    for start, end, new, col in sorted(changes, key=lambda c: -c[0]):
        if col is not None:
            head = lines[start - 1][:col].rstrip()
            lines[start - 1:end] = [head, new]
        else:
            lines[start - 1:end] = [new]
    return "\n".join(lines), len(changes)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if a docstring differs")
    parser.add_argument("--stubs", type=pathlib.Path, default=STUBS, help="the folder of .pyi files")
    args = parser.parse_args()
    stale = 0
    for path in sorted(args.stubs.glob("*.pyi")):
        new, n = sync(path)
        if n and args.check:
            print(f"{path.name}: {n} docstrings differ from help()")
        elif n:
            path.write_text(new)
            print(f"{path.name}: {n} docstrings written")
        stale += n
    return 1 if stale and args.check else 0


if __name__ == "__main__":
    sys.exit(main())
