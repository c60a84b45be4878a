"""Habits the suite keeps: ruff (lint and format) over the repository and mypy over tdfg/.

Each check is skipped only where its tool is not installed (the test extra installs both)."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _tool(name):
    exe = Path(sys.executable).parent / name
    path = str(exe) if exe.exists() else shutil.which(name)
    if path is None:
        pytest.skip(f"{name} is not installed (pip install -e '.[test]')")
    return path


@pytest.mark.parametrize("args", [["check", "."], ["format", "--check", "."]], ids=["lint", "format"])
def test_ruff(args):
    res = subprocess.run([_tool("ruff"), *args], cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr


def test_mypy():
    res = subprocess.run([_tool("mypy")], cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr


MAX_MODULE_LINES = 620  # a module reads as one job (docs: README "Layout")
MAX_FUNCTION_CODE_LINES = 80  # a function's code, its docstring aside (numpydoc sections are long)


def _functions(tree):
    import ast

    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            first = body[0]
            doc = isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
            start = body[1].lineno if doc and len(body) > 1 else node.lineno
            yield node.name, node.end_lineno - start + 1


def test_modules_and_functions_stay_small():
    """No module of tdfg/ over MAX_MODULE_LINES lines and no function with more than
    MAX_FUNCTION_CODE_LINES lines of code: a longer one is split into its steps."""
    import ast

    long_modules, long_functions = [], []
    for path in sorted((ROOT / "tdfg").rglob("*.py")):
        text = path.read_text()
        rel = path.relative_to(ROOT)
        if text.count("\n") > MAX_MODULE_LINES:
            long_modules.append(f"{rel}: {text.count(chr(10))} lines")
        for name, lines in _functions(ast.parse(text)):
            if lines > MAX_FUNCTION_CODE_LINES:
                long_functions.append(f"{rel}:{name}: {lines} lines of code")
    assert not long_modules and not long_functions, long_modules + long_functions
