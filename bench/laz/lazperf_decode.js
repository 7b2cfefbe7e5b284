// Decodes a LAZ file with laz-perf (LASzip compiled to WebAssembly, from npm) and writes its point
// records, uncompressed and back to back, to OUT: the independent decoder volchange's LAZ reader and
// writer are checked against (tests/common/test_laz_lazperf.cpp) and timed against (bench/laz).
// Usage: node lazperf_decode.js IN.laz OUT.records   (NODE_PATH must reach laz-perf)
const fs = require('fs');
const { createLazPerf } = require('laz-perf');

async function main() {
  const [input, output] = process.argv.slice(2);
  if (!input || !output) throw new Error('usage: node lazperf_decode.js IN.laz OUT.records');
  const file = fs.readFileSync(input);
  const lp = await createLazPerf();
  const data = lp._malloc(file.length);
  lp.HEAPU8.set(file, data);
  const laszip = new lp.LASZip();
  laszip.open(data, file.length);
  const count = laszip.getCount();
  const length = laszip.getPointLength();
  const point = lp._malloc(length);
  const out = Buffer.alloc(count * length);
  for (let i = 0; i < count; ++i) {
    laszip.getPoint(point);
    out.set(lp.HEAPU8.subarray(point, point + length), i * length);
  }
  fs.writeFileSync(output, out);
  laszip.delete();
  lp._free(point);
  lp._free(data);
  process.stdout.write(`${count} ${length}\n`);
}

main().catch((e) => {
  process.stderr.write(`lazperf_decode: ${e.message || e}\n`);
  process.exit(1);
});
