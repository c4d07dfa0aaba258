# Three designs under one long vibration record (issue 18, every core busy): stacked Design E's
# isolators with three isolator damping ratios, the MIL-STD-810H CWV z random record in the time
# domain. `python benchmarks/cores.py` sweeps it on 1 and 2 workers; it sets the record length.
name: long3
assembly: stacked
battery: {mass_kg: 724, size_m: [0.989, 0.456, 0.536]}
clearance_in: {x: 3.25, y: 0.75, top: 0.75, bottom: 0.75}
isolator_bay_in: 2.0
isolator:
  part: M6-140-10
  points: [1, 2, 3, 4, 5, 26, 27, 28, 29, 30]
damping: {zeta_low: 0.05, zeta_high: 0.15, breakpoint_frac: 0.5}
stiffness: auto
bump_stops:
  top: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.5}
  bottom: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.5}
inputs:
  - {standard: mil-std-810h-514.8-cwv, axis: z, method: time, length_s: 300}
sweep:
  damping.zeta_low: [0.04, 0.05, 0.06]
