#!/usr/bin/env python3
# How far each candidate's signature lies from the plane a re-fit of (mu, mu_r) can reach, in units of
# the comparison's sigma (docs/gap.md, "What the features can tell apart"). Reads the curves.csv of a gap
# signature's cases (probes on three seeds). Needs python3-numpy (apt-get install python3-numpy).
#   bench/gap_blind/separability.py CACHE/KEY
import csv, glob, math, os, re, sys
import numpy as np
root = sys.argv[1]
S = [40000, 80000, 160000]
def curve(path):
    rows = list(csv.DictReader(open(path)))
    rows = [r for r in rows if r['stage'] == 'shear']
    u = np.array([float(r['shear_displacement_mm']) for r in rows]); t = np.array([float(r['shear_stress_kPa']) for r in rows])
    v = np.array([float(r['vertical_displacement_mm']) for r in rows]); s = np.array([float(r['normal_stress_kPa']) for r in rows])
    return u, t / s.mean(), v
def local(u, y, x, h=0.1):
    m = np.abs(u - x) <= h
    return np.polyval(np.polyfit(u[m], y[m], 1), x)
def feats(path):
    u, r, v = curve(path)
    grid = np.linspace(0, 5, 201)
    rs = np.array([local(u, r, x) for x in grid]); vs = np.array([local(u, v, x) for x in grid])
    f = {}
    f['peak'] = rs.max(); f['resid'] = rs[grid >= 4].mean(); f['final_v'] = vs[-1]
    slope = np.gradient(vs, grid); f['max_rate'] = max(np.polyfit(grid[i:i+21], vs[i:i+21], 1)[0] for i in range(0, 181))
    f['r05'] = rs[np.argmin(abs(grid - 0.5))]; f['r1'] = rs[np.argmin(abs(grid - 1.0))]
    f['v1'] = vs[np.argmin(abs(grid - 1.0))]; f['late_rate'] = np.polyfit(grid[grid >= 4], vs[grid >= 4], 1)[0]
    f['v25'] = vs[np.argmin(abs(grid - 2.5))]
    return f
names = {}
for d in sorted(glob.glob(root + '/cases/*/*/curves.csv')):
    c = d.split('/')[-2]
    m = re.match(r'(.*)_?normal_stress=(\d+)_seed=(\d+)', c)
    names.setdefault(m.group(1).rstrip('_') or 'baseline', {})[(int(m.group(2)), int(m.group(3)))] = feats(d)
base = names.pop('baseline')
keys = list(next(iter(base.values())).keys())
# replicate scatter per feature (pooled over stresses)
sc = {}
for k in keys:
    ss = []; dof = 0
    for s in S:
        vals = [base[(s, j)][k] for j in (1, 2, 3)]
        ss.append(np.var(vals, ddof=1) * 2); dof += 2
    sc[k] = math.sqrt(sum(ss) / dof)
print('scatter', {k: round(v, 3) for k, v in sc.items()})
def change(name):
    out = {}
    runs = names[name]
    for s in S:
        ds = [{k: runs[(s, j)][k] - base[(s, j)][k] for k in keys} for j in (1, 2, 3) if (s, j) in runs]
        out[s] = ({k: np.mean([d[k] for d in ds]) for k in keys}, len(ds))
    return out
for n in sorted(names):
    ch = change(n)
    print('%-40s' % n, ' '.join('%s:%s' % (s // 1000, ' '.join('%s%+.2f' % (k[:5], ch[s][0][k] / sc[k]) for k in ['peak', 'resid', 'max_rate', 'final_v'])) + '(n%d)' % ch[s][1] for s in S))

# Distinguishability: each probe's mean change (features / comparison sigma for one lab test
# against a 3-seed mean) against the best the re-fit plane (mu, mu_r slopes) can do.
fset = ['peak', 'resid', 'max_rate', 'final_v']
ext = fset + ['r05', 'r1', 'v1', 'late_rate', 'v25']
def vec(name, ks):
    ch = change(name)
    return np.array([ch[s][0][k] / (sc[k] * math.sqrt(1 + 1 / 3)) for s in S for k in ks])
def slope(a, b, da):
    return lambda ks: (vec(b, ks) - vec(a, ks)) / da
recal = [slope('recalibration-friction-1', 'recalibration-friction-2', 0.25), slope('recalibration-rolling_friction-1', 'recalibration-rolling_friction-2', 0.4)]
for ks, label in [(fset, 'four features'), (fset + ['r1', 'late_rate'], 'with r1 and late_rate'), (ext, 'with the extra ones')]:
    A = np.column_stack([r(ks) for r in recal])
    print('--', label)
    for n in sorted(names):
        if n.startswith('recalibration'):
            continue
        x = vec(n, ks)
        beta, *_ = np.linalg.lstsq(A, x, rcond=None)
        res = x - A @ beta
        print('  %-38s |x|^2 %6.1f  residual after re-fit %6.1f  (dmu %+.2f dmur %+.2f)' % (n, x @ x, res @ res, beta[0], beta[1]))
