"""Writes a float x,y,z PLY moved by an offset, as doubles (plain Python: no numpy needed).

  translate_ply.py IN.ply OUT.ply DX DY DZ"""
import array, sys
src, dst, dx, dy, dz = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
with open(src, 'rb') as f:
    header = b''
    while not header.endswith(b'end_header\n'):
        header += f.readline()
    n = int([l for l in header.decode().split('\n') if l.startswith('element vertex')][0].split()[2])
    v = array.array('f'); v.frombytes(f.read(12 * n))
out = array.array('d', (float(x) + (dx, dy, dz)[i % 3] for i, x in enumerate(v)))
with open(dst, 'wb') as f:
    f.write(b'ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\nproperty double y\nproperty double z\nend_header\n' % n)
    f.write(out.tobytes())
