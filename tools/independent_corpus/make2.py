#!/usr/bin/env python3
"""Second round of hostile inputs (written after the first round's results)."""
import json, os, struct, zlib, sys
sys.argv = ['x']
exec(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'make.py')).read().split('# ---------------------------------------------------------------- TOML')[0].replace("shutil.rmtree(C, ignore_errors=True)\nos.makedirs(C)", "os.makedirs(C, exist_ok=True)"))
exec(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'make.py')).read().split('# ---------------------------------------------------------------- TOML')[1].split("toml('valid'")[0])
exec(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'make.py')).read().split('# ---------------------------------------------------------------- Mitsuba XML')[1].split("xml('valid'")[0])
cases.clear()
D = C + '/r2'
os.makedirs(D, exist_ok=True)
def lnk(name, target):
    p = D + '/' + name
    if os.path.lexists(p): os.remove(p)
    os.symlink(target, p); return p
def fifo(name):
    p = D + '/' + name
    if os.path.lexists(p): os.remove(p)
    os.mkfifo(p); return p
lnk('zero.obj', '/dev/zero'); lnk('zero.ply', '/dev/zero'); lnk('urandom.obj', '/dev/urandom'); lnk('zero.serialized', '/dev/zero')
lnk('zero.png', '/dev/zero'); lnk('zero.exr', '/dev/zero'); lnk('zero.hdr', '/dev/zero')
fifo('fifo.ply'); fifo('fifo.png'); fifo('fifo_inc.xml'); fifo('fifo_scene.toml'); fifo('fifo_scene.xml')
lnk('zero_scene.toml', '/dev/zero'); lnk('zero_scene.xml', '/dev/zero'); lnk('zero_inc.xml', '/dev/zero')
def t2(cid, body, expect='err', note='', cam=CAM, extra=(), out='out.png'):
    p = w('r2/%s.toml' % cid, cam + body)
    case('r2/' + cid, ['render', p, '-o', '{OUTDIR}/' + out, '--quiet', '--threads', '1'] + list(extra), expect, os.path.basename(p), True, note)
def x2(cid, body, expect='err', note='', head=XHEAD, extra=(), out='out.png', raw=None):
    p = w('r2/%s.xml' % cid, raw if raw is not None else head + body + XTAIL)
    case('r2/' + cid, ['render', p, '-o', '{OUTDIR}/' + out, '--quiet', '--threads', '1'] + list(extra), expect, os.path.basename(p), True, note)
for f in ['zero.obj', 'zero.ply', 'urandom.obj', 'fifo.ply']:
    t2('mesh_' + f.replace('.', '_'), LIGHT + '[[shapes]]\ntype = "mesh"\nfile = "%s"\n' % f, note='README: regular files only')
x2('ser_zero', '    <shape type="serialized"><string name="filename" value="zero.serialized"/></shape>\n')
for f in ['zero.png', 'zero.exr', 'zero.hdr', 'fifo.png']:
    t2('tex_' + f.replace('.', '_'), '[materials.m]\ntype = "diffuse"\nreflectance = { texture = "bitmap", filename = "%s" }\n' % f + SPHERE + 'material = "m"\n')
x2('include_fifo', '    <include filename="fifo_inc.xml"/>\n' + XSPH)
x2('include_zero_symlink', '    <include filename="zero_inc.xml"/>\n' + XSPH)
for f in ['fifo_scene.toml', 'fifo_scene.xml', 'zero_scene.toml', 'zero_scene.xml']:
    case('r2/scene_' + f.replace('.', '_'), ['render', D + '/' + f, '-o', '{OUTDIR}/out.png', '--quiet'], 'err', f, False, 'scene file not regular')
