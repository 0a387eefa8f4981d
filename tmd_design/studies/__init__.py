"""Eigenvalue studies: sweeps (root loci, critical values), two-parameter maps, closed forms."""
