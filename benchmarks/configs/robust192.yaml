# The 192-design stacked space of issue 18 (robust sweeps): M6-140-10 at every count in its
# static load range, top and bottom stop material, sheets and area swept, under the severe
# shock alone. `python benchmarks/uncertainty.py` runs it nominally and with
# `uncertainty: {samples: 32}`, full and sequential.
name: robust192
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
  x: {material: HT-1250, sheets: 4, area_in2: 12, points: [5, 10, 15], engage_frac: 0.5}
  y: {material: HT-1250, sheets: 1, area_in2: 12, points: [1, 26], engage_frac: 0.75}
  top: {material: HT-1250, sheets: 3, area_in2: 12, points: [1, 5, 26, 30], engage_frac: 0.5}
  bottom: {material: HT-1250, sheets: 3, area_in2: 12, points: [1, 5, 26, 30], engage_frac: 0.5}
inputs: [severe_shock]
sweep:
  isolator.count: auto
  bump_stops.top.material: [HT-1250, HT-1260]
  bump_stops.top.sheets: [2, 3]
  bump_stops.top.area_in2: [12, 20]
  bump_stops.bottom.material: [HT-1250, HT-1260]
  bump_stops.bottom.sheets: [2, 3]
  bump_stops.bottom.area_in2: [12, 20]
