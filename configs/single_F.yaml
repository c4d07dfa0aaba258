# Single battery, Design F (Table 7-3: 4 × M10-215-08 at points 3 and 13, front and back)
# with the silicone bump stops of Table 7-4 (no Y stops). Area per point 12 in² (Fig D-8).
# As printed, this design is NOT feasible with this catalogue, and `batsusp simulate` says so:
# with the estimated M10-215 travel (0.94 in) a 75 % engage gap leaves no room in the 0.75 in top
# and bottom clearances for the Table 7-4 sheets (static rule, docs/model.md §9; the sweep prunes
# it), and under the severe shock the battery reaches the top and bottom walls. It stays as the
# thesis' reference design for `batsusp simulate configs/single_F.yaml`. The engage distance is a
# design variable (thesis 7.1, 7.5): `engage_frac: auto` below makes `batsusp optimize-bumpstop
# configs/single_F.yaml --out out/single_F` search it per direction on a 0.05 grid and find a
# feasible silicone design (docs/engage_auto.md), and `batsusp tune-linear configs/single_F.yaml
# --out out/single_F_linear` the largest engage whose tuned linear stops are feasible;
# `--engage 0.5` designs at the thesis' 50 % instead (the stops of configs/trade_damping.yaml).
name: single-F
assembly: single
battery: {mass_kg: 412, size_m: [1.162, 0.498, 0.313]}
clearance_in: {x: 3.25, y: 0.75, top: 0.75, bottom: 0.75}
isolator:
  part: M10-215-08
  points: [3, 13]
stiffness: auto
bump_stops:
  x: {material: HT-1250, sheets: 6, sheet_thickness_in: 0.125, area_in2: 12, points: [1, 5, 11, 15], engage_frac: 0.5}
  top: {material: HT-1250, sheets: 2, sheet_thickness_in: 0.125, area_in2: 12, points: [1, 5, 26, 30], engage_frac: 0.75}
  bottom: {material: HT-1250, sheets: 3, sheet_thickness_in: 0.125, area_in2: 12, points: [1, 5, 26, 30], engage_frac: 0.75}
inputs: [severe_shock, typical_shock, vibration]
engage_frac: auto   # what optimize-bumpstop and tune-linear design with; the stops above keep Table 7-4's
