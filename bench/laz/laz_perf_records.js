// Decodes a LAZ file with the laz-perf package (an independent LASzip
// decoder) and compares its point records, byte for byte, with those of a
// LAS file. Usage: node laz_perf_records.js LAZPERF_DIR FILE.laz FILE.las
// Prints one line; exits 1 when a record differs.
const fs = require('fs');
const path = require('path');
const [lazPerfDir, lazPath, lasPath] = process.argv.slice(2);
const { createLazPerf } = require(path.join(lazPerfDir, 'node_modules/laz-perf/lib/node/index.js'));

function lasRecords(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const offset = view.getUint32(96, true);
  const length = view.getUint16(105, true);
  let count = view.getUint32(107, true);
  if (bytes[25] >= 4) count = Number(view.getBigUint64(247, true));
  return { records: bytes.subarray(offset, offset + length * count), length, count };
}

(async () => {
  const L = await createLazPerf();
  const laz = fs.readFileSync(lazPath);
  const las = lasRecords(fs.readFileSync(lasPath));
  const src = L._malloc(laz.length);
  L.HEAPU8.set(laz, src);
  const reader = new L.LASZip();
  reader.open(src, laz.length);
  const n = reader.getCount();
  const length = reader.getPointLength();
  if (n !== las.count || length !== las.length) {
    console.log(`${lazPath}: laz-perf reads ${n} points of ${length} bytes, the LAS has ${las.count} of ${las.length}`);
    process.exit(1);
  }
  const dst = L._malloc(length);
  for (let i = 0; i < n; ++i) {
    reader.getPoint(dst);
    const got = Buffer.from(L.HEAPU8.subarray(dst, dst + length));
    if (Buffer.compare(got, Buffer.from(las.records.subarray(i * length, (i + 1) * length))) !== 0) {
      console.log(`${lazPath}: point ${i} differs from the LAS`);
      process.exit(1);
    }
  }
  console.log(`${lazPath}: laz-perf decodes ${n} points identical to ${path.basename(lasPath)}`);
})();
