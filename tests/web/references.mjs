// The page test's reference set: a small slice of scene15 train (40 photos
// per environment), built once per embedder version and cached in the build
// dir under the name tests/cli/scene15_references.h gives it, or
// $KENNING_WEB_REFERENCES.

import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';

// `run(args)` runs kenning and returns its stdout (throws on failure).
export function references(run, scene15, binaryDir) {
  if (process.env.KENNING_WEB_REFERENCES) return process.env.KENNING_WEB_REFERENCES;
  const bedroom = path.join(scene15, 'train', 'bedroom');
  const probe = JSON.parse(run(['embed', '--embedder', 'mobilenetv2', '--json',
    path.join(bedroom, fs.readdirSync(bedroom)[0])]));
  const tag = crypto.createHash('sha256').update(probe.version).digest('hex').slice(0, 8);
  const file = path.join(binaryDir, `web-test-references-${tag}.knref`);
  if (!fs.existsSync(file)) {
    console.log('# building a reference set from scene15 train (40 images per environment)');
    // Tests run side by side: each builds its own partial file, the first rename wins.
    const partial = `${file}.${process.pid}.partial`;
    run(['references', 'build', path.join(scene15, 'train'), '-o', partial, '--embedder',
      'mobilenetv2', '--limit', '40', '--no-progress', '--dataset', 'scene15-train-40']);
    fs.renameSync(partial, file);
  }
  return file;
}
