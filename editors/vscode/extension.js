// The VS Code client of `wingc lsp`: starts the language server for .wing files and
// restarts it when its settings change (docs/editor.md).
"use strict";
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client = null;

/** The server command from the settings `wing.server.path` and `wing.server.extraArgs`. */
function serverOptions() {
  const config = vscode.workspace.getConfiguration("wing.server");
  const command = config.get("path") || "wingc";
  const args = [...(config.get("extraArgs") || []), "lsp"];
  return { command, args };
}

async function start(context) {
  client = new LanguageClient(
    "wingc",
    "wingc language server",
    serverOptions(),
    {
      documentSelector: [{ scheme: "file", language: "wing" }, { scheme: "untitled", language: "wing" }],
      outputChannelName: "wingc",
    }
  );
  try {
    await client.start();
  } catch (e) {
    const path = serverOptions().command;
    vscode.window.showErrorMessage(
      `Could not start the wingc language server (\`${path} lsp\`): ${e.message}. ` +
        "Install wingc (cargo install --path .) or set wing.server.path to its full path."
    );
  }
}

async function restart(context) {
  if (client) {
    const old = client;
    client = null;
    await old.stop().catch(() => {});
  }
  await start(context);
}

exports.activate = async function activate(context) {
  context.subscriptions.push(
    vscode.commands.registerCommand("wing.restartServer", () => restart(context)),
    vscode.workspace.onDidChangeConfiguration((e) => {
      if (e.affectsConfiguration("wing.server")) restart(context);
    })
  );
  await start(context);
};

exports.deactivate = function deactivate() {
  return client ? client.stop() : undefined;
};
