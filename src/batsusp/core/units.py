"""Unit constants. SI inside the engine; every other unit lives in a key or column name."""

G_M_S2 = 9.81  # the thesis' g (D.2, Step 6); docs/model.md §9 fixes it for the static tables
LBF_N = 4.4482216  # N per lbf
IN_M = 0.0254  # m per inch
LBF_IN_N_M = LBF_N / IN_M  # N/m per lbf/in
PSI_PA = LBF_N / IN_M**2  # Pa per psi
IN2_M2 = IN_M**2
DAN_N = 10.0
