#!/usr/bin/env python3
"""Figures of docs/reproduction.md's issue-17 section (series 18 and q19), from the runs' release.txt and
the fit.csv / fit_points.csv that `dmp analyze fit --out /tmp/ana/fit_s<scale>_X<X>` wrote.
Usage: python make_figures.py OUTDIR"""
# (runs under /work/runs; the fit folders from the dmp analyze fit commands in docs/reproduction.md, under /tmp/ana)
import sys, os, csv, numpy as np
import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt
R='/work/runs'
SCALES=['4','3','2.5']; DS=['1e-4','2e-4','4e-4']; XS=['0.35','0.85']
def batchdirs(s,D):
    return [d for d in (f'{R}/series18/s{s}_D{D}', f'{R}/series18/s{s}_D{D}_X0.35', f'{R}/series18/s{s}_D{D}_X0.85') if os.path.isdir(d)]
def rundir(s,D,X):
    for b in batchdirs(s,D):
        d=f'{b}/s{s}_rpm50_X{X}_D{D}'
        if os.path.isdir(d): return d
    return f'{R}/series18/s{s}_D{D}/s{s}_rpm50_X{X}_D{D}'
def load(path):
    rows=[]
    for l in open(path):
        if l.startswith('#') or not l.strip(): continue
        p=l.split()
        rows.append([float(v) for v in p[:4]])
    return np.array(rows)
def t_at(a,f):
    t,r=a[:,1],a[:,2]
    i=np.argmax(r>=f)
    if r[i]<f: return np.nan
    if i==0: return t[0]
    return t[i-1]+(f-r[i-1])*(t[i]-t[i-1])/(r[i]-r[i-1])
def r_at(a,t):
    if t>a[-1,1]: return np.nan
    return np.interp(t,a[:,1],a[:,2])
out = sys.argv[1]; A = '/tmp/ana'
col = {'4': 'tab:blue', '3': 'tab:orange', '2.5': 'tab:green'}
paper = {'0.35': 2.9e-3, '0.85': 1.9e-3}
def rd(p): return list(csv.DictReader(open(p)))
# 1. phi* against D, log-log, fits per scale
fig, axs = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
Dg = np.logspace(np.log10(8e-5), np.log10(5e-4), 20)
for ax, X in zip(axs, XS):
    for s in SCALES:
        d = f'{A}/fit_s{s}_X{X}'
        pts = [r for DD in DS for bd in batchdirs(s, DD) if os.path.exists(f'{bd}/summary.csv')
               for r in rd(f'{bd}/summary.csv') if r['X'] == X and r['status'] == 'done']
        if not pts: continue
        D = np.array([float(p['D']) for p in pts]); ph = np.array([float(p['phi_kg_s']) for p in pts])
        ax.plot(D, ph, 'o', color=col[s], ms=7)
        f = rd(d + '/fit.csv') if os.path.exists(d + '/fit.csv') else []
        if f and len(pts) >= 2:
            a, e, se = float(f[0]['alpha']), float(f[0]['eps']), float(f[0]['alpha_se'])
            ax.plot(Dg, e * Dg ** a, '-', color=col[s], label=f'scale {s}: α = {a:.2f}' + (f' ± {se:.2f}' if np.isfinite(se) else f' ({len(pts)} D, no se)') + f', ε = {e:.2g}')
        else:
            ax.plot([], [], 'o', color=col[s], label=f'scale {s}: {len(pts)} D (no fit)')
    ax.plot(Dg, paper[X] * Dg ** 0.61, 'k--', label=f'paper: ε = {paper[X]:g}, α = 0.61')
    ax.set_xscale('log'); ax.set_yscale('log'); ax.set_xlabel('D (m²/s)'); ax.set_title(f'X = {X}')
    ax.grid(True, which='both', alpha=.3); ax.legend(fontsize=8)
