// Runs Khronos' glTF-Validator on each file given and prints one line per file;
// exits 1 when any file has an error (warnings and infos are printed, not fatal).
// Usage: node validate_gltf.js VALIDATOR_DIR FILE...
const path = require('path');
const fs = require('fs');
const validator = require(path.join(process.argv[2], 'node_modules', 'gltf-validator'));

async function main() {
  let failed = 0;
  const files = process.argv.slice(3);
  for (const file of files) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: file,
      externalResourceFunction: (uri) => Promise.resolve(new Uint8Array(fs.readFileSync(path.join(path.dirname(file), uri)))),
    });
    const issues = report.issues;
    console.log(`${path.basename(file)}: ${issues.numErrors} errors, ${issues.numWarnings} warnings`);
    for (const m of issues.messages.filter((m) => m.severity <= 1).slice(0, 10))
      console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code} ${m.pointer || ''}: ${m.message}`);
    if (issues.numErrors > 0) failed += 1;
  }
  console.log(`${files.length} files validated, ${failed} with errors`);
  process.exit(failed > 0 ? 1 : 0);
}
main().catch((e) => { console.error(String(e)); process.exit(2); });
