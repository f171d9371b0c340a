#!/usr/bin/env python3
"""Writes the six stance-subphase case files cases/<subphase>.yaml (format footfe-case-1,
docs/cases.md) from seed 001's Table 1 (../shared/spec/stance_kinematics.csv) and Table 2
(../shared/spec/stance_loads.csv), with the ankle angles of meshes/tendons.yaml (derived from the
OpenSim gait data by tools/derive_tendons.py). The case files are footfe's own copy of those
numbers, with their provenance; footfe never reads ../shared at run time.

    python3 tools/make_cases.py [--shared ../shared] [--check]

--check compares the committed files with what the script would write (exit 1 on a difference).
"""
import argparse, csv, os, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Where each Table 2 load acts and how (docs/cases.md): region of meshes/foot.yaml, direction.
LOADS = {
    'TA': ('TA', 'tendon'), 'EHL': ('EHL', 'tendon'), 'EDL': ('EDL', 'tendon'), 'PT': ('PT', 'tendon'),
    'TS': ('TS', 'tendon'), 'TP': ('TP', 'tendon'), 'FHL': ('FHL', 'tendon'), 'FDL': ('FDL', 'tendon'),
    'PL': ('PL', 'tendon'), 'PB': ('PB', 'tendon'), 'AH': ('AH_origin', 'pair'), 'AJL': ('AJL', 'tibial_axis'),
    'MED_PULLEY': ('medial_pulley', 'pulley'), 'LAT_PULLEY': ('lateral_pulley', 'pulley'),
}

# Where Table 2's loads cannot be balanced by a ground that only pushes, the shank carries the
# foot: at toe-off (100 % of stance, where the measured ground reaction has fallen to zero) they pull
# the foot up by 0.7 body weights as they stand, and still by 0.3 at the corner of the seed's
# population ranges that pulls least (muscles x 0.70, ankle load x 1.25; docs/cases.md, "Toe-off").
HOLD = {
    'toe_off': ('[rotation, horizontal, vertical]',
                "Table 2's toe-off loads pull the foot up (by 0.7 body weights; still by 0.3 with the muscles at "
                "the seed's lower bound and the ankle load at its upper): the shank holds the talus in every "
                "direction, and the ground carries what the foot, set down on it, presses into it"),
}


# The stance duration the subphases' shares of stance are taken from (docs/loads.md).
STANCE_S = 0.575


def parts_for(force):
    """The seed's split: parts of 10-25 % of the total, by the size of the force."""
    return 10 if force >= 500 else 5 if force >= 100 else 4


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith('#')))


def ankle_angles(path):
    import yaml
    with open(path) as f:
        doc = yaml.safe_load(f)
    return {s['name']: s for s in doc['subphases']}


def fmt(v):
    return ('%.4f' % v).rstrip('0').rstrip('.')


def case_text(sub, kin, loads, ank):
    name = sub
    t0, t1 = float(kin['timing_s_min']), float(kin['timing_s_max'])
    i0, i1 = float(kin['inclination_deg_min']), float(kin['inclination_deg_max'])
    incl = 0.5 * (i0 + i1)
    toes = 'flat_on_ground' if kin['toes'] == 'flat_on_ground' else 'aligned_with_metatarsals'
    pivot = 'heel' if incl >= 0 else 'forefoot'
    hold = HOLD.get(sub)
    out = []
    w = out.append
    w('# footfe case: the %s subphase of stance (seed 001, Gefen et al. 2000).' % name.replace('_', ' '))
    w('# Written by tools/make_cases.py from seed 001 Table 1 (position) and Table 2 (loads) and the ankle')
    w('# angles of meshes/tendons.yaml; format and meaning of every key: docs/cases.md. Units mm, N, MPa, s, deg.')
    w('format: footfe-case-1')
    w('units: {length: mm, force: N, stress: MPa, time: s, angle: deg}')
    w('name: %s' % name)
    w('description: "seed 001 %s: Table 1 inclination %s to %s deg (mid-range used), Table 2 loads"' % (
        name.replace('_', ' '), fmt(i0), fmt(i1)))
    w('model: ../meshes/foot.yaml')
    w('tendons: ../meshes/tendons.yaml')
    w('tissues: ../materials/tissues_gait.yaml   # seed 001\'s, cartilage at 10 MPa (its short-time modulus): see that file')
    w('mesh: {h: 2.0}')
    w('body_weight: 600          # seed 001: loads for a body weight of 600 N')
    w('timing: {stance_s: [%s, %s], stance_pct: %s, source: "seed 001 Table 1 (0.5-0.9 m/s); share of a %s s stance '
      '(Table 1 toe-off mid-range), meshes/tendons.yaml"}' % (fmt(t0), fmt(t1), fmt(ank['stance_pct']), STANCE_S))
    w('position:')
    w('  inclination_deg: %s     # seed 001 Table 1 mid-range; + heel down / toes up, 0 foot flat' % fmt(incl))
    w('  pivot: %s' % pivot)
    w('  toes: %s' % toes)
    w('  source: "seed 001 Table 1: inclination %s to %s deg, toes %s"' % (fmt(i0), fmt(i1), kin['toes']))
    w('shank:')
    w('  ankle_deg: %s           # + dorsiflexion: the shank turned forward over the foot' % fmt(ank['ankle_deg']))
    w('  source: "OpenSim gait2392 subject01 walk1 inverse kinematics at %s %% of stance (meshes/tendons.yaml)"' % (
        fmt(ank['stance_pct'])))
    w('ground: {friction: 0.6, friction_start: stick, elastic_slip: 0.1, source: "barefoot skin on a floor: static friction about 0.4-0.7 (docs/cases.md)"}')
    w('ankle: {hold: %s}   # the shank holds the talus: docs/cases.md' % (hold[0] if hold else '[rotation, horizontal]'))
    w('loads:                     # seed 001 Table 2 [N]; directions and splits: docs/cases.md')
    for row in loads:
        ab = row['abbrev']
        v = row.get(sub, '').strip()
        if not v:
            continue
        force = float(v)
        region, direction = LOADS[ab]
        note = 'seed 001 Table 2'
        items = ['load: %s' % ab, 'force: %s' % fmt(force), 'region: %s' % region]
        if direction == 'pair':
            items.append('to: AH_insertion')
        items.append('direction: %s' % direction)
        if direction == 'tibial_axis':
            items.append('split: area')
        elif direction == 'pulley':
            items.append('split: nodes')
        else:
            items.append('split: {parts: %d}' % parts_for(force))
        items.append('source: "%s"' % note)
        w('  - {%s}' % ', '.join(items))
    w('solver: {method: bfgs, tol_force: 1.0e-6, dt0: 0.01, dtmax: 0.1, max_increments: 400}')
    if hold:
        out.insert(3, '# Ankle: ' + hold[1] + '.')
    return '\n'.join(out) + '\n'


