"""Rebuild a blanch job in Blender and render it with Cycles (the peer renderer).

Run:
  blender -b --factory-startup --python bench/cycles_scene.py -- \
      (--job JOB.json | --default) [--spp N] [--res WxH] [--threads N] \
      --out OUT.png [--json RESULT.json] [--normals limit|mesh] \
      [--material diffuse|skin] [--sss 0|1] [--sss-method fixed|adjusted] \
      [--albedo R,G,B | --albedo-texture IMG] \
      [--mfp-mm R,G,B] [--roughness X] [--ior X]

--default reads bench/default_job.json (the same text as blanch's built-in job).
--spp / --res override the job's render settings; --threads fixes Cycles' thread count.
--material skin (the default for a job whose material is blanch's "skin") renders a Principled
BSDF instead of the Diffuse BSDF (see "Skin material" below); --sss 1 turns its random-walk
subsurface on (default: 1 for a job in "subsurface" mode, else 0).

Writes the 8-bit sRGB PNG ('Standard' view transform, no dither) and, with --json, the timings:
  render_s  wall time of bpy.ops.render.render() alone (sync + BVH + path tracing)
  sync_s    the "Time:" of Cycles' first "Sample 0/N" status line on stdout (scene sync,
            BVH build, kernel set-up; 10 ms resolution)
  trace_s   render_s - sync_s: path tracing only (the part comparable to blanch's seconds)
  import_s  glTF import and scene construction before rendering

How blanch's scene maps to Blender (see docs/performance.md, "Peer comparison: Cycles"):
- glTF is Y-up, Blender Z-up; the glTF importer rotates by R_x(+90 deg): (x, y, z)_gltf ->
  (x, -z, y)_blender. Every job coordinate (camera, lights) goes through the same map.
- Geometry: the importer's merge_vertices plus a weld by position (as blanch welds) gives the
  closed 1159-vertex control mesh, and a Subdivision Surface modifier (Catmull-Clark, render
  level = job level, limit surface on, quality 10) refines it in Blender: the same counts as
  blanch (27 770 vertices, 27 768 quads at level 2). blanch exports nothing. Not identical:
  blanch uses OpenSubdiv's TRI_SUB_SMOOTH triangle rule, Blender only the plain Catmark rule.
  --normals limit (default) bakes the level-L mesh before rendering, with custom normals from
  level L + 2 at the same limit points (blanch shades with limit normals), so Cycles' sync
  holds no subdivision; --normals mesh keeps the live modifier and Blender's normals.
- Camera: from/at/up -> camera matrix (Blender cameras look down local -Z, +Y up);
  sensor_fit VERTICAL, angle_y = fov_deg.
- Rect light -> AREA light, local X = blanch frame.s, local Y = -frame.t, local -Z = normal
  (Cycles area lights emit toward local -Z, one-sided).  Power: Cycles 3.4 evaluates an area
  light of strength P (W) and area A as radiance L = P * 0.25 / A (kernel: eval_fac =
  0.25 * invarea; strength = colour * energy; emission closure = 1), so P = 4 A L, *not* the
  radiometric pi A L the "Watts" label suggests.  Checked by a test render: a diffuse white
  plane under a 1 W area light matched P/(4A) to 0.01 % and missed P/(pi A) by 27 %.
- Sphere light -> POINT light of that radius: L = P / (4 pi * pi r^2), so P = 4 pi^2 r^2 L.
- Environment radiance -> world Background colour, strength 1.
- Diffuse material -> Diffuse BSDF (roughness 0) with the albedo on every slot.
- Skin material (--material skin; bench/compare_sss.sh): blanch's skin is a diffuse base
  ("shader" mode) or a random walk ("subsurface" mode) under a rough dielectric coat. Cycles gets
  a Principled BSDF (GGX), Base Color = Subsurface Color = the albedo (--albedo R,G,B uniform, or
  --albedo-texture IMG through the glTF UVs: blanch bake's linear base.exr, the albedo blanch's
  skin shows at zero force), Subsurface = --sss (0: Principled diffuse; 1: random walk with
  --sss-method fixed, the default: RANDOM_WALK_FIXED_RADIUS, which in 3.4 inverts the albedo
  with a fit equal to d'Eon's for isotropic scattering and takes sigma_t = 4 pi / radius, so
  Subsurface Radius = 4 pi mfp gives sigma_t = 1 / mfp, as blanch; --sss-method adjusted:
  RANDOM_WALK with Radius = mfp, which 3.4 rescales per channel by sqrt(3 (1 - alpha')) from
  the albedo, for skin a nearly grey medium several times shorter), mfp from --mfp-mm (default
  the job's mfp_mm or 1.0, 0.35, 0.2 mm),
  Subsurface IOR = IOR = ior (1.4), Roughness = roughness (0.45; both alpha = roughness^2),
  Specular = F0 / 0.08 with F0 = ((ior - 1) / (ior + 1))^2 (0.35 for 1.4: Principled's
  dielectric specular ignores its IOR input), tints, sheen, clearcoat 0. Not identical: blanch
  layers the coat over the base (base light pays the coat's transmission both ways), Principled
  adds its specular lobe to an un-attenuated Disney diffuse (with its roughness retro-reflection);
  reflective caustics are on for skin, so glossy after a diffuse bounce is kept, as blanch does.
- Path depth: blanch's max_depth counts scattering vertices (NEE at each, emission found after
  the last); Cycles' max_bounces = N allows N + 1 scattering vertices (kernel max_bounce =
  N + 1, "0 = direct lighting only"). So max_bounces = diffuse_bounces = max_depth - 1.
- Pixel filter: blanch samples a Gaussian with sigma 0.5 px (truncated at 1.5 px).  Cycles'
  Gaussian of filter_width w has sigma = w / 4 (table over 3w, exp(-2 (6v / 3w)^2)), so
  w = 2.0 px gives the same sigma (truncated at 3 px; the tail beyond 1.5 px holds 0.3 %).
"""

