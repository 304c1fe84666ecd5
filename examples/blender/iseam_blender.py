"""Seamless textures in Blender with iseam.

Builds an iseam atlas for a mesh whose UV map is a grid-preserving
parameterization (GPP), bakes a texture into it with Cycles (or takes a
painted image), stitches it, and sets up the material the way a seamless
result needs:

  * the image texture's interpolation matches the atlas filter: Closest for
    nearest, Linear for bilinear, Cubic for bicubic (Cycles' Cubic is the
    uniform cubic B-spline, iseam's bicubic); Blender has no biquadratic
    lookup, so that filter is refused;
  * extension Extend (clamp to edge), the atlas's own UV map;
  * colour space Non-Color for data textures (--color keeps sRGB and stitches
    weighted rows in linear light);
  * view transform Standard, so that what is judged is the texture itself.

Run it with Blender's Python, or with the bpy module from PyPI (pip install
bpy==4.2.0 in a Python 3.11 venv), with iseam's bindings importable
(pip install ./bindings/python, or PYTHONPATH=bindings/python):

    blender --background --python examples/blender/iseam_blender.py -- --demo --render-dir out
    python examples/blender/iseam_blender.py --mesh model.obj --filter bicubic --render-dir out
    python examples/blender/iseam_blender.py --mesh model.obj --image painted.png --save out/model.blend

Without --mesh, the active object of the open file is used (its active UV
map is the GPP). --demo makes a cube-sphere with a GPP (iseam.models), at
scale 8 unless --scale says otherwise, and no chart merging, so seams run
everywhere.

Outputs in --render-dir: atlas-before.png, atlas-after.png (the texture
before and after stitching), render-before.png, render-after.png (Cycles,
close up on a seam), and the seam error of both, measured by iseam's own
sampler, printed. --save writes a .blend with the new object and its
material (the image packed).
"""

import argparse
import math
import os
import sys

import bpy
import numpy as np

import iseam
from iseam import models
from mathutils import Vector

INTERPOLATION = {"nearest": "Closest", "bilinear": "Linear", "bicubic": "Cubic"}


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    p = argparse.ArgumentParser(prog="iseam_blender.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--mesh", help="OBJ to import (its UVs are the GPP); default: the active object")
    p.add_argument("--demo", action="store_true", help="a generated cube-sphere instead of --mesh")
    p.add_argument("--filter", default="bilinear", choices=["nearest", "bilinear", "bicubic", "biquadratic"],
                   help="the lookup the texture will be sampled with (default bilinear)")
    p.add_argument("--scale", type=int, default=0, help="texels per grid unit (default: automatic)")
    p.add_argument("--no-coalesce", action="store_true", help="keep every facet its own chart")
    p.add_argument("--image", help="a painted atlas image to stitch instead of baking")
    p.add_argument("--noise-scale", type=float, default=6.0, help="the baked noise pattern's scale (default 6)")
    p.add_argument("--color", action="store_true", help="a colour texture (sRGB) instead of data (Non-Color)")
    p.add_argument("--render-dir", help="write the atlas images and before/after renders here")
    p.add_argument("--save", help="save the .blend here")
    return p.parse_args(argv)


def mesh_arrays(obj):
    """Positions (object space), facets and per-corner UVs of a Blender mesh, in
    Blender's polygon and loop order."""
    me = obj.data
    if not me.uv_layers.active:
        raise SystemExit(f"{obj.name}: no UV map; iseam needs one holding a grid-preserving parameterization")
    positions = np.array([v.co[:] for v in me.vertices], dtype=np.float64)
    facets = [[me.loops[l].vertex_index for l in poly.loop_indices] for poly in me.polygons]
    uv = me.uv_layers.active.data
    uvs = np.array([uv[l].uv[:] for poly in me.polygons for l in poly.loop_indices], dtype=np.float64)
    return positions, facets, uvs


