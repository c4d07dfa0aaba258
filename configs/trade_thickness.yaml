# Trade study of section 7.5.1 (Figs 7-35..7-37): bump stop effective thickness. Single-battery
# Design F with linear top and bottom stops at three engage distances (effective thickness
# = the travel left after engage: 90 %, 55 %, 25 %; engage past 0.8 of the
# estimated 0.94 in travel would not fit the 0.75 in clearance: engage 0.1, 0.45 and 0.75), each
# tuned by `batsusp tune-linear configs/trade_thickness.yaml --out out/thickness --input-scale 1.3
# --engage top=0.45,bottom=0.45` (and 0.1, 0.75) under the severe shock × 1.3 (the shipped severe shock
# alone does not drive Design F's estimated M10-215 travel) to the first limit each direction
# reaches: the 0.75 in top and bottom walls come before the isolators' rated travel. (Tuned to
# the travel instead, as before issue 9, the stops let the battery hit the walls.) At engage 75 %
# the tuned 5e7-6e7 N/m stops rattle, and under the × 1.3 shock the step check refuses them.
# `batsusp sweep configs/trade_thickness.yaml`
# then `batsusp report results/trade-thickness` overlays the severe and typical shock SRS.
name: trade-thickness
assembly: single
battery:
  mass_kg: 412
  size_m: [1.162, 0.498, 0.313]
clearance_in: {x: 3.25, y: 0.75, top: 0.75, bottom: 0.75}
isolator:
  part: M10-215-08
  points: [3, 13]
bump_stops:
  top:
    material: linear
    stiffness_n_m: 1.0e5
    points: [1, 5, 26, 30]
    engage_frac: 0.5
  bottom:
    material: linear
    stiffness_n_m: 1.0e6
    points: [1, 5, 26, 30]
    engage_frac: 0.5
inputs: [severe_shock, typical_shock]
sweep:
  bump_stops:
  - top:
      material: linear
      stiffness_n_m: 1.371e+06
      zeta: 0.05
      points: [1, 5, 26, 30]
      engage_frac: 0.1
    bottom:
      material: linear
      stiffness_n_m: 1.248e+06
      zeta: 0.05
      points: [1, 5, 26, 30]
      engage_frac: 0.1
  - top:
      material: linear
      stiffness_n_m: 1.265e+06
      zeta: 0.05
      points: [1, 5, 26, 30]
      engage_frac: 0.45
    bottom:
      material: linear
      stiffness_n_m: 2.121e+06
      zeta: 0.05
      points: [1, 5, 26, 30]
      engage_frac: 0.45
  - top:
      material: linear
      stiffness_n_m: 5.179e+07
      zeta: 0.05
      points: [1, 5, 26, 30]
      engage_frac: 0.75
    bottom:
      material: linear
      stiffness_n_m: 6.251e+07
      zeta: 0.05
      points: [1, 5, 26, 30]
      engage_frac: 0.75