axs[0].set_ylabel('φ* (kg/s)')
fig.suptitle('φ* = ε D^α, series 18 (mini-USP II, 50 rpm, sink 1, chunk ∝ 1/D)', fontsize=11)
fig.tight_layout(); fig.savefig(f'{out}/phi_vs_D.png', dpi=90); plt.close(fig)
# 2. release curves per scale
fig, axs = plt.subplots(2, 3, figsize=(12, 6.5), sharey=True)
for i, X in enumerate(XS):
    for j, D in enumerate(DS):
        ax = axs[i, j]
        for s in SCALES:
            d = rundir(s, D, X); f = d + '/release.txt'
            if not os.path.exists(f): continue
            a = load(f)
            if len(a) < 2: continue
            done = os.path.exists(d + '/summary.txt')
            ax.plot(a[:, 1], 100 * a[:, 2], color=col[s], ls='-' if done else ':',
                    label=f'scale {s}' + ('' if done else ' (running)'))
        ax.set_title(f'X = {X}, D = {D} m²/s', fontsize=10); ax.grid(alpha=.3)
        ax.legend(fontsize=8, loc='lower right')
        if i == 1: ax.set_xlabel('t after activation (s)')
        if j == 0: ax.set_ylabel('released (%)')
fig.suptitle('Release per scale, series 18 (to 90 % released)', fontsize=11)
fig.tight_layout(); fig.savefig(f'{out}/release_per_scale.png', dpi=80); plt.close(fig)
print('wrote', out)
# 3. the fits extended to the experimental Pe (Pe = N d^2 / D, N = 50/60 1/s, d = 0.03 m), band: alpha +- 1 se
fig, ax = plt.subplots(figsize=(7.5, 4.6))
Nd2 = 50 / 60 * 0.03 ** 2
Peg = np.logspace(0, 6.2, 60); Dg = Nd2 / Peg
ls = {'0.35': '-', '0.85': '--'}
for s in SCALES:
    for X in XS:
        if not os.path.exists(f'{A}/fit_s{s}_X{X}/fit.csv'): continue
        f = rd(f'{A}/fit_s{s}_X{X}/fit.csv')[0]
        a, e, se = float(f['alpha']), float(f['eps']), float(f['alpha_se'])
        pts = rd(f'{A}/fit_s{s}_X{X}/fit_points.csv')
        D = np.array([float(p['D']) for p in pts]); lD0 = np.mean(np.log(D)); ph0 = e * np.exp(a * lD0)
        y = lambda aa: ph0 * np.exp(aa * (np.log(Dg) - lD0))   # pivot at the data's centre
        ax.plot(Peg, y(a), ls[X], color=col[s], label=f'scale {s}, X = {X}: α = {a:.2f}' + (f' ± {se:.2f}' if np.isfinite(se) else f' ({len(pts)} D, no se)'))
        if np.isfinite(se): ax.fill_between(Peg, y(a - se), y(a + se), color=col[s], alpha=0.08)
        ax.plot(Nd2 / D, [float(p['phi']) for p in pts], 'o' if X == '0.35' else 's', color=col[s], ms=5)
