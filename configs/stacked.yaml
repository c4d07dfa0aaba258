# The stacked-battery design space of the thesis (section 7.3): M6-120/130/140 under the
# stack (the parts that passed the geometric filter, Eq 7-1 with a 2.0 in isolator bay),
# every count with a symmetric layout inside the static load range (Designs A–F, Table 7-1),
# and bump stop variants around Table 7-2 (solid pads at 1/8 in; the thesis' 1/2 in BF-1000
# Y stop cannot fit the 0.75 in Y clearance with the estimated roll travel, so Y uses pads).
# `batsusp designs configs/stacked.yaml` prints Table 7-1; `batsusp sweep` runs the space.
name: stacked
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
inputs: [severe_shock, typical_shock, vibration]
sweep:
  isolator.part: [M6-120-10, M6-130-10, M6-140-10]
  isolator.count: auto
  bump_stops.x.material: [HT-1250, HT-1260]
  bump_stops.x.sheets: [3, 4]
  bump_stops.top.material: [HT-1250, HT-1260]
  bump_stops.top.sheets: [2, 3]
  bump_stops.top.points: [[1, 5, 26, 30], [1, 5, 6, 10, 21, 25, 26, 30]]
  bump_stops.top.area_in2: [12, 20]
  bump_stops.bottom.material: [HT-1250, HT-1260]
  bump_stops.bottom.sheets: [2, 3]
  bump_stops.bottom.points: [[1, 5, 26, 30], [1, 5, 6, 10, 21, 25, 26, 30]]
  bump_stops.bottom.area_in2: [12, 20]
