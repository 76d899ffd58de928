// Runs the Khronos glTF-Validator (npm gltf-validator, installed by scripts/bootstrap.sh) on
// each file given and prints one JSON line per file: its errors, warnings and first messages.
//   NODE_PATH=BUILD/npm/node_modules node scripts/validate-gltf.js FILE...
// Exit 0 when every file was validated (whatever it holds), 2 when the validator is missing.
'use strict';
const fs = require('fs');
const path = require('path');
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('gltf-validator is not installed (scripts/bootstrap.sh installs it from npm; was npm reachable?)');
  process.exit(2);
}
(async () => {
  for (const file of process.argv.slice(2)) {
    const dir = path.dirname(file);
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      externalResourceFunction: (uri) =>
        new Promise((resolve, reject) => {
          try {
            resolve(new Uint8Array(fs.readFileSync(path.join(dir, decodeURIComponent(uri)))));
          } catch (e) {
            reject(e.toString());
          }
        }),
    });
    const issues = report.issues;
    const messages = issues.messages.filter((m) => m.severity <= 1).slice(0, 5)
      .map((m) => `${m.code} ${m.pointer || ''}: ${m.message}`);
    console.log(JSON.stringify({file, errors: issues.numErrors, warnings: issues.numWarnings, messages}));
  }
})();
