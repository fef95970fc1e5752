// Validates one GLB with the Khronos glTF validator and prints its counts as one JSON line:
// {"errors":E,"warnings":W,"infos":I,"hints":H,"codes":{CODE:count,...}}. Exit 1 if the
// file cannot be read or validated at all.
//   node tests/gltf/validate.js FILE.glb
const validator = require('gltf-validator');
const fs = require('fs');

const path = process.argv[2];
if (!path) {
  console.error('usage: node validate.js FILE.glb');
  process.exit(1);
}
const bytes = new Uint8Array(fs.readFileSync(path));
validator.validateBytes(bytes, {maxIssues: 0}).then((report) => {
  const codes = {};
  for (const m of report.issues.messages) codes[m.code] = (codes[m.code] || 0) + 1;
  console.log(JSON.stringify({
    errors: report.issues.numErrors,
    warnings: report.issues.numWarnings,
    infos: report.issues.numInfos,
    hints: report.issues.numHints,
    codes,
  }));
}).catch((e) => {
  console.error(`${path}: ${e}`);
  process.exit(1);
});
