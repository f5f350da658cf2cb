#!/usr/bin/env python3
"""The drive unit's drag with the inverter off (its spin losses), for each library car, three ways
(docs/drive-unit-losses.md, "Spin drag against measurements"):

- the model: what the car's file gives, read by pgaccs's own loader (the normalised model's windage,
  and its iron term x spin_loss_share for a permanent-magnet machine);
- the measured maps: the open-circuit terms (hysteresis and eddy) of the four permanent-magnet
  fits of data/motor_maps/advisor/fits.csv, scaled to the car's rating, lowest and highest;
- the EPA's upper bound: target minus set road load (data/validation/epa_2022_road_load.csv), what
  the car's whole driveline and its tyres absorb on the dynamometer's rolls.

    /usr/bin/python3 tools/spin_drag_bounds.py

Prints one row per car and speed, drag in W, and exits 1 if a model value is above the EPA bound.
"""
import csv
import os
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
try:
    import pgaccs
except ImportError:  # not installed: the build tree's module
    sys.path.insert(0, os.path.join(ROOT, 'build', 'python'))
    import pgaccs
LBF, MPH = 4.4482216, 0.44704
SPEEDS_KMH = (30, 50, 70, 90)


def vehicle(name):
    """A library car's keys as pgaccs's own loader reads them (its file over the files it extends,
    with every default filled in)."""
    s = pgaccs.Scenario()
    s['vehicle.preset'] = name
    d = s.defaults()
    return {k[len('vehicle.'):]: v for k, v in d.items() if k.startswith('vehicle.')}


def rows(path):
    return list(csv.DictReader(l for l in open(path) if not l.startswith('#')))


def main():
    fits = [r for r in rows(os.path.join(ROOT, 'data/motor_maps/advisor/fits.csv')) if r['machine'] == 'permanent_magnet']
    road = {r['vehicle']: r for r in rows(os.path.join(ROOT, 'data/validation/epa_2022_road_load.csv'))}
    over = 0
    print(f'{"vehicle":26} {"km/h":>4} {"model W":>8} {"maps W (low-high)":>18} {"EPA bound W":>11}')
    for name, rl in road.items():
        v = vehicle(name)
        p_max, t_max = 1e3 * v['motor.power_max_kW'], v['motor.torque_max_Nm']
        w_base = p_max / t_max
        ratio, r = v['gearbox.ratio'], v['wheel_radius_m']
        magnets = v['motor.machine'] == 'permanent_magnet'
        normalized = v['motor.loss_model.kind'] == 'normalized'
        for kmh in SPEEDS_KMH:
            speed = kmh / 3.6
            sigma = speed * ratio / r / w_base
            # build_spin_losses for the normalised model: windage, and the iron term for magnets
            iron = v['motor.spin_loss_share'] * v['motor.loss_model.iron'] * sigma if magnets else 0.0
            model = p_max * (v['motor.loss_model.windage'] * sigma ** 3 + iron) if normalized else float('nan')
            maps = sorted(p_max * (float(f['hysteresis']) * sigma + float(f['eddy']) * sigma ** 2) for f in fits)
            mph = speed / MPH
            diff = [float(rl[f'target_{k}']) - float(rl[f'set_{k}']) for k in ('A_lbf', 'B_lbf_per_mph', 'C_lbf_per_mph2')]
            bound = (diff[0] + diff[1] * mph + diff[2] * mph * mph) * LBF * speed
            over += model > bound
            print(f'{name:26} {kmh:4d} {model:8.0f} {maps[0]:8.0f}-{maps[-1]:<9.0f} {bound:11.0f}')
    if over:
        print(f'{over} model values above the EPA bound')
        sys.exit(1)


if __name__ == '__main__':
    main()
