#!/usr/bin/env python3
"""Writes the glTF files of this corpus: each a small valid triangle broken in one way.

    python3 tests/corpus/gltf-invalid/make.py

Every file here is one the Khronos glTF validator reports with at least one error (and every
file in valid/ with none); tests/engine/gltf_validate_test.cpp checks that when node and the
npm package gltf-validator are at hand. expected.txt lists what `loom check` says of each.
"""
import base64
import copy
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
PNG = ('data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8'
       'z8DwHwAFBQIAX8jx0gAAAABJRU5ErkJggg==')


def f32(values):
    return struct.pack('<%df' % len(values), *values)


def buffer_bytes(positions, normals, uvs, tangents, extra=b''):
    # 0 positions (36), 36 normals (36), 72 texcoords (24), 96 indices (6 + 2 padding),
    # 104 tangents (48), 152 anything a case appends
    return (f32(positions) + f32(normals) + f32(uvs) + struct.pack('<3H', 0, 1, 2) + b'\0\0' +
            f32(tangents) + extra)


def set_buffer(g, data):
    g['buffers'][0] = {'byteLength': len(data),
                       'uri': 'data:application/octet-stream;base64,' +
                              base64.b64encode(data).decode()}


def triangle(positions=None, normals=None, uvs=None, tangents=None, extra=b''):
    """A lit triangle: POSITION, NORMAL, indices, a material. Accessors 2 (TEXCOORD) and 4
    (TANGENT) are there for the cases that use them."""
    g = {
        'asset': {'version': '2.0'},
        'scene': 0,
        'scenes': [{'nodes': [0]}],
        'nodes': [{'name': 'Triangle', 'mesh': 0}],
        'meshes': [{'primitives': [{'attributes': {'POSITION': 0, 'NORMAL': 1}, 'indices': 3,
                                    'material': 0}]}],
        'materials': [{'pbrMetallicRoughness': {'baseColorFactor': [1, 0.5, 0.25, 1]}}],
        'accessors': [
            {'bufferView': 0, 'componentType': 5126, 'count': 3, 'type': 'VEC3',
             'min': [0, 0, 0], 'max': [1, 1, 0]},
            {'bufferView': 1, 'componentType': 5126, 'count': 3, 'type': 'VEC3'},
            {'bufferView': 2, 'componentType': 5126, 'count': 3, 'type': 'VEC2'},
            {'bufferView': 3, 'componentType': 5123, 'count': 3, 'type': 'SCALAR'},
            {'bufferView': 4, 'componentType': 5126, 'count': 3, 'type': 'VEC4'},
        ],
        'bufferViews': [
            {'buffer': 0, 'byteOffset': 0, 'byteLength': 36, 'target': 34962},
            {'buffer': 0, 'byteOffset': 36, 'byteLength': 36, 'target': 34962},
            {'buffer': 0, 'byteOffset': 72, 'byteLength': 24, 'target': 34962},
            {'buffer': 0, 'byteOffset': 96, 'byteLength': 6, 'target': 34963},
            {'buffer': 0, 'byteOffset': 104, 'byteLength': 48, 'target': 34962},
        ],
        'buffers': [{}],
    }
    set_buffer(g, buffer_bytes(positions or [0, 0, 0, 1, 0, 0, 0, 1, 0], normals or [0, 0, 1] * 3,
                               uvs or [0, 0, 1, 0, 0, 1], tangents or [1, 0, 0, 1] * 3, extra))
    return g


def primitive(g):
    return g['meshes'][0]['primitives'][0]


def textured(**data):
    """The triangle with TEXCOORD_0 and a base color texture (a 1x1 PNG) with a sampler."""
    g = triangle(**data)
    primitive(g)['attributes']['TEXCOORD_0'] = 2
    g['materials'][0]['pbrMetallicRoughness']['baseColorTexture'] = {'index': 0}
    g['textures'] = [{'source': 0, 'sampler': 0}]
    g['samplers'] = [{'magFilter': 9729, 'minFilter': 9987, 'wrapS': 10497, 'wrapT': 33648}]
    g['images'] = [{'uri': PNG}]
    return g


def normal_mapped(**data):
    """The textured triangle with TANGENT and a normal texture."""
    g = textured(**data)
    primitive(g)['attributes']['TANGENT'] = 4
    g['materials'][0]['normalTexture'] = {'index': 0}
    return g


