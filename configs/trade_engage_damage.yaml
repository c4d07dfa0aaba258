# The thesis' open question (section 7.5, conclusions) as a study: shorter engage distances and
# thicker stops change the severe shock's peak, but stops that engage in the frequent typical
# shocks raise what the cells see over their life. Stacked Design E (10 × M6-140-10) with the
# HT-1260 top and bottom stops of configs/stacked_standards.yaml (18 in² per point), the engage
# distance of both (35-55 % of rated travel) and their thickness (3 or 4 sheets of 0.125 in)
# swept together: 10 variants, some removed statically (stack + gap past the 0.75 in clearance).
# The duty cycle (docs/durability.md; an assumed mining-vehicle life, not the thesis' data):
# 10 years of 2000 operating hours of the vibration record, 5000 passes a year of the typical
# shock record (two events each: 40 typical shocks a working day) and 2 severe shock records.
# The life damage at the cells' 35 Hz (Q = 10, b = 6) is judged against UN 38.3 T.3, the
# cells' own vibration qualification (here at the large-battery levels, the pack's 724 kg).
# `batsusp sweep configs/trade_engage_damage.yaml` then `batsusp report results/trade-engage-damage`
# shows the severe peak beside the 35 Hz life damage, with the Pareto front of the two.
name: trade-engage-damage
assembly: stacked
battery: {mass_kg: 724, size_m: [0.989, 0.456, 0.536]}
clearance_in: {x: 3.25, y: 0.75, top: 0.75, bottom: 0.75}
isolator_bay_in: 2.0
isolator:
  part: M6-140-10
  points: [1, 2, 3, 4, 5, 26, 27, 28, 29, 30]
damping: {zeta_low: 0.05, zeta_high: 0.15, breakpoint_frac: 0.5, extra_zeta: 0.0, constant_zeta: null}
stiffness: auto
bump_stops:
  top: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.5}
  bottom: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.5}
inputs: [severe_shock, typical_shock, vibration]
mission:
  years: 10
  duty:
    - {input: vibration, hours: 2000}
    - {input: typical_shock, count: 5000}
    - {input: severe_shock, count: 2}
  q: 10
  b: 6
  at_hz: [35]
requirements:
  max_damage_ratio: {reference: {standard: un38.3-t3, axis: z}, at_hz: [35], z: 1.0}
sweep:
  bump_stops:
  - top: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.35}
    bottom: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.35}
  - top: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.4}
    bottom: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.4}
  - top: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.45}
    bottom: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.45}
  - top: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.5}
    bottom: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.5}
  - top: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.55}
    bottom: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.55}
  - top: {material: HT-1260, sheets: 4, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.35}
    bottom: {material: HT-1260, sheets: 4, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.35}
  - top: {material: HT-1260, sheets: 4, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.4}
    bottom: {material: HT-1260, sheets: 4, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.4}
  - top: {material: HT-1260, sheets: 4, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.45}
    bottom: {material: HT-1260, sheets: 4, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.45}
  - top: {material: HT-1260, sheets: 4, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.5}
    bottom: {material: HT-1260, sheets: 4, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.5}
  - top: {material: HT-1260, sheets: 4, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.55}
    bottom: {material: HT-1260, sheets: 4, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.55}
