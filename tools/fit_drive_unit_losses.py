#!/usr/bin/env python3
"""Fits pgaccs's physical drive-unit loss model (include/pgaccs/plant/motor.h,
PhysicalLossCoefficients) to each measured map of data/motor_maps/advisor and writes the
coefficients, with the error of each fit over its map, to fits.csv there; with --plot DIR, one
figure per map (measured against modelled efficiency). docs/drive-unit-losses.md explains it.

    /usr/bin/python3 tools/fit_drive_unit_losses.py data/motor_maps/advisor [--plot out/maps]

Each map is normalised by its own rating (peak torque T_max and peak power P_max of its envelope,
base speed P_max / T_max) and fitted alone, to its own measured points: nothing is fitted to a
vehicle result. The fit is least squares on the loss, weighted by 1 / (P / P_max + 0.1) so that
light load (where a drive cycle spends its time) counts as much as full load, with every
coefficient kept >= 0 (a negative loss has no physical cause).
"""
import csv
import glob
import math
import os
import sys

import numpy as np

TERMS = ('standing', 'conduction', 'copper', 'field_weakening', 'hysteresis', 'eddy')


def load(path):
    rows = [l for l in open(path) if l[0].isdigit()]
    a = np.array([[float(x) for x in l.split(',')] for l in rows])
    env = np.array([[float(x) for x in l.split(',')] for l in open(path[:-4] + '_envelope.csv') if l[0].isdigit()])
    machine = open(path).readline().split(', ')[1].split(';')[0]
    return a, env, machine


def rating(env):
    w = env[:, 0] * math.pi / 30
    t_max = env[:, 1].max()
    p_max = (env[:, 1] * w).max()
    return t_max, p_max, p_max / t_max


def columns(tau, sigma):
    above = np.maximum(0.0, sigma - 1.0)
    # field_weakening is fitted as its own term copper_fw tau^2 (sigma - 1)+ and reported relative to copper
    return np.column_stack([np.ones_like(tau), np.abs(tau), tau ** 2, tau ** 2 * above, sigma, sigma ** 2])


def nonnegative_lstsq(a, b):
    active = list(range(a.shape[1]))
    while True:
        x, *_ = np.linalg.lstsq(a[:, active], b, rcond=None)
        if (x >= 0).all():
            break
        active.pop(int(np.argmin(x)))
    out = np.zeros(a.shape[1])
    out[active] = x
    return out


def model_share(c, tau, sigma):
    above = np.maximum(0.0, sigma - 1.0)
    return (c['standing'] + c['conduction'] * np.abs(tau) + c['copper'] * tau ** 2 * (1 + c['field_weakening'] * above)
            + c['hysteresis'] * sigma + c['eddy'] * sigma ** 2)


def fit(path):
    a, env, machine = load(path)
    rpm, torque, eta = a.T
    w = rpm * math.pi / 30
    t_max, p_max, w_base = rating(env)
    tau, sigma = torque / t_max, w / w_base
    p = torque * w
    loss = p * (1 / eta - 1)
    weight = 1 / (p / p_max + 0.1)
    x = nonnegative_lstsq(columns(tau, sigma) * weight[:, None], loss / p_max * weight)
    c = dict(zip(TERMS, x))
    c['field_weakening'] = x[3] / x[2] if x[2] > 0 else 0.0
    eta_model = p / (p + p_max * model_share(c, tau, sigma))
    err = 100 * (eta_model - eta)
    return dict(map=os.path.basename(path)[:-4], machine=machine, torque_max_Nm=t_max, power_max_kW=p_max / 1e3,
                base_speed_rpm=w_base * 30 / math.pi, points=len(eta), **c,
                rms_error_pt=float(np.sqrt(np.mean(err ** 2))), max_error_pt=float(np.max(np.abs(err))),
                mean_error_pt=float(np.mean(err))), (rpm, torque, eta, eta_model, env)


def plot(name, row, data, out):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    rpm, torque, eta, eta_model, env = data
    fig, ax = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    levels = [0.6, 0.7, 0.8, 0.85, 0.88, 0.9, 0.92, 0.94]
    for k, (e, title) in enumerate(((eta, 'measured (ADVISOR)'), (eta_model, 'pgaccs physical model'))):
        sc = ax[k].scatter(rpm, torque, c=e, vmin=0.6, vmax=0.95, cmap='viridis', s=28)
        ax[k].tricontour(rpm, torque, e, levels=levels, colors='k', linewidths=0.6)
        ax[k].plot(env[:, 0], env[:, 1], 'r--', lw=1)
        ax[k].set_title(f'{name}: {title}')
        ax[k].set_xlabel('motor speed (rpm)')
    ax[0].set_ylabel('torque (N m)')
    fig.colorbar(sc, ax=ax, label='efficiency (shaft / electrical)')
    fig.suptitle(f'rms error {row["rms_error_pt"]:.2f} points, largest {row["max_error_pt"]:.1f}', fontsize=9)
    fig.savefig(os.path.join(out, f'{name}.png'), dpi=110)
    plt.close(fig)


def main():
    src = sys.argv[1]
    out = sys.argv[sys.argv.index('--plot') + 1] if '--plot' in sys.argv else None
    rows = []
    for path in sorted(glob.glob(os.path.join(src, 'MC_*.csv'))):
        if path.endswith('_envelope.csv'):
            continue
        row, data = fit(path)
        rows.append(row)
        if out:
            os.makedirs(out, exist_ok=True)
            plot(row['map'], row, data, out)
    pm = [r for r in rows if r['machine'] == 'permanent_magnet']
    median = {t: float(np.median([r[t] for r in pm])) for t in TERMS}
    cols = ['map', 'machine', 'torque_max_Nm', 'power_max_kW', 'base_speed_rpm', 'points', *TERMS, 'rms_error_pt',
            'max_error_pt', 'mean_error_pt']
    with open(os.path.join(src, 'fits.csv'), 'w', newline='') as f:
        f.write('# Physical drive-unit loss model fitted to each measured map alone (tools/fit_drive_unit_losses.py);\n')
        f.write('# coefficients are fractions of the map\'s peak power; errors in efficiency points over the map.\n')
        w = csv.writer(f, lineterminator='\n')
        w.writerow(cols)
        for r in rows:
            w.writerow([r[c] if isinstance(r[c], str) or c == 'points' else f'{r[c]:.6g}' for c in cols])
    for r in rows:
        print(f'{r["map"]:13} {r["machine"]:17} ' + ' '.join(f'{t} {r[t]:.4f}' for t in TERMS)
              + f'  rms {r["rms_error_pt"]:.2f} pt, largest {r["max_error_pt"]:.1f} pt')
    print('permanent-magnet median: ' + ', '.join(f'{t} = {median[t]:.4f}' for t in TERMS))


if __name__ == '__main__':
    main()