import argparse
import json
import math
import os
import re
import sys
import tempfile
import time

import bmesh
import bpy
from mathutils import Matrix, Vector, kdtree

T_START = time.perf_counter()
HERE = os.path.dirname(os.path.abspath(__file__))


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser(prog="cycles_scene.py")
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--job", help="blanch job file (JSON)")
    src.add_argument("--default", action="store_true", help="bench/default_job.json")
    ap.add_argument("--spp", type=int)
    ap.add_argument("--res", help="WxH")
    ap.add_argument("--threads", type=int, default=0, help="0: Cycles picks (all cores)")
    ap.add_argument("--out", required=True, help="PNG path")
    ap.add_argument("--exr", help="also write the linear render as a float EXR (for RMSE)")
    ap.add_argument("--seed", type=int, help="Cycles' seed (default: the job's)")
    ap.add_argument("--adaptive", type=float, default=0.0,
                    help="Cycles' adaptive sampling noise threshold (0: off, fixed spp; "
                         "0.01 is Blender's default)")
    ap.add_argument("--json", help="timings and settings as JSON")
    ap.add_argument("--normals", choices=("limit", "mesh"), default="limit",
                    help="limit: bake the level-L mesh with near-limit normals (from level L+2) "
                         "as custom normals, as blanch shades with limit normals; mesh: keep the "
                         "modifier live, Cycles smooths the level-L faces' normals")
    ap.add_argument("--material", choices=("diffuse", "skin"),
                    help="diffuse: Diffuse BSDF with the job's albedo; skin: Principled BSDF as "
                         "blanch's skin (default: skin if the job's material is 'skin')")
    ap.add_argument("--sss", type=int, choices=(0, 1),
                    help="skin: 0 Principled without subsurface (blanch 'shader'), 1 random-walk "
                         "subsurface (blanch 'subsurface'); default from the job's mode")
    alb = ap.add_mutually_exclusive_group()
    alb.add_argument("--albedo", help="skin: uniform linear albedo R,G,B")
    alb.add_argument("--albedo-texture", help="skin: linear albedo image on the glTF UVs "
                                              "(blanch bake's base.exr)")
    ap.add_argument("--sss-method", choices=("fixed", "adjusted"), default="fixed",
                    help="skin: fixed (RANDOM_WALK_FIXED_RADIUS, sigma_t = 1/mfp as blanch; "
                         "default) or adjusted (RANDOM_WALK, radius rescaled from the albedo)")
    ap.add_argument("--mfp-mm", help="skin: mean free path R,G,B in mm (default: job or 1,0.35,0.2)")
    ap.add_argument("--roughness", type=float, help="skin: coat roughness (default: job or 0.45)")
    ap.add_argument("--ior", type=float, help="skin: coat IOR (default: job or 1.4)")
    return ap.parse_args(argv)