t2('aov_dup_exr', SPHERE, cam=CAM + '[integrator]\ntype = "aov"\naovs = "a:depth, a:uv"\n', out='out.exr')
t2('aov_unknown_type_exr', SPHERE, cam=CAM + '[integrator]\ntype = "aov"\naovs = "a:curvature"\n', out='out.exr')
t2('aov_empty_exr', SPHERE, 'any', cam=CAM + '[integrator]\ntype = "aov"\naovs = ""\n', out='out.exr')
t2('group_plane_ok_point', '[[groups]]\nid = "g"\n[[groups.shapes]]\ntype = "plane"\npoint = [0,0,0]\nnormal = [0,1,0]\n[[shapes]]\ntype = "instance"\ngroup = "g"\n')
t2('mask_opacity_neg', '[materials.d]\ntype = "diffuse"\n[materials.m]\ntype = "mask"\nopacity = -1.0\nbsdf = "d"\n' + SPHERE + 'material = "m"\n')
t2('blend_weight_2', '[materials.d]\ntype = "diffuse"\n[materials.m]\ntype = "blendbsdf"\nweight = 2.0\nbsdfs = ["d", "d"]\n' + SPHERE + 'material = "m"\n')
t2('blend_weight_nan', '[materials.d]\ntype = "diffuse"\n[materials.m]\ntype = "blendbsdf"\nweight = nan\nbsdfs = ["d", "d"]\n' + SPHERE + 'material = "m"\n')
t2('checker_color_nan', '[materials.m]\ntype = "diffuse"\nreflectance = { texture = "checkerboard", color0 = [nan, 0, 0] }\n' + SPHERE + 'material = "m"\n')
t2('checker_to_uv_inf', '[materials.m]\ntype = "diffuse"\nreflectance = { texture = "checkerboard", to_uv = [inf, 1] }\n' + SPHERE + 'material = "m"\n')
t2('checker_to_uv_0', '[materials.m]\ntype = "diffuse"\nreflectance = { texture = "checkerboard", to_uv = [0, 0] }\n' + SPHERE + 'material = "m"\n', 'any')
t2('bitmap_to_uv_nan', '[materials.m]\ntype = "diffuse"\nreflectance = { texture = "bitmap", filename = "%s/tiles.png", to_uv = [nan, 1] }\n' % A + SPHERE + 'material = "m"\n')
t2('spot_texture_to_uv_nan', SPHERE + '[[lights]]\ntype = "spot"\ntexture = { texture = "checkerboard", to_uv = [nan, nan] }\n')
x2('bumpmap_scale_nan', '    <shape type="sphere"><bsdf type="bumpmap"><texture type="checkerboard" name="arbitrary"/><float name="scale" value="nan"/><bsdf type="diffuse"/></bsdf></shape>\n')
x2('xml_to_uv_nan', '    <shape type="sphere"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><transform name="to_uv"><scale x="nan" y="1"/></transform></texture></bsdf></shape>\n')
x2('xml_to_uv_singular', '    <shape type="sphere"><bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><transform name="to_uv"><scale x="0" y="0"/></transform></texture></bsdf></shape>\n', 'any')
x2('ref_tex_self', '    <texture type="checkerboard" id="t"><ref name="color0" id="t"/></texture>\n    <shape type="sphere"><bsdf type="diffuse"><ref name="reflectance" id="t"/></bsdf></shape>\n')
x2('ref_group_self', '    <shape type="shapegroup" id="g"><shape type="instance"><ref id="g"/></shape></shape>\n    <shape type="instance"><ref id="g"/></shape>\n')
x2('ref_cycle_unused', '    <bsdf type="twosided" id="a"><ref id="b"/></bsdf>\n    <bsdf type="twosided" id="b"><ref id="a"/></bsdf>\n' + XSPH, note='cycle not referenced by a shape')
for n in (200, 1000, 5000, 20000):
    x2('deep_shapes_%d' % n, '    ' + '<shape type="sphere">' * n + '</shape>' * n + '\n')
x2('deep_elements_in_float_10k', '    <shape type="sphere"><float name="radius" value="1">' + '<x>' * 10000 + '</x>' * 10000 + '</float></shape>\n')
# include chain depth
for i in range(300):
    w('r2/chain/c%d.xml' % i, '<scene version="3.0.0"><include filename="c%d.xml"/></scene>\n' % (i + 1) if i < 299 else '<scene version="3.0.0"/>\n')
