#!/usr/bin/env python3
"""Writes measured drive-unit efficiency maps of NREL's ADVISOR data set as plain CSV files, so that
pgaccs's drive-unit loss model can be checked against them (docs/drive-unit-losses.md).

    /usr/bin/python3 tools/import_advisor_motor_maps.py ADVISOR_MOTOR_DIR data/motor_maps/advisor

ADVISOR_MOTOR_DIR holds ADVISOR's MC_*.m files (e.g. advisor/data/motor of a copy of ADVISOR
2003). Only the maps that ADVISOR marks as tested or published are imported (MAPS below). Each
file's matrices are read by a small evaluator of the MATLAB subset these files use (numbers, pi,
matrices, *, /, .*): nothing is executed. Written per map:

- <MAP>.csv: speed_rpm, torque_Nm, efficiency: the motoring quadrant (torque > 0, speed > 0)
  inside the map's torque envelope, motor and controller together, as ADVISOR tabulates them.
  ADVISOR's own fill-ins (zero torque, zero speed, points above the envelope) are left out: they
  are not measurements.
- <MAP>_envelope.csv: speed_rpm, torque_max_Nm.
"""
import math
import os
import re
import sys

import numpy as np

# name: (machine, what ADVISOR says of the data)
MAPS = {
    'MC_AC59': ('induction', 'Menne et al., "Energy-Efficiency Evaluation of Traction Drives for Electric Vehicles", 15th EVS, Brussels 1998; tested by ISEA, RWTH Aachen'),
    'MC_AC75': ('induction', 'Lester et al., "An Induction Motor Power Train for EVs - The Right Power at the Right Price", Advanced Components for EVs and HEVs, Gaithersburg 1993 (Westinghouse); 320 V'),
    'MC_AC83': ('induction', 'GE 83 kW motor/inverter tested by Doug Nelson, Virginia Tech, 1997, for NREL'),
    'MC_PM25': ('permanent_magnet', 'Bauch-Banetzky et al., VDI-Berichte 1459, 1999; Mannesmann Sachs D260 RE L55, tested by Mannesmann Sachs; 130 V'),
    'MC_PM33': ('permanent_magnet', 'Siemens drive of the VW Golf CitySTROMer (ISBN 3-86073-237-4), tested by ISEA, RWTH Aachen; 130 V'),
    'MC_PM58': ('permanent_magnet', 'Menne et al., 15th EVS, Brussels 1998; 58 kW prototype PM drive tested by ISEA, RWTH Aachen'),
    'MC_PRIUS_JPN': ('permanent_magnet', "NREL's test of the 1998 Japanese Prius motor at Unique Mobility, April 1999 (ADVISOR multiplies the motor map by 0.95 for the inverter)"),
}


def tokens(src):
    src = re.sub(r'%[^\n]*', '', src)      # comments
    src = re.sub(r'\.\.\.[^\n]*\n', ' ', src)  # continuations
    return re.findall(r"\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|\.\*|[A-Za-z_]\w*|[-+*/()\[\];=\n,]|'[^'\n]*'", src)