def rgb_arg(text, name):
    v = [float(x) for x in text.split(",")]
    if len(v) == 1:
        v = v * 3
    if len(v) != 3:
        raise SystemExit("cycles_scene.py: %s wants R,G,B, got %r" % (name, text))
    return v


def gltf_to_blender(v):
    """glTF Y-up -> Blender Z-up, the same rotation the glTF importer applies."""
    return Vector((v[0], -v[2], v[1]))


def frame_from_normal(n):
    """blanch's Frame::from_normal (Duff et al. 2017): returns (s, t) around unit n."""
    sign = math.copysign(1.0, n[2])
    a = -1.0 / (sign + n[2])
    b = n[0] * n[1] * a
    s = (1 + sign * n[0] * n[0] * a, sign * b, -sign * n[0])
    t = (b, sign + n[1] * n[1] * a, -n[1])
    return s, t


def basis_matrix(x, y, z, loc):
    m = Matrix.Identity(4)
    for r in range(3):
        m[r][0], m[r][1], m[r][2], m[r][3] = x[r], y[r], z[r], loc[r]
    return m


def warn(msg):
    print("cycles_scene.py: warning: " + msg, file=sys.stderr)


def load_job(args):
    path = os.path.join(HERE, "default_job.json") if args.default else args.job
    with open(path) as f:
        job = json.load(f)
    base = os.path.dirname(os.path.abspath(path))
    render = dict(width=512, height=512, spp=64, seed=0, max_depth=8)
    render.update(job.get("render", {}))
    if args.spp:
        render["spp"] = args.spp
    if args.res:
        w, h = args.res.lower().split("x")
        render["width"], render["height"] = int(w), int(h)
    job["render"] = render
    job["scene"] = os.path.normpath(os.path.join(base, job["scene"]))
    return path, job


def import_hand(job, normals):
    # Debian's numpy 1.24 dropped np.bool, which Blender 3.4's glTF importer still uses.
    import warnings
    import numpy
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if not hasattr(numpy, "bool"):
            numpy.bool = bool
    bpy.ops.import_scene.gltf(filepath=job["scene"], merge_vertices=True)
    meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
    if not meshes:
        raise SystemExit("cycles_scene.py: no mesh in " + job["scene"])
    sub = job.get("subdivision", {})
    scheme, level = sub.get("scheme", "auto"), int(sub.get("level", 2))
    if scheme == "loop" or (scheme == "auto" and all(len(p.vertices) == 3 for o in meshes for p in o.data.polygons)):
        warn("Blender has no Loop subdivision; using Catmull-Clark (blanch 'auto' picks Loop "
             "for all-triangle meshes)")
    info = []
    for o in meshes:
        me = o.data
        n_file = len(me.vertices)
        # The file splits vertices along UV/normal seams; merge_vertices only merges exact
        # duplicates. Weld by position, as blanch does, so the subdivided surface is closed.
        bm = bmesh.new()
        bm.from_mesh(me)
        bmesh.ops.remove_doubles(bm, verts=bm.verts, dist=1e-7)
        bm.to_mesh(me)
        bm.free()
        me.update()
        # Smooth shading from the subdivided surface itself: drop the file's split normals
        # (the modifier would discard them anyway) and auto-smooth edge splitting.
        if me.has_custom_normals:
            bpy.context.view_layer.objects.active = o
            bpy.ops.object.select_all(action="DESELECT")
            o.select_set(True)
            bpy.ops.mesh.customdata_custom_splitnormals_clear()
        me.use_auto_smooth = False
        for p in me.polygons:
            p.use_smooth = True
        info.append({"object": o.name, "file_vertices_after_import": n_file,
                     "control_vertices": len(me.vertices),
                     "control_faces": len(me.polygons)})
        if level > 0:
            m = o.modifiers.new("blanch_subdivision", "SUBSURF")  # after the Armature modifier
            m.subdivision_type = "CATMULL_CLARK"
            m.levels = level
            m.render_levels = level
            m.use_limit_surface = True  # blanch projects to the limit surface too
            m.quality = 10  # patch accuracy near extraordinary vertices (default 3)
            m.boundary_smooth = "ALL"
            m.uv_smooth = "PRESERVE_BOUNDARIES"
            m.use_creases = False
        # Cycles 3.x offsets shadow rays of smooth-shaded triangles by default; blanch does not.
        for owner in (o, getattr(o, "cycles", None)):
            if owner is not None and hasattr(owner, "shadow_terminator_geometry_offset"):
                owner.shadow_terminator_geometry_offset = 0.0
            if owner is not None and hasattr(owner, "shadow_terminator_offset"):
                owner.shadow_terminator_offset = 0.0
    if normals == "limit" and level > 0:
        meshes = [bake_limit_normals(o, level, rec) for o, rec in zip(meshes, info)]
    depsgraph = bpy.context.evaluated_depsgraph_get()
    lo, hi = Vector((1e30,) * 3), Vector((-1e30,) * 3)
    for o, rec in zip(meshes, info):
        ev = o.evaluated_get(depsgraph)
        me = ev.to_mesh()
        rec["refined_vertices"], rec["refined_faces"] = len(me.vertices), len(me.polygons)
        for v in me.vertices:
            w = ev.matrix_world @ v.co
            lo = Vector(map(min, lo, w))
            hi = Vector(map(max, hi, w))
        ev.to_mesh_clear()
    return meshes, info, (lo, hi)