x2('include_chain_300', '    <include filename="chain/c0.xml"/>\n' + XSPH, 'any', 'deep include chain')
w('r2/small_inc.xml', '<scene version="3.0.0"/>\n')
x2('includes_5000', '    <include filename="small_inc.xml"/>\n' * 5000 + XSPH, 'err', 'README limit 4096 included files')
x2('defaults_100k', ''.join('    <default name="p%d" value="1"/>\n' % i for i in range(100000)) + XSPH, 'ok')
x2('param_expand_long', '    <default name="a" value="%s"/>\n    <shape type="sphere"><string name="bogus" value="$a$a$a$a$a$a$a$a$a$a"/></shape>\n' % ('x' * 1000000))
x2('gauss_stddev_100', XSPH, 'any', 'large filter: memory', head=XHEAD.replace('<rfilter type="box"/>', '<rfilter type="gaussian"><float name="stddev" value="100"/></rfilter>'))
x2('gauss_stddev_5000', XSPH, 'any', 'large filter: memory', head=XHEAD.replace('<rfilter type="box"/>', '<rfilter type="gaussian"><float name="stddev" value="5000"/></rfilter>'))
x2('gauss_stddev_inf', XSPH, 'err', head=XHEAD.replace('<rfilter type="box"/>', '<rfilter type="gaussian"><float name="stddev" value="inf"/></rfilter>'))
x2('tent_radius_1e9', XSPH, 'any', head=XHEAD.replace('<rfilter type="box"/>', '<rfilter type="tent"><float name="radius" value="1e9"/></rfilter>'))
x2('mitchell_radius_huge', XSPH, 'any', head=XHEAD.replace('<rfilter type="box"/>', '<rfilter type="mitchell"><float name="radius" value="1e7"/></rfilter>'))
x2('near_clip_huge', XSPH, 'any', head=XHEAD.replace('<float name="fov" value="45"/>', '<float name="fov" value="45"/><float name="near_clip" value="1e30"/>'))
x2('far_lt_near', XSPH, 'err', head=XHEAD.replace('<float name="fov" value="45"/>', '<float name="fov" value="45"/><float name="near_clip" value="10"/><float name="far_clip" value="1"/>'))
x2('int_ws', XSPH, 'any', head=XHEAD.replace('name="width" value="8"', 'name="width" value=" 8 "'))
x2('int_plus', XSPH, 'any', head=XHEAD.replace('name="width" value="8"', 'name="width" value="+8"'))
x2('blackbody', '    <emitter type="constant"><blackbody name="radiance" temperature="5000"/></emitter>\n' + XSPH)
x2('ptracer_mirrors_unbounded', '    <shape type="rectangle"><transform name="to_world"><translate z="-1"/></transform><bsdf type="conductor"/></shape>\n    <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="180"/><translate z="6"/></transform><bsdf type="conductor"/></shape>\n', 'ok', 'must terminate', head=XHEAD.replace('<integrator type="path"><integer name="max_depth" value="3"/></integrator>', '<integrator type="ptracer"><integer name="max_depth" value="-1"/></integrator>'))
x2('path_mirrors_unbounded_rr_huge', '    <shape type="rectangle"><transform name="to_world"><translate z="-1"/></transform><bsdf type="conductor"/></shape>\n    <shape type="rectangle"><transform name="to_world"><rotate y="1" angle="180"/><translate z="6"/></transform><bsdf type="conductor"/></shape>\n    <shape type="sphere"><point name="center" value="0,0,2"/><float name="radius" value="0.3"/><emitter type="area"/></shape>\n', 'any', 'perfect mirrors, rr off: must terminate', head=XHEAD.replace('<integrator type="path"><integer name="max_depth" value="3"/></integrator>', '<integrator type="path"><integer name="max_depth" value="-1"/><integer name="rr_depth" value="2000000000"/></integrator>'))
# texture bombs within the 32768 limit
def png_chunk(t, d):
    return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
def png_gray(wd, ht):
    ihdr = struct.pack('>IIBBBBB', wd, ht, 8, 0, 0, 0, 0)
    return b'\x89PNG\r\n\x1a\n' + png_chunk(b'IHDR', ihdr) + png_chunk(b'IDAT', zeros_z((wd + 1) * ht)) + png_chunk(b'IEND', b'')
