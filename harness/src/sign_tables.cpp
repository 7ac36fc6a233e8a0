// Placeholder: Tables 4.1/4.2 and the sweeps (issue 4).
