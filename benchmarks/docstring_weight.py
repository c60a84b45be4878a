"""How much docstring the package carries against its code, read from the source (ast, no import).

For every function and method of tdfg/: its docstring's lines (the string literal as written) and
its body's lines of code (the statements after the docstring, blank lines and comment-only lines
left out). Prints the total docstring lines (modules, classes and functions), the number of
functions whose docstring is over 3 x their body, the median of each, and the worst offenders.

    python benchmarks/docstring_weight.py [--top 20] [--json]
"""

from __future__ import annotations

import argparse
import ast
import io
import json
import statistics
import tokenize
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent / "tdfg"


def code_lines(source: str) -> set[int]:
    """Line numbers holding a token other than a comment, a newline or indentation."""
    skip = {tokenize.COMMENT, tokenize.NL, tokenize.NEWLINE, tokenize.INDENT, tokenize.DEDENT, tokenize.ENDMARKER}
    out: set[int] = set()
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type not in skip:
            out.update(range(tok.start[0], tok.end[0] + 1))
    return out


def docstring_node(node: ast.AST) -> ast.Expr | None:
    body = getattr(node, "body", None)
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        if isinstance(body[0].value.value, str):
            return body[0]
    return None


def measure(root: Path = ROOT) -> dict:
    total_doc = 0
    functions = []
    for path in sorted(root.rglob("*.py")):
        source = path.read_text()
        tree = ast.parse(source)
        lines = code_lines(source)
        for node in ast.walk(tree):
            if not isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            doc = docstring_node(node)
            n_doc = 0 if doc is None else doc.end_lineno - doc.lineno + 1  # type: ignore[operator]
            total_doc += n_doc
            if isinstance(node, ast.Module | ast.ClassDef):
                continue
            stmts = node.body[1:] if doc is not None else node.body
            body = set()
            for s in stmts:
                body.update(x for x in range(s.lineno, s.end_lineno + 1) if x in lines)  # type: ignore[operator]
            rel = path.relative_to(root.parent)
            functions.append({"where": f"{rel}:{node.lineno} {node.name}", "doc": n_doc, "body": len(body)})
    heavy = [f for f in functions if f["doc"] > 3 * f["body"]]
    documented = [f for f in functions if f["doc"]]
    return {
        "docstring_lines": total_doc,
        "functions": len(functions),
        "over_3x_body": len(heavy),
        "median_doc_lines": statistics.median(f["doc"] for f in documented),
        "median_body_lines": statistics.median(f["body"] for f in documented),
        "worst": sorted(heavy, key=lambda f: f["doc"] - 3 * f["body"], reverse=True),
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--top", type=int, default=20)
    p.add_argument("--json", action="store_true")
    a = p.parse_args()
    m = measure()
    if a.json:
        print(json.dumps({k: v for k, v in m.items() if k != "worst"}))
        return
    print(
        f"docstring lines {m['docstring_lines']}; functions {m['functions']}, {m['over_3x_body']} with a "
        f"docstring over 3 x their body; median {m['median_doc_lines']} docstring lines for "
        f"{m['median_body_lines']} of body (documented functions)"
    )
    for f in m["worst"][: a.top]:
        print(f"  {f['doc']:4d} doc {f['body']:4d} body  {f['where']}")


if __name__ == "__main__":
    main()
