# IDC (Isolation Dynamics Corp.) M-series wire rope isolators, as the thesis gives them.
# Only values read from the thesis are written here; every missing field is filled when the
# catalogue is loaded, by the estimate rules of catalogs/isolators/README.md, and tagged.
family: IDC M-series
vendor: Isolation Dynamics Corp.
cable_in: {M6: 0.1875, M10: 0.3125}
parts:
  # Fig 3-5 table: load range = points 1 and 2; travel = point 4 deflection; Kv, Ks compression
  M6-120-10: {load_min_lbf: 210, load_max_lbf: 370, kv_comp_lbf_in: 4200, ks_comp_lbf_in: 3200, max_comp_in: 0.35}
  M6-130-10: {load_min_lbf: 160, load_max_lbf: 280, kv_comp_lbf_in: 3200, ks_comp_lbf_in: 2150, max_comp_in: 0.45}
  M6-140-10: {load_min_lbf: 125, load_max_lbf: 215, kv_comp_lbf_in: 2500, ks_comp_lbf_in: 1575, max_comp_in: 0.55}
  M6-150-10: {load_min_lbf: 95, load_max_lbf: 160, kv_comp_lbf_in: 1900, ks_comp_lbf_in: 1025, max_comp_in: 0.70}
  M6-160-10: {load_min_lbf: 70, load_max_lbf: 120, kv_comp_lbf_in: 1400, ks_comp_lbf_in: 875, max_comp_in: 0.80}
  M6-170-10: {load_min_lbf: 55, load_max_lbf: 100, kv_comp_lbf_in: 1100, ks_comp_lbf_in: 875, max_comp_in: 0.90}
  M10-215-08:
    load_min_lbf: 169          # Table 7-3
    load_max_lbf: 304          # Table 7-3
    ks_shear_n_m: 163568       # Table A-1
    ks_roll_n_m: 163568        # shear and roll stiffness are equal (section 4.3.1)
    kv_comp_lbf_in: {value: 3375, source: "thesis:derived from D_static = 0.0673 in with 4 isolators under 412 kg (Table 7-3)"}
  M10-256-08: {}               # section 7.5.3: "over 1 in" of travel in compression, roll and shear; 8 carry a single battery