def grf_text(path):
    """The typical ground reaction, resampled every 2 % of stance, in body weights."""
    rows = read_csv(path)
    pct = [float(r['stance_pct']) for r in rows]
    cols = {'vertical_bw': [float(r['fy_bw']) for r in rows], 'ap_bw': [float(r['fx_bw']) for r in rows],
            'ml_medial_bw': [-float(r['fz_bw']) for r in rows]}
    out = ['# Typical ground reaction of one right-foot stance, in body weights, every 2 % of stance: OpenSim models',
           '# repository, gait2392 subject01 walk1 (../shared/gait/opensim_subject01_walk1_grf_right.csv, body weight',
           '# 712 N), linearly interpolated by tools/make_cases.py. vertical up, ap forward (walking direction),',
           '# ml_medial towards the medial side (the file\'s z is to the right, lateral for this foot). Units: % and BW.',
           'stance_pct,vertical_bw,ap_bw,ml_medial_bw']
    for k in range(0, 51):
        x = 2.0 * k
        i = max(j for j in range(len(pct)) if pct[j] <= x) if x > pct[0] else 0
        i = min(i, len(pct) - 2)
        t = (x - pct[i]) / (pct[i + 1] - pct[i]) if pct[i + 1] > pct[i] else 0.0
        t = min(max(t, 0.0), 1.0)
        vals = [cols[c][i] + t * (cols[c][i + 1] - cols[c][i]) for c in ('vertical_bw', 'ap_bw', 'ml_medial_bw')]
        out.append('%s,%.4f,%.4f,%.4f' % (fmt(x), vals[0], vals[1], vals[2]))
    return '\n'.join(out) + '\n'


def table3_text(path):
    rows = read_csv(path)
    out = ['# Table 3 of seed 001 (Gefen et al. 2000): dynamic Stress Intensity Parameters measured by CPD on 6 subjects',
           '# (36 stance phases; mean, sd) and the seed model\'s prediction with its significance, as published',
           '# (copied by tools/make_cases.py from ../shared/spec/sip_validation.csv). Dimensionless.',
           'parameter,subphase,measured_mean,measured_sd,gefen_model,gefen_significance']
    for r in rows:
        out.append(','.join(r[k] for k in ('parameter', 'subphase', 'measured_mean', 'measured_sd', 'gefen_model',
                                           'gefen_significance')))
    return '\n'.join(out) + '\n'


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--shared', default=os.path.join(os.path.dirname(ROOT), 'shared'))
    ap.add_argument('--check', action='store_true')
    a = ap.parse_args()
    kin = {r['subphase']: r for r in read_csv(os.path.join(a.shared, 'spec', 'stance_kinematics.csv'))}
    loads = read_csv(os.path.join(a.shared, 'spec', 'stance_loads.csv'))
    ank = ankle_angles(os.path.join(ROOT, 'meshes', 'tendons.yaml'))
    bad = 0
    refs = {'grf_typical.csv': grf_text(os.path.join(a.shared, 'gait', 'opensim_subject01_walk1_grf_right.csv')),
            'sip_table3.csv': table3_text(os.path.join(a.shared, 'spec', 'sip_validation.csv'))}
    for name, text in refs.items():
        path = os.path.join(ROOT, 'cases', 'reference', name)
        if a.check:
            old = open(path).read() if os.path.exists(path) else ''
            if old != text:
                print('%s differs from what tools/make_cases.py writes' % path)
                bad = 1
        else:
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, 'w') as f:
                f.write(text)
    for sub in ['initial_contact', 'heel_strike', 'midstance', 'forefoot_contact', 'push_off', 'toe_off']:
        text = case_text(sub, kin[sub], loads, ank[sub])
        path = os.path.join(ROOT, 'cases', sub + '.yaml')
        if a.check:
            old = open(path).read() if os.path.exists(path) else ''
            if old != text:
                print('%s differs from what tools/make_cases.py writes' % path)
                bad = 1
        else:
            with open(path, 'w') as f:
                f.write(text)
    return bad


if __name__ == '__main__':
    sys.exit(main())
