#!/usr/bin/env python3
"""Writes this corpus's compressed glTF files: a small lit grid compressed by the real tools,
then broken in one way per file.

    python3 tests/corpus/gltf/make_compressed.py

It needs Debian's gltfpack (EXT_meshopt_compression: `gltfpack -cc`) and draco_transcoder
(package draco; KHR_draco_mesh_compression) on the PATH; tools/deps.sh installs both. The
files are committed, so the tests need neither. valid/meshopt_grid.* and valid/draco_grid.*
are the tools' output with the buffers embedded; every other file is one of them broken, and
expected.txt lists the codes `loom check` gives for each.
"""
import base64
import copy
import json
import os
import struct
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = 'data:application/octet-stream;base64,'


def grid():
    """A 4 x 4 quad grid in the XZ plane facing +Y: POSITION, NORMAL, TEXCOORD_0, indices."""
    n = 5
    pos, nor, uv, idx = [], [], [], []
    for z in range(n):
        for x in range(n):
            pos += [x - 2.0, 0.0, z - 2.0]
            nor += [0.0, 1.0, 0.0]
            uv += [x / 4.0, z / 4.0]
    for z in range(n - 1):
        for x in range(n - 1):
            a = z * n + x
            idx += [a, a + n, a + 1, a + 1, a + n, a + n + 1]
    data = b''
    views = []
    for values, fmt in ((pos, 'f'), (nor, 'f'), (uv, 'f'), (idx, 'H')):
        chunk = struct.pack('<%d%s' % (len(values), fmt), *values)
        views.append({'buffer': 0, 'byteOffset': len(data), 'byteLength': len(chunk)})
        data += chunk + b'\0' * (-len(chunk) % 4)
    count = n * n
    return {
        'asset': {'version': '2.0'},
        'scene': 0,
        'scenes': [{'nodes': [0, 1]}],
        'nodes': [{'name': 'Grid', 'mesh': 0},
                  {'name': 'Camera', 'translation': [0, 4, 4],
                   'rotation': [-0.3826834, 0, 0, 0.9238795], 'camera': 0}],
        'cameras': [{'type': 'perspective', 'perspective': {'yfov': 0.8, 'znear': 0.1}}],
        'meshes': [{'name': 'Grid', 'primitives': [{
            'attributes': {'POSITION': 0, 'NORMAL': 1, 'TEXCOORD_0': 2}, 'indices': 3,
            'material': 0}]}],
        'materials': [{'name': 'Red', 'pbrMetallicRoughness': {'baseColorFactor': [1, 0.2, 0.1, 1]}}],
        'accessors': [
            {'bufferView': 0, 'componentType': 5126, 'count': count, 'type': 'VEC3',
             'min': [-2.0, 0.0, -2.0], 'max': [2.0, 0.0, 2.0]},
            {'bufferView': 1, 'componentType': 5126, 'count': count, 'type': 'VEC3'},
            {'bufferView': 2, 'componentType': 5126, 'count': count, 'type': 'VEC2'},
            {'bufferView': 3, 'componentType': 5123, 'count': len(idx), 'type': 'SCALAR'},
        ],
        'bufferViews': views,
        'buffers': [{'byteLength': len(data), 'uri': DATA + base64.b64encode(data).decode()}],
    }


def embed(path):
    """The glTF at `path` with its external buffers as data: URIs."""
    g = json.load(open(path))
    for b in g.get('buffers', []):
        if 'uri' in b and not b['uri'].startswith('data:'):
            raw = open(os.path.join(os.path.dirname(path), b['uri']), 'rb').read()
            b['uri'] = DATA + base64.b64encode(raw).decode()
    return g


def write(name, g):
    with open(os.path.join(HERE, name), 'w') as f:
        json.dump(g, f, indent=1)
        f.write('\n')


def buffer_of(g, i):
    return bytearray(base64.b64decode(g['buffers'][i]['uri'][len(DATA):]))


def set_buffer(g, i, data):
    g['buffers'][i]['uri'] = DATA + base64.b64encode(bytes(data)).decode()
    g['buffers'][i]['byteLength'] = len(data)


