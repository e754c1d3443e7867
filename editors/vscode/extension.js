// The VS Code client of `fuzzy lsp`: start the server over stdio for .rules files.
// Not published; see the README's "Editors" section to run it from this folder.
const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const [command, ...args] = vscode.workspace.getConfiguration("fuzzyrules").get("server.command");
  const server = { command, args, transport: TransportKind.stdio };
  client = new LanguageClient("fuzzyrules", "fuzzyrules (fuzzy lsp)", server, {
    documentSelector: [{ scheme: "file", language: "fuzzyrules" }, { scheme: "untitled", language: "fuzzyrules" }],
  });
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
