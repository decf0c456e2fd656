#!/usr/bin/env node
// Runs the Khronos glTF validator on .glb/.gltf files and prints each report's issue summary.
//
//   node tools/validate_gltf.mjs [--max-warnings N] FILE...
//
// Exit status: 0 when every file has no errors (and at most N warnings, when given), 1 when a
// file fails, 2 on bad usage or when the validator package is not installed.
import { readFile } from 'node:fs/promises';
import path from 'node:path';

const kPrintedIssues = 40;  // the counts are complete; the list is for a person to start from
const kSeverities = ['error', 'warning', 'info', 'hint'];

function parseArguments(argv) {
  const files = [];
  let maxWarnings = Infinity;
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === '--max-warnings') {
      maxWarnings = Number(argv[++i]);
      if (!Number.isInteger(maxWarnings) || maxWarnings < 0) return null;
    } else {
      files.push(argv[i]);
    }
  }
  return files.length > 0 ? { files, maxWarnings } : null;
}

async function loadValidator() {
  try {
    const module = await import('gltf-validator');
    // The package's main entry is CommonJS; its functions may sit on the default export.
    return module.validateBytes ? module : module.default;
  } catch (error) {
    console.error(
      'validate_gltf: the npm package gltf-validator is not installed in tools/node_modules.\n' +
      'Run `make test` (which installs it) or scripts/install-node-tools.sh.\n' +
      `(${error.message})`);
    process.exit(2);
  }
}

async function validateFile(validator, file) {
  const bytes = new Uint8Array(await readFile(file));
  const directory = path.dirname(file);
  return validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // count everything
    writeTimestamp: false,
    externalResourceFunction: async (uri) =>
      new Uint8Array(await readFile(path.resolve(directory, decodeURIComponent(uri)))),
  });
}

function printReport(file, report) {
  const issues = report.issues;
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints`);
  for (const message of issues.messages.slice(0, kPrintedIssues)) {
    const where = message.pointer ?? (message.offset !== undefined ? `@${message.offset}` : '');
    console.log(`  ${kSeverities[message.severity] ?? message.severity} ${message.code} ` +
                `${where}: ${message.message}`);
  }
  if (issues.messages.length > kPrintedIssues) {
    console.log(`  … ${issues.messages.length - kPrintedIssues} more`);
  }
  const info = report.info ?? {};
  console.log(`  generator=${info.generator ?? '?'} animations=${info.animationCount ?? '?'} ` +
              `skins=${info.hasSkins ?? '?'} vertices=${info.totalVertexCount ?? '?'} ` +
              `triangles=${info.totalTriangleCount ?? '?'}`);
}

const options = parseArguments(process.argv.slice(2));
if (!options) {
  console.error('usage: node tools/validate_gltf.mjs [--max-warnings N] FILE...');
  process.exit(2);
}
// The validator walks node hierarchies recursively; a very deep one overflows Node's stack from
// inside its own async code, where the try/catch below cannot see it.
process.on('uncaughtException', (error) => {
  console.error(`validate_gltf: the validator crashed: ${error.message ?? error}\n` +
                'For very deep hierarchies, run node with a larger --stack-size.');
  process.exit(1);
});
const validator = await loadValidator();
let failed = false;
for (const file of options.files) {
  try {
    const report = await validateFile(validator, file);
    printReport(file, report);
    const issues = report.issues;
    if (issues.numErrors > 0 || issues.numWarnings > options.maxWarnings) failed = true;
  } catch (error) {
    console.error(`${file}: validation failed: ${error.message ?? error}`);
    failed = true;
  }
}
process.exit(failed ? 1 : 0);