p = w('r2/gray_32768.png', png_gray(32768, 32768))
t2('tex_png_32768sq', '[materials.m]\ntype = "diffuse"\nreflectance = { texture = "bitmap", filename = "gray_32768.png" }\n' + SPHERE + 'material = "m"\n', 'any', '1.1 GB PNG of zeros (%d bytes): memory' % os.path.getsize(p))
HD = b'#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 32768 +X 32768\n'
w('r2/big.hdr', HD + bytes([1, 1, 1, 128]) * 100)
t2('tex_hdr_32768sq_trunc', '[materials.m]\ntype = "diffuse"\nreflectance = { texture = "bitmap", filename = "big.hdr" }\n' + SPHERE + 'material = "m"\n', 'err', 'declared 32768^2, 400 bytes of data: must not allocate 12 GB first')
# CLI round 2
V = C + '/toml/valid.toml'; VX = C + '/xml/valid.xml'
lnk('full.png', '/dev/full'); lnk('full.exr', '/dev/full')
def c2(cid, args, expect='err', note=''):
    case('r2/cli_' + cid, args, expect, None, False, note)
c2('out_devfull_symlink', ['render', V, '-o', D + '/full.png', '--quiet'], 'any', 'symlink to /dev/full: replaced or error')
c2('merge_crop_overlap', ['merge', '{PART_C1}', '{PART_C2}', '-o', '{OUTDIR}/m.png'])
c2('merge_crop_gap', ['merge', '{PART_C1}', '-o', '{OUTDIR}/m.png'])
c2('resume_truncated', ['render', V, '-o', '{OUTDIR}/out.png', '--resume', '{PART_A1_TRUNC}'])
c2('resume_wrong_size', ['render', V, '-o', '{OUTDIR}/out.png', '--width', '16', '--resume', '{PART_T0}'])
c2('resume_stratified_grow', ['render', V, '-o', '{OUTDIR}/out.png', '--spp', '4', '--resume', '{PART_T0}'], 'err', 'README: stratified refuses to grow')
c2('resume_shard_part', ['render', V, '-o', '{OUTDIR}/out.png', '--spp', '2', '--resume', '{PART_A1}'], 'any')
c2('crop_huge', ['render', V, '-o', '{OUTDIR}/out.exr', '--crop', '0,0,4294967295,4294967295'])
c2('crop_overflow', ['render', V, '-o', '{OUTDIR}/out.exr', '--crop', '0,0,99999999999999999999,4'])
c2('crop_with_width', ['render', V, '-o', '{OUTDIR}/out.exr', '--width', '4', '--crop', '0,0,8,8'])
c2('shard_huge_n', ['render', V, '-o', '{OUTDIR}/out.exr', '--shard', '0/18446744073709551615'], 'any')
c2('shard_overflow', ['render', V, '-o', '{OUTDIR}/out.exr', '--shard', '0/99999999999999999999999'])
c2('spp_u32max_timelimit', ['render', V, '-o', '{OUTDIR}/out.png', '--spp', '4294967295', '--time-limit', '2', '--width', '1', '--height', '1', '--sampler', 'independent'], 'ok', 'time limit must stop it')
c2('spp_u32max_stratified', ['render', V, '-o', '{OUTDIR}/out.png', '--spp', '4294967295', '--time-limit', '2', '--width', '1', '--height', '1'], 'ok', 'time limit must stop it; stratified may allocate by spp')
c2('pass_samples_huge', ['render', V, '-o', '{OUTDIR}/out.png', '--pass-samples', '4294967295', '--spp', '4'], 'any')
c2('threads_1024', ['render', V, '-o', '{OUTDIR}/out.png', '--threads', '1024', '--quiet'], 'ok')
c2('maxdepth_whitted_cli', ['render', V, '-o', '{OUTDIR}/out.png', '--max-depth', '100000'])
c2('integrator_ptracer_aov', ['render', V, '-o', '{OUTDIR}/out.exr', '--integrator', 'ptracer', '--aov', 'depth'], 'any')
c2('D_bad_syntax_name', ['render', VX, '-o', '{OUTDIR}/out.png', '-D', 'a b=1'], 'any')
c2('compare_same_nonfinite', ['compare', '{PART_A0}', '{PART_A1}'], 'any')
c2('merge_png_as_part', ['merge', C + '/tex/png_valid.png', '-o', '{OUTDIR}/m.png'])
c2('merge_many_dup', ['merge'] + ['{PART_A0}'] * 500 + ['-o', '{OUTDIR}/m.png'])
c2('compare_max_relmse_nan', ['compare', A + '/python.exr', A + '/python.exr', '--max-relmse', 'nan'])
json.dump(cases, open(ROOT + '/manifest2.json', 'w'), indent=1)
print(len(cases))
