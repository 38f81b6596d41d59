#!/usr/bin/python3
"""kenning's word vectors next to gensim's KeyedVectors, measured side by side.

Compares, as medians of --runs runs interleaved kenning/gensim (warm page cache):
  * word2vec-binary import: `kenning vectors import X.bin -o X.kvec` (the time
    it reports, process start-up excluded; the whole process is in the note)
    against gensim KeyedVectors.load_word2vec_format(X.bin, binary=True)
    (timed inside Python, imports excluded), on the GloVe 341K x 100 vectors
    exported as word2vec binary and on a generated 3M x 300 word2vec binary.
    kenning also writes the .kvec file (3.6 GB for 3M x 300); gensim only
    builds its arrays in memory;
  * the same for word2vec text (GloVe 341K x 100);
  * native open + first lookup: WordVectors::Open + Find + one read
    (bench/vectors_bench) against gensim KeyedVectors.load(mmap='r') of its
    own saved format + kv[word][0] (each side opening its own converted file);
  * exact 10 nearest neighbours of one word over the whole vocabulary.

With --rss-phrases P...: only the memory of gensim holding the default
vectors (var/vectors/wink-100d.kvec, saved once in gensim's format under
--work) the way `kenning serve` holds them: KeyedVectors.load(mmap='r'), then
each phrase's words looked up and summed (as kenning embeds its reference
environments' phrases at start); prints that process's VmHWM, VmRSS and the
resident part of the memory-mapped vectors as JSON (bench/run's rss row).

Inputs: var/vectors/wink-100d.kvec (scripts/setup makes it); everything else
is generated under --work (default /tmp/kenning-bench), never in the repo.
Run with Debian's python3 (python3-gensim, python3-numpy):
  bench/vectors_vs_gensim.py [--build build] [--runs 5] [--skip-big]
  bench/vectors_vs_gensim.py --rss-phrases bedroom "living room" ...
"""

import argparse
import json
import os
import re
import statistics
import struct
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_kvec(path):
    """(words, matrix) of a .kvec file (layout: wordvec/vector_file_format.h)."""
    with open(path, 'rb') as f:
        header = f.read(152)
    assert header[:8] == b'KENNVEC\n', path
    count, = struct.unpack_from('<Q', header, 16)
    dim, = struct.unpack_from('<I', header, 24)
    sections = [struct.unpack_from('<QQ', header, 48 + 16 * i) for i in range(6)]
    mm = np.memmap(path, dtype=np.uint8, mode='r')
    matrix = np.frombuffer(mm, dtype='<f4', count=count * dim, offset=sections[0][0])
    offsets = np.frombuffer(mm, dtype='<u8', count=count + 1, offset=sections[2][0])
    blob = bytes(mm[sections[3][0]:sections[3][0] + sections[3][1]])
    words = [blob[offsets[i]:offsets[i + 1]] for i in range(count)]
    return words, matrix.reshape(count, dim)


def write_word2vec(path, words, matrix, binary):
    tmp = path + '.tmp'
    with open(tmp, 'wb') as f:
        f.write(b'%d %d\n' % matrix.shape)
        if binary:
            for w, row in zip(words, matrix):
                f.write(w + b' ' + row.astype('<f4').tobytes() + b'\n')
        else:
            for w, row in zip(words, matrix):
                f.write(w + b' ' + ' '.join('%.6g' % x for x in row).encode() + b'\n')
    os.replace(tmp, path)


def generate_big(path, count, dim):
    """count x dim random vectors as word2vec binary, written in chunks."""
    rng = np.random.default_rng(0)
    tmp = path + '.tmp'
    with open(tmp, 'wb') as f:
        f.write(b'%d %d\n' % (count, dim))
        chunk = 100000
        for start in range(0, count, chunk):
            rows = rng.standard_normal((min(chunk, count - start), dim), dtype=np.float32)
            f.write(b''.join(b'w%07d ' % (start + i) + r.tobytes() + b'\n'
                             for i, r in enumerate(rows)))
    os.replace(tmp, path)