def evaluated_arrays(obj):
    """World-space vertex positions and vertex normals of obj's evaluated mesh."""
    ev = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    me = ev.to_mesh()
    mw = ev.matrix_world
    nm = mw.to_3x3().inverted_safe().transposed()
    pos = [mw @ v.co for v in me.vertices]
    nor = [(nm @ v.normal).normalized() for v in me.vertices]
    ev.to_mesh_clear()
    return pos, nor


def bake_limit_normals(obj, level, rec):
    """Replace obj (armature + subdivision modifiers) by a static mesh of its level-`level`
    refinement whose custom normals come from the level + 2 refinement at the same vertices.

    blanch shades with OpenSubdiv limit normals; Blender's modifier only gives the average of
    the level-L faces' normals, which shows the control triangles as faint ripples. With the
    limit surface on, a level-L vertex sits at its limit point, and level L + 2 has a vertex at
    the same point whose face-averaged normal is 16x closer to the limit normal."""
    mod = obj.modifiers["blanch_subdivision"]
    bpy.context.view_layer.update()
    pos_l, _ = evaluated_arrays(obj)
    ev = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    baked = bpy.data.meshes.new_from_object(ev)  # level L, modifiers applied, object space
    mod.levels = mod.render_levels = level + 2
    bpy.context.view_layer.update()
    pos_f, nor_f = evaluated_arrays(obj)
    tree = kdtree.KDTree(len(pos_f))
    for i, p in enumerate(pos_f):
        tree.insert(p, i)
    tree.balance()
    normals, worst = [], 0.0
    inv3 = obj.matrix_world.to_3x3().transposed()  # world -> object for normals (rotation)
    for p in pos_l:
        _, j, d = tree.find(p)
        worst = max(worst, d)
        normals.append((inv3 @ nor_f[j]).normalized())
    new = bpy.data.objects.new(obj.name + "_L%d" % level, baked)
    new.matrix_world = obj.matrix_world.copy()
    bpy.context.scene.collection.objects.link(new)
    for p in baked.polygons:
        p.use_smooth = True
    baked.use_auto_smooth = True  # Blender 3.4 uses custom normals only with auto smooth
    baked.auto_smooth_angle = math.pi
    baked.normals_split_custom_set_from_vertices(normals)
    for attr in ("shadow_terminator_geometry_offset", "shadow_terminator_offset"):
        if hasattr(new, attr):
            setattr(new, attr, 0.0)
    bpy.data.objects.remove(obj)
    rec["normals"] = "custom, from level %d at the level-%d vertices (max match distance %.2e m)" % (
        level + 2, level, worst)
    return new


