# Adds intensity, classification, GPS time and colour to a float PLY of x y z.
# With --shuffle-right, the points with x > 0 come in a fixed shuffled order
# (kept tiles there code in lattice order, the others in sequence).
import math, random, struct, sys
src, dst = sys.argv[1], sys.argv[2]
shuffle_right = '--shuffle-right' in sys.argv[3:]
data = open(src, 'rb').read()
end = data.index(b'end_header\n') + len('end_header\n')
n = int([l for l in data[:end].decode().split('\n') if l.startswith('element vertex')][0].split()[2])
props = [l.split()[1:] for l in data[:end].decode().split('\n') if l.startswith('property')]
fmt = '<' + ''.join({'float': 'f', 'double': 'd'}[t] for t, _ in props)
size = struct.calcsize(fmt)
out = [f'ply\nformat binary_little_endian 1.0\nelement vertex {n}\n'
       'property float x\nproperty float y\nproperty float z\nproperty ushort intensity\n'
       'property uchar classification\nproperty double gps_time\n'
       'property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n'.encode()]
for i in range(n):
    x, y, z = struct.unpack_from(fmt, data, end + i * size)[:3]
    intensity = int(min(65535, max(0, 800 + 60000 * z + 25 * math.sin(300 * x))))
    cls = 2 if z < -0.004 else 5
    t = 331000000.0 + 30 * x + 1e-4 * i
    r, g, b = int(128 + 100 * math.sin(70 * x)), int(128 + 90 * math.cos(90 * y)), int(128 + 60 * math.sin(500 * z))
    out.append(struct.pack('<fffHBdBBB', x, y, z, intensity, cls, t, r, g, b))
if shuffle_right:
    body = out[1:]
    right = [k for k in range(n) if struct.unpack_from('<f', body[k])[0] > 0]
    moved = right[:]
    random.Random(6).shuffle(moved)
    shuffled = body[:]
    for k, m in zip(right, moved):
        shuffled[k] = body[m]
    out = out[:1] + shuffled
open(dst, 'wb').write(b''.join(out))
