#!/usr/bin/env python3
"""Builds every EV configuration of the EPA's 2022 test car list that pgaccs can express, by one
recipe from the list's own columns and nothing chosen per car, and writes the EPA's results for
them, so that `pgaccs validate` can be run on the whole list (docs/validation.md, "The whole EPA
list"):

    /usr/bin/python3 tools/make_epa_fleet.py 22-tstcar.csv data/validation/epa_2022_fleet

Written: one car file per configuration (<key>.toml, extending vehicles/base_ev.toml), reference.csv
(the EPA's wall energy per configuration and cycle, repeat tests averaged) and skipped.csv (every
EV configuration left out, with its reason). The list ships in NREL FASTSim (github.com/NREL/fastsim,
commit bd9111bb, python/fastsim/resources/epa_vehdb/22-tstcar.csv).

The recipe (docs/validation.md gives the reasons):
- test mass: the equivalent test weight; road load: the target coefficients A, B, C;
- the motor's speed per vehicle speed: the list's N/V ratio (motor rpm per mi/h). Where the axle
  ratio is real (not 0, 1.00 or 9.99, the list's placeholders) it and N/V give the tyre's rolling
  radius; otherwise the radius is the median of those (only the rotating mass uses it);
- peak power: the rated horsepower; peak torque: the driven axle's grip, mu g M / 2 at the tyre
  (mu = 1, half the test mass on the driven axle), through the ratio (the list gives no torque);
- all-wheel drive (drive code A or 4): two equal permanent-magnet units, one per axle, each half
  the rated power and its axle's grip, at the same ratio, shared by the least-loss split; part-time
  four-wheel drive (P) and multi-speed gearboxes are skipped;
- top motor speed: N/V x 100 mi/h; machine: permanent magnet, except BMW's 5th-generation eDrive
  (i4 eDrive40: externally excited); pack: base_ev.toml's cell at 75 kWh and 360 V (not in the list);
- everything else: base_ev.toml, as for the library.
"""
import csv
import json
import math
import os
import re
import statistics
import sys

LB = 0.45359237
MPH = 0.44704
G = 9.80665
J_WHEEL, J_ROTOR = 0.815, 0.041748  # as tools/make_vehicle_library.py
PLACEHOLDER_RATIOS = {0.0, 1.0, 9.99}
SRC = 'NREL FASTSim python/fastsim/resources/epa_vehdb/22-tstcar.csv (the EPA 2022 test car list), commit bd9111bb'
# Columns (0-based): 3 make, 4 model, 5 test vehicle ID, 6 configuration, 10 rated hp, 15 gears,
# 17 drive code, 21 ETW, 22 axle ratio, 23 N/V, 33 procedure code, 36 fuel, 45 RND_ADJ_FE,
# 46 FE_UNIT, 54-56 target A, B, C.
UDDS, HWFET = '81', '84'  # charge-depleting UDDS and highway
EXTERNALLY_EXCITED = ('i4 eDrive',)  # BMW 5th-generation eDrive: no magnets (BMW)


def wall_wh_per_mi(row, line):
    """The result as wall Wh/mi with its unit checked against its magnitude: the column says MPG
    (MPGe for an EV), but some EV lines carry kWh/100 mi there. An EV's unadjusted MPGe on these
    cycles is above 60 and its energy 10-60 kWh/100 mi; a value in neither range is refused."""
    v = float(row[45])
    if row[46] != 'MPG':
        return None, f'line {line}: unit {row[46]!r}, not MPG'
    if v > 60:
        return 33705.0 / v, 'MPGe'
    if 10 <= v <= 60:
        return 10.0 * v, 'kWh/100 mi'
    return None, f'line {line}: {v} is neither an MPGe (> 60) nor a kWh/100 mi (10-60) value'


def read_cycle(path):
    """Speeds (m/s, 1 Hz) of a drive-cycle CSV of data/cycles."""
    v = []
    for line in open(path):
        if line[0].isdigit():
            v.append(float(line.split(',')[1]))
    return v