class Evaluator:
    """Assignments of numbers, matrices and products; anything else is skipped."""

    def __init__(self, src):
        self.t = tokens(src)
        self.i = 0
        self.vars = {'pi': math.pi}

    def peek(self):
        return self.t[self.i] if self.i < len(self.t) else None

    def take(self):
        self.i += 1
        return self.t[self.i - 1]

    def run(self):
        while self.peek() is not None:
            start = self.i
            if re.match(r'[A-Za-z_]\w*$', self.peek() or '') and self.i + 1 < len(self.t) and self.t[self.i + 1] == '=':
                name = self.take()
                self.take()
                try:
                    value = self.expr()
                    if self.peek() in (';', '\n', None):
                        self.vars[name] = value
                except (ValueError, KeyError, IndexError):
                    pass
            while self.peek() not in (';', '\n', None):
                self.take()
            if self.peek() is not None:
                self.take()
            if self.i == start:
                self.take()
        return self.vars

    def expr(self):
        v = self.term()
        while self.peek() in ('*', '/', '.*', '+', '-'):
            op = self.take()
            w = self.term()
            v = v * w if op in ('*', '.*') else v / w if op == '/' else v + w if op == '+' else v - w
        return v

    def term(self):
        tok = self.take()
        if tok == '-':
            return -self.term()
        if tok == '(':
            v = self.expr()
            if self.take() != ')':
                raise ValueError('unbalanced')
            return v
        if tok == '[':
            return self.matrix()
        if re.match(r'[\d.]', tok):
            return np.float64(tok)
        if tok in self.vars:
            return self.vars[tok]
        raise ValueError(tok)

    def matrix(self):
        rows, row = [], []
        while True:
            tok = self.peek()
            if tok == ']':
                self.take()
                break
            if tok in (';', '\n'):
                self.take()
                if row:
                    rows.append(row)
                row = []
                continue
            if tok == ',':
                self.take()
                continue
            neg = False
            if tok == '-':
                self.take()
                neg = True
            v = np.float64(self.take())
            row.append(-v if neg else v)
        if row:
            rows.append(row)
        a = np.array(rows, dtype=float)
        return a[0] if a.shape[0] == 1 else a


def read_map(path):
    v = Evaluator(open(path, encoding='latin-1').read()).run()
    spd = np.asarray(v['mc_map_spd'], float).ravel()
    trq = np.asarray(v['mc_map_trq'], float).ravel()
    eff = np.asarray(v['mc_eff_map'], float)
    if 'mc_max_trq' in v:
        tmax = np.asarray(v['mc_max_trq'], float).ravel()
        if tmax.size != spd.size:
            tmax = np.interp(spd, np.asarray(v['mc_spd_data'], float).ravel(), np.asarray(v['mc_max_trq_data'], float).ravel())
    else:
        tmax = np.interp(spd, np.asarray(v['mc_spd_data'], float).ravel(), np.asarray(v['mc_max_trq_data'], float).ravel())
    if eff.shape != (spd.size, trq.size):
        raise SystemExit(f'{path}: efficiency map {eff.shape} is not speeds x torques {(spd.size, trq.size)}')
    return spd, trq, eff, tmax


def main():
    src, dst = sys.argv[1], sys.argv[2]
    os.makedirs(dst, exist_ok=True)
    for name, (machine, source) in MAPS.items():
        spd, trq, eff, tmax = read_map(os.path.join(src, name + '.m'))
        rpm = spd * 30 / math.pi
        lines = [f'# {name}: ADVISOR 2003 motor/controller map, {machine}; {source}',
                 '# motoring quadrant inside the torque envelope; efficiency = shaft / electrical power',
                 'speed_rpm,torque_Nm,efficiency']
        n = 0
        for i, w in enumerate(spd):
            for j, t in enumerate(trq):
                if w > 0 and t > 0 and t <= tmax[i] + 1e-9 and 0.0 < eff[i, j] < 1.0:
                    lines.append(f'{rpm[i]:.1f},{t:.2f},{eff[i, j]:.4f}')
                    n += 1
        open(os.path.join(dst, name + '.csv'), 'w').write('\n'.join(lines) + '\n')
        env = ['speed_rpm,torque_max_Nm'] + [f'{r:.1f},{t:.2f}' for r, t in zip(rpm, tmax)]
        open(os.path.join(dst, name + '_envelope.csv'), 'w').write('\n'.join(env) + '\n')
        print(f'{name}: {n} points, {machine}, peak torque {tmax.max():.0f} N m, peak power {np.max(tmax * spd) / 1e3:.1f} kW, efficiency {min(float(x.split(",")[2]) for x in lines[3:]):.3f}-{max(float(x.split(",")[2]) for x in lines[3:]):.3f}')


if __name__ == '__main__':
    main()
