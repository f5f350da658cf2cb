#!/usr/bin/env python3
"""Writes the vehicle library's car files (vehicles/*_2022.toml) and the EPA reference results
(data/validation/epa_2022_unadjusted.csv) from the EPA's 2022 test car list and the manufacturer
data below, so that every derived number (mass, rotating-mass factor, tyre radius, top motor speed)
is computed the same way and can be checked. vehicles/base_ev.toml is written by hand.

    /usr/bin/python3 tools/make_vehicle_library.py 22-tstcar.csv

The list ships in NREL FASTSim (github.com/NREL/fastsim, commit bd9111bb,
python/fastsim/resources/epa_vehdb/22-tstcar.csv). Never edit a number here to move a validation
result: docs/validation.md.
"""
import csv
import math
import os
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
LB=0.45359237
FS='NREL FASTSim python/fastsim/resources/epa_vehdb/22-tstcar.csv (the EPA 2022 test car list), commit bd9111bb'
JW=0.815
JM=0.041748
def tyre_r(w,a,rim): return (rim*25.4/2 + w*a/100)/1000
cars=[
 dict(key='tesla_model3_rwd_2022', name='2022 Tesla Model 3 RWD', rows=(3439,3440), etw=4250, A=37.17,B=0.047,C=0.0144,
      ratio=9.04, ratio_src='Tesla single-motor drive unit ratio 9.04:1 (manufacturer; the EPA list gives 1.00, a placeholder)',
      tyre=(235,45,18), P=191.6, P_src='EPA list row 3439: 257 rated hp', T=420, T_src="manufacturer data as published by evspecifications.com (model 935f298, the source of FASTSim's 2022 Model 3 RWD file)",
      vtop=225, vtop_src='manufacturer: 140 mi/h top speed', rpm=None, machine='permanent_magnet', machine_src='IPM synchronous reluctance motor (Tesla)',
      cell='lfp_a123_26650', E=60.0, V=340, batt_src='LFP pack (CATL), about 60 kWh, 106 cells in series (manufacturer data)'),
 dict(key='nissan_leaf_40kwh_2022', name='2022 Nissan Leaf (40 kWh)', rows=(3054,3053), etw=3875, A=25.89,B=0.3449,C=0.01945,
      ratio=8.19, ratio_src='EPA list row 3054: axle ratio 8.19', tyre=(205,55,16), P=110.0, P_src='EPA list row 3054: 147 rated hp', T=320, T_src='Nissan: EM57 motor, 320 N m',
      vtop=None, rpm=10390, rpm_src='Nissan: EM57 motor, 10,390 rpm', machine='permanent_magnet', machine_src='EM57 permanent-magnet synchronous motor (Nissan)',
      cell='nmc_27ah', E=40.0, V=350, batt_src='Nissan: 40 kWh, 350 V laminated Li-ion (LMO/NMC)'),
 dict(key='chevrolet_bolt_euv_2022', name='2022 Chevrolet Bolt EUV', rows=(1338,1339), etw=4000, A=31.12,B=0.0175,C=0.02251,
      ratio=7.05, ratio_src='EPA list row 1338: axle ratio 7.05', tyre=(215,50,17), P=150.0, P_src='EPA list row 1338: 200 rated hp (GM: 150 kW)', T=360, T_src='GM: 360 N m',
      vtop=None, rpm=8810, rpm_src="Momen et al., Electric Motor Design of General Motors' Chevrolet Bolt Electric Vehicle, SAE 2016-01-1228: 8,810 rpm", machine='permanent_magnet', machine_src='IPM synchronous motor (SAE 2016-01-1228)',
      cell='nmc_27ah', E=65.0, V=350, batt_src='GM: 65 kWh, 350 V (LG Chem NMC pouch cells, 96 in series)'),
 dict(key='vw_id4_pro_rwd_2022', name='2022 Volkswagen ID.4 Pro (RWD)', rows=(4303,4304), etw=4750, A=23.987,B=0.29124,C=0.016006,
      ratio=13.0, ratio_src='Volkswagen: MEB rear drive, single-speed 13:1 (the EPA list gives 9.99, a placeholder)', tyre=(235,55,19), P=150.0, P_src='EPA list row 4303: 201 rated hp (VW: 150 kW)', T=310, T_src='Volkswagen: APP310 motor, 310 N m',
      vtop=None, rpm=16000, rpm_src='Volkswagen: APP310 motor, 16,000 rpm', machine='permanent_magnet', machine_src='APP310 permanent-magnet synchronous motor (VW)',
      cell='nmc_27ah', E=82.0, V=352, batt_src='Volkswagen: 82 kWh gross (77 kWh net), 288 NMC pouch cells, 96s3p, 352 V'),
 dict(key='ford_mach_e_rwd_2022', name='2022 Ford Mustang Mach-E RWD (standard range)', rows=(1048,1049), etw=4750, A=31.43,B=0.1279,C=0.02152,
      ratio=9.05, ratio_src='EPA list row 1048: axle ratio 9.05', tyre=(225,60,18), P=198.0, P_src='EPA list row 1048: 266 rated hp (Ford: 198 kW)', T=430, T_src='Ford: 430 N m',
      vtop=180, vtop_src='Ford: 111 mi/h top speed', rpm=None, machine='permanent_magnet', machine_src='permanent-magnet synchronous motor (Ford)',
      cell='nmc_27ah', E=75.7, V=350, batt_src='Ford: 75.7 kWh gross (70 kWh usable), 288 NMC pouch cells (LG), 96s3p'),
 dict(key='bmw_i4_edrive40_2022', name='2022 BMW i4 eDrive40 (18 in. wheels)', rows=(127,126), etw=5000, A=33.9,B=0.034,C=0.01668,
      ratio=11.30, ratio_src='from the EPA list row 127: N/V ratio 142.3 rpm per mi/h with the tyre radius (the axle ratio column gives 9.99, a placeholder); BMW: 17,000 rpm at the 190 km/h top speed agrees', tyre=(245,45,18), P=250.0, P_src='EPA list row 127: 335 rated hp (BMW: 250 kW)', T=430, T_src='BMW: 430 N m',
      vtop=None, rpm=17000, rpm_src='BMW: 5th-generation eDrive, 17,000 rpm', machine='externally_excited', machine_src='BMW 5th-generation eDrive: electrically excited synchronous motor, no magnets',
      cell='nmc_27ah', E=83.9, V=398.5, batt_src='BMW: 83.9 kWh gross (80.7 kWh net), 398.5 V, NMC prismatic cells'),
 dict(key='mini_cooper_se_2022', name='2022 MINI Cooper SE Hardtop 2 Door', rows=(214,215), etw=3500, A=27.4,B=0.431,C=0.01495,
      ratio=8.96, ratio_src='EPA list row 214: axle ratio 8.96', tyre=(205,45,17), P=135.0, P_src='EPA list row 214: 181 rated hp (MINI: 135 kW)', T=270, T_src='MINI: 270 N m',
      vtop=None, rpm=11400, rpm_src="BMW: the i3's eDrive motor, which the Cooper SE uses, 11,400 rpm", machine='permanent_magnet', machine_src='BMW eDrive hybrid synchronous (permanent-magnet assisted) motor',
      cell='nmc_27ah', E=32.6, V=352.8, batt_src='MINI: 32.6 kWh gross (28.9 kWh net), 352.8 V, NMC prismatic cells'),
]
out=os.path.join(ROOT, 'vehicles') + '/'
val='# EPA unadjusted dynamometer results (charge-depleting UDDS and HWFET), MPGe at the wall, as the\n'
val+="# EPA's 2022 test car list gives them (column RND_ADJ_FE, unit MPGe), with the list's lines;\n"
val+="# repeat tests of one configuration (same test vehicle, configuration, weight and procedure) are\n"
val+="# averaged as energy per distance: wall_Wh_per_mi is the mean, mpge = 33705 / wall_Wh_per_mi.\n"
val+=f'# Source: {FS}.\n# 33705 Wh of electricity count as a gallon of gasoline (EPA: 33.705 kWh per gallon).\n'
val+='vehicle,cycle,mpge,wall_Wh_per_mi,source_row\n'
rows=list(csv.reader(open(sys.argv[1],encoding='utf-8-sig')))
# Columns of the list (0-based): 3 make, 4 model, 5 test vehicle ID, 6 configuration, 21 equivalent
# test weight, 23 N/V ratio, 34 test procedure, 36 fuel, 45 RND_ADJ_FE, 46 FE_UNIT.
def same_test(rn):
    """Every line of the list that repeats line rn's test: the same test vehicle, configuration,
    weight, procedure and fuel (the EPA runs some configurations more than once)."""
    key=lambda x: (x[3], x[4], x[5], x[6], x[21], x[34], x[36])
    return [i+1 for i,x in enumerate(rows) if i>0 and key(x)==key(rows[rn-1])]