def run_timed(cmd, env=None):
    """Wall seconds and peak RSS (KiB) of a command, via /usr/bin/time."""
    t0 = time.perf_counter()
    out = subprocess.run(['/usr/bin/time', '-f', '%M'] + cmd, env=env, check=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seconds = time.perf_counter() - t0
    return seconds, int(out.stderr.strip().splitlines()[-1]), out.stdout


GENSIM = r'''
import sys, time, json
from gensim.models import KeyedVectors
mode, path, word = sys.argv[1], sys.argv[2], sys.argv[3]
t0 = time.perf_counter()
if mode == 'native':
    kv = KeyedVectors.load(path, mmap='r')
else:
    kv = KeyedVectors.load_word2vec_format(path, binary=(mode == 'bin'))
x = float(kv[word][0])
t1 = time.perf_counter()
out = {'open': t1 - t0}
if len(sys.argv) > 4:
    kv.save(sys.argv[4])
if mode == 'native':
    kv.most_similar(word, topn=10)  # first call builds the norms
    n = 20
    t2 = time.perf_counter()
    for _ in range(n):
        kv.most_similar(word, topn=10)
    out['nearest'] = (time.perf_counter() - t2) / n
print(json.dumps(out))
'''


GENSIM_RSS = r'''
import json, sys
import numpy as np
from gensim.models import KeyedVectors
kv = KeyedVectors.load(sys.argv[1], mmap='r')
found = 0
for phrase in sys.argv[2:]:
    words = [w for w in phrase.lower().split() if w in kv.key_to_index]
    if words:
        v = np.sum([kv[w] for w in words], axis=0)
        v /= np.linalg.norm(v)
        found += len(words)
with open('/proc/self/status') as f:
    vm = {l.split(':')[0]: int(l.split()[1]) for l in f if l.startswith(('VmHWM', 'VmRSS'))}
mapped, vectors = False, 0
with open('/proc/self/smaps') as f:
    for line in f:
        fields = line.split()
        if '-' in fields[0] and len(fields[0]) > 8 and ':' not in fields[0]:
            mapped = fields[-1].endswith('.vectors.npy')
        elif mapped and fields[0] == 'Rss:':
            vectors += int(fields[1])
print(json.dumps({'VmHWM_kib': vm['VmHWM'], 'VmRSS_kib': vm['VmRSS'], 'vectors_rss_kib': vectors,
                  'words_found': found}))
'''


def gensim_rss(work, wink, phrases):
    """Memory of a gensim process holding `wink`'s vectors memory-mapped, after looking up
    the words of `phrases` (see GENSIM_RSS)."""
    native = os.path.join(work, 'wink-100d.gensim.kv')
    if not os.path.exists(native):
        print('saving %s in gensim\'s format' % wink, file=sys.stderr)
        from gensim.models import KeyedVectors
        words, matrix = read_kvec(wink)
        kv = KeyedVectors(matrix.shape[1], count=len(words), dtype=np.float32)
        kv.add_vectors([w.decode('utf-8', 'replace') for w in words], np.asarray(matrix))
        kv.save(native + '.tmp')
        for suffix in ('', '.vectors.npy'):
            os.replace(native + '.tmp' + suffix, native + suffix)
    out = subprocess.run([sys.executable, '-c', GENSIM_RSS, native] + phrases, check=True,
                         stdout=subprocess.PIPE, text=True).stdout
    import gensim
    return dict(json.loads(out), gensim=gensim.__version__)


def gensim(mode, path, word, save_to=None):
    cmd = [sys.executable, '-c', GENSIM, mode, path, word] + ([save_to] if save_to else [])
    _, rss, out = run_timed(cmd)
    return json.loads(out), rss


def kenning_bench(build, kvec, runs):
    env = dict(os.environ, KENNING_BENCH_VECTORS=kvec)
    out = subprocess.run([os.path.join(build, 'bench', 'vectors_bench'),
                          '--benchmark_filter=BM_OpenAndFirstLookup|BM_Nearest',
                          '--benchmark_repetitions=%d' % runs, '--benchmark_format=json'],
                         env=env, check=True, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    result = {}
    scale = {'ns': 1e-9, 'us': 1e-6, 'ms': 1e-3, 's': 1.0}
    for b in json.loads(out.stdout)['benchmarks']:
        if b.get('aggregate_name') == 'median':
            result[b['run_name']] = b['real_time'] * scale[b['time_unit']]
    return result


def fmt(seconds):
    return '%.1f ms' % (seconds * 1e3) if seconds < 1 else '%.2f s' % seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--build', default=os.path.join(ROOT, 'build'))
    ap.add_argument('--work', default='/tmp/kenning-bench')
    ap.add_argument('--runs', type=int, default=5)
    ap.add_argument('--skip-big', action='store_true', help='skip the 3M x 300 file')
    ap.add_argument('--big-words', type=int, default=3000000)
    ap.add_argument('--big-dim', type=int, default=300)
    ap.add_argument('--rss-phrases', nargs='+', metavar='PHRASE',
                    help='only the memory of gensim holding the default vectors (see above)')
    args = ap.parse_args()
    kenning = os.path.join(args.build, 'kenning')
    wink = os.path.join(ROOT, 'var', 'vectors', 'wink-100d.kvec')
    if not os.path.exists(wink):
        sys.exit('%s is missing; run scripts/setup first' % wink)
    os.makedirs(args.work, exist_ok=True)
    if args.rss_phrases:
        print(json.dumps(gensim_rss(args.work, wink, args.rss_phrases)))
        return

    glove_bin = os.path.join(args.work, 'glove-341k-100d.bin')
    glove_txt = os.path.join(args.work, 'glove-341k-100d.txt')
    if not (os.path.exists(glove_bin) and os.path.exists(glove_txt)):
        print('exporting %s as word2vec binary and text' % wink, file=sys.stderr)
        words, matrix = read_kvec(wink)
        write_word2vec(glove_bin, words, matrix, binary=True)
        write_word2vec(glove_txt, words, matrix, binary=False)
    datasets = [('GloVe 341K x 100, word2vec binary', glove_bin, 'bin', 'forest'),
                ('GloVe 341K x 100, word2vec text', glove_txt, 'txt', 'forest')]
    if not args.skip_big:
        big = os.path.join(args.work, 'big-%d-%dd.bin' % (args.big_words, args.big_dim))
        if not os.path.exists(big):
            print('generating %s' % big, file=sys.stderr)
            generate_big(big, args.big_words, args.big_dim)
        datasets.append(('random %dM x %d, word2vec binary' % (args.big_words // 10**6,
                                                               args.big_dim),
                         big, 'bin', 'w%07d' % (args.big_words // 2)))

    rows = []
    for label, path, mode, word in datasets:
        kvec = os.path.splitext(path)[0] + '.kvec'
        gensim_native = os.path.splitext(path)[0] + '.gensim.kv'
        k_times, g_times, k_rss, g_rss = [], [], 0, 0
        k_process = []
        for run in range(args.runs):
            if os.path.exists(kvec):
                os.remove(kvec)  # replacing a file costs its unlink; measure the import
            t, rss, out = run_timed([kenning, 'vectors', 'import', path, '-o', kvec,
                                     '--no-progress'])
            k_times.append(float(re.search(r' in ([0-9.]+) s', out).group(1)))
            k_process.append(t)
            k_rss = max(k_rss, rss)
            save = gensim_native if run == 0 and mode == 'bin' else None
            g, rss = gensim(mode, path, word, save)
            g_times.append(g['open'])
            g_rss = max(g_rss, rss)
        k, g = statistics.median(k_times), statistics.median(g_times)
        rows.append(('import: %s' % label, fmt(k), fmt(g), g / k,
                     'whole kenning process %s; peak RSS %d MiB vs %d MiB' %
                     (fmt(statistics.median(k_process)), k_rss // 1024, g_rss // 1024)))
        if mode != 'bin':
            continue
        kb = kenning_bench(args.build, kvec, args.runs)
        native = [gensim('native', gensim_native, word)[0] for _ in range(args.runs)]
        g_open = statistics.median(n['open'] for n in native)
        k_open = kb['BM_OpenAndFirstLookup']
        rows.append(('open + first lookup: %s' % label.split(',')[0], fmt(k_open), fmt(g_open),
                     g_open / k_open,
                     'each its own converted file: gensim KeyedVectors.load(mmap=r)'))
        g_near = statistics.median(n['nearest'] for n in native)
        rows.append(('10 nearest of one word: %s' % label.split(',')[0], fmt(kb['BM_Nearest']),
                     fmt(g_near), g_near / kb['BM_Nearest'], 'gensim most_similar (numpy BLAS)'))

    load = os.getloadavg()[0]
    print('\nmedians of %d runs, warm page cache, %d cores, load average %.1f'
          % (args.runs, os.cpu_count(), load))
    print('| measurement | kenning | gensim | gensim / kenning | note |')
    print('|---|---|---|---|---|')
    for name, k, g, ratio, note in rows:
        print('| %s | %s | %s | %.2fx | %s |' % (name, k, g, ratio, note))


if __name__ == '__main__':
    main()
