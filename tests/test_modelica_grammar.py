"""Every library file parses with an independent Modelica 3 grammar (ANTLR, from modelica-builder).

rumoca compiles the library in the other tests; this second parser, written from the
Modelica language specification by other authors, guards against rumoca accepting
syntax that stricter tools such as OpenModelica reject.
"""
from __future__ import annotations

from pathlib import Path

import pytest
from antlr4 import CommonTokenStream, InputStream
from antlr4.error.ErrorListener import ErrorListener
from modelica_builder.modelica_parser.modelicaLexer import modelicaLexer
from modelica_builder.modelica_parser.modelicaParser import modelicaParser

from kaplantools.paths import LIBRARY_DIR

FILES = sorted(LIBRARY_DIR.rglob("*.mo"))


class _Collect(ErrorListener):
    def __init__(self) -> None:
        self.errors: list[str] = []

    def syntaxError(self, recognizer, offendingSymbol, line, column, msg, e) -> None:  # noqa: N802 (ANTLR API)
        self.errors.append(f"{line}:{column} {msg}")


def syntax_errors(text: str) -> list[str]:
    collector = _Collect()
    lexer = modelicaLexer(InputStream(text))
    lexer.removeErrorListeners()
    lexer.addErrorListener(collector)
    parser = modelicaParser(CommonTokenStream(lexer))
    parser.removeErrorListeners()
    parser.addErrorListener(collector)
    parser.stored_definition()
    return collector.errors


def test_the_grammar_rejects_a_missing_semicolon() -> None:
    assert syntax_errors("model X\n  Real x\nequation\n  x = 1;\nend X;\n")


def test_the_library_has_files_to_check() -> None:
    assert len(FILES) > 40


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(LIBRARY_DIR)))
def test_library_file_parses(path: Path) -> None:
    assert syntax_errors(path.read_text(encoding="utf-8")) == []
