# A small sweep for the explore page's browser test: 2 parts × auto counts × 2 X materials ×
# 2 X areas × 2 bottom and 2 X sheet counts, a short shock and a short vibration input, requirements
# (margins) and a 4-sample uncertainty block (p_feasible, feasible_robust), so that some designs
# pass every input and some do not.
name: explore-small
assembly: stacked
battery: {mass_kg: 724, size_m: [0.989, 0.456, 0.536]}
clearance_in: {x: 3.25, y: 0.75, top: 0.75, bottom: 0.75}
isolator_bay_in: 2.0
isolator: {part: M6-130-10, points: [1, 3, 5, 26, 28, 30]}
bump_stops:
  x: {material: HT-1250, sheets: 2, area_in2: 12, points: [5, 10, 15], engage_frac: 0.5}
  y: {material: linear, stiffness_n_m: 2.0e6, points: [1, 26], engage_frac: 0.5}
  bottom: {material: HT-1250, sheets: 2, area_in2: 12, points: [6, 10, 21, 25], engage_frac: 0.5}
inputs:
  - {type: half_sine, axis: xyz, peak_g: 15, duration_ms: 6, length_s: 0.3, sample_rate_hz: 2000, kind: shock, name: pulse}
  - {type: random, freq_hz: [5, 300], psd_g2_hz: [0.002, 0.002], length_s: 2.0, sample_rate_hz: 2000, axis: all, seed: 4, kind: vibration, name: rv}
requirements:
  max_accel_g: {z: 9}
  max_silicone_area_in2: 100
uncertainty: {samples: 4}
sweep:
  isolator.part: [M6-120-10, M6-130-10]
  isolator.count: auto
  bump_stops.x.material: [HT-820, HT-1250]
  bump_stops.x.area_in2: [6, 12]
  bump_stops.bottom.sheets: [1, 2]
  bump_stops.x.sheets: [1, 3]
