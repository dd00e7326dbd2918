#!/usr/bin/env node
// The Meshscope CLI: the same WASM core as the browser worker. One file per command in
// commands/; what they share is in core.mjs. Errors are one line on stderr and exit code 1.

import { UsageError } from './core.mjs';
import * as stats from './commands/stats.mjs';
import * as bounds from './commands/bounds.mjs';
import * as collide from './commands/collide.mjs';
import * as simplify from './commands/simplify.mjs';
import * as experiments from './commands/experiments.mjs';
import * as check from './commands/check.mjs';
import * as convert from './commands/convert.mjs';
import * as batch from './commands/batch.mjs';

const COMMANDS = { stats, simplify, bounds, collide, experiments, check, convert, batch };

const HELP = `meshscope — the Meshscope geometry core from the command line

Usage:
${Object.values(COMMANDS)
  .map((c) => c.usage)
  .join('\n')}
  meshscope --help                show this text

Options:
  --json   print exactly one JSON object on stdout (warnings still go to stderr)

FILE may be OBJ, STL (binary or ASCII), PLY, glTF/GLB or 3MF (by content, then extension). The
companions beside FILE are offered to the loader: every .mtl and glTF .bin, and the images they name.
Triangles are counted after fan triangulation, in file order; identical points are merged.
`;

function fail(message) {
  process.stderr.write(`meshscope: ${message}\n`);
  process.exit(1);
}

async function main(argv) {
  const [command, ...args] = argv;
  if (command === undefined) throw new UsageError('no command given (see meshscope --help)');
  if (command === '--help' || command === '-h' || command === 'help') {
    process.stdout.write(HELP);
    return;
  }
  const c = COMMANDS[command];
  if (!c) throw new UsageError(`unknown command '${command}' (see meshscope --help)`);
  await c.run(args);
}

main(process.argv.slice(2)).catch((e) => fail(e instanceof Error ? e.message : String(e)));
