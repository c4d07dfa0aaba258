"""What is computed of one design or one time history: signal analyses, spectra, the frequency domain, tolerances, the simulation of one design, figures."""
