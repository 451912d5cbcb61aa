"""What ``run_case`` does with a written case, fingerprinted for the campaign's run ids.

A case's files say what OpenFOAM is asked to solve (the campaign fingerprints them by writing
reference cases, ``rovhydro.campaign._fingerprint``); what the runner then does also moves the
answer: the mesh audit's automatic refinement and its threshold logic, the mesh made again
without layers, the retries, the stopping rule's judgement and the force statistics stored.
:func:`runner_fingerprint` hashes the code of the modules that do it, as normalised source
(``ast.unparse`` of the parsed module with its docstrings removed): a comment, a docstring or
a blank line does not change it, a changed statement does.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import importlib
import inspect

# the modules of run_case's behaviour after the case is written (the writers are the
# campaign's reference cases); rovhydro.cfd.<name>
RUN_MODULES = ("_runner", "_audit", "_forces", "_status")
FINGERPRINT_LENGTH = 16  # hex digits of the SHA-256 kept


def _without_docstrings(tree: ast.Module) -> ast.Module:
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            if ast.get_docstring(node, clean=False) is not None:
                node.body = node.body[1:] or [ast.Pass()]
    return tree


def normalised_code(source: str) -> str:
    """Python ``source`` as its statements: parsed, docstrings removed, unparsed (comments,
    blank lines and formatting do not survive the parse)."""
    return ast.unparse(_without_docstrings(ast.parse(source)))


def code_text(module_name: str) -> str:
    """The normalised code of ``rovhydro.cfd.<module_name>``."""
    module = importlib.import_module(f"rovhydro.cfd.{module_name}")
    return normalised_code(inspect.getsource(module))


@functools.cache
def runner_fingerprint() -> str:
    """SHA-256 (first :data:`FINGERPRINT_LENGTH` hex digits) of the normalised code of
    :data:`RUN_MODULES`."""
    digest = hashlib.sha256()
    for name in RUN_MODULES:
        digest.update(name.encode() + b"\0" + code_text(name).encode() + b"\0")
    return digest.hexdigest()[:FINGERPRINT_LENGTH]
