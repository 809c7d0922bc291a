// Validates .glb files with Khronos' glTF-Validator (npm `gltf-validator`): prints each
// file's counts of errors, warnings, infos and hints and every error and warning message;
// exits 1 when a file has an error. Usage: node validate_glb.js VALIDATOR_DIR FILE.glb...
"use strict";
const fs = require("fs");
const path = require("path");
const [validatorDir, ...files] = process.argv.slice(2);
if (!validatorDir || files.length === 0) {
  console.error("usage: node validate_glb.js VALIDATOR_DIR FILE.glb...");
  process.exit(2);
}
const validator = require(path.resolve(validatorDir, "node_modules", "gltf-validator"));

(async () => {
  let failed = false;
  for (const file of files) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      maxIssues: 0,
    });
    const i = report.issues;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints ` +
      `(validator ${report.validatorVersion})`);
    for (const m of i.messages) {
      if (m.severity <= 1) console.log(`  ${m.severity === 0 ? "error" : "warning"} ${m.code} at ${m.pointer || "-"}: ${m.message}`);
    }
    if (i.numErrors > 0) failed = true;
  }
  process.exit(failed ? 1 : 0);
})().catch((e) => {
  console.error(`error: ${e}`);
  process.exit(1);
});