def object_from_atlas(name, atlas):
    """A new Blender object holding the atlas's mesh (the input, split into quads
    if it had no UVs) with its atlas UVs as the active UV map."""
    m = atlas.mesh
    starts = np.concatenate([[0], np.cumsum(m.facet_sizes, dtype=np.int64)])
    facets = [m.corners[starts[f]:starts[f + 1]].tolist() for f in range(len(m.facet_sizes))]
    me = bpy.data.meshes.new(name)
    me.from_pydata(m.positions.tolist(), [], facets)
    layer = me.uv_layers.new(name="iseam atlas")
    layer.data.foreach_set("uv", np.asarray(atlas.uvs, dtype=np.float32).ravel())
    me.uv_layers.active = layer
    obj = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def material_for(obj, image, filter_name, bake_noise_scale=None):
    """The display material: image texture -> emission, with the settings a
    seamless lookup needs. With bake_noise_scale, also a noise texture wired
    to a second emission for Cycles' bake (selected as the bake target)."""
    mat = bpy.data.materials.new(obj.name + " iseam")
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    out = nodes.new("ShaderNodeOutputMaterial")
    emit = nodes.new("ShaderNodeEmission")
    links.new(emit.outputs["Emission"], out.inputs["Surface"])
    uvmap = nodes.new("ShaderNodeUVMap")
    uvmap.uv_map = "iseam atlas"
    tex = nodes.new("ShaderNodeTexImage")
    tex.image = image
    tex.interpolation = INTERPOLATION[filter_name]
    tex.extension = "EXTEND"
    links.new(uvmap.outputs["UV"], tex.inputs["Vector"])
    if bake_noise_scale is not None:
        coords = nodes.new("ShaderNodeTexCoord")
        noise = nodes.new("ShaderNodeTexNoise")
        noise.inputs["Scale"].default_value = bake_noise_scale
        noise.inputs["Detail"].default_value = 4.0
        links.new(coords.outputs["Object"], noise.inputs["Vector"])
        links.new(noise.outputs["Color"], emit.inputs["Color"])
    else:
        links.new(tex.outputs["Color"], emit.inputs["Color"])
    nodes.active = tex  # the bake target
    obj.data.materials.clear()
    obj.data.materials.append(mat)
    return mat, tex, emit


def pixels_of(image):
    """The image as iseam's memory order: H x W x 4 float32, row 0 at the top
    (Blender's row 0 is the bottom row)."""
    px = np.empty(image.size[0] * image.size[1] * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    return px.reshape(image.size[1], image.size[0], 4)[::-1].copy()


def set_pixels(image, array):
    image.pixels.foreach_set(np.ascontiguousarray(array[::-1], dtype=np.float32).ravel())
    image.update()


def bake_noise(obj, image, filter_name):
    """Cycles' emission bake of the procedural noise into the atlas image. The
    margin (extend) fills the ring of texels just outside each chart that the
    filter reads: stitching then makes the constrained ones agree."""
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 1
    bpy.ops.object.select_all(action="DESELECT")
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    margin = {"nearest": 2, "bilinear": 2, "bicubic": 3}[filter_name]
    bpy.ops.object.bake(type="EMIT", margin=margin, margin_type="EXTEND", use_clear=True)


def seam_camera(atlas, obj):
    """A camera close to the middle of the longest seam edge, looking at it
    along the mean normal of its two facets: a few texels fill the view."""
    m = atlas.mesh
    charts = atlas.facet_charts
    starts = np.concatenate([[0], np.cumsum(m.facet_sizes, dtype=np.int64)])
    owner = {}
    best = None
    for f in range(len(m.facet_sizes)):
        c = m.corners[starts[f]:starts[f + 1]]
        for i in range(len(c)):
            a, b = int(c[i]), int(c[(i + 1) % len(c)])
            g = owner.get((b, a))
            if g is not None and charts[g] != charts[f]:
                length = np.linalg.norm(m.positions[a] - m.positions[b])
                if best is None or length > best[0]:
                    best = (length, a, b, f, g)
            owner[(a, b)] = f
    if best is None:
        raise SystemExit("the atlas has no seam to look at (one chart)")
    _, a, b, f, g = best
    mid = (m.positions[a] + m.positions[b]) / 2
    normal = np.zeros(3)
    for h in (f, g):
        p = m.positions[m.corners[starts[h]:starts[h + 1]]]
        normal += np.cross(p[1] - p[0], p[2] - p[0])
    normal /= np.linalg.norm(normal)
    c0 = starts[f]
    tc = np.asarray(atlas.texel_coords)
    texel = np.linalg.norm(m.positions[m.corners[c0]] - m.positions[m.corners[c0 + 1]]) / max(
        1e-12, np.linalg.norm(tc[c0] - tc[c0 + 1]))  # world units per texel
    distance = 6 * texel / math.tan(math.radians(20))
    cam_data = bpy.data.cameras.new("iseam seam camera")
    cam_data.angle = math.radians(40)
    cam = bpy.data.objects.new("iseam seam camera", cam_data)
    bpy.context.scene.collection.objects.link(cam)
    cam.location = (obj.matrix_world @ Vector((mid + normal * distance).tolist()))[:]
    direction = Vector((-normal).tolist())
    cam.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    bpy.context.scene.camera = cam
    return cam


def render(path):
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.samples = 16
    scene.render.resolution_x, scene.render.resolution_y = 480, 360
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)