def with_lights(g):
    g['extensionsUsed'] = ['KHR_lights_punctual']
    g['extensions'] = {'KHR_lights_punctual': {'lights': [
        {'type': 'spot', 'color': [1, 0.9, 0.8], 'intensity': 5, 'range': 10,
         'spot': {'innerConeAngle': 0.2, 'outerConeAngle': 0.6}}]}}
    g['nodes'].append({'name': 'Lamp', 'translation': [0, 0, 2],
                       'extensions': {'KHR_lights_punctual': {'light': 0}}})
    g['scenes'][0]['nodes'].append(1)
    return g


def with_color(g, accessor):
    """Adds COLOR_0 (an attribute Loom does not read) as `accessor`."""
    g['accessors'].append(accessor)
    primitive(g)['attributes']['COLOR_0'] = len(g['accessors']) - 1
    return g


def glb(g):
    """The same document as a binary glTF, its buffer in the BIN chunk."""
    g = copy.deepcopy(g)
    data = base64.b64decode(g['buffers'][0]['uri'].split(',', 1)[1])
    del g['buffers'][0]['uri']
    text = json.dumps(g).encode()
    text += b' ' * (-len(text) % 4)
    data += b'\0' * (-len(data) % 4)
    chunks = (struct.pack('<II', len(text), 0x4E4F534A) + text +
              struct.pack('<II', len(data), 0x004E4942) + data)
    return struct.pack('<III', 0x46546C67, 2, 12 + len(chunks)) + chunks


# [SECTION] The cases: name -> a function making the broken document (or its text/bytes)
def case(fn):
    CASES[fn.__name__] = fn
    return fn


CASES = {}


def edit(base, change):
    g = base()
    change(g)
    return g


# Wrong JSON types (tinygltf skips most of them silently)
@case
def type_accessor_count():
    return edit(triangle, lambda g: g['accessors'][1].update(count='3'))


@case
def type_node_mesh():
    return edit(triangle, lambda g: g['nodes'][0].update(mesh='0'))


@case
def type_node_translation():
    return edit(triangle, lambda g: g['nodes'][0].update(translation='0 1 0'))


@case
def type_scene_nodes_element():
    return edit(triangle, lambda g: g['scenes'][0].update(nodes=['0']))


@case
def type_double_sided():
    return edit(triangle, lambda g: g['materials'][0].update(doubleSided='yes'))


@case
def type_base_color_factor_element():
    return edit(triangle, lambda g: g['materials'][0]['pbrMetallicRoughness'].update(
        baseColorFactor=[1, '0.5', 0.25, 1]))


@case
def type_attributes_array():
    return edit(triangle, lambda g: primitive(g).update(attributes=[0, 1]))


@case
def type_light_intensity():
    return edit(lambda: with_lights(triangle()), lambda g: g['extensions']['KHR_lights_punctual']
                ['lights'][0].update(intensity='5'))


@case
def type_sampler_filter():
    return edit(textured, lambda g: g['samplers'][0].update(magFilter='LINEAR'))


# Missing required properties
@case
def required_accessor_component_type():
    return edit(triangle, lambda g: g['accessors'][1].pop('componentType'))


@case
def required_buffer_byte_length():
    return edit(triangle, lambda g: g['buffers'][0].pop('byteLength'))


@case
def required_primitive_attributes():
    return edit(triangle, lambda g: primitive(g).pop('attributes'))


@case
def required_asset_version():
    return edit(triangle, lambda g: g['asset'].pop('version'))


@case
def required_buffer_view_buffer():
    return edit(triangle, lambda g: g['bufferViews'][1].pop('buffer'))


@case
def required_texture_index():
    return edit(textured, lambda g: g['materials'][0]['pbrMetallicRoughness']
                ['baseColorTexture'].pop('index'))


@case
def required_extensions_used():
    return edit(triangle, lambda g: g.update(extensionsRequired=['KHR_texture_basisu']))


# What a material needs of its primitive
@case
def tangent_space_clearcoat_normal():
    # A clearcoat normal map needs a tangent space; no TANGENT, and no base normal map to make
    # one from.
    def change(g):
        g['materials'][0]['extensions'] = {
            'KHR_materials_clearcoat': {'clearcoatFactor': 1, 'clearcoatNormalTexture': {'index': 0}}}
        g['extensionsUsed'] = ['KHR_materials_clearcoat']
    return edit(textured, change)


# Extension objects
@case
def texture_transform_offset_type():
    def change(g):
        g['materials'][0]['pbrMetallicRoughness']['baseColorTexture']['extensions'] = {
            'KHR_texture_transform': {'offset': '0.5 0.5'}}
        g['extensionsUsed'] = ['KHR_texture_transform']
    return edit(textured, change)


