#!/usr/bin/env python3
"""Runs every case of manifest.json against snell; writes results.json and prints flagged cases."""
import json, os, re, shutil, subprocess, sys, time, hashlib

S = os.environ.get('SNELL', os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), 'target/release/snell'))
ROOT = os.environ.get('SNELL_INDEP', '/tmp/snell-indep')
OUT = ROOT + '/out'
PARTS = ROOT + '/parts'
CWD = ROOT + '/cwd'
TIMEOUT = int(os.environ.get('TIMEOUT', '30'))
SENT = b'SENTINEL-PRE-EXISTING-OUTPUT\n'
os.makedirs(CWD, exist_ok=True)


def setup_parts():
    os.makedirs(PARTS, exist_ok=True)
    V = ROOT + '/cases/toml/valid.toml'
    VX = ROOT + '/cases/xml/valid.xml'
    p = lambda n: PARTS + '/' + n
    if not os.path.exists(p('A1.exr')):
        for k in (0, 1):
            subprocess.run([S, 'render', V, '--spp', '2', '--shard', '%d/2' % k, '-o', p('A%d.exr' % k), '--quiet', '--threads', '1'], check=True)
        subprocess.run([S, 'render', VX, '--spp', '2', '--shard', '1/2', '-o', p('B1.exr'), '--quiet', '--threads', '1'], check=True)
        subprocess.run([S, 'render', V, '-o', p('T.png'), '--checkpoint', p('T0.exr'), '--quiet', '--threads', '1'], check=True)
    if not os.path.exists(p('C2.exr')):
        subprocess.run([S, 'render', V, '--crop', '0,0,8,5', '--shard', '0/1', '-o', p('C1.exr'), '--quiet', '--threads', '1'], check=True)
        subprocess.run([S, 'render', V, '--crop', '0,4,8,8', '--shard', '0/1', '-o', p('C2.exr'), '--quiet', '--threads', '1'], check=True)
    a1 = open(p('A1.exr'), 'rb').read()
    open(p('A1_trunc.exr'), 'wb').write(a1[:len(a1) * 2 // 3])
    fl = bytearray(a1); fl[-20] ^= 0x40
    open(p('A1_flip.exr'), 'wb').write(bytes(fl))
    # edit one hex digit of the job hash in the header
    m = re.search(rb'[0-9a-f]{16,}', a1[:4096])
    hd = bytearray(a1)
    if m:
        i = m.start() + 3
        hd[i] = ord('0') if hd[i] != ord('0') else ord('1')
    open(p('A1_hdr.exr'), 'wb').write(bytes(hd))
    shutil.copy(p('A1.exr'), p('A1_copy.exr'))
    return {'{PART_A0}': p('A0.exr'), '{PART_A1}': p('A1.exr'), '{PART_B1}': p('B1.exr'), '{PART_T0}': p('T0.exr'),
            '{PART_A1_TRUNC}': p('A1_trunc.exr'), '{PART_A1_FLIP}': p('A1_flip.exr'), '{PART_A1_HDR}': p('A1_hdr.exr'),
            '{PART_A1_COPY}': p('A1_copy.exr'), '{PART_C1}': p('C1.exr'), '{PART_C2}': p('C2.exr'), 'hdr_edited': bool(m)}


def snapshot(d):
    r = {}
    for root, dirs, files in os.walk(d):
        for f in files:
            fp = os.path.join(root, f)
            try:
                r[os.path.relpath(fp, d)] = hashlib.md5(open(fp, 'rb').read()).hexdigest() if os.path.isfile(fp) else 'special'
            except Exception:
                r[os.path.relpath(fp, d)] = 'unreadable'
    return r


def run_once(argv):
    t = time.time()
    cmd = ['bash', '-c', 'ulimit -v 8000000; exec "$@"', 'x', '/usr/bin/time', '-f', 'MAXRSS_KB=%M', 'timeout', '-s', 'KILL', str(TIMEOUT), S] + argv
    pr = subprocess.run(cmd, cwd=CWD, capture_output=True)
    err = pr.stderr.decode('utf-8', 'replace')
    m = re.findall(r'MAXRSS_KB=(\d+)', err)
    rss = int(m[-1]) if m else 0
    err = re.sub(r'(Command (exited with non-zero status|terminated by signal) \d+\n)?MAXRSS_KB=\d+\n?', '', err)
    rc = pr.returncode
    sig = re.search(r'Command terminated by signal (\d+)', pr.stderr.decode('utf-8', 'replace'))
    if sig:
        rc = 128 + int(sig.group(1))
    return rc, pr.stdout.decode('utf-8', 'replace'), err, rss, time.time() - t


DEBUG_PAT = re.compile(r'Os \{|kind: |Custom \{|Error \{|Some\(|None\b|\bErr\(|ParseIntError|ParseFloatError|Utf8Error|\{ code:|UnexpectedEof|InvalidData')


def out_paths(argv, outdir):
    res = []
    for i, a in enumerate(argv):
        if a in ('-o', '--output', '--checkpoint', '--variance') and i + 1 < len(argv):
            res.append(argv[i + 1])
    return [r for r in res if r.startswith(outdir + '/') and not r.endswith('/')]


def main():
    cases = json.load(open(os.environ.get('MANIFEST', ROOT + '/manifest.json')))
    only = sys.argv[1:]
    subs = setup_parts()
    results = []
    prev = {}
    if os.path.exists(ROOT + '/results.json') and only:
        prev = {r['id']: r for r in json.load(open(ROOT + '/results.json'))}
    for c in cases:
        if only and not any(c['id'].startswith(o) for o in only):
            if c['id'] in prev:
                results.append(prev[c['id']])
            continue
        outdir = OUT + '/' + c['id']
        shutil.rmtree(outdir, ignore_errors=True)
        os.makedirs(outdir)
        ro = outdir + '_ro'
        shutil.rmtree(ro, ignore_errors=True)
        os.makedirs(ro); os.chmod(ro, 0o555)

        def subst(a):
            a = a.replace('{OUTDIR}', outdir).replace('{RODIR}', ro)
            for k, v in subs.items():
                if isinstance(v, str):
                    a = a.replace(k, v)
            return a
        argv = [subst(a) for a in c['cmd']]
        if any('copy.toml' in a for a in argv):
            shutil.copy(ROOT + '/cases/toml/valid.toml', outdir + '/copy.toml')
        before = snapshot(outdir)
        rc, so, se, rss, dt = run_once(argv)
        after = snapshot(outdir)
        new = sorted(set(after) - set(before))
        changed = sorted(k for k in before if k in after and before[k] != after[k])
        flags = []
        r = dict(id=c['id'], cmd=['snell'] + argv, rc=rc, stdout=so[:3000], stderr=se[:3000], rss_mb=rss // 1024,
                 secs=round(dt, 2), new_files=new, changed=changed, expect=c['expect'], note=c['note'])
        text = so + se
        if rc == 128 + 9 and dt >= TIMEOUT - 1:
            flags.append('HANG')
        elif 'panicked' in text or rc == 101:
            flags.append('PANIC')
        elif rc > 128 or rc < 0:
            flags.append('SIGNAL')
        if rss > 2 * 1024 * 1024:
            flags.append('MEMORY')
        if c['expect'] == 'err' and rc == 0:
            flags.append('ACCEPTED_INVALID')
        if c['expect'] == 'ok' and rc != 0:
            flags.append('REJECTED_VALID')
        if rc not in (0,) and 'HANG' not in flags:
            if new or changed:
                flags.append('LEFTOVER(run1)')
            # second run, with a pre-existing output file
            ops = out_paths(argv, outdir)
            if ops:
                shutil.rmtree(outdir); os.makedirs(outdir)
                if any('copy.toml' in a for a in argv):
                    shutil.copy(ROOT + '/cases/toml/valid.toml', outdir + '/copy.toml')
                for op in ops:
                    if not os.path.exists(op):
                        os.makedirs(os.path.dirname(op), exist_ok=True) if os.path.dirname(op).startswith(outdir) and os.path.isdir(os.path.dirname(os.path.dirname(op))) and False else None
                        try:
                            open(op, 'wb').write(SENT)
                        except OSError:
                            pass
                b2 = snapshot(outdir)
                rc2, so2, se2, rss2, dt2 = run_once(argv)
                a2 = snapshot(outdir)
                n2 = sorted(set(a2) - set(b2)); c2 = sorted(k for k in b2 if k in a2 and b2[k] != a2[k])
                r.update(rc2=rc2, new2=n2, changed2=c2)
                if rc2 != 0 and (n2 or c2):
                    flags.append('LEFTOVER(run2)')
            if c['errfile'] and c['expect'] != 'ok':
                if c['errfile'] not in se:
                    flags.append('NOFILE?')
                elif c['text'] and not re.search(re.escape(c['errfile']) + r':\d+:\d+', se):
                    flags.append('NOLINECOL?')
            if DEBUG_PAT.search(se):
                flags.append('DEBUG?')
            if not se.strip():
                flags.append('NOMSG')
        r['flags'] = flags
        results.append(r)
        first = (se.strip().splitlines() or so.strip().splitlines() or [''])[0][:150]
        print('%-40s rc=%-4s %5.1fs %5dMB %-30s %s' % (c['id'], rc, dt, rss // 1024, ','.join(flags), first), flush=True)
    json.dump(results, open(os.environ.get('RESULTS', ROOT + '/results.json'), 'w'), indent=1)


main()