def wall_wh_per_mi(rn):
    """The line's result as wall Wh/mi, its unit checked against its magnitude: the column says
    MPG (MPGe for an EV), but some EV lines carry kWh/100 mi there (Ioniq 5, EV6: 17-31), which
    read as MPGe would be 1,100-2,000 Wh/mi. An EV's unadjusted MPGe is far above 60 on these
    cycles, so a smaller number is refused rather than guessed."""
    row=rows[rn-1]; v=float(row[45])
    if row[46]!='MPG' or not v>60: raise SystemExit(f'line {rn}: {v} {row[46]}: not an MPGe (> 60) value')
    return 33705/v
def nv_ratio(ratio, r):
    """The N/V ratio (motor rpm per mi/h in the top gear) that a ratio and a tyre radius give."""
    return ratio*1609.344/3600/r*30/math.pi
for c in cars:
    r=tyre_r(*c['tyre']); m=c['etw']*LB
    ratio=c['ratio']
    if c['rpm'] is None:
        w=c['vtop']/3.6*ratio/r; rpm=w*30/math.pi; rpm_line=f'speed_max_rpm = {rpm:.0f}              # at the top speed: {c["vtop"]} km/h x {ratio} / r ({c["vtop_src"]})'
    else:
        rpm=c['rpm']; rpm_line=f'speed_max_rpm = {rpm}              # {c["rpm_src"]}'
    # On a two-wheel-drive dynamometer (40 CFR 1066.410(h)(1)(i): inertia = ETW) only the driven
    # axle's two wheels turn with the rolls; the others stand still.
    fac=1+(2*JW/r**2 + JM*ratio**2/r**2)/m
    ucyc, hcyc = c['rows']
    urow=rows[ucyc-1]; hrow=rows[hcyc-1]
    assert 'UDDS' in urow[34] and 'Highway' in hrow[34], (urow[34],hrow[34])
    s=f'''# {c["name"]}: from the EPA 2022 test car list ({FS}) rows {ucyc} (UDDS) and {hcyc} (HWFET),
# and manufacturer data; every number with its source. Validated by `pgaccs validate`.
extends = "base_ev.toml"
name = "{c["key"]}"
description = "{c["name"]}"
mass_kg = {m:.1f}                     # EPA equivalent test weight {c["etw"]} lb (row {ucyc}), the dynamometer's inertia
# M_e / M = 1 + (2 J_wheel + J_rotor i^2) / (r^2 M), the driven wheels only (a 2WD dynamometer): J_wheel = {JW} kg m^2 (FASTSim), J_rotor = {JM} kg m^2
# (EPA ALPHA 2018 Bolt EDU package), i = {ratio}, r = {r:.4f} m
rotating_mass_factor = {fac:.4f}
wheel_radius_m = {r:.4f}                # {c["tyre"][0]}/{c["tyre"][1]}R{c["tyre"][2]} tyres (manufacturer), unloaded radius

[road_load]                           # EPA target coefficients, row {ucyc}
A_lbf = {c["A"]}
B_lbf_per_mph = {c["B"]}
C_lbf_per_mph2 = {c["C"]}

[gearbox]
ratio = {ratio}                        # {c["ratio_src"]}

[motor]
machine = "{c["machine"]}"     # {c["machine_src"]}
power_max_kW = {c["P"]}                # {c["P_src"]}
torque_max_Nm = {c["T"]}               # {c["T_src"]}
{rpm_line}

[battery]
cell = "{c["cell"]}"
nominal_voltage_V = {c["V"]}           # {c["batt_src"]}
energy_kWh = {c["E"]}
'''
    open(out+c['key']+'.toml','w').write(s)
    # The ratio against the list's N/V: the list's N/V is measured on the rolling tyre, a few per
    # cent above what the unloaded radius gives; more than 5 % apart means a wrong ratio.
    nv=float(urow[23]); nv_model=nv_ratio(ratio, r)
    if abs(nv_model/nv-1) > 0.05: raise SystemExit(f'{c["key"]}: ratio {ratio} and r = {r:.4f} m give N/V {nv_model:.1f}, the list {nv}')
    print(f'{c["key"]}: N/V {nv_model:.1f} from ratio and unloaded radius, the list {nv} ({100*(nv/nv_model-1):+.1f} %)')
    for first,cyc in ((ucyc,'UDDS'),(hcyc,'HWFET')):
        # Repeat tests averaged as energy per distance (the mean of Wh/mi, the harmonic mean of MPGe).
        lines=same_test(first)
        wh=sum(wall_wh_per_mi(n) for n in lines)/len(lines)
        val+=f'{c["key"]},{cyc},{33705/wh:.2f},{wh:.2f},{"+".join(str(n) for n in lines)}\n'
open(os.path.join(ROOT, 'data/validation/epa_2022_unadjusted.csv'),'w').write(val)
# The dynamometer set coefficients beside the target ones: target - set is what the car's own
# driveline and tyres absorb on the rolls, an upper bound on its drive unit's drag
# (tools/spin_drag_bounds.py, docs/drive-unit-losses.md).
rl='# EPA target and dynamometer set coefficients (lbf, lbf/(mi/h), lbf/(mi/h)^2) of each library car\n'
rl+=f'# (its UDDS line). Source: {FS}.\n'
rl+='vehicle,target_A_lbf,target_B_lbf_per_mph,target_C_lbf_per_mph2,set_A_lbf,set_B_lbf_per_mph,set_C_lbf_per_mph2,source_row\n'
for c in cars:
    row=rows[c['rows'][0]-1]
    rl+=f'{c["key"]},{",".join(row[54:60])},{c["rows"][0]}\n'
open(os.path.join(ROOT, 'data/validation/epa_2022_road_load.csv'),'w').write(rl)