@case
def texture_transform_not_object():
    def change(g):
        g['materials'][0]['pbrMetallicRoughness']['baseColorTexture']['extensions'] = {
            'KHR_texture_transform': [0.5, 0.5]}
        g['extensionsUsed'] = ['KHR_texture_transform']
    return edit(textured, change)


# Accessor data
@case
def non_finite_position():
    return triangle(positions=[0, 0, 0, 1, 0, 0, 0, float('nan'), 0])


@case
def non_finite_texcoord():
    return textured(uvs=[0, 0, float('inf'), 0, 0, 1])


@case
def number_overflow():
    text = json.dumps(triangle(), indent=1)
    return text.replace('"max": [\n    1,', '"max": [\n    1e999999,', 1)


@case
def bounds_position_missing():
    return edit(triangle, lambda g: [g['accessors'][0].pop(k) for k in ('min', 'max')])


@case
def bounds_position_max_too_large():
    return edit(triangle, lambda g: g['accessors'][0].update(max=[2, 1, 0]))


@case
def bounds_position_element_above_max():
    return edit(triangle, lambda g: g['accessors'][0].update(max=[0.5, 1, 0]))


@case
def bounds_wrong_length():
    return edit(triangle, lambda g: g['accessors'][0].update(min=[0, 0]))


@case
def non_unit_normal():
    return triangle(normals=[0, 0, 1.5] * 3)


@case
def non_unit_tangent():
    return normal_mapped(tangents=[2, 0, 0, 1] * 3)


@case
def tangent_bad_sign():
    return normal_mapped(tangents=[1, 0, 0, 0.5] * 3)


@case
def rotation_not_unit():
    return edit(triangle, lambda g: g['nodes'][0].update(rotation=[0, 0, 0.8, 0.8]))


# The scene
@case
def scene_without_scenes():
    return edit(triangle, lambda g: g.pop('scenes'))


@case
def scene_out_of_range():
    return edit(triangle, lambda g: g.update(scene=2))


@case
def scene_negative():
    return edit(triangle, lambda g: g.update(scene=-1))


@case
def scene_no_nodes():
    return edit(triangle, lambda g: g['scenes'][0].update(nodes=[]))


# Texture coordinates and indices
@case
def texcoord_set_missing():
    return edit(textured, lambda g: g['materials'][0]['pbrMetallicRoughness']
                ['baseColorTexture'].update(texCoord=1))


@case
def texcoord_none():
    return edit(textured, lambda g: primitive(g)['attributes'].pop('TEXCOORD_0'))


@case
def indices_accessor_missing():
    return edit(triangle, lambda g: primitive(g).update(indices=9))


@case
def indices_float():
    return edit(triangle, lambda g: g['accessors'][3].update(componentType=5126, count=1,
                                                              type='SCALAR'))


@case
def indices_restart_value():
    g = triangle()
    data = base64.b64decode(g['buffers'][0]['uri'].split(',', 1)[1])
    set_buffer(g, data[:100] + struct.pack('<H', 65535) + data[102:])
    return g


@case
def attribute_counts_differ():
    return edit(triangle, lambda g: g['accessors'][1].update(count=2))


# Invalid enums
@case
def enum_primitive_mode():
    return edit(triangle, lambda g: primitive(g).update(mode=7))


@case
def enum_component_type():
    return edit(triangle, lambda g: g['accessors'][1].update(componentType=5127))


@case
def enum_accessor_type():
    return edit(triangle, lambda g: g['accessors'][1].update(type='VEC5'))


@case
def enum_image_mime_type():
    return edit(textured, lambda g: g['images'][0].update(mimeType='image/gif'))


@case
def enum_unused_mode():
    # A second mesh no node uses: the loader never reads it.
    def change(g):
        g['meshes'].append(copy.deepcopy(g['meshes'][0]))
        g['meshes'][1]['primitives'][0]['mode'] = 9
    return edit(triangle, change)


# Dangling references
@case
def ref_texture_sampler():
    return edit(textured, lambda g: g['textures'][0].update(sampler=4))


@case
def ref_color_buffer_view():
    return with_color(triangle(), {'bufferView': 9, 'componentType': 5126, 'count': 3,
                                   'type': 'VEC3'})


@case
def ref_buffer_view_buffer():
    return edit(triangle, lambda g: g['bufferViews'][2].update(buffer=3))


@case
def ref_occlusion_texture():
    return edit(textured, lambda g: g['materials'][0].update(occlusionTexture={'index': 5}))