def new_node_material(name):
    """An empty node material: (material, node tree, output node)."""
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    nt.nodes.clear()
    return m, nt, nt.nodes.new("ShaderNodeOutputMaterial")


def assign_material(meshes, m):
    for o in meshes:
        if not o.material_slots:
            o.data.materials.append(m)
        for slot in o.material_slots:
            slot.link = "DATA"
            slot.material = m


def set_materials(job, meshes, args):
    mats = job.get("materials", {})
    spec = mats.get("default", {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]})
    if set(mats) - {"default"}:
        warn("per-glTF-material entries are ignored; every slot gets 'default'")
    kind = args.material or ("skin" if spec.get("type") == "skin" else "diffuse")
    if kind == "skin":
        return set_skin_material(spec, meshes, args)
    if spec.get("type", "diffuse") != "diffuse":
        warn("material type %r rendered as diffuse" % spec.get("type"))
    albedo = spec.get("albedo", [0.8, 0.8, 0.8])
    m, nt, out = new_node_material("blanch_diffuse")
    d = nt.nodes.new("ShaderNodeBsdfDiffuse")
    d.inputs["Color"].default_value = (albedo[0], albedo[1], albedo[2], 1.0)
    d.inputs["Roughness"].default_value = 0.0  # Lambert
    nt.links.new(d.outputs["BSDF"], out.inputs["Surface"])
    assign_material(meshes, m)
    return albedo


def set_skin_material(spec, meshes, args):
    """blanch's skin (coat over diffuse or random walk) as a Principled BSDF; module docstring."""
    sss = args.sss if args.sss is not None else int(spec.get("mode", "shader") == "subsurface")
    mfp_mm = rgb_arg(args.mfp_mm, "--mfp-mm") if args.mfp_mm else list(spec.get("mfp_mm", [1.0, 0.35, 0.2]))
    rough = args.roughness if args.roughness is not None else float(spec.get("roughness", 0.45))
    ior = args.ior if args.ior is not None else float(spec.get("ior", 1.4))
    f0 = ((ior - 1.0) / (ior + 1.0)) ** 2
    m, nt, out = new_node_material("blanch_skin")
    p = nt.nodes.new("ShaderNodeBsdfPrincipled")
    p.distribution = "GGX"
    # RANDOM_WALK_FIXED_RADIUS: Cycles 3.4 divides the radius by 4 pi (bssrdf_setup_radius) and
    # takes sigma_t = 1 / radius, so radius = 4 pi mfp gives blanch's medium. RANDOM_WALK (the
    # UI default) instead scales each channel's radius by sqrt(3 (1 - alpha')) from the albedo
    # (its skin-like "scattering distance"): for the skin's median base colour (0.12, 0.29,
    # 0.40) x mfp, a nearly grey medium, not blanch's walk (--sss-method adjusted).
    p.subsurface_method = ("RANDOM_WALK_FIXED_RADIUS" if args.sss_method == "fixed"
                           else "RANDOM_WALK")
    radius_scale = 4.0 * math.pi if args.sss_method == "fixed" else 1.0
    info = {"type": "principled", "subsurface": sss, "subsurface_method": p.subsurface_method,
            "mfp_mm": mfp_mm, "sss_method": args.sss_method, "roughness": rough, "ior": ior, "f0": f0, "specular": f0 / 0.08}
    if args.albedo_texture:
        img = bpy.data.images.load(os.path.abspath(args.albedo_texture), check_existing=True)
        img.colorspace_settings.name = "Linear" if img.is_float else "sRGB"
        tex = nt.nodes.new("ShaderNodeTexImage")
        tex.image = img
        tex.interpolation = "Linear"  # bilinear, as blanch's texture lookup
        tex.extension = "REPEAT"
        uv = nt.nodes.new("ShaderNodeUVMap")  # the importer's first UV layer
        nt.links.new(uv.outputs["UV"], tex.inputs["Vector"])
        nt.links.new(tex.outputs["Color"], p.inputs["Base Color"])
        nt.links.new(tex.outputs["Color"], p.inputs["Subsurface Color"])
        info["albedo_texture"] = os.path.abspath(args.albedo_texture)
        info["albedo_texture_colorspace"] = img.colorspace_settings.name
    else:
        albedo = rgb_arg(args.albedo, "--albedo") if args.albedo else list(spec.get("albedo", [0.8, 0.55, 0.45]))
        if not args.albedo and "albedo" not in spec:
            warn("skin without --albedo or --albedo-texture: uniform albedo %s" % albedo)
        p.inputs["Base Color"].default_value = (albedo[0], albedo[1], albedo[2], 1.0)
        p.inputs["Subsurface Color"].default_value = (albedo[0], albedo[1], albedo[2], 1.0)
        info["albedo"] = albedo
    p.inputs["Subsurface"].default_value = float(sss)
    p.inputs["Subsurface Radius"].default_value = [x * 1e-3 * radius_scale for x in mfp_mm]  # m
    p.inputs["Subsurface IOR"].default_value = ior
    p.inputs["Subsurface Anisotropy"].default_value = 0.0  # isotropic, as blanch's walk
    p.inputs["Metallic"].default_value = 0.0
    p.inputs["Specular"].default_value = f0 / 0.08
    p.inputs["Specular Tint"].default_value = 0.0
    p.inputs["Roughness"].default_value = rough
    p.inputs["Anisotropic"].default_value = 0.0
    p.inputs["Sheen"].default_value = 0.0
    p.inputs["Clearcoat"].default_value = 0.0
    p.inputs["IOR"].default_value = ior
    p.inputs["Transmission"].default_value = 0.0
    nt.links.new(p.outputs["BSDF"], out.inputs["Surface"])
    assign_material(meshes, m)
    return info


