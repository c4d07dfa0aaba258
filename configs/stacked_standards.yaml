# Stacked Design E (Table 7-1: 10 × M6-140-10) with the stops `batsusp optimize-bumpstop
# configs/stacked_E.yaml` picks (HT-1260, 3 × 0.125 in sheets, 18 in² per point, top at six
# points, bottom at the four corners; no X or Y stops), judged against named test standards and
# the battery's limits. `batsusp simulate` runs the design, `batsusp sweep` the stacked space
# around it (every isolator design of configs/stacked.yaml, Table 7-1 A-F, with the top and bottom
# stops' material and sheets varied: 96 designs).
# Vibration inputs use method auto: the linearised model in the frequency domain over the full
# test (3 h per axis for T.3, 12 h for GB 38031, 1 h for the CWV), the RK4 kernel on a synthesised
# record for the designs whose expected peaks leave the linear regime (docs/standards.md).
# The T.3 record for the kernel is one 7-200-7 Hz cycle of 1.5 min, not the standard's 15: the
# sweep still spends 1.3 s (16 cycles) inside the half-power band of a 5 % damped 12 Hz mode, five
# times its build-up time 1/(zeta*omega) = 0.27 s, so the linear response reaches 97 % of its
# steady state (15 min: 100 %; tests/test_requirements.py) at a tenth of the cost
# (docs/standards.md, "Sweep rate"). The frequency method's verdict is the steady state itself.
name: stacked-standards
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
  top: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 3, 5, 26, 28, 30], engage_frac: 0.5}
  bottom: {material: HT-1260, sheets: 3, sheet_thickness_in: 0.125, area_in2: 18, points: [1, 5, 26, 30], engage_frac: 0.5}
inputs:
  - {standard: un38.3-t3, axis: z, method: auto, sweep_minutes: 1.5}   # see below
  - {standard: un38.3-t4, axis: z}
  - {standard: gb38031-2025-random, axis: x, method: auto}
  - {standard: gb38031-2025-random, axis: y, method: auto}
  - {standard: gb38031-2025-random, axis: z, method: auto}
  - {standard: gb38031-2025-shock, axis: z}
  - {standard: mil-std-810h-514.8-cwv, axis: z, method: auto}
  - {standard: mil-std-810h-516.8-functional, axis: z, materiel: ground}
requirements:
  max_accel_g: {x: 20, y: 20, z: 25}                       # peak battery acceleration, shock inputs
  srs_limit_g: {freqs_hz: [5, 50, 200], z: [10, 40, 40]}   # maximax SRS of the response (Q = 10)
  min_isolation_db: {at_hz: 35, z: 0}                      # no amplification at the cells' resonance
  max_response_grms: {x: 1.0, y: 1.0, z: 1.0}              # random inputs
  max_silicone_area_in2: 200
sweep:
  isolator.part: [M6-120-10, M6-130-10, M6-140-10]
  isolator.count: auto
  bump_stops.top.material: [HT-1250, HT-1260]
  bump_stops.top.sheets: [2, 3]
  bump_stops.bottom.material: [HT-1250, HT-1260]
  bump_stops.bottom.sheets: [2, 3]
