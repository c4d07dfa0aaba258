# Trade study of section 7.5.3 (Figs 7-41/7-42): expanded clearances. Design F (4 × M10-215-08,
# points 3, 13) in the standard tray against 8 × M10-256-08 (points 1, 5, 11, 15) with the
# clearances raised to 4.5 in in X and 3 in top and bottom (1.5 in laterally), no bump stops:
# with the larger isolator the isolators alone make a dynamically feasible design.
# `batsusp sweep` then `batsusp report results/trade-clearance` overlays the shock SRS.
name: trade-clearance
assembly: single
battery: {mass_kg: 412, size_m: [1.162, 0.498, 0.313]}
clearance_in: {x: 3.25, y: 0.75, top: 0.75, bottom: 0.75}
isolator: {part: M10-215-08, points: [3, 13]}
inputs: [severe_shock, typical_shock]
sweep:
  isolator: [{part: M10-215-08, points: [3, 13]}, {part: M10-256-08, points: [1, 5, 11, 15]}]
  clearance_in: [{x: 3.25, y: 0.75, top: 0.75, bottom: 0.75}, {x: 4.5, y: 1.5, top: 3.0, bottom: 3.0}]
