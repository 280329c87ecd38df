// Runs the Khronos glTF-Validator (npm gltf-validator, installed by scripts/setup.sh into
// tools/node_modules) on one .glb/.gltf and prints a JSON summary on stdout:
//   {"file": ..., "errors": n, "warnings": n, "infos": n, "hints": n,
//    "messages": [{"code", "severity", "pointer", "message"}]}
// Exit status 0 when the validator ran (whatever it found), 1 when it could not run.
// Usage: node tests/tools/validate_gltf.mjs FILE [--validator-dir DIR]
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const args = process.argv.slice(2);
if (args.length < 1) {
  console.error('usage: node validate_gltf.mjs FILE [--validator-dir DIR]');
  process.exit(1);
}
const file = path.resolve(args[0]);
const here = path.dirname(fileURLToPath(import.meta.url));
let validatorDir = path.resolve(here, '../../tools/node_modules/gltf-validator');
const at = args.indexOf('--validator-dir');
if (at >= 0 && args[at + 1]) validatorDir = path.resolve(args[at + 1]);

const require = createRequire(import.meta.url);
let validator;
try {
  validator = require(validatorDir);
} catch (error) {
  console.error(`gltf-validator not found at ${validatorDir}: run scripts/setup.sh (${error.message})`);
  process.exit(1);
}

const severities = ['error', 'warning', 'info', 'hint'];
try {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 1000,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, data) =>
          err ? reject(err.toString()) : resolve(new Uint8Array(data)));
      }),
  });
  const issues = report.issues;
  console.log(JSON.stringify({
    file,
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    hints: issues.numHints,
    messages: issues.messages.map((m) => ({
      code: m.code, severity: severities[m.severity] ?? String(m.severity), pointer: m.pointer ?? null,
      message: m.message,
    })),
  }));
} catch (error) {
  console.error(`validation of ${file} failed: ${error}`);
  process.exit(1);
}