ax.plot([9.15e5], [8.29e-9], 'k*', ms=14, label='experiment (Pe 9.15e5, 8.29e-9 kg/s)')
for X in XS: ax.plot(Peg, paper[X] * Dg ** 0.61, ':', color='k', lw=1)
ax.text(2e3, paper['0.35'] * (Nd2 / 2e3) ** 0.61 * 1.6, 'paper ε D^0.61 (X 0.35, 0.85)', fontsize=8)
ax.set_xscale('log'); ax.set_yscale('log'); ax.set_ylim(1e-11, 1e-2)
ax.set_xlabel('Pe = N d²/D'); ax.set_ylabel('φ* (kg/s)'); ax.grid(True, which='major', alpha=.3); ax.legend(fontsize=7, loc='lower left')
ax.set_title('Fits extended to the experiment (bands: α ± 1 se, pivoted at the data)', fontsize=10)
fig.tight_layout(); fig.savefig(f'{out}/phi_vs_Pe_extrapolated.png', dpi=85); plt.close(fig)
# 4. colon and vessel on one tau axis (t0 = the vessel run's end, 0.612 s, as dmp analyze ratio takes it)
V = f'{R}/series18/s3_D4e-4/s3_rpm50_X0.35_D4e-4/release.txt'
u = load(V); t0 = u[-1, 1]
fig, ax = plt.subplots(figsize=(8, 4.4))
ax.plot(u[1:, 1] / t0, 100 * u[1:, 2], color='k', lw=2, label='mini-USP II 50 rpm (scale 3, X 0.35, D 4e-4)')
cc = {'PEG_A1e-4': ('tab:orange', 'PEG, A = 1e-4 N'), 'PEG_A2e-4': ('tab:red', 'PEG, A = 2e-4 N'), 'PEG_A5e-5': ('tab:purple', 'PEG, A = 5e-5 N'),
      'Maltose_A6e-5': ('tab:green', 'Maltose, A = 6e-5 N'), 'Maltose_A1.2e-4': ('tab:olive', 'Maltose, A = 1.2e-4 N')}
t50u = t_at(u, 0.5)
for n, (c, lab) in cc.items():
    f = f'{R}/q19/{n}/release.txt'
    if not os.path.exists(f): continue
    a = load(f)
    if len(a) < 3: continue
    t50 = t_at(a, 0.5); done = os.path.exists(f'{R}/q19/{n}/done.txt')
    wf = f'{R}/q19/{n}/wall.txt'; failed = os.path.exists(wf) and 'non-zero' in open(wf).read()
    lab += (f': t50 = {t50:.1f} s = {t50 / t50u:.0f}× the vessel' if np.isfinite(t50) else ': < 50 %') + \
        ('' if done else (f' (failed: lost atoms at {a[-1, 1]:.1f} s)' if failed else ' (running)'))
    ax.plot(a[1:, 1] / t0, 100 * a[1:, 2], color=c, label=lab)
ax.axhline(50, color='grey', lw=.8, ls=':')
ax.set_xscale('log'); ax.set_xlabel(f'τ = t / t0, t0 = {t0:.3f} s (the vessel run to 90 %)'); ax.set_ylabel('released (%)')
ax.grid(True, which='both', alpha=.3); ax.legend(fontsize=8, loc='upper left')
ax.set_title('Colon (scale 3, D 4e-4, X 0.35, chunk 0.1 s) against the mini-USP II', fontsize=10)
fig.tight_layout(); fig.savefig(f'{out}/colon_vs_usp_tau_curves.png', dpi=85); plt.close(fig)
# 5. shear on the tablet against rpm (scale 4, D 4e-4, X 0.35, 0.55 s with the tablet): q19/rpm_s4
f = f'{R}/q19/rpm_s4/summary.csv'
pts = [r for r in rd(f) if r['status'] == 'done'] if os.path.exists(f) else []
if len(pts) >= 2:
    pts.sort(key=lambda p: float(p['rpm']))
    n = np.array([float(p['rpm']) for p in pts]); g = np.array([float(p['shear_mean_1_s']) for p in pts])
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.plot(n, g, 'o-', label='mean shear on the tablet (batch summary)')
    if 50 in n: ax.plot(n, g[n == 50][0] * n / 50, 'k:', label='∝ rpm through the 50 rpm point')
    ax.set_xlabel('paddle speed (rpm)'); ax.set_ylabel('mean shear rate (1/s)'); ax.grid(alpha=.3); ax.legend(fontsize=8)
    ax.set_xlim(0, 110); ax.set_ylim(0, None)
    ax.set_title('Shear on the tablet vs rpm (scale 4, D 4e-4, X 0.35, 0.55 s)', fontsize=10)
    fig.tight_layout(); fig.savefig(f'{out}/shear_vs_rpm.png', dpi=85); plt.close(fig)