@case
def ref_skin_joint():
    # With inverse bind matrices: tinygltf 2.7 refuses a skin without them.
    identity = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
    g = triangle(extra=f32(identity * 2))
    g['bufferViews'].append({'buffer': 0, 'byteOffset': 152, 'byteLength': 128})
    g['accessors'].append({'bufferView': 5, 'componentType': 5126, 'count': 2, 'type': 'MAT4'})
    g['skins'] = [{'inverseBindMatrices': 5, 'joints': [0, 7]}]
    return g


@case
def ref_unreached_node_camera():
    def change(g):
        g['nodes'].append({'name': 'Unused', 'camera': 3})
    return edit(triangle, change)


@case
def ref_negative_mesh():
    return edit(triangle, lambda g: g['nodes'][0].update(mesh=-1))


@case
def ref_light_in_unused_node():
    def change(g):
        with_lights(g)
        g['scenes'][0]['nodes'].pop()
        g['nodes'][1]['extensions']['KHR_lights_punctual']['light'] = 2
    return edit(triangle, change)


# Ranges, versions and extensions
@case
def range_roughness():
    return edit(triangle, lambda g: g['materials'][0]['pbrMetallicRoughness'].update(
        roughnessFactor=1.5))


@case
def range_byte_stride():
    return edit(triangle, lambda g: g['bufferViews'][0].update(byteStride=2))


@case
def range_count_zero():
    return with_color(triangle(), {'bufferView': 1, 'componentType': 5126, 'count': 0,
                                   'type': 'VEC3'})


@case
def asset_major_version():
    return edit(triangle, lambda g: g['asset'].update(version='3.0'))


@case
def glb_wrong_type():
    return glb(edit(triangle, lambda g: g['nodes'][0].update(mesh=[0])))


# [SECTION] Validator-clean files (valid/)
VALID = {}


def valid(fn):
    VALID[fn.__name__] = fn
    return fn


@valid
def triangle_lit():
    return triangle()


@valid
def textured_triangle():
    return textured()


@valid
def normal_mapped_triangle():
    return normal_mapped()


@valid
def spot_light():
    return with_lights(triangle())


@valid
def normalized_texcoords():
    # Normalized unsigned bytes: min and max hold the stored integers, not 0..1.
    g = textured(extra=bytes([0, 0, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0]))
    g['bufferViews'].append({'buffer': 0, 'byteOffset': 152, 'byteLength': 10, 'byteStride': 4,
                             'target': 34962})
    g['accessors'].append({'bufferView': 5, 'componentType': 5121, 'normalized': True,
                           'count': 3, 'type': 'VEC2', 'min': [0, 0], 'max': [255, 255]})
    primitive(g)['attributes']['TEXCOORD_0'] = 5
    return g


@valid
def sparse_positions():
    # The base positions are zeros; a sparse block moves vertices 1 and 2.
    g = triangle(extra=struct.pack('<2B', 1, 2) + b'\0\0' + f32([1, 0, 0, 0, 1, 0]))
    g['bufferViews'] += [{'buffer': 0, 'byteOffset': 152, 'byteLength': 2},
                         {'buffer': 0, 'byteOffset': 156, 'byteLength': 24}]
    g['accessors'][0] = {'componentType': 5126, 'count': 3, 'type': 'VEC3',
                         'min': [0, 0, 0], 'max': [1, 1, 0],
                         'sparse': {'count': 2,
                                    'indices': {'bufferView': 5, 'componentType': 5121},
                                    'values': {'bufferView': 6}}}
    return g


@valid
def two_scenes():
    def change(g):
        g['nodes'].append({'name': 'Second', 'mesh': 0, 'translation': [2, 0, 0]})
        g['scenes'].append({'nodes': [1]})
        g['scene'] = 1
    return edit(triangle, change)


@valid
def binary_triangle_glb():
    return glb(triangle())


# [SECTION] Writing
def write(folder, name, made):
    if isinstance(made, bytes):
        path, data = os.path.join(folder, name + '.glb'), made
    else:
        text = made if isinstance(made, str) else json.dumps(made, indent=1)
        path, data = os.path.join(folder, name + '.gltf'), (text + '\n').encode()
    with open(path, 'wb') as f:
        f.write(data)


def main():
    os.makedirs(os.path.join(HERE, 'valid'), exist_ok=True)
    for name, fn in CASES.items():
        write(HERE, name, fn())
    for name, fn in VALID.items():
        write(os.path.join(HERE, 'valid'), name.replace('_glb', ''), fn())


if __name__ == '__main__':
    main()
