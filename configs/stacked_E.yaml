# Stacked battery, Design E (Table 7-1: 10 × M6-140-10 under the stack) with the silicone bump
# stops of Table 7-2. The thesis leaves the bottom stops' points blank; we read it as "as above"
# (the top's corner points 1, 5, 26, 30). Area per point 12 in² (Fig D-8).
# As printed, this design is NOT feasible with this catalogue, and `batsusp simulate` says so:
# with the estimated M6-140 travel the 1/2 in BF-1000 Y stop and the four bottom sheets do not fit
# their 0.75 in clearances beside their engage gaps (static rule, docs/model.md §9), and under the
# severe shock the isolators bottom out (131 % of rated compression) and the top and bottom pads
# pass their rated strain. It stays as the thesis' reference design; `batsusp optimize-bumpstop
# configs/stacked_E.yaml` finds the feasible stops that configs/stacked_standards.yaml uses.
name: stacked-E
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
  x: {material: HT-1250, sheets: 4, sheet_thickness_in: 0.125, area_in2: 12, points: [5, 10, 15], engage_frac: 0.5}
  y: {material: BF-1000, sheets: 1, sheet_thickness_in: 0.5, area_in2: 12, points: [1, 26], engage_frac: 0.5}
  top: {material: HT-1250, sheets: 3, sheet_thickness_in: 0.125, area_in2: 12, points: [1, 5, 26, 30], engage_frac: 0.5}
  bottom: {material: HT-1250, sheets: 4, sheet_thickness_in: 0.125, area_in2: 12, points: [1, 5, 26, 30], engage_frac: 0.5}
inputs: [severe_shock, typical_shock, vibration]