def add_camera(job, bounds):
    c = job.get("camera")
    if c is None:  # blanch's auto camera (no glTF camera in the hand file)
        lo, hi = bounds
        center_b = (lo + hi) * 0.5
        radius = max(1e-4, 0.5 * (hi - lo).length)
        # back to glTF space for the formula, then forward again
        center = Vector((center_b[0], center_b[2], -center_b[1]))
        d = Vector((0.8, 0.5, 1.0)).normalized()
        fov = 30.0
        frm = center + d * (radius / math.tan(0.5 * math.radians(fov)) * 1.1)
        c = {"from": list(frm), "at": list(center), "up": [0, 1, 0], "fov_deg": fov}
    frm, at, up = (gltf_to_blender(c.get(k, dflt)) for k, dflt in
                   (("from", [0, 0, 1]), ("at", [0, 0, 0]), ("up", [0, 1, 0])))
    w = (at - frm).normalized()      # forward
    u = w.cross(up).normalized()     # right
    v = u.cross(w)                   # true up
    cam = bpy.data.cameras.new("blanch_camera")
    cam.type = "PERSP"
    cam.sensor_fit = "VERTICAL"
    cam.angle_y = math.radians(float(c.get("fov_deg", 30.0)))
    cam.clip_start = 1e-4
    cam.clip_end = 1e4
    if float(c.get("aperture_radius_m", 0)) > 0:
        cam.dof.use_dof = True
        cam.dof.focus_distance = float(c.get("focus_distance_m", 0)) or (at - frm).length
        # Blender aperture: fstop = lens / (2 * radius); lens in mm, radius in m.
        cam.dof.aperture_fstop = cam.lens / (2.0 * 1000.0 * float(c["aperture_radius_m"]))
    obj = bpy.data.objects.new("blanch_camera", cam)
    bpy.context.scene.collection.objects.link(obj)
    obj.matrix_world = basis_matrix(u, v, -w, frm)  # camera looks down local -Z
    bpy.context.scene.camera = obj
    return {"from": list(frm), "at": list(at), "up": list(v), "angle_y_deg": math.degrees(cam.angle_y)}


