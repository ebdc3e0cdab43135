// Runs the Khronos glTF-Validator (npm's gltf-validator) over every generated glTF fixture and fails when any
// reports an error or a warning (infos and hints are printed, not failed).
//   node validate_fixtures.mjs FIXTURES_DIR VALIDATOR_PREFIX
// VALIDATOR_PREFIX is the npm prefix that holds node_modules/gltf-validator (scripts/setup.sh installs it in
// the build tree). Without it the test is skipped: exit 77, which CTest's SKIP_RETURN_CODE reports as skipped.
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const skip = 77;
const [folder, prefix] = process.argv.slice(2);
if (!folder || !prefix) {
  console.error('usage: node validate_fixtures.mjs FIXTURES_DIR VALIDATOR_PREFIX');
  process.exit(2);
}

// `import validator from 'gltf-validator'`, resolved from the prefix rather than from this file's folder (the
// package lives in the build tree), and dynamic so that its absence is a skip, not a crash.
let validator;
try {
  const entry = createRequire(path.join(path.resolve(prefix), 'package.json')).resolve('gltf-validator');
  validator = await import(pathToFileURL(entry).href);
  validator = validator.default ?? validator;
} catch {
  console.log(`SKIP: gltf-validator is not installed under ${prefix} (scripts/setup.sh test installs it, or run ` +
              `npm install --prefix ${prefix} gltf-validator@2.0.0-dev.3.10)`);
  process.exit(skip);
}

let index;
try {
  index = JSON.parse(await readFile(path.join(folder, 'index.json'), 'utf8'));
} catch (error) {
  console.error(`cannot read ${path.join(folder, 'index.json')}: ${error.message} (build glint_gltf_fixtures first)`);
  process.exit(1);
}
if (!Array.isArray(index.fixtures) || index.fixtures.length === 0) {
  console.error('index.json lists no fixture');
  process.exit(1);
}

const severities = ['error', 'warning', 'info', 'hint'];
let passed = 0;
let failed = 0;
console.log(`glTF-Validator ${validator.version()}`);
for (const { file } of index.fixtures) {
  const bytes = await readFile(path.join(folder, file));
  const report = await validator.validateBytes(new Uint8Array(bytes), {
    uri: file,
    maxIssues: 0,  // all of them
    externalResourceFunction: (uri) => readFile(path.join(folder, decodeURIComponent(uri))).then((data) => new Uint8Array(data)),
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  const bad = numErrors + numWarnings > 0;
  console.log(`${bad ? 'FAIL' : 'ok  '} ${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints`);
  for (const message of messages) {
    console.log(`       ${severities[message.severity]} ${message.code} ${message.pointer ?? ''}: ${message.message}`);
  }
  if (bad) failed += 1;
  else passed += 1;
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed > 0 ? 1 : 0);
