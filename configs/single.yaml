# The single-battery design space of the thesis (section 7.4): isolators on the front and back
# faces, the parts that passed the geometric filter (M6-120/130/140/150 and M10-215), every
# count with a symmetric layout inside the static load range (Table 7-3), and bump stop
# variants around Table 7-4 (no Y stops, as there). `batsusp designs configs/single.yaml`
# prints Table 7-3; `batsusp sweep configs/single.yaml` runs the space.
name: single
assembly: single
battery: {mass_kg: 412, size_m: [1.162, 0.498, 0.313]}
clearance_in: {x: 3.25, y: 0.75, top: 0.75, bottom: 0.75}
isolator:
  part: M10-215-08
  points: [3, 13]
stiffness: auto
bump_stops:
  x: {material: HT-1250, sheets: 6, area_in2: 12, points: [1, 5, 11, 15], engage_frac: 0.5}
  top: {material: HT-1250, sheets: 2, area_in2: 12, points: [1, 5, 26, 30], engage_frac: 0.75}
  bottom: {material: HT-1250, sheets: 3, area_in2: 12, points: [1, 5, 26, 30], engage_frac: 0.75}
inputs: [severe_shock, typical_shock, vibration]
sweep:
  isolator.part: [M6-120-10, M6-130-10, M6-140-10, M6-150-10, M10-215-08]
  isolator.count: auto
  bump_stops.x.material: [HT-1250, HT-1260]
  bump_stops.x.sheets: [4, 6]
  bump_stops.top.sheets: [2, 3]
  bump_stops.top.engage_frac: [0.5, 0.75]
  bump_stops.top.area_in2: [12, 20]
  bump_stops.bottom.sheets: [2, 3]
  bump_stops.bottom.engage_frac: [0.5, 0.75]
  bump_stops.bottom.area_in2: [12, 20]
  damping.extra_zeta: [0.0, 0.05]
