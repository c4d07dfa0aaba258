# Trade study of section 7.5.2 (Figs 7-39/7-40): supplementary damping. Single-battery Design F
# with its silicone stops from `batsusp optimize-bumpstop configs/single_F.yaml --engage 0.5` (top HT-1260),
# the overall damping ratio raised by 5, 10, 15 and 25 %. `batsusp sweep` then
# `batsusp report results/trade-damping` overlays the severe-shock SRS and the vibration PSD.
name: trade-damping
assembly: single
battery: {mass_kg: 412, size_m: [1.162, 0.498, 0.313]}
clearance_in: {x: 3.25, y: 0.75, top: 0.75, bottom: 0.75}
isolator: {part: M10-215-08, points: [3, 13]}
bump_stops:
  top: {material: HT-1260, sheets: 2, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.5}
inputs: [severe_shock, vibration]
sweep:
  damping.extra_zeta: [0.05, 0.10, 0.15, 0.25]