def main():
    tmp = tempfile.mkdtemp()
    plain = os.path.join(tmp, 'grid.gltf')
    json.dump(grid(), open(plain, 'w'))
    run = lambda *args: subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    run('gltfpack', '-i', plain, '-o', os.path.join(tmp, 'meshopt.gltf'), '-cc', '-noq')
    run('gltfpack', '-i', plain, '-o', os.path.join(HERE, 'valid', 'meshopt_grid.glb'), '-cc')
    run('draco_transcoder', '-i', plain, '-o', os.path.join(tmp, 'draco.gltf'))
    run('draco_transcoder', '-i', plain, '-o', os.path.join(HERE, 'valid', 'draco_grid.glb'))
    meshopt = embed(os.path.join(tmp, 'meshopt.gltf'))
    draco = embed(os.path.join(tmp, 'draco.gltf'))
    write('valid/meshopt_grid.gltf', meshopt)
    write('valid/draco_grid.gltf', draco)

    # The first compressed view of the meshopt file, and its extension.
    first = next(i for i, v in enumerate(meshopt['bufferViews'])
                 if 'EXT_meshopt_compression' in v.get('extensions', {}))
    ext = lambda g: g['bufferViews'][first]['extensions']['EXT_meshopt_compression']
    g = copy.deepcopy(meshopt)
    data = buffer_of(g, ext(g)['buffer'])
    start = ext(g).get('byteOffset', 0)
    for k in range(start + 1, start + ext(g)['byteLength']):
        data[k] = 0xff  # past the header: a stream that does not decode
    set_buffer(g, ext(g)['buffer'], data)
    write('meshopt_bad_stream.gltf', g)
    g = copy.deepcopy(meshopt)
    ext(g)['byteStride'] = 6  # attributes need a multiple of 4
    write('meshopt_bad_stride.gltf', g)
    g = copy.deepcopy(meshopt)
    ext(g)['mode'] = 'QUADS'
    write('meshopt_bad_mode.gltf', g)
    g = copy.deepcopy(meshopt)
    ext(g)['byteLength'] = 1 << 20  # past the end of its buffer
    write('meshopt_source_past_end.gltf', g)
    g = copy.deepcopy(meshopt)
    ext(g)['count'] = 1 << 24  # 200 MB from a few hundred bytes: more than the codec can make
    g['bufferViews'][first]['byteLength'] = ext(g)['count'] * ext(g)['byteStride']
    write('meshopt_impossible_ratio.gltf', g)
    g = copy.deepcopy(meshopt)
    g['bufferViews'][first]['byteLength'] = ext(g)['byteStride']  # the view holds one element
    write('meshopt_decoded_past_view.gltf', g)
    g = copy.deepcopy(meshopt)
    fallback = g['bufferViews'][first]['buffer']
    g['bufferViews'][first]['byteOffset'] = 1 << 29  # half a gigabyte of nothing before it
    g['buffers'][fallback]['byteLength'] = (1 << 29) + (1 << 20)
    write('meshopt_sparse_fallback.gltf', g)

    prim = lambda g: g['meshes'][0]['primitives'][0]
    dext = lambda g: prim(g)['extensions']['KHR_draco_mesh_compression']
    g = copy.deepcopy(draco)
    view = g['bufferViews'][dext(g)['bufferView']]
    data = buffer_of(g, view['buffer'])
    start = view.get('byteOffset', 0)
    for k in range(start + 8, start + view['byteLength']):
        data[k] = (data[k] * 7 + 13) & 0xff  # past the header: a bitstream that does not decode
    set_buffer(g, view['buffer'], data)
    write('draco_bad_stream.gltf', g)
    g = copy.deepcopy(draco)
    g['accessors'][prim(g)['attributes']['POSITION']]['count'] += 1
    write('draco_count_mismatch.gltf', g)
    g = copy.deepcopy(draco)
    dext(g)['attributes']['TEXCOORD_0'] = 41  # no such Draco attribute
    write('draco_missing_attribute.gltf', g)
    g = copy.deepcopy(draco)
    dext(g)['bufferView'] = 99
    write('draco_bad_buffer_view.gltf', g)
    g = copy.deepcopy(draco)
    g['accessors'][prim(g)['indices']]['count'] = 3 << 25  # 33 M triangles claimed
    write('draco_too_many_triangles.gltf', g)
    g = copy.deepcopy(draco)
    dext(g)['attributes'] = [0, 1, 2]
    write('draco_attributes_not_an_object.gltf', g)


if __name__ == '__main__':
    main()
