"""Diagnostics as `wingc check --json`, hover, definition, completion, rename, formatting."""

import json
import subprocess

from conftest import ROOT, WINGC
from lsprotocol import types
from pytest_lsp import LanguageClient

TRIANGULAR = (ROOT / "models" / "triangular.wing").read_text()


async def open_and_diagnose(client: LanguageClient, uri: str, text: str):
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=uri, language_id="wing", version=1, text=text)
        )
    )
    await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    return client.diagnostics[uri]


def position(text: str, needle: str, shift: int = 0) -> types.Position:
    offset = text.index(needle) + shift
    line = text.count("\n", 0, offset)
    return types.Position(line=line, character=offset - (text.rfind("\n", 0, offset) + 1))


async def test_a_unit_error_gets_the_diagnostic_of_check(client: LanguageClient, tmp_path):
    text = TRIANGULAR.replace("param rho = 1000 [kg/m^3]", "param rho = 1000 [kg/m^2]")
    path = tmp_path / "unit_error.wing"
    path.write_text(text)
    check = subprocess.run([WINGC, "check", "--json", str(path)], capture_output=True, text=True)
    assert check.returncode == 1
    expected = json.loads(check.stdout)["diagnostics"]
    assert any("unit" in d["message"] for d in expected), expected
    got = await open_and_diagnose(client, path.as_uri(), text)
    assert len(got) == len(expected)
    for g, e in zip(got, expected):
        assert g.range.start.line == e["line"] - 1
        assert g.range.start.character == e["column"] - 1
        assert g.range.end.line == e["labels"][0]["end"]["line"] - 1
        assert g.range.end.character == e["labels"][0]["end"]["column"] - 1
        assert g.message.splitlines()[0] == e["message"]
        if e["hint"]:
            assert e["hint"] in g.message


async def test_a_valid_model_has_no_diagnostics(client: LanguageClient):
    assert list(await open_and_diagnose(client, "file:///tmp/t.wing", TRIANGULAR)) == []


async def test_hover_definition_completion(client: LanguageClient):
    uri = "file:///tmp/t.wing"
    await open_and_diagnose(client, uri, TRIANGULAR)
    doc = types.TextDocumentIdentifier(uri=uri)
    hover = await client.text_document_hover_async(
        types.HoverParams(text_document=doc, position=position(TRIANGULAR, "rho * d^2", 6))
    )
    assert "param `d`** = 0.01 m" in hover.contents.value
    summary = json.loads(subprocess.run([WINGC, "check", "--json", "triangular"], capture_output=True).stdout)
    right = await client.text_document_hover_async(
        types.HoverParams(text_document=doc, position=position(TRIANGULAR, "right {"))
    )
    wing = summary["wings"][0]
    assert f"{wing['masses']} point masses" in right.contents.value
    assert f"{wing['actuators']} actuators" in right.contents.value
    assert f"{wing['chordwise_joints']} chordwise joints" in right.contents.value
    definition = await client.text_document_definition_async(
        types.DefinitionParams(text_document=doc, position=position(TRIANGULAR, "l_b / 2", 1))
    )
    assert definition.range.start == position(TRIANGULAR, "l_b = 0.20")
    items = await client.text_document_completion_async(
        types.CompletionParams(text_document=doc, position=position(TRIANGULAR, "kg/m^3", 1))
    )
    labels = [i.label for i in items]
    assert "kg" in labels and "Pa" in labels


def apply(text: str, edits) -> str:
    lines = text.split("\n")
    starts = [0]
    for line in lines[:-1]:
        starts.append(starts[-1] + len(line) + 1)
    spans = sorted(
        (
            (starts[e.range.start.line] + e.range.start.character,
             starts[e.range.end.line] + e.range.end.character, e.new_text)
            for e in edits
        ),
        reverse=True,
    )
    for s, e, t in spans:
        text = text[:s] + t + text[e:]
    return text


async def test_rename_and_formatting(client: LanguageClient):
    uri = "file:///tmp/t.wing"
    await open_and_diagnose(client, uri, TRIANGULAR)
    doc = types.TextDocumentIdentifier(uri=uri)
    edit = await client.text_document_rename_async(
        types.RenameParams(text_document=doc, position=position(TRIANGULAR, "rho * d^2"), new_name="density_w")
    )
    renamed = apply(TRIANGULAR, edit.changes[uri])

    def code(text):
        return "\n".join(line.split("#")[0] for line in text.split("\n"))

    assert "rho" not in code(renamed)
    assert code(renamed).count("density_w") == code(TRIANGULAR).count("rho") == len(edit.changes[uri])
    messy = TRIANGULAR.replace("param d = 0.01 [m]", "param  d=0.01   [m] ;")
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=messy)],
        )
    )
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(text_document=doc, options=types.FormattingOptions(tab_size=2, insert_spaces=True))
    )
    assert apply(messy, edits) == TRIANGULAR