def main():
    args = parse_args()
    if args.filter == "biquadratic":
        raise SystemExit("Blender has no biquadratic texture lookup: use --filter bicubic (Cycles' Cubic)")
    scene = bpy.context.scene
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    if args.demo or args.mesh:
        bpy.ops.wm.read_factory_settings(use_empty=True)
        scene = bpy.context.scene
        scene.view_settings.view_transform = "Standard"
    if args.demo:
        positions, facets, uvs = models.cube_sphere(6)
        name = "cube_sphere"
    else:
        if args.mesh:
            bpy.ops.wm.obj_import(filepath=args.mesh, forward_axis="NEGATIVE_Z", up_axis="Y")
        source = bpy.context.view_layer.objects.active or (bpy.context.selected_objects or [None])[0]
        if source is None or source.type != "MESH":
            raise SystemExit("no mesh: give --mesh FILE, --demo, or make a mesh the active object")
        positions, facets, uvs = mesh_arrays(source)
        name = source.name
        source.hide_render = True
    atlas = iseam.build(positions=positions, facets=facets, uvs=uvs, filter=args.filter,
                        scale=args.scale or (8 if args.demo else None),
                        coalesce=not (args.no_coalesce or args.demo))
    print(f"iseam: {name}: atlas {atlas.width} x {atlas.height}, scale {atlas.scale}, "
          f"{atlas.report['charts']} charts, {atlas.report['constrained_texels']} constrained texels")
    obj = object_from_atlas(name + " (iseam)", atlas)

    image = bpy.data.images.new("iseam atlas", atlas.width, atlas.height, alpha=True, float_buffer=True)
    image.colorspace_settings.name = "sRGB" if args.color else "Non-Color"
    if args.image:
        painted = iseam.read_image(args.image)
        if painted.shape[:2] != (atlas.height, atlas.width):
            raise SystemExit(f"{args.image} is {painted.shape[1]} x {painted.shape[0]}, the atlas "
                             f"{atlas.width} x {atlas.height}")
        if painted.ndim == 2:
            painted = painted[:, :, None]
        rgba = np.ones((atlas.height, atlas.width, 4), dtype=np.float32)
        scale = 255.0 if painted.dtype == np.uint8 else 65535.0 if painted.dtype == np.uint16 else 1.0
        rgba[:, :, :min(4, painted.shape[2])] = painted[:, :, :4].astype(np.float32) / scale
        before = rgba
        mat, tex, emit = material_for(obj, image, args.filter)
    else:
        mat, tex, emit = material_for(obj, image, args.filter, bake_noise_scale=args.noise_scale)
        bake_noise(obj, image, args.filter)
        before = pixels_of(image)
        # Back to displaying the image instead of the noise.
        links = mat.node_tree.links
        links.new(tex.outputs["Color"], emit.inputs["Color"])
    # Float images stitch as they are; an sRGB colour texture's weighted rows
    # would average in linear light (srgb=True matters for 8-bit images).
    after = atlas.stitch_map.apply(before)
    errors = [iseam.seam_error(atlas, img).max_error for img in (before, after)]
    print(f"iseam: seam error (iseam's sampler, {args.filter}): before {errors[0]:.6f}, after {errors[1]:.6f}")
    set_pixels(image, after)
    image.pack()

    if args.render_dir:
        os.makedirs(args.render_dir, exist_ok=True)
        for label, pixels in (("before", before), ("after", after)):
            iseam.write_image(os.path.join(args.render_dir, f"atlas-{label}.png"),
                              (np.clip(pixels, 0, 1) * 255 + 0.5).astype(np.uint8))
        seam_camera(atlas, obj)
        for label, pixels in (("before", before), ("after", after)):
            set_pixels(image, pixels)
            render(os.path.abspath(os.path.join(args.render_dir, f"render-{label}.png")))
        set_pixels(image, after)
        image.pack()
    if args.save:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args.save))
    print("iseam: done")


if __name__ == "__main__":
    main()