def highway_consistency(r0, tests, etw, cycle):
    """A configuration whose highway result cannot be an EV's: the wall energy against the net
    road-load work of the HWFET (target coefficients and test mass, 1 Hz). The HWFET is almost all
    cruise, so the ratio is 1 / (charger x pack x drive unit and gear efficiency). Its bounds come
    from each component's floor and ceiling, not from the list: at least 0.80 x 0.95 x 0.75 = 57 %,
    at most 0.95 x 0.99 x 0.95 = 89 %, a ratio of 1.1-1.75. Outside them the line is not a
    consistent test of an EV."""
    a, b, c = (float(x) for x in r0[54:57])
    work_J, dist_m = 0.0, 0.0
    for k in range(len(cycle) - 1):
        v = 0.5 * (cycle[k] + cycle[k + 1])
        mph = v / MPH
        force = (a + b * mph + c * mph * mph) * 4.4482216 + etw * (cycle[k + 1] - cycle[k])
        work_J += force * v
        dist_m += v
    road_Wh_per_mi = work_J / 3600 / (dist_m / 1609.344)
    wall = sum(wh for _, wh, _ in tests) / len(tests)
    ratio = wall / road_Wh_per_mi
    if not 1.1 <= ratio <= 1.75:
        return (f'HWFET wall energy {wall:.0f} Wh/mi is {ratio:.2f} x the road-load work {road_Wh_per_mi:.0f} Wh/mi: '
                f'a wall-to-wheel efficiency of {100 / ratio:.0f} %, outside an EV\'s 57-91 %')
    return None


def slug(s):
    return re.sub(r'[^a-z0-9]+', '_', s.lower()).strip('_')


