"""Seeded random edit sequences never crash the server and every request answers
within a bound; the latency of each request on the triangular model is measured."""

import asyncio
import json
import os
import random
import statistics
import time

from conftest import ROOT
from lsprotocol import types
from pytest_lsp import LanguageClient

TRIANGULAR = (ROOT / "models" / "triangular.wing").read_text()
# Longest acceptable wait for one answer, seconds; a server slower than this is hung.
ANSWER_BOUND = 10.0
PIECES = ["(", ")", "[", "]", "{", "}", ",", "=", "..", "#", "\n", " ", "-", "^", "*", "1e", "0.5",
          "k", "wing", "param", "body", "[kg/m^3]", "é", "😀", ";", ":", "polygon((0,0),", "1e999"]
LATENCY_FILE = os.environ.get("WINGC_LSP_LATENCY", str(ROOT / "target" / "lsp-latency.json"))


def doc(uri):
    return types.TextDocumentIdentifier(uri=uri)


def requests(client: LanguageClient, uri: str, pos: types.Position):
    """One coroutine per request kind at a position."""
    d = doc(uri)
    return {
        "hover": lambda: client.text_document_hover_async(types.HoverParams(text_document=d, position=pos)),
        "completion": lambda: client.text_document_completion_async(types.CompletionParams(text_document=d, position=pos)),
        "definition": lambda: client.text_document_definition_async(types.DefinitionParams(text_document=d, position=pos)),
        "references": lambda: client.text_document_references_async(
            types.ReferenceParams(text_document=d, position=pos, context=types.ReferenceContext(include_declaration=True))),
        "documentSymbol": lambda: client.text_document_document_symbol_async(types.DocumentSymbolParams(text_document=d)),
        "formatting": lambda: client.text_document_formatting_async(
            types.DocumentFormattingParams(text_document=d, options=types.FormattingOptions(tab_size=2, insert_spaces=True))),
    }


async def answered(coro):
    return await asyncio.wait_for(coro, ANSWER_BOUND)


async def test_random_edits_never_crash_or_hang(client: LanguageClient):
    rng = random.Random(17)
    uri = "file:///tmp/random.wing"
    text = TRIANGULAR
    client.text_document_did_open(types.DidOpenTextDocumentParams(
        text_document=types.TextDocumentItem(uri=uri, language_id="wing", version=1, text=text)))
    for step in range(250):
        lines = text.split("\n")
        line = rng.randrange(len(lines))
        col = rng.randrange(len(lines[line]) + 1)
        end_col = min(len(lines[line]), col + rng.randrange(8))
        insert = rng.choice(PIECES) if rng.random() < 0.6 else ""
        # the client keeps its own copy, as an editor does (ASCII columns are UTF-16 columns
        # here only for ASCII lines; the server clamps the rest)
        start = sum(len(l) + 1 for l in lines[:line]) + col
        end = sum(len(l) + 1 for l in lines[:line]) + end_col
        text = text[:start] + insert + text[end:]
        client.text_document_did_change(types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=step + 2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=text)]))
        pos = types.Position(line=rng.randrange(len(lines) + 2), character=rng.randrange(80))
        kind = rng.choice(list(requests(client, uri, pos)))
        await answered(requests(client, uri, pos)[kind]())
    # still alive and still right: a valid file again has no diagnostics
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=1000),
        content_changes=[types.TextDocumentContentChangeWholeDocument(text=TRIANGULAR)]))
    # the model is formatted: no edits once the server has the final text
    assert list(await answered(requests(client, uri, types.Position(line=0, character=0))["formatting"]())) == []
    deadline = time.monotonic() + ANSWER_BOUND
    while list(client.diagnostics.get(uri, [None])) != [] and time.monotonic() < deadline:
        await asyncio.sleep(0.01)
    assert list(client.diagnostics[uri]) == []


async def test_latency_per_request_on_the_triangular_model(client: LanguageClient):
    uri = "file:///tmp/latency.wing"
    client.text_document_did_open(types.DidOpenTextDocumentParams(
        text_document=types.TextDocumentItem(uri=uri, language_id="wing", version=1, text=TRIANGULAR)))
    await answered(client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS))
    pos = types.Position(line=TRIANGULAR[: TRIANGULAR.index("rho * d^2")].count("\n"), character=9)
    rounds = 30
    results = {}
    for kind in requests(client, uri, pos):
        times = []
        for _ in range(rounds):
            t0 = time.perf_counter()
            await answered(requests(client, uri, pos)[kind]())
            times.append((time.perf_counter() - t0) * 1e3)
        results[kind] = times
    # an edit: from the change to its diagnostics (the whole check: parse, units, lattice)
    times = []
    for version in range(2, 2 + rounds):
        t0 = time.perf_counter()
        client.text_document_did_change(types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=version),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=TRIANGULAR + "#" * version)]))
        await answered(client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS))
        times.append((time.perf_counter() - t0) * 1e3)
    results["didChange->diagnostics"] = times
    summary = {k: {"median_ms": round(statistics.median(v), 3), "max_ms": round(max(v), 3), "n": len(v)}
               for k, v in results.items()}
    os.makedirs(os.path.dirname(LATENCY_FILE), exist_ok=True)
    with open(LATENCY_FILE, "w") as f:
        json.dump(summary, f, indent=2)
    assert all(len(v) == rounds for v in results.values())


class _CountingDiagnostics(dict):
    """The client's diagnostics table, counting the notifications per document."""

    def __init__(self, base):
        super().__init__(base)
        self.published = {}

    def __setitem__(self, uri, diagnostics):
        self.published[uri] = self.published.get(uri, 0) + 1
        super().__setitem__(uri, diagnostics)


async def test_a_burst_of_edits_is_analysed_once(client: LanguageClient):
    # over stdio: the server waits for the edits to pause instead of analysing each one
    counting = _CountingDiagnostics(client.diagnostics)
    client.diagnostics = counting
    uri = "file:///tmp/burst.wing"
    client.text_document_did_open(types.DidOpenTextDocumentParams(
        text_document=types.TextDocumentItem(uri=uri, language_id="wing", version=1, text=TRIANGULAR)))
    for v in range(2, 22):
        client.text_document_did_change(types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=v),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=TRIANGULAR + f"# edit {v}\n")]))
    deadline = time.monotonic() + ANSWER_BOUND
    while counting.published.get(uri, 0) == 0 and time.monotonic() < deadline:
        await asyncio.sleep(0.05)
    await asyncio.sleep(1.0)
    published = counting.published.get(uri, 0)
    assert 1 <= published <= 3, f"{published} publications for 21 versions sent at once"
