// meshscope convert IN -o OUT.obj|.stl|.ply|.glb [--placed --translate X,Y,Z --rotate X,Y,Z --scale S] [--json]
//
// Any format the core reads to any it writes, by OUT's extension: an OBJ comes with its MTL and
// the texture images beside it, a GLB embeds them. `--placed` writes the model as the pose the
// other options give (the app's "as placed"); without it, in the file's own coordinates.

import { basename } from 'node:path';
import { formatOf, guard, loadCore, loadModel, parseArgs, UsageError, writeExport } from '../core.mjs';

export const usage = [
  '  meshscope convert IN -o OUT [--placed] [--translate X,Y,Z] [--rotate X,Y,Z] [--scale S] [--json]',
  '                                  any format read (OBJ, STL, PLY, glTF/GLB, 3MF) to OUT by extension (.obj with its',
  '                                  .mtl and images, .stl, .ply, .glb with its textures); --placed applies the pose',
  '                                  (rotation in degrees, R = Rz·Ry·Rx), else file coordinates',
].join('\n');

const SPEC = { o: 'string', placed: 'flag', translate: 'vec3', rotate: 'vec3', scale: 'number', json: 'flag' };

export async function run(args) {
  const { options: o, positional } = parseArgs(args, SPEC, 'convert');
  if (positional.length !== 1) throw new UsageError('convert takes one input FILE (see meshscope --help)');
  if (o.o === undefined) throw new UsageError('convert: -o OUT is required');
  const posed = ['translate', 'rotate', 'scale'].filter((k) => o[k] !== undefined);
  if (posed.length > 0 && !o.placed) throw new UsageError(`convert: --${posed[0]} needs --placed`);
  if (o.scale !== undefined && !(o.scale > 0)) throw new UsageError(`convert: --scale must be above 0, got '${o.scale}'`);
  const input = positional[0];
  const format = formatOf(o.o, 'convert');
  const core = await loadCore();
  const ws = new core.Workspace();
  const id = loadModel(core, ws, input);
  if (o.placed) {
    const placement = {
      position: o.translate ?? [0, 0, 0],
      rotation: (o.rotate ?? [0, 0, 0]).map((d) => (d * Math.PI) / 180),
      scale: o.scale ?? 1,
    };
    guard(core, 'convert', () => ws.update(id, { placement }));
  }
  const files = guard(core, `convert ${basename(input)}`, () => ws.exportFiles(id, { format, placed: Boolean(o.placed) }));
  const written = writeExport(o.o, files);
  const s = ws.info(id).stats;
  if (o.json) process.stdout.write(JSON.stringify({ input, output: written[0], files: written, triangles: s.triangles, vertices: s.vertices }) + '\n');
  else process.stdout.write(`${input} → ${written.join(', ')} (${s.triangles} triangles, ${s.vertices} vertices)\n`);
}