def main():
    src, dst = sys.argv[1], sys.argv[2]
    rows = list(csv.reader(open(src, encoding='utf-8-sig')))
    hwfet = read_cycle(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'data', 'cycles', 'hwfet.csv'))
    configs = {}
    for n, r in enumerate(rows[1:], start=2):
        if 'Electricity' not in r[36] or r[33] not in (UDDS, HWFET):
            continue
        key = (r[3], r[4], r[5], r[6], r[21])
        configs.setdefault(key, []).append((n, r))
    built, skipped, radii = [], [], []
    for key, tests in configs.items():
        r0 = tests[0][1]
        name = f'{r0[3]} {r0[4]} (vehicle {r0[5]}, configuration {r0[6]}, {r0[21]} lb)'
        lines = '+'.join(str(n) for n, _ in tests)
        reason = None
        two_units = r0[17] in ('A', '4')
        if r0[17] not in ('F', 'R', 'A', '4'):
            reason = f'{r0[18]}: more than two drive units or a transfer case (the list does not say which)'
        elif int(float(r0[15] or 1)) != 1:
            reason = f'{r0[15]}-speed gearbox: the list gives no gear ratios'
        nv = float(r0[23])
        hp = float(r0[10])
        etw = float(r0[21]) * LB
        if reason is None and not 50 <= nv <= 300:
            reason = f'N/V ratio {nv}: not a measured value (the list uses 999.9 as a placeholder)'
        if reason is None and hp * 745.7 / etw < 40:
            reason = f'rated power {hp:g} hp is {hp * 745.7 / etw:.0f} W/kg of test mass: not a rating (below 40 W/kg)'
        results = {}
        for n, r in tests:
            wh, unit = wall_wh_per_mi(r, n)
            if wh is None:
                reason = reason or unit
                continue
            results.setdefault(r[33], []).append((n, wh, unit))
        if reason is None and (UDDS not in results or HWFET not in results):
            reason = 'no charge-depleting UDDS and highway result both'
        if reason is None:
            for code, rs in results.items():
                whs = [wh for _, wh, _ in rs]
                if max(whs) > 1.5 * min(whs):
                    reason = f'repeat tests of one cycle differ by more than half: {", ".join(f"{wh:.0f}" for wh in whs)} Wh/mi (lines {"+".join(str(n) for n, _, _ in rs)})'
        if reason is None:
            reason = highway_consistency(r0, results[HWFET], etw, hwfet)
        if reason:
            skipped.append((name, lines, reason))
            continue
        ratio_listed = float(r0[22])
        w_per_v = nv * math.pi / 30 / MPH  # motor rad/s per m/s
        if ratio_listed not in PLACEHOLDER_RATIOS:
            radii.append(ratio_listed / w_per_v)
        built.append((key, name, r0, results, ratio_listed, w_per_v, hp, etw, two_units))
    r_median = statistics.median(radii)
    # The library's configurations (their UDDS lines in the library's reference) form a group of their own.
    library_rows = set()
    for line in open(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'data', 'validation', 'epa_2022_unadjusted.csv')):
        if line.startswith('#') or line.startswith('vehicle,'):
            continue
        library_rows |= {int(x) for x in line.strip().split(',')[4].split('+')}
    os.makedirs(dst, exist_ok=True)
    ref = ['# EPA unadjusted dynamometer results (charge-depleting UDDS and HWFET) at the wall for every EV',
           '# configuration of the EPA 2022 test car list that tools/make_epa_fleet.py can build; repeat tests',
           '# averaged as energy per distance; unit as read (MPGe, or kWh/100 mi where the MPG column holds it).',
           f'# Source: {SRC}.',
           'vehicle,cycle,mpge,wall_Wh_per_mi,source_row,unit_read,groups']
    keys = set()
    for key, name, r0, results, ratio_listed, w_per_v, hp, etw, two_units in built:
        k = slug(f'{r0[3]}_{r0[4]}_{r0[5]}_{r0[6]}')
        assert k not in keys, k
        keys.add(k)
        real_ratio = ratio_listed not in PLACEHOLDER_RATIOS
        r = ratio_listed / w_per_v if real_ratio else r_median
        ratio = w_per_v * r
        units = 2 if two_units else 1
        p_kw = hp * 0.7457 / units
        torque = 0.5 * G * etw * r / ratio  # mu = 1 on each driven axle's half of the test mass
        rpm_max = float(r0[23]) * 100.0
        # The dynamometer's inertia (40 CFR 1066.410(h)(1)): ETW on a two-wheel-drive dynamometer,
        # where only the driven axle's wheels turn; 0.985 ETW on a four-wheel-drive one, where all
        # four and both units turn.
        if two_units:
            fac = (0.985 * etw + (4 * J_WHEEL + 2 * J_ROTOR * ratio ** 2) / r ** 2) / etw
        else:
            fac = 1 + (2 * J_WHEEL + J_ROTOR * ratio ** 2) / (r ** 2 * etw)
        machine = 'externally_excited' if any(s in r0[4] for s in EXTERNALLY_EXCITED) else 'permanent_magnet'
        radius_src = (f'from the axle ratio {ratio_listed} and N/V {r0[23]}' if real_ratio
                      else f'the median of the list\'s real-ratio cars (axle ratio {ratio_listed} is a placeholder)')
        second = (f'''[second_drive_unit]                     # {r0[18]}: a second, equal unit on the other axle
machine = "permanent_magnet"
power_max_kW = {p_kw:.1f}
torque_max_Nm = {torque:.0f}
split = "least_loss"

''' if two_units else '')
        toml = f'''# {name}: built by tools/make_epa_fleet.py from the EPA 2022 test car list alone
# ({SRC}), lines {'+'.join(str(n) for rs in results.values() for n, _, _ in rs)}. Nothing in it is chosen per car.
extends = "../../../vehicles/base_ev.toml"
name = "{k}"
description = {json.dumps(name)}
mass_kg = {etw:.1f}                     # equivalent test weight {r0[21]} lb
rotating_mass_factor = {fac:.4f}       # {'(0.985 M + (4 J_wheel + 2 J_rotor i^2) / r^2) / M: a 4WD dynamometer' if two_units else '1 + (2 J_wheel + J_rotor i^2) / (r^2 M): a 2WD dynamometer'}
wheel_radius_m = {r:.4f}                # {radius_src}

[road_load]                             # EPA target coefficients
A_lbf = {r0[54]}
B_lbf_per_mph = {r0[55]}
C_lbf_per_mph2 = {r0[56]}

[gearbox]
ratio = {ratio:.4f}                       # N/V {r0[23]} rpm per mi/h at this radius

[motor]
machine = "{machine}"
power_max_kW = {p_kw:.1f}                # {hp:g} rated hp{' / 2: two equal units' if two_units else ''}
torque_max_Nm = {torque:.0f}               # the driven axle's grip: 0.5 g M r / i
speed_max_rpm = {rpm_max:.0f}              # N/V x 100 mi/h

{second}[battery]
energy_kWh = 75.0                       # not in the list: a class value
nominal_voltage_V = 360.0
'''
        open(os.path.join(dst, k + '.toml'), 'w').write(toml)
        for code, cyc in ((UDDS, 'UDDS'), (HWFET, 'HWFET')):
            rs = results[code]
            wh = sum(x for _, x, _ in rs) / len(rs)
            units = sorted({u for _, _, u in rs})
            groups = ['two_units' if two_units else 'one_unit'] + (['library'] if library_rows & set(n for n, _, _ in results[UDDS]) else [])
            ref.append(f'{k},{cyc},{33705 / wh:.2f},{wh:.2f},{"+".join(str(n) for n, _, _ in rs)},{"/".join(units)},{"+".join(groups)}')
    open(os.path.join(dst, 'reference.csv'), 'w').write('\n'.join(ref) + '\n')
    with open(os.path.join(dst, 'skipped.csv'), 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['configuration', 'source_rows', 'reason'])
        for s in sorted(skipped):
            w.writerow(s)
    print(f'{len(configs)} EV configurations in the list: {len(built)} built, {len(skipped)} skipped '
          f'(reasons in {os.path.join(dst, "skipped.csv")}); tyre radius where the ratio is a placeholder: {r_median:.4f} m')


if __name__ == '__main__':
    main()
