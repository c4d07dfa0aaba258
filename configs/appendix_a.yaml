# Appendix A: free response of the single battery on 4 × M10-215-08 (points 3 and 13, front
# and back), constant ζ = 0.05, no bump stops, x0 = 0.018 m in X. The X response equals the
# SDOF solution m = 412 kg, k = 654272 N/m, c = 1642 N·s/m (Table A-1).
name: appendix-A
assembly: single
battery: {mass_kg: 412, size_m: [1.162, 0.498, 0.313]}
clearance_in: {x: 3.25, y: 0.75, top: 0.75, bottom: 0.75}
isolator:
  part: M10-215-08
  points: [3, 13]
damping: {constant_zeta: 0.05}
stiffness: shock          # Table A-1 uses k_s,shear (= k_s,roll, which the X axis loads)
inputs:
  - {type: zero, length_s: 3.0, sample_rate_hz: 2000}
initial_state: [0.018, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
