"""The `wingc lsp` server under a real client (pytest-lsp), started per test."""

import os
import pathlib

import pytest_lsp
from lsprotocol import types
from pytest_lsp import ClientServerConfig, LanguageClient

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The binary under test: $WINGC, else the release build of this checkout.
WINGC = os.environ.get("WINGC", str(ROOT / "target" / "release" / "wingc"))


@pytest_lsp.fixture(config=ClientServerConfig(server_command=[WINGC, "lsp"]))
async def client(lsp_client: LanguageClient):
    await lsp_client.initialize_session(
        types.InitializeParams(capabilities=types.ClientCapabilities(), root_uri=ROOT.as_uri())
    )
    yield
    await lsp_client.shutdown_session()