def add_lights(job):
    out = []
    for i, l in enumerate(job.get("lights", [])):
        typ = l.get("type")
        L = l.get("radiance", [10, 10, 10])
        peak = max(L)
        colour = [x / peak for x in L] if peak > 0 else [1, 1, 1]
        if typ == "rect":
            n = Vector(l.get("normal", [0, -1, 0])).normalized()
            s, t = frame_from_normal(n)
            size = l.get("size", [0.1, 0.1])
            area = size[0] * size[1]
            power = 4.0 * area * peak  # Cycles 3.4: L = P / (4 A)
            ld = bpy.data.lights.new("blanch_rect_%d" % i, "AREA")
            ld.shape = "SQUARE" if size[0] == size[1] else "RECTANGLE"
            ld.size, ld.size_y = size[0], size[1]
            ld.energy = power
            ld.color = colour
            ld.use_shadow = True
            x, y, z = gltf_to_blender(s), -gltf_to_blender(t), -gltf_to_blender(n)
            loc = gltf_to_blender(l.get("center", [0, 0.5, 0]))
            obj = bpy.data.objects.new(ld.name, ld)
            obj.matrix_world = basis_matrix(x, y, z, loc)
            out.append({"type": "AREA", "size_m": size, "area_m2": area, "radiance": L,
                        "power_W": power, "power_if_pi_A_L_W": math.pi * area * peak})
        elif typ == "sphere":
            r = float(l.get("radius", 0.05))
            power = 4.0 * math.pi ** 2 * r * r * peak  # L = P / (4 pi * pi r^2)
            ld = bpy.data.lights.new("blanch_sphere_%d" % i, "POINT")
            ld.shadow_soft_size = r
            ld.energy = power
            ld.color = colour
            obj = bpy.data.objects.new(ld.name, ld)
            obj.location = gltf_to_blender(l.get("center", [0, 0.5, 0]))
            out.append({"type": "POINT", "radius_m": r, "radiance": L, "power_W": power})
        else:
            raise SystemExit("cycles_scene.py: unknown light type %r" % typ)
        bpy.context.scene.collection.objects.link(obj)
        if hasattr(ld, "cycles"):
            ld.cycles.use_multiple_importance_sampling = True
    return out


def set_world(job):
    env = job.get("environment")
    world = bpy.data.worlds.new("blanch_world")
    bpy.context.scene.world = world
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    if env is None:
        colour = [1.0, 1.0, 1.0] if not job.get("lights") else [0.0, 0.0, 0.0]
    elif "map" in env:
        warn("environment maps are not reproduced; using black")
        colour = [0.0, 0.0, 0.0]
    else:
        colour = env.get("radiance", [0.1, 0.1, 0.1])
    bg.inputs["Color"].default_value = (colour[0], colour[1], colour[2], 1.0)
    bg.inputs["Strength"].default_value = 1.0
    return colour


def configure_cycles(job, threads, glossy=False, seed=None, adaptive=0.0):
    scene = bpy.context.scene
    rs = job["render"]
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = int(rs["spp"])
    c.use_adaptive_sampling = adaptive > 0
    if adaptive > 0:
        c.adaptive_threshold = adaptive
        c.adaptive_min_samples = 0  # Cycles' automatic minimum
    c.use_denoising = False
    c.time_limit = 0
    bounces = max(0, int(rs["max_depth"]) - 1)
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = bounces
    c.volume_bounces = 0
    c.transparent_max_bounces = 8
    # Diffuse jobs: no glossy lobe, so no effect. Skin (Principled specular): keep glossy after
    # diffuse bounces, as blanch's coat does; there is no refraction into the scene to caustic.
    c.caustics_reflective = c.caustics_refractive = bool(glossy)
    c.blur_glossy = 0.0
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0  # default 10 would bias the indirect light
    c.light_sampling_threshold = 0.0
    light_tree = None
    if hasattr(c, "use_light_tree"):  # Blender >= 3.5
        c.use_light_tree = False
        light_tree = False
    c.pixel_filter_type = "GAUSSIAN"
    c.filter_width = 2.0  # sigma = width / 4 = 0.5 px, as blanch
    c.seed = int(rs.get("seed", 0)) if seed is None else seed
    c.use_animated_seed = False
    c.film_exposure = 1.0
    for attr in ("use_fast_gi", "use_guiding"):
        if hasattr(c, attr):
            setattr(c, attr, False)
    scene.render.use_persistent_data = False
    scene.render.resolution_x = int(rs["width"])
    scene.render.resolution_y = int(rs["height"])
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0
    scene.render.film_transparent = False
    scene.render.use_motion_blur = False
    scene.render.use_compositing = False
    scene.render.use_sequencer = False
    scene.render.dither_intensity = 0.0
    if threads > 0:
        scene.render.threads_mode = "FIXED"
        scene.render.threads = threads
    vs = scene.view_settings
    scene.display_settings.display_device = "sRGB"
    vs.view_transform = "Standard"
    vs.look = "None"
    vs.exposure = 0.0
    vs.gamma = 1.0
    im = scene.render.image_settings
    im.file_format = "PNG"
    im.color_mode = "RGB"
    im.color_depth = "8"
    im.compression = 15
    return {"max_bounces": bounces, "diffuse_bounces": bounces, "filter": "GAUSSIAN",
            "filter_width_px": 2.0, "light_tree": light_tree, "caustics": bool(glossy),
            "sample_clamp": 0, "adaptive_sampling": adaptive, "denoising": False,
            "seed": c.seed,
            "threads": scene.render.threads, "threads_mode": scene.render.threads_mode,
            "spp": c.samples, "res": [scene.render.resolution_x, scene.render.resolution_y]}


