// Runs many glTF-Transform CLI commands in one Node process: its own command-line program (what bin/cli.js runs),
// once per line, so each result is what `gltf-transform ARGS...` writes,
// without loading the CLI and its codecs again for each (~0.5 s a command on the project's 2-core VM).
// Usage: node gltf_transform_each.mjs CLI_PACKAGE_DIR COMMANDS_FILE
//   COMMANDS_FILE: one command a line, its words separated by tabs: COMMAND INPUT OUTPUT OPTIONS...
// Exit 1 at the first command that fails, naming it; its log goes to stderr.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const [packageDir, commandsFile] = process.argv.slice(2);
if (!packageDir || !commandsFile) {
  console.error('usage: node gltf_transform_each.mjs CLI_PACKAGE_DIR COMMANDS_FILE');
  process.exit(2);
}
const { programReady } = await import(pathToFileURL(join(packageDir, 'dist', 'cli.mjs')).href);
await programReady;
// The CLI's commands live on caporal's program, which the CLI imports as the package's ESM entry (its `exports`
// "default"): the same module instance here. Its run(argv) parses words exactly as the command line does
// (the CLI's programmatic exec() does not: it kebab-cases option names its validators then do not find).
const { program: commandLine } = await import(
  pathToFileURL(join(packageDir, '..', '..', '@donmccurdy', 'caporal', 'dist', 'caporal.modern.js')).href);
const commands = readFileSync(commandsFile, 'utf8').split('\n').filter((line) => line.trim() !== '');
for (const line of commands) {
  const words = line.split('\t');
  try {
    await commandLine.run(words);
  } catch (error) {
    console.error(`gltf-transform ${words.join(' ')}: ${error?.message ?? error}`);
    process.exit(1);
  }
}