def main():
    args = parse_args()
    job_path, job = load_job(args)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    meshes, mesh_info, bounds = import_hand(job, args.normals)
    albedo = set_materials(job, meshes, args)
    cam_info = add_camera(job, bounds)
    light_info = add_lights(job)
    world = set_world(job)
    settings = configure_cycles(job, args.threads, glossy=isinstance(albedo, dict), seed=args.seed,
                                adaptive=args.adaptive)

    t_import = time.perf_counter() - T_START
    # Blender prints its render status lines ("Fra:1 ... | Time:00:00.78 | ... | Sample 0/64")
    # to stdout from C; catch them in a file to read the sync time off the first "Sample" line.
    sys.stdout.flush()
    log = tempfile.TemporaryFile(mode="w+b")
    saved_fd = os.dup(1)
    os.dup2(log.fileno(), 1)
    try:
        t0 = time.perf_counter()
        bpy.ops.render.render(write_still=False)
        t1 = time.perf_counter()
    finally:
        sys.stdout.flush()
        os.dup2(saved_fd, 1)
        os.close(saved_fd)
    render_s = t1 - t0
    log.seek(0)
    lines = log.read().decode("utf-8", "replace").splitlines()
    sync_s = first_sample_line = None
    for line in lines:
        m = re.search(r"Time:(\d+):(\d+(?:\.\d+)?)", line)
        if m and re.search(r"\| Sample \d+/\d+", line):
            sync_s = int(m.group(1)) * 60 + float(m.group(2))
            first_sample_line = line
            break
    last_stats = lines[-1] if lines else ""
    trace_s = (render_s - sync_s) if sync_s is not None else None

    out = os.path.abspath(args.out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    bpy.data.images["Render Result"].save_render(out)
    if args.exr:
        im = bpy.context.scene.render.image_settings
        im.file_format = "OPEN_EXR"
        im.color_mode = "RGBA"
        im.color_depth = "32"
        im.exr_codec = "ZIP"
        exr = os.path.abspath(args.exr)
        os.makedirs(os.path.dirname(exr), exist_ok=True)
        bpy.data.images["Render Result"].save_render(exr)  # EXR: linear, no view transform
    result = {
        "renderer": "cycles", "blender": bpy.app.version_string, "job": os.path.abspath(job_path),
        "png": out, "render_s": render_s, "sync_s": sync_s, "trace_s": trace_s,
        "import_s": t_import, "script_s": time.perf_counter() - T_START,
        "settings": settings, "mesh": mesh_info, "camera": cam_info, "lights": light_info,
        "world_radiance": world, "albedo": albedo,
        "first_sample_status": first_sample_line, "last_status": last_stats,
    }
    print("cycles_scene.py: %dx%d at %d spp, %d threads: render %.3f s (sync %s s, trace %s s)" % (
        settings["res"][0], settings["res"][1], settings["spp"], settings["threads"], render_s,
        "%.3f" % sync_s if sync_s is not None else "?", "%.3f" % trace_s if trace_s is not None else "?"),
        file=sys.stderr)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    try:
        main()
    except SystemExit as e:
        if e.code not in (0, None):
            print(e, file=sys.stderr)
            sys.stderr.flush()
            os._exit(1)
        raise
    except Exception:
        import traceback
        traceback.print_exc()
        sys.stderr.flush()
        os._exit(1)  # blender -b would otherwise exit 0 after a Python error
